//! Cancellation, server-sent events, fairness between studies, and pieces that fail or
//! panic (the study fails with a clear error, the worker lives on).

use std::sync::Arc;
use std::time::{Duration, Instant};

use futures::StreamExt;
use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::support::{
    AppOptions, STUDY_DEADLINE, TestApp, assert_a_cancel_frees_the_worker, gated_app, small_study,
    spawn_app, spawn_app_with,
};
use metrodyn::sim::{self, SimError};
use metrodyn::worker::Runner;

fn study_with_seed(seed: u64, speeds: &[u32]) -> Value {
    json!({"speeds_kmh": speeds, "samples": 1024, "warmup_s": 0.1, "seed": seed})
}

/// Submit a study and wait until the (only, gated) worker holds its first piece.
async fn submit_held(app: &TestApp, seed: u64, speeds: &[u32]) -> String {
    let id = app.submit_ok(&study_with_seed(seed, speeds)).await;
    app.wait_for(&id, "claimed", |s| s["progress"]["pieces_running"] == 1)
        .await;
    id
}

#[tokio::test]
async fn a_queued_study_cancelled_never_runs() {
    let (gate, app) = gated_app(AppOptions::default());
    let first = submit_held(&app, 1, &[60]).await;
    let second = app.submit_ok(&study_with_seed(2, &[60, 70])).await;
    let cancel = app
        .post_raw(&format!("/v1/studies/{second}/cancel"), "")
        .await;
    assert_eq!(cancel.status, StatusCode::ACCEPTED, "{}", cancel.text);
    assert_eq!(cancel.json()["status"], "cancelled");
    gate.open();
    app.wait_succeeded(&first).await;
    let second = app.study(&second).await;
    assert_eq!(second["status"], "cancelled");
    assert_eq!(second["progress"]["pieces_done"], 0);
    assert!(gate.log.lock().unwrap().iter().all(|(seed, _)| *seed == 1));
}

#[tokio::test]
async fn a_running_study_cancelled_stores_nothing_computed_after_the_cancel() {
    let (gate, app) = gated_app(AppOptions::default());
    let id = submit_held(&app, 3, &[50, 60, 70]).await;
    let cancel = app.post_raw(&format!("/v1/studies/{id}/cancel"), "").await;
    assert_eq!(cancel.status, StatusCode::ACCEPTED);
    let cancelled = cancel.json();
    assert_eq!(cancelled["cancel_requested"], true);
    // The lease ends with the cancel; the worker learns it at its next heartbeat.
    assert_eq!(cancelled["progress"]["pieces_running"], 0);
    // The held piece now finishes: its result is refused, and the refusal counted.
    gate.open();
    let start = Instant::now();
    while !app
        .get("/metrics")
        .await
        .text
        .contains("metrodyn_refused_writes_total{reason=\"cancelled\"} 1")
    {
        assert!(
            start.elapsed() < STUDY_DEADLINE,
            "the result was not refused"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let study = app.study(&id).await;
    assert_eq!(study["status"], "cancelled");
    assert_eq!(study["progress"]["pieces_done"], 0);
    // Cancelling again is harmless.
    let again = app.post_raw(&format!("/v1/studies/{id}/cancel"), "").await;
    assert_eq!(again.status, StatusCode::ACCEPTED);
    let results = app.get(&format!("/v1/studies/{id}/results")).await.json();
    assert_eq!(results["partial"], true);
    assert_eq!(results["pieces_done"], 0);
    assert_eq!(
        gate.log.lock().unwrap().len(),
        1,
        "no piece started after the cancel"
    );
}

/// A cancel stops the piece itself, not only its result: the only worker, in the middle of a
/// piece of ~30 million steps, is free again within about a heartbeat and runs the next
/// study; the stopped piece writes nothing (not even a refused result).
#[tokio::test]
async fn a_cancel_interrupts_the_running_piece_and_frees_its_worker() {
    let long = json!({"speeds_kmh": [60], "variants": ["spring"], "realizations": 200,
                      "samples": 131072});
    // The cancelled piece alone needs well over 10 s of CPU on a fast core.
    let (app, _) = assert_a_cancel_frees_the_worker(&long).await;
    let metrics = app.get("/metrics").await.text;
    assert!(
        metrics.contains("metrodyn_refused_writes_total{reason=\"cancelled\"} 0"),
        "the stopped piece tried to write: {metrics}"
    );
}

#[tokio::test]
async fn a_finished_study_cannot_be_cancelled() {
    let app = spawn_app();
    let id = app.submit_ok(&small_study()).await;
    app.wait_succeeded(&id).await;
    app.post_raw(&format!("/v1/studies/{id}/cancel"), "")
        .await
        .assert_problem(409, None);
    assert_eq!(app.study(&id).await["status"], "succeeded");
}

/// Open the event stream of a study and read it until it closes: (event, data) pairs.
async fn study_events(app: &TestApp, id: &str) -> Vec<(String, Value)> {
    events_at(&app.url(&format!("/v1/studies/{id}/events"))).await
}

/// Read the event stream at `url` until it closes (any node of a cluster serves it).
pub(crate) async fn events_at(url: &str) -> Vec<(String, Value)> {
    let response = crate::support::client().get(url).send().await.unwrap();
    assert_eq!(response.status(), StatusCode::OK);
    let content_type = response.headers()["content-type"].to_str().unwrap();
    assert!(
        content_type.starts_with("text/event-stream"),
        "{content_type}"
    );
    let mut stream = response.bytes_stream();
    let mut buffer = String::new();
    let deadline = Instant::now() + STUDY_DEADLINE;
    while let Ok(Some(chunk)) = tokio::time::timeout_at(deadline.into(), stream.next()).await {
        buffer.push_str(&String::from_utf8_lossy(&chunk.expect("chunk")));
    }
    assert!(Instant::now() < deadline, "the event stream did not end");
    buffer
        .split("\n\n")
        .filter_map(|block| {
            let field = |name: &str| {
                block
                    .lines()
                    .find_map(|l| l.strip_prefix(name).map(|v| v.trim().to_string()))
            };
            Some((
                field("event:")?,
                serde_json::from_str(&field("data:")?).ok()?,
            ))
        })
        .collect()
}

#[tokio::test]
async fn events_report_progress_until_a_final_end_event() {
    let app = spawn_app();
    let id = app
        .submit_ok(&json!({"speeds_kmh": [40, 60, 80], "samples": 4096}))
        .await;
    let events = study_events(&app, &id).await;
    let (last, rest) = events.split_last().expect("events");
    assert_eq!(last.0, "end");
    assert_eq!(last.1["status"], "succeeded");
    assert_eq!(last.1["progress"]["pieces_done"], 6);
    assert!(
        rest.iter().all(|(name, _)| name == "progress"),
        "{events:?}"
    );
    let done: Vec<u64> = rest
        .iter()
        .map(|(_, s)| s["progress"]["pieces_done"].as_u64().unwrap())
        .collect();
    assert!(
        done.windows(2).all(|w| w[0] <= w[1]),
        "progress goes forward: {done:?}"
    );

    // A finished study's stream is just its end.
    let events = study_events(&app, &id).await;
    assert_eq!(events.len(), 1);
    assert_eq!(events[0].0, "end");
}

#[tokio::test]
async fn studies_share_the_workers_in_turn() {
    let (gate, app) = gated_app(AppOptions::default());
    let a = submit_held(&app, 10, &[40, 50, 60]).await;
    let b = app.submit_ok(&study_with_seed(20, &[40, 50, 60])).await;
    gate.open();
    app.wait_succeeded(&a).await;
    app.wait_succeeded(&b).await;
    let seeds: Vec<u64> = gate.log.lock().unwrap().iter().map(|(s, _)| *s).collect();
    // After A's first piece, B (served least recently) and A alternate until B runs alone.
    assert_eq!(
        seeds,
        vec![10, 20, 10, 20, 10, 20, 10, 20, 10, 20, 10, 20],
        "{seeds:?}"
    );
}

/// A runner that fails (`seed` 666) or panics (`seed` 777) on piece 1, and simulates
/// otherwise.
fn faulty_runner() -> Runner {
    Arc::new(|plan: &sim::Plan, index: usize, cancel: &sim::Cancel| {
        match (plan.study.request().seed, index) {
            (666, 1) => Err(SimError::Unstable { max_real_part: 0.5 }),
            (777, 1) => panic!("index out of bounds in a test"),
            _ => plan.run_piece_until(index, cancel),
        }
    })
}

async fn assert_fails_then_worker_lives(seed: u64, kind: &str, says: &str) {
    let app = spawn_app_with(AppOptions {
        workers: 1,
        runner: faulty_runner(),
        ..AppOptions::default()
    });
    let id = app.submit_ok(&study_with_seed(seed, &[40, 50, 60])).await;
    let study = app.wait_final(&id).await;
    assert_eq!(study["status"], "failed", "{study}");
    let error = &study["error"];
    assert_eq!(error["type"], format!("urn:metrodyn:problem:{kind}"));
    assert_eq!(error["instance"], format!("/v1/studies/{id}"));
    let detail = error["detail"].as_str().unwrap();
    assert!(
        detail.contains(says) && detail.contains("piece 1"),
        "{detail}"
    );
    // The only worker survived and runs the next study.
    let next = app.submit_ok(&study_with_seed(1, &[40])).await;
    app.wait_succeeded(&next).await;
    tokio::time::sleep(Duration::from_millis(50)).await;
    assert_eq!(app.study(&id).await["status"], "failed");
}

#[tokio::test]
async fn a_failing_simulation_fails_its_study_with_the_message() {
    assert_fails_then_worker_lives(666, "simulation-failed", "does not decay").await;
}

#[tokio::test]
async fn a_vehicle_that_cannot_be_simulated_fails_its_study_with_a_clear_error() {
    // Valid numbers, but primary springs of 1e-300 N/m leave body and bogies floating: the
    // simulator finds a mode that does not decay. Real input, the real simulator.
    let app = spawn_app();
    let doc = json!({"speeds_kmh": [40], "samples": 2048, "warmup_s": 0.5,
        "vehicle": {"preset": "metro-81-717", "overrides": {"primary.k1": 1e-300}}});
    let id = app.submit_ok(&doc).await;
    let study = app.wait_final(&id).await;
    assert_eq!(study["status"], "failed", "{study}");
    let detail = study["error"]["detail"].as_str().unwrap();
    assert!(detail.contains("does not decay"), "{detail}");
    let next = app
        .submit_ok(&json!({"speeds_kmh": [40], "samples": 2048}))
        .await;
    app.wait_succeeded(&next).await;
}

#[tokio::test]
async fn a_panicking_simulation_fails_its_study_and_the_worker_lives_on() {
    assert_fails_then_worker_lives(777, "simulator-panicked", "index out of bounds").await;
}
