//! A key's default webhook (docs/webhooks.md): the studies submitted with the key that name
//! no `notify` go to the key's URL, signed with the key's secret; a study's own `notify`
//! wins; a bad key `notify` is refused naming its field, over HTTP and on the command line;
//! listings never show the secret. Receivers on 127.0.0.1 alone.

use axum::http::StatusCode;
use serde_json::{Value, json};

use crate::support::{TestApp, small_study, spawn_app};
use crate::webhooks::{Receiver, assert_verifies};

/// A study submitted with `token`; its id and the `notify` of the 202.
async fn submit_as(app: &TestApp, token: &str, study: &Value) -> (String, Value) {
    let reply = app.post_as(token, "/v1/studies", study).await;
    assert_eq!(reply.status, StatusCode::ACCEPTED, "{}", reply.text);
    let study = reply.json();
    (
        study["id"].as_str().unwrap().into(),
        study["notify"].clone(),
    )
}

/// The `data.id` of a delivery: the study it announces.
fn study_of(body: &str) -> String {
    let body: Value = serde_json::from_str(body).unwrap();
    body["data"]["id"].as_str().unwrap().into()
}

#[tokio::test]
async fn a_keys_default_webhook_takes_its_studies_and_a_studys_own_wins() {
    // The virtual environment, before any server runs: the first use makes it (seconds).
    crate::provision::python();
    let app = spawn_app();
    let admin = app.create_key("admin", "submit,read,admin", &[]);
    let (by_key, by_study) = (Receiver::start(&[200]).await, Receiver::start(&[200]).await);
    let notify = json!({"url": by_key.url(), "events": ["study.succeeded"]});
    let body = json!({"name": "team-a", "scopes": ["submit", "read"], "notify": notify});
    let created = app.post_as(&admin, "/v1/keys", &body).await;
    assert_eq!(created.status, StatusCode::CREATED, "{}", created.text);
    let created = created.json();
    let secret = created["notify"]["secret"].as_str().unwrap().to_string();
    assert!(secret.starts_with("whsec_"), "{created}");
    assert_eq!(created["key"]["notify"], notify, "the key shows no secret");
    let token = created["token"].as_str().unwrap().to_string();

    // No notify of its own: the key's target, its secret not shown again.
    let (id, shown) = submit_as(&app, &token, &small_study()).await;
    assert_eq!(shown, notify);
    let got = by_key.wait_for(1).await;
    assert_eq!(study_of(&got[0].body), id);
    assert_verifies(&got[0], &secret);

    // Its own notify: its own URL and a secret of its own.
    let mut own = small_study();
    own["notify"] = json!({"url": by_study.url()});
    let (own_id, shown) = submit_as(&app, &token, &own).await;
    let own_secret = shown["secret"].as_str().unwrap();
    assert_ne!(own_secret, secret);
    let got = by_study.wait_for(1).await;
    assert_eq!(study_of(&got[0].body), own_id);
    assert_verifies(&got[0], own_secret);
    assert_eq!(by_key.received().len(), 1, "the study's own notify won");

    // A key without a default: no notify.
    let (_, shown) = submit_as(&app, &admin, &small_study()).await;
    assert!(shown.is_null(), "{shown}");

    let listed = app.get_as(&admin, "/v1/keys").await;
    assert!(!listed.text.contains(&secret), "{}", listed.text);
    assert_eq!(listed.json()["items"][1]["notify"], notify);
    let table = app.keys(&["list"]);
    assert!(
        !table.contains(&secret) && table.contains(&by_key.url()),
        "{table}"
    );
}

#[tokio::test]
async fn a_bad_key_notify_is_refused_naming_its_field() {
    let app = spawn_app();
    let admin = app.create_key("admin", "admin", &[]);
    let receiver = Receiver::start(&[200]).await;
    let port = receiver.addr.port();
    for (notify, field) in [
        (
            json!({"url": format!("http://127.0.0.2:{port}/")}),
            "notify.url",
        ),
        (json!({"url": "https://10.0.0.1/"}), "notify.url"),
        (json!({"url": "ftp://127.0.0.1/"}), "notify.url"),
        (json!("https://example.com/"), "notify"),
        (
            json!({"url": receiver.url(), "secret": "mine"}),
            "notify.secret",
        ),
        (
            json!({"url": receiver.url(), "events": ["study.ended"]}),
            "notify.events[0]",
        ),
    ] {
        let body = json!({"name": "team-a", "scopes": ["submit"], "notify": notify});
        app.post_as(&admin, "/v1/keys", &body)
            .await
            .assert_problem(422, Some(field));
    }
    let listed = app.get_as(&admin, "/v1/keys").await.json();
    assert_eq!(listed["items"].as_array().unwrap().len(), 1, "{listed}");
}

#[tokio::test]
async fn the_keys_command_sets_a_default_webhook_and_the_server_checks_it_again() {
    // The virtual environment, before any server runs: the first use makes it (seconds).
    crate::provision::python();
    let app = spawn_app();
    let receiver = Receiver::start(&[200]).await;
    let url = receiver.url();
    let args = ["--notify-url", &url, "--notify-event", "study.succeeded"];
    let out = app.keys(
        &[
            &["create", "--name", "ci", "--scopes", "submit,read"],
            &args[..],
        ]
        .concat(),
    );
    let token = out.lines().last().unwrap();
    let secret = out
        .split_whitespace()
        .find(|w| w.starts_with("whsec_"))
        .expect("the secret is printed");
    assert!(out.contains(&url), "{out}");
    let (id, shown) = submit_as(&app, token, &small_study()).await;
    assert_eq!(shown, json!({"url": url, "events": ["study.succeeded"]}));
    let got = receiver.wait_for(1).await;
    assert_eq!(study_of(&got[0].body), id);
    assert_verifies(&got[0], secret);
    assert!(!app.keys(&["list"]).contains(secret));

    // The command line checks the form and the events; the server the destination.
    for (args, said) in [
        (vec!["--notify-url", "ftp://127.0.0.1/"], "notify.url"),
        (vec!["--notify-url", "not a url"], "notify.url"),
        (
            vec!["--notify-url", &url, "--notify-event", "study.ended"],
            "notify.events[0]",
        ),
        (vec!["--notify-event", "study.failed"], "--notify-url"),
    ] {
        let out = app.keys_output(
            &[
                &["create", "--name", "bad", "--scopes", "submit"],
                &args[..],
            ]
            .concat(),
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && stderr.contains(said),
            "{args:?}: {stderr}"
        );
    }
    let elsewhere = format!("http://127.0.0.2:{}/", receiver.addr.port());
    let out = app.keys(&[
        "create",
        "--name",
        "far",
        "--scopes",
        "submit",
        "--notify-url",
        &elsewhere,
    ]);
    let far = out.lines().last().unwrap();
    app.post_as(far, "/v1/studies", &small_study())
        .await
        .assert_problem(422, Some("notify.url"));
}
