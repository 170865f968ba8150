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

#[cfg(test)]
mod tests {
    use serde_json::{Value, json};

    use crate::sim::car::vehicle::PRESET_81_717;
    use crate::sim::parse_study;

    /// The field a study with `vehicle` is refused on.
    fn refused(vehicle: Value) -> String {
        let doc = json!({ "vehicle": vehicle });
        parse_study(doc.to_string().as_bytes())
            .expect_err(&doc.to_string())
            .field
    }

    #[test]
    fn no_vehicle_error_has_an_empty_segment_in_its_path() {
        let full: Value = serde_json::from_str(PRESET_81_717).unwrap();
        let with = |key: &str, value: Value| {
            let mut v = full.clone();
            v[key] = value;
            v
        };
        let without = |key: &str| {
            let mut v = full.clone();
            v.as_object_mut().unwrap().remove(key);
            v
        };
        let mut geometry = full.clone();
        geometry["geometry"][""] = json!(1);
        for (vehicle, field) in [
            (json!(5), "vehicle"),
            (json!(null), "vehicle"),
            (json!([1]), "vehicle"),
            (json!({"preset": 1}), "vehicle.preset"),
            (json!({"preset": "tram"}), "vehicle.preset"),
            (json!({"preset": "metro-81-717", "": 1}), "vehicle"),
            (json!({"preset": "metro-81-717", "a..b": 1}), "vehicle"),
            (json!({"overrides": 5}), "vehicle.overrides"),
            (json!({"overrides": {"": 1}}), "vehicle.overrides"),
            (json!({"overrides": {".body.mass": 1}}), "vehicle.overrides"),
            (json!({"overrides": {"body..mass": 1}}), "vehicle.overrides"),
            (json!({"overrides": {"body.": 1}}), "vehicle.overrides"),
            (json!({"overrides": {"body.mass": -1}}), "vehicle.body.mass"),
            (
                json!({"overrides": {"body.masss": 1}}),
                "vehicle.overrides.body.masss",
            ),
            (
                json!({"overrides": {"contact.law": "herz"}}),
                "vehicle.overrides.contact.law",
            ),
            (
                json!({"overrides": {"contact.c_h": 1}}),
                "vehicle.overrides.contact.law",
            ),
            (json!({"name": "a car"}), "vehicle.geometry"),
            (without("geometry"), "vehicle.geometry"),
            (without("variants"), "vehicle.variants"),
            (with("geometry", json!({"l": 6.3})), "vehicle.geometry.a"),
            (with("body", json!(1)), "vehicle.body"),
            (with("", json!(1)), "vehicle"),
            (with("a.b", json!(1)), "vehicle"),
            (geometry, "vehicle.geometry"),
        ] {
            let got = refused(vehicle.clone());
            assert_eq!(got, field, "{vehicle}");
            assert!(got.split('.').all(|s| !s.is_empty()), "{vehicle}: {got:?}");
        }
    }

    #[test]
    fn a_vehicle_without_a_preset_is_the_default_one() {
        let read = |doc: &str| parse_study(doc.as_bytes()).unwrap();
        let paper = read(r#"{"vehicle": {"preset": "metro-81-717"}}"#);
        assert_eq!(read("{}").vehicle(), paper.vehicle());
        let empty = read(r#"{"vehicle": {}}"#);
        assert_eq!(empty.vehicle(), paper.vehicle());
        assert_eq!(empty.request().vehicle, json!({"preset": "metro-81-717"}));
        let lighter = read(r#"{"vehicle": {"overrides": {"body.mass": 30000}}}"#);
        assert_eq!(lighter.vehicle().body.mass, 30000.0);
        let echoed = json!({"preset": "metro-81-717", "overrides": {"body.mass": 30000}});
        assert_eq!(lighter.request().vehicle, echoed);
    }
}
