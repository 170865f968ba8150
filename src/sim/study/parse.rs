//! A study document read into a [`Study`]: the checks serde cannot make on the JSON value
//! (an array where an object belongs, a spectrum's name, the defaults that depend on other
//! keys), then serde, then the value checks of [`Study::new`].

use serde_json::Value;

use super::resolve::is_preset_form;
use super::{Study, StudyRequest, de, strict};
use crate::sim::car::vehicle::VehicleParams;
use crate::sim::error::{InputError, InputKind};
use crate::sim::study::design::point::law_path;
use crate::sim::track::catalogue::SpectrumName;

/// Parse and validate a study document, once: [`read_request`], then the value checks of
/// [`Study::new`]. Errors name the field (`speeds_kmh[2]`) and say their [`InputKind`].
pub fn parse_study(json: &[u8]) -> Result<Study, InputError> {
    parse_study_value(strict::parse(json)?)
}

/// [`parse_study`] of a document its caller has read already with [`strict::parse`] (the
/// service, which takes its own members off first): the same checks, the same errors.
pub fn parse_study_value(value: Value) -> Result<Study, InputError> {
    Study::new(read_value(value)?)
}

/// A study document read into its request, every default filled in, its values not yet
/// checked: the strict reader (every key once), the checks serde cannot make, then serde.
pub(super) fn read_request(json: &[u8]) -> Result<StudyRequest, InputError> {
    read_value(strict::parse(json)?)
}

/// [`read_request`] after the strict reader.
fn read_value(mut value: Value) -> Result<StudyRequest, InputError> {
    let lists = objects_where_expected(&value, "");
    let in_vehicle = match &lists {
        Err(e) if e.field.starts_with("vehicle") => unknown_in_vehicle(&value),
        _ => None,
    };
    default_track_kind(&mut value);
    let route = route_alone(&mut value);
    let spectrum = known_spectrum(&value);
    default_design_method(&mut value);
    default_design_variant(&mut value);
    let read: Result<StudyRequest, InputError> = de::from_value(value);
    match read {
        // A key the document's types do not have is reported as unknown whatever its value;
        // the checks before serde come next, as they came first before keys were told apart.
        Err(e) if e.kind == InputKind::UnknownField => Err(e),
        read => {
            if let Some(unknown) = in_vehicle {
                return Err(unknown);
            }
            lists?;
            let route_samples = route?;
            spectrum?;
            read.map(|request| StudyRequest {
                route_samples,
                ..request
            })
        }
    }
}

/// An optimisation or calibration evaluates many points: the spectral method unless the
/// document names one, or has control laws, which only the time method integrates.
fn default_design_method(value: &mut Value) {
    if let Some(doc) = value.as_object_mut()
        && (doc.contains_key("optimize") || doc.contains_key("calibrate"))
    {
        let laws = doc
            .get("control_laws")
            .and_then(Value::as_array)
            .is_some_and(|l| !l.is_empty());
        let method = if laws { "time" } else { "spectral" };
        doc.entry("method")
            .or_insert_with(|| Value::String(method.into()));
    }
}

/// An optimisation or calibration whose parameters set one control law
/// (`control_laws.<name>.…`) evaluates that law's variant (its `control_law`) unless the
/// document names a law or a variant other than the electromechanical one.
fn default_design_variant(value: &mut Value) {
    for key in ["optimize", "calibrate"] {
        let Some(design) = value.get_mut(key).and_then(Value::as_object_mut) else {
            continue;
        };
        if design
            .get("variant")
            .is_some_and(|v| v.as_str() != Some("electromechanical"))
        {
            continue;
        }
        let mut named: Vec<String> = design
            .get("parameters")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
            .filter_map(|p| Some(law_path(p.get("path")?.as_str()?)?.0.to_string()))
            .collect();
        named.sort();
        named.dedup();
        if let [name] = &named[..] {
            design
                .entry("control_law")
                .or_insert_with(|| Value::String(name.clone()));
        }
    }
}

/// The lists of the document (paths without their `[k]` indices); everywhere else an array
/// is refused, because serde would read it as a struct field by field
/// (`[{"preset": …}, ["spring"], [60]]` as a whole study).
const LISTS: [&str; 23] = [
    "speeds_kmh",
    "route.sections",
    "route.sections.track.components",
    // Lists, so that a measured section is refused for what it is (`route.sections[k].track`).
    "route.sections.track.left_m",
    "route.sections.track.right_m",
    "route.stations_m",
    "route.line_speed_kmh",
    "route.dwell_s",
    "route.profile",
    "load_cases",
    "variants",
    "control_laws",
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
            .filter(|(key, _)| !(path == "vehicle" && not_walked(map, key)))
            .try_for_each(|(key, item)| objects_where_expected(item, &join(key))),
        _ if path.is_empty() => Err(InputError::new(
            "",
            "a study is a JSON object ({} is the paper's study)",
        )),
        _ => Ok(()),
    }
}

/// A key that a full parameter object (`vehicle` with neither `preset` nor `overrides`)
/// does not have, which serde meets only when the vehicle is resolved, after the walk has
/// refused a list in it: there too an unknown key is reported as unknown whatever its value.
/// Asked only when the walk refused something under `vehicle`.
fn unknown_in_vehicle(doc: &Value) -> Option<InputError> {
    let vehicle = doc
        .get("vehicle")
        .filter(|v| v.as_object().is_some_and(|v| !is_preset_form(v)))?;
    match de::read::<VehicleParams>(vehicle.clone()) {
        Err((path, e)) => {
            Some(e.at(&path).within("vehicle")).filter(|e| e.kind == InputKind::UnknownField)
        }
        Ok(_) => None,
    }
}

/// Keys of the vehicle the walk leaves alone: the free-form provenance of a full parameter
/// object, and any key of a preset form but `preset` and `overrides`, which
/// [`super::resolve`] reports as an unknown field whatever its value.
fn not_walked(vehicle: &serde_json::Map<String, Value>, key: &str) -> bool {
    match is_preset_form(vehicle) {
        true => !matches!(key, "preset" | "overrides"),
        false => matches!(key, "sources" | "fit"),
    }
}

/// `track.spectrum` (and each route section's) checked before serde reads the tagged track,
/// whose errors lose the path.
fn known_spectrum(value: &Value) -> Result<(), InputError> {
    let sections = value.pointer("/route/sections").and_then(Value::as_array);
    let named = (sections.into_iter().flatten().enumerate()).filter_map(|(k, s)| {
        Some((
            format!("route.sections[{k}].track.spectrum"),
            s.pointer("/track/spectrum")?,
        ))
    });
    let study = value
        .pointer("/track/spectrum")
        .map(|n| ("track.spectrum".to_string(), n));
    let known = SpectrumName::ALL.map(SpectrumName::as_str);
    for (field, name) in study.into_iter().chain(named) {
        if !name.as_str().is_some_and(|n| known.contains(&n)) {
            let why = format!("{name} is not a spectrum; known: {}", known.join(", "));
            return Err(InputError::new(field, why));
        }
    }
    Ok(())
}

/// A route gives the speeds and the record: `speeds_kmh` and `samples` are not written beside
/// it; its car leaves a station at rest, so its `warmup_s` is 0 unless the document says.
fn route_alone(value: &mut Value) -> Result<Option<usize>, InputError> {
    // `"route": null` is no route, as every optional field's null is its absence.
    let routed =
        |d: &&mut serde_json::Map<String, Value>| d.get("route").is_some_and(|r| !r.is_null());
    let Some(doc) = value.as_object_mut().filter(routed) else {
        return Ok(None);
    };
    doc.entry("warmup_s").or_insert_with(|| Value::from(0.0));
    // `[]` is what a route study's stored request holds: no speeds of its own.
    let empty = |v: &Value| v.as_array().is_some_and(Vec::is_empty);
    if doc.get("speeds_kmh").is_some_and(|v| !empty(v)) {
        return Err(InputError::new(
            "route",
            "a study runs a `route` or `speeds_kmh`, not both: the route gives the speed",
        ));
    }
    // A route's record is its whole running time. A stored request shows that count, so a
    // resubmitted one may hold it: it is taken off here and compared once the route is known.
    match doc.remove("samples").map(|v| v.as_u64()) {
        None => Ok(None),
        Some(Some(n)) => Ok(Some(n as usize)),
        Some(None) => Err(InputError::new(
            "samples",
            "a route records its whole running time: leave `samples` out",
        )),
    }
}

/// `"track": {"variance_mm2": 10}` means the random track: `kind` may be left out, in the
/// study's track and in each route section's.
fn default_track_kind(value: &mut Value) {
    let random = |track: Option<&mut Value>| {
        if let Some(track) = track.and_then(Value::as_object_mut) {
            track
                .entry("kind")
                .or_insert_with(|| Value::String("random".into()));
        }
    };
    random(value.get_mut("track"));
    let sections = value
        .pointer_mut("/route/sections")
        .and_then(Value::as_array_mut);
    for section in sections.into_iter().flatten() {
        random(section.get_mut("track"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(doc: &str) -> InputError {
        parse_study(doc.as_bytes()).expect_err(doc)
    }

    #[test]
    fn every_error_says_its_kind() {
        for (doc, kind) in [
            (r#"{"seed": "#, InputKind::Malformed),
            (r#"{"seed": 1} x"#, InputKind::Malformed),
            (r#"{"seed": 1, "seed": 2}"#, InputKind::DuplicateKey),
            (r#"{"foo": 1}"#, InputKind::UnknownField),
            (r#"{"limits": {"kdx": 1}}"#, InputKind::UnknownField),
            (
                r#"{"vehicle": {"preset": "metro-81-717", "x": 1}}"#,
                InputKind::UnknownField,
            ),
            (r#"{"seed": "one"}"#, InputKind::BadValue),
            (r#"{"dt_s": 1}"#, InputKind::BadValue),
            (r#"{"limits": [1]}"#, InputKind::BadValue),
            ("[]", InputKind::BadValue),
        ] {
            assert_eq!(refused(doc).kind, kind, "{doc}");
        }
    }

    #[test]
    fn an_unknown_key_of_a_full_vehicle_is_unknown_whatever_its_value() {
        let preset = crate::sim::car::vehicle::PRESET_81_717;
        let with = |value: &str| {
            let mut vehicle: Value = serde_json::from_str(preset).unwrap();
            vehicle["foo"] = serde_json::from_str(value).unwrap();
            refused(&serde_json::json!({ "vehicle": vehicle }).to_string())
        };
        let scalar = with("1");
        assert_eq!(scalar.kind, InputKind::UnknownField, "{scalar:?}");
        assert_eq!(scalar.field, "vehicle.foo", "{scalar:?}");
        assert_eq!(with("[1]"), scalar);
        assert_eq!(with(r#"{"bar": [1]}"#), scalar);
        // A list where a known object belongs is still refused as a list.
        let mut vehicle: Value = serde_json::from_str(preset).unwrap();
        vehicle["body"] = serde_json::json!([1, 2]);
        let list = refused(&serde_json::json!({ "vehicle": vehicle }).to_string());
        assert_eq!(list.field, "vehicle.body", "{list:?}");
        assert_eq!(list.kind, InputKind::BadValue, "{list:?}");
    }

    #[test]
    fn an_unknown_key_is_unknown_whatever_its_value() {
        let scalar = refused(r#"{"foo": 1}"#);
        assert!(
            scalar.reason.starts_with("unknown field `foo`"),
            "{scalar:?}"
        );
        for doc in [r#"{"foo": [1]}"#, r#"{"foo": {"bar": [1]}}"#] {
            assert_eq!(refused(doc), scalar, "{doc}");
        }
        let nested = refused(r#"{"track": {"foo": 1}}"#);
        assert_eq!(nested.kind, InputKind::UnknownField);
        assert!(
            nested.reason.starts_with("unknown field `foo`"),
            "{nested:?}"
        );
        assert_eq!(refused(r#"{"track": {"foo": [1]}}"#), nested);
        let beside_preset = refused(r#"{"vehicle": {"preset": "metro-81-717", "x": [1]}}"#);
        assert_eq!(beside_preset.field, "vehicle.x");
        assert_eq!(beside_preset.kind, InputKind::UnknownField);
    }

    #[test]
    fn a_list_where_an_object_or_a_value_belongs_is_still_refused() {
        for (doc, field) in [
            (r#"{"limits": [1]}"#, "limits"),
            (r#"{"seed": [1]}"#, "seed"),
            (r#"{"speeds_kmh": [[60]]}"#, "speeds_kmh[0]"),
            (r#"{"vehicle": {"preset": [1]}}"#, "vehicle.preset"),
        ] {
            let e = refused(doc);
            assert_eq!(
                (e.field.as_str(), e.kind),
                (field, InputKind::BadValue),
                "{doc}"
            );
            assert!(e.reason.contains("list"), "{doc}: {e:?}");
        }
    }
}
