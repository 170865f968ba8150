//! A study: one JSON document, the same for the command line and the service (docs/model.md §4;
//! `metrodyn run --print-defaults` writes it out with every default).
//!
//! `StudyRequest` is what a user writes (every field optional, `{}` is the paper's study);
//! `Study` is the validated, resolved form that can only hold usable values. A study splits
//! into independent pieces (one speed × variant) so callers can run them in parallel.

pub mod strict;

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::sim::car::vehicle::{Variant, VehicleParams};
use crate::sim::design::spec::{CalibrateSpec, Design, OptimizeSpec};
use crate::sim::design::sweep::{Case, SweepSpec};
use crate::sim::error::{InputError, non_negative, positive};
use crate::sim::methods::grid::RunGrid;
use crate::sim::track::PsdComponent;
use crate::sim::track::catalogue::SpectrumName;

/// Upper bound on the time steps a study may ask for (speeds × variants × realizations ×
/// (warm-up + record)): about a minute of CPU on one core, so no request can occupy the
/// workers for hours.
pub const MAX_TOTAL_STEPS: u64 = 60_000_000;
pub const MAX_SPEEDS: usize = 50;
/// Range of running speeds, km/h.
pub const SPEED_RANGE_KMH: (f64, f64) = (1.0, 400.0);
/// Range of the time step, s (the wheelset modes near 45 Hz need dt ≤ 0.01 s).
pub const DT_RANGE_S: (f64, f64) = (1e-5, 0.01);
pub const MAX_WARMUP_S: f64 = 120.0;
pub const MAX_COMPONENTS: usize = 16;
pub const MAX_REALIZATIONS: u32 = 200;
pub const MAX_SAMPLES: usize = 1 << 21;
pub const MIN_SAMPLES: usize = 1024;
pub const MAX_WEIGHTS: usize = 1 << 20;
pub const MAX_PROFILE_POINTS: usize = 1 << 21;
/// Largest track irregularity, m: a harmonic amplitude, a bump height, a measured sample.
/// 100 mm is far beyond any track a car runs on (a mean σ of a few mm is typical); beyond
/// it the linear model says nothing, and near 1e150 its squares overflow floating point.
pub const MAX_IRREGULARITY_M: f64 = 0.1;
/// Largest variance S² of the random track, mm² (σ = 100 mm, the same bound).
pub const MAX_VARIANCE_MM2: f64 = 1e4;
/// Largest |mean irregularity| η̄, mm.
pub const MAX_MEAN_MM: f64 = 100.0;
/// Longest wavelength, bump length or sample spacing, m.
pub const MAX_TRACK_LENGTH_M: f64 = 1e4;
/// Largest |start| of a bump or a measured profile, m along the track (1000 km).
pub const MAX_START_M: f64 = 1e6;
/// Range of α_j and ω_j of eq. 5, rad/m (Table 2's lie within 0.0018–1; 1000 rad/m is a
/// 6 mm wavelength, below the contact patch).
pub const MIN_ALPHA_RAD_M: f64 = 1e-5;
pub const MAX_WAVENUMBER_RAD_M: f64 = 1e3;
/// Upper bound on the pieces of one study (sweep cases × speeds × variants): each is stored
/// and queued, and the service's queue holds 2000 pieces by default.
pub const MAX_PIECES: usize = 5000;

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
    /// Sweep of vehicle parameters: every case (the Cartesian product of the values) runs at
    /// every speed and variant, as pieces of this one study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
    /// Optimisation of vehicle parameters (method `spectral` unless given): the best feasible
    /// point by Deb's rules, with every evaluation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimize: Option<OptimizeSpec>,
    /// Calibration of vehicle parameters to measured or published figures (least squares on
    /// relative deviations; method `spectral` unless given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibrate: Option<CalibrateSpec>,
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
fn default_variance() -> f64 {
    13.01
}
fn default_components() -> Vec<PsdComponent> {
    crate::sim::track::TrackPsd::paper().components
}
fn default_weights() -> usize {
    9600
}

/// One independent unit of work: a speed and a variant (of a sweep case).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PieceSpec {
    pub index: usize,
    pub speed_kmh: f64,
    pub variant: Variant,
    /// The sweep case, when the study sweeps parameters.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<usize>,
    /// The start of an optimisation or calibration (its piece runs one search).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<usize>,
}

/// A validated study: every value usable, defaults filled in.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// The request with every default filled in (what is stored and echoed back).
    pub request: StudyRequest,
    pub vehicle: VehicleParams,
    /// Speeds sorted ascending, km/h.
    pub speeds_kmh: Vec<f64>,
    pub variants: Vec<Variant>,
    /// The sweep's cases (empty without a sweep), each with its validated vehicle.
    pub cases: Vec<(Case, VehicleParams)>,
    /// An optimisation or calibration.
    pub design: Option<Design>,
}

/// Parse and validate a study document; errors name the field (`speeds_kmh[2]`).
pub fn parse_study(json: &[u8]) -> Result<Study, InputError> {
    // Every key once: the API (which answers 400 before it gets here) and the CLI agree.
    let mut value = crate::sim::study::strict::parse(json)?;
    objects_where_expected(&value, "")?;
    default_track_kind(&mut value);
    known_spectrum(&value)?;
    default_design_method(&mut value);
    let request: StudyRequest = serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." { String::new() } else { path };
        InputError::new(field, e.into_inner().to_string())
    })?;
    Study::new(request)
}

/// An optimisation or calibration evaluates many points: the spectral method unless the
/// document names one.
fn default_design_method(value: &mut Value) {
    if let Some(doc) = value.as_object_mut()
        && (doc.contains_key("optimize") || doc.contains_key("calibrate"))
    {
        doc.entry("method")
            .or_insert_with(|| Value::String("spectral".into()));
    }
}

/// The lists of the document (paths without their `[k]` indices); everywhere else an array
/// is refused, because serde would read it as a struct field by field
/// (`[{"preset": …}, ["spring"], [60]]` as a whole study).
const LISTS: [&str; 13] = [
    "speeds_kmh",
    "variants",
    "band_hz",
    "track.components",
    "track.left_m",
    "track.right_m",
    "sweep.parameters",
    "sweep.parameters.values",
    "optimize.parameters",
    "optimize.speeds_kmh",
    "optimize.subject_to",
    "calibrate.parameters",
    "calibrate.targets",
];

/// `sweep.parameters[1].values` → `sweep.parameters.values`.
fn without_indices(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut depth = 0;
    for c in path.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

fn objects_where_expected(value: &Value, path: &str) -> Result<(), InputError> {
    let join = |key: &str| match path {
        "" => key.to_string(),
        _ => format!("{path}.{key}"),
    };
    match value {
        Value::Array(items) if LISTS.contains(&without_indices(path).as_str()) => {
            // Paths are spelled only for elements that need one: a measured profile has
            // millions of numbers.
            for (k, item) in items.iter().enumerate() {
                match item {
                    Value::Array(_) => {
                        return Err(InputError::new(
                            format!("{path}[{k}]"),
                            "must not be a list",
                        ));
                    }
                    Value::Object(_) => objects_where_expected(item, &format!("{path}[{k}]"))?,
                    _ => {}
                }
            }
            Ok(())
        }
        Value::Array(_) if path.is_empty() => Err(InputError::new(
            "",
            "a study is a JSON object ({} is the paper's study), not a list",
        )),
        Value::Array(_) => Err(InputError::new(
            path,
            "must be an object or a value, not a list",
        )),
        Value::Object(map) => map
            .iter()
            // Free-form provenance of a full parameter object.
            .filter(|(key, _)| !(path == "vehicle" && matches!(key.as_str(), "sources" | "fit")))
            .try_for_each(|(key, item)| objects_where_expected(item, &join(key))),
        _ if path.is_empty() => Err(InputError::new(
            "",
            "a study is a JSON object ({} is the paper's study)",
        )),
        _ => Ok(()),
    }
}

/// `track.spectrum` checked before serde reads the tagged track, whose errors lose the path.
fn known_spectrum(value: &Value) -> Result<(), InputError> {
    let Some(name) = value.pointer("/track/spectrum") else {
        return Ok(());
    };
    let known = SpectrumName::ALL.map(SpectrumName::as_str);
    match name.as_str() {
        Some(n) if known.contains(&n) => Ok(()),
        _ => Err(InputError::new(
            "track.spectrum",
            format!("{name} is not a spectrum; known: {}", known.join(", ")),
        )),
    }
}

/// `"track": {"variance_mm2": 10}` means the random track: `kind` may be left out.
fn default_track_kind(value: &mut Value) {
    if let Some(track) = value.get_mut("track").and_then(Value::as_object_mut) {
        track
            .entry("kind")
            .or_insert_with(|| Value::String("random".into()));
    }
}

impl Study {
    pub fn new(request: StudyRequest) -> Result<Study, InputError> {
        let vehicle = resolve_vehicle(&request.vehicle).map_err(|e| e.within("vehicle"))?;
        let variants = validate_variants(&request.variants)?;
        let speeds_kmh = validate_speeds(&request.speeds_kmh)?;
        validate_run(&request)?;
        validate_track(&request.track).map_err(|e| e.within("track"))?;
        validate_limits(&request.limits).map_err(|e| e.within("limits"))?;
        positive("design_speed_kmh", request.design_speed_kmh)?;
        let cases = match &request.sweep {
            Some(sweep) => sweep_cases(sweep, &vehicle)?,
            None => Vec::new(),
        };
        let design = design_of(&request, &vehicle, &speeds_kmh)?;
        let study = Study {
            request,
            vehicle,
            speeds_kmh,
            variants,
            cases,
            design,
        };
        study.check_pieces()?;
        study.check_work()?;
        study.check_method()?;
        check_measured_length(&study)?;
        Ok(study)
    }

    /// The time grid of a run at `speed_kmh`.
    pub fn grid(&self, speed_kmh: f64) -> RunGrid {
        let r = &self.request;
        RunGrid::new(r.dt_s, r.warmup_s, r.samples, speed_kmh)
    }

    /// Band of the smoothness coefficient [f_n, f_v], Hz.
    pub fn band(&self) -> (f64, f64) {
        (self.request.band_hz[0], self.request.band_hz[1])
    }

    /// The pieces, case-major then speed-major: piece `k` of a case is speed
    /// `k / n_variants`, variant `k % n_variants`; a sweep repeats that for every case.
    pub fn pieces(&self) -> Vec<PieceSpec> {
        if let Some(d) = &self.design {
            let top = *d.speeds_kmh.last().expect("design speeds are validated");
            return (0..d.starts)
                .map(|k| PieceSpec {
                    index: k,
                    speed_kmh: top,
                    variant: d.variant,
                    case: None,
                    start: Some(k),
                })
                .collect();
        }
        let cases: Vec<Option<usize>> = if self.cases.is_empty() {
            vec![None]
        } else {
            (0..self.cases.len()).map(Some).collect()
        };
        let mut out = Vec::new();
        for case in cases {
            for &speed_kmh in &self.speeds_kmh {
                for &variant in &self.variants {
                    out.push(PieceSpec {
                        index: out.len(),
                        speed_kmh,
                        variant,
                        case,
                        start: None,
                    });
                }
            }
        }
        out
    }

    /// Pieces of one case (of the whole study without a sweep).
    pub fn pieces_per_case(&self) -> usize {
        self.speeds_kmh.len() * self.variants.len()
    }

    /// The plain study of sweep case `case`: its vehicle, no sweep. A swept piece is the
    /// piece of this study, so it equals, number for number, the study with the case's
    /// overrides written by hand.
    pub fn case_study(&self, case: usize) -> Study {
        let mut request = self.request.clone();
        request.sweep = None;
        Study {
            request,
            vehicle: self.cases[case].1.clone(),
            speeds_kmh: self.speeds_kmh.clone(),
            variants: self.variants.clone(),
            cases: Vec::new(),
            design: None,
        }
    }

    fn check_pieces(&self) -> Result<(), InputError> {
        let n = self.cases.len().max(1) * self.pieces_per_case();
        if n > MAX_PIECES {
            return Err(InputError::new(
                if self.cases.is_empty() {
                    "speeds_kmh"
                } else {
                    "sweep"
                },
                format!(
                    "the study has {n} pieces (cases × speeds × variants); at most {MAX_PIECES} \
                     are accepted"
                ),
            ));
        }
        Ok(())
    }

    /// Time steps one realization of one piece takes (warm-up + record).
    pub fn steps_per_run(&self) -> u64 {
        let r = &self.request;
        (r.warmup_s / r.dt_s).ceil() as u64 + r.samples as u64
    }

    /// Time steps the whole study asks for (the time method; the spectral one is far cheaper).
    pub fn total_steps(&self) -> u64 {
        let pieces = match &self.design {
            // Every evaluation runs the design speeds; each start runs its best point again.
            Some(d) => ((d.max_evaluations + d.starts) * d.speeds_kmh.len()) as u64,
            None => (self.cases.len().max(1) * self.pieces_per_case()) as u64,
        };
        pieces * self.request.realizations as u64 * self.steps_per_run()
    }

    fn check_method(&self) -> Result<(), InputError> {
        let random = matches!(self.request.track, TrackSpec::Random { .. });
        if self.request.method == Method::Spectral && !random {
            return Err(InputError::new(
                "method",
                "the spectral method needs the random track (`track.kind` = `random`)",
            ));
        }
        Ok(())
    }

    fn check_work(&self) -> Result<(), InputError> {
        let total = self.total_steps();
        if self.request.method == Method::Time && total > MAX_TOTAL_STEPS {
            return Err(InputError::new(
                "realizations",
                format!(
                    "the study asks for {total} time steps (speeds × variants × realizations × \
                     (warm-up + samples)); at most {MAX_TOTAL_STEPS} are accepted"
                ),
            ));
        }
        Ok(())
    }
}

/// Version of the stored form of a study ([`Study::to_stored`]). Version 1, the request
/// alone with its defaults filled in, is what was stored before issue 9; it still reads.
pub const STORED_FORMAT: u32 = 2;

/// The stored form: the validated study, typed, so that reading it back validates nothing
/// and resolves no preset.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Stored {
    format: u32,
    request: StudyRequest,
    vehicle: VehicleParams,
    speeds_kmh: Vec<f64>,
    variants: Vec<Variant>,
}

impl Study {
    /// The study as stored (format [`STORED_FORMAT`]): parsed and validated once, on submission.
    pub fn to_stored(&self) -> String {
        let stored = Stored {
            format: STORED_FORMAT,
            request: self.request.clone(),
            vehicle: self.vehicle.clone(),
            speeds_kmh: self.speeds_kmh.clone(),
            variants: self.variants.clone(),
        };
        serde_json::to_string(&stored).expect("a study serializes")
    }

    /// A study read back from [`Study::to_stored`]'s text, or from a request stored in the
    /// format of before (version 1), which is validated again as on submission.
    pub fn from_stored(text: &str) -> Result<Study, InputError> {
        match stored_format(text)? {
            None => parse_study(text.as_bytes()),
            Some(STORED_FORMAT) => {
                let s: Stored = serde_json::from_str(text)
                    .map_err(|e| InputError::new("", format!("stored study: {e}")))?;
                // The cases are not stored: expanding them is cheap and cannot fail for a
                // sweep that was valid when stored.
                let cases = match &s.request.sweep {
                    Some(sweep) => sweep_cases(sweep, &s.vehicle)?,
                    None => Vec::new(),
                };
                let design = design_of(&s.request, &s.vehicle, &s.speeds_kmh)?;
                Ok(Study {
                    request: s.request,
                    vehicle: s.vehicle,
                    speeds_kmh: s.speeds_kmh,
                    variants: s.variants,
                    cases,
                    design,
                })
            }
            Some(other) => Err(InputError::new(
                "format",
                format!("stored study format {other} is newer than this version reads"),
            )),
        }
    }

    /// The request of a stored study, either format, without validating it again.
    pub fn request_from_stored(text: &str) -> Result<StudyRequest, InputError> {
        let bad = |e: serde_json::Error| InputError::new("", format!("stored study: {e}"));
        match stored_format(text)? {
            None => serde_json::from_str(text).map_err(bad),
            Some(_) => Ok(serde_json::from_str::<Stored>(text).map_err(bad)?.request),
        }
    }
}

/// The `format` of a stored study; None for version 1 (a bare request, which has no such
/// field: requests deny unknown fields).
fn stored_format(text: &str) -> Result<Option<u32>, InputError> {
    #[derive(Deserialize)]
    struct Probe {
        format: Option<u32>,
    }
    serde_json::from_str::<Probe>(text)
        .map(|p| p.format)
        .map_err(|e| InputError::new("", format!("stored study: {e}")))
}

/// Check that a measured profile covers warm-up, record and wheelbase at every speed.
fn check_measured_length(study: &Study) -> Result<(), InputError> {
    let TrackSpec::Measured {
        spacing_m,
        left_m,
        start_m,
        ..
    } = &study.request.track
    else {
        return Ok(());
    };
    let g = &study.vehicle.geometry;
    let wheelbase = 2.0 * (g.l + g.a);
    let start = start_m.unwrap_or(wheelbase);
    if start < wheelbase {
        return Err(InputError::new(
            "track.start_m",
            format!(
                "{start} m puts the last wheelset before the first sample; at least {wheelbase} m"
            ),
        ));
    }
    let length = spacing_m * (left_m.len() - 1) as f64;
    let fastest = study.speeds_kmh.iter().copied().fold(0.0, f64::max);
    let grid = study.grid(fastest);
    let needed = start + grid.v * grid.dt * grid.steps() as f64;
    if needed > length {
        return Err(InputError::new(
            "track.left_m",
            format!(
                "the profile is {length:.1} m long; warm-up, record and wheelbase at {fastest} km/h \
                 need {needed:.1} m ({} samples at {spacing_m} m)",
                (needed / spacing_m).ceil() as usize + 1
            ),
        ));
    }
    Ok(())
}

/// The cases of a sweep with the vehicle of each, every one validated (a combination of
/// values can be invalid where each value alone is not, e.g. a wheelbase longer than l).
fn sweep_cases(
    sweep: &SweepSpec,
    vehicle: &VehicleParams,
) -> Result<Vec<(Case, VehicleParams)>, InputError> {
    let cases = crate::sim::design::sweep::expand(sweep, vehicle).map_err(|e| e.within("sweep"))?;
    cases
        .into_iter()
        .map(|case| {
            let v = case.apply(vehicle).map_err(|e| {
                let values: Vec<String> = case
                    .parameters
                    .iter()
                    .map(|(p, v)| format!("{p} = {v}"))
                    .collect();
                InputError::new(
                    "sweep",
                    format!(
                        "the case {} is not a valid car: {}",
                        values.join(", "),
                        e.reason
                    ),
                )
            })?;
            Ok((case, v))
        })
        .collect()
}

fn design_of(
    request: &StudyRequest,
    vehicle: &VehicleParams,
    speeds: &[f64],
) -> Result<Option<Design>, InputError> {
    use crate::sim::design::spec::{calibrate_design, optimize_design};
    let given = [
        request.sweep.is_some(),
        request.optimize.is_some(),
        request.calibrate.is_some(),
    ];
    if given.iter().filter(|g| **g).count() > 1 {
        return Err(InputError::new(
            if request.calibrate.is_some() {
                "calibrate"
            } else {
                "optimize"
            },
            "a study is at most one of a sweep, an optimisation and a calibration",
        ));
    }
    if let Some(o) = &request.optimize {
        return optimize_design(o, vehicle, speeds)
            .map(Some)
            .map_err(|e| e.within("optimize"));
    }
    if let Some(c) = &request.calibrate {
        return calibrate_design(c, vehicle)
            .map(Some)
            .map_err(|e| e.within("calibrate"));
    }
    Ok(None)
}

fn resolve_vehicle(v: &Value) -> Result<VehicleParams, InputError> {
    let obj = v
        .as_object()
        .ok_or_else(|| InputError::new("", "must be an object: {\"preset\": …} or parameters"))?;
    if let Some(name) = obj.get("preset") {
        if let Some(extra) = obj.keys().find(|k| *k != "preset" && *k != "overrides") {
            return Err(InputError::new(
                extra.as_str(),
                "unknown field; a preset takes only `preset` and `overrides`",
            ));
        }
        let name = name
            .as_str()
            .ok_or_else(|| InputError::new("preset", "must be a string"))?;
        let empty = serde_json::Map::new();
        let overrides = match obj.get("overrides") {
            None => &empty,
            Some(Value::Object(m)) => m,
            Some(_) => return Err(InputError::new("overrides", "must be an object")),
        };
        return VehicleParams::from_preset(name, overrides);
    }
    let params: VehicleParams = serde_path_to_error::deserialize(v.clone())
        .map_err(|e| InputError::new(e.path().to_string(), e.into_inner().to_string()))?;
    params.validate()?;
    Ok(params)
}

fn validate_variants(variants: &[Variant]) -> Result<Vec<Variant>, InputError> {
    if variants.is_empty() {
        return Err(InputError::new(
            "variants",
            "must name at least one variant",
        ));
    }
    let mut out = variants.to_vec();
    out.sort();
    out.dedup();
    if out.len() != variants.len() {
        return Err(InputError::new("variants", "names a variant twice"));
    }
    Ok(out)
}

fn validate_speeds(speeds: &[f64]) -> Result<Vec<f64>, InputError> {
    if speeds.is_empty() {
        return Err(InputError::new(
            "speeds_kmh",
            "must list at least one speed",
        ));
    }
    if speeds.len() > MAX_SPEEDS {
        return Err(InputError::new(
            "speeds_kmh",
            format!("lists {} speeds; at most {MAX_SPEEDS}", speeds.len()),
        ));
    }
    for (k, &v) in speeds.iter().enumerate() {
        let field = format!("speeds_kmh[{k}]");
        positive(&field, v)?;
        let (lo, hi) = SPEED_RANGE_KMH;
        if !(lo..=hi).contains(&v) {
            return Err(InputError::new(
                field,
                format!("{v} km/h is outside {lo}–{hi} km/h"),
            ));
        }
    }
    let mut sorted = speeds.to_vec();
    sorted.sort_by(f64::total_cmp);
    if sorted.windows(2).any(|w| w[0] == w[1]) {
        return Err(InputError::new("speeds_kmh", "lists a speed twice"));
    }
    Ok(sorted)
}

fn validate_run(r: &StudyRequest) -> Result<(), InputError> {
    positive("dt_s", r.dt_s)?;
    let (lo, hi) = DT_RANGE_S;
    if !(lo..=hi).contains(&r.dt_s) {
        return Err(InputError::new(
            "dt_s",
            format!(
                "{} s is outside {lo:e}–{hi} s (the wheelset modes near 45 Hz need dt ≤ {hi} s)",
                r.dt_s
            ),
        ));
    }
    if !(MIN_SAMPLES..=MAX_SAMPLES).contains(&r.samples) {
        return Err(InputError::new(
            "samples",
            format!("{} is outside {MIN_SAMPLES}–{MAX_SAMPLES}", r.samples),
        ));
    }
    non_negative("warmup_s", r.warmup_s)?;
    if r.warmup_s > MAX_WARMUP_S {
        return Err(InputError::new(
            "warmup_s",
            format!("{} s is more than {MAX_WARMUP_S} s", r.warmup_s),
        ));
    }
    if r.realizations == 0 || r.realizations > MAX_REALIZATIONS {
        return Err(InputError::new(
            "realizations",
            format!("{} is outside 1–{MAX_REALIZATIONS}", r.realizations),
        ));
    }
    validate_band(r)
}

fn validate_band(r: &StudyRequest) -> Result<(), InputError> {
    let [lo, hi] = r.band_hz;
    non_negative("band_hz[0]", lo)?;
    positive("band_hz[1]", hi)?;
    let nyquist = 0.5 / r.dt_s;
    if lo >= hi {
        return Err(InputError::new(
            "band_hz",
            format!("[{lo}, {hi}] is empty: f_n must be below f_v"),
        ));
    }
    if hi > nyquist {
        return Err(InputError::new(
            "band_hz[1]",
            format!("{hi} Hz is above the Nyquist frequency {nyquist} Hz of dt_s"),
        ));
    }
    Ok(())
}

fn validate_track(t: &TrackSpec) -> Result<(), InputError> {
    match t {
        TrackSpec::Random {
            variance_mm2,
            components,
            weights,
            coherence,
            mean_mm,
            spectrum,
            ..
        } => {
            validate_random(*variance_mm2, components, *weights, *coherence, *mean_mm)?;
            validate_spectrum(*spectrum, *variance_mm2, components, *coherence)
        }
        TrackSpec::Harmonic {
            amplitude_m,
            wavelength_m,
            right_phase_rad,
        } => {
            within("amplitude_m", *amplitude_m, 0.0, MAX_IRREGULARITY_M, "m")?;
            positive("wavelength_m", *wavelength_m)?;
            within("wavelength_m", *wavelength_m, 0.0, MAX_TRACK_LENGTH_M, "m")?;
            let turn = std::f64::consts::TAU;
            within("right_phase_rad", *right_phase_rad, -turn, turn, "rad")
        }
        TrackSpec::Bump {
            height_m,
            length_m,
            start_m,
        } => {
            let h = MAX_IRREGULARITY_M;
            within("height_m", *height_m, -h, h, "m")?;
            positive("length_m", *length_m)?;
            within("length_m", *length_m, 0.0, MAX_TRACK_LENGTH_M, "m")?;
            validate_start(*start_m)
        }
        TrackSpec::Measured {
            spacing_m,
            left_m,
            right_m,
            start_m,
        } => validate_measured(*spacing_m, left_m, right_m, *start_m),
    }
}

/// A standard spectrum states its level and its cross level: the paper's parameters given
/// beside it would be silently ignored, so they are refused.
fn validate_spectrum(
    spectrum: SpectrumName,
    variance_mm2: f64,
    components: &[PsdComponent],
    coherence: f64,
) -> Result<(), InputError> {
    if spectrum.standard().is_none() {
        return Ok(());
    }
    let why = |field: &str| {
        Err(InputError::new(
            field,
            format!(
                "applies to spectrum paper-table-2 only; {} states its own (leave it out)",
                spectrum.as_str()
            ),
        ))
    };
    if variance_mm2 != default_variance() {
        return why("variance_mm2");
    }
    if components != default_components().as_slice() {
        return why("components");
    }
    if coherence != 0.0 {
        return why("coherence");
    }
    Ok(())
}

fn validate_random(
    variance_mm2: f64,
    components: &[PsdComponent],
    weights: usize,
    coherence: f64,
    mean_mm: f64,
) -> Result<(), InputError> {
    within("variance_mm2", variance_mm2, 0.0, MAX_VARIANCE_MM2, "mm²")?;
    within("mean_mm", mean_mm, -MAX_MEAN_MM, MAX_MEAN_MM, "mm")?;
    if components.is_empty() || components.len() > MAX_COMPONENTS {
        return Err(InputError::new(
            "components",
            format!("must list 1–{MAX_COMPONENTS} components"),
        ));
    }
    for (k, c) in components.iter().enumerate() {
        let f = |name: &str| format!("components[{k}].{name}");
        let top = MAX_WAVENUMBER_RAD_M;
        within(
            &f("alpha_rad_m"),
            c.alpha_rad_m,
            MIN_ALPHA_RAD_M,
            top,
            "rad/m",
        )?;
        within(&f("omega_rad_m"), c.omega_rad_m, 0.0, top, "rad/m")?;
        within(&f("a"), c.a, 0.0, 1.0, "")?;
    }
    let sum: f64 = components.iter().map(|c| c.a).sum();
    if (sum - 1.0).abs() > 1e-6 {
        return Err(InputError::new(
            "components",
            format!("the shares a_j must add up to 1 (so that ∫G dω = S²), they add up to {sum}"),
        ));
    }
    if weights < 2 || !weights.is_multiple_of(2) || weights > MAX_WEIGHTS {
        return Err(InputError::new(
            "weights",
            format!("2M = {weights} must be even and within 2–{MAX_WEIGHTS}"),
        ));
    }
    if !(0.0..=1.0).contains(&coherence) {
        return Err(InputError::new(
            "coherence",
            format!("{coherence} is outside 0–1"),
        ));
    }
    Ok(())
}

fn validate_measured(
    spacing_m: f64,
    left: &[f64],
    right: &[f64],
    start_m: Option<f64>,
) -> Result<(), InputError> {
    positive("spacing_m", spacing_m)?;
    within("spacing_m", spacing_m, 0.0, MAX_TRACK_LENGTH_M, "m")?;
    if left.len() < 2 || left.len() > MAX_PROFILE_POINTS {
        return Err(InputError::new(
            "left_m",
            format!(
                "has {} samples; 2–{MAX_PROFILE_POINTS} are accepted",
                left.len()
            ),
        ));
    }
    if right.len() != left.len() {
        return Err(InputError::new(
            "right_m",
            format!(
                "has {} samples, left_m has {}: they must match",
                right.len(),
                left.len()
            ),
        ));
    }
    let h = MAX_IRREGULARITY_M;
    for (name, rail) in [("left_m", left), ("right_m", right)] {
        if let Some(k) = rail.iter().position(|x| !(-h..=h).contains(x)) {
            within(&format!("{name}[{k}]"), rail[k], -h, h, "m")?;
        }
    }
    validate_start(start_m)
}

fn validate_start(start_m: Option<f64>) -> Result<(), InputError> {
    start_m.map_or(Ok(()), |s| {
        within("start_m", s, -MAX_START_M, MAX_START_M, "m")
    })
}

fn validate_limits(l: &Limits) -> Result<(), InputError> {
    for (field, v) in [
        ("smoothness", l.smoothness),
        ("acceleration_g", l.acceleration_g),
        ("kdc", l.kdc),
        ("kdb", l.kdb),
        ("coupler_m", l.coupler_m),
        ("wheel_unloading", l.wheel_unloading),
    ] {
        positive(field, v)?;
    }
    Ok(())
}

/// `v` within [lo, hi] (`unit` for the message); NaN is never within.
fn within(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), InputError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        // 1e150 rather than its 151 digits.
        let got = if v.abs() >= 1e9 {
            format!("{v:e}")
        } else {
            format!("{v}")
        };
        Err(InputError::new(
            field,
            format!("must be a finite number within {lo}–{hi}{unit}, got {got}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::run_piece;

    fn parse(doc: &str) -> Result<Study, InputError> {
        parse_study(doc.as_bytes())
    }

    #[test]
    fn the_empty_study_is_the_papers() {
        let s = parse("{}").unwrap();
        assert_eq!(s.speeds_kmh, [40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0]);
        assert_eq!(s.variants, Variant::ALL);
        assert_eq!((s.request.dt_s, s.request.samples), (0.001, 32768));
        assert_eq!(s.request.limits, Limits::default());
        assert_eq!(s.request.design_speed_kmh, 90.0);
        assert_eq!(s.pieces().len(), 14);
        let TrackSpec::Random {
            variance_mm2,
            weights,
            components,
            ..
        } = &s.request.track
        else {
            panic!("default track is random")
        };
        assert_eq!(
            (*variance_mm2, *weights, components.len()),
            (13.01, 9600, 4)
        );
    }

    #[test]
    fn errors_name_the_field() {
        let cases = [
            (r#"{"speeds_kmh":[40,-1]}"#, "speeds_kmh[1]"),
            (r#"{"speeds_kmh":[40,40]}"#, "speeds_kmh"),
            (r#"{"variants":["hydraulic"]}"#, "variants[0]"),
            (r#"{"variants":[]}"#, "variants"),
            (r#"{"dt_s":0}"#, "dt_s"),
            (r#"{"warmup_s":1e9}"#, "warmup_s"),
            (r#"{"band_hz":[10,5]}"#, "band_hz"),
            (r#"{"band_hz":[0.5,900]}"#, "band_hz[1]"),
            (r#"{"track":{"coherence":2}}"#, "track.coherence"),
            (r#"{"track":{"weights":9601}}"#, "track.weights"),
            (
                r#"{"track":{"components":[{"alpha_rad_m":1,"omega_rad_m":0,"a":0.5}]}}"#,
                "track.components",
            ),
            (
                r#"{"track":{"kind":"bump","height_m":0.01,"length_m":-2}}"#,
                "track.length_m",
            ),
            (r#"{"track":{"kind":"wavy"}}"#, "track"),
            (r#"{"limits":{"kdb":0}}"#, "limits.kdb"),
            (r#"{"limits":{"kdx":1}}"#, "limits"),
            (r#"{"realizations":100000}"#, "realizations"),
            (r#"{"realizations":200,"samples":2000000}"#, "realizations"),
            (
                r#"{"vehicle":{"preset":"metro-81-717","extra":1}}"#,
                "vehicle.extra",
            ),
            (r#"{"vehicle":{"preset":"tram"}}"#, "vehicle.preset"),
            (
                r#"{"method":"spectral","track":{"kind":"harmonic","amplitude_m":0.001,"wavelength_m":10}}"#,
                "method",
            ),
        ];
        for (doc, field) in cases {
            let err = parse(doc).expect_err(doc);
            assert!(err.field.starts_with(field), "{doc}: {err:?}");
        }
    }

    #[test]
    fn a_full_parameter_object_is_a_vehicle() {
        let p = VehicleParams::preset("metro-81-717").unwrap();
        let doc = serde_json::json!({"vehicle": p, "speeds_kmh": [60]});
        let s = parse(&doc.to_string()).unwrap();
        assert_eq!(s.vehicle, p);
        let mut bad = serde_json::to_value(&p).unwrap();
        bad["bogie"]["mass"] = serde_json::json!(f64::MIN_POSITIVE * 0.0);
        let err = parse(&serde_json::json!({ "vehicle": bad }).to_string()).unwrap_err();
        assert_eq!(err.field, "vehicle.bogie.mass");
    }

    #[test]
    fn a_measured_profile_too_short_says_how_long_it_must_be() {
        let doc = r#"{"speeds_kmh":[60],"samples":2048,"warmup_s":1,
            "track":{"kind":"measured","spacing_m":0.25,"left_m":[0,0.001,0],"right_m":[0,0,0]}}"#;
        let err = parse(doc).unwrap_err();
        assert_eq!(err.field, "track.left_m");
        assert!(
            err.reason.contains("need") && err.reason.contains("samples"),
            "{}",
            err.reason
        );
    }

    #[test]
    fn deterministic_inputs_run_and_report_the_observed_maximum() {
        let n = 900;
        let left: Vec<f64> = (0..n).map(|i| 1e-3 * (i as f64 * 0.05).sin()).collect();
        let measured = serde_json::json!({"speeds_kmh": [36], "samples": 4096, "warmup_s": 1,
            "track": {"kind": "measured", "spacing_m": 0.1, "left_m": left, "right_m": left}});
        for doc in [
            r#"{"speeds_kmh":[60],"samples":4096,"warmup_s":1,"track":{"kind":"harmonic","amplitude_m":0.002,"wavelength_m":12}}"#.to_string(),
            r#"{"speeds_kmh":[60],"samples":4096,"warmup_s":1,"track":{"kind":"bump","height_m":0.005,"length_m":3}}"#.to_string(),
            measured.to_string(),
        ] {
            let s = parse(&doc).unwrap();
            let r = run_piece(&s, 1).unwrap();
            let zdd = &r.details.processes["floor_acc_1"];
            assert!(zdd.observed_max.unwrap() > 0.0, "{doc}");
            assert!(r.details.flags.iter().any(|f| f.starts_with("deterministic input")));
            assert!(r.details.track.generated_variance_mm2.is_none());
        }
    }

    #[test]
    fn identical_rails_do_not_roll_the_body() {
        let doc = r#"{"speeds_kmh":[60],"variants":["spring"],"samples":4096,"warmup_s":1,"track":{"coherence":1}}"#;
        let r = run_piece(&parse(doc).unwrap(), 0).unwrap();
        let left = r.indicators["kdc1"].value;
        let right = r.indicators["kdc2"].value;
        assert!((left - right).abs() < 1e-9 * left, "{left} vs {right}");
    }

    #[test]
    fn limits_overrides_change_the_verdict_not_the_value() {
        let base = r#""speeds_kmh":[60],"variants":["spring"],"method":"spectral""#;
        let a = run_piece(&parse(&format!("{{{base}}}")).unwrap(), 0).unwrap();
        let b = run_piece(
            &parse(&format!(r#"{{{base},"limits":{{"kdb":5}}}}"#)).unwrap(),
            0,
        )
        .unwrap();
        assert_eq!(a.indicators["kdb1"].value, b.indicators["kdb1"].value);
        assert_eq!(a.indicators["kdb1"].pass, Some(false));
        assert_eq!(b.indicators["kdb1"].pass, Some(true));
        assert_eq!(b.indicators["kdb1"].limit, Some(5.0));
    }

    #[test]
    fn realizations_pool_c_and_report_the_spread_of_the_rest() {
        let doc = r#"{"speeds_kmh":[60],"variants":["electromechanical"],"samples":4096,"warmup_s":1,"realizations":3}"#;
        let r = run_piece(&parse(doc).unwrap(), 0).unwrap();
        let p = &r.indicators["power_total"];
        assert!(p.min.unwrap() < p.value && p.value < p.max.unwrap());
        assert!(
            r.indicators["C1"].min.is_none(),
            "C is pooled by eq. 2, not averaged"
        );
        assert_eq!(r.details.realizations, 3);
    }

    /// A row as the service stored it before issue 9 (format 1: the request with every
    /// default filled in), cut down to what differs from the defaults in values.
    const STORED_V1: &str = r#"{"vehicle":{"preset":"metro-81-717","overrides":{"body.mass":30000.0}},"variants":["spring","electromechanical"],"speeds_kmh":[70.0,40.0],"track":{"kind":"random","variance_mm2":13.01,"components":[{"alpha_rad_m":1.0,"omega_rad_m":0.0,"a":0.697},{"alpha_rad_m":0.0018,"omega_rad_m":0.20096,"a":0.12},{"alpha_rad_m":0.002,"omega_rad_m":0.25749,"a":0.109},{"alpha_rad_m":0.01,"omega_rad_m":0.314,"a":0.074}],"weights":9600,"coherence":0.0,"mean_mm":0.0,"spectral_psd":"ideal"},"method":"time","seed":7,"realizations":1,"dt_s":0.001,"samples":32768,"warmup_s":5.0,"band_hz":[0.5,40.0],"limits":{"smoothness":3.25,"acceleration_g":0.35,"kdc":0.2,"kdb":0.35,"coupler_m":0.055,"wheel_unloading":1.0},"design_speed_kmh":90.0}"#;

    #[test]
    fn a_stored_row_of_the_format_before_still_reads() {
        let old = Study::from_stored(STORED_V1).unwrap();
        assert_eq!(old.vehicle.body.mass, 30000.0);
        assert_eq!(old.speeds_kmh, vec![40.0, 70.0]);
        assert_eq!(old.request.seed, 7);
        assert_eq!(Study::request_from_stored(STORED_V1).unwrap(), old.request);
        // Stored again in today's format, it reads back as the same study, typed.
        let text = old.to_stored();
        assert!(text.starts_with(&format!("{{\"format\":{STORED_FORMAT},")));
        assert_eq!(Study::from_stored(&text).unwrap(), old);
        assert_eq!(Study::request_from_stored(&text).unwrap(), old.request);
    }

    #[test]
    fn a_stored_study_of_an_unknown_format_is_refused_by_name() {
        let e = Study::from_stored(r#"{"format":99}"#).unwrap_err();
        assert_eq!(e.field, "format");
        assert!(Study::from_stored("[1]").is_err());
    }
}
