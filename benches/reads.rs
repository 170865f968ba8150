//! Reads of a finished default study on loopback (issue 9): GET power, results and report,
//! each beside GET /healthz (the cheapest route: the HTTP round trip itself) in the same run.
//! Run with `cargo bench --bench reads`.
//!
//! The service runs in-process on SQLite in a temporary directory; the study is posted once,
//! before the benchmarks, and every figure a read serves was stored when it finished.

use std::sync::OnceLock;
use std::time::Duration;

use metrodyn::server::{ServerConfig, run};
use metrodyn::worker::{WorkerConfig, sim_runner};
use tokio::runtime::Runtime;

fn main() {
    divan::main();
}

/// The running service, its runtime, a client and the finished study's id.
struct Fixture {
    runtime: Runtime,
    client: reqwest::Client,
    base: String,
    study: String,
    _dir: tempfile::TempDir,
}

fn fixture() -> &'static Fixture {
    static FIXTURE: OnceLock<Fixture> = OnceLock::new();
    FIXTURE.get_or_init(start)
}

fn start() -> Fixture {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("bench.db");
    let config = ServerConfig {
        database: path.to_str().expect("UTF-8 path").parse().expect("a path"),
        api: Default::default(),
        worker: WorkerConfig::default(),
        // Open, as the README's loopback service is: no key exists.
        insecure_open: false,
        metrics_bind: None,
        webhooks: Default::default(),
        retention: None,
    };
    // The server on its own thread and runtime, as in production (and as the service tests
    // run it): its future holds database connections that are not `Send` across awaits.
    let (addr_tx, addr_rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let runtime = Runtime::new().expect("runtime");
        runtime.block_on(async move {
            let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
                .await
                .expect("bind");
            addr_tx
                .send(listener.local_addr().expect("address"))
                .expect("send");
            run(config, sim_runner(), listener, std::future::pending())
                .await
                .expect("server")
        })
    });
    let base = format!("http://{}", addr_rx.recv().expect("the server's address"));
    let runtime = Runtime::new().expect("runtime");
    metrodyn::notify::install_crypto();
    let client = reqwest::Client::builder()
        .no_proxy()
        .build()
        .expect("client");
    let study = runtime.block_on(finished_default_study(&client, &base));
    Fixture {
        runtime,
        client,
        base,
        study,
        _dir: dir,
    }
}

async fn finished_default_study(client: &reqwest::Client, base: &str) -> String {
    let posted: serde_json::Value = client
        .post(format!("{base}/v1/studies"))
        .header("content-type", "application/json")
        .body("{}")
        .send()
        .await
        .expect("submit")
        .json()
        .await
        .expect("JSON");
    let id = posted["id"].as_str().expect("an id").to_string();
    for _ in 0..1200 {
        let study: serde_json::Value = client
            .get(format!("{base}/v1/studies/{id}"))
            .send()
            .await
            .expect("status")
            .json()
            .await
            .expect("JSON");
        if study["status"] == "succeeded" {
            return id;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    panic!("the default study did not finish in 2 minutes");
}

fn get(path: &str) {
    let f = fixture();
    let url = format!("{}{}", f.base, path.replace("{id}", &f.study));
    let body = f.runtime.block_on(async {
        let response = f.client.get(&url).send().await.expect("GET");
        assert!(
            response.status().is_success(),
            "{url}: {}",
            response.status()
        );
        response.bytes().await.expect("body")
    });
    divan::black_box(body);
}

/// Baseline: the HTTP round trip of the cheapest route.
#[divan::bench]
fn healthz() {
    get("/healthz");
}

#[divan::bench]
fn power() {
    get("/v1/studies/{id}/power");
}

#[divan::bench]
fn results() {
    get("/v1/studies/{id}/results");
}

#[divan::bench]
fn report() {
    get("/v1/studies/{id}/report");
}
