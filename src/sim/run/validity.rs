//! Where a linear study's answer stops being physics (docs/model.md §5, "Where the linear
//! model stops"). The linear wheel–rail contact is a spring that pulls as well as pushes: where
//! the expected largest dynamic wheel force passes the static wheel load (ΔF/P > 1), a real
//! wheel would leave the rail, and the car's motion there is not what the linear model says.
//! The result says so per variant, at the speeds where it happens, and names the element of
//! the vehicle that would answer it.

use std::collections::{BTreeMap, BTreeSet};

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::sim::car::vehicle::{Variant, VehicleParams};
use crate::sim::indicators::measures::PieceResult;

/// ΔF/P at which the wheel leaves the rail: the dynamic force takes the whole static load.
/// Physical, not a permissible value: the request's `limits.wheel_unloading` may be set lower.
pub const WHEEL_LIFT: f64 = 1.0;

/// One way the linear model stops holding for a variant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"indicator": "wheel_unloading", "threshold": 1.0,
    "speeds_kmh": [90, 100], "largest": 1.21, "at_speed_kmh": 100, "element": "contact.law",
    "reason": "the expected largest dynamic wheel force passes the static wheel load (ΔF/P > 1): a real wheel leaves the rail, the linear contact pulls it back"}))]
pub struct LinearBreach {
    /// The indicator that passes its physical bound.
    pub indicator: String,
    /// The bound: past it the linear model is not physics.
    pub threshold: f64,
    /// The studied speeds where the indicator passes the bound, ascending, km/h.
    pub speeds_kmh: Vec<f64>,
    /// The largest value of the indicator over those speeds, and its speed.
    pub largest: f64,
    pub at_speed_kmh: f64,
    /// The vehicle parameter (dotted path, as in `vehicle.overrides`) of the nonlinear element
    /// that would answer it.
    pub element: String,
    pub reason: String,
}

/// Per variant, where its linear answer stops holding; variants whose answer holds at every
/// studied speed are left out. A car whose contact can lift (`contact`, docs/nonlinear.md)
/// answers it already: nothing is said of it.
pub fn linear_limits(
    vehicle: &VehicleParams,
    pieces: &[PieceResult],
) -> BTreeMap<Variant, Vec<LinearBreach>> {
    if vehicle.contact.is_some() {
        return BTreeMap::new();
    }
    let variants: BTreeSet<Variant> = pieces.iter().map(|p| p.variant).collect();
    variants
        .into_iter()
        .filter_map(|v| Some((v, vec![wheel_lift(pieces, v)?])))
        .collect()
}

/// The speeds where the variant's wheel unloading passes [`WHEEL_LIFT`].
fn wheel_lift(pieces: &[PieceResult], v: Variant) -> Option<LinearBreach> {
    let mut over: Vec<(f64, f64)> = pieces
        .iter()
        .filter(|p| p.variant == v)
        .filter_map(|p| {
            let value = p.indicators.get("wheel_unloading")?.value;
            (value > WHEEL_LIFT).then_some((p.speed_kmh, value))
        })
        .collect();
    // One piece per speed and variant (a sweep's cases are judged one by one).
    over.sort_by(|a, b| a.0.total_cmp(&b.0));
    let &(at_speed_kmh, largest) = over.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
    Some(LinearBreach {
        indicator: "wheel_unloading".into(),
        threshold: WHEEL_LIFT,
        speeds_kmh: over.iter().map(|&(s, _)| s).collect(),
        largest,
        at_speed_kmh,
        element: "contact.law".into(),
        reason: "the expected largest dynamic wheel force passes the static wheel load \
                 (ΔF/P > 1): a real wheel leaves the rail, the linear contact pulls it back; \
                 `contact.law` = `hertz` lets it lift (docs/nonlinear.md)"
            .into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{parse_study, run_piece};

    fn with_unloading(p: &PieceResult, value: f64) -> PieceResult {
        let mut p = p.clone();
        p.indicators.get_mut("wheel_unloading").unwrap().value = value;
        p
    }

    #[test]
    fn the_speeds_past_a_lifting_wheel_are_named_per_variant() {
        let doc = br#"{"speeds_kmh": [60], "variants": ["spring", "electromechanical"],
            "samples": 4096, "track": {"kind": "harmonic", "amplitude_m": 0.001, "wavelength_m": 20}}"#;
        let study = parse_study(doc).unwrap();
        let base: Vec<PieceResult> = (0..2).map(|k| run_piece(&study, k).unwrap()).collect();
        let (spring, em) = (&base[0], &base[1]);
        assert!(
            linear_limits(study.vehicle(), &base).is_empty(),
            "a gentle track lifts no wheel"
        );
        let at = |p: &PieceResult, speed: f64, value: f64| {
            let mut q = with_unloading(p, value);
            q.speed_kmh = speed;
            q
        };
        let pieces = vec![
            at(spring, 60.0, 0.7),
            at(spring, 80.0, 1.05),
            at(spring, 100.0, 1.3),
            at(em, 60.0, 0.6),
            at(em, 80.0, 1.0),
            at(em, 100.0, 1.2),
        ];
        let limits = linear_limits(study.vehicle(), &pieces);
        let mut lifting = study.vehicle().clone();
        lifting.contact = serde_json::from_value(serde_json::json!({"law": "hertz"})).unwrap();
        assert!(
            linear_limits(&lifting, &pieces).is_empty(),
            "a contact that lifts answers it"
        );
        let spring = &limits[&Variant::Spring][0];
        assert_eq!(spring.speeds_kmh, vec![80.0, 100.0]);
        assert_eq!((spring.largest, spring.at_speed_kmh), (1.3, 100.0));
        assert_eq!(spring.element, "contact.law");
        // Exactly 1 is the static load taken, not yet passed.
        let em = &limits[&Variant::Electromechanical][0];
        assert_eq!(em.speeds_kmh, vec![100.0]);
    }
}
