//! Shared helpers: a real server on 127.0.0.1 port 0 with a fresh database, HTTP helpers,
//! bounded polling, and the simulator called directly for comparisons.
//!
//! The backend of every test comes from here ([`Backend::current`]): SQLite by default, and
//! PostgreSQL when `METRODYN_TEST_BACKEND=postgres`, each test on a fresh database created on
//! the server that `METRODYN_TEST_POSTGRES` names and dropped afterwards. `backends` runs the
//! whole suite again that way when the server is set.

use std::net::SocketAddr;
use std::process::Command;
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::pg_admin::admin;
use metrodyn::notify::{DeliverySettings, Destinations, SystemResolver};
use metrodyn::server::{ServerConfig, run};
use metrodyn::sim::{self, PieceResult, SimError, Study};
use metrodyn::store::{Location, TenantQuota};
use metrodyn::worker::{Runner, WorkerConfig, sim_runner};
use reqwest::StatusCode;
use reqwest::header::HeaderMap;
use serde_json::{Value, json};
use tokio::sync::oneshot;

/// A small study: 2 speeds × 2 variants of 1 s warm-up + 4096 samples.
pub fn small_study() -> Value {
    json!({"speeds_kmh": [60, 80], "samples": 4096, "warmup_s": 1})
}

/// Longest a test waits for a study to end; every polling loop is bounded by it.
pub const STUDY_DEADLINE: Duration = Duration::from_secs(120);

pub struct AppOptions {
    pub workers: usize,
    pub runner: Runner,
    pub max_queue: u64,
    pub cors_origins: Vec<String>,
    /// Per-tenant quotas of keys that set none.
    pub tenant_quota: Option<TenantQuota>,
    /// How often a running piece renews its lease (and learns of a cancel).
    pub heartbeat: Duration,
}

impl Default for AppOptions {
    fn default() -> Self {
        AppOptions {
            workers: 2,
            runner: sim_runner(),
            max_queue: 2000,
            cors_origins: Vec::new(),
            tenant_quota: None,
            heartbeat: WorkerConfig::default().heartbeat,
        }
    }
}

/// The service on its own runtime and thread (as in production, independent of the test's
/// runtime); dropping it shuts the server down gracefully and waits for it.
pub struct TestApp {
    pub addr: SocketAddr,
    pub client: reqwest::Client,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
    test_db: TestDatabase,
}

pub fn spawn_app() -> TestApp {
    spawn_app_with(AppOptions::default())
}

pub fn spawn_app_with(options: AppOptions) -> TestApp {
    let database = TestDatabase::new();
    let mut config = ServerConfig {
        database: database.location(),
        api: Default::default(),
        worker: WorkerConfig {
            workers: options.workers,
            idle_poll: Duration::from_millis(200),
            heartbeat: options.heartbeat,
            ..WorkerConfig::default()
        },
        insecure_open: false,
        metrics_bind: None,
        webhooks: test_webhooks(),
        retention: None,
    };
    config.api.webhooks = config.webhooks.destinations.clone();
    if let Some(quota) = options.tenant_quota {
        config.api.tenant_quota = quota;
    }
    config.api.max_active_pieces = options.max_queue;
    config.api.cors_origins = options.cors_origins;
    config.api.workers = options.workers;
    let (stop, stopped) = oneshot::channel::<()>();
    let (addr_tx, addr_rx) = std::sync::mpsc::channel();
    let runner = options.runner;
    let thread = std::thread::spawn(move || {
        let runtime = tokio::runtime::Runtime::new().expect("runtime");
        runtime.block_on(async move {
            let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
            addr_tx.send(listener.local_addr().unwrap()).unwrap();
            let shutdown = async {
                let _ = stopped.await;
            };
            run(config, runner, listener, shutdown)
                .await
                .expect("server");
        });
    });
    let addr = addr_rx
        .recv_timeout(Duration::from_secs(30))
        .expect("server address");
    wait_ready(addr);
    TestApp {
        addr,
        client: client(),
        stop: Some(stop),
        thread: Some(thread),
        test_db: database,
    }
}

/// Webhooks of a test server: to 127.0.0.1 alone (its receivers listen there), retried
/// after tens of milliseconds rather than seconds.
fn test_webhooks() -> DeliverySettings {
    let allow = vec!["127.0.0.1".parse().expect("an address")];
    DeliverySettings {
        destinations: Destinations::new(allow, Arc::new(SystemResolver)),
        retry_base: Duration::from_millis(50),
        poll: Duration::from_millis(50),
        ..DeliverySettings::default()
    }
}

/// Wait until the database is open and migrated, so that a `metrodyn keys` run by the test
/// never migrates beside the server.
fn wait_ready(addr: SocketAddr) {
    let start = Instant::now();
    while std::net::TcpStream::connect(addr).is_ok_and(|stream| {
        use std::io::{Read, Write};
        let mut stream = stream;
        let _ = stream.write_all(b"GET /readyz HTTP/1.0\r\n\r\n");
        let mut head = [0u8; 12];
        stream.read_exact(&mut head).is_err() || &head[9..12] != b"200"
    }) {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "the server never got ready"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

impl Drop for TestApp {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(thread) = self.thread.take() {
            let panicked = thread.join().is_err();
            if panicked && !std::thread::panicking() {
                panic!("the server thread panicked");
            }
        }
    }
}

/// An app with one worker whose pieces wait at the returned gate until it opens.
pub fn gated_app(options: AppOptions) -> (Arc<Gate>, TestApp) {
    let gate = Arc::new(Gate::default());
    let app = spawn_app_with(AppOptions {
        workers: 1,
        runner: gate.runner(),
        ..options
    });
    (gate, app)
}

/// A client that never goes through a proxy (traffic stays on loopback).
pub fn client() -> reqwest::Client {
    metrodyn::notify::install_crypto();
    reqwest::Client::builder()
        .no_proxy()
        .timeout(Duration::from_secs(60))
        .build()
        .expect("client")
}

/// A response read whole.
pub struct Reply {
    pub status: StatusCode,
    pub headers: HeaderMap,
    pub text: String,
}

impl Reply {
    pub fn json(&self) -> Value {
        serde_json::from_str(&self.text).unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.text))
    }

    pub fn content_type(&self) -> &str {
        self.headers
            .get("content-type")
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
    }

    /// Assert an RFC 9457 problem with `status`, naming `field` among its errors.
    pub fn assert_problem(&self, status: u16, field: Option<&str>) -> Value {
        assert_eq!(self.status.as_u16(), status, "body: {}", self.text);
        assert!(
            self.content_type().starts_with("application/problem+json"),
            "content type {:?}, body {}",
            self.content_type(),
            self.text
        );
        let problem = self.json();
        for key in ["type", "title", "detail", "instance"] {
            assert!(problem[key].is_string(), "problem lacks {key}: {problem}");
        }
        assert_eq!(problem["status"], status);
        if let Some(field) = field {
            let fields: Vec<&str> = problem["errors"]
                .as_array()
                .map(|e| e.iter().filter_map(|e| e["field"].as_str()).collect())
                .unwrap_or_default();
            assert!(
                fields.iter().any(|f| f.contains(field)),
                "no error names {field:?}: {problem}"
            );
        }
        problem
    }
}

pub async fn reply(response: reqwest::Response) -> Reply {
    Reply {
        status: response.status(),
        headers: response.headers().clone(),
        text: response.text().await.expect("body"),
    }
}

impl TestApp {
    /// This app's database (tests that plant rows an earlier version could have written open
    /// it directly, see `planted`).
    pub fn location(&self) -> Location {
        self.test_db.location()
    }

    pub fn url(&self, path: &str) -> String {
        format!("http://{}{path}", self.addr)
    }

    /// `metrodyn keys create` on this app's database, as an operator runs it; the token.
    pub fn create_key(&self, name: &str, scopes: &str, extra: &[&str]) -> String {
        let out = self.keys(&[&["create", "--name", name, "--scopes", scopes], extra].concat());
        let token = out.lines().last().expect("a token line").to_string();
        assert!(token.starts_with("mdk_"), "{out}");
        token
    }

    /// `metrodyn keys ARGS --database <this app's>`; its standard output (asserting success).
    pub fn keys(&self, args: &[&str]) -> String {
        let out = self.keys_output(args);
        assert!(
            out.status.success(),
            "metrodyn keys {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).expect("UTF-8")
    }

    /// `metrodyn keys ARGS --database <this app's>` as it ended, success or not.
    pub fn keys_output(&self, args: &[&str]) -> std::process::Output {
        Command::new(env!("CARGO_BIN_EXE_metrodyn"))
            .arg("keys")
            .args(args)
            .arg("--database")
            .arg(self.test_db.url())
            .output()
            .expect("metrodyn keys runs")
    }

    /// A request with `Authorization: Bearer <token>`.
    pub async fn send_as(&self, token: &str, request: reqwest::RequestBuilder) -> Reply {
        let request = request.header("authorization", format!("Bearer {token}"));
        reply(request.send().await.expect("request")).await
    }

    pub async fn get_as(&self, token: &str, path: &str) -> Reply {
        self.send_as(token, self.client.get(self.url(path))).await
    }

    pub async fn post_as(&self, token: &str, path: &str, body: &Value) -> Reply {
        let request = self
            .client
            .post(self.url(path))
            .header("content-type", "application/json")
            .body(body.to_string());
        self.send_as(token, request).await
    }

    /// Submit as `token` and return the id, asserting 202.
    pub async fn submit_ok_as(&self, token: &str, study: &Value) -> String {
        let reply = self.post_as(token, "/v1/studies", study).await;
        assert_eq!(reply.status, StatusCode::ACCEPTED, "{}", reply.text);
        reply.json()["id"].as_str().expect("id").to_string()
    }

    /// `DELETE path`, without a key and as `token`.
    pub async fn delete(&self, path: &str) -> Reply {
        reply(
            self.client
                .delete(self.url(path))
                .send()
                .await
                .expect("DELETE"),
        )
        .await
    }

    pub async fn delete_as(&self, token: &str, path: &str) -> Reply {
        self.send_as(token, self.client.delete(self.url(path)))
            .await
    }

    pub async fn get(&self, path: &str) -> Reply {
        reply(self.client.get(self.url(path)).send().await.expect("GET")).await
    }

    pub async fn get_accept(&self, path: &str, accept: &str) -> Reply {
        let request = self.client.get(self.url(path)).header("accept", accept);
        reply(request.send().await.expect("GET")).await
    }

    pub async fn post_raw(&self, path: &str, body: impl Into<reqwest::Body>) -> Reply {
        let request = self
            .client
            .post(self.url(path))
            .header("content-type", "application/json")
            .body(body);
        reply(request.send().await.expect("POST")).await
    }

    pub async fn submit(&self, study: &Value) -> Reply {
        self.post_raw("/v1/studies", study.to_string()).await
    }

    pub async fn submit_with_key(&self, study: &Value, key: &str) -> Reply {
        let request = self
            .client
            .post(self.url("/v1/studies"))
            .header("content-type", "application/json")
            .header("idempotency-key", key)
            .body(study.to_string());
        reply(request.send().await.expect("POST")).await
    }

    /// Submit and return the id, asserting 202.
    pub async fn submit_ok(&self, study: &Value) -> String {
        let reply = self.submit(study).await;
        assert_eq!(reply.status, StatusCode::ACCEPTED, "{}", reply.text);
        reply.json()["id"].as_str().expect("id").to_string()
    }

    pub async fn study(&self, id: &str) -> Value {
        let reply = self.get(&format!("/v1/studies/{id}")).await;
        assert_eq!(reply.status, StatusCode::OK, "{}", reply.text);
        reply.json()
    }

    /// Poll until `done(study)` holds; panics after [`STUDY_DEADLINE`].
    pub async fn wait_for(&self, id: &str, what: &str, done: impl Fn(&Value) -> bool) -> Value {
        let start = Instant::now();
        loop {
            let study = self.study(id).await;
            if done(&study) {
                return study;
            }
            assert!(
                start.elapsed() < STUDY_DEADLINE,
                "study {id} not {what} in time: {study}"
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }

    /// Wait for a final status and return the study.
    pub async fn wait_final(&self, id: &str) -> Value {
        self.wait_for(id, "final", |s| {
            matches!(
                s["status"].as_str(),
                Some("succeeded" | "failed" | "cancelled")
            )
        })
        .await
    }

    pub async fn wait_succeeded(&self, id: &str) -> Value {
        let study = self.wait_final(id).await;
        assert_eq!(study["status"], "succeeded", "{study}");
        study
    }

    /// The ids of every stored study (following every page).
    pub async fn all_ids(&self) -> Vec<String> {
        let mut ids = Vec::new();
        let mut path = "/v1/studies?limit=100".to_string();
        for _ in 0..1000 {
            let page = self.get(&path).await.json();
            let items = page["items"].as_array().expect("items").clone();
            ids.extend(items.iter().map(|s| s["id"].as_str().unwrap().to_string()));
            match page["next_cursor"].as_str() {
                Some(cursor) => path = format!("/v1/studies?limit=100&cursor={cursor}"),
                None => return ids,
            }
        }
        panic!("pagination did not end");
    }
}

/// The study result the simulator gives directly, as JSON.
pub fn direct_result(study: &Value) -> Value {
    let study = parse(study);
    let pieces: Vec<PieceResult> = (0..study.pieces().len())
        .map(|k| sim::run_piece(&study, k).expect("direct run"))
        .collect();
    serde_json::to_value(sim::assemble(&study, &pieces)).unwrap()
}

pub fn parse(study: &Value) -> Study {
    sim::parse_study(study.to_string().as_bytes()).expect("valid study")
}

/// A runner that waits at a gate before simulating: tests hold work in place with it.
#[derive(Default)]
pub struct Gate {
    open: Mutex<bool>,
    changed: Condvar,
    /// (seed, piece) of every piece that passed, in order.
    pub log: Mutex<Vec<(u64, usize)>>,
}

impl Gate {
    pub fn open(&self) {
        *self.open.lock().unwrap() = true;
        self.changed.notify_all();
    }

    /// A runner that waits (at most a minute) for the gate, logs the piece, then simulates.
    pub fn runner(self: &Arc<Self>) -> Runner {
        let gate = Arc::clone(self);
        Arc::new(
            // The gated pieces ignore the cancel flag: they stand for a runner that cannot be
            // interrupted, whose result the store refuses.
            move |plan: &sim::Plan,
                  index: usize,
                  _: &sim::Cancel|
                  -> Result<PieceResult, SimError> {
                let open = gate.open.lock().unwrap();
                let _open = gate
                    .changed
                    .wait_timeout_while(open, Duration::from_secs(60), |open| !*open)
                    .unwrap();
                drop(_open);
                gate.log
                    .lock()
                    .unwrap()
                    .push((plan.study.request().seed, index));
                plan.run_piece(index)
            },
        )
    }
}

/// The server URL of `METRODYN_TEST_POSTGRES` (e.g. `postgres://postgres@127.0.0.1:5432`).
pub const POSTGRES_VAR: &str = "METRODYN_TEST_POSTGRES";
/// `postgres` runs the suite on PostgreSQL (`backends` sets it for its nested run).
pub const BACKEND_VAR: &str = "METRODYN_TEST_BACKEND";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    Sqlite,
    Postgres,
}

impl Backend {
    pub fn current() -> Backend {
        match std::env::var(BACKEND_VAR).as_deref() {
            Ok("postgres") => Backend::Postgres,
            Ok("sqlite") | Err(_) => Backend::Sqlite,
            Ok(other) => panic!("{BACKEND_VAR}={other:?}: expected sqlite or postgres"),
        }
    }
}

/// The PostgreSQL server to test on, without a database name; `None` when unset.
pub fn postgres_server() -> Option<String> {
    let url = std::env::var(POSTGRES_VAR).ok().filter(|u| !u.is_empty())?;
    Some(url.trim_end_matches('/').to_string())
}

/// A fresh, empty database of the current backend, removed when dropped: a file in a
/// temporary directory, or a PostgreSQL database of its own.
pub struct TestDatabase {
    url: String,
    kind: DatabaseKind,
}

enum DatabaseKind {
    /// The directory holding the file (removed on drop).
    Sqlite {
        _dir: tempfile::TempDir,
    },
    Postgres {
        server: String,
        name: String,
    },
    Private,
}

impl TestDatabase {
    pub fn new() -> TestDatabase {
        match Backend::current() {
            Backend::Sqlite => {
                let dir = tempfile::tempdir().expect("temp dir");
                let path = dir.path().join("metrodyn.db");
                TestDatabase {
                    url: path.to_str().expect("UTF-8 temp path").to_string(),
                    kind: DatabaseKind::Sqlite { _dir: dir },
                }
            }
            Backend::Postgres => TestDatabase::postgres_on(
                &postgres_server()
                    .unwrap_or_else(|| panic!("{BACKEND_VAR}=postgres needs {POSTGRES_VAR}")),
            ),
        }
    }

    /// A fresh database on the PostgreSQL server `server` (a URL without a database name).
    fn postgres_on(server: &str) -> TestDatabase {
        let name = format!("metrodyn_test_{}", uuid::Uuid::now_v7().simple());
        admin(server, format!("CREATE DATABASE {name}"));
        TestDatabase {
            url: format!("{server}/{name}"),
            kind: DatabaseKind::Postgres {
                server: server.to_string(),
                name,
            },
        }
    }

    /// The `postgres` database of a server of the test's own, which goes away with it (and
    /// may be down when this is dropped): nothing to remove.
    pub fn of_private_server(server: &str) -> TestDatabase {
        TestDatabase {
            url: format!("{server}/postgres"),
            kind: DatabaseKind::Private,
        }
    }

    /// What `--database` takes: the file path or the `postgres://` URL.
    pub fn url(&self) -> &str {
        &self.url
    }

    pub fn location(&self) -> Location {
        self.url.parse().expect("a test database location")
    }
}

impl Drop for TestDatabase {
    fn drop(&mut self) {
        if let DatabaseKind::Postgres { server, name } = &self.kind {
            // FORCE: a node killed by a test may leave a connection behind for a moment.
            admin(
                server,
                format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)"),
            );
        }
    }
}

/// On an app with one worker and a 200 ms heartbeat: submit `long` (a study whose running
/// piece needs well over 10 s of CPU), cancel it once its piece runs, then run a tiny study,
/// and assert that it succeeded within 8 s of the cancel (the worker was free again) and that
/// the cancelled study is `cancelled` with no piece done. The app and the cancelled id.
pub async fn assert_a_cancel_frees_the_worker(long: &Value) -> (TestApp, String) {
    let app = spawn_app_with(AppOptions {
        workers: 1,
        heartbeat: std::time::Duration::from_millis(200),
        ..AppOptions::default()
    });
    let id = app.submit_ok(long).await;
    app.wait_for(&id, "its piece running", |s| {
        s["progress"]["pieces_running"] == 1
    })
    .await;
    let cancelled = std::time::Instant::now();
    let cancel = app.post_raw(&format!("/v1/studies/{id}/cancel"), "").await;
    assert_eq!(cancel.status, reqwest::StatusCode::ACCEPTED);
    let next = serde_json::json!({"speeds_kmh": [60], "variants": ["spring"], "samples": 1024,
                      "warmup_s": 0.2});
    let next = app.submit_ok(&next).await;
    app.wait_succeeded(&next).await;
    let freed = cancelled.elapsed();
    assert!(
        freed < std::time::Duration::from_secs(8),
        "the worker was busy for {freed:?} after the cancel"
    );
    let study = app.study(&id).await;
    assert_eq!(study["status"], "cancelled");
    assert_eq!(study["progress"]["pieces_done"], 0);
    (app, id)
}
