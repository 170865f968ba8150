//! Results and power curve as JSON and CSV, compared number for number with the simulator
//! called directly on the same study; the CSV read with the `csv` crate and compared field by
//! field with the JSON.

use std::io::Write;
use std::process::{Command, Stdio};

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::support::{
    AppOptions, TestApp, direct_result, parse, small_study, spawn_app, spawn_app_with,
};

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

/// The header and the records of a CSV body, read by the `csv` crate (RFC 4180: quoted
/// fields, every record as long as the header).
fn read_csv(text: &str) -> (Vec<String>, Vec<csv::StringRecord>) {
    assert_crlf_csv(text);
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader
        .headers()
        .expect("a header")
        .iter()
        .map(String::from)
        .collect();
    let records = reader
        .records()
        .collect::<Result<_, _>>()
        .unwrap_or_else(|e| panic!("not CSV ({e}): {text}"));
    (header, records)
}

/// `field` is `expected` within half a unit of its last printed digit (exact for the
/// shortest round-trip form printed today, and still right were fewer digits printed); an
/// empty field stands for a missing or non-finite value.
fn assert_printed(field: &str, expected: Option<f64>, what: &str) {
    let Some(expected) = expected.filter(|x| x.is_finite()) else {
        assert_eq!(field, "", "{what}: no value, printed {field:?}");
        return;
    };
    let got: f64 = field
        .parse()
        .unwrap_or_else(|_| panic!("{what}: {field:?} is not a number"));
    let (mantissa, exponent) = field.split_once(['e', 'E']).unwrap_or((field, "0"));
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let exponent: i32 = exponent.parse().expect("an exponent");
    let half_unit = 0.5 * 10f64.powi(exponent - decimals);
    assert!(
        (got - expected).abs() <= half_unit + 4.0 * f64::EPSILON * expected.abs(),
        "{what}: printed {field}, the JSON holds {expected}"
    );
}

/// The results CSV against the results JSON: a row per piece in order; the speed, variant,
/// control law (empty for a passive variant), each swept parameter and each indicator (its unit in the header) of the piece; whether
/// all passed and which failed.
pub(crate) fn assert_results_csv(text: &str, result: &Value) {
    let (header, rows) = read_csv(text);
    let pieces = result["pieces"].as_array().expect("pieces");
    assert_eq!(rows.len(), pieces.len(), "a row per piece");
    let mut paths: Vec<String> = Vec::new();
    let mut indicators: Vec<(String, String)> = Vec::new();
    for p in pieces {
        for path in p["parameters"]
            .as_object()
            .into_iter()
            .flat_map(|m| m.keys())
        {
            if !paths.contains(path) {
                paths.push(path.clone());
            }
        }
        for (name, c) in p["indicators"].as_object().expect("indicators") {
            let column = (
                name.clone(),
                format!("{name} ({})", c["unit"].as_str().unwrap()),
            );
            if !indicators.contains(&column) {
                indicators.push(column);
            }
        }
    }
    let column = |name: &str| -> usize {
        let at: Vec<usize> = (0..header.len()).filter(|&k| header[k] == name).collect();
        assert_eq!(at.len(), 1, "column {name:?} once in {header:?}");
        at[0]
    };
    assert_eq!(&header[..3], ["speed_kmh", "variant", "control_law"]);
    assert_eq!(&header[header.len() - 2..], ["all_pass", "failed"]);
    assert_eq!(
        header.len(),
        5 + paths.len() + indicators.len(),
        "{header:?}"
    );
    for (k, (row, piece)) in rows.iter().zip(pieces).enumerate() {
        let what = |c: &str| format!("row {k}, {c}");
        assert_printed(&row[0], piece["speed_kmh"].as_f64(), &what("speed_kmh"));
        assert_eq!(
            &row[1],
            piece["variant"].as_str().unwrap(),
            "{}",
            what("variant")
        );
        let law = piece["control_law"].as_str().unwrap_or("");
        assert_eq!(&row[2], law, "{}", what("control_law"));
        for path in &paths {
            let value = piece["parameters"][path].as_f64();
            assert_printed(&row[column(path)], value, &what(path));
        }
        for (name, title) in &indicators {
            let value = piece["indicators"][name]["value"].as_f64();
            assert_printed(&row[column(title)], value, &what(title));
        }
        let failed: Vec<&str> = piece["indicators"]
            .as_object()
            .unwrap()
            .iter()
            .filter(|(_, c)| c["pass"] == false)
            .map(|(n, _)| n.as_str())
            .collect();
        assert_eq!(&row[header.len() - 2], failed.is_empty().to_string());
        let printed: Vec<&str> = row[header.len() - 1].split_whitespace().collect();
        assert_eq!(printed, failed, "{}", what("failed"));
    }
}

/// The power CSV against the power curve of the results JSON, point for point.
fn assert_power_csv(text: &str, result: &Value) {
    let (header, rows) = read_csv(text);
    let columns = ["speed_kmh", "power_w", "min_w", "max_w"];
    assert_eq!(header, columns);
    let curve = result["power_curve"].as_array().expect("a power curve");
    assert!(!curve.is_empty());
    assert_eq!(rows.len(), curve.len(), "a row per point");
    for (k, (row, point)) in rows.iter().zip(curve).enumerate() {
        for (n, name) in columns.iter().enumerate() {
            assert_printed(&row[n], point[name].as_f64(), &format!("point {k}, {name}"));
        }
    }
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
    assert_results_csv(&csv.text, &expected);
    // One row per speed × variant under the header.
    assert_eq!(read_csv(&csv.text).1.len(), 14);
}

/// Where a wheel would lift, the result and the report page say the linear model stops there,
/// at those speeds, naming the element that answers it; a gentle track says nothing.
#[tokio::test]
async fn the_speeds_where_a_wheel_would_lift_are_stated_in_the_result_and_the_report() {
    let app = spawn_app();
    let id = finished(&app, &small_study()).await;
    let result = app.get(&format!("/v1/studies/{id}/results")).await.json();
    let pieces = result["pieces"].as_array().unwrap();
    for variant in ["spring", "electromechanical"] {
        let lifting: Vec<f64> = pieces
            .iter()
            .filter(|p| p["variant"] == variant)
            .filter(|p| {
                p["indicators"]["wheel_unloading"]["value"]
                    .as_f64()
                    .unwrap()
                    > 1.0
            })
            .map(|p| p["speed_kmh"].as_f64().unwrap())
            .collect();
        assert!(
            !lifting.is_empty(),
            "the paper's track lifts a wheel at 80 km/h"
        );
        let breach = &result["linear_limits"][variant][0];
        assert_eq!(breach["indicator"], "wheel_unloading");
        assert_eq!(breach["element"], "contact.law");
        assert_eq!(breach["speeds_kmh"], json!(lifting));
    }
    let page = app.get(&format!("/v1/studies/{id}/report")).await.text;
    let section = &page[page.find("id=\"linear-limits\"").expect("the section")..];
    let section = &section[..section.find("</section>").unwrap()];
    assert!(
        section.contains("contact.law") && section.contains("80 km/h"),
        "{section}"
    );

    let gentle = json!({"speeds_kmh": [60], "samples": 4096,
        "track": {"kind": "harmonic", "amplitude_m": 0.0005, "wavelength_m": 20}});
    let id = finished(&app, &gentle).await;
    let result = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(result["linear_limits"], json!({}));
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
    assert_results_csv(&csv.text, &json);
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
    assert_results_csv(&csv.text, &got);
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
    assert_power_csv(&csv.text, &expected);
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
