//! A block of `metrodyn serve` and `metrodyn worker` lines on a `postgres://` database (the
//! several-node shape of docs/operations.md), run for real on a fresh database of the server
//! `METRODYN_TEST_POSTGRES` names: each line as written but for its database and its address
//! (a free port on loopback), then a study submitted to the HTTP node must be run by the
//! workers. Without that server the block is skipped, visibly, except in CI (`CI` set, as
//! `tests/service/skip.rs` reads it), where it fails.

use std::time::{Duration, Instant};

use serde_json::Value;

use crate::shell::{Server, Workspace, spawn_node, stdout};
use crate::skip;

#[path = "../service/pg_admin.rs"]
mod pg_admin;

const POSTGRES_VAR: &str = "METRODYN_TEST_POSTGRES";

/// Whether the line starts a node on PostgreSQL, which `run` starts for real.
pub fn is_node_on_postgres(words: &[&str]) -> bool {
    matches!(words, ["metrodyn", "serve" | "worker", ..])
        && words.iter().any(|w| w.starts_with("postgres://"))
}

/// A database of its own on the test server, dropped afterwards.
struct Database {
    server: String,
    name: String,
}

impl Drop for Database {
    fn drop(&mut self) {
        let drop = format!("DROP DATABASE IF EXISTS {} WITH (FORCE)", self.name);
        pg_admin::admin(&self.server, drop);
    }
}

pub fn run(nodes: &[Vec<String>], ws: &mut Workspace) -> Result<(), String> {
    let Some(server) = std::env::var(POSTGRES_VAR).ok().filter(|u| !u.is_empty()) else {
        if skip::in_ci() {
            return Err(format!(
                "{POSTGRES_VAR} is not set: CI runs this block on PostgreSQL"
            ));
        }
        skip::report_skipped(
            "the several-node example of the docs",
            &format!("{POSTGRES_VAR} is unset (a PostgreSQL server's URL runs it)"),
        );
        return Ok(());
    };
    let server = server.trim_end_matches('/').to_string();
    let name = format!("metrodyn_readme_{}", std::process::id());
    pg_admin::admin(&server, format!("CREATE DATABASE {name}"));
    let db = Database { server, name };
    let url = format!("{}/{}", db.server, db.name);
    let started: Vec<(String, Server)> = nodes
        .iter()
        .map(|words| {
            let args = localized(words, &url);
            let refs: Vec<&str> = args.iter().map(String::as_str).collect();
            (words[1].clone(), spawn_node(&refs, ws.dir()))
        })
        .collect();
    let api = started
        .iter()
        .find(|(role, _)| role == "serve")
        .ok_or("no `metrodyn serve` line: nothing to submit to")?;
    for (role, node) in &started {
        let ready = stdout(ws.bash(&format!("curl -s {}/readyz", node.addr)), "readyz");
        if !ready.contains("ready") {
            return Err(format!("the {role} node is not ready: {ready}"));
        }
    }
    a_study_runs(&api.1.addr, ws)
}

/// The words of the line with its database and address replaced, `metrodyn` dropped.
fn localized(words: &[String], url: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for w in &words[1..] {
        let replaced = match out.last().map(String::as_str) {
            Some("--database") => url.to_string(),
            Some("--bind") => "127.0.0.1:0".to_string(),
            _ => w.clone(),
        };
        out.push(replaced);
    }
    out
}

/// Submit a small study to the HTTP node and wait until the workers have run it.
fn a_study_runs(addr: &str, ws: &Workspace) -> Result<(), String> {
    let submit = format!(
        "curl -s -X POST {addr}/v1/studies -H 'Content-Type: application/json' \
         -d '{{\"speeds_kmh\":[60],\"method\":\"spectral\"}}'"
    );
    let study: Value = serde_json::from_str(&stdout(ws.bash(&submit), "submit")).unwrap();
    let id = study["id"]
        .as_str()
        .ok_or(format!("not submitted: {study}"))?;
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let body = stdout(ws.bash(&format!("curl -s {addr}/v1/studies/{id}")), "poll");
        let v: Value = serde_json::from_str(&body).unwrap_or(Value::Null);
        match v["status"].as_str() {
            Some("succeeded") => return Ok(()),
            Some("failed") | Some("cancelled") => return Err(format!("the study ended: {body}")),
            _ if Instant::now() > deadline => return Err(format!("no worker ran it: {body}")),
            _ => std::thread::sleep(Duration::from_millis(200)),
        }
    }
}
