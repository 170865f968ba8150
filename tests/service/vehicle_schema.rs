//! The schema of `vehicle` against the server (issue 26): the preset's parameters are valid
//! by it, and for every parameter a value is valid by the schema exactly when the server
//! takes it, and refused by the server naming that parameter when the schema refuses it. The
//! schema is read as served and checked by a JSON Schema validator (the `jsonschema` crate,
//! draft 2020-12, as OpenAPI 3.1 has it), not by this crate's reading of it.

use std::collections::BTreeSet;

use serde_json::{Value, json};

use crate::support::spawn_app;
use metrodyn::sim::car::nonlinear::OPTIONAL_PATHS;
use metrodyn::sim::car::vehicle::PRESET_81_717;
use metrodyn::sim::parse_study;

/// A validator of the schema at `pointer` of the document (its `$ref`s resolved in it).
fn validator(doc: &Value, pointer: &str) -> jsonschema::Validator {
    let mut root = doc.clone();
    root["$ref"] = json!(format!("#{pointer}"));
    jsonschema::draft202012::new(&root).expect("the document's schemas compile")
}

const VEHICLE: &str = "/components/schemas/StudyRequest/properties/vehicle";

/// The preset with every nonlinear element, each number valid (the base of the probes of the
/// optional parameters).
fn nonlinear_car() -> Value {
    let mut car: Value = serde_json::from_str(PRESET_81_717).unwrap();
    let stop = json!({"clearance_up_m": 0.02, "clearance_down_m": 0.03, "k_n_m": 1e7,
        "k3_n_m3": 1e9});
    car["contact"] = json!({"law": "hertz", "c_h": 9e10, "wheel_radius_m": 0.39,
        "rail_head_radius_m": 0.3});
    car["stops"] = json!({"central": stop, "primary": stop});
    car["variants"]["electromechanical"]["i_max_a"] = json!(100.0);
    car
}

/// The dotted paths of the numbers of `car`, its metadata aside.
fn numbers(car: &Value, prefix: &str, out: &mut Vec<String>) {
    for (key, value) in car.as_object().unwrap() {
        if prefix.is_empty() && matches!(key.as_str(), "sources" | "fit") {
            continue;
        }
        let path = format!("{prefix}{key}");
        match value {
            Value::Object(_) => numbers(value, &format!("{path}."), out),
            Value::Number(_) => out.push(path),
            _ => {}
        }
    }
}

fn pointer(path: &str) -> String {
    format!("/{}", path.replace('.', "/"))
}

/// The server's answer to a study of `vehicle`: `Ok` or the field it names.
fn server(vehicle: &Value) -> Result<(), String> {
    let doc = json!({"vehicle": vehicle, "speeds_kmh": [60]});
    parse_study(doc.to_string().as_bytes())
        .map(drop)
        .map_err(|e| e.field)
}

#[tokio::test]
async fn the_presets_parameters_are_valid_by_the_served_schema() {
    let app = spawn_app();
    let doc = app.get("/openapi.json").await.json();
    let preset = app.get("/v1/presets/metro-81-717").await.json();
    let full = validator(&doc, "/components/schemas/VehicleParams");
    let errors: Vec<String> = full.iter_errors(&preset).map(|e| e.to_string()).collect();
    assert!(errors.is_empty(), "{errors:?}");
    let vehicle = validator(&doc, VEHICLE);
    assert!(vehicle.is_valid(&preset));
    assert!(vehicle.is_valid(&nonlinear_car()));
    assert_eq!(server(&nonlinear_car()), Ok(()));
    // What the schema refuses of the two shapes, and the server with it.
    let mut with_preset = preset.clone();
    with_preset["preset"] = json!("metro-81-717");
    for (shape, valid) in [
        (json!({}), true),
        (json!({"preset": "metro-81-717"}), true),
        (
            json!({"overrides": {"body.mass": 30000, "contact.law": "hertz"}}),
            true,
        ),
        (json!({"preset": "metro-81-720"}), false),
        (json!({"overrides": {"body.mass": 0}}), false),
        (json!({"overrides": {"body.masss": 1}}), false),
        (json!({"overrides": {"body": 1}}), false),
        (json!({"overrides": {"name": "x"}}), false),
        (json!({"overrides": {"contact.law": "herz"}}), false),
        (json!({"overrides": []}), false),
        (json!({"preset": "metro-81-717", "body": {}}), false),
        (json!({"name": "a car"}), false),
        (with_preset, false),
        (json!([]), false),
    ] {
        assert_eq!(vehicle.is_valid(&shape), valid, "schema: {shape}");
        assert_eq!(server(&shape).is_ok(), valid, "server: {shape}");
    }
}

#[test]
fn every_parameter_is_bounded_alike_by_the_schema_and_the_server() {
    let doc = metrodyn::api::openapi();
    let schema = validator(&doc, VEHICLE);
    let mut probes = 0;
    // The preset's own numbers on the preset, the optional ones on the car that has them all
    // (whose current limit, say, needs l_a > 0: a rule between two fields).
    for (car, optional) in [
        (serde_json::from_str(PRESET_81_717).unwrap(), false),
        (nonlinear_car(), true),
    ] {
        let mut paths = Vec::new();
        numbers(&car, "", &mut paths);
        let is_optional = |path: &str| OPTIONAL_PATHS.iter().any(|(p, _)| *p == path);
        for path in paths.into_iter().filter(|p| is_optional(p) == optional) {
            let given = car.pointer(&pointer(&path)).unwrap().as_f64().unwrap();
            // Below, at and just above each bound of the server's, and the given value scaled
            // (a stays under l, and l above a, either way).
            for value in [-1.0, 0.0, 1.5, 0.5 * given, 2.0 * given, 100.5] {
                let mut probe = car.clone();
                *probe.pointer_mut(&pointer(&path)).unwrap() = json!(value);
                let answer = server(&probe);
                let field = format!("vehicle.{path}");
                // A rule between fields: a Hertz constant whose stiffness at the static wheel
                // load does not pass k3 (here below ~1.1e9) has no track in series; the
                // server names the field, the schema cannot know the loads.
                if path == "contact.c_h" && value > 0.0 && value < 1.2e9 {
                    assert!(schema.is_valid(&probe), "{path} = {value}");
                    assert_eq!(answer, Err(field.clone()), "{path} = {value}");
                    probes += 1;
                    continue;
                }
                assert_eq!(
                    schema.is_valid(&probe),
                    answer.is_ok(),
                    "{path} = {value}: the server says {answer:?}"
                );
                if let Err(named) = answer {
                    assert_eq!(named, field, "{path} = {value}");
                }
                probes += 1;
            }
            // Every number present is required by its group but the optional elements'.
            let (group, key) = path.rsplit_once('.').unwrap();
            let mut lacking = car.clone();
            let parent = lacking.pointer_mut(&pointer(group)).unwrap();
            parent.as_object_mut().unwrap().remove(key);
            let answer = server(&lacking);
            if !optional || key.starts_with("clearance") {
                assert_eq!(answer, Err(format!("vehicle.{path}")), "{path} left out");
                assert!(!schema.is_valid(&lacking), "{path} left out");
            }
        }
    }
    assert!(probes > 200, "{probes} probes");
}

#[test]
fn the_override_paths_of_the_schema_are_the_servers() {
    let doc = metrodyn::api::openapi();
    let schema = &doc["components"]["schemas"]["VehiclePreset"]["properties"]["overrides"];
    let documented: BTreeSet<String> = schema["properties"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    let mut paths = Vec::new();
    numbers(
        &serde_json::from_str(PRESET_81_717).unwrap(),
        "",
        &mut paths,
    );
    let taken: BTreeSet<String> = paths
        .into_iter()
        .chain(OPTIONAL_PATHS.iter().map(|(p, _)| p.to_string()))
        .collect();
    assert_eq!(documented, taken);
    assert_eq!(schema["additionalProperties"], false);
    // Each path the schema names is one the server takes, with the schema's bounds: the
    // preset's own value is taken alone, -1 refused by both.
    let valid = validator(&doc, VEHICLE);
    let car = nonlinear_car();
    for path in &documented {
        let value = car.pointer(&pointer(path)).unwrap();
        let vehicle = json!({"overrides": {path.as_str(): value}});
        assert!(valid.is_valid(&vehicle), "{vehicle}");
        // The optional elements need their other fields (a stop both clearances).
        if !OPTIONAL_PATHS.iter().any(|(p, _)| p == path) {
            assert_eq!(server(&vehicle), Ok(()), "{vehicle}");
        }
        let zero = json!({"overrides": {path.as_str(): -1}});
        assert!(!valid.is_valid(&zero), "{zero}");
        assert!(server(&zero).is_err(), "{zero}");
    }
}
