//! Several nodes on one PostgreSQL database, as real processes: HTTP-only nodes
//! (`serve --workers 0`) and `metrodyn worker` processes. They run in the PostgreSQL pass of
//! the suite (`backends`). In the SQLite pass they do nothing where that pass will run them,
//! and otherwise fail in CI or say `SKIPPED` (see `postgres`).

use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::lifecycle::events_at;
use crate::nodes::{Node, fresh_claim_of, piece_rows};
use crate::postgres::{answering_server, skip_or_fail};
use crate::results::cli_run;
use crate::support::{Backend, STUDY_DEADLINE, TestDatabase};

/// A fresh database in the PostgreSQL pass; `None` in the SQLite pass, after failing (in CI)
/// or saying `SKIPPED` if there will be no PostgreSQL pass to run the test.
fn postgres_database(test: &str) -> Option<TestDatabase> {
    if Backend::current() == Backend::Postgres {
        return Some(TestDatabase::new());
    }
    if let Err(reason) = answering_server() {
        skip_or_fail(test, &reason);
    }
    None
}

/// Two pieces of about a tenth of a second each: long enough to be killed in the middle,
/// short enough for 30 studies in seconds. Every study differs (speed and seed).
fn study(k: u64) -> Value {
    json!({"speeds_kmh": [50 + 10 * (k % 5)], "samples": 8192, "warmup_s": 1,
           "realizations": 10, "seed": 100 + k})
}

#[tokio::test]
async fn two_http_nodes_and_three_workers_survive_a_killed_worker_with_every_piece_once() {
    let Some(database) = postgres_database("the cluster test") else {
        return;
    };
    let http = [Node::serve(&database, 0), Node::serve(&database, 0)];
    let mut workers: Vec<Node> = (0..3).map(|_| Node::worker(&database, 1)).collect();
    let studies: Vec<Value> = (0..30).map(study).collect();
    let mut ids = Vec::new();
    for (k, doc) in studies.iter().enumerate() {
        ids.push(http[k % 2].submit(doc).await);
    }

    // Kill the first worker while it holds a piece it claimed a moment ago (a piece takes
    // far longer than the 40 ms allowed), then start a replacement.
    let victim = workers.remove(0);
    let start = Instant::now();
    let held = loop {
        if let Some(held) = fresh_claim_of(&database, victim.pid(), Duration::from_millis(40)).await
        {
            break held;
        }
        assert!(
            start.elapsed() < STUDY_DEADLINE,
            "the worker never held a piece"
        );
    };
    victim.kill();
    let (study_id, index, attempt) = &held;
    let rows = piece_rows(&database, study_id).await;
    assert_eq!(
        rows[*index as usize],
        (*index, *attempt, "running".to_string()),
        "mid-piece"
    );
    workers.push(Node::worker(&database, 1));

    for (k, id) in ids.iter().enumerate() {
        let done = http[(k + 1) % 2].wait_final(id).await;
        assert_eq!(done["status"], "succeeded", "{done}");
    }
    for (id, doc) in ids.iter().zip(&studies) {
        let rows = piece_rows(&database, id).await;
        assert_eq!(rows.len(), 2, "one row per piece");
        assert!(rows.iter().all(|(_, _, s)| s == "done"), "{rows:?}");
        let results = http[0].get(&format!("/v1/studies/{id}/results")).await;
        let printed: Value = serde_json::from_str(&cli_run(doc, false)).expect("CLI JSON");
        assert_eq!(
            results, printed,
            "study {id}: the numbers of `metrodyn run`"
        );
    }
    // The killed piece was run again by another worker; its last attempt is the one kept.
    let rows = piece_rows(&database, study_id).await;
    assert_eq!(
        rows[*index as usize],
        (*index, attempt + 1, "done".to_string())
    );
}

#[tokio::test]
async fn a_cancel_on_one_node_ends_the_piece_running_on_a_worker_process() {
    let Some(database) = postgres_database("the cross-node cancel") else {
        return;
    };
    let (a, b) = (Node::serve(&database, 0), Node::serve(&database, 0));
    let worker = Node::worker(&database, 1);
    // One piece of several seconds: it is certainly running when the cancel arrives.
    let long = json!({"speeds_kmh": [60], "samples": 8192, "warmup_s": 1,
                      "realizations": 200, "variants": ["spring"]});
    let id = b.submit(&long).await;
    b.wait_until(&format!("/v1/studies/{id}"), "running", |s| {
        s["progress"]["pieces_running"] == 1
    })
    .await;
    let cancelled = cancel(&a, &id).await;
    assert_eq!(cancelled["status"], "cancelled");
    assert_eq!(
        cancelled["progress"]["pieces_running"], 0,
        "the lease ended with the cancel"
    );
    // The worker either finishes its computation and the store refuses the write, or its
    // next lease renewal finds the lease gone first and stops the run (on a loaded machine
    // the run outlasts the renewal period); both leave nothing stored. Its one thread is
    // free again only once it is done with the piece: a second study that succeeds says so.
    let next = b.submit(&crate::support::small_study()).await;
    b.wait_until(&format!("/v1/studies/{next}"), "the next study", |s| {
        s["status"] == "succeeded"
    })
    .await;
    let metrics = worker.get_text("/metrics").await;
    let refused = metrics
        .lines()
        .find_map(|l| l.strip_prefix("metrodyn_refused_writes_total{reason=\"cancelled\"} "))
        .map_or(0, |n| n.trim().parse::<u64>().expect("a count"));
    assert!(
        refused <= 1,
        "one piece, at most one refused write: {metrics}"
    );
    assert!(metrics.contains("metrodyn_workers 1"), "{metrics}");
    let results = b.get(&format!("/v1/studies/{id}/results")).await;
    assert_eq!(
        results["pieces_done"], 0,
        "nothing computed after the cancel is stored"
    );
    assert_eq!(
        b.get(&format!("/v1/studies/{id}")).await["status"],
        "cancelled"
    );
}

async fn cancel(node: &Node, id: &str) -> Value {
    let reply = crate::support::client()
        .post(format!("{}/v1/studies/{id}/cancel", node.base))
        .send()
        .await
        .unwrap();
    assert_eq!(reply.status(), 202);
    reply.json().await.unwrap()
}

#[tokio::test]
async fn an_idle_worker_process_starts_new_work_at_once_and_events_reach_any_node() {
    let Some(database) = postgres_database("the wake-up test") else {
        return;
    };
    let (a, b) = (Node::serve(&database, 0), Node::serve(&database, 0));
    let worker = Node::worker(&database, 1);
    worker
        .wait_until("/readyz", "ready", |r| r["status"] == "ready")
        .await;
    // The worker's fallback poll is a second: five starts within 250 ms each are the
    // notification's doing, not the poll's luck (which would give them with a chance of
    // 0.25⁵, 0.1 %). 100 ms was exceeded once, at 134 ms, with the whole suite running on a
    // 2-core machine.
    for k in 0..5 {
        tokio::time::sleep(Duration::from_millis(150 + 70 * k)).await;
        let id = a
            .submit(&json!({"speeds_kmh": [60], "samples": 1024, "seed": k}))
            .await;
        let events = events_at(&format!("{}/v1/studies/{id}/events", b.base)).await;
        let (name, end) = events.last().expect("events");
        assert_eq!(
            (name.as_str(), &end["status"]),
            ("end", &json!("succeeded"))
        );
        let waited = millis_between(&end["created_at"], &end["started_at"]);
        assert!(waited < 250, "study {k} waited {waited} ms for a worker");
    }
}

/// Milliseconds from one RFC 3339 timestamp of the API (UTC, milliseconds) to another.
fn millis_between(from: &Value, to: &Value) -> i64 {
    let ms = |t: &Value| -> i64 {
        let t = t.as_str().expect("a timestamp");
        let clock = &t[t.find('T').expect("RFC 3339") + 1..t.len() - 1];
        let parts: Vec<f64> = clock.split(':').map(|p| p.parse().unwrap()).collect();
        ((parts[0] * 3600.0 + parts[1] * 60.0 + parts[2]) * 1000.0).round() as i64
    };
    (ms(to) - ms(from)).rem_euclid(86_400_000)
}
