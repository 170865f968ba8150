//! Indicators against their limits (docs/model.md §5): a value checked against its limit,
//! the mean and spread over realizations, and the allowable speed [v].

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::mean;

/// Permissible values (Table 1, eq. 15); every one may be overridden.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Smoothness coefficient C (Table 1: 3.25).
    pub smoothness: f64,
    /// Maximum vertical floor acceleration, in g (Table 1: 0.35).
    pub acceleration_g: f64,
    /// Dynamic coefficient of the central sets (Table 1: 0.2).
    pub kdc: f64,
    /// Dynamic coefficient of the axle-box sets (Table 1: 0.35).
    pub kdb: f64,
    /// Coupler displacement, m (eq. 15: 0.055).
    pub coupler_m: f64,
    /// Wheel unloading ΔF/P; informative, does not decide [v] (default 1: the wheel lifts).
    pub wheel_unloading: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            smoothness: 3.25,
            acceleration_g: 0.35,
            kdc: 0.2,
            kdb: 0.35,
            coupler_m: 0.055,
            wheel_unloading: 1.0,
        }
    }
}

/// A reported indicator checked against its limit (docs/model.md §5: every result
/// says which limit it was checked against, the margin, and pass/fail).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checked {
    pub value: f64,
    pub unit: String,
    pub limit: Option<f64>,
    /// `limit − value`: positive means room to spare.
    pub margin: Option<f64>,
    pub pass: Option<bool>,
    /// Smallest value over realizations, when the value is their mean.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Largest value over realizations, when the value is their mean.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

impl Checked {
    /// The same check with the spread over realizations attached.
    pub fn with_range(self, min: f64, max: f64) -> Self {
        Self {
            min: Some(min),
            max: Some(max),
            ..self
        }
    }

    /// `value/limit`, the input of [`allowable_speed`]; None without a limit.
    pub fn ratio(&self) -> Option<f64> {
        self.limit.map(|limit| self.value / limit)
    }
}

/// Checks `value` against an optional upper `limit` (docs/model.md §5):
/// margin = limit − value, pass = value ≤ limit. A NaN value or limit fails.
pub fn check(value: f64, unit: &str, limit: Option<f64>) -> Checked {
    Checked {
        value,
        unit: unit.to_owned(),
        limit,
        margin: limit.map(|l| l - value),
        pass: limit.map(|l| value <= l),
        min: None,
        max: None,
    }
}

/// Mean with min and max over realizations (docs/model.md §5), for every
/// indicator except C, which pools under its root by eq. 2 (see
/// [`smoothness_coefficient`](super::smoothness_coefficient)). No values, or any NaN, gives
/// NaN for all three, so a failed realization cannot hide behind the others.
pub fn mean_min_max(values: &[f64]) -> (f64, f64, f64) {
    if values.is_empty() || values.iter().any(|v| v.is_nan()) {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean(values), min, max)
}

/// An indicator over realizations checked against `limit`: the mean, with the min/max range
/// when there are several ([`mean_min_max`]).
pub fn check_over_realizations(values: &[f64], unit: &str, limit: Option<f64>) -> Checked {
    let (mean, lo, hi) = mean_min_max(values);
    let c = check(mean, unit, limit);
    if values.len() > 1 {
        c.with_range(lo, hi)
    } else {
        c
    }
}

/// Allowable speed [v] (docs/model.md §5) and how it was bounded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AllowableSpeed {
    /// None when even the lowest studied speed fails.
    pub speed_kmh: Option<f64>,
    pub bound: SpeedBound,
    /// The indicator that sets [v]; None when every studied speed passes.
    pub limited_by: Option<String>,
}

/// Where [v] lies relative to the studied speeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedBound {
    /// Between two studied speeds, by linear interpolation of the ratio.
    Interpolated,
    /// Every studied speed passes: [v] is at least the highest of them.
    AtLeastHighestStudied,
    /// The lowest studied speed already fails.
    BelowLowestStudied,
}

/// Allowable speed [v] (docs/model.md §5): the highest speed up to which every
/// ratio value/limit is ≤ 1.
///
/// `speeds_kmh` ascending; `ratios[i]` holds (indicator name, value/limit)
/// for every limited indicator at `speeds_kmh[i]`. Between the last
/// all-passing speed and the first failing one, each failing indicator's
/// ratio is interpolated linearly and [v] is the first crossing of 1; the
/// indicator with that crossing is `limited_by`. A NaN ratio fails. An
/// indicator that fails but was not reported at the previous speed is taken to
/// cross at that speed (nothing is known to pass beyond it). When the lowest
/// speed fails, `limited_by` names the indicator with the largest ratio
/// there. An empty study has no passing speed.
///
/// # Panics
///
/// When the two slices differ in length.
pub fn allowable_speed(speeds_kmh: &[f64], ratios: &[Vec<(String, f64)>]) -> AllowableSpeed {
    assert_eq!(speeds_kmh.len(), ratios.len(), "one ratio list per speed");
    let Some(first_fail) = ratios.iter().position(|r| r.iter().any(|(_, x)| fails(*x))) else {
        return match speeds_kmh.last() {
            Some(&highest) => AllowableSpeed {
                speed_kmh: Some(highest),
                bound: SpeedBound::AtLeastHighestStudied,
                limited_by: None,
            },
            None => below_lowest(None),
        };
    };
    if first_fail == 0 {
        return below_lowest(worst_indicator(&ratios[0]));
    }
    let (lo, hi) = (first_fail - 1, first_fail);
    let (speed, name) = ratios[hi]
        .iter()
        .filter(|(_, r)| fails(*r))
        .map(|(name, r_hi)| {
            let r_lo = ratio_of(&ratios[lo], name);
            let v = crossing_speed(speeds_kmh[lo], speeds_kmh[hi], r_lo, *r_hi);
            (v, name)
        })
        .fold((f64::INFINITY, None), |best, (v, name)| {
            if v < best.0 { (v, Some(name)) } else { best }
        });
    AllowableSpeed {
        speed_kmh: Some(speed),
        bound: SpeedBound::Interpolated,
        limited_by: name.cloned(),
    }
}

fn fails(ratio: f64) -> bool {
    ratio.is_nan() || ratio > 1.0
}

fn below_lowest(limited_by: Option<String>) -> AllowableSpeed {
    AllowableSpeed {
        speed_kmh: None,
        bound: SpeedBound::BelowLowestStudied,
        limited_by,
    }
}

fn worst_indicator(ratios: &[(String, f64)]) -> Option<String> {
    // NaN counts as the worst: it is a failure nobody can quantify.
    let key = |r: f64| if r.is_nan() { f64::INFINITY } else { r };
    ratios
        .iter()
        .max_by(|a, b| key(a.1).total_cmp(&key(b.1)))
        .map(|(name, _)| name.clone())
}

fn ratio_of(ratios: &[(String, f64)], name: &str) -> Option<f64> {
    ratios.iter().find(|(n, _)| n == name).map(|(_, r)| *r)
}

/// Speed where the ratio, linear between (v_lo, r_lo ≤ 1) and (v_hi, r_hi > 1),
/// reaches 1. Without a finite r_hi or a known r_lo the crossing is put at
/// v_lo, the last speed known to pass.
fn crossing_speed(v_lo: f64, v_hi: f64, r_lo: Option<f64>, r_hi: f64) -> f64 {
    match r_lo {
        Some(r_lo) if r_hi.is_finite() => v_lo + (1.0 - r_lo) / (r_hi - r_lo) * (v_hi - v_lo),
        _ => v_lo,
    }
}
