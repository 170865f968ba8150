//! Plots (SVG) and the HTML report through HTTP: well-formed, equal to the results, every
//! marker the browser test relies on, partial results of a running study, 404s.

use reqwest::StatusCode;
use serde_json::Value;

use crate::support::{AppOptions, TestApp, gated_app, small_study, spawn_app};
use metrodyn::report::{PLOT_NAMES, plot_data, svg};
use metrodyn::sim::StudyResult;

async fn finished_small(app: &TestApp) -> (String, Value) {
    finished(app, &small_study()).await
}

/// Submits `study`, waits for it to succeed and returns its id and results JSON.
pub(crate) async fn finished(app: &TestApp, study: &Value) -> (String, Value) {
    let id = app.submit_ok(study).await;
    app.wait_succeeded(&id).await;
    let results = app.get(&format!("/v1/studies/{id}/results")).await;
    assert_eq!(results.status, StatusCode::OK);
    (id, results.json())
}

pub(crate) fn xml(text: &str) -> roxmltree::Document<'_> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    roxmltree::Document::parse_with_options(text, options)
        .unwrap_or_else(|e| panic!("not well-formed XML ({e}): {text}"))
}

/// (speed, value) of `indicator` for `variant` as the results JSON has them.
fn json_points(results: &Value, indicator: &str, variant: &str) -> Vec<(f64, f64)> {
    speed_points(results, indicator, |p| p["variant"] == variant)
}

/// (speed, value) of `indicator` of the pieces of the results JSON that `keep` selects.
pub(crate) fn speed_points(
    results: &Value,
    indicator: &str,
    keep: impl Fn(&Value) -> bool,
) -> Vec<(f64, f64)> {
    results["pieces"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| keep(p))
        .map(|p| {
            let value = p["indicators"][indicator]["value"].as_f64().unwrap();
            (p["speed_kmh"].as_f64().unwrap(), value)
        })
        .collect()
}

#[tokio::test]
async fn every_plot_is_svg_drawn_from_the_results() {
    let app = spawn_app();
    let (id, results) = finished_small(&app).await;
    let result: StudyResult = serde_json::from_value(results.clone()).unwrap();
    for name in PLOT_NAMES {
        let reply = app.get(&format!("/v1/studies/{id}/plots/{name}.svg")).await;
        assert_eq!(reply.status, StatusCode::OK, "{name}: {}", reply.text);
        assert_eq!(reply.content_type(), "image/svg+xml");
        assert_eq!(xml(&reply.text).root_element().tag_name().name(), "svg");
        // The served chart is the drawing of the plot data of these very results …
        let data = plot_data(&result, name, None).unwrap();
        assert_eq!(reply.text, svg(&data).unwrap(), "{name}");
        assert!(!data.series.is_empty(), "{name} has no curve");
        // … and the plot data are the numbers of the results JSON.
        for series in data.series.iter().filter(|_| !data.log_log) {
            let (indicator, variant) = series.label.split_once(' ').unwrap();
            let variant = variant.split(' ').next().unwrap();
            assert_eq!(
                series.points,
                json_points(&results, indicator, variant),
                "{name}: {}",
                series.label
            );
            let limit = &results["pieces"][0]["indicators"][indicator]["limit"];
            assert_eq!(data.limit.as_ref().map(|l| l.value), limit.as_f64());
        }
    }
}

#[tokio::test]
async fn spectra_are_shown_at_the_speed_asked_for() {
    let app = spawn_app();
    let (id, _) = finished_small(&app).await;
    let path = |q: &str| format!("/v1/studies/{id}/plots/floor-psd.svg{q}");
    let highest = app.get(&path("")).await;
    let at_80 = app.get(&path("?speed_kmh=80")).await;
    let at_60 = app.get(&path("?speed_kmh=60")).await;
    assert_eq!(at_60.status, StatusCode::OK);
    assert_eq!(highest.text, at_80.text, "the default is the highest speed");
    assert_ne!(at_60.text, at_80.text);
    assert!(at_60.text.contains("at 60 km/h"));
    app.get(&path("?speed_kmh=55"))
        .await
        .assert_problem(404, Some("speed_kmh"));
    app.get(&path("?speed=60"))
        .await
        .assert_problem(400, Some("query"));
}

#[tokio::test]
async fn the_report_is_self_contained_html_with_every_indicator() {
    let app = spawn_app();
    let (id, results) = finished_small(&app).await;
    let reply = app.get(&format!("/v1/studies/{id}/report")).await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.text);
    assert_eq!(reply.content_type(), "text/html; charset=utf-8");
    let html = &reply.text;
    let doc = xml(html);
    let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
    assert!(title.text().unwrap().starts_with("metrodyn report"));
    for marker in [
        "<table id=\"indicators\">",
        "<section id=\"plots\">",
        "<section id=\"allowable-speed\">",
        "<section id=\"comparison\">",
        "<section id=\"modal\">",
    ] {
        assert!(html.contains(marker), "no {marker}");
    }
    for name in PLOT_NAMES {
        assert!(
            html.contains(&format!(
                "<figure class=\"plot\" data-plot=\"{name}\">\n<svg"
            )),
            "no inline plot {name}"
        );
    }
    for piece in results["pieces"].as_array().unwrap() {
        for name in piece["indicators"].as_object().unwrap().keys() {
            assert!(
                html.contains(&format!("data-indicator=\"{name}\"")),
                "{name} missing"
            );
        }
    }
    assert!(!html.contains("http://") && !html.contains("https://"));
    assert!(!html.contains("Partial results"));
    assert!(
        !html.contains("id=\"design\""),
        "a plain study has no design section"
    );
}

#[tokio::test]
async fn a_running_study_reports_and_plots_what_it_has() {
    let (gate, app) = gated_app(AppOptions::default());
    let id = app.submit_ok(&small_study()).await;
    let report = app.get(&format!("/v1/studies/{id}/report")).await;
    let plot = app.get(&format!("/v1/studies/{id}/plots/kdb.svg")).await;
    let psd = app
        .get(&format!("/v1/studies/{id}/plots/track-psd.svg"))
        .await;
    gate.open();
    assert_eq!(report.status, StatusCode::OK, "{}", report.text);
    assert!(report.text.contains("class=\"banner partial\""));
    assert!(report.text.contains("Partial results: 0 of 4 pieces"));
    xml(&report.text);
    for reply in [plot, psd] {
        assert_eq!(reply.status, StatusCode::OK, "{}", reply.text);
        assert!(reply.text.contains("no results yet"));
        xml(&reply.text);
    }
    app.wait_succeeded(&id).await;
}

#[tokio::test]
async fn unknown_plots_and_studies_are_404_problems() {
    let app = spawn_app();
    let id = app.submit_ok(&small_study()).await;
    for file in ["nope.svg", "smoothness", "smoothness.png"] {
        let problem = app
            .get(&format!("/v1/studies/{id}/plots/{file}"))
            .await
            .assert_problem(404, Some("plot"));
        let detail = problem["detail"].as_str().unwrap();
        for name in PLOT_NAMES {
            assert!(detail.contains(&format!("{name}.svg")), "{detail}");
        }
    }
    let unknown = "019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b";
    for path in [
        format!("/v1/studies/{unknown}/plots/smoothness.svg"),
        format!("/v1/studies/{unknown}/report"),
        "/v1/studies/not-a-uuid/report".to_string(),
    ] {
        app.get(&path).await.assert_problem(404, Some("id"));
    }
    app.wait_final(&id).await;
}

#[tokio::test]
async fn both_routes_are_in_the_openapi_document() {
    let spec = serde_json::to_value(metrodyn::api::openapi()).unwrap();
    let plot = &spec["paths"]["/v1/studies/{id}/plots/{plot}"]["get"];
    let files = plot["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "plot")
        .map(|p| p["schema"]["enum"].clone())
        .unwrap();
    let expected: Vec<String> = metrodyn::report::all_plot_names()
        .iter()
        .map(|n| format!("{n}.svg"))
        .collect();
    assert_eq!(files, serde_json::json!(expected));
    assert!(plot["responses"]["200"]["content"]["image/svg+xml"].is_object());
    let report = &spec["paths"]["/v1/studies/{id}/report"]["get"];
    assert!(report["responses"]["200"]["content"]["text/html"].is_object());
    assert!(report["responses"]["404"].is_object());
}
