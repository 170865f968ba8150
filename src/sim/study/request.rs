//! The study document as a user writes it (docs/model.md §4): every field optional, `{}` is
//! the paper's study. A plain serde type, and the OpenAPI schema of `POST /v1/studies`; what
//! its values may be is decided by `check`, not here.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::sim::car::vehicle::{ControlName, DEFAULT_PRESET, Variant};
use crate::sim::control::ControlLawSpec;
use crate::sim::indicators::Limits;
use crate::sim::study::design::spec::{CalibrateSpec, OptimizeSpec};
use crate::sim::study::design::sweep::SweepSpec;
use crate::sim::study::load::LoadCaseSpec;
use crate::sim::study::route::RouteSpec;
use crate::sim::track::spec::TrackSpec;

/// The study document (docs/model.md §4); every field is optional. Unknown fields are errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": 30000}}, "speeds_kmh": [40, 70, 100], "seed": 7}))]
pub struct StudyRequest {
    /// The car: a preset with numbers replaced by dotted path (`{"preset": "metro-81-717",
    /// "overrides": {"body.mass": 30000}}`; `preset` defaults to metro-81-717, so `{}` is the
    /// paper's car), or a full parameter object (`GET /v1/presets/metro-81-717` is one).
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
    /// Load cases (docs/study.md, "Load cases"): `tare` (the car as given, the default),
    /// `normal`, `exceptional` (EN 15663's payloads of the car's seats and standing area), or
    /// `{"name", "payload_kg"}`; every variant and speed runs once per case, each piece
    /// labelled with its `load_case`. Plain studies only (not a sweep, an optimisation or a
    /// calibration).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_cases: Option<Vec<LoadCaseSpec>>,
    /// Running speeds, km/h (default 40, 50, …, 100). Not with a `route`, whose speed the
    /// route gives (a route study's stored request holds `[]`).
    #[serde(default = "default_speeds")]
    pub speeds_kmh: Vec<f64>,
    /// A metro line's run instead of `speeds_kmh` (docs/routes.md): generated from
    /// `stations_m`, `line_speed_kmh`, `acceleration_m_s2`, `braking_m_s2` and `dwell_s`, or
    /// given as a `profile` of `{"t_s", "speed_kmh"}` points; `trips_per_day` optional. One
    /// piece per variant over the whole run (time method only; `warmup_s` defaults to 0, and
    /// the record is the running time: `samples` is the route's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub route: Option<RouteSpec>,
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
    /// The `samples` a route study's document wrote (a resubmitted stored request holds the
    /// route's own): checked against the route's count, never stored or shown.
    #[serde(skip)]
    #[schema(ignore)]
    pub route_samples: Option<usize>,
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

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    #[default]
    Time,
    Spectral,
}

fn default_vehicle() -> Value {
    serde_json::json!({ "preset": DEFAULT_PRESET })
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
