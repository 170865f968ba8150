//! Webhooks (docs/webhooks.md) to receivers in the test, on 127.0.0.1 alone: retries with one
//! `webhook-id`, a 410 never retried, redelivery, the deliveries route, the events of each
//! end, a delivery that survives SIGKILL, the destinations refused at submission, and the
//! signature verified by the `standardwebhooks` package from PyPI (not by this crate).

use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::http::{HeaderMap, StatusCode};
use serde_json::{Value, json};

use crate::nodes::Node;
use crate::support::{
    AppOptions, STUDY_DEADLINE, TestApp, TestDatabase, gated_app, small_study, spawn_app,
};

/// One request a receiver got.
#[derive(Clone, Debug)]
pub struct Received {
    pub headers: HeaderMap,
    pub body: String,
}

/// A receiver on 127.0.0.1 that answers with the statuses it is given, in turn (the last one
/// over and over), and keeps what it got.
pub struct Receiver {
    pub addr: SocketAddr,
    got: Arc<Mutex<Vec<Received>>>,
    task: tokio::task::JoinHandle<()>,
}

impl Receiver {
    pub async fn start(answers: &[u16]) -> Receiver {
        Receiver::on(
            tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap(),
            answers,
        )
    }

    fn on(listener: tokio::net::TcpListener, answers: &[u16]) -> Receiver {
        let addr = listener.local_addr().unwrap();
        let got = Arc::new(Mutex::new(Vec::new()));
        let answers = Arc::new(Mutex::new(
            answers.iter().copied().collect::<VecDeque<u16>>(),
        ));
        let (kept, script) = (Arc::clone(&got), answers);
        let app = axum::Router::new().fallback(move |headers: HeaderMap, body: String| {
            let (kept, script) = (Arc::clone(&kept), Arc::clone(&script));
            async move {
                kept.lock().unwrap().push(Received { headers, body });
                let mut script = script.lock().unwrap();
                let code = if script.len() > 1 {
                    script.pop_front()
                } else {
                    script.front().copied()
                };
                StatusCode::from_u16(code.unwrap_or(200)).unwrap()
            }
        });
        let task = tokio::spawn(async move {
            let _ = axum::serve(listener, app).await;
        });
        Receiver { addr, got, task }
    }

    pub fn url(&self) -> String {
        format!("http://{}/hook", self.addr)
    }

    pub fn received(&self) -> Vec<Received> {
        self.got.lock().unwrap().clone()
    }

    /// Wait until `n` requests arrived; panics after the deadline.
    pub async fn wait_for(&self, n: usize) -> Vec<Received> {
        let start = Instant::now();
        loop {
            let got = self.received();
            if got.len() >= n {
                return got;
            }
            assert!(
                start.elapsed() < STUDY_DEADLINE,
                "{} of {n} requests: {got:?}",
                got.len()
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }
}

impl Drop for Receiver {
    fn drop(&mut self) {
        self.task.abort();
    }
}

fn with_notify(notify: Value) -> Value {
    let mut study = small_study();
    study["notify"] = notify;
    study
}

pub fn header<'a>(r: &'a Received, name: &str) -> &'a str {
    r.headers
        .get(name)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
}

/// Submit with a webhook; the study's id and the secret the answer showed once.
async fn submit(app: &TestApp, notify: Value) -> (String, String) {
    let reply = app.submit(&with_notify(notify)).await;
    assert_eq!(reply.status, 202, "{}", reply.text);
    let study = reply.json();
    let secret = study["notify"]["secret"]
        .as_str()
        .expect("a secret")
        .to_string();
    assert!(secret.starts_with("whsec_"), "{secret}");
    (study["id"].as_str().unwrap().to_string(), secret)
}

async fn deliveries(app: &TestApp, id: &str) -> Value {
    let reply = app.get(&format!("/v1/studies/{id}/deliveries")).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    reply.json()
}

/// Wait until the study's deliveries satisfy `done`.
async fn wait_deliveries(app: &TestApp, id: &str, done: impl Fn(&Value) -> bool) -> Value {
    let start = Instant::now();
    loop {
        let now = deliveries(app, id).await;
        if done(&now) {
            return now;
        }
        assert!(start.elapsed() < STUDY_DEADLINE, "deliveries: {now}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

#[tokio::test]
async fn a_receiver_that_fails_twice_gets_the_event_three_times_with_one_id() {
    let receiver = Receiver::start(&[500, 500, 200]).await;
    let app = spawn_app();
    let (id, _) = submit(&app, json!({"url": receiver.url()})).await;
    app.wait_succeeded(&id).await;
    let got = receiver.wait_for(3).await;
    let ids: Vec<&str> = got.iter().map(|r| header(r, "webhook-id")).collect();
    assert!(ids[0].starts_with("msg_"), "{ids:?}");
    assert_eq!(ids, [ids[0]; 3], "one webhook-id on every attempt");
    for r in &got {
        assert!(header(r, "webhook-signature").starts_with("v1,"), "{r:?}");
        header(r, "webhook-timestamp")
            .parse::<i64>()
            .expect("unix seconds");
        let body: Value = serde_json::from_str(&r.body).unwrap();
        assert_eq!(body["type"], "study.succeeded");
        assert_eq!(body["data"]["id"], id.as_str());
        assert_eq!(
            body["data"]["links"]["results"],
            format!("/v1/studies/{id}/results")
        );
        assert_eq!(r.body, got[0].body, "the same body on every attempt");
    }
    let page = wait_deliveries(&app, &id, |d| d["items"][0]["status"] == "delivered").await;
    let delivery = &page["items"][0];
    assert_eq!(page["items"].as_array().unwrap().len(), 1, "{page}");
    assert_eq!(
        (delivery["id"].as_str(), delivery["attempts"].as_u64()),
        (Some(ids[0]), Some(3))
    );
    let log = delivery["log"].as_array().unwrap();
    let outcomes: Vec<(&str, u64)> = log
        .iter()
        .map(|a| {
            (
                a["outcome"].as_str().unwrap(),
                a["response_code"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        outcomes,
        [("retry", 500), ("retry", 500), ("delivered", 200)]
    );
    assert!(
        log[0]["next_attempt_at"].is_string() && log[2]["next_attempt_at"].is_null(),
        "{log:?}"
    );
    assert!(log.iter().all(|a| a["latency_ms"].is_u64()), "{log:?}");
    // The secret was shown once: no later read carries it.
    let study = app.get(&format!("/v1/studies/{id}")).await;
    assert!(!study.text.contains("whsec_"), "{}", study.text);
    assert!(receiver.received().len() == 3, "nothing after the 200");
}

#[tokio::test]
async fn a_410_is_gone_and_never_retried_and_a_redelivery_sends_it_again() {
    let receiver = Receiver::start(&[410, 200]).await;
    let app = spawn_app();
    let (id, _) = submit(
        &app,
        json!({"url": receiver.url(), "events": ["study.succeeded"]}),
    )
    .await;
    app.wait_succeeded(&id).await;
    let page = wait_deliveries(&app, &id, |d| d["items"][0]["status"] == "gone").await;
    // Far longer than the test's retry base: a retry would have come.
    tokio::time::sleep(Duration::from_millis(600)).await;
    assert_eq!(receiver.received().len(), 1);
    let delivery = page["items"][0]["id"].as_str().unwrap().to_string();
    assert_eq!(page["items"][0]["log"][0]["response_code"], 410);
    let again = format!("/v1/studies/{id}/deliveries/{delivery}/redeliver");
    assert_eq!(app.post_raw(&again, "").await.status, 202);
    let got = receiver.wait_for(2).await;
    assert_eq!(
        header(&got[1], "webhook-id"),
        delivery,
        "a redelivery keeps the id"
    );
    let page = wait_deliveries(&app, &id, |d| d["items"][0]["status"] == "delivered").await;
    assert_eq!(page["items"][0]["attempts"], 2);
    let unknown = format!("/v1/studies/{id}/deliveries/msg_nope/redeliver");
    app.post_raw(&unknown, "")
        .await
        .assert_problem(404, Some("delivery_id"));
}

#[tokio::test]
async fn progress_and_cancel_events_are_sent_as_asked() {
    let receiver = Receiver::start(&[200]).await;
    let app = spawn_app();
    let notify = json!({"url": receiver.url(), "events": ["study.progress"]});
    let (id, _) = submit(&app, notify).await;
    app.wait_succeeded(&id).await;
    // Four pieces: the first three are progress, the last the end, which was not asked for.
    let got = receiver.wait_for(3).await;
    let mut done: Vec<u64> = got
        .iter()
        .map(|r| {
            let body: Value = serde_json::from_str(&r.body).unwrap();
            assert_eq!(
                (body["type"].as_str(), body["data"]["status"].as_str()),
                (Some("study.progress"), Some("running"))
            );
            body["data"]["progress"]["pieces_done"].as_u64().unwrap()
        })
        .collect();
    done.sort_unstable();
    assert_eq!(done, [1, 2, 3]);
    drop(app);

    let (gate, app) = gated_app(AppOptions::default());
    let (id, _) = submit(&app, json!({"url": receiver.url()})).await;
    assert_eq!(
        app.post_raw(&format!("/v1/studies/{id}/cancel"), "")
            .await
            .status,
        202
    );
    gate.open();
    let got = receiver.wait_for(4).await;
    let body: Value = serde_json::from_str(&got[3].body).unwrap();
    assert_eq!(
        (body["type"].as_str(), body["data"]["id"].as_str()),
        (Some("study.cancelled"), Some(id.as_str()))
    );
}

#[tokio::test]
async fn a_retried_submission_replays_its_secret_and_a_changed_notify_is_a_conflict() {
    let app = spawn_app();
    let receiver = Receiver::start(&[200]).await;
    let url = receiver.url();
    let events = json!(["study.succeeded", "study.failed"]);
    let first = app
        .submit_with_key(
            &with_notify(json!({"url": url, "events": events})),
            "hook-1",
        )
        .await;
    assert_eq!(first.status, 202, "{}", first.text);
    let first = first.json();
    // The answer was lost: the retry gets the same study, and the secret it needs to check
    // the signatures, again. The events' order asks nothing.
    let again = json!({"url": url, "events": ["study.failed", "study.succeeded"]});
    let replay = app.submit_with_key(&with_notify(again), "hook-1").await;
    assert_eq!(replay.status, 202, "{}", replay.text);
    let replay = replay.json();
    assert_eq!(replay["id"], first["id"]);
    assert_eq!(replay["notify"]["secret"], first["notify"]["secret"]);
    assert_eq!(replay["notify"]["url"], json!(url));
    // Another destination, other events, or none at all is another request under the key.
    for notify in [
        Some(json!({"url": format!("{url}/other"), "events": events})),
        Some(json!({"url": url, "events": ["study.succeeded"]})),
        None,
    ] {
        let study = match notify {
            Some(n) => with_notify(n),
            None => small_study(),
        };
        let reply = app.submit_with_key(&study, "hook-1").await;
        assert_eq!(reply.status, 409, "{}", reply.text);
    }
}

#[tokio::test]
async fn destinations_outside_the_allow_list_are_refused_at_submission() {
    let app = spawn_app();
    let receiver = Receiver::start(&[200]).await;
    let port = receiver.addr.port();
    // The test server allows 127.0.0.1 alone.
    for url in [
        format!("http://127.0.0.2:{port}/"),
        "http://[::1]/".into(),
        "https://10.0.0.1/".into(),
        "https://192.168.1.1/".into(),
        "https://169.254.169.254/latest/meta-data/".into(),
        "https://[fe80::1]/".into(),
        "https://[fd00:ec2::254]/".into(),
        "https://100.64.0.1/".into(),
        "https://0.0.0.0/".into(),
        "ftp://127.0.0.1/".into(),
        "not a url".into(),
        "https://user:pass@127.0.0.1/".into(),
        format!("https://{}/", "a".repeat(2100)),
    ] {
        let reply = app.submit(&with_notify(json!({"url": url}))).await;
        reply.assert_problem(422, Some("notify.url"));
    }
    for (notify, field) in [
        (json!("https://example.com/"), "notify"),
        (json!({}), "notify.url"),
        (
            json!({"url": receiver.url(), "secret": "mine"}),
            "notify.secret",
        ),
        (
            json!({"url": receiver.url(), "events": ["study.failed", "study.ended"]}),
            "notify.events[1]",
        ),
        (
            json!({"url": receiver.url(), "events": []}),
            "notify.events",
        ),
    ] {
        app.submit(&with_notify(notify))
            .await
            .assert_problem(422, Some(field));
    }
    assert!(
        app.all_ids().await.is_empty(),
        "no refused study was stored"
    );
    assert!(receiver.received().is_empty(), "nothing was sent");
}

#[tokio::test]
async fn a_delivery_due_when_the_server_is_killed_is_sent_after_its_restart() {
    let database = TestDatabase::new();
    // A port with nobody on it yet: every attempt before the restart is refused.
    let parked = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = parked.local_addr().unwrap();
    drop(parked);
    let flags = [
        "--webhook-allow",
        "127.0.0.1",
        "--webhook-retry-base-ms",
        "200",
    ];
    let served = Node::serve_with(&database, 2, &flags);
    let url = format!("http://{addr}/hook");
    let reply: Value = served
        .submit_returning(&with_notify(json!({"url": url})))
        .await;
    let id = reply["id"].as_str().unwrap().to_string();
    served.wait_final(&id).await;
    let path = format!("/v1/studies/{id}/deliveries");
    served
        .wait_until(&path, "attempted", |d| {
            d["items"][0]["log"][0]["outcome"] == "retry"
        })
        .await;
    served.kill();
    let receiver = Receiver::on(tokio::net::TcpListener::bind(addr).await.unwrap(), &[200]);
    let restarted = Node::serve_with(&database, 1, &flags);
    let got = receiver.wait_for(1).await;
    let body: Value = serde_json::from_str(&got[0].body).unwrap();
    assert_eq!(
        (body["type"].as_str(), body["data"]["id"].as_str()),
        (Some("study.succeeded"), Some(id.as_str()))
    );
    let page = restarted
        .wait_until(&path, "delivered", |d| {
            d["items"][0]["status"] == "delivered"
        })
        .await;
    assert!(page["items"][0]["attempts"].as_u64() >= Some(2), "{page}");
}

pub const VERIFY: &str = r#"
import json, sys
from standardwebhooks.webhooks import Webhook, WebhookVerificationError
case = json.load(sys.stdin)
hook = Webhook(case["secret"])
payload = hook.verify(case["body"], case["headers"])
assert payload["type"] == "study.succeeded", payload
try:
    hook.verify(case["body"].replace("succeeded", "failed"), case["headers"])
    sys.exit("a changed body verified")
except WebhookVerificationError:
    pass
print("verified")
"#;

#[tokio::test]
async fn the_signature_verifies_with_the_standardwebhooks_package() {
    // The virtual environment, before any server runs: the first use makes it (seconds).
    crate::provision::python();
    let receiver = Receiver::start(&[200]).await;
    let app = spawn_app();
    let (id, secret) = submit(&app, json!({"url": receiver.url()})).await;
    app.wait_succeeded(&id).await;
    let got = receiver.wait_for(1).await;
    assert_verifies(&got[0], &secret);
}

/// The delivery verifies with `secret` by the `standardwebhooks` package (VERIFY), which the
/// tests' virtual environment holds (tests/readme/provision.rs).
pub fn assert_verifies(got: &Received, secret: &str) {
    let headers: serde_json::Map<String, Value> =
        ["webhook-id", "webhook-timestamp", "webhook-signature"]
            .iter()
            .map(|h| (h.to_string(), Value::from(header(got, h))))
            .collect();
    let case = json!({"secret": secret, "body": got.body, "headers": headers});
    let out = run_python(VERIFY, &case.to_string());
    assert_eq!(out.trim(), "verified");
}

pub fn run_python(script: &str, input: &str) -> String {
    use std::io::Write;
    let mut child = std::process::Command::new(crate::provision::python())
        .args(["-c", script])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("python3");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "python: {stderr}");
    String::from_utf8(out.stdout).unwrap()
}
