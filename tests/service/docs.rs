//! The OpenAPI document (the committed copy must equal what the server serves), Swagger UI,
//! CORS, presets and limits, health, readiness and metrics.
//!
//! After changing a route or schema, regenerate the committed document with
//! `UPDATE_OPENAPI=1 cargo test --test service openapi` and commit `openapi/openapi.json`.

use std::path::PathBuf;

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::support::{AppOptions, small_study, spawn_app, spawn_app_with};
use metrodyn::sim::car::vehicle::VehicleParams;
use metrodyn::sim::study::Limits;

fn committed_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("openapi/openapi.json")
}

#[tokio::test]
async fn the_committed_openapi_document_is_what_the_server_serves() {
    let app = spawn_app();
    let reply = app.get("/openapi.json").await;
    assert_eq!(reply.status, StatusCode::OK);
    let served = reply.json();
    let path = committed_path();
    if std::env::var_os("UPDATE_OPENAPI").is_some() {
        let text = serde_json::to_string_pretty(&served).unwrap() + "\n";
        std::fs::write(&path, text).expect("write openapi/openapi.json");
    }
    let committed: Value = std::fs::read_to_string(&path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or(Value::Null);
    assert!(
        committed == served,
        "openapi/openapi.json is stale: run `UPDATE_OPENAPI=1 cargo test --test service \
         openapi` and commit it"
    );
}

#[tokio::test]
async fn every_route_is_documented_with_examples() {
    let spec = serde_json::to_value(metrodyn::api::openapi()).unwrap();
    let paths = spec["paths"].as_object().unwrap();
    for (path, methods) in [
        ("/v1/studies", &["post", "get"][..]),
        ("/v1/studies/{id}", &["get", "delete"]),
        ("/v1/studies/{id}/results", &["get"]),
        ("/v1/studies/{id}/power", &["get"]),
        ("/v1/studies/{id}/events", &["get"]),
        ("/v1/studies/{id}/cancel", &["post"]),
        ("/v1/presets", &["get"]),
        ("/v1/presets/{name}", &["get"]),
        ("/v1/limits", &["get"]),
        ("/healthz", &["get"]),
        ("/readyz", &["get"]),
        ("/metrics", &["get"]),
    ] {
        for method in methods {
            let op = &paths[path][method];
            assert!(op.is_object(), "{method} {path} is not documented");
            assert!(op["summary"].is_string() || op["description"].is_string());
            assert!(op["responses"].as_object().is_some_and(|r| !r.is_empty()));
        }
    }
    // Every operation that needs a key says what a missing key and a missing scope answer.
    for (path, item) in paths.iter().filter(|(p, _)| p.starts_with("/v1/")) {
        for (method, op) in item.as_object().unwrap() {
            for status in ["401", "403", "503"] {
                let answer = &op["responses"][status];
                assert!(answer.is_object(), "{method} {path} documents no {status}");
            }
        }
    }
    let schemas = spec["components"]["schemas"].as_object().unwrap();
    let simulators = ["StudyRequest", "StudyResult", "Limits"];
    let services = [
        "Problem",
        "FieldError",
        "StudyResource",
        "StudyPage",
        "Progress",
        "PowerReport",
    ];
    for name in simulators.iter().chain(&services) {
        assert!(schemas.contains_key(*name), "schema {name} missing");
    }
    // The service's own schemas carry an example each.
    for name in services {
        let schema = &schemas[name];
        assert!(
            !schema["example"].is_null() || !schema["examples"].is_null(),
            "{name}"
        );
    }
}

#[tokio::test]
async fn swagger_ui_is_served_from_the_binary() {
    let app = spawn_app();
    let page = app.get("/docs/").await;
    assert_eq!(page.status, StatusCode::OK);
    assert!(page.content_type().starts_with("text/html"));
    assert!(
        !page.text.contains("https://"),
        "the page fetches nothing from the internet"
    );
    let bundle = app.get("/docs/swagger-ui-bundle.js").await;
    assert_eq!(bundle.status, StatusCode::OK);
    assert!(bundle.text.len() > 100_000, "the vendored bundle is served");
}

#[tokio::test]
async fn presets_and_limits_are_the_simulators() {
    let app = spawn_app();
    let list = app.get("/v1/presets").await.json();
    assert_eq!(list[0]["name"], "metro-81-717");
    assert_eq!(list[0]["href"], "/v1/presets/metro-81-717");
    let preset = app.get("/v1/presets/metro-81-717").await.json();
    let expected = serde_json::to_value(VehicleParams::preset("metro-81-717").unwrap()).unwrap();
    assert_eq!(preset, expected);
    let limits = app.get("/v1/limits").await.json();
    assert_eq!(limits, serde_json::to_value(Limits::default()).unwrap());
}

#[tokio::test]
async fn health_readiness_and_metrics_answer() {
    let app = spawn_app();
    assert_eq!(app.get("/healthz").await.json()["status"], "ok");
    assert_eq!(app.get("/readyz").await.json()["status"], "ready");
    let id = app.submit_ok(&small_study()).await;
    app.wait_succeeded(&id).await;
    let metrics = app.get("/metrics").await;
    assert!(metrics.content_type().starts_with("text/plain"));
    for line in [
        "# TYPE metrodyn_queue_pieces gauge",
        "metrodyn_queue_pieces{state=\"queued\"} 0",
        "metrodyn_queue_pieces{state=\"running\"} 0",
        "metrodyn_studies{status=\"succeeded\"} 1",
        "metrodyn_studies{status=\"failed\"} 0",
        "# TYPE metrodyn_simulation_seconds_total counter",
        "metrodyn_workers 2",
    ] {
        assert!(
            metrics.text.lines().any(|l| l == line),
            "{line:?} in\n{}",
            metrics.text
        );
    }
    let seconds: f64 = metrics
        .text
        .lines()
        .find_map(|l| l.strip_prefix("metrodyn_simulation_seconds_total "))
        .unwrap()
        .parse()
        .unwrap();
    assert!(seconds > 0.0);
}

/// A metric's value on a line `name{labels} value` (or `name value`) of an exposition.
fn metric_value(text: &str, name: &str) -> f64 {
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix(&format!("{name} ")));
    line.unwrap_or_else(|| panic!("{name} in\n{text}"))
        .parse()
        .unwrap()
}

#[tokio::test]
async fn metrics_say_where_a_pieces_time_goes() {
    let app = spawn_app();
    let id = app.submit_ok(&small_study()).await;
    app.wait_succeeded(&id).await;
    let pieces = app.get(&format!("/v1/studies/{id}")).await.json()["progress"]["pieces_total"]
        .as_f64()
        .unwrap();
    let runs_in = |text: &str, stage: &str| {
        metric_value(
            text,
            &format!("metrodyn_worker_stage_runs_total{{stage=\"{stage}\"}}"),
        )
    };
    // The study ends with its last write; that worker counts the write and derives after it.
    let mut text = app.get("/metrics").await.text;
    let settled = std::time::Instant::now() + std::time::Duration::from_secs(10);
    while runs_in(&text, "derive") < 1.0 && std::time::Instant::now() < settled {
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
        text = app.get("/metrics").await.text;
    }
    let runs = |stage: &str| runs_in(&text, stage);
    // Every piece is claimed, planned, simulated, encoded and written; the write that ended
    // the study, and no other, derives its figures.
    for stage in ["claim", "compile", "simulate", "encode", "write"] {
        assert_eq!(runs(stage), pieces, "{stage} in\n{text}");
    }
    assert!(pieces > 1.0);
    assert_eq!(runs("derive"), 1.0, "derive in\n{text}");
    // The simulation's seconds are the stored pieces' own (the same clock, summed twice).
    let simulated = metric_value(
        &text,
        "metrodyn_worker_stage_seconds_total{stage=\"simulate\"}",
    );
    let stored = metric_value(&text, "metrodyn_simulation_seconds_total");
    assert!(
        simulated > 0.0 && (simulated - stored).abs() < 1e-6,
        "{text}"
    );
    let bytes = metric_value(&text, "metrodyn_worker_stored_result_bytes_total");
    assert!(
        bytes / pieces > 1e4,
        "a piece's result is tens of kB: {text}"
    );
}

#[tokio::test]
async fn cors_allows_the_configured_origin_only() {
    let app = spawn_app_with(AppOptions {
        cors_origins: vec!["http://dashboard.test".into()],
        ..AppOptions::default()
    });
    let preflight = |origin: &'static str| {
        app.client
            .request(reqwest::Method::OPTIONS, app.url("/v1/studies"))
            .header("origin", origin)
            .header("access-control-request-method", "POST")
            .header(
                "access-control-request-headers",
                "content-type, idempotency-key",
            )
            .send()
    };
    let allowed = preflight("http://dashboard.test").await.unwrap();
    assert_eq!(
        allowed.headers()["access-control-allow-origin"],
        "http://dashboard.test"
    );
    let other = preflight("http://elsewhere.test").await.unwrap();
    assert!(other.headers().get("access-control-allow-origin").is_none());
}

#[tokio::test]
async fn every_html_and_svg_answer_carries_the_security_headers() {
    let app = spawn_app();
    let id = app.submit_ok(&small_study()).await;
    app.wait_succeeded(&id).await;
    let mut pages = vec![
        "/".to_string(),
        "/docs/".to_string(),
        format!("/v1/studies/{id}/report"),
    ];
    pages.extend(
        metrodyn::report::PLOT_NAMES
            .iter()
            .map(|n| format!("/v1/studies/{id}/plots/{n}.svg")),
    );
    for path in pages {
        let reply = app.get(&path).await;
        assert_eq!(reply.status, StatusCode::OK, "{path}");
        let policy = reply.headers["content-security-policy"].to_str().unwrap();
        assert!(policy.contains("default-src 'none'"), "{path}: {policy}");
        assert!(
            policy.contains("frame-ancestors 'none'"),
            "{path}: {policy}"
        );
        assert_eq!(reply.headers["x-content-type-options"], "nosniff", "{path}");
    }
    // The report and the plots run no script at all.
    let report = app.get(&format!("/v1/studies/{id}/report")).await;
    let policy = report.headers["content-security-policy"].to_str().unwrap();
    assert!(!policy.contains("script-src"), "{policy}");
    // Other answers are not sniffed either.
    for path in ["/v1/limits", "/openapi.json", "/v1/nothing"] {
        assert_eq!(
            app.get(path).await.headers["x-content-type-options"],
            "nosniff"
        );
    }
}

fn operation<'a>(spec: &'a Value, path: &str, method: &str) -> &'a Value {
    &spec["paths"][path][method]
}

fn parameter<'a>(op: &'a Value, name: &str) -> &'a Value {
    op["parameters"]
        .as_array()
        .and_then(|ps| ps.iter().find(|p| p["name"] == name))
        .unwrap_or_else(|| panic!("no parameter {name} in {op}"))
}

#[test]
fn the_document_carries_every_limit_the_server_enforces() {
    use metrodyn::sim::study::*;
    let spec = serde_json::to_value(metrodyn::api::openapi()).unwrap();
    // OpenAPI requires `required: true` on every path parameter.
    for (path, methods) in spec["paths"].as_object().unwrap() {
        for (method, op) in methods.as_object().unwrap() {
            for p in op["parameters"].as_array().into_iter().flatten() {
                if p["in"] == "path" {
                    assert_eq!(p["required"], true, "{method} {path} {}", p["name"]);
                }
            }
        }
    }
    let list = operation(&spec, "/v1/studies", "get");
    let limit = &parameter(list, "limit")["schema"];
    assert_eq!(
        (&limit["minimum"], &limit["maximum"]),
        (&json!(1), &json!(100))
    );
    assert_eq!(
        parameter(list, "cursor")["schema"]["pattern"],
        "^[0-9a-fA-F]{32}$"
    );
    let format = &parameter(
        operation(&spec, "/v1/studies/{id}/results", "get"),
        "format",
    );
    assert_eq!(format["schema"]["enum"], json!(["json", "csv"]));
    let submit = operation(&spec, "/v1/studies", "post");
    let key = &parameter(submit, "Idempotency-Key")["schema"];
    assert_eq!(
        (&key["minLength"], &key["maxLength"]),
        (&json!(1), &json!(255))
    );
    for status in ["409", "415", "422"] {
        assert!(submit["responses"][status].is_object(), "POST {status}");
    }
    // The event stream declares its events, not the study resource.
    let events = &operation(&spec, "/v1/studies/{id}/events", "get")["responses"]["200"];
    let stream = &events["content"]["text/event-stream"]["schema"];
    assert_eq!(
        stream["$ref"], "#/components/schemas/StudyEvent",
        "{events}"
    );

    let schemas = &spec["components"]["schemas"];
    let request = &schemas["StudyRequest"]["properties"];
    let bounds = |field: &str| {
        let bound = |key: &str| request[field][key].as_f64();
        (bound("minimum"), bound("maximum"))
    };
    let samples = (Some(MIN_SAMPLES as f64), Some(MAX_SAMPLES as f64));
    assert_eq!(bounds("samples"), samples);
    let realizations = (Some(1.0), Some(f64::from(MAX_REALIZATIONS)));
    assert_eq!(bounds("realizations"), realizations);
    assert_eq!(bounds("dt_s"), (Some(DT_RANGE_S.0), Some(DT_RANGE_S.1)));
    assert_eq!(bounds("warmup_s"), (Some(0.0), Some(MAX_WARMUP_S)));
    assert_eq!(request["speeds_kmh"]["maxItems"], json!(MAX_SPEEDS));
    let fastest = request["speeds_kmh"]["items"]["maximum"].as_f64();
    assert_eq!(fastest, Some(SPEED_RANGE_KMH.1));
    assert_eq!(request["band_hz"]["maxItems"], 2);
    // Each track variant refuses unknown fields, as serde does.
    let variants = schemas["TrackSpec"]["oneOf"].as_array().unwrap();
    assert_eq!(variants.len(), 4);
    for variant in variants {
        assert_eq!(variant["additionalProperties"], false, "{variant}");
    }
    let harmonic = variants
        .iter()
        .find(|v| v["properties"]["kind"]["enum"][0] == "harmonic")
        .unwrap();
    let amplitude = harmonic["properties"]["amplitude_m"]["maximum"].as_f64();
    assert_eq!(amplitude, Some(MAX_IRREGULARITY_M));
}
