//! A route study's chart and report section over HTTP (docs/routes.md, docs/results.md):
//! `route.svg` parses, draws one line per variant (and load case) in each panel from the
//! results' series, marks the stations at their distances on the curves' axis; the report
//! page has the route section with the trip and interstations tables and the chart;
//! `route-comfort.svg` draws each variant's continuous comfort over the bands of N_MV's
//! classes at 6·C_Cz, on the curves' own axis; a study without a route has neither chart nor
//! section, its charts a 404 problem saying why.

use serde_json::{Value, json};

use crate::nonlinear_plots::texts;
use crate::plots::{finished, xml};
use crate::support::{small_study, spawn_app};
use metrodyn::report::{ChartQuery, chart, chart_svg};
use metrodyn::sim::{StudyResult, parse_study};

/// The stations' marks' grey, kept for them (`report::draw_route::STATION`).
const STATION: &str = "#404040";

/// Each `<polyline>` of the SVG: its stroke and its points in pixels.
fn polylines(svg: &str) -> Vec<(String, Vec<(f64, f64)>)> {
    xml(svg)
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let points = n
                .attribute("points")
                .unwrap_or_default()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            let stroke = n.attribute("stroke").unwrap_or_default().to_uppercase();
            (stroke, points)
        })
        .collect()
}

/// The distinct x pixels of the stations' marks (vertical grey lines, in both panels).
fn station_marks(svg: &str) -> Vec<f64> {
    let mut xs: Vec<f64> = polylines(svg)
        .into_iter()
        .filter(|(stroke, p)| stroke == STATION && p.len() == 2 && p[0].0 == p[1].0)
        .map(|(_, p)| p[0].0)
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs
}

#[tokio::test]
async fn the_route_chart_draws_each_variant_along_the_line_with_its_stations() {
    let app = spawn_app();
    let stations = [0.0, 400.0, 900.0];
    let study = json!({"variants": ["spring", "electromechanical"], "route": {
        "stations_m": stations, "line_speed_kmh": 60, "dwell_s": 20, "trips_per_day": 100}});
    let (id, results) = finished(&app, &study).await;
    let reply = app.get(&format!("/v1/studies/{id}/plots/route.svg")).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert_eq!(reply.content_type(), "image/svg+xml");
    let result: StudyResult = serde_json::from_value(results.clone()).unwrap();
    let request = parse_study(study.to_string().as_bytes()).unwrap();
    let drawn = chart(request.request(), &result, "route", &ChartQuery::default()).unwrap();
    assert_eq!(reply.text, chart_svg(&drawn).unwrap());
    let texts = texts(&reply.text);
    for label in [
        "spring (1)",
        "electromechanical (2)",
        "stations (numbered)",
        "1",
        "2",
        "3",
    ] {
        assert!(texts.iter().any(|t| t == label), "{label:?} in {texts:?}");
    }
    // The curves (a point per 50 m bin): both variants' speeds, the electromechanical
    // car's power alone (the spring car harvests none), one polyline each.
    let bins = results["pieces"][1]["details"]["route"]["series"]["from_m"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(bins, 18);
    let curves: Vec<_> = polylines(&reply.text)
        .into_iter()
        .filter(|(_, p)| p.len() == bins)
        .collect();
    assert_eq!(curves.len(), 3, "{curves:?}");
    assert_ne!(curves[0].0, curves[1].0, "a colour per variant");
    assert_eq!(
        curves[1].0, curves[2].0,
        "a variant's colour in both panels"
    );
    // The stations where the curves' axis puts their distances: bin k's point is at its
    // middle, 25 + 50·k m.
    let speed = &curves[0].1;
    let per_m = (speed[16].0 - speed[0].0) / 800.0;
    let marks = station_marks(&reply.text);
    assert_eq!(marks.len(), stations.len(), "{marks:?}");
    for (mark, s) in marks.iter().zip(stations) {
        let expected = speed[0].0 + (s - 25.0) * per_m;
        assert!(
            (mark - expected).abs() <= 1.5,
            "{s} m: {mark} px, not {expected}"
        );
    }
    report_has_the_route_section(&app, &id, &results).await;
}

/// The report page's route section: the trip table with each piece's figures, the
/// interstations' table, the chart.
async fn report_has_the_route_section(app: &crate::support::TestApp, id: &str, results: &Value) {
    let page = app.get(&format!("/v1/studies/{id}/report")).await;
    assert_eq!(page.status, 200);
    let doc = xml(&page.text);
    let by_id = |name: &str| {
        doc.descendants()
            .find(|n| n.attribute("id") == Some(name))
            .unwrap_or_else(|| panic!("no #{name}"))
    };
    by_id("route");
    let rows = |table: &str| {
        by_id(table)
            .descendants()
            .filter(|n| n.has_tag_name("tr"))
            .count()
            - 1
    };
    assert_eq!(rows("route-trip"), 2, "a row per piece");
    assert_eq!(
        rows("route-interstations"),
        4,
        "a row per piece and interstation"
    );
    let trip = by_id("route-trip");
    let cells: Vec<String> = trip
        .descendants()
        .filter(|n| n.has_tag_name("td"))
        .filter_map(|n| n.text().map(str::to_string))
        .collect();
    let route = &results["pieces"][1]["details"]["route"];
    let per_day = route["energy_per_day_kwh"].as_f64().unwrap();
    // Four significant digits.
    let near = |c: &String| {
        c.parse::<f64>()
            .is_ok_and(|v| (v - per_day).abs() <= 5e-4 * per_day)
    };
    assert!(cells.iter().any(near), "{per_day} kWh in {cells:?}");
    assert!(
        page.text
            .contains("<figure class=\"plot\" data-plot=\"route\">\n<svg")
    );
    assert_eq!(page.text.matches("data-plot=\"route\"").count(), 1);
}

#[tokio::test]
async fn a_study_without_a_route_has_no_route_chart_or_section() {
    let app = spawn_app();
    let (id, _) = finished(&app, &small_study()).await;
    let problem = app
        .get(&format!("/v1/studies/{id}/plots/route.svg"))
        .await
        .assert_problem(404, Some("plot"));
    app.get(&format!("/v1/studies/{id}/plots/route-comfort.svg"))
        .await
        .assert_problem(404, Some("plot"));
    let detail = problem["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("The chart `route` does not apply to this study: ")
            && detail.contains("has no `route`"),
        "{detail}"
    );
    let page = app.get(&format!("/v1/studies/{id}/report")).await;
    assert!(!page.text.contains("id=\"route\""));
    assert!(!page.text.contains("data-plot=\"route\""));
    assert!(!page.text.contains("data-plot=\"route-comfort\""));
}

/// The band fills of `route-comfort.svg` (`report::draw_route::BAND_FILL`), from very
/// comfortable to very uncomfortable.
const BAND_FILL: [&str; 5] = ["#E2F2E2", "#EEF6DA", "#FCF6D6", "#FCE6D2", "#F8D6D6"];

#[tokio::test]
async fn the_route_comfort_chart_draws_each_variant_over_the_comfort_classes() {
    let app = spawn_app();
    let study = json!({"variants": ["spring", "electromechanical"], "route": {
        "stations_m": [0.0, 400.0, 900.0], "line_speed_kmh": 60, "dwell_s": 20}});
    let (id, results) = finished(&app, &study).await;
    let reply = app
        .get(&format!("/v1/studies/{id}/plots/route-comfort.svg"))
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert_eq!(reply.content_type(), "image/svg+xml");
    let result: StudyResult = serde_json::from_value(results.clone()).unwrap();
    let request = parse_study(study.to_string().as_bytes()).unwrap();
    let drawn = chart(
        request.request(),
        &result,
        "route-comfort",
        &ChartQuery::default(),
    );
    assert_eq!(reply.text, chart_svg(&drawn.unwrap()).unwrap());
    // The legend names N_MV's classes (EN 12299: 1, 2, 4 and 5) at C_Cz = N_MV / 6.
    let texts = texts(&reply.text);
    for label in [
        "spring (1)",
        "electromechanical (2)",
        "very comfortable, < 0.167",
        "comfortable, 0.167–0.333",
        "medium, 0.333–0.667",
        "uncomfortable, 0.667–0.833",
        "very uncomfortable, ≥ 0.833",
    ] {
        assert!(texts.iter().any(|t| t == label), "{label:?} in {texts:?}");
    }
    // A curve per variant in each panel, a point per bin with a value; the upper panel's are
    // pivot 1's.
    let values = |piece: usize, pivot: &str| -> Vec<f64> {
        let series = &results["pieces"][piece]["details"]["route"]["series"];
        series[pivot]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(Value::as_f64)
            .collect()
    };
    let em = values(1, "cc_z1");
    assert!(em.len() >= 10, "{em:?}");
    let curves: Vec<_> = polylines(&reply.text)
        .into_iter()
        .filter(|(stroke, p)| stroke != STATION && p.len() > 2)
        .collect();
    let lengths: Vec<usize> = curves.iter().map(|(_, p)| p.len()).collect();
    let expected: Vec<usize> = [(0, "cc_z1"), (1, "cc_z1"), (0, "cc_z2"), (1, "cc_z2")]
        .map(|(piece, pivot)| values(piece, pivot).len())
        .into();
    assert_eq!(lengths, expected);
    // The first band's top is at 1/6 m/s² on the curves' own axis: the pixel scale from the
    // electromechanical car's highest and lowest values of pivot 1.
    let pixels = &curves[1].1;
    let (lo, hi) = extremes(&em);
    let per = (pixels[hi].1 - pixels[lo].1) / (em[hi] - em[lo]);
    let at = |v: f64| pixels[lo].1 + (v - em[lo]) * per;
    let band = first_band(&reply.text);
    assert!(
        (band.0 - at(1.0 / 6.0)).abs() <= 1.5 && (band.1 - at(0.0)).abs() <= 1.5,
        "band {band:?} px, not {:?}",
        (at(1.0 / 6.0), at(0.0))
    );
    let page = app.get(&format!("/v1/studies/{id}/report")).await;
    assert_eq!(page.text.matches("data-plot=\"route-comfort\"").count(), 1);
    // The charts of the variants at one speed draw the route's pieces, filed at its top speed.
    for plot in ["comfort", "trade-off"] {
        let reply = app.get(&format!("/v1/studies/{id}/plots/{plot}.svg")).await;
        assert_eq!(reply.status, 200, "{plot}: {}", reply.text);
        let words = crate::nonlinear_plots::texts(&reply.text);
        assert!(
            words
                .iter()
                .any(|t| t.contains("over the route (top speed 60 km/h)")),
            "{plot}: {words:?}"
        );
        assert!(!words.iter().any(|t| t == "no results yet"), "{plot}");
    }
}

/// The indices of the smallest and the largest value.
fn extremes(v: &[f64]) -> (usize, usize) {
    let by = |a: &(usize, &f64), b: &(usize, &f64)| a.1.total_cmp(b.1);
    let lo = v.iter().enumerate().min_by(by).unwrap().0;
    let hi = v.iter().enumerate().max_by(by).unwrap().0;
    (lo, hi)
}

/// The top and bottom pixel of the upper panel's very comfortable band (its first fill).
fn first_band(svg: &str) -> (f64, f64) {
    let doc = xml(svg);
    let rect = doc
        .descendants()
        .find(|n| {
            n.has_tag_name("rect")
                && n.attribute("fill")
                    .is_some_and(|f| f.eq_ignore_ascii_case(BAND_FILL[0]))
        })
        .expect("a band");
    let number = |name: &str| rect.attribute(name).unwrap().parse::<f64>().unwrap();
    (number("y"), number("y") + number("height"))
}
