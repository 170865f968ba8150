//! The whole suite on PostgreSQL: this binary runs itself again with
//! `METRODYN_TEST_BACKEND=postgres`, so that every test of every module (one suite, not a
//! copy) also runs against the server `METRODYN_TEST_POSTGRES` names, each on a fresh
//! database. Where no server answers, the pass fails in CI and is skipped elsewhere, with a
//! `SKIPPED` line that counts the tests it did not run (see `postgres`).

use std::process::Command;
use std::time::Instant;

use crate::postgres::{answering_server, skip_or_fail};
use crate::support::{BACKEND_VAR, Backend, POSTGRES_VAR};

#[test]
fn the_suite_passes_on_postgresql() {
    if Backend::current() == Backend::Postgres {
        return; // this is the nested run
    }
    let server = match answering_server() {
        Ok(server) => server,
        Err(reason) => {
            let what = format!("the PostgreSQL pass, {} tests", pass_size());
            return skip_or_fail(&what, &reason);
        }
    };
    let started = Instant::now();
    let run = nested_pass(&server)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run the suite on PostgreSQL");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        run.status.success(),
        "the suite failed on PostgreSQL ({server}):\n{stdout}\n{stderr}"
    );
    let summary = stdout.lines().rev().find(|l| l.starts_with("test result"));
    println!(
        "PostgreSQL ({server}), {:.0} s: {}",
        started.elapsed().as_secs_f64(),
        summary.unwrap_or("(no summary)")
    );
}

/// This binary on PostgreSQL, without this module (the nested run would start another).
fn nested_pass(server: &str) -> Command {
    let mut command = Command::new(std::env::current_exe().expect("the test binary"));
    command
        .args(["--skip", "backends::"])
        .env(BACKEND_VAR, "postgres")
        .env(POSTGRES_VAR, server);
    command
}

/// How many tests the PostgreSQL pass holds, from the harness's `--list` (which runs none).
fn pass_size() -> usize {
    let list = nested_pass("unused")
        .arg("--list")
        .output()
        .expect("list the suite");
    String::from_utf8_lossy(&list.stdout)
        .lines()
        .filter(|l| l.ends_with(": test"))
        .count()
}
