//! The specification of a design study (issue 10 §2–3): what `optimize` and `calibrate` ask
//! for, checked against the study's vehicle and control laws into a [`Design`]. The study
//! parser reads it; the job that runs the starts ([`crate::sim::design::job`]) uses the checked design.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::point::{Point, law_path};
use crate::sim::car::vehicle::{ControlName, Variant};
use crate::sim::error::InputError;
use crate::sim::numeric::optimize::Bounds;

pub const MAX_EVALUATIONS: usize = 2000;
pub const MAX_STARTS: usize = 16;

/// A parameter of the search with its bounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"path": "variants.electromechanical.r_n", "min": 10, "max": 400}))]
pub struct BoundedParameter {
    /// A numeric vehicle parameter by dotted path, as in `vehicle.overrides`, or a number of
    /// one of the study's control laws, `control_laws.<name>.<field>`.
    pub path: String,
    pub min: f64,
    pub max: f64,
}

/// `{"maximize": "power_total"}` or `{"minimize": "C1"}`: an indicator, averaged over the
/// design speeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Objective {
    Maximize(String),
    Minimize(String),
}

impl Objective {
    pub fn indicator(&self) -> &str {
        match self {
            Objective::Maximize(n) | Objective::Minimize(n) => n,
        }
    }

    /// The value the optimiser minimises.
    pub fn minimised(&self, mean: f64) -> f64 {
        match self {
            Objective::Maximize(_) => -mean,
            Objective::Minimize(_) => mean,
        }
    }
}

/// `"limits"`: every indicator with a Table 1 limit; or a list of indicator names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(untagged)]
pub enum SubjectTo {
    Keyword(LimitsKeyword),
    Named(Vec<String>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum LimitsKeyword {
    Limits,
    None,
}

impl Default for SubjectTo {
    fn default() -> Self {
        SubjectTo::Keyword(LimitsKeyword::Limits)
    }
}

/// `"optimize"` of a study document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"parameters": [{"path": "variants.electromechanical.r_n", "min": 10, "max": 400}],
    "objective": {"maximize": "power_total"}, "speeds_kmh": [60, 80, 100], "subject_to": ["C1", "C2"],
    "max_evaluations": 80}))]
pub struct OptimizeSpec {
    /// 1–4 parameters with bounds.
    pub parameters: Vec<BoundedParameter>,
    pub objective: Objective,
    /// Speeds of every evaluation, km/h (default: the study's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speeds_kmh: Option<Vec<f64>>,
    /// `"limits"` (default: every Table 1 limit at every design speed), `"none"`, or the names
    /// of the indicators whose limits must hold.
    #[serde(default)]
    pub subject_to: SubjectTo,
    /// Evaluations in all, shared by the starts (default 100).
    #[serde(default = "default_evaluations")]
    pub max_evaluations: usize,
    /// Independent searches, one piece each (default 4).
    #[serde(default = "default_starts")]
    pub starts: usize,
    /// The built-in variant evaluated (default electromechanical).
    #[serde(default = "default_variant")]
    pub variant: Variant,
    /// The name of one of the study's `control_laws`: the electromechanical car under that law
    /// is evaluated, the law's controlled variant (default: the law the parameters'
    /// `control_laws.<name>.…` paths name, if they name one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(pattern = "^[a-z0-9-]{1,32}$", example = "sky")]
    pub control_law: Option<String>,
}

/// A measured or published figure to match.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"indicator": "power_total", "speed_kmh": 60, "value": 46}))]
pub struct Target {
    pub indicator: String,
    pub speed_kmh: f64,
    /// The figure, in the unit of the indicator; not zero (the deviation is relative).
    pub value: f64,
}

/// `"calibrate"` of a study document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"parameters": [{"path": "variants.electromechanical.r_n", "min": 10, "max": 2000},
    {"path": "variants.electromechanical.k_e", "min": 500, "max": 4000}],
    "targets": [{"indicator": "power_total", "speed_kmh": 60, "value": 46},
                {"indicator": "power_total", "speed_kmh": 100, "value": 189}]}))]
pub struct CalibrateSpec {
    pub parameters: Vec<BoundedParameter>,
    /// 1–50 targets; the fit minimises Σ ((model − value)/value)².
    pub targets: Vec<Target>,
    #[serde(default = "default_evaluations")]
    pub max_evaluations: usize,
    #[serde(default = "default_starts")]
    pub starts: usize,
    /// The built-in variant evaluated (default electromechanical).
    #[serde(default = "default_variant")]
    pub variant: Variant,
    /// A control law of the study whose variant is evaluated, as for `optimize`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(pattern = "^[a-z0-9-]{1,32}$", example = "sky")]
    pub control_law: Option<String>,
}

fn default_evaluations() -> usize {
    100
}
fn default_starts() -> usize {
    4
}
fn default_variant() -> Variant {
    Variant::Electromechanical
}

/// Indicator names of a piece of `variant` (docs/model.md §5, docs/control.md §3); a test
/// holds this list to what a piece reports by the spectral method (a controlled variant: by
/// the time method). The windowed EN 12299 terms are not among them: a spectral piece or a
/// record shorter than 5 s lacks them, so a design cannot be judged by them; nor is the
/// switching rate, which only an on-off law reports.
pub fn indicator_names(variant: Variant) -> Vec<String> {
    let mut n: Vec<String> = ["C1", "C2", "zdd1", "zdd2", "coupler_front", "coupler_rear"]
        .map(String::from)
        .to_vec();
    n.extend((1..=4).map(|k| format!("kdc{k}")));
    n.extend((1..=8).map(|k| format!("kdb{k}")));
    n.extend((1..=2).flat_map(|k| {
        [
            format!("sperling_wz{k}"),
            format!("iso2631_awz{k}"),
            format!("en12299_awz{k}"),
        ]
    }));
    n.push("wheel_unloading".into());
    use crate::sim::indicators::control::{
        HARVESTED_FRACTION, RN_MEAN, RN_SHARE_MAX, RN_SHARE_MIN,
    };
    if variant.has_absorbers() {
        n.extend(["power_total", "copper_loss_total", "mechanical_power_total"].map(String::from));
        n.extend(["1L", "1R", "2L", "2R"].map(|s| format!("power_{s}")));
        n.push(HARVESTED_FRACTION.into());
    }
    if let Variant::Controlled(_) = variant {
        n.extend([RN_MEAN, RN_SHARE_MIN, RN_SHARE_MAX].map(String::from));
    }
    n.sort();
    n
}

/// A validated design study: what is searched, how it is judged.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    pub kind: DesignKind,
    pub paths: Vec<String>,
    pub bounds: Bounds,
    pub speeds_kmh: Vec<f64>,
    pub variant: Variant,
    pub max_evaluations: usize,
    pub starts: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub enum DesignKind {
    Optimize {
        objective: Objective,
        /// `None`: every indicator that decides [v]; otherwise these names.
        constraints: Option<Vec<String>>,
    },
    Calibrate {
        targets: Vec<Target>,
    },
}

/// Checks an `optimize` spec against the study's vehicle and control laws; errors relative
/// to `optimize`.
pub fn optimize_design(
    spec: &OptimizeSpec,
    base: &Point,
    study_speeds: &[f64],
) -> Result<Design, InputError> {
    let variant = evaluated(spec.variant, spec.control_law.as_deref(), base)?;
    let names = indicator_names(variant);
    known(&names, spec.objective.indicator()).map_err(|e| e.within("objective"))?;
    let constraints = match &spec.subject_to {
        SubjectTo::Keyword(LimitsKeyword::Limits) => None,
        SubjectTo::Keyword(LimitsKeyword::None) => Some(Vec::new()),
        SubjectTo::Named(list) => {
            for (k, name) in list.iter().enumerate() {
                known(&names, name).map_err(|e| e.within(&format!("subject_to[{k}]")))?;
            }
            Some(list.clone())
        }
    };
    let speeds = match &spec.speeds_kmh {
        Some(s) => checked_speeds(s)?,
        None => study_speeds.to_vec(),
    };
    let kind = DesignKind::Optimize {
        objective: spec.objective.clone(),
        constraints,
    };
    design(
        kind,
        &spec.parameters,
        base,
        speeds,
        variant,
        spec.max_evaluations,
        spec.starts,
    )
}

/// Checks a `calibrate` spec; the design speeds are those of its targets.
pub fn calibrate_design(spec: &CalibrateSpec, base: &Point) -> Result<Design, InputError> {
    let variant = evaluated(spec.variant, spec.control_law.as_deref(), base)?;
    let names = indicator_names(variant);
    if spec.targets.is_empty() || spec.targets.len() > 50 {
        return Err(InputError::new("targets", "must list 1–50 targets"));
    }
    let mut speeds = Vec::new();
    for (k, t) in spec.targets.iter().enumerate() {
        let within = |e: InputError| e.within(&format!("targets[{k}]"));
        known(&names, &t.indicator).map_err(|e| within(InputError::new("indicator", e.reason)))?;
        if !(t.value.is_finite() && t.value != 0.0) {
            return Err(within(InputError::new(
                "value",
                "must be a finite number other than 0 (the deviation is relative to it)",
            )));
        }
        if !(t.speed_kmh.is_finite() && (1.0..=400.0).contains(&t.speed_kmh)) {
            return Err(within(InputError::new(
                "speed_kmh",
                format!("{} km/h is outside 1–400 km/h", t.speed_kmh),
            )));
        }
        if !speeds.contains(&t.speed_kmh) {
            speeds.push(t.speed_kmh);
        }
    }
    speeds.sort_by(f64::total_cmp);
    let kind = DesignKind::Calibrate {
        targets: spec.targets.clone(),
    };
    design(
        kind,
        &spec.parameters,
        base,
        speeds,
        variant,
        spec.max_evaluations,
        spec.starts,
    )
}

/// The variant a design evaluates: the built-in `variant`, or the controlled variant of the
/// study's law `control_law` (the electromechanical car under it). A controlled variant is
/// named by `control_law`, never as `variant`, whose values stay the built-in ones: the
/// request is echoed in every answer, where a new value would break a client's enum.
fn evaluated(
    variant: Variant,
    control_law: Option<&str>,
    base: &Point,
) -> Result<Variant, InputError> {
    if let Variant::Controlled(name) = variant {
        return Err(InputError::new(
            "variant",
            format!(
                "{:?} is not a built-in variant (`spring`, `electromechanical`); a control \
                 law's variant is named by `control_law`",
                name.as_str()
            ),
        ));
    }
    let Some(name) = control_law else {
        return Ok(variant);
    };
    let Some(law) = base.laws.iter().find(|l| l.name == name) else {
        let names: Vec<&str> = base.laws.iter().map(|l| l.name.as_str()).collect();
        let have = match names.is_empty() {
            true => "the study has no control_laws".to_string(),
            false => format!("the study's control laws are {}", names.join(", ")),
        };
        return Err(InputError::new(
            "control_law",
            format!("no control law is named {name:?}; {have}"),
        ));
    };
    if variant != Variant::Electromechanical {
        return Err(InputError::new(
            "control_law",
            format!(
                "a control law sets the electromechanical car's load resistance; `variant` is \
                 {:?}, which has no absorbers to control",
                variant.name()
            ),
        ));
    }
    let name = ControlName::new(&law.name).map_err(|e| InputError::new("control_law", e))?;
    Ok(Variant::Controlled(name))
}

/// A law's parameter acts on that law's variant only: any other would evaluate a car the
/// parameter does not change.
fn acts_on(path: &str, variant: Variant) -> Result<(), InputError> {
    match law_path(path) {
        Some((name, _)) if variant.name() != name => Err(InputError::new(
            "path",
            format!(
                "{path} sets the control law {name:?}, which the variant evaluated, {:?}, does \
                 not run; name the law as the design's `control_law`",
                variant.name()
            ),
        )),
        _ => Ok(()),
    }
}

fn known(names: &[String], name: &str) -> Result<(), InputError> {
    if names.iter().any(|n| n == name) {
        Ok(())
    } else {
        Err(InputError::new(
            "",
            format!(
                "unknown indicator {name:?} for this variant; known: {}",
                names.join(", ")
            ),
        ))
    }
}

fn checked_speeds(s: &[f64]) -> Result<Vec<f64>, InputError> {
    if s.is_empty() || s.len() > 20 {
        return Err(InputError::new("speeds_kmh", "must list 1–20 speeds"));
    }
    for (k, v) in s.iter().enumerate() {
        if !(v.is_finite() && (1.0..=400.0).contains(v)) {
            return Err(InputError::new(
                format!("speeds_kmh[{k}]"),
                format!("{v} km/h is outside 1–400 km/h"),
            ));
        }
    }
    let mut out = s.to_vec();
    out.sort_by(f64::total_cmp);
    out.dedup();
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn design(
    kind: DesignKind,
    parameters: &[BoundedParameter],
    base: &Point,
    speeds_kmh: Vec<f64>,
    variant: Variant,
    max_evaluations: usize,
    starts: usize,
) -> Result<Design, InputError> {
    if parameters.is_empty() || parameters.len() > 4 {
        return Err(InputError::new("parameters", "must list 1–4 parameters"));
    }
    let (mut lo, mut hi, mut paths) = (Vec::new(), Vec::new(), Vec::new());
    for (k, p) in parameters.iter().enumerate() {
        let within = |e: InputError| e.within(&format!("parameters[{k}]"));
        if paths.contains(&p.path) {
            return Err(within(InputError::new("path", "is listed twice")));
        }
        if !(p.min.is_finite() && p.max.is_finite() && p.min < p.max) {
            return Err(within(InputError::new(
                "max",
                format!("[{}, {}] must be finite with min < max", p.min, p.max),
            )));
        }
        for (field, v) in [("min", p.min), ("max", p.max)] {
            base.with([(p.path.as_str(), v)]).map_err(|e| {
                within(InputError::new(
                    if e.field == "path" { "path" } else { field },
                    e.reason,
                ))
            })?;
        }
        acts_on(&p.path, variant).map_err(within)?;
        lo.push(p.min);
        hi.push(p.max);
        paths.push(p.path.clone());
    }
    if !(1..=MAX_EVALUATIONS).contains(&max_evaluations) {
        return Err(InputError::new(
            "max_evaluations",
            format!("{max_evaluations} is outside 1–{MAX_EVALUATIONS}"),
        ));
    }
    if !(1..=MAX_STARTS).contains(&starts) || starts > max_evaluations {
        return Err(InputError::new(
            "starts",
            format!("{starts} is outside 1–{MAX_STARTS} (and at most max_evaluations)"),
        ));
    }
    Ok(Design {
        kind,
        paths,
        bounds: Bounds { lo, hi },
        speeds_kmh,
        variant,
        max_evaluations,
        starts,
    })
}
