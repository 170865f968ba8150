//! The queue survives its database: a private PostgreSQL server (`pg_cluster`) behind two
//! HTTP nodes (`serve --workers 0`) and two worker hosts (`metrodyn worker`) is restarted in
//! the middle of running studies, once cleanly (`pg_ctl stop -m fast`, then start) and once
//! as in a crash (`-m immediate`). While it is down every node stays alive (`/healthz` 200),
//! says it is not ready, and answers a read or a submission with a 503 problem carrying
//! `Retry-After` within [`ANSWER_WITHIN`]; once it is back every node is ready again by
//! itself, the submissions refused meanwhile are sent again with their `Idempotency-Key`,
//! and every study succeeds with the very bytes of the same studies run without an outage,
//! every piece done at its first attempt and no write refused. The figures (outage length,
//! time to recover) are printed; docs/operations.md quotes them.
//!
//! Run in the PostgreSQL pass of the suite (`backends`), as `cluster` is; the server it
//! restarts is its own, never the one `METRODYN_TEST_POSTGRES` names.

use std::io::Write;
use std::time::{Duration, Instant};

use futures::future::join_all;
use reqwest::RequestBuilder;
use serde_json::{Value, json};

use crate::nodes::{Node, piece_rows};
use crate::pg_cluster::PgCluster;
use crate::postgres::{answering_server, skip_or_fail};
use crate::support::{Backend, STUDY_DEADLINE, TestDatabase, client, small_study};

/// Longest any request may take while the database is down.
const ANSWER_WITHIN: Duration = Duration::from_secs(10);
/// Studies submitted before each outage.
const BATCH: u64 = 6;

/// The private server in the PostgreSQL pass; `None` elsewhere (after failing in CI or saying
/// `SKIPPED` when there is no PostgreSQL pass), or when no cluster can be made.
fn private_server(test: &str) -> Option<PgCluster> {
    if Backend::current() != Backend::Postgres {
        if let Err(reason) = answering_server() {
            skip_or_fail(test, &reason);
        }
        return None;
    }
    match PgCluster::start() {
        Ok(cluster) => Some(cluster),
        Err(reason) => {
            skip_or_fail(test, &format!("no private PostgreSQL server: {reason}"));
            None
        }
    }
}

/// Study `k`: the small study with a seed of its own.
fn study(k: u64) -> Value {
    let mut doc = small_study();
    doc["seed"] = json!(1000 + k);
    // Pieces of a few hundred milliseconds, not a few: the batch must still be running when
    // the server stops, however fast this machine submits and runs them.
    doc["realizations"] = json!(32);
    doc
}

/// One answer, and how long it took.
struct Answer {
    status: u16,
    retry_after: Option<String>,
    body: String,
    took: Duration,
}

async fn send(request: RequestBuilder) -> Answer {
    let start = Instant::now();
    let reply = request
        .send()
        .await
        .expect("an answer, not a dropped connection");
    let status = reply.status().as_u16();
    let retry_after = reply
        .headers()
        .get("retry-after")
        .map(|v| v.to_str().unwrap().to_string());
    let body = reply.text().await.expect("a body");
    Answer {
        status,
        retry_after,
        body,
        took: start.elapsed(),
    }
}

fn post_study(node: &Node, doc: &Value, key: &str) -> RequestBuilder {
    client()
        .post(format!("{}/v1/studies", node.base))
        .header("content-type", "application/json")
        .header("idempotency-key", key)
        .body(doc.to_string())
}

fn get(node: &Node, path: &str) -> RequestBuilder {
    client().get(format!("{}{path}", node.base))
}

/// What one outage measured: how long the server was down (from the stop to accepting
/// connections again), and from its start, when it accepted connections, every node was
/// ready, and a study progressed.
struct Figures {
    down: Duration,
    /// The slowest answer of a node while the server was down.
    slowest: Duration,
    accepting: Duration,
    ready: Duration,
    progress: Duration,
}

/// The nodes and what was submitted to them.
struct Service {
    http: [Node; 2],
    workers: [Node; 2],
    /// Every study accepted, with its document.
    studies: Vec<(String, Value)>,
    next: u64,
}

impl Service {
    fn nodes(&self) -> impl Iterator<Item = &Node> {
        self.http.iter().chain(&self.workers)
    }

    async fn submit_batch(&mut self) -> Vec<String> {
        let mut ids = Vec::new();
        for k in 0..BATCH {
            let doc = study(self.next);
            self.next += 1;
            let id = self.http[k as usize % 2].submit(&doc).await;
            self.studies.push((id.clone(), doc));
            ids.push(id);
        }
        ids
    }

    /// Pieces done of `ids`, read on the first HTTP node; `None` while it cannot tell.
    async fn pieces_done(&self, ids: &[String]) -> Option<u64> {
        let mut done = 0;
        for id in ids {
            let answer = send(get(&self.http[0], &format!("/v1/studies/{id}"))).await;
            let study: Value = serde_json::from_str(&answer.body).ok()?;
            done += study["progress"]["pieces_done"].as_u64()?;
        }
        Some(done)
    }

    /// Stop the server with `mode` in the middle of a batch, check what every node answers
    /// meanwhile, start it again, and measure the recovery.
    async fn outage(&mut self, server: &PgCluster, mode: &str) -> Figures {
        let batch = self.submit_batch().await;
        let total = 4 * BATCH;
        let running = loop {
            let done = self
                .pieces_done(&batch)
                .await
                .expect("readable before the outage");
            if done >= 2 {
                break done;
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        };
        assert!(running < total, "the batch ended before the outage");
        let stopped = Instant::now();
        server.stop(mode);
        let (slowest, refused) = self.while_down(&batch[0]).await;
        let back = Instant::now();
        server.start_again();
        let down = stopped.elapsed();
        let accepting = back.elapsed();
        let ready = join_all(self.nodes().map(|node| async move {
            while send(get(node, "/readyz")).await.status != 200 {
                assert!(back.elapsed() < STUDY_DEADLINE, "{} never ready", node.base);
                tokio::time::sleep(Duration::from_millis(20)).await;
            }
            back.elapsed()
        }))
        .await;
        let ready = ready.into_iter().max().expect("nodes");
        while self
            .pieces_done(&batch)
            .await
            .is_none_or(|done| done <= running)
        {
            assert!(
                back.elapsed() < STUDY_DEADLINE,
                "no progress after the outage"
            );
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        let progress = back.elapsed();
        self.resubmit(refused).await;
        Figures {
            down,
            slowest,
            accepting,
            ready,
            progress,
        }
    }

    /// Every node while the server is down: alive, not ready, and the HTTP nodes answer a
    /// read and a submission with 503 and `Retry-After`, each within [`ANSWER_WITHIN`]. All
    /// at once, as clients would. The slowest answer, and the submissions refused, to be sent
    /// again.
    async fn while_down(&self, id: &str) -> (Duration, Vec<(usize, Value, String)>) {
        let probes = self.nodes().map(|node| async move {
            let (health, ready) =
                futures::join!(send(get(node, "/healthz")), send(get(node, "/readyz")));
            assert_eq!(health.status, 200, "{}/healthz: {}", node.base, health.body);
            assert_unavailable(&ready, &format!("{}/readyz", node.base));
            health.took.max(ready.took)
        });
        let requests = self.http.iter().enumerate().map(|(n, node)| async move {
            let doc = study(10_000 + n as u64);
            let key = format!("outage-{}", uuid::Uuid::now_v7().simple());
            let (read, post) = futures::join!(
                send(get(node, &format!("/v1/studies/{id}"))),
                send(post_study(node, &doc, &key))
            );
            assert_unavailable(&read, &format!("GET {}/v1/studies/{id}", node.base));
            assert_unavailable(&post, &format!("POST {}/v1/studies", node.base));
            (read.took.max(post.took), (n, doc, key))
        });
        let (probed, requested) = futures::join!(join_all(probes), join_all(requests));
        let (took, refused): (Vec<_>, Vec<_>) = requested.into_iter().unzip();
        let slowest = probed.into_iter().chain(took).max().expect("answers");
        (slowest, refused)
    }

    /// Send the refused submissions again, each with its key, to the node that refused it.
    async fn resubmit(&mut self, refused: Vec<(usize, Value, String)>) {
        for (n, doc, key) in refused {
            let answer = send(post_study(&self.http[n], &doc, &key)).await;
            assert_eq!(answer.status, 202, "resubmitted: {}", answer.body);
            let created: Value = serde_json::from_str(&answer.body).unwrap();
            let id = created["id"].as_str().unwrap().to_string();
            self.studies.push((id, doc));
        }
    }
}

/// A 503 problem of an unreachable database with `Retry-After`, in time.
fn assert_unavailable(answer: &Answer, what: &str) {
    assert!(
        answer.took < ANSWER_WITHIN,
        "{what}: {:?} while the database was down",
        answer.took
    );
    assert_eq!(answer.status, 503, "{what}: {}", answer.body);
    let seconds: u64 = answer
        .retry_after
        .as_deref()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{what}: no Retry-After"));
    assert!((1..=10).contains(&seconds), "{what}: Retry-After {seconds}");
    let problem: Value = serde_json::from_str(&answer.body)
        .unwrap_or_else(|e| panic!("{what}: not a problem document ({e}): {:?}", answer.body));
    assert_eq!(
        problem["type"], "urn:metrodyn:problem:database-unavailable",
        "{what}: {problem}"
    );
}

#[tokio::test]
async fn studies_survive_a_clean_and_an_immediate_restart_of_postgresql() {
    let Some(server) = private_server("the database outage test") else {
        return;
    };
    let database = TestDatabase::of_private_server(&server.server());
    let mut service = Service {
        http: [Node::serve(&database, 0), Node::serve(&database, 0)],
        workers: [Node::worker(&database, 1), Node::worker(&database, 1)],
        studies: Vec::new(),
        next: 0,
    };
    for node in service.nodes() {
        node.wait_until("/readyz", "ready", |r| r["status"] == "ready")
            .await;
    }
    let mut figures = Vec::new();
    for mode in ["fast", "immediate"] {
        figures.push((mode, service.outage(&server, mode).await));
    }
    let results = all_succeeded(&service, &database).await;
    // The same documents again, with the server up throughout: the very same bytes.
    let again: Vec<(String, Value)> = {
        let mut again = Vec::new();
        for (k, (_, doc)) in service.studies.iter().enumerate() {
            again.push((service.http[k % 2].submit(doc).await, doc.clone()));
        }
        again
    };
    let baseline = all_succeeded(
        &Service {
            studies: again,
            ..service
        },
        &database,
    )
    .await;
    assert_eq!(results.len(), baseline.len());
    for (k, (ours, theirs)) in results.iter().zip(&baseline).enumerate() {
        assert!(
            ours == theirs,
            "study {k}: results differ from a run without outage"
        );
    }
    report(&figures, results.len());
}

/// Every study of `service` succeeded, with every piece done at its first attempt, and no
/// result was refused; the bodies of their results routes, in order.
async fn all_succeeded(service: &Service, database: &TestDatabase) -> Vec<String> {
    let mut results = Vec::new();
    for (k, (id, _)) in service.studies.iter().enumerate() {
        let node = &service.http[(k + 1) % 2];
        let done = node.wait_final(id).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        let rows = piece_rows(database, id).await;
        assert_eq!(rows.len(), 4, "{id}: one row per piece");
        for (index, attempt, status) in &rows {
            assert_eq!(
                (*attempt, status.as_str()),
                (1, "done"),
                "{id} piece {index}: run once, not lost nor counted against its attempts"
            );
        }
        results.push(node.get_text(&format!("/v1/studies/{id}/results")).await);
    }
    let metrics = service.http[0].get_text("/metrics").await;
    for reason in ["lease_lost", "cancelled"] {
        let line = format!("metrodyn_refused_writes_total{{reason=\"{reason}\"}} 0");
        assert!(metrics.contains(&line), "{line} in\n{metrics}");
    }
    results
}

/// The figures, on the test's standard error uncaptured (as `SKIPPED` lines are), so that a
/// plain `cargo test` run shows them.
fn report(figures: &[(&str, Figures)], studies: usize) {
    let mut text = String::new();
    for (mode, f) in figures {
        text.push_str(&format!(
            "OUTAGE pg_ctl stop -m {mode}: database down {:.1} s (slowest answer meanwhile \
             {:.2} s); from its start: accepting connections in {:.2} s, every node ready in \
             {:.2} s, first study progress in {:.2} s\n",
            f.down.as_secs_f64(),
            f.slowest.as_secs_f64(),
            f.accepting.as_secs_f64(),
            f.ready.as_secs_f64(),
            f.progress.as_secs_f64()
        ));
    }
    text.push_str(&format!(
        "OUTAGE {studies} studies submitted before or during the outages: all succeeded, \
         studies lost: 0\n"
    ));
    let _ = std::io::stderr().write_all(text.as_bytes());
}

/// Every operation that reads or writes the database documents its 503 (the shared
/// `DatabaseUnavailable` answer, or its own); `/healthz` touches no database and has none.
#[test]
fn every_route_on_the_database_documents_its_503() {
    let doc = serde_json::to_value(metrodyn::api::openapi()).expect("the document");
    let answer = &doc["components"]["responses"]["DatabaseUnavailable"];
    assert!(answer["headers"]["Retry-After"].is_object(), "{answer}");
    for (path, item) in doc["paths"].as_object().expect("paths") {
        for (method, op) in item.as_object().expect("a path item") {
            let Some(responses) = op.get("responses") else {
                continue;
            };
            assert_eq!(
                responses.get("503").is_some(),
                path != "/healthz",
                "{method} {path}"
            );
        }
    }
}
