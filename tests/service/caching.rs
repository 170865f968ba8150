//! Conditional reads (RFC 9110 §13.1.2): an ended study's results, power curve, plots and
//! report page carry a strong `ETag` and `Cache-Control: private, no-cache`, and a matching
//! `If-None-Match` gets 304 with no body; a running study's say `no-store` and carry no tag.

use reqwest::StatusCode;
use reqwest::header::{CACHE_CONTROL, ETAG, IF_NONE_MATCH};

use crate::support::{AppOptions, Reply, TestApp, gated_app, reply, small_study, spawn_app};

async fn get_if_none_match(app: &TestApp, path: &str, tag: &str) -> Reply {
    let request = app.client.get(app.url(path)).header(IF_NONE_MATCH, tag);
    reply(request.send().await.expect("GET")).await
}

fn header<'a>(reply: &'a Reply, name: &reqwest::header::HeaderName) -> Option<&'a str> {
    reply.headers.get(name).map(|v| v.to_str().unwrap())
}

#[tokio::test]
async fn an_ended_studys_figures_revalidate_for_an_empty_304() {
    let app = spawn_app();
    let id = app.submit_ok(&small_study()).await;
    app.wait_succeeded(&id).await;
    let mut tags = Vec::new();
    for what in [
        "results",
        "results?format=csv",
        "power",
        "power?format=csv",
        "report",
        "plots/smoothness.svg",
    ] {
        let path = format!("/v1/studies/{id}/{what}");
        let first = app.get(&path).await;
        assert_eq!(first.status, StatusCode::OK, "{what}: {}", first.text);
        let tag = header(&first, &ETAG).unwrap_or_else(|| panic!("{what}: no ETag"));
        assert!(
            tag.starts_with('"') && tag.ends_with('"'),
            "{what}: {tag} is not strong"
        );
        assert_eq!(
            header(&first, &CACHE_CONTROL),
            Some("private, no-cache"),
            "{what}"
        );
        let again = app.get(&path).await;
        assert_eq!(
            (header(&again, &ETAG), &again.text),
            (Some(tag), &first.text)
        );
        for asked in [
            tag.to_string(),
            format!("W/{tag}"),
            format!("\"x\", {tag}"),
            "*".into(),
        ] {
            let not_modified = get_if_none_match(&app, &path, &asked).await;
            assert_eq!(
                not_modified.status,
                StatusCode::NOT_MODIFIED,
                "{what} {asked}"
            );
            assert_eq!(not_modified.text, "", "{what}: a 304 has no body");
            assert_eq!(header(&not_modified, &ETAG), Some(tag), "{what}");
        }
        let stale = get_if_none_match(&app, &path, "\"0123\"").await;
        assert_eq!(
            (stale.status, &stale.text),
            (StatusCode::OK, &first.text),
            "{what}"
        );
        tags.push(tag.to_string());
    }
    let distinct: std::collections::BTreeSet<&String> = tags.iter().collect();
    assert_eq!(
        distinct.len(),
        tags.len(),
        "every figure has its own tag: {tags:?}"
    );
}

#[tokio::test]
async fn a_running_studys_figures_are_not_kept_by_caches() {
    let (gate, app) = gated_app(AppOptions::default());
    let id = app.submit_ok(&small_study()).await;
    for what in ["results", "power", "report"] {
        let path = format!("/v1/studies/{id}/{what}");
        let running = get_if_none_match(&app, &path, "*").await;
        assert_eq!(running.status, StatusCode::OK, "{what}: {}", running.text);
        assert_eq!(header(&running, &ETAG), None, "{what}");
        assert_eq!(header(&running, &CACHE_CONTROL), Some("no-store"), "{what}");
    }
    gate.open();
    app.wait_succeeded(&id).await;
    let ended = app.get(&format!("/v1/studies/{id}/results")).await;
    assert!(
        header(&ended, &ETAG).is_some(),
        "the ended study's results have a tag"
    );
}
