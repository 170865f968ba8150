//! Results and power curve as JSON and CSV, compared number for number with the simulator
//! called directly on the same study.

use std::io::Write;
use std::process::{Command, Stdio};

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::support::{
    AppOptions, TestApp, direct_result, parse, small_study, spawn_app, spawn_app_with,
};
use metrodyn::sim::{self, StudyResult};

async fn finished(app: &TestApp, study: &Value) -> String {
    let id = app.submit_ok(study).await;
    app.wait_succeeded(&id).await;
    id
}

/// What `metrodyn run` prints for `study` (JSON, or CSV with `--csv`).
pub(crate) fn cli_run(study: &Value, csv: bool) -> String {
    let mut command = Command::new(env!("CARGO_BIN_EXE_metrodyn"));
    command.args(["run", "-"]);
    if csv {
        command.arg("--csv");
    }
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start metrodyn run");
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(study.to_string().as_bytes()).unwrap();
    drop(stdin);
    let output = child.wait_with_output().expect("metrodyn run");
    assert!(output.status.success(), "metrodyn run failed");
    String::from_utf8(output.stdout).expect("UTF-8")
}

fn assert_crlf_csv(text: &str) {
    assert!(!text.is_empty(), "empty CSV");
    assert!(text.ends_with("\r\n"), "CSV rows end with CRLF");
    assert!(
        !text.replace("\r\n", "").contains('\n'),
        "bare LF in CSV: {text:?}"
    );
}

#[tokio::test]
async fn the_default_study_gives_what_the_simulator_gives() {
    let app = spawn_app();
    let id = finished(&app, &json!({})).await;
    let expected = direct_result(&json!({}));

    let reply = app.get(&format!("/v1/studies/{id}/results")).await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.text);
    assert!(reply.content_type().starts_with("application/json"));
    let got = reply.json();
    assert_eq!(got, expected);
    assert_eq!(got["partial"], false);
    assert_eq!(got["pieces_done"], 14);

    let csv = app
        .get_accept(&format!("/v1/studies/{id}/results"), "text/csv")
        .await;
    assert_eq!(csv.status, StatusCode::OK);
    assert!(csv.content_type().starts_with("text/csv"));
    let expected: StudyResult = serde_json::from_value(expected).unwrap();
    assert_eq!(csv.text, sim::results_csv(&expected));
    assert_crlf_csv(&csv.text);
    // One row per speed × variant under the header.
    assert_eq!(csv.text.split("\r\n").filter(|l| !l.is_empty()).count(), 15);
}

#[tokio::test]
async fn results_are_what_metrodyn_run_prints() {
    let app = spawn_app();
    let study = json!({
        "vehicle": {"preset": "metro-81-717", "overrides": {"variants.spring.c2": 40000}},
        "speeds_kmh": [50, 90], "samples": 4096, "warmup_s": 1, "seed": 5
    });
    let id = finished(&app, &study).await;
    let json = app.get(&format!("/v1/studies/{id}/results")).await.json();
    let printed: Value = serde_json::from_str(&cli_run(&study, false)).expect("CLI JSON");
    assert_eq!(json, printed);
    let csv = app
        .get(&format!("/v1/studies/{id}/results?format=csv"))
        .await;
    assert_eq!(csv.text, cli_run(&study, true));
}

#[tokio::test]
async fn an_overridden_vehicle_gives_what_the_simulator_gives() {
    let app = spawn_app();
    let study = json!({
        "vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": 30000}},
        "speeds_kmh": [60, 80], "samples": 4096, "warmup_s": 1
    });
    let id = finished(&app, &study).await;
    let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(got, direct_result(&study));
    assert_eq!(parse(&study).vehicle().body.mass, 30000.0);
    // The override reached the simulation: the paper's car gives other numbers.
    assert_ne!(got["pieces"], direct_result(&small_study())["pieces"]);

    let csv = app
        .get(&format!("/v1/studies/{id}/results?format=csv"))
        .await;
    let expected: StudyResult = serde_json::from_value(got).unwrap();
    assert_eq!(csv.text, sim::results_csv(&expected));
    assert_crlf_csv(&csv.text);
}

#[tokio::test]
async fn a_full_vehicle_object_from_the_preset_route_runs_as_given() {
    let app = spawn_app();
    let mut vehicle = app.get("/v1/presets/metro-81-717").await.json();
    vehicle["body"]["mass"] = json!(33000.0);
    let study = json!({"vehicle": vehicle, "speeds_kmh": [70], "samples": 4096, "warmup_s": 1});
    let id = finished(&app, &study).await;
    let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(got, direct_result(&study));
    assert_eq!(parse(&study).vehicle().body.mass, 33000.0);
}

#[tokio::test]
async fn the_power_curve_is_the_simulators_as_json_and_csv() {
    let app = spawn_app();
    let id = finished(&app, &small_study()).await;
    let expected = direct_result(&small_study());
    let power = app.get(&format!("/v1/studies/{id}/power")).await;
    assert_eq!(power.status, StatusCode::OK, "{}", power.text);
    let power = power.json();
    assert_eq!(power["power_curve"], expected["power_curve"]);
    assert_eq!(power["partial"], false);
    assert_eq!(power["pieces_total"], 4);

    let csv = app
        .get_accept(&format!("/v1/studies/{id}/power"), "text/csv")
        .await;
    assert!(csv.content_type().starts_with("text/csv"));
    let expected: StudyResult = serde_json::from_value(expected).unwrap();
    assert_eq!(csv.text, sim::power_csv(&expected));
    assert_crlf_csv(&csv.text);
}

#[tokio::test]
async fn the_format_parameter_wins_over_accept_and_unknown_formats_are_refused() {
    let app = spawn_app();
    let id = finished(&app, &small_study()).await;
    let path = format!("/v1/studies/{id}/results");
    let json = app
        .get_accept(&format!("{path}?format=json"), "text/csv")
        .await;
    assert!(json.content_type().starts_with("application/json"));
    let csv = app
        .get_accept(&path, "text/html;q=0.9, text/csv, application/json;q=0.5")
        .await;
    assert!(csv.content_type().starts_with("text/csv"));
    let any = app.get_accept(&path, "*/*").await;
    assert!(any.content_type().starts_with("application/json"));
    app.get_accept(&path, "application/xml")
        .await
        .assert_problem(406, None);
    app.get(&format!("{path}?format=xml"))
        .await
        .assert_problem(400, Some("format"));
}

/// A study still queued (here on a node with no workers, so nothing ever takes it up) shows
/// its modal tables in its results as soon as they are stored at submission, the same tables
/// the finished study reports.
#[tokio::test]
async fn a_queued_study_shows_its_modal_tables() {
    let app = spawn_app_with(AppOptions {
        workers: 0,
        ..AppOptions::default()
    });
    let id = app.submit_ok(&small_study()).await;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
    let result = loop {
        let result = app.get(&format!("/v1/studies/{id}/results")).await.json();
        if !result["modal"]["spring"].is_null() || std::time::Instant::now() > deadline {
            break result;
        }
        tokio::time::sleep(std::time::Duration::from_millis(50)).await;
    };
    assert_eq!(result["partial"], true);
    assert_eq!(result["pieces_done"], 0);
    assert_eq!(result["modal"], direct_result(&small_study())["modal"]);
}

/// A final study's figures are derived once and stored (by the worker that completed the last
/// piece): every read answers the same bytes, the power route is the power part of the
/// results, and the report page and the charts come from the same result.
#[tokio::test]
async fn a_finished_study_is_read_from_its_stored_figures() {
    let app = spawn_app();
    let id = finished(&app, &small_study()).await;
    let results = app.get(&format!("/v1/studies/{id}/results")).await;
    assert_eq!(results.status, StatusCode::OK);
    assert_eq!(results.content_type(), "application/json");
    let again = app.get(&format!("/v1/studies/{id}/results")).await;
    assert_eq!(results.text, again.text);
    let result = results.json();
    assert_eq!(result["partial"], false);
    assert_eq!(result, direct_result(&small_study()));
    assert!(!result["modal"]["spring"].is_null(), "{}", result["modal"]);
    let power = app.get(&format!("/v1/studies/{id}/power")).await;
    assert_eq!(power.content_type(), "application/json");
    assert_eq!(
        power.json(),
        json!({"partial": false, "pieces_done": result["pieces_done"],
               "pieces_total": result["pieces_total"], "power_curve": result["power_curve"]})
    );
    let page = app.get(&format!("/v1/studies/{id}/report")).await;
    assert_eq!(page.status, StatusCode::OK);
    assert_eq!(
        page.text,
        app.get(&format!("/v1/studies/{id}/report")).await.text
    );
    assert!(page.text.contains("<section id=\"modal\">"));
    let chart = app
        .get(&format!("/v1/studies/{id}/plots/smoothness.svg"))
        .await;
    assert_eq!(chart.status, StatusCode::OK);
    let csv = app
        .get(&format!("/v1/studies/{id}/results?format=csv"))
        .await;
    assert_eq!(csv.text, cli_run(&small_study(), true));
}
