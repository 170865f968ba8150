//! The parts of a study its request names rather than spells: the vehicle (a preset with
//! overrides, or a full parameter object), the cases of a sweep, an optimisation or a
//! calibration. Each is resolved once, when the study is made.

use serde_json::{Map, Value};

use super::{StudyRequest, de};
use crate::sim::car::vehicle::{DEFAULT_PRESET, VehicleParams};
use crate::sim::error::{InputError, InputKind, path_segment};
use crate::sim::study::design::point::Point;
use crate::sim::study::design::spec::Design;
use crate::sim::study::design::sweep::{Case, SweepSpec};

/// The cases of a sweep with the car and control laws of each, every one validated (a
/// combination of values can be invalid where each value alone is not, e.g. a wheelbase
/// longer than l, or a law's r_min_ohm above its r_max_ohm).
pub(super) fn sweep_cases(
    sweep: &SweepSpec,
    base: &Point,
) -> Result<Vec<(Case, Point)>, InputError> {
    let cases =
        crate::sim::study::design::sweep::expand(sweep, base).map_err(|e| e.within("sweep"))?;
    cases
        .into_iter()
        .map(|case| {
            let v = case.apply(base).map_err(|e| {
                let values: Vec<String> = case
                    .parameters
                    .iter()
                    .map(|(p, v)| format!("{p} = {v}"))
                    .collect();
                InputError::new(
                    "sweep",
                    format!("the case {} cannot be run: {}", values.join(", "), e.reason),
                )
            })?;
            Ok((case, v))
        })
        .collect()
}

pub(super) fn design_of(
    request: &StudyRequest,
    base: &Point,
    speeds: &[f64],
) -> Result<Option<Design>, InputError> {
    use crate::sim::study::design::spec::{calibrate_design, optimize_design};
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
        return optimize_design(o, base, speeds)
            .map(Some)
            .map_err(|e| e.within("optimize"));
    }
    if let Some(c) = &request.calibrate {
        return calibrate_design(c, base)
            .map(Some)
            .map_err(|e| e.within("calibrate"));
    }
    Ok(None)
}

/// Whether a `vehicle` object is a preset with overrides rather than a full parameter object:
/// it names a preset, or has `overrides`, or nothing at all (`{}`, the default preset, as
/// `{}` is the paper's study). The full object has neither key.
pub(super) fn is_preset_form(vehicle: &Map<String, Value>) -> bool {
    vehicle.is_empty() || vehicle.contains_key("preset") || vehicle.contains_key("overrides")
}

/// A preset form that names no preset names the default one (what the study echoes back).
pub(super) fn default_preset(vehicle: &mut Value) {
    if let Some(obj) = vehicle.as_object_mut()
        && is_preset_form(obj)
    {
        obj.entry("preset")
            .or_insert_with(|| Value::String(DEFAULT_PRESET.into()));
    }
}

/// The car of a `vehicle` value; the errors' fields are paths inside it (empty for the value
/// itself).
pub(super) fn resolve_vehicle(v: &Value) -> Result<VehicleParams, InputError> {
    let obj = v
        .as_object()
        .ok_or_else(|| InputError::new("", "must be an object: {\"preset\": …} or parameters"))?;
    if !is_preset_form(obj) {
        let params: VehicleParams = de::from_value(v.clone())?;
        params.validate()?;
        return Ok(params);
    }
    if let Some(extra) = obj.keys().find(|k| *k != "preset" && *k != "overrides") {
        let (field, reason) = match path_segment(extra) {
            Some(key) => (key, String::new()),
            None => ("", format!(" {extra:?}")),
        };
        return Err(InputError::new(
            field,
            format!("unknown field{reason}; a preset takes only `preset` and `overrides`"),
        )
        .of_kind(InputKind::UnknownField));
    }
    let name = match obj.get("preset") {
        None => DEFAULT_PRESET,
        Some(name) => name
            .as_str()
            .ok_or_else(|| InputError::new("preset", "must be a string"))?,
    };
    let empty = Map::new();
    let overrides = match obj.get("overrides") {
        None => &empty,
        Some(Value::Object(m)) => m,
        Some(_) => return Err(InputError::new("overrides", "must be an object")),
    };
    VehicleParams::from_preset(name, overrides)
}
