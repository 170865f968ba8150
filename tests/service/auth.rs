//! API keys and authentication: the keyed mode, scopes, revocation, `/v1/keys`, and the
//! start-up modes (open on loopback, refused elsewhere without a key).

use std::io::{BufRead, BufReader};
use std::process::{Child, ChildStdout, Command, Stdio};

use reqwest::StatusCode;
use serde_json::{Value, json};

use crate::support::{Reply, TestApp, TestDatabase, client, reply, small_study, spawn_app};

fn challenge(reply: &Reply) -> &str {
    reply
        .headers
        .get("www-authenticate")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
}

/// 401 problem details with a `Bearer` challenge.
fn assert_unauthorized(reply: &Reply) -> Value {
    let problem = reply.assert_problem(401, Some("Authorization"));
    assert!(
        challenge(reply).starts_with("Bearer"),
        "{:?}",
        reply.headers
    );
    problem
}

#[tokio::test]
async fn once_a_key_exists_every_v1_route_needs_one() {
    let app = spawn_app();
    // Open while no key exists (loopback): the README's walk-through.
    assert_eq!(app.get("/v1/studies").await.status, StatusCode::OK);
    let token = app.create_key("ops", "submit,read,admin", &[]);
    assert!(token.len() >= 4 + 16 + 1 + 64, "{token}");

    for path in [
        "/v1/studies",
        "/v1/presets",
        "/v1/limits",
        "/v1/no-such-route",
    ] {
        let missing = app.get(path).await;
        let problem = assert_unauthorized(&missing);
        assert!(
            problem["detail"].as_str().unwrap().contains("Bearer"),
            "{problem}"
        );
        assert_eq!(challenge(&missing), "Bearer realm=\"metrodyn\"");
    }
    let posted = app.submit(&small_study()).await;
    assert_unauthorized(&posted);
    assert!(
        app.all_ids_as(&token).await.is_empty(),
        "the refused submit stored nothing"
    );

    // A token of the right shape that is not a key, and one that is not a token at all.
    let forged = format!("mdk_{}_{}", &token[4..20], "0".repeat(64));
    for bad in [forged.as_str(), "not-a-token"] {
        let refused = app.get_as(bad, "/v1/studies").await;
        assert_unauthorized(&refused);
        assert!(
            challenge(&refused).contains("invalid_token"),
            "{:?}",
            refused.headers
        );
    }
    let basic = app
        .client
        .get(app.url("/v1/studies"))
        .header("authorization", "Basic b3BzOm9wcw==");
    assert_unauthorized(&reply(basic.send().await.unwrap()).await);

    assert_eq!(
        app.get_as(&token, "/v1/studies").await.status,
        StatusCode::OK
    );
    app.submit_ok_as(&token, &small_study()).await;
    // The operational and documentation routes stay open.
    for path in [
        "/healthz",
        "/readyz",
        "/openapi.json",
        "/docs/",
        "/metrics",
        "/",
    ] {
        assert_eq!(app.get(path).await.status, StatusCode::OK, "{path}");
    }
}

#[tokio::test]
async fn a_key_does_only_what_its_scopes_allow() {
    let app = spawn_app();
    let reader = app.create_key("reader", "read", &[]);
    let submitter = app.create_key("submitter", "submit", &[]);
    let admin = app.create_key("admin", "admin", &[]);

    let refused = app.post_as(&reader, "/v1/studies", &small_study()).await;
    let problem = refused.assert_problem(403, Some("Authorization"));
    assert!(
        problem["detail"].as_str().unwrap().contains("submit"),
        "{problem}"
    );
    assert!(
        challenge(&refused).contains("insufficient_scope"),
        "{:?}",
        refused.headers
    );
    let id = app.submit_ok_as(&submitter, &small_study()).await;
    app.get_as(&submitter, &format!("/v1/studies/{id}"))
        .await
        .assert_problem(403, None);
    assert_eq!(
        app.get_as(&reader, "/v1/studies").await.status,
        StatusCode::OK
    );
    for path in ["/v1/keys", "/v1/audit"] {
        app.get_as(&reader, path).await.assert_problem(403, None);
        app.get_as(&submitter, path).await.assert_problem(403, None);
        assert_eq!(
            app.get_as(&admin, path).await.status,
            StatusCode::OK,
            "{path}"
        );
    }
    // Admin implies the other scopes.
    app.submit_ok_as(&admin, &small_study()).await;
}

#[tokio::test]
async fn key_management_needs_an_admin_key_even_while_open() {
    let app = spawn_app();
    let open = app.post_raw(
        "/v1/keys",
        json!({"name": "x", "scopes": ["admin"]}).to_string(),
    );
    let problem = assert_unauthorized(&open.await);
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains("metrodyn keys create"),
        "{problem}"
    );
    assert_unauthorized(&app.get("/v1/audit").await);
    // Nothing was created: the service is still open.
    assert_eq!(app.get("/v1/studies").await.status, StatusCode::OK);
}

#[tokio::test]
async fn a_revoked_key_stops_working_at_once() {
    let app = spawn_app();
    let admin = app.create_key("admin", "admin", &[]);
    let ci = app.create_key("team-a-ci", "submit,read", &[]);
    assert_eq!(app.get_as(&ci, "/v1/studies").await.status, StatusCode::OK);
    assert!(
        app.keys(&["revoke", "--name", "team-a-ci"])
            .contains("revoked")
    );
    let refused = app.get_as(&ci, "/v1/studies").await;
    let problem = assert_unauthorized(&refused);
    assert!(
        problem["detail"].as_str().unwrap().contains("revoked"),
        "{problem}"
    );
    // The list shows when, and the other keys still work.
    let listed = app.get_as(&admin, "/v1/keys").await.json();
    let key = &listed["items"].as_array().unwrap()[1];
    assert_eq!(key["name"], "team-a-ci");
    assert!(key["revoked_at"].is_string(), "{key}");
    assert!(key["last_used_at"].is_string(), "{key}");
}

#[tokio::test]
async fn an_admin_key_manages_keys_over_http_and_tokens_are_never_shown_again() {
    let app = spawn_app();
    let admin = app.create_key("admin", "submit,read,admin", &[]);
    let body = json!({"name": "team-b", "scopes": ["submit", "read"], "submissions_per_minute": 5});
    let created = app.post_as(&admin, "/v1/keys", &body).await;
    assert_eq!(created.status, StatusCode::CREATED, "{}", created.text);
    let created = created.json();
    let token = created["token"].as_str().unwrap().to_string();
    assert!(token.starts_with("mdk_"), "{created}");
    assert_eq!(created["key"]["tenant"], "team-b");
    assert_eq!(created["key"]["quotas"]["submissions_per_minute"], 5);
    app.submit_ok_as(&token, &small_study()).await;

    let listed = app.get_as(&admin, "/v1/keys").await;
    assert!(
        !listed.text.contains(&token[21..]),
        "a secret is listed: {}",
        listed.text
    );
    let names: Vec<Value> = listed.json()["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k["name"].clone())
        .collect();
    assert_eq!(names, [json!("admin"), json!("team-b")]);
    assert!(!app.keys(&["list"]).contains(&token[21..]));

    let again = app.post_as(&admin, "/v1/keys", &body).await;
    again.assert_problem(409, None);
    for (bad, field) in [
        (json!({"name": "x", "scopes": ["root"]}), "scopes"),
        (json!({"name": "a b", "scopes": ["read"]}), "name"),
        (json!({"name": "x", "scopes": []}), "scopes"),
        (
            json!({"name": "x", "scopes": ["read"], "owner": "me"}),
            "owner",
        ),
        (
            json!({"name": "x", "scopes": ["read"], "submission_burst": 0}),
            "submission_burst",
        ),
    ] {
        app.post_as(&admin, "/v1/keys", &bad)
            .await
            .assert_problem(400, Some(field));
    }

    let revoked = app
        .post_as(&admin, "/v1/keys/team-b/revoke", &json!({}))
        .await;
    assert_eq!(revoked.status, StatusCode::OK, "{}", revoked.text);
    assert!(revoked.json()["revoked_at"].is_string());
    assert_unauthorized(&app.get_as(&token, "/v1/studies").await);
    app.post_as(&admin, "/v1/keys/nobody/revoke", &json!({}))
        .await
        .assert_problem(404, Some("name"));
}

/// `metrodyn serve` as a user starts it; the first line of standard output, or the exit.
struct Served {
    child: Child,
    first_line: String,
    stdout: BufReader<ChildStdout>,
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve(database: &str, args: &[&str]) -> Served {
    let mut child = Command::new(env!("CARGO_BIN_EXE_metrodyn"))
        .arg("serve")
        .arg("--database")
        .arg(database)
        .args(["--workers", "1"])
        .args(args)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("metrodyn serve starts");
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut first_line = String::new();
    stdout.read_line(&mut first_line).unwrap();
    Served {
        child,
        first_line,
        stdout,
    }
}

fn keys_create(database: &str, name: &str, scopes: &str) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_metrodyn"))
        .args([
            "keys",
            "create",
            "--name",
            name,
            "--scopes",
            scopes,
            "--database",
        ])
        .arg(database)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .last()
        .unwrap()
        .to_string()
}

#[test]
fn a_network_address_without_a_key_is_refused_unless_insecure_open() {
    let db = TestDatabase::new();
    let database = db.url();
    let mut refused = serve(database, &["--bind", "0.0.0.0:0"]);
    let status = refused.child.wait().unwrap();
    let mut stderr = String::new();
    std::io::Read::read_to_string(refused.child.stderr.as_mut().unwrap(), &mut stderr).unwrap();
    assert!(!status.success());
    assert!(refused.first_line.is_empty(), "{}", refused.first_line);
    assert!(
        stderr.contains("no API key") && stderr.contains("--insecure-open"),
        "{stderr}"
    );

    let open = serve(database, &["--bind", "0.0.0.0:0", "--insecure-open"]);
    assert!(
        open.first_line.starts_with("listening on http://0.0.0.0:"),
        "{}",
        open.first_line
    );
    drop(open);
    keys_create(database, "ops", "admin");
    let keyed = serve(database, &["--bind", "0.0.0.0:0"]);
    assert!(
        keyed.first_line.starts_with("listening on"),
        "{}",
        keyed.first_line
    );
}

fn port(line: &str) -> u16 {
    line.trim()
        .rsplit(':')
        .next()
        .unwrap()
        .trim_end_matches('/')
        .parse()
        .unwrap()
}

#[tokio::test]
async fn metrics_off_loopback_need_an_admin_key_or_their_own_address() {
    let db = TestDatabase::new();
    let database = db.url();
    let admin = keys_create(database, "ops", "admin");
    let reader = keys_create(database, "reader", "read");
    let mut served = serve(
        database,
        &["--bind", "0.0.0.0:0", "--metrics-bind", "127.0.0.1:0"],
    );
    let mut second = String::new();
    served.stdout.read_line(&mut second).unwrap();
    let http = client();
    let main = format!("http://127.0.0.1:{}/metrics", port(&served.first_line));
    let get = |url: String, token: Option<&str>| {
        let mut request = http.get(url);
        if let Some(token) = token {
            request = request.bearer_auth(token);
        }
        async { reply(request.send().await.unwrap()).await }
    };
    assert_eq!(
        get(main.clone(), None).await.status,
        StatusCode::UNAUTHORIZED
    );
    assert_eq!(
        get(main.clone(), Some(&reader)).await.status,
        StatusCode::FORBIDDEN
    );
    let scraped = get(main, Some(&admin)).await;
    assert!(
        scraped.text.contains("metrodyn_queue_pieces"),
        "{}",
        scraped.text
    );
    assert!(
        second.starts_with("metrics on http://127.0.0.1:"),
        "{second}"
    );
    let own = format!(
        "http://127.0.0.1:{}/metrics",
        port(second.trim().trim_end_matches("/metrics"))
    );
    let open = get(own, None).await;
    assert_eq!(open.status, StatusCode::OK);
    assert!(open.text.contains("metrodyn_studies"), "{}", open.text);
}

impl TestApp {
    /// The ids of every study `token` sees.
    pub async fn all_ids_as(&self, token: &str) -> Vec<String> {
        let page = self.get_as(token, "/v1/studies?limit=100").await;
        assert_eq!(page.status, StatusCode::OK, "{}", page.text);
        page.json()["items"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["id"].as_str().unwrap().to_string())
            .collect()
    }
}

/// A dashboard behind a load balancer gets its ticket from one HTTP node and opens the
/// report through another: the signing secret is the database's, not a process's. A ticket
/// opens only its own study's read routes, and stops working when its key is revoked.
#[tokio::test]
async fn a_ticket_from_one_node_opens_its_study_on_another() {
    use crate::nodes::Node;
    let db = TestDatabase::new();
    let token = keys_create(db.url(), "team", "submit,read");
    let (a, b) = (Node::serve(&db, 1), Node::serve(&db, 0));
    let http = client();
    let submitted = reply(
        http.post(format!("{}/v1/studies", a.base))
            .bearer_auth(&token)
            .header("content-type", "application/json")
            .body(small_study().to_string())
            .send()
            .await
            .unwrap(),
    )
    .await;
    assert_eq!(submitted.status, StatusCode::ACCEPTED, "{}", submitted.text);
    let id = submitted.json()["id"].as_str().unwrap().to_string();
    let issued = reply(
        http.get(format!("{}/v1/studies/{id}/ticket", a.base))
            .bearer_auth(&token)
            .send()
            .await
            .unwrap(),
    )
    .await;
    assert_eq!(issued.status, StatusCode::OK, "{}", issued.text);
    let ticket = issued.json()["ticket"].as_str().unwrap().to_string();
    let get = |url: String| {
        let http = http.clone();
        async move { reply(http.get(url).send().await.unwrap()).await }
    };
    let opened = get(format!("{}/v1/studies/{id}?ticket={ticket}", b.base)).await;
    assert_eq!(opened.status, StatusCode::OK, "{}", opened.text);
    assert_eq!(opened.json()["id"], id.as_str());
    // Not another route, not another study.
    let listed = get(format!("{}/v1/studies?ticket={ticket}", b.base)).await;
    assert_unauthorized(&listed);
    let other = uuid::Uuid::now_v7();
    assert_unauthorized(&get(format!("{}/v1/studies/{other}?ticket={ticket}", b.base)).await);
    keys(db.url(), &["revoke", "--name", "team"]);
    assert_unauthorized(&get(format!("{}/v1/studies/{id}?ticket={ticket}", b.base)).await);
}

fn keys(database: &str, args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_metrodyn"))
        .arg("keys")
        .args(args)
        .args(["--database", database])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
