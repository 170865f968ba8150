//! Where a page's examples run: a working directory with `metrodyn` on the PATH, a shell whose
//! exported variables carry from one command to the next, and a `metrodyn serve` started when
//! the page first names `localhost:8080`.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

use crate::BIN;

/// The page's address in the examples; the test's server answers there instead.
pub const DOC_ADDR: &str = "localhost:8080";

pub struct Server {
    child: Child,
    pub addr: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One page's directory, shell state and server.
pub struct Workspace {
    dir: tempfile::TempDir,
    path: String,
    server: Option<Server>,
}

impl Workspace {
    pub fn new() -> Workspace {
        let dir = tempfile::tempdir().unwrap();
        let bin = dir.path().join(".bin");
        std::fs::create_dir(&bin).unwrap();
        std::os::unix::fs::symlink(BIN, bin.join("metrodyn")).unwrap();
        let path = format!(
            "{}:{}",
            bin.display(),
            std::env::var("PATH").unwrap_or_default()
        );
        Workspace {
            dir,
            path,
            server: None,
        }
    }

    pub fn dir(&self) -> &Path {
        self.dir.path()
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// `text` with the page's address replaced by the server's (started on first use).
    pub fn localize(&mut self, text: &str) -> String {
        if !text.contains(DOC_ADDR) {
            return text.to_string();
        }
        let addr = self.server_addr().to_string();
        text.replace(DOC_ADDR, &addr)
    }

    pub fn server_addr(&mut self) -> &str {
        if self.server.is_none() {
            self.server = Some(serve(self.dir.path()));
        }
        &self.server.as_ref().unwrap().addr
    }

    /// Run `body` with bash in the directory, after the variables earlier commands exported,
    /// and keep the ones it exports for the next.
    pub fn bash(&self, body: &str) -> Output {
        let script = format!(
            "if [ -f .doc-env ]; then . ./.doc-env; fi\n{body}\nstatus=$?\n\
             export -p > .doc-env\nexit $status\n"
        );
        Command::new("bash")
            .args(["-c", &script])
            .current_dir(self.dir.path())
            .env("PATH", &self.path)
            .stdin(Stdio::null())
            .output()
            .expect("bash runs")
    }

    /// Run a program (python3, metrodyn) in the directory.
    pub fn run(&self, program: &str, args: &[&str]) -> Output {
        Command::new(program)
            .args(args)
            .current_dir(self.dir.path())
            .env("PATH", &self.path)
            .stdin(Stdio::null())
            .output()
            .unwrap_or_else(|e| panic!("{program} runs: {e}"))
    }
}

/// `metrodyn serve` on a free port with its database `metrodyn.db` in `dir`: the default
/// database of `metrodyn keys`, so that a page's keys are the server's.
fn serve(dir: &Path) -> Server {
    let args = ["serve", "--bind", "127.0.0.1:0", "--workers", "2"];
    spawn_node(&[&args[..], &["--database", "metrodyn.db"]].concat(), dir)
}

/// A `metrodyn serve` or `metrodyn worker --bind` process, once it says where it listens;
/// killed when dropped.
pub fn spawn_node(args: &[&str], dir: &Path) -> Server {
    let mut child = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("the node starts");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let addr = line
        .trim()
        .strip_prefix("listening on http://")
        .unwrap_or_else(|| panic!("metrodyn {args:?}: unexpected first line {line:?}"))
        .to_string();
    Server { child, addr }
}

/// The tools the examples call besides metrodyn (.ci/run installs them).
pub fn tool_present(tool: &str) {
    let found = Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        found,
        "the examples need `{tool}` (apt-get install curl jq python3; .ci/run has them)"
    );
}

/// Standard output of a command that must succeed.
pub fn stdout(o: Output, what: &str) -> String {
    assert!(
        o.status.success(),
        "{what}: exit {:?}\n--- stdout\n{}\n--- stderr\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}
