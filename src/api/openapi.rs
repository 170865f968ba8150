//! The limits of the study document, written into the OpenAPI document from the constants
//! the validation uses ([`crate::sim::study`]), so the two cannot drift apart.
//!
//! utoipa derives the shapes from the serde types; the bounds live in code (`validate_*`),
//! not in the types, and an internally tagged enum gets no `additionalProperties: false` on
//! its variants although serde refuses unknown fields there. This pass adds both, and the
//! schema of `vehicle` ([`super::vehicle_schema`]: its two shapes, the bound of each number).
//! What no JSON Schema can say (f_n < f_v ≤ the Nyquist frequency of `dt_s`, the shares a_j
//! adding up to 1, the work bound over speeds × variants × realizations × steps, the spectral
//! method needing the random track, a measured profile long enough for the run, the half
//! wheelbase `geometry.a` below `geometry.l`), and what the document leaves to the server of
//! the vehicle's rules that tie the presence or value of one field to another's (a contact's
//! `c_h` and radii only with the `hertz` law, a `c_h` stiff enough at the static wheel load to
//! be in series with a track that gives k3, a stop's `k3_n_m3` only beside its `k_n_m`, a current limit
//! `i_max_a` only with `l_a` > 0; in `overrides`, a nonlinear element's other fields: a stop's
//! both clearances, a contact's law; a nonlinear element needing the time method), is
//! checked on submission and answered 422 naming the
//! field.

use serde_json::{Value, json};

use super::vehicle_schema;

use crate::sim::study::{
    DT_RANGE_S, MAX_COMPONENTS, MAX_IRREGULARITY_M, MAX_MEAN_MM, MAX_PROFILE_POINTS,
    MAX_REALIZATIONS, MAX_SAMPLES, MAX_SPEEDS, MAX_START_M, MAX_TRACK_LENGTH_M, MAX_VARIANCE_MM2,
    MAX_WARMUP_S, MAX_WAVENUMBER_RAD_M, MAX_WEIGHTS, MIN_ALPHA_RAD_M, MIN_SAMPLES, SPEED_RANGE_KMH,
};

/// `doc` with the limits of the study document, and the bearer scheme with its 401 and 403
/// answers on every operation that needs a key (a modifier of the derived document would
/// see no paths: the routes join it later, from the router). The document as JSON, which
/// the server serves: utoipa's types cannot hold all of it (`if`/`then`/`else`, a schema
/// with no `type`, which they write but do not read back).
pub fn with_limits(mut doc: utoipa::openapi::OpenApi) -> Value {
    utoipa::Modify::modify(&super::keys::BearerSecurity, &mut doc);
    let components = doc.components.get_or_insert_with(Default::default);
    components.schemas.extend(vehicle_schema::components());
    let mut value = serde_json::to_value(&doc).expect("an OpenAPI document serializes");
    let schemas = &mut value["components"]["schemas"];
    vehicle_schema::vehicle(schemas);
    study_request(&mut schemas["StudyRequest"]["properties"]);
    nullable_control_laws(schemas);
    schemas["Submission"] = submission(&schemas["StudyRequest"]);
    limits(&mut schemas["Limits"]);
    track(&mut schemas["TrackSpec"]);
    component(&mut schemas["PsdComponent"]);
    database_unavailable(&mut value);
    value
}

/// The name of the shared 503 answer in `components.responses`.
const UNAVAILABLE: &str = "DatabaseUnavailable";

/// The 503 of every operation that reads or writes the database: each `/v1` route (the
/// authentication alone reads the keys) and `/metrics`. One shared answer; an operation that
/// documents its own 503 (the full queue of a submission, readiness) keeps it.
fn database_unavailable(doc: &mut Value) {
    let answer = json!({
        "description": "The database does not answer (down, restarting, unreachable): retry \
            after `Retry-After` seconds. Nothing was changed, or (a submission whose answer \
            was lost) a retry with the same `Idempotency-Key` returns the study it made",
        "headers": {"Retry-After": {"description": "Seconds to wait",
            "schema": {"type": "integer", "format": "int64", "minimum": 0}}},
        "content": {crate::http::problem::PROBLEM_JSON:
            {"schema": {"$ref": "#/components/schemas/Problem"}}},
    });
    doc["components"]["responses"][UNAVAILABLE] = answer;
    let Some(paths) = doc["paths"].as_object_mut() else {
        return;
    };
    let reference = json!({"$ref": format!("#/components/responses/{UNAVAILABLE}")});
    for (path, item) in paths {
        if !(path.starts_with("/v1/") || path == "/metrics") {
            continue;
        }
        let Some(item) = item.as_object_mut() else {
            continue;
        };
        let answers = item.values_mut().filter_map(|op| op.get_mut("responses"));
        for op in answers.filter_map(Value::as_object_mut) {
            op.entry("503").or_insert_with(|| reference.clone());
        }
    }
}

/// `control_laws` nullable by `oneOf`, the form in which an optional input with required
/// fields of its own reads as an addition (docs/api-policy.md). The inputs that name a
/// variant take the built-in ones, as released: a controlled variant is named by its
/// `control_laws` entry, and a design evaluates one by its `control_law`.
fn nullable_control_laws(schemas: &mut Value) {
    let laws = &mut schemas["StudyRequest"]["properties"]["control_laws"];
    let description = laws["description"].take();
    laws.as_object_mut()
        .expect("an object")
        .remove("description");
    *laws = json!({"description": description, "oneOf": [laws.take(), {"type": "null"}]});
}

/// The body of `POST /v1/studies`: the study document, bounds and all, and the `notify` that
/// the API takes off it (docs/webhooks.md). Derived from the document's schema rather than
/// composed with `allOf`, which its `additionalProperties: false` would make unsatisfiable.
fn submission(study: &Value) -> Value {
    let mut body = study.clone();
    // Nullable by `oneOf`, like an `Option` the generator writes (docs/api-policy.md).
    body["properties"]["notify"] =
        json!({"oneOf": [{"$ref": "#/components/schemas/NotifyRequest"}, {"type": "null"}]});
    body["description"] = Value::from(
        "The study document (docs/model.md §4) and, beside it, the webhook of the study \
         (`notify`, docs/webhooks.md); every field is optional. Unknown fields are errors.",
    );
    body
}

/// Merge the keys of `extra` into the schema object `schema`.
fn add(schema: &mut Value, extra: Value) {
    if let (Some(schema), Value::Object(extra)) = (schema.as_object_mut(), extra) {
        schema.extend(extra);
    }
}

fn range(lo: f64, hi: f64) -> Value {
    json!({"minimum": lo, "maximum": hi})
}

fn study_request(p: &mut Value) {
    let (slow, fast) = SPEED_RANGE_KMH;
    add(
        &mut p["speeds_kmh"],
        json!({"minItems": 1, "maxItems": MAX_SPEEDS, "uniqueItems": true}),
    );
    add(&mut p["speeds_kmh"]["items"], range(slow, fast));
    add(
        &mut p["variants"],
        json!({"minItems": 1, "maxItems": 2, "uniqueItems": true}),
    );
    add(
        &mut p["realizations"],
        json!({"minimum": 1, "maximum": MAX_REALIZATIONS}),
    );
    add(
        &mut p["samples"],
        json!({"minimum": MIN_SAMPLES, "maximum": MAX_SAMPLES}),
    );
    add(&mut p["dt_s"], range(DT_RANGE_S.0, DT_RANGE_S.1));
    add(&mut p["warmup_s"], range(0.0, MAX_WARMUP_S));
    // f_v ≤ the Nyquist frequency 0.5/dt_s, at most 0.5/(the smallest dt_s).
    add(&mut p["band_hz"], json!({"minItems": 2, "maxItems": 2}));
    add(&mut p["band_hz"]["items"], range(0.0, 0.5 / DT_RANGE_S.0));
    add(&mut p["design_speed_kmh"], json!({"exclusiveMinimum": 0}));
}

fn limits(schema: &mut Value) {
    if let Some(props) = schema["properties"].as_object_mut() {
        for limit in props.values_mut() {
            add(limit, json!({"exclusiveMinimum": 0}));
        }
    }
}

fn track(schema: &mut Value) {
    let Some(variants) = schema["oneOf"].as_array_mut() else {
        return;
    };
    let h = MAX_IRREGULARITY_M;
    let start = range(-MAX_START_M, MAX_START_M);
    let length = json!({"exclusiveMinimum": 0, "maximum": MAX_TRACK_LENGTH_M});
    for variant in variants {
        add(variant, json!({"additionalProperties": false}));
        let kind = variant["properties"]["kind"]["enum"][0]
            .as_str()
            .map(str::to_owned);
        let p = &mut variant["properties"];
        match kind.as_deref() {
            Some("random") => {
                add(&mut p["variance_mm2"], range(0.0, MAX_VARIANCE_MM2));
                add(&mut p["mean_mm"], range(-MAX_MEAN_MM, MAX_MEAN_MM));
                add(&mut p["coherence"], range(0.0, 1.0));
                add(
                    &mut p["weights"],
                    json!({"minimum": 2, "maximum": MAX_WEIGHTS, "multipleOf": 2}),
                );
                add(
                    &mut p["components"],
                    json!({"minItems": 1, "maxItems": MAX_COMPONENTS}),
                );
                // `"track": {"variance_mm2": 10}` is the random track: `kind` may be left out.
                if let Some(required) = variant["required"].as_array_mut() {
                    required.retain(|name| name != "kind");
                }
            }
            Some("harmonic") => {
                add(&mut p["amplitude_m"], range(0.0, h));
                add(&mut p["wavelength_m"], length.clone());
                let turn = std::f64::consts::TAU;
                add(&mut p["right_phase_rad"], range(-turn, turn));
            }
            Some("bump") => {
                add(&mut p["height_m"], range(-h, h));
                add(&mut p["length_m"], length.clone());
                add(&mut p["start_m"], start.clone());
            }
            Some("measured") => {
                add(&mut p["spacing_m"], length.clone());
                for rail in ["left_m", "right_m"] {
                    add(
                        &mut p[rail],
                        json!({"minItems": 2, "maxItems": MAX_PROFILE_POINTS}),
                    );
                    add(&mut p[rail]["items"], range(-h, h));
                }
                add(&mut p["start_m"], start.clone());
            }
            _ => {}
        }
    }
}

fn component(schema: &mut Value) {
    add(schema, json!({"additionalProperties": false}));
    let p = &mut schema["properties"];
    add(
        &mut p["alpha_rad_m"],
        range(MIN_ALPHA_RAD_M, MAX_WAVENUMBER_RAD_M),
    );
    add(&mut p["omega_rad_m"], range(0.0, MAX_WAVENUMBER_RAD_M));
    add(&mut p["a"], range(0.0, 1.0));
}
