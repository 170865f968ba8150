//! `DELETE /v1/studies/{id}`: every row of the study goes (counted in every table), a live
//! study is cancelled and its worker writes nothing afterwards, another tenant's study is a
//! 404 as for a GET, the scope is a cancel's, a second delete is a 404, and the audit log
//! keeps each deletion.

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::planted::Planted;
use crate::support::{AppOptions, STUDY_DEADLINE, TestApp, gated_app, small_study, spawn_app};
use crate::webhooks::Receiver;

fn held_study(seed: u64, speeds: &[u32]) -> Value {
    json!({"speeds_kmh": speeds, "variants": ["spring"], "samples": 1024, "warmup_s": 0.1,
           "seed": seed})
}

/// Submit `small_study` with a webhook of every event and an idempotency key; wait until it
/// succeeded, every delivery was delivered and its figures are stored: then it has a row in
/// every table a study can reach.
async fn submit_everything(app: &TestApp, receiver: &Receiver, key: &str) -> String {
    let mut study = small_study();
    study["notify"] = json!({"url": receiver.url(),
        "events": ["study.succeeded", "study.progress"]});
    let reply = app.submit_with_key(&study, key).await;
    assert_eq!(reply.status, StatusCode::ACCEPTED, "{}", reply.text);
    let id = reply.json()["id"].as_str().unwrap().to_string();
    app.wait_succeeded(&id).await;
    let start = std::time::Instant::now();
    loop {
        let deliveries = app
            .get(&format!("/v1/studies/{id}/deliveries"))
            .await
            .json();
        let all = deliveries["items"].as_array().expect("items");
        // A progress event for each piece done but the last, whose event is the end.
        let ended = all.iter().any(|d| d["event_type"] == "study.succeeded");
        if ended && all.len() == 4 && all.iter().all(|d| d["status"] == "delivered") {
            break;
        }
        assert!(start.elapsed() < STUDY_DEADLINE, "{deliveries}");
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    let db = Planted::open(app).await;
    db.wait_for_derived(&[&id], "report").await;
    db.close().await;
    id
}

/// After the delete every table holds what it held before the study was submitted, but the
/// audit log, which gained its submit and its delete; the idempotency key is free again, and
/// every route of the study answers 404.
#[tokio::test]
async fn a_deleted_study_leaves_no_row_in_any_table() {
    let receiver = Receiver::start(&[200]).await;
    let app = spawn_app();
    let kept = submit_everything(&app, &receiver, "kept").await;
    let db = Planted::open(&app).await;
    let before = db.row_counts().await;
    let gone = submit_everything(&app, &receiver, "gone").await;
    let with_it = db.row_counts().await;
    let its_tables = [
        "studies",
        "pieces",
        "derived",
        "webhook_targets",
        "webhook_deliveries",
        "webhook_attempts",
    ];
    for table in its_tables {
        assert!(with_it[table] > before[table], "{table}: {with_it:?}");
    }
    let deleted = app.delete(&format!("/v1/studies/{gone}")).await;
    assert_eq!(deleted.status, StatusCode::NO_CONTENT, "{}", deleted.text);
    assert!(deleted.text.is_empty());
    let mut expected = before.clone();
    *expected.get_mut("audit_log").expect("an audit log") += 2;
    assert_eq!(db.row_counts().await, expected);
    db.close().await;

    for route in [
        "",
        "/results",
        "/power",
        "/report",
        "/events",
        "/deliveries",
    ] {
        let path = format!("/v1/studies/{gone}{route}");
        app.get(&path).await.assert_problem(404, Some("id"));
    }
    let again = app.delete(&format!("/v1/studies/{gone}")).await;
    again.assert_problem(404, Some("id"));
    assert_eq!(app.all_ids().await, [kept]);
    let reused = app.submit_with_key(&small_study(), "gone").await;
    assert_eq!(reused.status, StatusCode::ACCEPTED, "{}", reused.text);
    assert_eq!(reused.headers["idempotent-replayed"], "false");
    assert_ne!(reused.json()["id"], gone.as_str());
}

/// The held piece's worker finishes after the delete: its result is refused (counted as
/// cancelled), no row of either study comes back, the queued one never runs, and the worker
/// goes on to the next study.
#[tokio::test]
async fn deleting_a_live_study_cancels_it_and_its_worker_writes_nothing() {
    let (gate, app) = gated_app(AppOptions::default());
    let running = app.submit_ok(&held_study(5, &[50, 60, 70])).await;
    app.wait_for(&running, "claimed", |s| {
        s["progress"]["pieces_running"] == 1
    })
    .await;
    let queued = app.submit_ok(&held_study(6, &[60])).await;
    for id in [&running, &queued] {
        let deleted = app.delete(&format!("/v1/studies/{id}")).await;
        assert_eq!(deleted.status, StatusCode::NO_CONTENT, "{}", deleted.text);
    }
    gate.open();
    let refused = "metrodyn_refused_writes_total{reason=\"cancelled\"} 1";
    let start = std::time::Instant::now();
    while !app.get("/metrics").await.text.contains(refused) {
        assert!(
            start.elapsed() < STUDY_DEADLINE,
            "the result was not refused"
        );
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    let next = app.submit_ok(&held_study(7, &[60])).await;
    app.wait_succeeded(&next).await;
    let seeds: Vec<u64> = gate.log.lock().unwrap().iter().map(|(s, _)| *s).collect();
    assert_eq!(seeds, [5, 7], "only the held piece and the next study ran");

    let db = Planted::open(&app).await;
    for table in ["pieces", "derived", "webhook_targets", "webhook_deliveries"] {
        let rows = format!(
            "SELECT CAST(COUNT(*) AS TEXT) FROM {table} WHERE CAST(study_id AS TEXT) IN (?, ?)"
        );
        let left = db.text(&rows, &[&running, &queued]).await;
        assert_eq!(left, "0", "{table}");
    }
    let studies = "SELECT CAST(COUNT(*) AS TEXT) FROM studies";
    assert_eq!(db.text(studies, &[]).await, "1");
    db.close().await;
}

/// Another tenant gets the GET's 404 word for word; a key without `submit` gets 403; its
/// tenant and an admin delete; each deletion is audited with what the study was.
#[tokio::test]
async fn only_its_tenant_or_an_admin_deletes_a_study_and_each_delete_is_audited() {
    let (gate, app) = gated_app(AppOptions::default());
    let admin = app.create_key("ops", "admin", &[]);
    let a = app.create_key("team-a", "submit,read", &[]);
    let reader = app.create_key("team-a-dash", "read", &["--tenant", "team-a"]);
    let b = app.create_key("team-b", "submit,read", &[]);
    let first = app.submit_ok_as(&a, &held_study(1, &[60])).await;
    let second = app.submit_ok_as(&a, &held_study(2, &[60])).await;
    let path = format!("/v1/studies/{first}");
    let start = std::time::Instant::now();
    while app.get_as(&a, &path).await.json()["progress"]["pieces_running"] != 1 {
        assert!(start.elapsed() < STUDY_DEADLINE, "never claimed");
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }

    let hidden = app.get_as(&b, &path).await.assert_problem(404, Some("id"));
    let refused = app
        .delete_as(&b, &path)
        .await
        .assert_problem(404, Some("id"));
    assert_eq!(refused, hidden);
    app.delete_as(&reader, &path)
        .await
        .assert_problem(403, None);
    app.delete(&path).await.assert_problem(401, None);
    assert_eq!(app.get_as(&a, &path).await.status, StatusCode::OK);

    let deleted = app.delete_as(&a, &path).await;
    assert_eq!(deleted.status, StatusCode::NO_CONTENT, "{}", deleted.text);
    app.delete_as(&a, &path)
        .await
        .assert_problem(404, Some("id"));
    let by_admin = app
        .delete_as(&admin, &format!("/v1/studies/{second}"))
        .await;
    assert_eq!(by_admin.status, StatusCode::NO_CONTENT, "{}", by_admin.text);
    app.delete_as(&a, "/v1/studies/not-a-study")
        .await
        .assert_problem(404, Some("id"));
    gate.open();

    let log = app.get_as(&admin, "/v1/audit").await.json();
    let deletes: Vec<(String, String, String)> = log["items"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["action"] == "study.delete")
        .map(|e| {
            let text = |k: &str| e[k].as_str().unwrap_or("-").to_string();
            (text("key_name"), text("target"), text("detail"))
        })
        .collect();
    let live = |status: &str| format!("{status} (cancelled by the delete), 0 of 1 pieces done");
    assert_eq!(
        deletes,
        [
            ("ops".into(), second.clone(), live("queued")),
            ("team-a".into(), first.clone(), live("running")),
        ]
    );
}
