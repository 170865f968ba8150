//! Whether this run has a PostgreSQL server, and what a test that needs one does without it.
//!
//! The server is the one `METRODYN_TEST_POSTGRES` names (e.g.
//! `postgres://postgres@127.0.0.1:5432`) and no other: the tests create and drop databases on
//! it, which they do only where someone asked them to. A server answering on the default
//! address while the variable is unset is therefore not used; the skip notice says that it is
//! there and how to use it.
//!
//! Without a server that answers, a test that needs one ([`skip_or_fail`]):
//! - **fails when `CI` is set** (to anything but empty, `0` or `false`): CI always has
//!   PostgreSQL (`.ci/run` starts it and exports the variable), so a missing server there is
//!   a broken pipeline, never a pass;
//! - **elsewhere passes as skipped, visibly**: it writes `SKIPPED <test>: <reason>` to the
//!   process's standard error itself. The test harness captures what a passing test prints
//!   with `print!`/`eprint!`, and shows it only with `--nocapture`; a write to
//!   `std::io::stderr()` is not captured, so the line shows in a plain `cargo test` run, next
//!   to the `ok` that would otherwise be all one saw.
//!
//! A named server that does not answer is treated the same way (a skip outside CI, a failure
//! in it), so that a laptop whose PostgreSQL is stopped still runs the rest of the suite.

use std::time::Duration;

use crate::pg_admin::on_own_runtime;
use crate::skip::{in_ci, report_skipped};
use crate::support::{POSTGRES_VAR, postgres_server};

/// The address a local PostgreSQL listens on by default; only mentioned, never used.
const DEFAULT_ADDRESS: &str = "127.0.0.1:5432";

/// The named server, if it answers; otherwise why there is none.
pub fn answering_server() -> Result<String, String> {
    let Some(server) = postgres_server() else {
        let hint = if answers(DEFAULT_ADDRESS) {
            format!(
                "a server answers on {DEFAULT_ADDRESS}: \
                 {POSTGRES_VAR}=postgres://postgres@{DEFAULT_ADDRESS} runs it there"
            )
        } else {
            "set it to a server's URL to run it".to_string()
        };
        return Err(format!("{POSTGRES_VAR} is unset ({hint})"));
    };
    match connect(&server) {
        Ok(()) => Ok(server),
        Err(e) => Err(format!("no PostgreSQL answers at {server} ({e})")),
    }
}

/// For a test that cannot run for `reason`: panic when `CI` is set, otherwise write the
/// `SKIPPED` line (uncaptured, see the module documentation) and return, so the test passes.
pub fn skip_or_fail(what: &str, reason: &str) {
    let test = current_test(what);
    if in_ci() {
        panic!("{test} needs PostgreSQL, which CI always has: {reason}");
    }
    report_skipped(&test, reason);
}

/// The test's path, which the harness gives the thread it runs on; `what` where it runs on
/// the main thread (`--test-threads 1`).
fn current_test(what: &str) -> String {
    match std::thread::current().name() {
        Some(name) if name != "main" => format!("{name} ({what})"),
        _ => what.to_string(),
    }
}

fn answers(address: &str) -> bool {
    let address = address.parse().expect("a socket address");
    std::net::TcpStream::connect_timeout(&address, Duration::from_millis(300)).is_ok()
}

/// Open and close a connection to the server's `postgres` database, within 10 s.
fn connect(server: &str) -> Result<(), String> {
    use sqlx::Connection;
    let url = format!("{server}/postgres");
    on_own_runtime(async move {
        let attempt =
            tokio::time::timeout(Duration::from_secs(10), sqlx::PgConnection::connect(&url));
        match attempt.await {
            Ok(Ok(conn)) => {
                let _ = conn.close().await;
                Ok(())
            }
            Ok(Err(e)) => Err(e.to_string()),
            Err(_) => Err("no answer within 10 s".to_string()),
        }
    })
}
