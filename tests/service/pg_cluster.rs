//! A private PostgreSQL server for the tests that stop and restart it (`outage`): a cluster
//! made with `initdb` in a temporary directory, on a free port of 127.0.0.1, never the
//! machine's shared server (other tests use that one meanwhile). PostgreSQL refuses to run
//! as root, so when the tests do, every command runs as the `postgres` user, which owns the
//! directory. The server is stopped (immediately) when the value is dropped.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub struct PgCluster {
    /// Holds `data/` (the cluster, its socket and its log); removed on drop.
    dir: tempfile::TempDir,
    bin: PathBuf,
    port: u16,
}

impl PgCluster {
    /// A new cluster, started; `Err` says why there is none (no binaries, initdb failed).
    pub fn start() -> Result<PgCluster, String> {
        let bin = bin_dir().ok_or("no PostgreSQL server binaries (initdb, pg_ctl) found")?;
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let cluster = PgCluster {
            dir,
            bin,
            port: free_port()?,
        };
        std::fs::create_dir(cluster.data()).map_err(|e| e.to_string())?;
        if as_postgres() {
            let owned = Command::new("chown")
                .args(["-R", "postgres:postgres"])
                .arg(cluster.dir.path())
                .output();
            succeeded("chown", owned)?;
        }
        let data = cluster.data();
        let init = cluster.run(
            "initdb",
            &[
                "-D",
                path(&data),
                "-U",
                "postgres",
                "--auth=trust",
                "--no-sync",
            ],
        );
        succeeded("initdb", init)?;
        cluster.start_server()?;
        Ok(cluster)
    }

    /// The server's URL, without a database name (as `METRODYN_TEST_POSTGRES` is written).
    pub fn server(&self) -> String {
        format!("postgres://postgres@127.0.0.1:{}", self.port)
    }

    /// `pg_ctl stop -m <mode>` (`fast`: sessions are ended and the server shuts down cleanly;
    /// `immediate`: every process quits at once, as in a crash, and the next start recovers
    /// from the WAL), waiting until it is down.
    pub fn stop(&self, mode: &str) {
        let data = self.data();
        let stopped = self.run("pg_ctl", &["stop", "-w", "-D", path(&data), "-m", mode]);
        succeeded("pg_ctl stop", stopped).unwrap_or_else(|e| panic!("{e}"));
    }

    /// Start the server again, waiting until it accepts connections.
    pub fn start_again(&self) {
        self.start_server().unwrap_or_else(|e| panic!("{e}"));
    }

    fn start_server(&self) -> Result<(), String> {
        let data = self.data();
        let log = data.join("server.log");
        // fsync off: the machine does not crash, only the server, so the WAL in the page
        // cache survives an immediate stop, and the shared disk is spared.
        let options = format!(
            "-p {} -k {} -c listen_addresses=127.0.0.1 -c fsync=off",
            self.port,
            path(&data)
        );
        let started = self.run(
            "pg_ctl",
            &[
                "start",
                "-w",
                "-t",
                "60",
                "-D",
                path(&data),
                "-l",
                path(&log),
                "-o",
                &options,
            ],
        );
        succeeded("pg_ctl start", started).map_err(|e| {
            let log = std::fs::read_to_string(&log).unwrap_or_default();
            format!("{e}\n{log}")
        })
    }

    fn data(&self) -> PathBuf {
        self.dir.path().join("data")
    }

    /// Run one of the server's programs, as `postgres` when this process is root.
    fn run(&self, program: &str, args: &[&str]) -> std::io::Result<Output> {
        let program = self.bin.join(program);
        let mut command = if as_postgres() {
            let mut command = Command::new("runuser");
            command.args(["-u", "postgres", "--"]).arg(program);
            command
        } else {
            Command::new(program)
        };
        // The cluster's processes must not hold the test's pipes open.
        command
            .args(args)
            .stdin(std::process::Stdio::null())
            .output()
    }
}

impl Drop for PgCluster {
    fn drop(&mut self) {
        let data = self.data();
        let _ = self.run(
            "pg_ctl",
            &["stop", "-w", "-D", path(&data), "-m", "immediate"],
        );
    }
}

/// The directory of `initdb` and `pg_ctl`: `pg_config --bindir`, else the newest
/// `/usr/lib/postgresql/*/bin` (Debian keeps them off the `PATH`).
fn bin_dir() -> Option<PathBuf> {
    let has_initdb = |dir: &Path| dir.join("initdb").is_file() && dir.join("pg_ctl").is_file();
    let configured = Command::new("pg_config")
        .arg("--bindir")
        .output()
        .ok()
        .filter(|out| out.status.success())
        .map(|out| PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()));
    if let Some(dir) = configured.filter(|dir| has_initdb(dir)) {
        return Some(dir);
    }
    let mut versions: Vec<(u32, PathBuf)> = std::fs::read_dir("/usr/lib/postgresql")
        .ok()?
        .filter_map(|entry| {
            let entry = entry.ok()?;
            let version = entry.file_name().to_str()?.parse().ok()?;
            Some((version, entry.path().join("bin")))
        })
        .filter(|(_, dir)| has_initdb(dir))
        .collect();
    versions.sort();
    versions.pop().map(|(_, dir)| dir)
}

/// Whether the server's programs must run as `postgres`: this process is root.
fn as_postgres() -> bool {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata("/proc/self").is_ok_and(|m| m.uid() == 0)
}

fn free_port() -> Result<u16, String> {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").map_err(|e| e.to_string())?;
    Ok(listener.local_addr().map_err(|e| e.to_string())?.port())
}

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temporary path")
}

fn succeeded(what: &str, output: std::io::Result<Output>) -> Result<(), String> {
    let output = output.map_err(|e| format!("{what}: {e}"))?;
    if output.status.success() {
        return Ok(());
    }
    Err(format!(
        "{what} failed ({}): {}{}",
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    ))
}
