//! The audit log: every submit, cancel and key change, with the key, the time and the
//! client address, paged newest first.

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::support::{AppOptions, gated_app, small_study};

#[tokio::test]
async fn submits_cancels_and_key_changes_are_audited_with_key_time_and_client() {
    let (gate, app) = gated_app(AppOptions::default());
    let admin = app.create_key("ops", "admin", &[]);
    let a = app.create_key("team-a", "submit,read", &[]);
    let id = app.submit_ok_as(&a, &small_study()).await;
    let cancelled = app
        .post_as(&a, &format!("/v1/studies/{id}/cancel"), &json!({}))
        .await;
    assert_eq!(cancelled.status, StatusCode::ACCEPTED, "{}", cancelled.text);
    let body = json!({"name": "team-b", "scopes": ["read"]});
    assert_eq!(
        app.post_as(&admin, "/v1/keys", &body).await.status,
        StatusCode::CREATED
    );
    let revoked = app
        .post_as(&admin, "/v1/keys/team-b/revoke", &json!({}))
        .await;
    assert_eq!(revoked.status, StatusCode::OK);
    app.keys(&["revoke", "--name", "team-a"]);
    gate.open();

    let page = app.get_as(&admin, "/v1/audit").await;
    assert_eq!(page.status, StatusCode::OK, "{}", page.text);
    let items = page.json()["items"].as_array().unwrap().clone();
    let summary: Vec<(String, String, String)> = items
        .iter()
        .map(|e| {
            let text = |k: &str| e[k].as_str().unwrap_or("-").to_string();
            (text("action"), text("key_name"), text("target"))
        })
        .collect();
    let expected = [
        ("key.revoke", "-", "team-a"),
        ("key.revoke", "ops", "team-b"),
        ("key.create", "ops", "team-b"),
        ("study.cancel", "team-a", id.as_str()),
        ("study.submit", "team-a", id.as_str()),
        ("key.create", "-", "team-a"),
        ("key.create", "-", "ops"),
    ];
    let expected: Vec<(String, String, String)> = expected
        .iter()
        .map(|(a, k, t)| (a.to_string(), k.to_string(), t.to_string()))
        .collect();
    assert_eq!(summary, expected, "{items:#?}");
    let http = &items[4];
    assert!(
        http["client"].as_str().unwrap().starts_with("127.0.0.1:"),
        "{http}"
    );
    assert_eq!(http["tenant"], "team-a");
    assert!(http["at"].as_str().unwrap().ends_with('Z'), "{http}");
    assert_eq!(items[0]["client"], "cli");
    assert!(
        !page.text.contains(&a[21..]),
        "a token reached the audit log"
    );

    // Pages of two, newest first, cover the log exactly once.
    let mut seen: Vec<Value> = Vec::new();
    let mut path = "/v1/audit?limit=2".to_string();
    loop {
        let page = app.get_as(&admin, &path).await.json();
        seen.extend(
            page["items"]
                .as_array()
                .unwrap()
                .iter()
                .map(|e| e["seq"].clone()),
        );
        match page["next_cursor"].as_str() {
            Some(cursor) => path = format!("/v1/audit?limit=2&cursor={cursor}"),
            None => break,
        }
    }
    let all: Vec<Value> = items.iter().map(|e| e["seq"].clone()).collect();
    assert_eq!(seen, all);
    for bad in ["limit=0", "limit=101", "cursor=abc", "cursor=-1", "page=2"] {
        app.get_as(&admin, &format!("/v1/audit?{bad}"))
            .await
            .assert_problem(400, None);
    }
}
