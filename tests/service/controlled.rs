//! What the answers say of a controlled variant (docs/control.md §3), over HTTP: its modal
//! tables are the two passive cars that bound it, each chart draws it as a series of its own
//! named in the legend, `?variant=` takes its law's name, and results stored before
//! `control_law` existed still read, in today's form.

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::design_plots::{KE, RN, piece_of_cell, served_chart, texts};
use crate::planted::Planted;
use crate::plots::{finished, speed_points, xml};
use crate::results::assert_results_csv;
use crate::support::{TestApp, spawn_app};
use metrodyn::report::{Chart, ChartQuery, PLOT_NAMES, plot_data, svg};
use metrodyn::sim::StudyResult;
use metrodyn::sim::car::vehicle::Variant;

fn sky() -> Value {
    json!({"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000})
}

fn on_off() -> Value {
    json!({"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 5, "r_max_ohm": 700})
}

/// Both built-in variants and two laws at two speeds, short records.
fn compared() -> Value {
    json!({"speeds_kmh": [60, 80], "samples": 4096, "warmup_s": 1,
           "control_laws": [sky(), on_off()]})
}

/// The plain electromechanical study of `compared` with R_n = `r_n`.
fn passive_at(r_n: f64) -> Value {
    json!({"speeds_kmh": [60], "samples": 4096, "warmup_s": 1, "variants": ["electromechanical"],
           "vehicle": {"preset": "metro-81-717", "overrides": {RN: r_n}}})
}

/// `table` without the fields that say which law and bound it is.
fn unlabelled(table: &Value) -> Value {
    let mut table = table.clone();
    let fields = table.as_object_mut().unwrap();
    for field in ["control_law", "bound"] {
        assert!(
            fields.remove(field).is_some(),
            "a bounding table has {field}"
        );
    }
    table
}

#[tokio::test]
async fn a_controlled_variants_modal_tables_are_the_passive_cars_at_its_bounds() {
    let app = spawn_app();
    let (id, results) = finished(&app, &compared()).await;
    assert_eq!(
        keys(&results["modal"]),
        ["electromechanical", "spring"],
        "the built-in variants keep their own"
    );
    assert_eq!(keys(&results["controlled_modal"]), ["on-off", "sky"]);
    for (law, r_min, r_max) in [("sky", 1.0, 2000.0), ("on-off", 5.0, 700.0)] {
        let bounds = &results["controlled_modal"][law];
        for (bound, r_n) in [("r_min", r_min), ("r_max", r_max)] {
            let table = &bounds[bound];
            assert_eq!(table["variant"], "electromechanical");
            assert_eq!(table["control_law"], law);
            assert_eq!(table["bound"], bound);
            assert_eq!(table["r_n_ohm"], r_n);
            let (_, passive) = finished(&app, &passive_at(r_n)).await;
            let expected = &passive["modal"]["electromechanical"];
            assert_eq!(unlabelled(table), *expected, "{law} at {bound}");
        }
        assert_ne!(bounds["r_min"]["damped"], bounds["r_max"]["damped"]);
    }
    // The report's modal section names each bounding car.
    let page = app.get(&format!("/v1/studies/{id}/report")).await.text;
    let doc = xml(&page);
    let modal = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("modal"))
        .unwrap();
    let headings: Vec<&str> = modal
        .descendants()
        .filter(|n| n.has_tag_name("h3"))
        .filter_map(|n| n.text())
        .collect();
    for label in [
        "sky at R_n = r_min = 1 Ω",
        "sky at R_n = r_max = 2000 Ω",
        "on-off at R_n = r_min = 5 Ω",
        "on-off at R_n = r_max = 700 Ω",
    ] {
        assert!(
            headings.contains(&format!("Damped modes: {label}").as_str()),
            "{label}: {headings:?}"
        );
        let column = format!("<th scope=\"col\">{label}</th>");
        assert!(page.contains(&column), "{label} has a column of Table 3");
    }
}

/// The keys of a map, sorted.
fn keys(map: &Value) -> Vec<String> {
    let mut keys: Vec<String> = map.as_object().unwrap().keys().cloned().collect();
    keys.sort();
    keys
}

#[tokio::test]
async fn every_indicator_chart_draws_each_controlled_variant_as_its_own_series() {
    let app = spawn_app();
    let (id, results) = finished(&app, &compared()).await;
    let result: StudyResult = serde_json::from_value(results.clone()).unwrap();
    for name in PLOT_NAMES {
        let reply = app.get(&format!("/v1/studies/{id}/plots/{name}.svg")).await;
        assert_eq!(reply.status, StatusCode::OK, "{name}: {}", reply.text);
        let data = plot_data(&result, name, None).unwrap();
        assert_eq!(reply.text, svg(&data).unwrap(), "{name}");
        if name == "track-psd" {
            continue;
        }
        let legend = texts(&reply.text);
        for law in ["sky", "on-off"] {
            let mine: Vec<_> = data
                .series
                .iter()
                .filter(|s| s.variant.is_some_and(|v| v.name() == law))
                .collect();
            assert!(!mine.is_empty(), "{name}: no curve of {law}");
            for series in mine {
                assert!(series.label.contains(&format!("{law} (controlled)")));
                assert!(legend.contains(&series.label), "{name}: {}", series.label);
                if data.log_log {
                    continue;
                }
                // The curve is the law's pieces, number for number.
                let indicator = series.label.split(' ').next().unwrap();
                assert_eq!(
                    series.points,
                    speed_points(&results, indicator, |p| p["control_law"] == law),
                    "{name}"
                );
            }
        }
    }
    // The second law's points carry a marker of their own (the first's are crosses).
    let smoothness = app
        .get(&format!("/v1/studies/{id}/plots/smoothness.svg"))
        .await;
    let squares = xml(&smoothness.text)
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("width") == Some("6"))
        .count();
    assert_eq!(
        squares,
        2 * 2 + 2,
        "C1 and C2 of sky at two speeds, and in the legend"
    );
    // A law's name the study has is taken where a chart takes no variant; one it has not is
    // refused by every chart.
    let with = |q: &str| format!("/v1/studies/{id}/plots/smoothness.svg?variant={q}");
    assert_eq!(app.get(&with("sky")).await.text, smoothness.text);
    for bad in ["ground", "Sky"] {
        let problem = app
            .get(&with(bad))
            .await
            .assert_problem(400, Some("variant"));
        assert!(problem.to_string().contains(bad), "{problem}");
    }
}

#[tokio::test]
async fn the_heat_map_and_the_sweep_chart_take_a_controlled_variant() {
    let app = spawn_app();
    let study = json!({"speeds_kmh": [60], "samples": 4096, "warmup_s": 1,
        "variants": ["electromechanical"], "control_laws": [sky()],
        "sweep": {"parameters": [{"path": RN, "values": [30, 270]},
            {"path": KE, "values": [1600, 3400]}]}});
    let (id, results) = finished(&app, &study).await;
    let query = ChartQuery {
        indicator: Some("C1".into()),
        variant: Variant::parse("sky").ok(),
        ..Default::default()
    };
    let Chart::Heat(map) = served_chart(&app, &id, &study, &results, "heatmap", query).await else {
        panic!("not a heat map")
    };
    assert!(map.title.contains("sky (controlled)"), "{}", map.title);
    assert_eq!(map.cells.len(), 4);
    for cell in &map.cells {
        let piece = piece_of_cell(&results, &map, cell, |p| p["control_law"] == "sky");
        assert_eq!(piece["indicators"]["C1"]["value"], cell.value);
    }
    let served = get_svg(
        &app,
        &format!("{id}/plots/heatmap.svg?variant=sky&indicator=C1"),
    )
    .await;
    // The passive car's map is another.
    let passive = get_svg(&app, &format!("{id}/plots/heatmap.svg?indicator=C1")).await;
    assert_ne!(passive, served);
    // The sweep chart has a curve of the law per value of the second parameter.
    let sweep = get_svg(&app, &format!("{id}/plots/sweep.svg?indicator=C1")).await;
    let labels = texts(&sweep);
    for ke in ["1600", "3400"] {
        let label = format!("k_e = {ke} sky (controlled)");
        assert!(labels.contains(&label), "{label}: {labels:?}");
    }
    app.get(&format!(
        "/v1/studies/{id}/plots/heatmap.svg?variant=ground"
    ))
    .await
    .assert_problem(400, Some("variant"));
    // The report's cases name the law's allowable speed too.
    let page = app.get(&format!("/v1/studies/{id}/report")).await.text;
    assert!(page.contains("[v] sky (controlled), km/h"), "{page}");
    let case = &results["cases"][0];
    assert!(
        case["controlled_allowable_speed"]["sky"].is_object(),
        "{case}"
    );
    assert_eq!(keys(&case["allowable_speed"]), ["electromechanical"]);
}

async fn get_svg(app: &TestApp, path: &str) -> String {
    let reply = app.get(&format!("/v1/studies/{path}")).await;
    assert_eq!(reply.status, StatusCode::OK, "{path}: {}", reply.text);
    reply.text
}

/// What a version before `control_law` stored of a finished controlled study: pieces with
/// the law's name in `variant`, a result keyed so too, modal tables without the bounding
/// cars. Every read answers today's form, derived again from those pieces.
#[tokio::test]
async fn a_controlled_study_stored_before_control_law_reads_in_todays_form() {
    let app = spawn_app();
    let study = json!({"speeds_kmh": [80], "samples": 4096, "warmup_s": 1,
        "variants": ["electromechanical"], "control_laws": [sky()]});
    let (id, today) = finished(&app, &study).await;
    let csv = app
        .get(&format!("/v1/studies/{id}/results?format=csv"))
        .await
        .text;
    let db = Planted::open(&app).await;
    db.wait_for_derived(&[&id], "results").await;
    db.change(
        "UPDATE pieces SET result = replace(result, \
         '\"variant\":\"electromechanical\",\"control_law\":\"sky\"', '\"variant\":\"sky\"') \
         WHERE CAST(study_id AS TEXT) = ?",
        &[&id],
    )
    .await;
    let planted = db
        .text(
            "SELECT CAST(COUNT(*) AS TEXT) FROM pieces WHERE CAST(study_id AS TEXT) = ? \
             AND result LIKE '%\"variant\":\"sky\",\"method\"%'",
            &[&id],
        )
        .await;
    assert_eq!(
        planted, "1",
        "the controlled piece is stored in the earlier form"
    );
    let old = earlier_form(&today);
    db.change(
        "UPDATE derived SET results = ?, modal = ? WHERE CAST(study_id AS TEXT) = ?",
        &[&old.to_string(), &today["modal"].to_string(), &id],
    )
    .await;
    let read = app.get(&format!("/v1/studies/{id}/results")).await;
    assert_eq!(read.status, StatusCode::OK);
    assert_eq!(read.json(), today, "derived again, in today's form");
    let stored = db
        .text(
            "SELECT results FROM derived WHERE CAST(study_id AS TEXT) = ?",
            &[&id],
        )
        .await;
    assert_eq!(stored, read.text, "and stored so");
    let again = app
        .get(&format!("/v1/studies/{id}/results?format=csv"))
        .await
        .text;
    assert_eq!(again, csv);
    assert_results_csv(&csv, &today);
    db.close().await;
}

/// `result` as a version before `control_law` wrote it.
fn earlier_form(result: &Value) -> Value {
    let mut old = result.clone();
    for piece in old["pieces"].as_array_mut().unwrap() {
        let fields = piece.as_object_mut().unwrap();
        if let Some(law) = fields.remove("control_law") {
            fields.insert("variant".into(), law);
        }
    }
    let fields = old.as_object_mut().unwrap();
    let controlled = fields.remove("controlled_allowable_speed").unwrap();
    fields.remove("controlled_modal").unwrap();
    let speeds = fields["allowable_speed"].as_object_mut().unwrap();
    speeds.extend(controlled.as_object().unwrap().clone());
    assert!(old["allowable_speed"]["sky"].is_object());
    old
}
