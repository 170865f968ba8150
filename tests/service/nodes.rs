//! Real `metrodyn` processes (`serve`, `serve --workers 0`, `worker`) on a test database, for
//! the tests that kill, stop and restart them; and the piece rows read from the database.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;
use sqlx::{ConnectOptions, Connection};

use crate::support::{STUDY_DEADLINE, TestDatabase, client};

/// One running process with its HTTP address; killed (SIGKILL) when dropped.
pub struct Node {
    child: Child,
    pub base: String,
}

impl Node {
    /// `metrodyn serve` with `workers` threads (0: an HTTP-only node).
    pub fn serve(database: &TestDatabase, workers: u16) -> Node {
        start(&["serve", "--workers", &workers.to_string()], database)
    }

    /// `metrodyn serve` with `workers` threads and more flags.
    pub fn serve_with(database: &TestDatabase, workers: u16, flags: &[&str]) -> Node {
        start_role("serve", database, workers, flags)
    }

    /// `metrodyn worker` with its operations routes on a free port.
    pub fn worker(database: &TestDatabase, workers: u16) -> Node {
        Node::worker_with(database, workers, &[])
    }

    /// `metrodyn worker` with more flags.
    pub fn worker_with(database: &TestDatabase, workers: u16, flags: &[&str]) -> Node {
        start_role("worker", database, workers, flags)
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// SIGKILL: no graceful shutdown, leases left behind.
    pub fn kill(mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Poll `path` until `done` holds; panics after the deadline.
    pub async fn wait_until(&self, path: &str, what: &str, done: impl Fn(&Value) -> bool) -> Value {
        poll(what, path, || self.get(path), |v| done(v)).await
    }

    pub async fn get(&self, path: &str) -> Value {
        client()
            .get(format!("{}{path}", self.base))
            .send()
            .await
            .expect("GET")
            .json()
            .await
            .expect("JSON")
    }

    pub async fn get_text(&self, path: &str) -> String {
        let reply = client()
            .get(format!("{}{path}", self.base))
            .send()
            .await
            .expect("GET");
        assert!(reply.status().is_success(), "{path}: {}", reply.status());
        reply.text().await.expect("body")
    }

    /// Submit and return the answer (the study, and what only the answer shows).
    pub async fn submit_returning(&self, study: &Value) -> Value {
        let reply = client()
            .post(format!("{}/v1/studies", self.base))
            .header("content-type", "application/json")
            .body(study.to_string())
            .send()
            .await
            .unwrap();
        assert_eq!(reply.status(), 202);
        reply.json().await.unwrap()
    }

    pub async fn submit(&self, study: &Value) -> String {
        let study = self.submit_returning(study).await;
        study["id"].as_str().unwrap().to_string()
    }

    /// Wait until the study is final and return it.
    pub async fn wait_final(&self, id: &str) -> Value {
        self.wait_until(&format!("/v1/studies/{id}"), "final", |s| {
            s["status"] != "running" && s["status"] != "queued"
        })
        .await
    }

    /// Send SIGTERM and wait (bounded) for the process to exit.
    pub fn terminate(&mut self) -> ExitStatus {
        let pid = self.child.id().to_string();
        let sent = Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .expect("kill");
        assert!(sent.success());
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                return status;
            }
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "no exit after SIGTERM"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

/// Read with `read` every 10 ms until `done` holds; panics after [`STUDY_DEADLINE`].
async fn poll<T: std::fmt::Debug, F: std::future::Future<Output = T>>(
    what: &str,
    path: &str,
    read: impl Fn() -> F,
    done: impl Fn(&T) -> bool,
) -> T {
    let start = Instant::now();
    loop {
        let now = read().await;
        if done(&now) {
            return now;
        }
        assert!(
            start.elapsed() < STUDY_DEADLINE,
            "{path} not {what}: {now:?}"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
}

impl Drop for Node {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `metrodyn <role> --workers <workers> <flags>` on port 0.
fn start_role(role: &str, database: &TestDatabase, workers: u16, flags: &[&str]) -> Node {
    let workers = workers.to_string();
    let args: Vec<&str> = [role, "--workers", &workers]
        .into_iter()
        .chain(flags.iter().copied())
        .collect();
    start(&args, database)
}

/// Start `metrodyn <args>` on port 0 and read the address it prints.
fn start(args: &[&str], database: &TestDatabase) -> Node {
    let mut child = Command::new(env!("CARGO_BIN_EXE_metrodyn"))
        .args(args)
        .args(["--bind", "127.0.0.1:0", "--database", database.url()])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("start metrodyn");
    let stdout = child.stdout.take().expect("stdout");
    let mut line = String::new();
    BufReader::new(stdout)
        .read_line(&mut line)
        .expect("read the address");
    let base = line
        .trim()
        .strip_prefix("listening on ")
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
        .to_string();
    Node { child, base }
}

/// (index, attempt, status) of every piece row of the study, read from the database.
pub async fn piece_rows(database: &TestDatabase, id: &str) -> Vec<(i64, i64, String)> {
    use metrodyn::store::Location;
    match database.location() {
        Location::Sqlite(options) => {
            let mut conn = options.read_only(true).connect().await.expect("open");
            let rows = sqlx::query_as(
                "SELECT idx, attempt, status FROM pieces WHERE study_id = ? ORDER BY idx",
            )
            .bind(id)
            .fetch_all(&mut conn)
            .await
            .expect("pieces");
            conn.close().await.ok();
            rows
        }
        Location::Postgres(url) => {
            let mut conn = sqlx::PgConnection::connect(&url).await.expect("connect");
            let rows = sqlx::query_as(
                "SELECT idx::int8, attempt::int8, status FROM pieces \
                 WHERE study_id = $1::uuid ORDER BY idx",
            )
            .bind(id)
            .fetch_all(&mut conn)
            .await
            .expect("pieces");
            conn.close().await.ok();
            rows
        }
    }
}

/// A piece that process `pid` claimed less than `within` ago and still runs, as
/// (study, index, attempt) — PostgreSQL only. A lease is taken for 30 s and renewed every
/// 5 s, so "claimed just now" is a lease ending about 30 s from now.
pub async fn fresh_claim_of(
    database: &TestDatabase,
    pid: u32,
    within: Duration,
) -> Option<(String, i64, i64)> {
    use metrodyn::store::Location;
    let Location::Postgres(url) = database.location() else {
        panic!("fresh_claim_of reads PostgreSQL");
    };
    let mut conn = sqlx::PgConnection::connect(&url).await.expect("connect");
    let row = sqlx::query_as(
        "SELECT study_id::text, idx::int8, attempt::int8 FROM pieces \
         WHERE status = 'running' AND lease_owner LIKE '%:' || $1 || ':%' \
           AND lease_expires - interval '30 seconds' > clock_timestamp() - $2 * interval '1 ms' \
         LIMIT 1",
    )
    .bind(pid.to_string())
    .bind(within.as_millis() as f64)
    .fetch_optional(&mut conn)
    .await
    .expect("pieces");
    conn.close().await.ok();
    row
}
