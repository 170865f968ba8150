//! The nonlinear car (docs/nonlinear.md) over HTTP: every bad element a 422 naming its field,
//! the spectral method and control laws refused with the reason, and one nonlinear study end
//! to end, its results equal to the simulator called directly and its elements reported.

use serde_json::{Value, json};

use crate::support::{direct_result, spawn_app};

fn with(overrides: Value) -> Value {
    json!({"speeds_kmh": [100], "samples": 4096, "warmup_s": 1,
           "vehicle": {"preset": "metro-81-717", "overrides": overrides}})
}

const STOP: [(&str, f64); 3] = [
    ("stops.central.clearance_up_m", 0.03),
    ("stops.central.clearance_down_m", 0.03),
    ("stops.central.k_n_m", 2e7),
];

fn stops() -> serde_json::Map<String, Value> {
    STOP.iter()
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect()
}

#[tokio::test]
async fn bad_nonlinear_elements_are_422s_naming_the_field() {
    let app = spawn_app();
    let stop_without = |field: &str| {
        let mut s = stops();
        s.remove(field);
        with(Value::Object(s))
    };
    let mut full = serde_json::to_value(
        metrodyn::sim::car::vehicle::VehicleParams::preset("metro-81-717").unwrap(),
    )
    .unwrap();
    full["stops"] =
        json!({"primary": {"clearance_up_m": 0.01, "clearance_down_m": 0.01, "k_n_m": -5}});
    let cases: Vec<(Value, &str, &str)> = vec![
        (
            with(json!({"contact.law": "herz"})),
            "vehicle.overrides.contact.law",
            "hertz",
        ),
        (
            with(json!({"contact.c_h": 1e9})),
            "vehicle.overrides.contact.law",
            "needs its law",
        ),
        (
            with(json!({"contact.law": "hertz", "contact.c_h": -1})),
            "vehicle.contact.c_h",
            "> 0",
        ),
        (
            with(json!({"contact.law": "linear", "contact.c_h": 1e9})),
            "vehicle.contact.c_h",
            "hertz law",
        ),
        (
            stop_without("stops.central.k_n_m"),
            "vehicle.stops.central.k_n_m",
            "needs",
        ),
        (
            with(
                json!({"stops.primary.clearance_up_m": -0.01, "stops.primary.clearance_down_m": 0.01,
                "stops.primary.k_n_m": 1e7}),
            ),
            "vehicle.stops.primary.clearance_up_m",
            ">= 0",
        ),
        (
            with(
                json!({"stops.central.clearance_up_m": 0.01, "stops.central.clearance_down_m": 0.01,
                "stops.central.k_n_m": 1e7, "stops.central.k3_n_m3": -1}),
            ),
            "vehicle.stops.central.k3_n_m3",
            ">= 0",
        ),
        (
            json!({"vehicle": full}),
            "vehicle.stops.primary.k_n_m",
            "> 0",
        ),
        (
            with(json!({"variants.electromechanical.i_max_a": 0})),
            "vehicle.variants.electromechanical.i_max_a",
            "> 0",
        ),
        (
            with(
                json!({"variants.electromechanical.i_max_a": 20, "variants.electromechanical.l_a": 0}),
            ),
            "vehicle.variants.electromechanical.i_max_a",
            "inductance",
        ),
        (
            with(json!({"stops.side.k_n_m": 1})),
            "vehicle.overrides.stops.side.k_n_m",
            "no parameter",
        ),
        (
            json!({"method": "spectral", "vehicle": {"preset": "metro-81-717", "overrides": {"contact.law": "hertz"}}}),
            "method",
            "spectral method is linear",
        ),
        (
            json!({"vehicle": {"preset": "metro-81-717", "overrides": {"variants.electromechanical.i_max_a": 30}},
                "control_laws": [{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000}]}),
            "control_laws",
            "not integrated together",
        ),
    ];
    for (body, field, reason) in cases {
        let reply = app.post_raw("/v1/studies", body.to_string()).await;
        let problem = reply.assert_problem(422, Some(field));
        assert!(problem.to_string().contains(reason), "{field}: {problem}");
    }
}

#[tokio::test]
async fn a_nonlinear_study_runs_end_to_end_and_reports_its_elements() {
    let app = spawn_app();
    let mut overrides = stops();
    overrides.insert("contact.law".into(), json!("hertz"));
    overrides.insert("variants.electromechanical.i_max_a".into(), json!(2));
    let mut study = with(Value::Object(overrides));
    // A rougher track than the paper's, so that the wheels lift within the short record.
    study["track"] = json!({"kind": "random", "variance_mm2": 40});
    let id = app.submit_ok(&study).await;
    app.wait_succeeded(&id).await;
    let results = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(results["pieces"], direct_result(&study)["pieces"]);
    let (spring, em) = (&results["pieces"][0], &results["pieces"][1]);
    let value = |piece: &Value, name: &str| piece["indicators"][name]["value"].as_f64();
    for piece in [spring, em] {
        let wheels = ["1L", "1R", "2L", "2R", "3L", "3R", "4L", "4R"];
        let off: f64 = wheels
            .iter()
            .map(|w| value(piece, &format!("off_rail_s_{w}")).unwrap())
            .sum();
        assert!(off > 0.0, "{}", piece["variant"]);
        let lifts: f64 = wheels
            .iter()
            .map(|w| value(piece, &format!("lifts_{w}")).unwrap())
            .sum();
        assert!(lifts >= 1.0);
        assert!(value(piece, "central_stop_contacts").is_some());
        assert!(value(piece, "C1").is_some() && value(piece, "kdb1").is_some());
    }
    assert!(value(spring, "current_limit_s").is_none());
    let limited = value(em, "current_limit_s").unwrap();
    assert!(limited > 0.0 && limited < 4.096, "{limited}");
}
