//! The indicators a piece reports (docs/model.md §5), held once: each one's name, unit,
//! limit and how it is computed from the [`Measures`] of the realizations. The piece, the
//! study result, the CSV, the plots, the report and the checks all read this table rather
//! than spelling the names themselves.

use super::Limits;
use super::{
    Checked, check, check_over_realizations, pooled_nmv, smoothness_coefficient, sperling_wz,
};
use crate::sim::car::model::{G, Model, OutputKind};
use crate::sim::indicators::measures::Measures;

/// A family of indicators: the ones a chart or a check takes together.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// C of eq. 2 over pivots 1 and 2.
    Smoothness,
    /// Sperling's Wz (an addition the paper lacks).
    Sperling,
    /// ISO 2631 Wk-weighted r.m.s. (an addition the paper lacks).
    Iso2631,
    /// EN 12299 vertical comfort (an addition the paper lacks): the Wb-weighted r.m.s., the
    /// largest continuous comfort and the vertical term of the mean comfort N_MV.
    En12299,
    /// H of the floor acceleration over the pivots (Table 1).
    Acceleration,
    /// k_dc of the central sets, eq. 8.
    CentralDynamic,
    /// k_db of the axle-box sets, eq. 8.
    AxleBoxDynamic,
    /// H of the coupler displacement, eq. 15.
    Coupler,
    /// Worst H(ΔF)/P over the wheels (docs/model.md §1).
    WheelUnloading,
    /// The power the four absorbers generate in their loads, eq. 1 (electromechanical only).
    Power,
    /// Its parts: per absorber, and the copper loss and mechanical power of the energy
    /// balance (docs/model.md §2).
    AbsorberBalance,
    /// The expected largest stroke of the sets with a declared clearance (docs/nonlinear.md
    /// §5), the worst set's: checked against the clearance by the result's `linear_limits`.
    Stroke,
}

/// Which limit of the request an indicator is checked against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    None,
    Smoothness,
    /// In g in the request, m/s² in the check.
    Acceleration,
    CentralDynamic,
    AxleBoxDynamic,
    Coupler,
    WheelUnloading,
}

impl Limit {
    /// The permissible value in the indicator's unit.
    pub fn of(self, l: &Limits) -> Option<f64> {
        match self {
            Limit::None => None,
            Limit::Smoothness => Some(l.smoothness),
            Limit::Acceleration => Some(l.acceleration_g * G),
            Limit::CentralDynamic => Some(l.kdc),
            Limit::AxleBoxDynamic => Some(l.kdb),
            Limit::Coupler => Some(l.coupler_m),
            Limit::WheelUnloading => Some(l.wheel_unloading),
        }
    }
}

/// How an indicator follows from the measures of one realization.
#[derive(Clone, Copy, Debug)]
enum How {
    /// C of pivot p: pooled over realizations under the root of eq. 2, not averaged.
    Smoothness(usize),
    Sperling(usize),
    Iso2631(usize),
    /// An EN 12299 term at pivot p.
    En12299(usize, Comfort),
    /// H of the n-th output of a kind, divided by a static load (or 1).
    Maximum(OutputKind, usize, Scale),
    /// The largest wheel unloading over the eight wheels.
    WorstWheel,
    /// The largest H over the outputs of a kind (the strokes of a set).
    WorstOf(OutputKind),
    /// Sum over the four absorbers of a power.
    PowerTotal(fn(&Measures) -> &[f64; 4]),
    /// Load power of absorber a.
    PowerOf(usize),
}

/// Which EN 12299 term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Comfort {
    /// r.m.s. of the Wb-weighted acceleration.
    Awz,
    /// The largest r.m.s. over a running 5 s window (time method, a record of 5 s or more).
    CcMax,
    /// The vertical term 6·a_ZP95 of N_MV, not N_MV itself (which adds the lateral and
    /// longitudinal terms this vertical model lacks); time method, at least one 5 s block.
    /// Pooled: the 95th percentile of the blocks of all realizations, not a mean over them.
    NmvVertical,
}

impl Comfort {
    /// The term of one realization; the pooled N_MV term has none.
    fn of(self, t: &super::ComfortTerms) -> Option<f64> {
        match self {
            Comfort::Awz => Some(t.awz),
            Comfort::CcMax => t.cc_max,
            Comfort::NmvVertical => None,
        }
    }
}

/// The vertical term of N_MV at pivot p over the realizations `ms` ([`pooled_nmv`]).
fn nmv_of(ms: &[Measures], p: usize) -> Option<f64> {
    pooled_nmv(ms.iter().map(|m| m.en12299[p].block_rms.as_slice()))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scale {
    One,
    CentralLoad,
    AxleBoxLoad,
}

/// One indicator of docs/model.md §5.
#[derive(Clone, Copy, Debug)]
pub struct Indicator {
    pub name: &'static str,
    pub unit: &'static str,
    pub family: Family,
    pub limit: Limit,
    how: How,
}

impl Indicator {
    /// Table 1 and eq. 15: these decide the allowable speed [v]; the wheel unloading and the
    /// additions the paper lacks are informative.
    pub fn governs_speed(&self) -> bool {
        matches!(
            self.family,
            Family::Smoothness
                | Family::Acceleration
                | Family::CentralDynamic
                | Family::AxleBoxDynamic
                | Family::Coupler
        )
    }

    /// Whether a piece of `model` has this indicator (the powers need absorbers, a stroke
    /// its set's declared clearance).
    pub fn applies_to(&self, model: &Model) -> bool {
        if let How::WorstOf(kind) = self.how {
            return model.output_indices(kind).next().is_some();
        }
        !matches!(self.family, Family::Power | Family::AbsorberBalance)
            || model.central.absorber.is_some()
    }

    /// Whether the measures `ms` give this indicator: the percentile terms of EN 12299 need a
    /// time history of at least one 5 s block (see the piece's flags for why one is absent).
    pub fn available(&self, ms: &[Measures]) -> bool {
        match self.how {
            How::En12299(p, Comfort::NmvVertical) => {
                !ms.is_empty() && ms.iter().all(|m| !m.en12299[p].block_rms.is_empty())
            }
            How::En12299(p, term) => ms.iter().all(|m| term.of(&m.en12299[p]).is_some()),
            _ => true,
        }
    }

    /// The indicator over the realizations `ms`, checked against its limit: the mean with
    /// min/max when there are several, C pooled by eq. 2, the N_MV term by its blocks.
    pub fn evaluate(&self, model: &Model, ms: &[Measures], limits: &Limits) -> Checked {
        let limit = self.limit.of(limits);
        if let How::En12299(p, Comfort::NmvVertical) = self.how {
            return check(nmv_of(ms, p).unwrap_or(f64::NAN), self.unit, limit);
        }
        if let How::Smoothness(p) = self.how {
            let weighted: Vec<f64> = ms.iter().map(|m| m.smoothness_ms[p]).collect();
            let durations: Vec<f64> = ms.iter().map(|m| m.duration_s).collect();
            return check(
                smoothness_coefficient(&weighted, &durations),
                self.unit,
                limit,
            );
        }
        let values: Vec<f64> = ms.iter().map(|m| self.of_realization(model, m)).collect();
        check_over_realizations(&values, self.unit, limit)
    }

    fn of_realization(&self, model: &Model, m: &Measures) -> f64 {
        let loads = model.static_loads();
        let maximum = |kind: OutputKind, n: usize, scale: f64| {
            let k = model
                .output_of(kind, n)
                .expect("the registry names outputs the model has");
            m.processes[k].expected_max / scale
        };
        match self.how {
            How::Smoothness(_) => unreachable!("C is pooled, not averaged"),
            How::Sperling(p) => sperling_wz(m.sperling_ms[p]),
            How::Iso2631(p) => m.iso_rms[p],
            How::En12299(p, term) => term.of(&m.en12299[p]).unwrap_or(f64::NAN),
            How::Maximum(kind, n, scale) => maximum(
                kind,
                n,
                match scale {
                    Scale::One => 1.0,
                    Scale::CentralLoad => loads.central,
                    Scale::AxleBoxLoad => loads.axle_box,
                },
            ),
            How::WorstWheel => wheel_unloading(model, m).fold(0.0, f64::max),
            How::WorstOf(kind) => model
                .output_indices(kind)
                .map(|k| m.processes[k].expected_max)
                .fold(0.0, f64::max),
            How::PowerTotal(f) => f(m).iter().sum(),
            How::PowerOf(a) => m.load_w[a],
        }
    }
}

/// H(ΔF)/P of each wheel 1L … 4R in one realization (docs/model.md §1).
pub fn wheel_unloading(model: &Model, m: &Measures) -> impl Iterator<Item = f64> {
    let p = model.static_loads().wheel;
    model
        .output_indices(OutputKind::WheelForce)
        .map(move |k| m.processes[k].expected_max / p)
}

const fn ind(
    name: &'static str,
    unit: &'static str,
    family: Family,
    limit: Limit,
    how: How,
) -> Indicator {
    Indicator {
        name,
        unit,
        family,
        limit,
        how,
    }
}

use Family as F;
use How as H;
use OutputKind as K;

/// Every indicator, in the order of the paper's Table 1, then the additions.
pub static INDICATORS: [Indicator; 38] = [
    ind(
        "C1",
        "1",
        F::Smoothness,
        Limit::Smoothness,
        H::Smoothness(0),
    ),
    ind(
        "C2",
        "1",
        F::Smoothness,
        Limit::Smoothness,
        H::Smoothness(1),
    ),
    ind(
        "zdd1",
        "m/s^2",
        F::Acceleration,
        Limit::Acceleration,
        H::Maximum(K::FloorAcceleration, 0, Scale::One),
    ),
    ind(
        "zdd2",
        "m/s^2",
        F::Acceleration,
        Limit::Acceleration,
        H::Maximum(K::FloorAcceleration, 1, Scale::One),
    ),
    ind(
        "kdc1",
        "1",
        F::CentralDynamic,
        Limit::CentralDynamic,
        H::Maximum(K::CentralForce, 0, Scale::CentralLoad),
    ),
    ind(
        "kdc2",
        "1",
        F::CentralDynamic,
        Limit::CentralDynamic,
        H::Maximum(K::CentralForce, 1, Scale::CentralLoad),
    ),
    ind(
        "kdc3",
        "1",
        F::CentralDynamic,
        Limit::CentralDynamic,
        H::Maximum(K::CentralForce, 2, Scale::CentralLoad),
    ),
    ind(
        "kdc4",
        "1",
        F::CentralDynamic,
        Limit::CentralDynamic,
        H::Maximum(K::CentralForce, 3, Scale::CentralLoad),
    ),
    ind(
        "kdb1",
        "1",
        F::AxleBoxDynamic,
        Limit::AxleBoxDynamic,
        H::Maximum(K::AxleBoxForce, 0, Scale::AxleBoxLoad),
    ),
    ind(
        "kdb2",
        "1",
        F::AxleBoxDynamic,
        Limit::AxleBoxDynamic,
        H::Maximum(K::AxleBoxForce, 1, Scale::AxleBoxLoad),
    ),
    ind(
        "kdb3",
        "1",
        F::AxleBoxDynamic,
        Limit::AxleBoxDynamic,
        H::Maximum(K::AxleBoxForce, 2, Scale::AxleBoxLoad),
    ),
    ind(
        "kdb4",
        "1",
        F::AxleBoxDynamic,
        Limit::AxleBoxDynamic,
        H::Maximum(K::AxleBoxForce, 3, Scale::AxleBoxLoad),
    ),
    ind(
        "kdb5",
        "1",
        F::AxleBoxDynamic,
        Limit::AxleBoxDynamic,
        H::Maximum(K::AxleBoxForce, 4, Scale::AxleBoxLoad),
    ),
    ind(
        "kdb6",
        "1",
        F::AxleBoxDynamic,
        Limit::AxleBoxDynamic,
        H::Maximum(K::AxleBoxForce, 5, Scale::AxleBoxLoad),
    ),
    ind(
        "kdb7",
        "1",
        F::AxleBoxDynamic,
        Limit::AxleBoxDynamic,
        H::Maximum(K::AxleBoxForce, 6, Scale::AxleBoxLoad),
    ),
    ind(
        "kdb8",
        "1",
        F::AxleBoxDynamic,
        Limit::AxleBoxDynamic,
        H::Maximum(K::AxleBoxForce, 7, Scale::AxleBoxLoad),
    ),
    ind(
        "coupler_front",
        "m",
        F::Coupler,
        Limit::Coupler,
        H::Maximum(K::CouplerDisplacement, 0, Scale::One),
    ),
    ind(
        "coupler_rear",
        "m",
        F::Coupler,
        Limit::Coupler,
        H::Maximum(K::CouplerDisplacement, 1, Scale::One),
    ),
    ind(
        "wheel_unloading",
        "1",
        F::WheelUnloading,
        Limit::WheelUnloading,
        H::WorstWheel,
    ),
    ind(
        "power_total",
        "W",
        F::Power,
        Limit::None,
        H::PowerTotal(|m| &m.load_w),
    ),
    ind(
        "copper_loss_total",
        "W",
        F::AbsorberBalance,
        Limit::None,
        H::PowerTotal(|m| &m.copper_w),
    ),
    ind(
        "mechanical_power_total",
        "W",
        F::AbsorberBalance,
        Limit::None,
        H::PowerTotal(|m| &m.mechanical_w),
    ),
    ind(
        "power_1L",
        "W",
        F::AbsorberBalance,
        Limit::None,
        H::PowerOf(0),
    ),
    ind(
        "power_1R",
        "W",
        F::AbsorberBalance,
        Limit::None,
        H::PowerOf(1),
    ),
    ind(
        "power_2L",
        "W",
        F::AbsorberBalance,
        Limit::None,
        H::PowerOf(2),
    ),
    ind(
        "power_2R",
        "W",
        F::AbsorberBalance,
        Limit::None,
        H::PowerOf(3),
    ),
    ind(
        "sperling_wz1",
        "1",
        F::Sperling,
        Limit::None,
        H::Sperling(0),
    ),
    ind(
        "sperling_wz2",
        "1",
        F::Sperling,
        Limit::None,
        H::Sperling(1),
    ),
    ind(
        "iso2631_awz1",
        "m/s^2",
        F::Iso2631,
        Limit::None,
        H::Iso2631(0),
    ),
    ind(
        "iso2631_awz2",
        "m/s^2",
        F::Iso2631,
        Limit::None,
        H::Iso2631(1),
    ),
    ind(
        "en12299_awz1",
        "m/s^2",
        F::En12299,
        Limit::None,
        H::En12299(0, Comfort::Awz),
    ),
    ind(
        "en12299_awz2",
        "m/s^2",
        F::En12299,
        Limit::None,
        H::En12299(1, Comfort::Awz),
    ),
    ind(
        "en12299_cc_z1_max",
        "m/s^2",
        F::En12299,
        Limit::None,
        H::En12299(0, Comfort::CcMax),
    ),
    ind(
        "en12299_cc_z2_max",
        "m/s^2",
        F::En12299,
        Limit::None,
        H::En12299(1, Comfort::CcMax),
    ),
    // The vertical term of N_MV (6·a_ZP95), not the mean comfort itself.
    ind(
        "en12299_nmv_z1",
        "1",
        F::En12299,
        Limit::None,
        H::En12299(0, Comfort::NmvVertical),
    ),
    ind(
        "en12299_nmv_z2",
        "1",
        F::En12299,
        Limit::None,
        H::En12299(1, Comfort::NmvVertical),
    ),
    // With a declared clearance only: the worst set's expected largest extension.
    ind(
        "central_stroke",
        "m",
        F::Stroke,
        Limit::None,
        H::WorstOf(K::CentralStroke),
    ),
    ind(
        "primary_stroke",
        "m",
        F::Stroke,
        Limit::None,
        H::WorstOf(K::PrimaryStroke),
    ),
];

/// The EN 12299 indicators over 5 s windows: they need a weighted time history of 5 s or more.
pub const EN12299_WINDOWED: [&str; 4] = [
    "en12299_cc_z1_max",
    "en12299_cc_z2_max",
    "en12299_nmv_z1",
    "en12299_nmv_z2",
];

/// The indicator called `name`.
pub fn find(name: &str) -> Option<&'static Indicator> {
    INDICATORS.iter().find(|i| i.name == name)
}

/// Whether the indicator called `name` decides the allowable speed.
pub fn governs_speed(name: &str) -> bool {
    find(name).is_some_and(Indicator::governs_speed)
}

/// The names of a family, in table order.
pub fn names(family: Family) -> impl Iterator<Item = &'static str> {
    INDICATORS
        .iter()
        .filter(move |i| i.family == family)
        .map(|i| i.name)
}

/// The total absorber power of eq. 1, the one power the result's power curve reads.
pub const POWER_TOTAL: &str = "power_total";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_the_speed_is_governed_by_table_1_and_eq_15() {
        let mut names: Vec<&str> = INDICATORS.iter().map(|i| i.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), INDICATORS.len());
        let governing: Vec<&str> = INDICATORS
            .iter()
            .filter(|i| i.governs_speed())
            .map(|i| i.name)
            .collect();
        assert_eq!(governing.len(), 18);
        assert!(!governs_speed("wheel_unloading") && !governs_speed("power_total"));
        assert!(governs_speed("coupler_rear") && governs_speed("C2"));
        assert!(find(POWER_TOTAL).is_some());
    }
}
