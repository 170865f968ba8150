//! EN 12299's mean comfort by the standard's own sample (issue 27, item 5), through HTTP: the
//! N_MV terms pool the 5 s blocks of all realizations of a speed, and take a comfort class
//! only from 60 of them or more.

use serde_json::{Value, json};

use crate::support::spawn_app;

/// The one piece of a study of the spring car at 80 km/h with `extra` fields, as served.
async fn piece_of(extra: Value) -> Value {
    let app = spawn_app();
    let mut study = json!({"speeds_kmh": [80], "variants": ["spring"]});
    study
        .as_object_mut()
        .unwrap()
        .extend(extra.as_object().unwrap().clone());
    let id = app.submit_ok(&study).await;
    app.wait_succeeded(&id).await;
    let results = app.get(&format!("/v1/studies/{id}/results")).await.json();
    results["pieces"][0].clone()
}

/// `details.en12299` of `piece`, its `blocks` (each realization's) and `nmv_blocks` (pooled)
/// checked.
fn comfort_of(piece: &Value, blocks: u64, pooled: u64) -> &Value {
    let details = &piece["details"]["en12299"];
    let got = (&details["blocks"], &details["nmv_blocks"]);
    assert_eq!(got, (&json!(blocks), &json!(pooled)), "{details}");
    details
}

fn flags_about_blocks(piece: &Value) -> Vec<String> {
    piece["details"]["flags"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .filter(|f| f.starts_with("en12299_nmv_z1, en12299_nmv_z2:"))
        .map(String::from)
        .collect()
}

/// The default record (32768 samples at 1 ms, 32.8 s) holds 6 whole 5 s blocks: one
/// realization reports the N_MV terms from 6 blocks, a flag saying the standard takes 60, and
/// no class; 10 realizations pool 60 blocks and get a class, with no flag, and so does one
/// record of 300 s.
#[tokio::test]
async fn the_class_needs_sixty_blocks() {
    let one = piece_of(json!({})).await;
    let details = comfort_of(&one, 6, 6);
    assert_eq!(details["blocks_required"], 60);
    assert_eq!(details["nmv_vertical_class"], json!([null, null]));
    assert!(
        one["indicators"]["en12299_nmv_z1"]["value"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    let flags = flags_about_blocks(&one);
    assert_eq!(flags.len(), 1, "{:?}", one["details"]["flags"]);
    assert!(
        flags[0].contains("6 blocks of 5 s (6 per realization × 1)")
            && flags[0].contains("at least 60")
            && flags[0].contains("10 realizations"),
        "{}",
        flags[0]
    );

    let ten = piece_of(json!({"realizations": 10})).await;
    // `blocks` is each realization's, as it always was; the N_MV terms pool them.
    let details = comfort_of(&ten, 6, 60);
    let classes = details["nmv_vertical_class"].as_array().unwrap();
    for (k, class) in classes.iter().enumerate() {
        let value = ten["indicators"][format!("en12299_nmv_z{}", k + 1)]["value"]
            .as_f64()
            .unwrap();
        let want = match value {
            v if v < 1.0 => "very comfortable",
            v if v < 2.0 => "comfortable",
            v if v < 4.0 => "medium",
            v if v < 5.0 => "uncomfortable",
            _ => "very uncomfortable",
        };
        assert_eq!(class, want, "pivot {}: {value}", k + 1);
    }
    assert!(flags_about_blocks(&ten).is_empty());
    // One value, pooled: no spread over realizations.
    assert!(ten["indicators"]["en12299_nmv_z1"].get("min").is_none());

    // Or one record long enough: 300 s.
    let long = piece_of(json!({"samples": 300_000})).await;
    let details = comfort_of(&long, 60, 60);
    assert!(details["nmv_vertical_class"][0].is_string() && flags_about_blocks(&long).is_empty());
}
