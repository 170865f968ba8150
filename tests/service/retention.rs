//! `--retain-days`: real `metrodyn serve` and `metrodyn worker` processes purge the studies
//! that ended longer ago than the retention (a fraction of a day here: seconds), audit each,
//! and keep the live ones however old; a retention that is not a positive number of days is
//! refused at the command line.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::nodes::Node;
use crate::support::{STUDY_DEADLINE, TestDatabase, client};

/// 8.64 s.
const RETAIN_DAYS: &str = "0.0001";

/// The retention `RETAIN_DAYS` gives.
fn retained() -> Duration {
    Duration::from_secs_f64(RETAIN_DAYS.parse::<f64>().expect("a number") * 86_400.0)
}

fn tiny(seed: u64) -> Value {
    json!({"speeds_kmh": [60], "variants": ["spring"], "samples": 1024, "warmup_s": 0.1,
           "seed": seed})
}

async fn status_of(node: &Node, id: &str) -> StatusCode {
    let url = format!("{}/v1/studies/{id}", node.base);
    client().get(url).send().await.expect("GET").status()
}

/// Poll until study `id` is gone (404); how long after `since`.
async fn wait_gone(node: &Node, id: &str, since: Instant) -> Duration {
    loop {
        if status_of(node, id).await == StatusCode::NOT_FOUND {
            return since.elapsed();
        }
        assert!(
            since.elapsed() < STUDY_DEADLINE,
            "study {id} was never purged"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

/// `(target, client, key_name, detail)` of the `study.purge` entries of the audit log, read
/// with an admin key made for it (the service is keyed from then on).
async fn purges(node: &Node, database: &TestDatabase) -> Vec<(String, String, Value, String)> {
    let out = Command::new(env!("CARGO_BIN_EXE_metrodyn"))
        .args(["keys", "create", "--name", "ops", "--scopes", "admin"])
        .args(["--database", database.url()])
        .output()
        .expect("metrodyn keys");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let token = String::from_utf8(out.stdout).unwrap();
    let token = token.lines().last().expect("a token").to_string();
    let log: Value = client()
        .get(format!("{}/v1/audit", node.base))
        .bearer_auth(token)
        .send()
        .await
        .expect("GET /v1/audit")
        .json()
        .await
        .expect("JSON");
    let items = log["items"].as_array().expect("items").iter();
    items
        .filter(|e| e["action"] == "study.purge")
        .map(|e| {
            let text = |k: &str| e[k].as_str().unwrap_or_default().to_string();
            (
                text("target"),
                text("client"),
                e["key_name"].clone(),
                text("detail"),
            )
        })
        .collect()
}

#[tokio::test]
async fn serve_purges_a_study_that_ended_past_the_retention_and_keeps_a_queued_one() {
    let database = TestDatabase::new();
    // No workers: the first study stays queued, however old.
    let node = Node::serve_with(&database, 0, &["--retain-days", RETAIN_DAYS]);
    let queued = node.submit(&tiny(1)).await;
    let ended = node.submit(&tiny(2)).await;
    let cancel = format!("{}/v1/studies/{ended}/cancel", node.base);
    let cancelled = client().post(cancel).send().await.expect("cancel");
    assert_eq!(cancelled.status(), StatusCode::ACCEPTED);
    let since = Instant::now();
    // Purges run every second: a study within its retention stays.
    tokio::time::sleep(Duration::from_secs(3)).await;
    let status = status_of(&node, &ended).await;
    // Read well inside the retention, the study is there; on a machine so slow that the read
    // came late, what holds it is the time it went, asserted next.
    if since.elapsed() < retained() - Duration::from_secs(1) {
        assert_eq!(status, StatusCode::OK, "purged within its retention");
    } else {
        eprintln!(
            "the read came {:?} after the cancel: not checked",
            since.elapsed()
        );
    }
    let gone_after = wait_gone(&node, &ended, since).await;
    assert!(
        gone_after > retained() - Duration::from_millis(500),
        "{gone_after:?}"
    );
    let queued_now = node.get(&format!("/v1/studies/{queued}")).await;
    assert_eq!(queued_now["status"], "queued", "{queued_now}");

    let entries = purges(&node, &database).await;
    assert_eq!(entries.len(), 1, "{entries:?}");
    let (target, by, key, detail) = &entries[0];
    assert_eq!(
        (target, by.as_str(), key),
        (&ended, "retention", &Value::Null)
    );
    assert!(
        detail.starts_with("cancelled, ended ") && detail.ends_with("; --retain-days 0.0001"),
        "{detail}"
    );
}

/// The worker role purges too: an HTTP node without the flag, a worker with it.
#[tokio::test]
async fn a_worker_with_the_flag_purges_a_succeeded_study() {
    let database = TestDatabase::new();
    let http = Node::serve(&database, 0);
    let _worker = Node::worker_with(&database, 1, &["--retain-days", RETAIN_DAYS]);
    let id = http.submit(&tiny(3)).await;
    let study = http.wait_final(&id).await;
    assert_eq!(study["status"], "succeeded", "{study}");
    wait_gone(&http, &id, Instant::now()).await;
    let entries = purges(&http, &database).await;
    let detail = entries
        .iter()
        .map(|e| (e.0.as_str(), &e.3[..10]))
        .collect::<Vec<_>>();
    assert_eq!(detail, [(id.as_str(), "succeeded,")]);
}

/// Refused before anything starts; a serve that did start is killed, failing the test.
#[test]
fn a_retention_that_is_not_a_positive_number_of_days_is_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    for bad in ["0", "-3", "a month", "1e9"] {
        let mut serve = Command::new(env!("CARGO_BIN_EXE_metrodyn"))
            .args(["serve", "--bind", "127.0.0.1:0", "--database", "m.db"])
            .arg(format!("--retain-days={bad}"))
            .current_dir(dir.path())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("metrodyn serve");
        let start = Instant::now();
        while serve.try_wait().expect("wait").is_none() {
            if start.elapsed() > Duration::from_secs(30) {
                serve.kill().expect("kill");
                panic!("--retain-days={bad} was accepted: the server started");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let out = serve.wait_with_output().expect("output");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{bad}: {err}");
        assert!(
            err.contains("--retain-days") && err.contains("days"),
            "{bad}: {err}"
        );
    }
}
