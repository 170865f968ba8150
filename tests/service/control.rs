//! Control laws (docs/control.md) over HTTP: every bad entry a 422 naming its field, and one
//! controlled study end to end, its results equal to the simulator called directly.

use serde_json::{Value, json};

use crate::support::{direct_result, spawn_app};

fn laws(entries: Value) -> Value {
    json!({"speeds_kmh": [80], "samples": 4096, "warmup_s": 1,
           "variants": ["electromechanical"], "control_laws": entries})
}

fn sky() -> Value {
    json!({"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000})
}

#[tokio::test]
async fn bad_control_laws_are_422s_naming_the_field() {
    let app = spawn_app();
    let on_off =
        json!({"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 1, "r_max_ohm": 2000});
    let with = |field: &str, value: Value| {
        let mut e = sky();
        e[field] = value;
        e
    };
    let cases: Vec<(Value, &str, &str)> = vec![
        (
            laws(json!([sky(), with("r_min_ohm", json!(-1))])),
            "control_laws[1].r_min_ohm",
            "≥ 0",
        ),
        (
            laws(json!([with("r_max_ohm", json!(0.5))])),
            "control_laws[0].r_max_ohm",
            "inverted",
        ),
        (
            laws(json!([with("law", json!("skyhooked"))])),
            "control_laws[0].law",
            "",
        ),
        (
            laws(json!([{"name": "sky", "law": "skyhook", "r_min_ohm": 1, "r_max_ohm": 9}])),
            "control_laws[0].c_sky_n_s_m",
            "needs",
        ),
        (
            laws(
                json!([{"name": "h", "law": "hybrid", "c_sky_n_s_m": 1, "c_ground_n_s_m": 1,
            "alpha": 1.5, "r_min_ohm": 1, "r_max_ohm": 9}]),
            ),
            "control_laws[0].alpha",
            "above",
        ),
        (
            laws(json!([sky(), with("law", json!("groundhook"))])),
            "control_laws[1].c_sky_n_s_m",
            "takes no",
        ),
        (
            laws(json!([{"name": "g", "law": "groundhook", "r_min_ohm": 1, "r_max_ohm": 9}])),
            "control_laws[0].c_ground_n_s_m",
            "needs",
        ),
        (
            laws(json!([
                sky(),
                on_off.clone(),
                with("c_sky_n_s_m", json!(1))
            ])),
            "control_laws[2].name",
            "already",
        ),
        (
            laws(json!([with("name", json!("spring"))])),
            "control_laws[0].name",
            "built-in",
        ),
        (
            laws(json!([with("name", json!("Sky!"))])),
            "control_laws[0].name",
            "[a-z0-9-]",
        ),
        (
            laws(json!([with("sensor_lag_ms", json!(-2))])),
            "control_laws[0].sensor_lag_ms",
            "≥ 0",
        ),
        (
            json!({"method": "spectral", "control_laws": [sky()]}),
            "control_laws",
            "linear",
        ),
        (
            json!({"vehicle": {"preset": "metro-81-717", "overrides": {"variants.electromechanical.l_a": 0}},
            "control_laws": [on_off]}),
            "control_laws[0].name",
            "inductance",
        ),
        (
            json!({"variants": ["sky"], "control_laws": [sky()]}),
            "variants[0]",
            "control_laws",
        ),
        (
            json!({"variants": ["nothing"]}),
            "variants[0]",
            "unknown variant",
        ),
    ];
    for (body, field, reason) in cases {
        let reply = app.post_raw("/v1/studies", body.to_string()).await;
        let problem = reply.assert_problem(422, Some(field));
        assert!(problem.to_string().contains(reason), "{field}: {problem}");
    }
}

#[tokio::test]
async fn a_controlled_study_runs_end_to_end() {
    let app = spawn_app();
    let study = laws(json!([sky(),
        {"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 1, "r_max_ohm": 2000, "sensor_lag_ms": 2}]));
    let id = app.submit_ok(&study).await;
    app.wait_succeeded(&id).await;
    let results = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(results["pieces"], direct_result(&study)["pieces"]);
    // A controlled piece is the electromechanical car's, its law named beside it.
    let variants: Vec<(&str, Option<&str>)> = results["pieces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["variant"].as_str().unwrap(), p["control_law"].as_str()))
        .collect();
    let em = "electromechanical";
    assert_eq!(
        variants,
        [(em, None), (em, Some("on-off")), (em, Some("sky"))]
    );
    let (passive, on_off, sky) = (
        &results["pieces"][0],
        &results["pieces"][1],
        &results["pieces"][2],
    );
    for piece in [on_off, sky] {
        let fraction = piece["indicators"]["harvested_fraction"]["value"]
            .as_f64()
            .unwrap();
        assert!(fraction > 0.0 && fraction < 1.0, "{fraction}");
        // Every indicator of the passive variant is there too.
        for name in passive["indicators"].as_object().unwrap().keys() {
            assert!(piece["indicators"][name].is_object(), "{name}");
        }
    }
    assert!(
        on_off["indicators"]["rn_switchings_per_s"]["value"]
            .as_f64()
            .unwrap()
            > 1.0
    );
    assert!(sky["indicators"].get("rn_switchings_per_s").is_none());
    assert!(results["controlled_allowable_speed"]["sky"].is_object());
    assert!(results["allowable_speed"].get("sky").is_none());
    let csv = app
        .get(&format!("/v1/studies/{id}/results?format=csv"))
        .await
        .text;
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .contains("harvested_fraction (1)")
    );
    assert!(csv.starts_with("speed_kmh,variant,control_law,"), "{csv}");
    assert!(csv.contains("\r\n80,electromechanical,sky,"), "{csv}");
    assert!(csv.contains("\r\n80,electromechanical,,"), "{csv}");
    let report = app.get(&format!("/v1/studies/{id}/report")).await;
    assert_eq!(report.status, 200);
    assert!(report.text.contains("sky (ctl.)") || report.text.contains("sky (controlled)"));
}
