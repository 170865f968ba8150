//! Design studies through HTTP: sweeps as pieces of one study, their results, CSV and errors.

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::results::assert_results_csv;
use crate::support::{assert_a_cancel_frees_the_worker, direct_result, spawn_app};

fn sweep_study() -> Value {
    json!({"speeds_kmh": [60, 100], "variants": ["electromechanical"], "method": "spectral",
        "sweep": {"parameters": [
            {"path": "variants.electromechanical.r_n", "values": [30, 270]},
            {"path": "variants.electromechanical.k_e", "from": 1600, "to": 3400, "steps": 3}]}})
}

#[tokio::test]
async fn a_sweep_runs_as_pieces_of_one_study_and_equals_the_plain_studies() {
    let app = spawn_app();
    let study = sweep_study();
    let id = app.submit_ok(&study).await;
    let done = app.wait_succeeded(&id).await;
    assert_eq!(done["progress"]["pieces_total"], 12);
    let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(got, direct_result(&study));
    assert_eq!(got["cases"].as_array().unwrap().len(), 6);
    // Case 5: r_n = 270, k_e = 3400; its 100 km/h piece is piece 11.
    let piece = &got["pieces"][11];
    assert_eq!(
        piece["parameters"],
        json!({"variants.electromechanical.r_n": 270.0, "variants.electromechanical.k_e": 3400.0})
    );
    let plain = direct_result(
        &json!({"speeds_kmh": [60, 100], "variants": ["electromechanical"],
        "method": "spectral", "vehicle": {"preset": "metro-81-717", "overrides":
        {"variants.electromechanical.r_n": 270, "variants.electromechanical.k_e": 3400}}}),
    );
    assert_eq!(piece["indicators"], plain["pieces"][1]["indicators"]);
    assert_eq!(got["cases"][5]["power_curve"], plain["power_curve"]);

    let csv = app
        .get_accept(&format!("/v1/studies/{id}/results"), "text/csv")
        .await;
    assert_eq!(csv.status, StatusCode::OK);
    let header = csv.text.lines().next().unwrap();
    assert!(
        header.starts_with(
            "speed_kmh,variant,control_law,variants.electromechanical.k_e,variants.electromechanical.r_n,"
        ),
        "{header}"
    );
    assert_results_csv(&csv.text, &got);
}

#[tokio::test]
async fn bad_sweeps_are_refused_naming_the_field() {
    let app = spawn_app();
    let cases = [
        (
            json!({"sweep": {"parameters": [{"path": "body.colour", "values": [1]}]}}),
            "sweep.parameters[0].path",
        ),
        (
            json!({"sweep": {"parameters": [{"path": "body.mass", "values": [3e4, -1]}]}}),
            "sweep.parameters[0].values[1]",
        ),
        (
            json!({"sweep": {"parameters": [{"path": "body.mass", "from": 1e4, "to": 3e4}]}}),
            "sweep.parameters[0].steps",
        ),
        (
            json!({"sweep": {"parameters": [{"path": "body.mass", "from": 2e4, "to": 4e4, "steps": 100},
            {"path": "bogie.mass", "from": 5e3, "to": 8e3, "steps": 10}]}}),
            "sweep",
        ),
        (json!({"sweep": {"params": []}}), "sweep"),
    ];
    for (study, field) in cases {
        let reply = app.submit(&study).await;
        reply.assert_problem(422, Some(field));
    }
    assert!(app.all_ids().await.is_empty(), "nothing is stored");
}

#[tokio::test]
async fn an_optimisation_runs_its_starts_as_pieces_and_reports_the_optimum() {
    let app = spawn_app();
    let study = json!({"speeds_kmh": [60],
        "optimize": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 400}],
            "objective": {"maximize": "power_total"}, "subject_to": ["C1", "C2"], "max_evaluations": 24, "starts": 3}});
    let id = app.submit_ok(&study).await;
    let done = app.wait_succeeded(&id).await;
    assert_eq!(done["progress"]["pieces_total"], 3);
    let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(got, direct_result(&study));
    assert_eq!(got["evaluations"].as_array().unwrap().len(), 24);
    let optimum = &got["optimum"];
    assert_eq!(optimum["feasible"], true);
    let best = optimum["objective"].as_f64().unwrap();
    let traced = got["evaluations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["feasible"] == true)
        .map(|e| e["objective"].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(best, traced);
    assert_eq!(
        optimum["pieces"][0]["indicators"]["power_total"]["value"],
        best
    );
}

#[tokio::test]
async fn a_calibration_reports_fitted_values_residuals_and_bounds() {
    let app = spawn_app();
    let study = json!({"speeds_kmh": [60, 100],
        "calibrate": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 2000}],
            "targets": [{"indicator": "power_total", "speed_kmh": 60, "value": 46},
                        {"indicator": "power_total", "speed_kmh": 100, "value": 189}],
            "max_evaluations": 30, "starts": 2}});
    let id = app.submit_ok(&study).await;
    app.wait_succeeded(&id).await;
    let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
    let c = &got["calibration"];
    assert!(
        c["fitted"]["variants.electromechanical.r_n"].is_number(),
        "{c}"
    );
    assert_eq!(c["residuals"].as_array().unwrap().len(), 2);
    assert!(c["at_bound"].is_array());
    let bad = app
        .submit(
            &json!({"calibrate": {"parameters": [{"path": "body.mass", "min": 2e4, "max": 3e4}],
            "targets": [{"indicator": "power", "speed_kmh": 60, "value": 46}]}}),
        )
        .await;
    bad.assert_problem(422, Some("calibrate.targets[0].indicator"));
}

/// A cancel stops an optimisation inside its start, not after it: the one worker, busy with a
/// start whose evaluations are long time-domain runs, is free again within about a heartbeat.
#[tokio::test]
async fn a_cancel_interrupts_a_running_optimisation_start() {
    let long = json!({"speeds_kmh": [60], "method": "time", "realizations": 8,
        "samples": 131072,
        "optimize": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 400}],
            "objective": {"maximize": "power_total"}, "max_evaluations": 40, "starts": 1}});
    // The start is 41 evaluations of 8 runs of 135k steps: 44 million steps, well over 10 s
    // of CPU (the single piece of `a_cancel_interrupts_the_running_piece…` is 26 million).
    assert_a_cancel_frees_the_worker(&long).await;
}
