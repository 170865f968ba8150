//! The charts that compare the variants at the design speed through HTTP: the trade-off
//! between harvested power and ride, and the continuous comfort C_Cz(t); drawn from the
//! results, every variant in the legend, in the report page; a 404 naming the applicable
//! charts where they do not apply, a 400 naming `indicator` for one that is no ride.

use serde_json::{Value, json};

use crate::design_plots::{served_chart, texts};
use crate::plots::finished;
use crate::support::spawn_app;
use metrodyn::report::{Chart, ChartQuery};

/// Spring, electromechanical and skyhook at one speed, the design speed; a 6 s record (one
/// 5 s window, C_Cz every 0.5 s after it), two realizations.
fn three_variants() -> Value {
    json!({"speeds_kmh": [80], "design_speed_kmh": 80, "samples": 6000, "warmup_s": 1,
        "realizations": 2,
        "control_laws": [{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000,
            "r_min_ohm": 1, "r_max_ohm": 2000}]})
}

const VARIANTS: [(&str, &str); 3] = [
    ("spring", "spring (1)"),
    ("electromechanical", "electromechanical (2)"),
    ("sky", "sky (controlled)"),
];

fn piece<'a>(results: &'a Value, variant: &str) -> &'a Value {
    results["pieces"]
        .as_array()
        .unwrap()
        .iter()
        // A controlled piece is the electromechanical car with its law's name beside it.
        .find(|p| p.get("control_law").unwrap_or(&p["variant"]) == variant)
        .unwrap_or_else(|| panic!("no piece of {variant}"))
}

fn lines(chart: Chart) -> metrodyn::report::PlotData {
    match chart {
        Chart::Lines(p) => p,
        other => panic!("not a line chart: {other:?}"),
    }
}

#[tokio::test]
async fn the_trade_off_is_the_power_and_ride_of_every_variant() {
    let app = spawn_app();
    let study = three_variants();
    let (id, results) = finished(&app, &study).await;
    for ride in ["en12299_awz1", "C1"] {
        let query = ChartQuery {
            indicator: (ride == "C1").then(|| ride.to_string()),
            ..Default::default()
        };
        let plot = lines(served_chart(&app, &id, &study, &results, "trade-off", query).await);
        assert_eq!(
            plot.title,
            format!("Harvested power against {ride} at 80 km/h (design speed)")
        );
        let mut points = Vec::new();
        for (series, (variant, label)) in plot.series.iter().zip(VARIANTS) {
            assert_eq!(series.label, label);
            let p = piece(&results, variant);
            // The spring car harvests nothing and has no power: it is a point at 0 W.
            let power = p["indicators"]["power_total"]["value"]
                .as_f64()
                .unwrap_or(0.0);
            let value = p["indicators"][ride]["value"].as_f64().unwrap();
            assert_eq!(series.points, [(power, value)], "{ride}: {variant}");
            points.push((power, value));
        }
        assert_eq!(points[0].0, 0.0);
        let front = &plot.series[3];
        assert_eq!(front.label, "non-dominated (Pareto front)");
        // Every point off the front is beaten by one on it, and none on it is beaten.
        let beats =
            |q: &(f64, f64), p: &(f64, f64)| q.0 >= p.0 && q.1 <= p.1 && (q.0 > p.0 || q.1 < p.1);
        for p in &points {
            let beaten = points.iter().any(|q| beats(q, p));
            assert_eq!(front.points.contains(p), !beaten, "{p:?}");
        }
        let reply = app
            .get(&format!(
                "/v1/studies/{id}/plots/trade-off.svg?indicator={ride}"
            ))
            .await;
        let t = texts(&reply.text);
        for (variant, label) in VARIANTS {
            assert!(t.iter().any(|x| x == label), "legend: {label}: {t:?}");
            assert!(t.iter().any(|x| x == variant), "point label {variant}");
        }
    }
    let at = |q: &str| format!("/v1/studies/{id}/plots/trade-off.svg?{q}");
    let bad = app
        .get(&at("indicator=kdc1"))
        .await
        .assert_problem(400, Some("indicator"));
    assert!(bad.to_string().contains("en12299_awz1"), "{bad}");
    app.get(&at("speed_kmh=60"))
        .await
        .assert_problem(404, Some("speed_kmh"));
}

#[tokio::test]
async fn the_comfort_is_the_continuous_comfort_of_every_variant() {
    let app = spawn_app();
    let study = three_variants();
    let (id, results) = finished(&app, &study).await;
    let plot = lines(
        served_chart(
            &app,
            &id,
            &study,
            &results,
            "comfort",
            ChartQuery::default(),
        )
        .await,
    );
    assert_eq!(plot.series.len(), 3);
    for (series, (variant, label)) in plot.series.iter().zip(VARIANTS) {
        assert_eq!(series.label, label);
        let cc = &piece(&results, variant)["details"]["en12299"]["continuous_comfort"];
        let (start, step) = (
            cc["start_s"].as_f64().unwrap(),
            cc["step_s"].as_f64().unwrap(),
        );
        assert_eq!((start, step), (5.0, 0.5));
        let expected: Vec<(f64, f64)> = cc["cc_z1"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
            .map(|(k, v)| (start + k as f64 * step, v.as_f64().unwrap()))
            .collect();
        assert_eq!(expected.len(), 3, "the windows ending at 5, 5.5 and 6 s");
        assert_eq!(series.points, expected, "{variant}");
    }
    let svg = app
        .get(&format!("/v1/studies/{id}/plots/comfort.svg"))
        .await;
    let t = texts(&svg.text);
    for (_, label) in VARIANTS {
        assert!(t.iter().any(|x| x == label), "legend: {label}: {t:?}");
    }
    assert!(t.iter().any(|x| x == "C_Cz(t), m/s²"), "{t:?}");

    let report = app.get(&format!("/v1/studies/{id}/report")).await;
    for name in ["trade-off", "comfort"] {
        assert!(
            report.text.contains(&format!(
                "<figure class=\"plot\" data-plot=\"{name}\">\n<svg"
            )),
            "no {name} in the report"
        );
    }
}

#[tokio::test]
async fn the_charts_that_do_not_apply_are_404s_naming_those_that_do() {
    let app = spawn_app();
    // One variant alone has nothing to trade; its comfort is drawn.
    let alone = json!({"speeds_kmh": [80], "variants": ["spring"], "samples": 6000,
        "warmup_s": 1, "realizations": 1});
    let (id, _) = finished(&app, &alone).await;
    let problem = app
        .get(&format!("/v1/studies/{id}/plots/trade-off.svg"))
        .await
        .assert_problem(404, Some("plot"));
    let detail = problem["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("The chart `trade-off` does not apply to this study: "),
        "{detail}"
    );
    assert!(
        detail.ends_with(
            "The charts that apply: smoothness, acceleration, kdc, kdb, coupler, \
                          power, floor-psd, track-psd, comfort."
        ),
        "{detail}"
    );
    let comfort = app
        .get(&format!("/v1/studies/{id}/plots/comfort.svg"))
        .await;
    assert_eq!(comfort.status, 200);
    // The spectral method has no time history: no comfort, but a trade-off.
    let spectral = json!({"speeds_kmh": [80], "method": "spectral"});
    let (id, _) = finished(&app, &spectral).await;
    let problem = app
        .get(&format!("/v1/studies/{id}/plots/comfort.svg"))
        .await
        .assert_problem(404, Some("plot"));
    let detail = problem["detail"].as_str().unwrap();
    assert!(
        detail.contains("the spectral method does not compute")
            && detail.ends_with(", track-psd, trade-off."),
        "{detail}"
    );
    let trade_off = app
        .get(&format!("/v1/studies/{id}/plots/trade-off.svg"))
        .await;
    assert_eq!(trade_off.status, 200);
    assert!(
        trade_off
            .text
            .contains("(nearest the design speed 90 km/h)")
    );
    // Nor has a record shorter than one 5 s window.
    let short = json!({"speeds_kmh": [80], "samples": 4096, "warmup_s": 1, "realizations": 1});
    let (id, _) = finished(&app, &short).await;
    app.get(&format!("/v1/studies/{id}/plots/comfort.svg"))
        .await
        .assert_problem(404, Some("plot"));
}
