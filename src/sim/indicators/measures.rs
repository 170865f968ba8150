//! What a piece yields: the [`Measures`] of each realization (or of the spectral
//! evaluation), and the stored [`PieceResult`] with its indicators and details.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::sim::car::variant::{self, ControlName};
use crate::sim::car::vehicle::{Absorber, Variant};
use crate::sim::indicators::control::ControlMeasures;
use crate::sim::indicators::nonlinear::NonlinearMeasures;
use crate::sim::indicators::nonlinear_series::NonlinearSeries;
use crate::sim::indicators::spectra::Spectra;
use crate::sim::indicators::{Checked, ComfortTerms, MaxStats};
use crate::sim::study::{Method, TrackSpec};
use crate::sim::track::random::TrackWeights;

/// Statistics of one response process (docs/model.md §5), in the unit of the process.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ProcessStats {
    pub s_q: f64,
    pub f_e_hz: f64,
    /// H of eq. 11 (or the observed maximum where the formula is meaningless).
    pub expected_max: f64,
    /// max |q − q̄| of the record (time method only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observed_max: Option<f64>,
    pub formula_valid: bool,
}

impl From<&MaxStats> for ProcessStats {
    fn from(m: &MaxStats) -> Self {
        ProcessStats {
            s_q: m.s_q,
            f_e_hz: m.f_e_hz,
            expected_max: m.expected_max,
            observed_max: Some(m.observed_max),
            formula_valid: m.formula_valid,
        }
    }
}

/// What one realization (or the spectral evaluation) yields, before limits are applied.
#[derive(Clone, Debug)]
pub struct Measures {
    pub duration_s: f64,
    /// Per model output (model order): maxima statistics.
    pub processes: Vec<ProcessStats>,
    /// Weighted band mean squares of the two floor accelerations under C (eq. 2), m²/s⁴.
    pub smoothness_ms: [f64; 2],
    /// Sperling-weighted mean squares, m²/s⁴, and ISO 2631 Wk-weighted r.m.s., m/s².
    pub sperling_ms: [f64; 2],
    pub iso_rms: [f64; 2],
    /// EN 12299 vertical comfort at both pivots: Wb-weighted r.m.s. (always), continuous
    /// comfort and the vertical term of N_MV (time method, a record of at least one 5 s block).
    pub en12299: [ComfortTerms; 2],
    /// Per absorber: power in the load R_n·i², copper loss R_a·i², mechanical k_e·i·w (W).
    pub load_w: [f64; 4],
    pub copper_w: [f64; 4],
    pub mechanical_w: [f64; 4],
    /// Generated irregularity variance (m², time method with random track).
    pub track_variance_m2: Option<f64>,
    /// Floor acceleration PSD at both pivots on the spectra's bins, (m/s²)²/Hz.
    pub floor_psd: [Vec<f64>; 2],
    /// PSD of the generated left rail on the spectra's bins, m²/Hz (time method, random track).
    pub track_psd: Option<Vec<f64>>,
    /// A controlled variant: where its load resistances sat (docs/control.md).
    pub control: Option<ControlMeasures>,
    /// A nonlinear car: what its elements did (docs/nonlinear.md §3).
    pub nonlinear: Option<NonlinearMeasures>,
    /// C_Cz(t) of this record (time method: the first realization only, a record of 5 s or more).
    pub continuous_comfort: Option<ContinuousComfort>,
    /// A nonlinear car's contact forces and strokes over the record's start (the first
    /// realization only).
    pub nonlinear_series: Option<NonlinearSeries>,
}

impl Measures {
    /// Measures with the given processes and every other figure still zero.
    pub fn new(duration_s: f64, processes: Vec<ProcessStats>) -> Self {
        Measures {
            duration_s,
            processes,
            smoothness_ms: [0.0; 2],
            sperling_ms: [0.0; 2],
            iso_rms: [0.0; 2],
            en12299: [ComfortTerms::default(); 2],
            load_w: [0.0; 4],
            copper_w: [0.0; 4],
            mechanical_w: [0.0; 4],
            track_variance_m2: None,
            floor_psd: [Vec::new(), Vec::new()],
            track_psd: None,
            control: None,
            nonlinear: None,
            continuous_comfort: None,
            nonlinear_series: None,
        }
    }

    /// Powers of absorber `a` from E[i²] and E[i·w] (eq. 1; docs/model.md §2).
    pub fn set_absorber(&mut self, a: usize, ab: &Absorber, mean_i2: f64, mean_iw: f64) {
        self.load_w[a] = ab.r_n * mean_i2;
        self.copper_w[a] = ab.r_a * mean_i2;
        self.mechanical_w[a] = ab.k_e * mean_iw;
    }
}

/// Details of a piece beside its indicators.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PieceDetails {
    pub realizations: u32,
    pub record_s: f64,
    pub track: TrackDetails,
    /// Statistics of every response process (mean over realizations), by output name.
    #[schema(value_type = Object)]
    pub processes: BTreeMap<String, ProcessStats>,
    /// Wheel unloading H(ΔF)/P of each wheel 1L … 4R.
    pub wheel_unloading: Vec<f64>,
    /// Conditions a reader must know about (wheel lift, meaningless maximum formula, …).
    pub flags: Vec<String>,
    /// Floor acceleration and track PSDs for plots (mean over realizations).
    pub spectra: Spectra,
    /// EN 12299 vertical comfort beside its indicators (absent in results stored before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub en12299: Option<ComfortDetails>,
    /// A nonlinear car (contact or bump stops, docs/nonlinear.md §3): the first realization's
    /// contact forces and strokes over the record's first 4 s, the least and greatest value of
    /// each 10 ms; absent for a linear car.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nonlinear_series: Option<NonlinearSeries>,
}

/// What the EN 12299 indicators of a piece rest on, and the comfort class of the vertical
/// term of N_MV (docs/model.md §5).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ComfortDetails {
    /// Length of the running window and of the blocks, s.
    pub block_s: f64,
    /// Whole 5 s blocks in each realization's record; 0 by the spectral method, or when the
    /// record is shorter than 5 s (the windowed terms are then absent, and a flag says why).
    pub blocks: usize,
    /// The comfort class of the vertical term of N_MV above pivots 1 and 2 (`en12299_nmv_z1`,
    /// `en12299_nmv_z2`): `very comfortable` (< 1), `comfortable` (1–2), `medium` (2–4),
    /// `uncomfortable` (4–5), `very uncomfortable` (≥ 5); null where the term is absent.
    pub nmv_vertical_class: Vec<Option<String>>,
    /// The continuous comfort C_Cz(t) of the first realization (time method, a record of 5 s
    /// or more; absent otherwise, and in results stored before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub continuous_comfort: Option<ContinuousComfort>,
}

/// The continuous comfort C_Cz(t) of EN 12299, vertical: the r.m.s. of the Wb-weighted floor
/// acceleration over the 5 s window ending at t, every `step_s` from the first whole window
/// on, of the first realization (every variant at a speed runs on its rails: the curves of a
/// study's variants are one ride). Value k is at t = `start_s` + k·`step_s`, from the
/// record's start (the end of the warm-up).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ContinuousComfort {
    /// Time of the first value: the end of the first whole window, s.
    pub start_s: f64,
    /// Time between two values, s (0.5, to within the time step).
    pub step_s: f64,
    /// C_Cz(t) above pivot 1 (the body point of `zdd1`), m/s².
    pub cc_z1: Vec<f64>,
    /// C_Cz(t) above pivot 2 (the body point of `zdd2`), m/s².
    pub cc_z2: Vec<f64>,
}

impl ContinuousComfort {
    /// The times of the values, s from the record's start.
    pub fn times(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.cc_z1.len()).map(|k| self.start_s + k as f64 * self.step_s)
    }
}

/// The irregularity a piece ran on; for the random track the generated variance is reported
/// beside the target (docs/model.md §3).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct TrackDetails {
    pub kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_variance_mm2: Option<f64>,
    /// Σ c_j²: the variance the truncated sliding-summation filter produces.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub filter_variance_mm2: Option<f64>,
    /// Sample variance of the generated rails (mean over rails and realizations).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generated_variance_mm2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights_2m: Option<usize>,
    /// The standard spectrum the random track was drawn from (absent: the paper's eq. 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<String>,
}

impl TrackDetails {
    /// The details of `track`; `weights` are the sliding-summation weights of the random track,
    /// `s` the car's half contact spacing (a standard spectrum's rails depend on it).
    pub fn of(track: &TrackSpec, weights: Option<&TrackWeights>, s: f64) -> TrackDetails {
        match track {
            TrackSpec::Random {
                variance_mm2,
                weights: two_m,
                spectrum,
                ..
            } => TrackDetails {
                kind: "random".into(),
                target_variance_mm2: Some(match (spectrum.standard(), weights) {
                    (Some(_), Some(w)) => w.target_variance_m2(s) * 1e6,
                    _ => *variance_mm2,
                }),
                filter_variance_mm2: weights.map(|w| w.filter_variance_m2(s) * 1e6),
                generated_variance_mm2: None,
                weights_2m: Some(*two_m),
                spectrum: spectrum.standard().map(|_| spectrum.as_str().to_string()),
            },
            TrackSpec::Harmonic { .. } => TrackDetails {
                kind: "harmonic".into(),
                ..Default::default()
            },
            TrackSpec::Bump { .. } => TrackDetails {
                kind: "bump".into(),
                ..Default::default()
            },
            TrackSpec::Measured { .. } => TrackDetails {
                kind: "measured".into(),
                ..Default::default()
            },
        }
    }
}

/// Result of one piece (one speed × variant).
// Its serde is the derived one (`remote = "Self"`) with a check on either side: `variant`
// and `control_law` name one variant together ([`variant::joined`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self")]
pub struct PieceResult {
    pub index: usize,
    pub speed_kmh: f64,
    /// The built-in variant whose car ran: `electromechanical` for a controlled variant,
    /// which `control_law` names.
    // In the code, the whole key (a controlled variant's included); written as the built-in.
    #[serde(serialize_with = "variant::built_in")]
    pub variant: Variant,
    /// The control law of a controlled variant (its entry's `name` in `control_laws`); absent
    /// for a passive variant.
    // Always `variant.control_law()`: the serde of the piece refuses anything else.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<ControlName>)]
    pub control_law: Option<ControlName>,
    pub method: Method,
    /// Every indicator by name (`C1`, `zdd1`, `kdc1`, …), checked against its limit.
    #[schema(value_type = Object)]
    pub indicators: BTreeMap<String, Checked>,
    pub details: PieceDetails,
    /// The swept parameters of this piece's case, `{"<path>": value, …}` (sweeps only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Object>)]
    pub parameters: Option<serde_json::Map<String, serde_json::Value>>,
    /// The search of one start of an optimisation or calibration; the piece's indicators are
    /// then those of the start's best point at the highest design speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<DesignRun>)]
    pub design: Option<Box<DesignRun>>,
}

impl Serialize for PieceResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.control_law != self.variant.control_law() {
            return Err(serde::ser::Error::custom(format!(
                "piece {}: control_law {:?} is not that of variant {:?}",
                self.index,
                self.control_law,
                self.variant.name()
            )));
        }
        PieceResult::serialize(self, s)
    }
}

impl<'de> Deserialize<'de> for PieceResult {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<PieceResult, D::Error> {
        let mut piece = PieceResult::deserialize(d)?;
        (piece.variant, piece.control_law) =
            variant::joined(piece.variant, piece.control_law).map_err(serde::de::Error::custom)?;
        Ok(piece)
    }
}

// What a design study's start yields. It lives here, beside the piece that holds it (a start's
// best point carries its pieces, and each piece its start): the two types refer to each other.

/// One evaluation as reported: the point, what it scored, and (for calibration) the residuals.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Evaluation {
    pub start: usize,
    #[schema(value_type = Object)]
    pub parameters: serde_json::Map<String, Value>,
    /// The objective (optimisation: the indicator's mean over the speeds; calibration: Σ r²).
    pub objective: Option<f64>,
    /// Σ max(0, value/limit − 1) over the constrained indicators and speeds (0: feasible).
    pub violation: Option<f64>,
    pub feasible: bool,
    /// Why the point could not be evaluated (an invalid car, a mode that does not decay).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// What one start (one piece) found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct DesignRun {
    pub start: usize,
    pub evaluations: Vec<Evaluation>,
    pub best: Evaluation,
    /// The best point of this start with its full indicator table at every design speed
    /// (pieces as in `StudyResult.pieces`; an object here, as a piece holds this run).
    #[schema(value_type = Vec<Object>)]
    pub pieces: Vec<PieceResult>,
    /// Calibration: per target, model value and relative residual; and bounds reached.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub residuals: Vec<Residual>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub at_bound: Vec<BoundHit>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Residual {
    pub indicator: String,
    pub speed_kmh: f64,
    pub target: f64,
    pub model: f64,
    /// (model − target)/target.
    pub relative: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct BoundHit {
    pub path: String,
    /// `lower` or `upper`.
    pub bound: String,
}
