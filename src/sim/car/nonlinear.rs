//! The nonlinear elements of a car (docs/nonlinear.md §1), each optional and off by default:
//! a wheel–rail contact that can lift (`contact`), bump stops on the central and the primary
//! suspension (`stops`) and the absorbers' current limit (`variants.electromechanical.i_max_a`).
//! Here are their parameters, their checks and the defaults they take from the linear car.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::sim::error::{InputError, non_negative, positive};

/// The wheel–rail contact law (field `contact.law`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum ContactLaw {
    /// The linear support k3, which leaves the rail when the wheel unloads (F = k3·δ, δ > 0).
    Linear,
    /// Hertz: F = C_H·δ^{3/2} for δ > 0, 0 when the wheel leaves the rail.
    Hertz,
}

/// The wheel–rail contact (field `contact`). Without it the wheel is held on its support by the
/// linear, two-sided spring of docs/model.md §1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    pub law: ContactLaw,
    /// Hertz constant, N/m^1.5 (`hertz` only); by default Hertz theory's from the two radii
    /// (see `hertz_constant`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_h: Option<f64>,
    /// The wheel's rolling radius, m (`hertz` only; default 0.39, the 81-717's 780 mm wheel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_radius_m: Option<f64>,
    /// The rail head's transverse radius, m (`hertz` only; default 0.3, the R65 rail's crown).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rail_head_radius_m: Option<f64>,
}

/// The preset's wheel rolling radius, m: the 81-717's wheels are 780 mm new.
pub const WHEEL_RADIUS_M: f64 = 0.39;
/// The R65 rail's head, m: the crown radius of its rolling surface is 300 mm.
pub const RAIL_HEAD_RADIUS_M: f64 = 0.3;
/// Wheel and rail steel: Young's modulus, Pa, and Poisson's ratio.
pub const STEEL_E_PA: f64 = 2.1e11;
pub const STEEL_POISSON: f64 = 0.3;

impl Contact {
    /// The wheel's rolling radius and the rail head's transverse radius, m, given or the
    /// preset's.
    pub fn radii(&self) -> (f64, f64) {
        (
            self.wheel_radius_m.unwrap_or(WHEEL_RADIUS_M),
            self.rail_head_radius_m.unwrap_or(RAIL_HEAD_RADIUS_M),
        )
    }

    /// The Hertz constant, N/m^1.5: `c_h` if given, else Hertz theory's from the radii.
    pub fn hertz_constant(&self) -> f64 {
        let (wheel, rail) = self.radii();
        self.c_h
            .unwrap_or_else(|| hertz_constant(wheel, rail, STEEL_E_PA, STEEL_POISSON))
    }
}

/// A bump stop: a clearance each way from the static position and a stiffness, with an
/// optional cubic (progressive) term: F = k·x + k3·x³ for a penetration x past the clearance.
/// The clearances without a stiffness are a declared clearance: not integrated, the car stays
/// linear, and its stroke is checked against them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Stop {
    /// Clearance in extension (the upper body moving away from the lower one), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance_up_m: Option<f64>,
    /// Clearance in compression, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance_down_m: Option<f64>,
    /// Stiffness of the stop, N/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_n_m: Option<f64>,
    /// Cubic stiffness of the stop, N/m³ (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k3_n_m3: Option<f64>,
}

/// The bump stops of the central (secondary) and the primary (axle-box) sets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Stops {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub central: Option<Stop>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub primary: Option<Stop>,
}

/// A stop's checked values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopLaw {
    pub clearance_up: f64,
    pub clearance_down: f64,
    pub k: f64,
    pub k3: f64,
}

/// Largest clearance of a stop, m: a stop a metre away is no stop.
pub const MAX_CLEARANCE_M: f64 = 1.0;

/// A set of the suspension that can have a stop or a declared clearance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopSet {
    /// The four central (secondary) sets.
    Central,
    /// The eight axle-box (primary) sets.
    Primary,
}

impl StopSet {
    pub const ALL: [StopSet; 2] = [StopSet::Central, StopSet::Primary];

    /// `central`, `primary`.
    pub fn name(self) -> &'static str {
        match self {
            StopSet::Central => "central",
            StopSet::Primary => "primary",
        }
    }

    /// Its path in the vehicle document: `stops.central`, `stops.primary`.
    pub fn field(self) -> &'static str {
        match self {
            StopSet::Central => "stops.central",
            StopSet::Primary => "stops.primary",
        }
    }

    /// The indicator of its expected largest stroke (docs/nonlinear.md §5).
    pub fn stroke_indicator(self) -> &'static str {
        match self {
            StopSet::Central => "central_stroke",
            StopSet::Primary => "primary_stroke",
        }
    }
}

impl Stops {
    /// The stop or declared clearance of `set`, if any.
    pub fn of(&self, set: StopSet) -> Option<&Stop> {
        match set {
            StopSet::Central => self.central.as_ref(),
            StopSet::Primary => self.primary.as_ref(),
        }
    }
}

impl Stop {
    /// Whether the stop is integrated, a nonlinear element: with its stiffness `k_n_m`. Without
    /// it the two clearances are a declared clearance, the travel the design has, which the
    /// linear car checks its stroke against (docs/nonlinear.md §5) and does not integrate.
    pub fn is_integrated(&self) -> bool {
        self.k_n_m.is_some()
    }

    /// Check the stop, a bump stop or a declared clearance; `field` is its path (`stops.central`).
    pub fn check(&self, field: &str) -> Result<(), InputError> {
        match self.is_integrated() {
            true => self.law(field).map(drop),
            false => self.declared_clearance(field).map(drop),
        }
    }

    /// The bump stop's values, each checked; `field` is its path (`stops.central`).
    pub fn law(&self, field: &str) -> Result<StopLaw, InputError> {
        let k = self.k_n_m.ok_or_else(|| {
            InputError::new(
                format!("{field}.k_n_m"),
                "a bump stop needs its stiffness k_n_m beside both clearances",
            )
        })?;
        let (up, down) = self.clearances(field)?;
        positive(&format!("{field}.k_n_m"), k)?;
        let k3 = non_negative(&format!("{field}.k3_n_m3"), self.k3_n_m3.unwrap_or(0.0))?;
        Ok(StopLaw {
            clearance_up: up,
            clearance_down: down,
            k,
            k3,
        })
    }

    /// A declared clearance (no `k_n_m`), checked: the smaller of its two sides, m, the one a
    /// symmetric linear stroke reaches first.
    pub fn declared_clearance(&self, field: &str) -> Result<f64, InputError> {
        if self.k3_n_m3.is_some() && !self.is_integrated() {
            return Err(InputError::new(
                format!("{field}.k_n_m"),
                "a progressive term k3_n_m3 is a bump stop's and needs its stiffness k_n_m \
                 (without k_n_m and k3_n_m3 the two clearances are a declared clearance, which \
                 the linear study checks its stroke against)",
            ));
        }
        let (up, down) = self.clearances(field)?;
        Ok(up.min(down))
    }

    /// Both clearances, each checked.
    fn clearances(&self, field: &str) -> Result<(f64, f64), InputError> {
        let reason = match self.is_integrated() {
            true => "a bump stop needs both clearances beside its stiffness k_n_m",
            false => {
                "a clearance needs both sides, clearance_up_m and clearance_down_m (with k_n_m \
                 too they are a bump stop; without it, a declared clearance that the linear \
                 study checks its stroke against)"
            }
        };
        let need = |name: &str, v: Option<f64>| {
            let f = format!("{field}.{name}");
            let v = v.ok_or_else(|| InputError::new(f.clone(), reason))?;
            non_negative(&f, v)?;
            if v > MAX_CLEARANCE_M {
                return Err(InputError::new(
                    f,
                    format!("{v} m is not a bump-stop clearance (at most {MAX_CLEARANCE_M} m)"),
                ));
            }
            Ok(v)
        };
        Ok((
            need("clearance_up_m", self.clearance_up_m)?,
            need("clearance_down_m", self.clearance_down_m)?,
        ))
    }
}

/// The complete elliptic integrals K(k) and E(k) of modulus k < 1, by the arithmetic-geometric
/// mean: K = π/(2·M(1, k')), E = K·(1 − Σ 2^{n−1}·c_n²).
fn elliptic_ke(k: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    let (mut sum, mut weight) = (0.5 * k * k, 0.5);
    for _ in 0..40 {
        let c = 0.5 * (a - b);
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
        weight *= 2.0;
        sum += weight * c * c;
        if c.abs() < 1e-17 {
            break;
        }
    }
    let big_k = std::f64::consts::FRAC_PI_2 / a;
    (big_k, big_k * (1.0 - sum))
}

/// Hertz theory's constant C_H of F = C_H·δ^{3/2} for a wheel of rolling radius `wheel` on a
/// rail head of transverse radius `rail` (the wheel's tread and the rail taken straight the
/// other way), both of Young's modulus `e` and Poisson's ratio `nu` (Johnson, Contact
/// Mechanics, §4.2): the gap is A·x² + B·y² with A, B = 1/(2R) of the larger and the smaller
/// radius; the contact ellipse's eccentricity e solves B/A = (E/(1−e²) − K)/(K − E); with
/// c = A·e²/(K − E) and E* = E/(2(1−ν²)), C_H = (2π/3)·E*/(√c·K^{3/2}). For equal radii
/// (a circle) it is 4/3·E*·√R.
pub fn hertz_constant(wheel: f64, rail: f64, e: f64, nu: f64) -> f64 {
    let e_star = e / (2.0 * (1.0 - nu * nu));
    let (a, b) = (0.5 / wheel.max(rail), 0.5 / wheel.min(rail));
    if b / a - 1.0 < 1e-9 {
        return 4.0 / 3.0 * e_star * (0.5 / a).sqrt();
    }
    let ratio = |ecc: f64| {
        let (k, big_e) = elliptic_ke(ecc);
        (big_e / (1.0 - ecc * ecc) - k) / (k - big_e)
    };
    // B/A grows from 1 at e = 0 without bound as e → 1: bisection on e.
    let (mut lo, mut hi) = (1e-6, 1.0 - 1e-15);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < b / a {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let ecc = 0.5 * (lo + hi);
    let (k, big_e) = elliptic_ke(ecc);
    let c = a * ecc * ecc / (k - big_e);
    2.0 * std::f64::consts::PI / 3.0 * e_star / (c.sqrt() * k.powf(1.5))
}

/// The track under a Hertz contact of constant `c_h` at the wheel load `load`, (k_t, c_t): the
/// series stiffness at the static load is the linear car's k3 and the series' dynamic
/// stiffness matches k3 + iω·c3 to first order in ω, 1/k_t = 1/k3 − 1/k_H and
/// c_t/k_t² = c3/k3² (k_H = 3/2·C_H^{2/3}·P^{1/3}, the contact's tangent at P). An error on
/// `contact.c_h` when the contact is not stiffer than k3 (no track can be in series).
pub fn track_in_series(c_h: f64, load: f64, k3: f64, c3: f64) -> Result<(f64, f64), InputError> {
    let k_h = 1.5 * c_h.powf(2.0 / 3.0) * load.cbrt();
    if k_h <= k3 {
        return Err(InputError::new(
            "contact.c_h",
            format!(
                "the contact's stiffness at the static wheel load, {k_h:.4e} N/m, is not above \
                 the car's support k3 = {k3:.4e} N/m: no track in series gives k3 (Hertz theory \
                 gives C_H of the order of 1e11 N/m^1.5)"
            ),
        ));
    }
    let k_t = 1.0 / (1.0 / k3 - 1.0 / k_h);
    Ok((k_t, c3 * (k_t / k3).powi(2)))
}

/// Check the contact.
pub fn check_contact(contact: &Contact) -> Result<(), InputError> {
    for (field, value, what) in [
        ("contact.c_h", contact.c_h, "a Hertz constant"),
        (
            "contact.wheel_radius_m",
            contact.wheel_radius_m,
            "a wheel radius",
        ),
        (
            "contact.rail_head_radius_m",
            contact.rail_head_radius_m,
            "a rail head radius",
        ),
    ] {
        let Some(v) = value else { continue };
        positive(field, v)?;
        if contact.law != ContactLaw::Hertz {
            return Err(InputError::new(
                field,
                format!("only the hertz law takes {what}"),
            ));
        }
        if field != "contact.c_h" && v > MAX_RADIUS_M {
            return Err(InputError::new(
                field,
                format!(
                    "{v} m is not a wheel's or a rail head's radius (at most {MAX_RADIUS_M} m)"
                ),
            ));
        }
    }
    Ok(())
}

/// Largest radius of a wheel or a rail head, m.
pub const MAX_RADIUS_M: f64 = 10.0;

/// Check the stops.
pub fn check_stops(stops: &Stops) -> Result<(), InputError> {
    for set in StopSet::ALL {
        if let Some(stop) = stops.of(set) {
            stop.check(set.field())?;
        }
    }
    Ok(())
}

/// Check the current limit, A, given the absorbers' inductance `l_a`.
pub fn check_current_limit(i_max: f64, l_a: f64) -> Result<(), InputError> {
    let field = "variants.electromechanical.i_max_a";
    positive(field, i_max)?;
    if l_a <= 0.0 {
        return Err(InputError::new(
            field,
            format!(
                "a current limit needs the absorbers' inductance (variants.electromechanical.l_a \
                 > 0; the car has {l_a} H): the limit holds the current, which is a state only \
                 with L_a > 0"
            ),
        ));
    }
    Ok(())
}

/// The optional parameters a preset's dotted `overrides` may add although the preset lacks
/// them, with whether each is a string (`contact.law`) rather than a number.
pub const OPTIONAL_PATHS: [(&str, bool); 13] = [
    ("contact.law", true),
    ("contact.c_h", false),
    ("contact.wheel_radius_m", false),
    ("contact.rail_head_radius_m", false),
    ("stops.central.clearance_up_m", false),
    ("stops.central.clearance_down_m", false),
    ("stops.central.k_n_m", false),
    ("stops.central.k3_n_m3", false),
    ("stops.primary.clearance_up_m", false),
    ("stops.primary.clearance_down_m", false),
    ("stops.primary.k_n_m", false),
    ("stops.primary.k3_n_m3", false),
    ("variants.electromechanical.i_max_a", false),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫₀^{π/2} of f(θ) by the midpoint rule: the elliptic integrals by their definitions.
    fn quadrature(f: impl Fn(f64) -> f64) -> f64 {
        let n = 200_000;
        let h = std::f64::consts::FRAC_PI_2 / n as f64;
        (0..n).map(|i| f((i as f64 + 0.5) * h) * h).sum()
    }

    /// C_H from the contact ellipse's own equations, its integrals by quadrature (no AGM, no
    /// bisection): the ellipse of eccentricity e has B/A and c = A·e²/(K − E) as above, so for
    /// e chosen, the radii follow and C_H must come back; and the circle is 4/3·E*·√R.
    #[test]
    fn the_hertz_constant_is_hertz_theorys() {
        let (e, nu) = (STEEL_E_PA, STEEL_POISSON);
        let e_star = e / (2.0 * (1.0 - nu * nu));
        let circle = hertz_constant(0.4, 0.4, e, nu);
        assert!((circle / (4.0 / 3.0 * e_star * 0.4f64.sqrt()) - 1.0).abs() < 1e-12);
        for ecc in [0.3, 0.6, 0.9] {
            let k = quadrature(|t: f64| 1.0 / (1.0 - (ecc * t.sin()).powi(2)).sqrt());
            let big_e = quadrature(|t: f64| (1.0 - (ecc * t.sin()).powi(2)).sqrt());
            let ratio = (big_e / (1.0 - ecc * ecc) - k) / (k - big_e);
            let wheel = 0.45;
            let (a, b) = (0.5 / wheel, 0.5 / wheel * ratio);
            let want = 2.0 * std::f64::consts::PI / 3.0 * e_star
                / ((a * ecc * ecc / (k - big_e)).sqrt() * k.powf(1.5));
            let got = hertz_constant(wheel, 0.5 / b, e, nu);
            assert!((got / want - 1.0).abs() < 1e-6, "e {ecc}: {got} vs {want}");
        }
        let preset = hertz_constant(WHEEL_RADIUS_M, RAIL_HEAD_RADIUS_M, e, nu);
        // Of the order of 1e11 N/m^1.5, a little below the circle of the mean radius.
        assert!((8e10..1e11).contains(&preset), "{preset:e}");
    }

    /// The track in series makes the static series stiffness k3 and the low-frequency
    /// damping c3.
    #[test]
    fn the_track_in_series_gives_the_linear_support() {
        let (c_h, load, k3, c3) = (9e10, 66_955.0, 65.1e6, 1e5);
        let (k_t, c_t) = track_in_series(c_h, load, k3, c3).unwrap();
        let k_h = 1.5 * c_h * (load / c_h).powf(1.0 / 3.0);
        assert!((1.0 / (1.0 / k_h + 1.0 / k_t) / k3 - 1.0).abs() < 1e-12);
        // 1/(1/k_H + 1/(k_t + iωc_t)) at a small ω: k3 + iω·c3 to first order.
        let w = 1e-3;
        let (re, im) = (k_t, w * c_t);
        let norm = re * re + im * im;
        let (inv_re, inv_im) = (1.0 / k_h + re / norm, -im / norm);
        let n2 = inv_re * inv_re + inv_im * inv_im;
        assert!(((-inv_im / n2) / (w * c3) - 1.0).abs() < 1e-6);
        assert_eq!(
            track_in_series(1e8, load, k3, c3).unwrap_err().field,
            "contact.c_h"
        );
    }

    #[test]
    fn a_stop_names_what_it_lacks_or_what_is_wrong() {
        let stop = Stop {
            clearance_up_m: Some(0.02),
            clearance_down_m: None,
            k_n_m: Some(1e7),
            k3_n_m3: None,
        };
        let err = stop.law("stops.central").unwrap_err();
        assert_eq!(err.field, "stops.central.clearance_down_m");
        let bad = Stop {
            clearance_down_m: Some(-0.01),
            ..stop.clone()
        };
        assert_eq!(
            bad.law("stops.primary").unwrap_err().field,
            "stops.primary.clearance_down_m"
        );
        let ok = Stop {
            clearance_down_m: Some(0.03),
            ..stop
        };
        assert_eq!(ok.law("stops.central").unwrap().k3, 0.0);
    }

    #[test]
    fn clearances_without_a_stiffness_are_a_declared_clearance_checked_as_one() {
        let declared = Stop {
            clearance_up_m: Some(0.04),
            clearance_down_m: Some(0.025),
            k_n_m: None,
            k3_n_m3: None,
        };
        assert!(!declared.is_integrated());
        assert_eq!(declared.check("stops.central"), Ok(()));
        // The linear stroke is symmetric: the nearer side is the one it reaches first.
        assert_eq!(declared.declared_clearance("stops.central"), Ok(0.025));
        let field = |stop: &Stop| stop.check("stops.primary").unwrap_err().field;
        let progressive = Stop {
            k3_n_m3: Some(1e11),
            ..declared.clone()
        };
        assert_eq!(field(&progressive), "stops.primary.k_n_m");
        let one_sided = Stop {
            clearance_down_m: None,
            ..declared.clone()
        };
        assert_eq!(field(&one_sided), "stops.primary.clearance_down_m");
        let too_far = Stop {
            clearance_up_m: Some(1.5),
            ..declared
        };
        assert_eq!(field(&too_far), "stops.primary.clearance_up_m");
        let stiffness_alone = Stop {
            clearance_up_m: None,
            clearance_down_m: None,
            k_n_m: Some(1e7),
            k3_n_m3: None,
        };
        let err = stiffness_alone.check("stops.central").unwrap_err();
        assert_eq!(err.field, "stops.central.clearance_up_m");
        assert!(err.reason.contains("both clearances"), "{}", err.reason);
    }
}
