//! The nonlinear car (docs/nonlinear.md) over HTTP: every bad element a 422 naming its field,
//! the spectral method and control laws refused with the reason, and one nonlinear study end
//! to end, its results equal to the simulator called directly and its elements reported; a
//! declared clearance (clearances without a stiffness) leaves the car linear in both methods,
//! and its stroke past the clearance is stated.

use serde_json::{Value, json};

use crate::plots::finished;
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
            stop_without("stops.central.clearance_down_m"),
            "vehicle.stops.central.clearance_down_m",
            "both clearances beside its stiffness",
        ),
        // Without k_n_m the clearances are a declared clearance: both sides, no k3_n_m3.
        (
            with(
                json!({"stops.central.clearance_up_m": 0.01, "stops.central.clearance_down_m": 0.01,
                "stops.central.k3_n_m3": 1e11}),
            ),
            "vehicle.stops.central.k_n_m",
            "needs its stiffness k_n_m",
        ),
        (
            with(json!({"stops.primary.clearance_up_m": 0.01})),
            "vehicle.stops.primary.clearance_down_m",
            "a clearance needs both sides",
        ),
        (
            with(json!({"stops.primary.k_n_m": 1e7})),
            "vehicle.stops.primary.clearance_up_m",
            "both clearances",
        ),
        (
            json!({"method": "spectral", "vehicle": {"preset": "metro-81-717",
                "overrides": Value::Object(stops())}}),
            "method",
            "stops.central is not",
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

/// The declared clearance of the service test: the nearer side is the threshold.
const CLEARANCE_UP_M: f64 = 0.05;
const CLEARANCE_DOWN_M: f64 = CLEARANCE;
const CLEARANCE: f64 = 0.012;

/// A declared clearance is not a stop: both methods take it and the car stays linear; where the
/// stroke passes it, the result and the report page say so at those speeds, naming the stop.
#[tokio::test]
async fn a_stroke_past_a_declared_clearance_is_stated_with_the_stop_that_would_close() {
    let app = spawn_app();
    let overrides = json!({"stops.central.clearance_up_m": CLEARANCE_UP_M,
        "stops.central.clearance_down_m": CLEARANCE_DOWN_M});
    let time = json!({"speeds_kmh": [40, 70, 100], "samples": 4096, "warmup_s": 1,
        "vehicle": {"preset": "metro-81-717", "overrides": overrides}});
    // The spectral record is the default one (H grows with the record's length).
    let spectral = json!({"method": "spectral", "speeds_kmh": [40, 70, 100],
        "vehicle": time["vehicle"].clone()});
    for study in [&time, &spectral] {
        let (id, result) = finished(&app, study).await;
        let method = study["method"].as_str().unwrap_or("time");
        let pieces = result["pieces"].as_array().unwrap();
        for variant in ["spring", "electromechanical"] {
            let passing: Vec<f64> = pieces
                .iter()
                .filter(|p| p["variant"] == variant)
                .filter(|p| {
                    p["indicators"]["central_stroke"]["value"].as_f64().unwrap() > CLEARANCE
                })
                .map(|p| p["speed_kmh"].as_f64().unwrap())
                .collect();
            assert!(
                !passing.is_empty() && !passing.contains(&40.0),
                "{method} {variant}: the stroke passes {CLEARANCE} m at the higher speeds only: {passing:?}"
            );
            let breaches = result["linear_limits"][variant].as_array().unwrap();
            let stroke = breaches
                .iter()
                .find(|b| b["indicator"] == "central_stroke")
                .unwrap_or_else(|| panic!("{method} {variant}: {breaches:?}"));
            assert_eq!(stroke["element"], "stops.central.k_n_m");
            assert_eq!(stroke["threshold"], json!(CLEARANCE));
            assert_eq!(stroke["speeds_kmh"], json!(passing), "{method} {variant}");
            assert!(
                pieces
                    .iter()
                    .all(|p| p["indicators"].get("primary_stroke").is_none()),
                "no primary clearance declared"
            );
        }
        let page = app.get(&format!("/v1/studies/{id}/report")).await.text;
        let section = &page[page.find("id=\"linear-limits\"").expect("the section")..];
        let section = &section[..section.find("</section>").unwrap()];
        assert!(
            section.contains("central_stroke &gt; 0.012 m")
                && section.contains("stops.central.k_n_m"),
            "{method}: {section}"
        );
        assert!(section.contains("100 km/h"), "{method}: {section}");
    }
}
