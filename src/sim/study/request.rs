//! The study document as a user writes it (docs/model.md §4): every field optional, `{}` is
//! the paper's study. A plain serde type, and the OpenAPI schema of `POST /v1/studies`; what
//! its values may be is decided by `check`, not here.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::sim::car::vehicle::{ControlName, Variant};
use crate::sim::control::ControlLawSpec;
use crate::sim::design::spec::{CalibrateSpec, OptimizeSpec};
use crate::sim::design::sweep::SweepSpec;
use crate::sim::track::PsdComponent;
use crate::sim::track::catalogue::SpectrumName;

/// The study document (docs/model.md §4); every field is optional. Unknown fields are errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": 30000}}, "speeds_kmh": [40, 70, 100], "seed": 7}))]
pub struct StudyRequest {
    /// `{"preset": "metro-81-717", "overrides": {"body.mass": 30000}}` or a full parameter object.
    #[serde(default = "default_vehicle")]
    #[schema(value_type = Object)]
    pub vehicle: Value,
    /// Suspension variants to simulate (default both).
    #[serde(default = "default_variants")]
    pub variants: Vec<Variant>,
    /// Semi-active variants (docs/control.md): each entry adds one, the electromechanical car
    /// with its load resistance set by a control law at every step (time method only).
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        deserialize_with = "null_as_empty"
    )]
    pub control_laws: Vec<ControlLawSpec>,
    /// Running speeds, km/h (default 40, 50, …, 100).
    #[serde(default = "default_speeds")]
    pub speeds_kmh: Vec<f64>,
    /// Track input (default: the paper's random irregularity).
    #[serde(default)]
    pub track: TrackSpec,
    /// `time` (default, as the paper) or `spectral` (expected values from the transfer function).
    #[serde(default)]
    pub method: Method,
    /// Seed of the random irregularities; the same seed gives the same bytes.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Realizations per speed (C pooled by eq. 2, other indicators mean with min/max).
    #[serde(default = "default_realizations")]
    pub realizations: u32,
    /// Time step, s (default 0.001).
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Recorded samples per realization (default 32768 = 2^15).
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Simulated time before the record starts, s (default 5).
    #[serde(default = "default_warmup")]
    pub warmup_s: f64,
    /// Frequency band of the smoothness coefficient [f_n, f_v], Hz (default [0.5, 40]).
    #[serde(default = "default_band")]
    pub band_hz: [f64; 2],
    /// Permissible values (Table 1 defaults).
    #[serde(default)]
    pub limits: Limits,
    /// Design speed v_k, km/h (default 90).
    #[serde(default = "default_design_speed")]
    pub design_speed_kmh: f64,
    /// Sweep of vehicle and control-law parameters: every case (the Cartesian product of the
    /// values) runs at every speed and variant, as pieces of this one study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
    /// Optimisation of vehicle and control-law parameters (method `spectral` unless given,
    /// `time` with control laws): the best feasible point by Deb's rules, with every
    /// evaluation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimize: Option<OptimizeSpec>,
    /// Calibration of vehicle and control-law parameters to measured or published figures
    /// (least squares on relative deviations; method `spectral` unless given, `time` with
    /// control laws).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibrate: Option<CalibrateSpec>,
}

impl StudyRequest {
    /// Every variant the study runs, sorted as [`super::Study::variants`] sorts them: those
    /// of `variants`, then one per entry of `control_laws` (a validated request's names are
    /// all valid; another's that are not are left out).
    pub fn every_variant(&self) -> Vec<Variant> {
        let controlled = self
            .control_laws
            .iter()
            .filter_map(|law| ControlName::new(&law.name).ok())
            .map(Variant::Controlled);
        let mut out: Vec<Variant> = self.variants.iter().copied().chain(controlled).collect();
        out.sort();
        out.dedup();
        out
    }
}

/// Track input (docs/model.md §3), tagged by `kind`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TrackSpec {
    /// Random irregularity of eq. 5 by sliding summation (eq. 6–7).
    Random {
        /// S², mm² (default 13.01).
        #[serde(default = "default_variance")]
        variance_mm2: f64,
        /// Components of eq. 5 (default Table 2).
        #[serde(default = "default_components")]
        components: Vec<PsdComponent>,
        /// Number of weights 2M (default 9600, the paper's).
        #[serde(default = "default_weights")]
        weights: usize,
        /// Coherence γ of the right rail with the left (default 0: independent).
        #[serde(default)]
        coherence: f64,
        /// Mean irregularity η̄, mm (default 0).
        #[serde(default)]
        mean_mm: f64,
        /// PSD the spectral method uses: `ideal` (eq. 5, default) or `truncated` (the
        /// sliding-summation filter's, which the time method sees).
        #[serde(default)]
        spectral_psd: SpectralPsd,
        /// `paper-table-2` (eq. 5 with `variance_mm2` and `components`, the default) or a
        /// standard spectrum of `GET /v1/track-spectra` (`fra-1` … `fra-6`, `ore-b176-low`,
        /// `ore-b176-high`), which states its own level and its cross level: then
        /// `variance_mm2`, `components` and `coherence` do not apply.
        #[serde(default)]
        #[schema(example = "fra-4")]
        spectrum: SpectrumName,
    },
    /// A harmonic irregularity on both rails (in phase unless a phase is given).
    Harmonic {
        amplitude_m: f64,
        wavelength_m: f64,
        #[serde(default)]
        right_phase_rad: f64,
    },
    /// An isolated 1 − cos bump on both rails.
    Bump {
        height_m: f64,
        length_m: f64,
        /// Where the bump starts, m along the track (default: under the leading wheelset at
        /// the start of the record).
        #[serde(default)]
        start_m: Option<f64>,
    },
    /// A measured profile: samples at `spacing_m`, linearly interpolated.
    Measured {
        spacing_m: f64,
        left_m: Vec<f64>,
        right_m: Vec<f64>,
        /// Position of the leading wheelset at the start of the warm-up, m from the first
        /// sample (default 2(l + a): the last wheelset on the first sample).
        #[serde(default)]
        start_m: Option<f64>,
    },
}

impl Default for TrackSpec {
    fn default() -> Self {
        TrackSpec::Random {
            variance_mm2: default_variance(),
            components: default_components(),
            weights: default_weights(),
            coherence: 0.0,
            mean_mm: 0.0,
            spectral_psd: SpectralPsd::Ideal,
            spectrum: SpectrumName::PaperTable2,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpectralPsd {
    #[default]
    Ideal,
    Truncated,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    #[default]
    Time,
    Spectral,
}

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

fn default_vehicle() -> Value {
    serde_json::json!({"preset": "metro-81-717"})
}
fn default_variants() -> Vec<Variant> {
    Variant::ALL.to_vec()
}
fn default_speeds() -> Vec<f64> {
    (4..=10).map(|k| 10.0 * k as f64).collect()
}
/// `null` for a list is the list left out (the OpenAPI document says the field is nullable).
fn null_as_empty<'de, D, T>(deserializer: D) -> Result<Vec<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    Ok(Option::<Vec<T>>::deserialize(deserializer)?.unwrap_or_default())
}

fn default_seed() -> u64 {
    1
}
fn default_realizations() -> u32 {
    1
}
fn default_dt() -> f64 {
    0.001
}
fn default_samples() -> usize {
    32768
}
fn default_warmup() -> f64 {
    5.0
}
fn default_band() -> [f64; 2] {
    [0.5, 40.0]
}
fn default_design_speed() -> f64 {
    90.0
}
pub(super) fn default_variance() -> f64 {
    13.01
}
pub(super) fn default_components() -> Vec<PsdComponent> {
    crate::sim::track::TrackPsd::paper().components
}
fn default_weights() -> usize {
    9600
}
