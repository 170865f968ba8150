//! What the tests need beyond Rust, Python 3 and Node, made by the tests themselves, so that
//! `cargo test` passes on a fresh clone with nothing installed by hand:
//!
//! - a virtual environment with the Python client (`./clients/python`) and `standardwebhooks`,
//!   its packages exactly those of `tests/requirements.txt` (pinned, hashes required);
//! - the TypeScript client with its npm dependencies at the versions and integrity hashes of
//!   the root `package-lock.json` (`npm ci` into a directory of its own: the root's
//!   `node_modules` is neither needed nor touched).
//!
//! Each lives in `target/tmp/` (cargo's `CARGO_TARGET_TMPDIR`) in a directory named by a
//! digest of what it is made from (the pins, the client's files, the interpreter), so that a
//! change of any of them makes a new one and an unchanged one is reused across runs. It is
//! built in a scratch directory and renamed into place, which is atomic: test binaries that
//! race (the service and readme suites, or two `cargo test` at once) each build one, the first
//! rename wins and the others use it. (A virtual environment survives the move: only its
//! `bin/python` is used, never the scripts beside it, whose `#!` lines name the scratch
//! path.) Within a process, the first test that needs one builds it and the others wait
//! (`OnceLock`). A failure to make one (no network to PyPI or npm, no `venv` module) fails
//! every test that needs it with the failing command's output, tried once per process.
//!
//! Shared with `tests/service` (the webhook signature verified by `standardwebhooks`), which
//! includes this file by its path.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use sha2::{Digest, Sha256};

const REPO: &str = env!("CARGO_MANIFEST_DIR");
const REQUIREMENTS: &str = "tests/requirements.txt";
/// Where cargo lets integration tests keep files between runs (`target/tmp`).
const KEEP: &str = env!("CARGO_TARGET_TMPDIR");

/// The interpreter of the tests' virtual environment, made on first use.
pub fn python() -> &'static Path {
    static PYTHON: Made = OnceLock::new();
    once(&PYTHON, || {
        provisioned("python", &python_inputs(), make_venv).join("bin/python")
    })
}

/// The TypeScript client installed as a package (`node_modules/metrodyn-client`) beside its
/// dependencies, made on first use: a link to it lets an example import `metrodyn-client`.
pub fn typescript_client() -> &'static Path {
    static CLIENT: Made = OnceLock::new();
    once(&CLIENT, || {
        provisioned("node", &node_inputs(), make_node_modules).join("node_modules/metrodyn-client")
    })
}

/// What a process made, or why it could not.
type Made = OnceLock<Result<PathBuf, String>>;

/// `make` run once per process. A failure (a panic: no network, no `venv`) is kept and
/// repeated to every later caller, so that the tests that need it do not each retry a
/// download that failed.
fn once(made: &'static Made, make: fn() -> PathBuf) -> &'static Path {
    let made = made.get_or_init(|| {
        std::panic::catch_unwind(make).map_err(|e| {
            e.downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default()
        })
    });
    match made {
        Ok(path) => path,
        Err(why) => panic!("the tests could not make what they need: {why}"),
    }
}

/// The directory `test-<kind>-<digest of inputs>` of `target/tmp`, built by `build` if it is
/// not there yet.
fn provisioned(kind: &str, inputs: &[u8], build: fn(&Path)) -> PathBuf {
    let keep = Path::new(KEEP);
    let digest: String = Sha256::digest(inputs)[..8]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let name = format!("test-{kind}-{digest}");
    let dir = keep.join(&name);
    if dir.exists() {
        return dir;
    }
    let scratch = keep.join(format!(".{name}.{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    if let Err(failure) = std::panic::catch_unwind(|| build(&scratch)) {
        let _ = std::fs::remove_dir_all(&scratch);
        std::panic::resume_unwind(failure);
    }
    // A directory is renamed onto a path only if nothing (or an empty directory) is there:
    // when another process renamed its copy first, ours goes.
    if let Err(e) = std::fs::rename(&scratch, &dir) {
        let _ = std::fs::remove_dir_all(&scratch);
        assert!(dir.exists(), "{}: {e}", dir.display());
    }
    prune(keep, kind, &name);
    dir
}

/// Remove what earlier inputs made (`test-<kind>-*` but `keep`) and the scratch directories
/// of processes that are gone (killed while building).
fn prune(dir: &Path, kind: &str, keep: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let stale = match name.strip_prefix('.') {
            Some(scratch) => scratch.starts_with(&format!("test-{kind}-")) && !alive(scratch),
            None => name.starts_with(&format!("test-{kind}-")) && name != keep,
        };
        if stale {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// Whether the process whose id ends a scratch directory's name still runs.
fn alive(scratch: &str) -> bool {
    let pid = scratch.rsplit('.').next().unwrap_or("");
    pid.parse::<u32>().is_err() || Path::new("/proc").join(pid).exists()
}

/// Run a command of the provisioning; panics with its output if it fails.
fn must(command: &mut Command, what: &str) {
    let out = command.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(
        out.status.success(),
        "{what}: {}\n--- stdout\n{}\n--- stderr\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

// ---------------------------------------------------------------------------
// Python
// ---------------------------------------------------------------------------

/// The pins, the client's package (its metadata and code) and the interpreter.
fn python_inputs() -> Vec<u8> {
    let mut inputs = read(REQUIREMENTS);
    for file in ["clients/python/pyproject.toml", "clients/python/README.md"] {
        inputs.extend(read(file));
    }
    for file in files_under(&Path::new(REPO).join("clients/python/metrodyn_client")) {
        let relative = file.strip_prefix(REPO).unwrap_or(&file);
        inputs.extend(relative.to_string_lossy().as_bytes());
        inputs.extend(std::fs::read(&file).unwrap());
    }
    let interpreter = Command::new("python3")
        .args(["-c", "import sys; print(sys.version, sys.executable)"])
        .output()
        .expect("the tests need python3 (3.11 or later, with its venv module)");
    inputs.extend(interpreter.stdout);
    inputs
}

/// `python3 -m venv`, then the pinned packages (nothing else: `--no-deps`, every hash
/// checked), then the client from `./clients/python`, built by the pinned poetry-core (no
/// build isolation, no index: nothing unpinned comes in), then `pip check`: the pins satisfy
/// what the client declares.
fn make_venv(dir: &Path) {
    must(
        Command::new("python3").args(["-m", "venv"]).arg(dir),
        "python3 -m venv (on Debian and Ubuntu: apt-get install python3-venv)",
    );
    let pip = |args: &[&str], what: &str| {
        must(
            Command::new(dir.join("bin/python"))
                .args(["-m", "pip"])
                .args(args)
                .args(["--disable-pip-version-check", "--no-input", "--quiet"])
                .current_dir(REPO),
            what,
        )
    };
    let requirements = ["--require-hashes", "--no-deps", "-r", REQUIREMENTS];
    pip(
        &[&["install"], &requirements[..]].concat(),
        "pip install -r tests/requirements.txt (from PyPI)",
    );
    let client = ["--no-deps", "--no-build-isolation", "--no-index"];
    pip(
        &[&["install"], &client[..], &["./clients/python"]].concat(),
        "pip install ./clients/python",
    );
    pip(&["check"], "pip check");
}

// ---------------------------------------------------------------------------
// Node
// ---------------------------------------------------------------------------

/// The files of the TypeScript client that its package ships (`files`) and its manifest.
fn typescript_files() -> Vec<String> {
    let manifest = json(&read("clients/typescript/package.json"));
    let mut files = vec!["package.json".to_string()];
    for file in manifest["files"].as_array().expect("files in package.json") {
        files.push(file.as_str().unwrap().to_string());
    }
    files
}

/// The client's dependencies and theirs, as the root lock pins them: `(path, entry)` pairs
/// of its `packages`.
fn locked_dependencies() -> Vec<(String, serde_json::Value)> {
    let lock = json(&read("package-lock.json"));
    let manifest = json(&read("clients/typescript/package.json"));
    let mut wanted: Vec<String> = names(&manifest["dependencies"]);
    let mut found: Vec<(String, serde_json::Value)> = Vec::new();
    while let Some(name) = wanted.pop() {
        let path = format!("node_modules/{name}");
        if found.iter().any(|(p, _)| *p == path) {
            continue;
        }
        let entry = lock["packages"][&path].clone();
        assert!(
            entry.is_object(),
            "package-lock.json has no {path}: run npm install"
        );
        wanted.extend(names(&entry["dependencies"]));
        found.push((path, entry));
    }
    found.sort_by(|a, b| a.0.cmp(&b.0));
    found
}

fn node_inputs() -> Vec<u8> {
    let mut inputs = Vec::new();
    for (path, entry) in locked_dependencies() {
        inputs.extend(format!("{path} {entry}\n").into_bytes());
    }
    for file in typescript_files() {
        inputs.extend(file.as_bytes());
        inputs.extend(read(&format!("clients/typescript/{file}")));
    }
    inputs
}

/// A project whose lock is the root lock's entries for the client's dependencies, installed
/// by `npm ci` (which checks each package against its integrity hash; no install script
/// runs), and the client's shipped files as `node_modules/metrodyn-client`.
fn make_node_modules(dir: &Path) {
    let manifest = json(&read("clients/typescript/package.json"));
    let project = serde_json::json!({
        "name": "metrodyn-test-examples",
        "private": true,
        "dependencies": manifest["dependencies"],
    });
    let mut packages = serde_json::Map::new();
    packages.insert("".into(), project.clone());
    for (path, entry) in locked_dependencies() {
        packages.insert(path, entry);
    }
    let lock = serde_json::json!({
        "name": "metrodyn-test-examples",
        "lockfileVersion": 3,
        "requires": true,
        "packages": packages,
    });
    std::fs::write(dir.join("package.json"), project.to_string()).unwrap();
    std::fs::write(dir.join("package-lock.json"), lock.to_string()).unwrap();
    must(
        Command::new("npm")
            .args([
                "ci",
                "--no-audit",
                "--no-fund",
                "--ignore-scripts",
                "--loglevel=error",
            ])
            .current_dir(dir),
        "npm ci of the TypeScript client's dependencies (from npm)",
    );
    let client = dir.join("node_modules/metrodyn-client");
    std::fs::create_dir_all(&client).unwrap();
    for file in typescript_files() {
        std::fs::write(
            client.join(&file),
            read(&format!("clients/typescript/{file}")),
        )
        .unwrap();
    }
}

// ---------------------------------------------------------------------------

fn read(path: &str) -> Vec<u8> {
    std::fs::read(Path::new(REPO).join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn json(bytes: &[u8]) -> serde_json::Value {
    serde_json::from_slice(bytes).unwrap()
}

fn names(map: &serde_json::Value) -> Vec<String> {
    map.as_object()
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default()
}

/// The files under `dir`, sorted, without Python's caches.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut dirs = vec![dir.to_path_buf()];
    while let Some(d) = dirs.pop() {
        for entry in std::fs::read_dir(&d).unwrap().flatten() {
            let path = entry.path();
            if path.file_name().is_some_and(|n| n == "__pycache__") {
                continue;
            }
            if path.is_dir() {
                dirs.push(path);
            } else {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}
