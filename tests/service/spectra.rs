//! Standard track spectra through HTTP: the catalogue, studies on them by both methods, and
//! the errors of a spectrum given with the paper's parameters.

use serde_json::{Value, json};

use crate::support::{direct_result, spawn_app};

#[tokio::test]
async fn the_catalogue_lists_every_spectrum_with_formula_parameters_and_source() {
    let app = spawn_app();
    let reply = app.get("/v1/track-spectra").await;
    assert_eq!(reply.status, 200);
    let list = reply.json();
    let names: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let mut want = vec!["paper-table-2", "ore-b176-low", "ore-b176-high"];
    want.extend(["fra-1", "fra-2", "fra-3", "fra-4", "fra-5", "fra-6"]);
    for name in want {
        assert!(names.contains(&name), "{name} in {names:?}");
    }
    for s in list.as_array().unwrap() {
        assert!(s["vertical"].as_str().unwrap().contains('='), "{s}");
        assert!(s["parameters"].is_object() && !s["source"].as_str().unwrap().is_empty());
    }
    let fra4 = list
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "fra-4")
        .unwrap();
    assert_eq!(fra4["parameters"]["a_v_cm2_rad_m"], 0.5376);
    assert!(fra4["cross_level"].is_string());
}

fn on(spectrum: &str, method: &str) -> Value {
    json!({"speeds_kmh": [60], "variants": ["electromechanical"], "method": method,
        "samples": 16384, "warmup_s": 2, "seed": 5,
        "track": {"kind": "random", "spectrum": spectrum}})
}

#[tokio::test]
async fn a_standard_spectrum_drives_both_methods_with_its_cross_level() {
    let app = spawn_app();
    let mut results = Vec::new();
    for method in ["spectral", "time"] {
        let study = on("fra-4", method);
        let id = app.submit_ok(&study).await;
        app.wait_succeeded(&id).await;
        let got = app.get(&format!("/v1/studies/{id}/results")).await.json();
        assert_eq!(got, direct_result(&study));
        let track = &got["pieces"][0]["details"]["track"];
        assert_eq!(track["spectrum"], "fra-4", "{track}");
        results.push(got);
    }
    let paper = direct_result(
        &json!({"speeds_kmh": [60], "variants": ["electromechanical"],
        "method": "spectral"}),
    );
    let c1 = |r: &Value| {
        r["pieces"][0]["indicators"]["C1"]["value"]
            .as_f64()
            .unwrap()
    };
    assert_ne!(c1(&results[0]), c1(&paper), "the spectrum changes the ride");
    // The time method's generated rail follows the filter's PSD where the record resolves it.
    let spectra = &results[1]["pieces"][0]["details"]["spectra"];
    let f = spectra["f_hz"].as_array().unwrap();
    let (generated, filter) = (&spectra["track_generated"], &spectra["track_filter"]);
    let (mut sum, mut n) = (0.0, 0);
    for (k, fk) in f.iter().enumerate() {
        if (1.0..=20.0).contains(&fk.as_f64().unwrap()) {
            sum += generated[k].as_f64().unwrap() / filter[k].as_f64().unwrap();
            n += 1;
        }
    }
    let mean = sum / n as f64;
    assert!(
        (0.8..1.25).contains(&mean),
        "generated/filter over 1–20 Hz: {mean}"
    );
    // Both methods see the same track: the spectral method's C1 on the filter's PSD is close
    // to the time method's estimate from one 16 s record.
    let mut truncated = on("fra-4", "spectral");
    truncated["track"]["spectral_psd"] = json!("truncated");
    let spectral = direct_result(&truncated);
    let ratio = c1(&results[1]) / c1(&spectral);
    assert!((0.85..1.15).contains(&ratio), "time/spectral C1: {ratio}");
}

#[tokio::test]
async fn a_spectrum_with_the_papers_parameters_or_an_unknown_name_is_refused() {
    let app = spawn_app();
    let cases = [
        (json!({"track": {"spectrum": "fra-7"}}), "track.spectrum"),
        (
            json!({"track": {"spectrum": "ore-b176-low", "variance_mm2": 20}}),
            "track.variance_mm2",
        ),
        (
            json!({"track": {"spectrum": "fra-2", "coherence": 0.5}}),
            "track.coherence",
        ),
    ];
    for (study, field) in cases {
        app.submit(&study).await.assert_problem(422, Some(field));
    }
}
