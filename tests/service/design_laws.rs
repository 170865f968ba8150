//! Design studies over control-law parameters (`control_laws.<name>.<field>`) through HTTP:
//! a sweep of a law's gain equal to the plain studies with that gain, an optimisation and a
//! calibration of a controlled variant, and every bad path, value or variant a 422 naming it.

use serde_json::{Value, json};

use crate::results::assert_results_csv;
use crate::support::{direct_result, spawn_app};

const GAIN: &str = "control_laws.sky.c_sky_n_s_m";

fn sky() -> Value {
    json!({"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000})
}

/// A short controlled study at one speed, the passive electromechanical car beside it.
fn controlled(extra: Value) -> Value {
    let mut study = json!({"speeds_kmh": [80], "samples": 4096, "warmup_s": 1, "seed": 11,
        "variants": ["electromechanical"], "control_laws": [sky()]});
    study
        .as_object_mut()
        .unwrap()
        .extend(extra.as_object().unwrap().clone());
    study
}

/// The plain study with the skyhook gain written into its law.
fn with_gain(c_sky: f64) -> Value {
    let mut plain = controlled(json!({}));
    plain["control_laws"][0]["c_sky_n_s_m"] = json!(c_sky);
    plain
}

#[tokio::test]
async fn a_sweep_of_a_law_gain_equals_the_plain_studies_with_that_gain() {
    let app = spawn_app();
    let gains = [20000.0, 60000.0, 120000.0];
    let study = controlled(json!({"sweep": {"parameters": [{"path": GAIN, "values": gains}]}}));
    let id = app.submit_ok(&study).await;
    let done = app.wait_succeeded(&id).await;
    assert_eq!(done["progress"]["pieces_total"], 6, "3 cases × 2 variants");
    let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(got, direct_result(&study));
    let mut seen: Vec<Value> = Vec::new();
    for (case, gain) in gains.iter().enumerate() {
        // Each case: the electromechanical piece, then the sky one.
        let (passive, piece) = (&got["pieces"][2 * case], &got["pieces"][2 * case + 1]);
        assert_eq!(
            (
                passive["control_law"].as_str(),
                piece["control_law"].as_str()
            ),
            (None, Some("sky"))
        );
        assert_eq!(piece["parameters"], json!({GAIN: gain}));
        let plain = direct_result(&with_gain(*gain));
        assert_eq!(
            piece["indicators"], plain["pieces"][1]["indicators"],
            "c_sky = {gain}"
        );
        assert_eq!(passive["indicators"], plain["pieces"][0]["indicators"]);
        for name in ["en12299_awz1", "zdd1", "power_total", "harvested_fraction"] {
            let value = &piece["indicators"][name]["value"];
            assert!(value.is_number(), "{name}");
            assert!(
                !seen.contains(value),
                "{name} at c_sky = {gain} equals another case's"
            );
            seen.push(value.clone());
        }
    }
    let csv = app
        .get_accept(&format!("/v1/studies/{id}/results"), "text/csv")
        .await
        .text;
    assert!(
        csv.starts_with(&format!("speed_kmh,variant,control_law,{GAIN},")),
        "{csv}"
    );
    assert_results_csv(&csv, &got);
    assert!(
        csv.contains("\r\n80,electromechanical,sky,120000,"),
        "{csv}"
    );
    // The sweep chart draws the controlled variant against its gain; the report's design
    // section gives it a column.
    let chart = app.get(&format!("/v1/studies/{id}/plots/sweep.svg")).await;
    assert_eq!(chart.status, 200);
    assert!(chart.text.contains("sky (controlled)") && chart.text.contains("c_sky_n_s_m"));
    let report = app.get(&format!("/v1/studies/{id}/report")).await.text;
    assert!(
        report.contains("[v] sky (controlled), km/h"),
        "the design section"
    );
    assert!(report.contains("of 2</td>"), "pieces done of the case's 2");
}

#[tokio::test]
async fn an_optimisation_of_a_law_gain_improves_on_its_start() {
    let app = spawn_app();
    // The harvested power of skyhook peaks inside the range: at c_sky = 0 the law keeps
    // r_max, and a stiff law clips to r_min, where the load takes a small share.
    let study = controlled(json!({"optimize": {
        "parameters": [{"path": GAIN, "min": 0, "max": 300000}],
        "objective": {"maximize": "power_total"}, "subject_to": "none",
        "max_evaluations": 12, "starts": 1}}));
    let id = app.submit_ok(&study).await;
    let done = app.wait_succeeded(&id).await;
    // The law evaluated defaults to the one the path names, and the method to time.
    assert_eq!(done["request"]["optimize"]["control_law"], "sky");
    assert_eq!(done["request"]["optimize"]["variant"], "electromechanical");
    assert_eq!(done["request"]["method"], "time");
    let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(got, direct_result(&study));
    let evaluations = got["evaluations"].as_array().unwrap();
    assert_eq!(evaluations.len(), 12);
    let optimum = &got["optimum"];
    let best = optimum["objective"].as_f64().unwrap();
    let objective = |e: &Value| e["objective"].as_f64().unwrap();
    let start = objective(&evaluations[0]);
    assert!(
        best > 1.2 * start,
        "{best} W against {start} W at the start"
    );
    let most = evaluations
        .iter()
        .map(objective)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(best, most);
    // The optimum is the sky variant at the gain found, as a plain study with that gain.
    let gain = optimum["parameters"][GAIN].as_f64().unwrap();
    assert!(gain > 0.0 && gain < 300000.0, "{gain}");
    let piece = &optimum["pieces"][0];
    assert_eq!(
        (&piece["variant"], &piece["control_law"]),
        (&json!("electromechanical"), &json!("sky"))
    );
    let plain = direct_result(&with_gain(gain));
    assert_eq!(piece["indicators"], plain["pieces"][1]["indicators"]);
    assert_eq!(piece["indicators"]["power_total"]["value"], best);
}

#[tokio::test]
async fn a_calibration_of_a_law_and_the_car_recovers_them() {
    let app = spawn_app();
    // Targets made by the model itself at c_sky = 90000 and k_e = 2600: the fit must find
    // both (mixed paths: a law's gain and a vehicle parameter).
    let mut truth = with_gain(90000.0);
    truth["vehicle"] = json!({"preset": "metro-81-717",
        "overrides": {"variants.electromechanical.k_e": 2600}});
    let truth = direct_result(&truth);
    let at = |name: &str| truth["pieces"][1]["indicators"][name]["value"].clone();
    let study = controlled(json!({"calibrate": {
        "parameters": [{"path": GAIN, "min": 20000, "max": 200000},
                       {"path": "variants.electromechanical.k_e", "min": 1600, "max": 3400}],
        "targets": [{"indicator": "power_total", "speed_kmh": 80, "value": at("power_total")},
                    {"indicator": "en12299_awz1", "speed_kmh": 80, "value": at("en12299_awz1")}],
        "max_evaluations": 40, "starts": 1}}));
    let id = app.submit_ok(&study).await;
    app.wait_succeeded(&id).await;
    let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
    let c = &got["calibration"];
    let fitted = |path: &str| c["fitted"][path].as_f64().unwrap();
    // Levenberg–Marquardt on two smooth indicators lands on the truth (measured: 3·10⁻¹¹
    // relative on the gain, 10⁻¹² on the residuals).
    assert!((fitted(GAIN) / 90000.0 - 1.0).abs() < 1e-6, "{c}");
    assert!(
        (fitted("variants.electromechanical.k_e") / 2600.0 - 1.0).abs() < 1e-6,
        "{c}"
    );
    for r in c["residuals"].as_array().unwrap() {
        assert!(r["relative"].as_f64().unwrap().abs() < 1e-6, "{r}");
    }
    assert_eq!(got["optimum"]["pieces"][0]["control_law"], "sky");
}

#[tokio::test]
async fn bad_law_paths_values_and_variants_are_422s_naming_the_field() {
    let app = spawn_app();
    let hybrid = json!({"name": "mix", "law": "hybrid", "c_sky_n_s_m": 60000,
        "c_ground_n_s_m": 20000, "alpha": 0.5, "r_min_ohm": 1, "r_max_ohm": 2000});
    let sweep = |p: Value| controlled(json!({"sweep": {"parameters": [p]}}));
    let optimize = |p: Value, named: Value| {
        let mut o = json!({"parameters": [p], "objective": {"minimize": "C1"}});
        o.as_object_mut()
            .unwrap()
            .extend(named.as_object().unwrap().clone());
        controlled(json!({"optimize": o}))
    };
    let bounded = |path: &str, min: f64, max: f64| json!({"path": path, "min": min, "max": max});
    let mut with_hybrid = sweep(json!({"path": "control_laws.mix.alpha", "values": [0, 0.5, 1.2]}));
    with_hybrid["control_laws"] = json!([sky(), hybrid]);
    let cases: Vec<(Value, &str, &str)> = vec![
        (
            sweep(json!({"path": "control_laws.skyy.c_sky_n_s_m", "values": [1]})),
            "sweep.parameters[0].path",
            "no control law is named \\\"skyy\\\"",
        ),
        (
            sweep(json!({"path": "control_laws.sky.alpha", "values": [0.5]})),
            "sweep.parameters[0].path",
            "takes no alpha",
        ),
        (
            sweep(json!({"path": "control_laws.sky.gain", "values": [1]})),
            "sweep.parameters[0].path",
            "c_sky_n_s_m, r_min_ohm, r_max_ohm, sensor_lag_ms",
        ),
        (
            sweep(json!({"path": "control_laws.sky.r_min_ohm", "values": [1, 10, 3000]})),
            "sweep.parameters[0].values[2]",
            "inverted",
        ),
        (
            with_hybrid,
            "sweep.parameters[0].values[2]",
            "control_laws.mix.alpha: 1.2 is above",
        ),
        (
            {
                let mut none = sweep(json!({"path": GAIN, "values": [1]}));
                none.as_object_mut().unwrap().remove("control_laws");
                none
            },
            "sweep.parameters[0].path",
            "no control_laws",
        ),
        (
            optimize(
                bounded("control_laws.sky.r_max_ohm", 0.5, 4000.0),
                json!({}),
            ),
            "optimize.parameters[0].min",
            "inverted",
        ),
        (
            optimize(
                bounded("body.mass", 2e4, 3e4),
                json!({"control_law": "on-off"}),
            ),
            "optimize.control_law",
            "no control law is named \\\"on-off\\\"; the study's control laws are sky",
        ),
        (
            optimize(bounded("body.mass", 2e4, 3e4), json!({"variant": "sky"})),
            "optimize.variant",
            "is named by `control_law`",
        ),
        (
            optimize(
                bounded("body.mass", 2e4, 3e4),
                json!({"variant": "spring", "control_law": "sky"}),
            ),
            "optimize.control_law",
            "no absorbers",
        ),
        (
            optimize(bounded(GAIN, 0.0, 1e5), json!({"variant": "spring"})),
            "optimize.parameters[0].path",
            "does not run",
        ),
        (
            controlled(
                json!({"calibrate": {"parameters": [bounded("control_laws.sky.lag", 0.0, 5.0)],
                "targets": [{"indicator": "zdd1", "speed_kmh": 80, "value": 1}]}}),
            ),
            "calibrate.parameters[0].path",
            "not a number of a control law",
        ),
        (
            controlled(
                json!({"calibrate": {"parameters": [bounded("body.mass", 2e4, 3e4)],
                "control_law": "sky2",
                "targets": [{"indicator": "zdd1", "speed_kmh": 80, "value": 1}]}}),
            ),
            "calibrate.control_law",
            "no control law is named",
        ),
    ];
    for (study, field, reason) in cases {
        let reply = app.submit(&study).await;
        let problem = reply.assert_problem(422, Some(field));
        assert!(problem.to_string().contains(reason), "{field}: {problem}");
    }
    assert!(app.all_ids().await.is_empty(), "nothing is stored");
}
