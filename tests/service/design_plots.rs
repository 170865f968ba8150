//! The charts of design studies through HTTP: a sweep against its parameter, the heat map of
//! two swept parameters, the trace of an optimisation, the residuals of a calibration; in
//! the report's design section and as SVG routes; what does not apply is a 404 naming what
//! does, a bad `indicator` or `variant` a 400 naming the field.

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::planted::Planted;
use crate::plots::{finished, xml};
use crate::support::{AppOptions, TestApp, gated_app, parse, spawn_app};
use metrodyn::report::design_plots::{HeatCell, HeatMap};
use metrodyn::report::{Chart, ChartQuery, chart, chart_svg};
use metrodyn::sim::StudyResult;

pub(crate) const RN: &str = "variants.electromechanical.r_n";
pub(crate) const KE: &str = "variants.electromechanical.k_e";

fn one_parameter_sweep() -> Value {
    json!({"speeds_kmh": [60, 100], "method": "spectral",
        "sweep": {"parameters": [{"path": RN, "values": [30, 90, 270]}]}})
}

fn two_parameter_sweep() -> Value {
    json!({"speeds_kmh": [60, 100], "variants": ["electromechanical"], "method": "spectral",
        "sweep": {"parameters": [{"path": RN, "values": [30, 270]},
            {"path": KE, "from": 1600, "to": 3400, "steps": 3}]}})
}

/// The text of every `<text>` of an SVG document, trimmed.
pub(crate) fn texts(svg: &str) -> Vec<String> {
    xml(svg)
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .collect()
}

/// The served SVG is the drawing of the chart data of these results; returns the data.
pub(crate) async fn served_chart(
    app: &TestApp,
    id: &str,
    study: &Value,
    results: &Value,
    file: &str,
    query: ChartQuery,
) -> Chart {
    let mut params = Vec::new();
    if let Some(i) = &query.indicator {
        params.push(format!("indicator={i}"));
    }
    if let Some(v) = query.speed_kmh {
        params.push(format!("speed_kmh={v}"));
    }
    if let Some(v) = query.variant {
        params.push(format!("variant={}", v.name()));
    }
    let reply = app
        .get(&format!(
            "/v1/studies/{id}/plots/{file}.svg?{}",
            params.join("&")
        ))
        .await;
    assert_eq!(reply.status, StatusCode::OK, "{file}: {}", reply.text);
    assert_eq!(reply.content_type(), "image/svg+xml");
    let result: StudyResult = serde_json::from_value(results.clone()).unwrap();
    let data = chart(parse(study).request(), &result, file, &query).unwrap();
    assert_eq!(reply.text, chart_svg(&data).unwrap(), "{file}");
    xml(&reply.text);
    data
}

/// The piece of the results JSON at `cell` of a heat map over r_n and k_e that `keep` selects.
pub(crate) fn piece_of_cell<'a>(
    results: &'a Value,
    map: &HeatMap,
    cell: &HeatCell,
    keep: impl Fn(&Value) -> bool,
) -> &'a Value {
    let at = |p: &Value| {
        p["parameters"][RN] == map.x_values[cell.x] && p["parameters"][KE] == map.y_values[cell.y]
    };
    let pieces = results["pieces"].as_array().unwrap();
    pieces.iter().find(|p| keep(p) && at(p)).unwrap()
}

/// (swept value, indicator) of the pieces of the results JSON that `keep` selects.
fn json_points(results: &Value, indicator: &str, keep: impl Fn(&Value) -> bool) -> Vec<(f64, f64)> {
    let mut points: Vec<(f64, f64)> = results["pieces"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| keep(p))
        .map(|p| {
            let x = p["parameters"][RN].as_f64().unwrap();
            (x, p["indicators"][indicator]["value"].as_f64().unwrap())
        })
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points
}

#[tokio::test]
async fn a_sweep_is_charted_against_its_parameter_per_speed_with_the_limit() {
    let app = spawn_app();
    let study = one_parameter_sweep();
    let (id, results) = finished(&app, &study).await;
    let query = ChartQuery {
        indicator: Some("C1".into()),
        ..Default::default()
    };
    let Chart::Lines(plot) = served_chart(&app, &id, &study, &results, "sweep", query).await else {
        panic!("not a line chart")
    };
    assert_eq!(plot.series.len(), 4, "two speeds × two variants");
    for series in &plot.series {
        let speed: f64 = series.label.split(' ').next().unwrap().parse().unwrap();
        let variant = series.variant.unwrap();
        let variant = variant.name();
        let expected = json_points(&results, "C1", |p| {
            p["speed_kmh"] == speed && p["variant"] == variant
        });
        assert_eq!(series.points, expected, "{}", series.label);
        assert_eq!(expected.len(), 3);
    }
    let limit = results["pieces"][0]["indicators"]["C1"]["limit"].as_f64();
    assert_eq!(plot.limit.as_ref().map(|l| l.value), limit);
    let svg = app
        .get(&format!("/v1/studies/{id}/plots/sweep.svg?indicator=C1"))
        .await
        .text;
    assert!(texts(&svg).contains(&"permissible C1 = 3.25".to_string()));

    // By default the harvested power, which only the electromechanical variant has.
    let power = app.get(&format!("/v1/studies/{id}/plots/sweep.svg")).await;
    assert!(
        texts(&power.text).contains(&"power_total against r_n".to_string()),
        "{}",
        power.text
    );
    let problem = app
        .get(&format!("/v1/studies/{id}/plots/heatmap.svg"))
        .await
        .assert_problem(404, Some("plot"));
    // One sentence: why, and the charts that apply.
    assert_eq!(
        problem["detail"],
        "The chart `heatmap` does not apply to this study: it draws a sweep of two parameters \
         over their grid, and this study sweeps one. The charts that apply: sweep, track-psd, \
         trade-off."
    );
    app.get(&format!("/v1/studies/{id}/plots/smoothness.svg"))
        .await
        .assert_problem(404, Some("plot"));
    let bad = app
        .get(&format!("/v1/studies/{id}/plots/sweep.svg?indicator=C9"))
        .await
        .assert_problem(400, Some("indicator"));
    assert!(bad.to_string().contains("power_total"), "{bad}");
    app.get(&format!("/v1/studies/{id}/plots/sweep.svg?variant=diesel"))
        .await
        .assert_problem(400, Some("variant"));
}

#[tokio::test]
async fn a_two_parameter_sweep_has_a_heat_map_of_the_results() {
    let app = spawn_app();
    let study = two_parameter_sweep();
    let (id, results) = finished(&app, &study).await;
    let query = ChartQuery {
        indicator: Some("kdc1".into()),
        speed_kmh: Some(60.0),
        ..Default::default()
    };
    let Chart::Heat(map) = served_chart(&app, &id, &study, &results, "heatmap", query).await else {
        panic!("not a heat map")
    };
    assert_eq!(map.x_values, [30.0, 270.0]);
    assert_eq!(map.y_values, [1600.0, 2500.0, 3400.0]);
    assert_eq!(map.cells.len(), 6);
    for cell in &map.cells {
        let piece = piece_of_cell(&results, &map, cell, |p| p["speed_kmh"] == 60.0);
        assert_eq!(piece["indicators"]["kdc1"]["value"], cell.value);
        let governing = ["C1", "C2", "zdd1", "zdd2", "coupler_front", "coupler_rear"];
        let fails = piece["indicators"]
            .as_object()
            .unwrap()
            .iter()
            .filter(|(n, _)| governing.contains(&n.as_str()) || n.starts_with("kd"))
            .any(|(_, c)| c["pass"] == false);
        assert_eq!(cell.feasible, !fails, "{cell:?}");
    }
    // The sweep chart of two parameters: a curve per value of the second, at one speed.
    let Chart::Lines(lines) =
        served_chart(&app, &id, &study, &results, "sweep", ChartQuery::default()).await
    else {
        panic!("not a line chart")
    };
    assert_eq!(lines.series.len(), 3);
    assert!(lines.title.ends_with("at 100 km/h"), "{}", lines.title);
    let heat = |q: &str| format!("/v1/studies/{id}/plots/heatmap.svg?{q}");
    app.get(&heat("speed_kmh=55"))
        .await
        .assert_problem(404, Some("speed_kmh"));
    app.get(&heat("variant=spring"))
        .await
        .assert_problem(400, Some("variant"));
    app.get(&heat("indicator=nope"))
        .await
        .assert_problem(400, Some("indicator"));
    let along_ke = app
        .get(&format!("/v1/studies/{id}/plots/sweep.svg?parameter={KE}"))
        .await;
    assert!(texts(&along_ke.text).contains(&"power_total against k_e at 100 km/h".to_string()));
    app.get(&format!(
        "/v1/studies/{id}/plots/sweep.svg?parameter=body.mass"
    ))
    .await
    .assert_problem(400, Some("parameter"));

    let report = app.get(&format!("/v1/studies/{id}/report")).await;
    assert_eq!(report.status, StatusCode::OK);
    let html = &report.text;
    xml(html);
    assert!(html.contains("<section id=\"design\">"), "{html}");
    assert!(html.contains("<table id=\"design-cases\">"));
    for name in ["sweep", "heatmap", "track-psd"] {
        assert!(
            html.contains(&format!(
                "<figure class=\"plot\" data-plot=\"{name}\">\n<svg"
            )),
            "no {name}"
        );
    }
    assert!(
        !html.contains("data-plot=\"smoothness\""),
        "mixes the cases"
    );
    assert!(
        html.contains("<th scope=\"col\">60 km/h e-m (2) · k_e = 1600, r_n = 30</th>"),
        "the indicator table names the case of each column"
    );
    // The stored report (derived once, the study being final) is the one served again.
    assert_eq!(
        app.get(&format!("/v1/studies/{id}/report")).await.text,
        *html
    );
}

#[tokio::test]
async fn an_optimisation_has_its_trace_in_the_report_and_as_svg() {
    let app = spawn_app();
    let study = json!({"speeds_kmh": [60],
        "optimize": {"parameters": [{"path": RN, "min": 20, "max": 400}],
            "objective": {"maximize": "power_total"}, "subject_to": ["C1"],
            "max_evaluations": 12, "starts": 2}});
    let (id, results) = finished(&app, &study).await;
    let Chart::Lines(trace) =
        served_chart(&app, &id, &study, &results, "trace", ChartQuery::default()).await
    else {
        panic!("not a line chart")
    };
    let evaluations = results["evaluations"].as_array().unwrap();
    let of = |label: &str| {
        trace
            .series
            .iter()
            .find(|s| s.label.starts_with(label))
            .map(|s| s.points.clone())
            .unwrap_or_default()
    };
    let feasible: Vec<(f64, f64)> = evaluations
        .iter()
        .enumerate()
        .filter(|(_, e)| e["feasible"] == true)
        .map(|(k, e)| ((k + 1) as f64, e["objective"].as_f64().unwrap()))
        .collect();
    assert_eq!(of("feasible"), feasible);
    assert_eq!(
        of("feasible").len() + of("infeasible").len(),
        evaluations.len()
    );
    let best = of("best").last().unwrap().1;
    assert_eq!(results["optimum"]["objective"], best);
    app.get(&format!("/v1/studies/{id}/plots/residuals.svg"))
        .await
        .assert_problem(404, Some("plot"));
    let html = app.get(&format!("/v1/studies/{id}/report")).await.text;
    xml(&html);
    assert!(html.contains("<table id=\"design-optimum\">"));
    assert!(html.contains("<figure class=\"plot\" data-plot=\"trace\">\n<svg"));
}

#[tokio::test]
async fn a_calibration_has_its_residuals_labelled_by_target() {
    let app = spawn_app();
    let study = json!({"speeds_kmh": [60, 100],
        "calibrate": {"parameters": [{"path": RN, "min": 20, "max": 2000}],
            "targets": [{"indicator": "power_total", "speed_kmh": 60, "value": 46},
                        {"indicator": "power_total", "speed_kmh": 100, "value": 189}],
            "max_evaluations": 10, "starts": 1}});
    let (id, results) = finished(&app, &study).await;
    let Chart::Bars(bars) = served_chart(
        &app,
        &id,
        &study,
        &results,
        "residuals",
        ChartQuery::default(),
    )
    .await
    else {
        panic!("not a bar chart")
    };
    let residuals = results["calibration"]["residuals"].as_array().unwrap();
    assert_eq!(bars.bars.len(), 2);
    for (bar, r) in bars.bars.iter().zip(residuals) {
        assert_eq!(bar.value, r["relative"].as_f64().unwrap() * 100.0);
        let label = format!("power_total @ {} km/h", r["speed_kmh"].as_f64().unwrap());
        assert_eq!(bar.label, label);
    }
    let svg = app
        .get(&format!("/v1/studies/{id}/plots/residuals.svg"))
        .await
        .text;
    assert!(texts(&svg).contains(&"power_total @ 100 km/h".to_string()));
    served_chart(&app, &id, &study, &results, "trace", ChartQuery::default()).await;
    let html = app.get(&format!("/v1/studies/{id}/report")).await.text;
    xml(&html);
    for marker in [
        "<table id=\"design-fitted\">",
        "<table id=\"design-residuals\">",
        "<figure class=\"plot\" data-plot=\"residuals\">\n<svg",
        "<figure class=\"plot\" data-plot=\"trace\">\n<svg",
    ] {
        assert!(html.contains(marker), "no {marker}");
    }
}

#[tokio::test]
async fn a_running_sweep_charts_what_it_has() {
    let (gate, app) = gated_app(AppOptions::default());
    let id = app.submit_ok(&two_parameter_sweep()).await;
    for file in ["sweep", "heatmap"] {
        let reply = app.get(&format!("/v1/studies/{id}/plots/{file}.svg")).await;
        assert_eq!(reply.status, StatusCode::OK, "{file}: {}", reply.text);
        assert!(reply.text.contains("no results yet"), "{file}");
        xml(&reply.text);
    }
    let report = app.get(&format!("/v1/studies/{id}/report")).await;
    gate.open();
    assert!(report.text.contains("<section id=\"design\">"));
    app.wait_succeeded(&id).await;
}

#[tokio::test]
async fn the_design_plots_and_their_query_are_in_the_openapi_document() {
    let spec = serde_json::to_value(metrodyn::api::openapi()).unwrap();
    let params = spec["paths"]["/v1/studies/{id}/plots/{plot}"]["get"]["parameters"]
        .as_array()
        .unwrap()
        .clone();
    let files = &params.iter().find(|p| p["name"] == "plot").unwrap()["schema"]["enum"];
    for name in ["sweep", "heatmap", "trace", "residuals"] {
        assert!(
            files
                .as_array()
                .unwrap()
                .contains(&json!(format!("{name}.svg"))),
            "{files}"
        );
    }
    for name in ["indicator", "variant", "parameter", "speed_kmh"] {
        assert!(params.iter().any(|p| p["name"] == name), "no {name}");
    }
}

#[tokio::test]
async fn a_report_stored_by_an_earlier_version_is_derived_again_with_the_design_section() {
    let app = spawn_app();
    let study = one_parameter_sweep();
    let (id, _) = finished(&app, &study).await;
    let db = Planted::open(&app).await;
    db.wait_for_derived(&[&id], "report").await;
    let old = "<!DOCTYPE html>\n<html lang=\"en\"><body>a page of an earlier version</body></html>";
    db.change(
        "UPDATE derived SET report = ? WHERE CAST(study_id AS TEXT) = ?",
        &[old, &id],
    )
    .await;
    let page = app.get(&format!("/v1/studies/{id}/report")).await;
    assert_eq!(page.status, StatusCode::OK);
    assert!(
        page.text.contains("<section id=\"design\">"),
        "{}",
        page.text
    );
    let stored = db
        .text(
            "SELECT report FROM derived WHERE CAST(study_id AS TEXT) = ?",
            &[&id],
        )
        .await;
    assert_eq!(stored, page.text, "the page derived again is stored");
    db.close().await;
}
