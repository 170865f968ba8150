//! Tenants: isolation of studies between teams, idempotency keys per tenant, quotas (queued
//! pieces, submission rate), and fairness of the workers across tenants.

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::support::{AppOptions, TestApp, gated_app, small_study, spawn_app, spawn_app_with};
use metrodyn::store::TenantQuota;

fn study(seed: u64, speeds: &[u32]) -> Value {
    json!({"speeds_kmh": speeds, "samples": 4096, "warmup_s": 1, "seed": seed})
}

async fn wait_final_as(app: &TestApp, token: &str, id: &str) -> Value {
    let start = std::time::Instant::now();
    loop {
        let study = app.get_as(token, &format!("/v1/studies/{id}")).await.json();
        if matches!(
            study["status"].as_str(),
            Some("succeeded" | "failed" | "cancelled")
        ) {
            return study;
        }
        assert!(start.elapsed() < crate::support::STUDY_DEADLINE, "{study}");
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
}

#[tokio::test]
async fn another_tenant_never_sees_a_study_and_an_admin_sees_all() {
    let app = spawn_app();
    let a = app.create_key("team-a", "submit,read", &[]);
    let b = app.create_key("team-b", "submit,read", &[]);
    let a2 = app.create_key("team-a-ci", "read", &["--tenant", "team-a"]);
    let admin = app.create_key("ops", "admin", &[]);
    let id = app.submit_ok_as(&a, &small_study()).await;
    let mine = app.submit_ok_as(&b, &study(5, &[60])).await;
    wait_final_as(&app, &a, &id).await;

    let routes = [
        format!("/v1/studies/{id}"),
        format!("/v1/studies/{id}/events"),
        format!("/v1/studies/{id}/results"),
        format!("/v1/studies/{id}/results?format=csv"),
        format!("/v1/studies/{id}/power"),
        format!("/v1/studies/{id}/report"),
        format!("/v1/studies/{id}/plots/smoothness.svg"),
    ];
    for path in &routes {
        let hidden = app.get_as(&b, path).await;
        let problem = hidden.assert_problem(404, Some("id"));
        assert!(!hidden.text.contains("succeeded"), "{path}: {problem}");
        for token in [&a, &a2, &admin] {
            assert_eq!(
                app.get_as(token, path).await.status,
                StatusCode::OK,
                "{path}"
            );
        }
    }
    let cancel = format!("/v1/studies/{id}/cancel");
    app.post_as(&b, &cancel, &json!({}))
        .await
        .assert_problem(404, Some("id"));

    assert_eq!(app.all_ids_as(&b).await, std::slice::from_ref(&mine));
    assert_eq!(app.all_ids_as(&a).await, std::slice::from_ref(&id));
    assert_eq!(app.all_ids_as(&a2).await, std::slice::from_ref(&id));
    let mut all = app.all_ids_as(&admin).await;
    all.sort();
    let mut both = vec![id, mine];
    both.sort();
    assert_eq!(all, both);
}

/// Submit as `token` with the idempotency key `nightly-1`.
async fn submit(app: &TestApp, token: &str, body: Value) -> crate::support::Reply {
    let request = app
        .client
        .post(app.url("/v1/studies"))
        .header("content-type", "application/json")
        .header("idempotency-key", "nightly-1")
        .body(body.to_string());
    app.send_as(token, request).await
}

#[tokio::test]
async fn idempotency_keys_are_per_tenant() {
    let app = spawn_app();
    let a = app.create_key("team-a", "submit,read", &[]);
    let b = app.create_key("team-b", "submit,read", &[]);
    let first_a = submit(&app, &a, study(1, &[60])).await;
    let first_b = submit(&app, &b, study(2, &[60])).await;
    assert_eq!(first_a.status, StatusCode::ACCEPTED, "{}", first_a.text);
    assert_eq!(first_b.status, StatusCode::ACCEPTED, "{}", first_b.text);
    assert_ne!(first_a.json()["id"], first_b.json()["id"]);
    let again_b = submit(&app, &b, study(2, &[60])).await;
    assert_eq!(again_b.json()["id"], first_b.json()["id"]);
    assert_eq!(again_b.headers["idempotent-replayed"], "true");
    submit(&app, &a, study(2, &[60]))
        .await
        .assert_problem(409, Some("Idempotency-Key"));
}

#[tokio::test]
async fn the_submission_rate_of_a_tenant_is_bounded_per_key() {
    let app = spawn_app();
    let slow = app.create_key(
        "slow",
        "submit,read",
        &["--submission-burst", "2", "--submissions-per-minute", "1"],
    );
    let other = app.create_key("other", "submit,read", &[]);
    for seed in 0..2 {
        app.submit_ok_as(&slow, &study(seed, &[60])).await;
    }
    let refused = app.post_as(&slow, "/v1/studies", &study(9, &[60])).await;
    let problem = refused.assert_problem(429, Some("submission_rate"));
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains("1 studies a minute"),
        "{problem}"
    );
    let retry: u64 = refused.headers["retry-after"]
        .to_str()
        .unwrap()
        .parse()
        .unwrap();
    assert!((1..=60).contains(&retry), "Retry-After {retry}");
    // Another tenant has its own bucket; the refused study was not stored.
    app.submit_ok_as(&other, &study(9, &[60])).await;
    assert_eq!(app.all_ids_as(&slow).await.len(), 2);
}

#[tokio::test]
async fn the_queued_pieces_of_a_tenant_are_bounded() {
    let quota = TenantQuota {
        max_queued_pieces: 6,
        per_minute: 600,
        burst: 100,
    };
    let (gate, app) = gated_app(AppOptions {
        tenant_quota: Some(quota),
        ..AppOptions::default()
    });
    let a = app.create_key("team-a", "submit,read", &[]);
    let big = app.create_key("team-big", "submit,read", &["--max-queued-pieces", "40"]);
    app.submit_ok_as(&a, &study(1, &[60, 70])).await; // 4 pieces
    let refused = app.post_as(&a, "/v1/studies", &study(2, &[60, 70])).await;
    let problem = refused.assert_problem(429, Some("queued_pieces"));
    assert!(
        problem["detail"].as_str().unwrap().contains("limit of 6"),
        "{problem}"
    );
    assert!(refused.headers.contains_key("retry-after"));
    app.submit_ok_as(&a, &study(3, &[60])).await; // 2 more: exactly 6
    // A key's own bound replaces the default.
    app.submit_ok_as(&big, &study(4, &[60, 70, 80, 90, 100]))
        .await;
    gate.open();
}

/// One team queues a thousand pieces (ten studies of a hundred); another then submits one
/// small study. With one worker, the second team's pieces alternate with the first
/// team's, so its study ends after a few pieces of the backlog, not after the backlog.
#[tokio::test]
async fn workers_take_turns_across_tenants() {
    let (gate, app) = gated_app(AppOptions::default());
    let big = app.create_key("big", "submit,read", &["--max-queued-pieces", "5000"]);
    let small = app.create_key("small", "submit,read", &[]);
    let speeds: Vec<u32> = (0..50).map(|k| 20 + 2 * k).collect();
    let mut backlog = Vec::new();
    for seed in 100..110 {
        backlog.push(app.submit_ok_as(&big, &study(seed, &speeds)).await);
    }
    let total: u64 = {
        let mut n = 0;
        for id in &backlog {
            n += app.get_as(&big, &format!("/v1/studies/{id}")).await.json()["progress"]
                ["pieces_total"]
                .as_u64()
                .unwrap();
        }
        n
    };
    assert_eq!(total, 1000);
    let id = app.submit_ok_as(&small, &study(7, &[60, 80])).await; // 4 pieces
    gate.open();
    let done = wait_final_as(&app, &small, &id).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    for id in &backlog {
        app.post_as(&big, &format!("/v1/studies/{id}/cancel"), &json!({}))
            .await;
    }
    let log = gate.log.lock().unwrap().clone();
    let last_small = log.iter().rposition(|(seed, _)| *seed == 7).unwrap();
    let backlog_before = log[..last_small]
        .iter()
        .filter(|(seed, _)| *seed != 7)
        .count();
    println!(
        "small tenant's 4 pieces done after {backlog_before} of the big tenant's 1000 \
         (claim order {:?})",
        &log[..=last_small]
    );
    // Turns alternate: at most one backlog piece before each of the small study's, plus
    // the one the worker already held at the gate.
    assert!(
        backlog_before <= 5,
        "{backlog_before} backlog pieces ran first: {log:?}"
    );
}

#[tokio::test]
async fn quotas_do_not_apply_while_the_service_is_open() {
    let app = spawn_app_with(AppOptions {
        tenant_quota: Some(TenantQuota {
            max_queued_pieces: 1,
            per_minute: 1,
            burst: 1,
        }),
        ..AppOptions::default()
    });
    for seed in 0..3 {
        app.submit_ok(&study(seed, &[60])).await;
    }
}
