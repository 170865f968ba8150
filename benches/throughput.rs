//! Throughput of the queue across processes (issue 7, item 8): pieces per second with 1, 2
//! and 3 `metrodyn worker` processes on one PostgreSQL database, fed by one HTTP-only node
//! (`serve --workers 0`), against one SQLite node (`metrodyn serve`) with as many worker
//! threads; and the latency of a status read (`GET /v1/studies/{id}`) while every worker is
//! busy. A benchmark, not a test: it asserts nothing about the figures, it prints them.
//!
//!     cargo bench --bench throughput
//!
//! The release binary is what runs (cargo builds it for a benchmark). PostgreSQL is the
//! server of `METRODYN_BENCH_POSTGRES` (default `postgres://postgres@127.0.0.1:5432`); each
//! run creates a database of its own and drops it. `METRODYN_BENCH_STUDIES` sets the studies
//! per run (default 40); `METRODYN_BENCH_WORKLOADS` picks among `spectral,time,record`.
//!
//! Each run: the studies are submitted to an HTTP-only node before any worker starts, then
//! the workers start and drain the queue. Pieces per second is the pieces over the time from
//! the first claim (the earliest `started_at`) to the last result (the latest
//! `finished_at`), as the store recorded them, so process start-up is not counted. A client
//! reads the status of the studies one after another (10 ms apart) while pieces are queued
//! and running; its latencies give p50 and p99.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

#[path = "../tests/service/pg_admin.rs"]
mod pg_admin;
use pg_admin::admin;

const WORKERS: [u16; 3] = [1, 2, 3];
/// The status reads are a monitor's, not a flood: one at a time, this far apart.
const READ_PAUSE: Duration = Duration::from_millis(10);
/// The longest a run may take before the benchmark gives up on it.
const RUN_DEADLINE: Duration = Duration::from_secs(900);

fn main() {
    let settings = Settings::from_env();
    println!("# metrodyn throughput ({})", machine());
    let runtime = tokio::runtime::Runtime::new().expect("runtime");
    for workload in &settings.workloads {
        println!("\n## {}\n", workload.describe(settings.studies));
        println!("| backend | workers | pieces/s | status read p50 | p99 | reads |");
        println!("|---|---|---|---|---|---|");
        for workers in WORKERS {
            for backend in [Backend::Postgres, Backend::Sqlite] {
                let figures = runtime.block_on(run(&settings, workload, backend, workers));
                println!("{}", figures.row(backend, workers));
            }
        }
    }
    println!("\nafter: {}", machine());
}

struct Settings {
    postgres: String,
    studies: usize,
    workloads: Vec<Workload>,
}

impl Settings {
    fn from_env() -> Settings {
        let var = |name: &str| std::env::var(name).ok().filter(|v| !v.is_empty());
        let postgres = var("METRODYN_BENCH_POSTGRES")
            .unwrap_or_else(|| "postgres://postgres@127.0.0.1:5432".into());
        let studies = var("METRODYN_BENCH_STUDIES").map_or(40, |n| {
            n.parse()
                .expect("METRODYN_BENCH_STUDIES: a number of studies")
        });
        let workloads = var("METRODYN_BENCH_WORKLOADS")
            .unwrap_or_else(|| "spectral,time".into())
            .split(',')
            .map(|name| {
                Workload::parse(name.trim()).unwrap_or_else(|| {
                    panic!("METRODYN_BENCH_WORKLOADS: {name:?} is not spectral, time or record")
                })
            })
            .collect();
        Settings {
            postgres: postgres.trim_end_matches('/').to_string(),
            studies,
            workloads,
        }
    }
}

/// Studies of many short pieces, so that claims and writes (the store) weigh, not only the
/// simulator.
#[derive(Clone, Copy)]
enum Workload {
    /// The spectral method: 25 speeds × 2 variants, each piece a transfer-function sum of a
    /// few milliseconds.
    Spectral,
    /// The time method at its shortest useful length: 5 speeds × 2 variants of 0.5 s warm-up
    /// and 2048 samples, one realization.
    Time,
    /// Issue 29's batch: the default record (32 768 samples after 5 s), 5 speeds × 2
    /// variants × 2 realizations, 10 pieces a study; not in the default list.
    Record,
}

impl Workload {
    fn parse(name: &str) -> Option<Workload> {
        match name {
            "spectral" => Some(Workload::Spectral),
            "time" => Some(Workload::Time),
            "record" => Some(Workload::Record),
            _ => None,
        }
    }

    fn study(self, k: usize) -> Value {
        let seed = 1 + k as u64;
        match self {
            Workload::Spectral => {
                let speeds: Vec<f64> = (0..25).map(|i| 40.0 + 2.5 * f64::from(i)).collect();
                json!({"method": "spectral", "speeds_kmh": speeds, "seed": seed})
            }
            Workload::Time => json!({"speeds_kmh": [40, 55, 70, 85, 100], "samples": 2048,
                                     "warmup_s": 0.5, "realizations": 1, "seed": seed}),
            Workload::Record => json!({"speeds_kmh": [40, 55, 70, 85, 100],
                                       "realizations": 2, "seed": seed}),
        }
    }

    fn describe(self, studies: usize) -> String {
        let what = match self {
            Workload::Spectral => "spectral method, 50 pieces a study",
            Workload::Time => "time method, 10 pieces a study (2048 samples, 0.5 s warm-up)",
            Workload::Record => {
                "time method, 10 pieces a study (the default record, 2 realizations)"
            }
        };
        format!("{what}; {studies} studies a run")
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Backend {
    Postgres,
    Sqlite,
}

struct Figures {
    pieces_per_s: f64,
    /// Sorted latencies of the status reads.
    reads: Vec<Duration>,
}

impl Figures {
    fn row(&self, backend: Backend, workers: u16) -> String {
        let (name, shape) = match backend {
            Backend::Postgres => ("PostgreSQL", format!("{workers} × `metrodyn worker`")),
            Backend::Sqlite => ("SQLite", format!("`serve --workers {workers}`")),
        };
        let ms = |q: f64| {
            percentile(&self.reads, q)
                .map_or("–".into(), |d| format!("{:.1} ms", d.as_secs_f64() * 1e3))
        };
        format!(
            "| {name} | {shape} | {:.1} | {} | {} | {} |",
            self.pieces_per_s,
            ms(0.50),
            ms(0.99),
            self.reads.len()
        )
    }
}

fn percentile(sorted: &[Duration], q: f64) -> Option<Duration> {
    let last = sorted.len().checked_sub(1)?;
    Some(sorted[((last as f64) * q).round() as usize])
}

/// One configuration, from an empty database to the last piece.
async fn run(settings: &Settings, workload: &Workload, backend: Backend, workers: u16) -> Figures {
    match backend {
        Backend::Postgres => {
            let database = PgDatabase::create(&settings.postgres);
            let http = Node::start(&["serve", "--workers", "0"], &database.url);
            let ids = submit_all(&http, workload, settings.studies).await;
            let _workers: Vec<Node> = (0..workers)
                .map(|_| Node::start(&["worker", "--workers", "1"], &database.url))
                .collect();
            measure(&http, &ids).await
        }
        Backend::Sqlite => {
            let dir = tempfile::tempdir().expect("temp dir");
            let file = dir.path().join("metrodyn.db");
            let file = file.to_str().expect("UTF-8 temp path");
            let feeder = Node::start(&["serve", "--workers", "0"], file);
            let ids = submit_all(&feeder, workload, settings.studies).await;
            drop(feeder); // one process on the file, as an embedded deployment runs
            let node = Node::start(&["serve", "--workers", &workers.to_string()], file);
            measure(&node, &ids).await
        }
    }
}

async fn submit_all(node: &Node, workload: &Workload, studies: usize) -> Vec<String> {
    let mut ids = Vec::with_capacity(studies);
    for k in 0..studies {
        let reply = node.post("/v1/studies", &workload.study(k)).await;
        ids.push(reply["id"].as_str().expect("a study id").to_string());
    }
    ids
}

/// Read statuses while the workers are busy, wait for the last study, and compute the rate
/// from the store's own timestamps.
async fn measure(node: &Node, ids: &[String]) -> Figures {
    let busy = Arc::new(AtomicBool::new(false));
    let drained = Arc::new(AtomicBool::new(false));
    let reader = tokio::spawn(read_statuses(
        node.clone_client(),
        ids.to_vec(),
        busy.clone(),
        drained.clone(),
    ));
    watch_until_drained(node, &busy).await;
    drained.store(true, Ordering::Relaxed);
    let mut reads = reader.await.expect("the status reader");
    reads.sort();
    let mut first_claim = f64::INFINITY;
    let mut last_result = f64::NEG_INFINITY;
    let mut pieces = 0;
    for id in ids {
        let study = node.wait_final(id).await;
        assert_eq!(study["status"], "succeeded", "{study}");
        first_claim = first_claim.min(seconds(&study["started_at"]));
        last_result = last_result.max(seconds(&study["finished_at"]));
        pieces += study["progress"]["pieces_total"]
            .as_u64()
            .expect("pieces_total");
    }
    Figures {
        pieces_per_s: pieces as f64 / (last_result - first_claim),
        reads,
    }
}

/// Poll `/metrics` until nothing is queued or running; `busy` holds while pieces are both
/// queued (no worker idles for want of work) and running.
async fn watch_until_drained(node: &Node, busy: &AtomicBool) {
    let start = Instant::now();
    let mut started = false;
    loop {
        let metrics = node.get_text("/metrics").await;
        let queued = gauge(&metrics, "metrodyn_queue_pieces{state=\"queued\"}");
        let running = gauge(&metrics, "metrodyn_queue_pieces{state=\"running\"}");
        started |= running > 0;
        busy.store(queued > 0 && running > 0, Ordering::Relaxed);
        if started && queued == 0 && running == 0 {
            return;
        }
        assert!(
            start.elapsed() < RUN_DEADLINE,
            "the run took too long: {metrics}"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

/// Status reads of the studies in turn until the queue is `drained`, timed while `busy`.
async fn read_statuses(
    node: Reader,
    ids: Vec<String>,
    busy: Arc<AtomicBool>,
    drained: Arc<AtomicBool>,
) -> Vec<Duration> {
    let mut latencies = Vec::new();
    for id in ids.iter().cycle() {
        if drained.load(Ordering::Relaxed) {
            break;
        }
        let was_busy = busy.load(Ordering::Relaxed);
        let start = Instant::now();
        let status = node.status(id).await;
        let took = start.elapsed();
        if was_busy && busy.load(Ordering::Relaxed) {
            latencies.push(took);
        }
        assert_eq!(status, 200, "GET /v1/studies/{id}");
        tokio::time::sleep(READ_PAUSE).await;
    }
    latencies
}

fn gauge(metrics: &str, name: &str) -> u64 {
    metrics
        .lines()
        .find_map(|line| line.strip_prefix(name)?.trim().parse().ok())
        .unwrap_or_else(|| panic!("no {name} in /metrics"))
}

/// Seconds since 1970 of an RFC 3339 UTC timestamp as the store writes it
/// (`2026-10-01T09:30:00.150Z`).
fn seconds(value: &Value) -> f64 {
    let text = value
        .as_str()
        .unwrap_or_else(|| panic!("not a timestamp: {value}"));
    let field = |range: std::ops::Range<usize>| -> f64 {
        text[range]
            .parse()
            .unwrap_or_else(|_| panic!("not a timestamp: {text}"))
    };
    let days = days_from_civil(field(0..4) as i64, field(5..7) as i64, field(8..10) as i64);
    let (h, m) = (field(11..13), field(14..16));
    let s = field(17..text.len() - 1);
    days as f64 * 86_400.0 + h * 3600.0 + m * 60.0 + s
}

/// Days from 1970-01-01 to a Gregorian date (H. Hinnant's algorithm).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * (m + if m > 2 { -3 } else { 9 }) + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The cores and the load average now (the machine is shared: the figures depend on it).
fn machine() -> String {
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let load: Vec<&str> = load.split_whitespace().take(3).collect();
    format!("{cores} cores, load average {}", load.join(" "))
}

/// A `metrodyn` process of the release build; killed when dropped.
struct Node {
    child: Child,
    reader: Reader,
}

impl Node {
    /// Start `metrodyn <args>` on a free port of 127.0.0.1 and read the address it prints
    /// (a worker started this way serves its operations routes there).
    fn start(args: &[&str], database: &str) -> Node {
        let mut child = Command::new(env!("CARGO_BIN_EXE_metrodyn"))
            .args(args)
            .args(["--bind", "127.0.0.1:0", "--database", database])
            .args(if args[0] == "serve" {
                &["--max-queue", "1000000"][..]
            } else {
                &[]
            })
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start the release metrodyn");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("stdout"))
            .read_line(&mut line)
            .expect("read the address");
        let base = line
            .trim()
            .strip_prefix("listening on ")
            .unwrap_or_else(|| panic!("metrodyn {args:?} printed {line:?}"))
            .to_string();
        Node {
            child,
            reader: Reader::new(base),
        }
    }

    fn clone_client(&self) -> Reader {
        self.reader.clone()
    }

    async fn post(&self, path: &str, body: &Value) -> Value {
        let reply = self
            .reader
            .client
            .post(format!("{}{path}", self.reader.base))
            .header("content-type", "application/json")
            .body(body.to_string())
            .send()
            .await
            .expect("POST");
        assert_eq!(reply.status(), 202, "POST {path}");
        reply.json().await.expect("JSON")
    }

    async fn get_text(&self, path: &str) -> String {
        let url = format!("{}{path}", self.reader.base);
        let reply = self.reader.client.get(url).send().await.expect("GET");
        reply.text().await.expect("body")
    }

    async fn wait_final(&self, id: &str) -> Value {
        let url = format!("{}/v1/studies/{id}", self.reader.base);
        let start = Instant::now();
        loop {
            let reply = self.reader.client.get(&url).send().await.expect("GET");
            let study: Value = reply.json().await.expect("JSON");
            if !matches!(study["status"].as_str(), Some("queued" | "running")) {
                return study;
            }
            assert!(start.elapsed() < RUN_DEADLINE, "study {id} did not end");
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }
}

impl Drop for Node {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An HTTP client of one node (loopback only, never through a proxy).
#[derive(Clone)]
struct Reader {
    client: reqwest::Client,
    base: String,
}

impl Reader {
    fn new(base: String) -> Reader {
        metrodyn::notify::install_crypto();
        let client = reqwest::Client::builder()
            .no_proxy()
            .timeout(Duration::from_secs(60))
            .build()
            .expect("client");
        Reader { client, base }
    }

    async fn status(&self, id: &str) -> u16 {
        let url = format!("{}/v1/studies/{id}", self.base);
        let reply = self.client.get(url).send().await.expect("GET");
        let status = reply.status().as_u16();
        reply.bytes().await.expect("body");
        status
    }
}

/// A database of its own on the PostgreSQL server, dropped afterwards.
struct PgDatabase {
    server: String,
    name: String,
    url: String,
}

impl PgDatabase {
    fn create(server: &str) -> PgDatabase {
        let name = format!("metrodyn_bench_{}", uuid::Uuid::now_v7().simple());
        admin(server, format!("CREATE DATABASE {name}"));
        PgDatabase {
            server: server.to_string(),
            url: format!("{server}/{name}"),
            name,
        }
    }
}

impl Drop for PgDatabase {
    fn drop(&mut self) {
        admin(
            &self.server,
            format!("DROP DATABASE IF EXISTS {} WITH (FORCE)", self.name),
        );
    }
}
