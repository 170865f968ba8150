//! The schema of a study's `vehicle` (issue 26): what the server requires of it, so that a
//! document valid by the schema is not refused for a reason the schema could state.
//!
//! Two shapes, no value of which is both: the full parameter object (`VehicleParams`, derived
//! from the serde types, every group required, no `preset` or `overrides` key), or a preset
//! form (`VehiclePreset`: `preset`, one of the presets, by default metro-81-717, and
//! `overrides`, the car's parameters by dotted path, nothing else). The server tells them
//! apart by the keys (`study::resolve`), and so does the schema, by `if`/`then`/`else`: as a
//! `oneOf`, Optic refuses the full object's branch for its required fields (docs/api-policy.md).
//! The bound of each number on its own is the one `VehicleParams::validate` checks, from its
//! constants; what ties one field to another is left to the server (the list is in
//! [`super::openapi`]).

use std::collections::BTreeMap;

use serde_json::{Map, Value, json};
use utoipa::openapi::{RefOr, Schema};
use utoipa::{PartialSchema, ToSchema};

use crate::sim::car::nonlinear::{MAX_CLEARANCE_M, MAX_RADIUS_M};
use crate::sim::car::vehicle::{DEFAULT_PRESET, MAX_DIMENSION_M, PRESET_NAMES, VehicleParams};

/// The schema of the full parameter object and of every group it holds, by name.
pub fn components() -> BTreeMap<String, RefOr<Schema>> {
    let mut found = vec![(VehicleParams::name().into_owned(), VehicleParams::schema())];
    VehicleParams::schemas(&mut found);
    found.into_iter().collect()
}

/// The groups' bounds, the preset form (`VehiclePreset`), and `vehicle` of the study
/// document as one of the two shapes: the preset form when it names a preset, has
/// `overrides` or nothing at all, the full object otherwise (the server's own rule), with
/// `type: object` as released.
pub fn vehicle(schemas: &mut Value) {
    bounds(schemas);
    stop(&mut schemas["Stop"]);
    let overrides = override_paths(schemas);
    schemas["VehiclePreset"] = preset_form(overrides);
    let vehicle = &mut schemas["StudyRequest"]["properties"]["vehicle"];
    let description = vehicle["description"].take();
    *vehicle = json!({
        "description": description,
        "type": "object",
        "if": {"anyOf": [{"required": ["preset"]}, {"required": ["overrides"]}, {"maxProperties": 0}]},
        "then": {"$ref": "#/components/schemas/VehiclePreset"},
        "else": {"$ref": "#/components/schemas/VehicleParams"},
    });
}

/// Merge the keys of `extra` into the property `field` of the schema `schema`.
fn bound(schema: &mut Value, field: &str, extra: &Value) {
    let property = &mut schema["properties"][field];
    assert!(property.is_object(), "no property {field} in {schema}");
    if let (Some(property), Some(extra)) = (property.as_object_mut(), extra.as_object()) {
        property.extend(extra.clone());
    }
}

/// What `VehicleParams::validate` checks of each number on its own: > 0, ≥ 0, a length of
/// the geometry at most `MAX_DIMENSION_M`, a stop's clearance at most `MAX_CLEARANCE_M`, a wheel's
/// and a rail head's radius at most `MAX_RADIUS_M`.
fn bounds(schemas: &mut Value) {
    let positive = json!({"exclusiveMinimum": 0});
    let non_negative = json!({"minimum": 0});
    let dimension = json!({"exclusiveMinimum": 0, "maximum": MAX_DIMENSION_M});
    let clearance = json!({"minimum": 0, "maximum": MAX_CLEARANCE_M});
    let radius = json!({"exclusiveMinimum": 0, "maximum": MAX_RADIUS_M});
    let em = "ElectromechanicalCentral";
    let groups: [(&str, &[&str], &Value); 15] = [
        ("Geometry", &["l", "a", "b1", "b2", "s", "l_c"], &dimension),
        (
            "RigidBody",
            &["mass", "pitch_inertia", "roll_inertia"],
            &positive,
        ),
        ("Wheelset", &["mass", "roll_inertia"], &positive),
        ("Primary", &["k1"], &positive),
        ("Primary", &["c1"], &non_negative),
        ("TrackSupport", &["k3"], &positive),
        ("TrackSupport", &["c3"], &non_negative),
        ("SpringCentral", &["k2"], &positive),
        ("SpringCentral", &["c2"], &non_negative),
        (em, &["k2", "k_e", "r_n", "i_max_a"], &positive),
        (em, &["c2", "r_a", "l_a"], &non_negative),
        ("Contact", &["c_h"], &positive),
        (
            "Contact",
            &["wheel_radius_m", "rail_head_radius_m"],
            &radius,
        ),
        ("Stop", &["k_n_m"], &positive),
        ("Stop", &["k3_n_m3"], &non_negative),
    ];
    for (group, fields, extra) in groups {
        for field in fields {
            bound(&mut schemas[group], field, extra);
        }
    }
    for side in ["clearance_up_m", "clearance_down_m"] {
        bound(&mut schemas["Stop"], side, &clearance);
    }
}

/// A stop has both clearances, with a stiffness (a bump stop) or without (a declared
/// clearance): serde reads them as optional, the check requires them, numbers.
fn stop(schema: &mut Value) {
    for side in ["clearance_up_m", "clearance_down_m"] {
        schema["properties"][side]["type"] = json!("number");
    }
    schema["required"] = json!(["clearance_up_m", "clearance_down_m"]);
}

/// The preset form: a preset and numbers of the car replaced by dotted path.
fn preset_form(overrides: Map<String, Value>) -> Value {
    json!({
        "description": "A preset with some of its numbers replaced: `{\"preset\": \
            \"metro-81-717\", \"overrides\": {\"body.mass\": 30000}}`. `{}` is the default \
            preset, the paper's car.",
        "type": "object",
        "properties": {
            "preset": {
                "description": "A built-in car (`GET /v1/presets`).",
                "type": "string",
                "enum": PRESET_NAMES,
                "default": DEFAULT_PRESET,
            },
            "overrides": {
                "description": "Parameters of the preset replaced by their dotted path in the \
                    full parameter object (docs/reference-vehicle.md), each with its bounds. \
                    The nonlinear elements, which the preset may lack, are added so.",
                "type": "object",
                "properties": overrides,
                "additionalProperties": false,
            },
        },
        "additionalProperties": false,
    })
}

/// `schema` with its `$ref` followed and a nullable `oneOf` read as what it wraps.
fn resolve<'a>(schemas: &'a Value, schema: &'a Value) -> &'a Value {
    if let Some(name) = schema["$ref"].as_str() {
        let name = name.trim_start_matches("#/components/schemas/");
        return resolve(schemas, &schemas[name]);
    }
    let not_null: Vec<&Value> = schema["oneOf"]
        .as_array()
        .into_iter()
        .flatten()
        .filter(|s| s["type"] != "null")
        .collect();
    match not_null[..] {
        [inner] => resolve(schemas, inner),
        _ => schema,
    }
}

/// Every parameter of the full object that an override can set, by dotted path, with its
/// schema (not nullable: an override is a value): the numbers and the contact's law, not the
/// metadata (`name`, `description`, `sources`, `fit`).
fn override_paths(schemas: &Value) -> Map<String, Value> {
    let mut paths = Map::new();
    leaves(schemas, &schemas["VehicleParams"], "", &mut paths);
    paths
}

fn leaves(schemas: &Value, group: &Value, prefix: &str, paths: &mut Map<String, Value>) {
    let properties = resolve(schemas, group)["properties"].as_object();
    for (name, property) in properties.into_iter().flatten() {
        let path = format!("{prefix}{name}");
        let schema = resolve(schemas, property);
        if schema["properties"].is_object() {
            leaves(schemas, schema, &format!("{path}."), paths);
            continue;
        }
        let mut leaf = schema.clone();
        if let Some(types) = schema["type"].as_array() {
            let value = types.iter().find(|t| *t != "null");
            leaf["type"] = value.cloned().unwrap_or_default();
        }
        if !(leaf["type"] == "number" || schema["enum"].is_array()) {
            continue;
        }
        if let Some(description) = property.get("description") {
            leaf["description"] = description.clone();
        }
        paths.insert(path, leaf);
    }
}
