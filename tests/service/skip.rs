//! What a test does when a server it needs is missing: fail in CI, otherwise say it was skipped
//! where a plain `cargo test` run shows it. No dependency on either test binary's helpers, so
//! that `tests/service` and `tests/readme` (which includes this file by path) decide alike.

use std::io::Write;

/// `CI` set to anything but empty, `0` or `false` (GitHub, GitLab and most others set `true`).
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !matches!(v.trim(), "" | "0" | "false"))
}

/// Writes `SKIPPED <test>: <reason>` to the process's standard error itself: the harness
/// captures `eprint!` of a passing test (shown only with `--nocapture`), not a write to
/// `std::io::stderr()`. One write of the whole line, so that parallel tests do not interleave.
pub fn report_skipped(test: &str, reason: &str) {
    let line = format!("SKIPPED {test}: {reason}\n");
    let _ = std::io::stderr().write_all(line.as_bytes());
}
