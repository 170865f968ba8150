//! What a newcomer reads first, checked against the code: the README's examples run as written
//! and show real output, and docs/reference-vehicle.md is the preset.
//!
//! - The study document in the README is `metrodyn run --print-defaults`, and runs.
//! - Every `metrodyn …` line of the README's command-line walk-through runs.
//! - The curl session is replayed against a real `metrodyn serve` with the real `curl` and
//!   `jq` (.ci/run installs them): each command's output must contain the README's lines in
//!   order (ids, timestamps and lengths masked; a line ending in ` …` is a prefix).
//! - The validation report in the README is what `metrodyn validate` prints, and passes.
//! - The subcommands and the plot names are listed.
//!
//! The generated parts (the study document, the validation report, docs/reference-vehicle.md)
//! are rewritten instead of compared when `UPDATE_DOCS=1` is set; the curl session is compared
//! only (a failure prints the actual output to paste).

use std::fmt::Write as _;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use clap::CommandFactory;
use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_metrodyn");

fn repo_file(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn read(path: &str) -> String {
    std::fs::read_to_string(repo_file(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn updating() -> bool {
    std::env::var_os("UPDATE_DOCS").is_some_and(|v| v == "1")
}

/// The body of the first fenced block after `marker`: its byte range in `text`.
fn block_after(text: &str, marker: &str) -> std::ops::Range<usize> {
    let at = text
        .find(marker)
        .unwrap_or_else(|| panic!("README has no {marker:?}"));
    let open = at + text[at..].find("```").expect("a fenced block follows");
    let start = open + text[open..].find('\n').expect("fence line ends") + 1;
    let end = start + text[start..].find("```").expect("the block is closed");
    start..end
}

/// Compare `want` with the block after `marker` in `path`, or rewrite it with UPDATE_DOCS=1.
fn generated_block(path: &str, marker: &str, want: &str) {
    let text = read(path);
    let range = block_after(&text, marker);
    if updating() {
        let mut new = text.clone();
        new.replace_range(range, want);
        std::fs::write(repo_file(path), new).unwrap();
        return;
    }
    assert!(
        text[range.clone()] == *want,
        "{path}, the block after {marker:?}, is stale (UPDATE_DOCS=1 cargo test --test readme \
         rewrites it):\n--- in {path}\n{}\n--- from the code\n{want}",
        &text[range]
    );
}

fn metrodyn(args: &[&str], dir: &Path) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("binary runs")
}

fn stdout(o: Output, what: &str) -> String {
    assert!(
        o.status.success(),
        "{what}: exit {:?}: {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

const STUDY_MARKER: &str = "## The study document";

#[test]
fn the_study_document_is_the_defaults_and_runs() {
    let dir = tempfile::tempdir().unwrap();
    let defaults = stdout(
        metrodyn(&["run", "--print-defaults"], dir.path()),
        "--print-defaults",
    );
    generated_block("README.md", STUDY_MARKER, &defaults);
    let readme = read("README.md");
    let doc = &readme[block_after(&readme, STUDY_MARKER)];
    std::fs::write(dir.path().join("study.json"), doc).unwrap();
    let result: Value = serde_json::from_str(&stdout(
        metrodyn(&["run", "study.json"], dir.path()),
        "run the README's study",
    ))
    .unwrap();
    assert_eq!(result["pieces"].as_array().unwrap().len(), 14);
    assert_eq!(result["partial"], false);
}

/// Split `metrodyn args… # comment` into its arguments and the file its stdout goes to.
fn command_line(line: &str) -> (Vec<&str>, Option<&str>) {
    let code = line.split(" #").next().unwrap().trim();
    let (code, redirect) = match code.split_once('>') {
        Some((c, file)) => (c.trim(), Some(file.trim())),
        None => (code, None),
    };
    let args = code.split_whitespace().skip(1).collect();
    (args, redirect)
}

#[test]
fn every_command_line_example_runs() {
    let readme = read("README.md");
    let block = &readme[block_after(&readme, "## The command line")];
    let dir = tempfile::tempdir().unwrap();
    let mut ran = Vec::new();
    for line in block.lines().filter(|l| l.starts_with("metrodyn ")) {
        let (args, redirect) = command_line(line);
        // Covered elsewhere in this file: `validate` prints the README's report,
        // `serve` answers the curl session.
        if matches!(args.first(), Some(&"validate") | Some(&"serve")) {
            ran.push(args[0].to_string());
            continue;
        }
        let out = stdout(metrodyn(&args, dir.path()), line);
        assert!(!out.is_empty(), "{line}: no output");
        if let Some(file) = redirect {
            std::fs::write(dir.path().join(file), &out).unwrap();
        }
        ran.push(args.join(" "));
    }
    for needed in [
        "--version",
        "run --print-defaults",
        "run study.json",
        "run study.json --csv",
        "modes study.json",
        "validate",
        "serve",
    ] {
        assert!(
            ran.iter().any(|r| r == needed),
            "not in the README: {needed}"
        );
    }
}

#[test]
fn the_subcommands_and_the_plots_are_listed() {
    let readme = read("README.md");
    for sub in metrodyn::cli::Cli::command().get_subcommands() {
        let name = sub.get_name();
        if name == "help" {
            continue;
        }
        assert!(
            readme.contains(&format!("metrodyn {name}")),
            "README does not show `metrodyn {name}`"
        );
    }
    for plot in metrodyn::report::all_plot_names() {
        assert!(
            readme.contains(&format!("`{plot}`")),
            "README does not list the plot `{plot}`"
        );
    }
}

#[test]
fn the_validation_report_is_what_validate_prints() {
    let dir = tempfile::tempdir().unwrap();
    let report = stdout(metrodyn(&["validate"], dir.path()), "validate");
    for heading in [
        "## Table 3",
        "claim of the paper",
        "## Sensitivity to α_1",
        "## Checks of docs/model.md §8",
    ] {
        assert!(report.contains(heading), "missing {heading}");
    }
    assert!(report.trim_end().ends_with(" 0 failed"), "{report}");
    generated_block("README.md", "-- validate` prints", &report);
}

// ---------------------------------------------------------------------------
// The curl session
// ---------------------------------------------------------------------------

struct Server {
    child: Child,
    addr: String,
    _dir: tempfile::TempDir,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve() -> Server {
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(BIN)
        .args([
            "serve",
            "--bind",
            "127.0.0.1:0",
            "--workers",
            "2",
            "--database",
        ])
        .arg(dir.path().join("readme.db"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("server starts");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let addr = line
        .trim()
        .strip_prefix("listening on http://")
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
        .to_string();
    Server {
        child,
        addr,
        _dir: dir,
    }
}

fn tool_present(tool: &str) {
    let found = Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        found,
        "the README's curl session needs `{tool}` (apt-get install curl jq; .ci/run does)"
    );
}

/// One `$ command` of the session and the lines the README shows after it.
struct Step {
    command: String,
    shown: Vec<String>,
}

fn session_steps(block: &str) -> Vec<Step> {
    let mut steps: Vec<Step> = Vec::new();
    for line in block.lines() {
        if let Some(command) = line.strip_prefix("$ ") {
            steps.push(Step {
                command: command.to_string(),
                shown: Vec::new(),
            });
        } else if let Some(step) = steps.last_mut() {
            step.shown.push(line.to_string());
        }
    }
    for step in &mut steps {
        while step.shown.last().is_some_and(|l| l.trim().is_empty()) {
            step.shown.pop();
        }
    }
    steps
}

/// `2026-12-12T07:40:14.443Z` (or a prefix of it down to the seconds) → `<time>`.
fn mask_times(line: &str) -> String {
    const SHAPE: &[u8] = b"dddd-dd-ddTdd:dd:dd";
    let b = line.as_bytes();
    let matches_at = |i: usize| {
        b.len() >= i + SHAPE.len()
            && SHAPE.iter().zip(&b[i..]).all(|(s, c)| match s {
                b'd' => c.is_ascii_digit(),
                other => other == c,
            })
    };
    let mut out = String::new();
    let mut i = 0;
    while i < b.len() {
        if matches_at(i) {
            i += SHAPE.len();
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'Z') {
                i += 1;
            }
            out.push_str("<time>");
        } else {
            let ch = line[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

fn mask(line: &str, id: &str) -> String {
    let line = mask_times(&line.replace(id, "<id>"));
    match line.split_once("content-length: ") {
        Some((head, _)) => format!("{head}content-length: <n>"),
        None => line,
    }
}

/// The README's lines must appear in the output in order; ` …` ends a prefix.
fn shown_in(shown: &[String], readme_id: &str, output: &str, id: &str) -> Result<(), String> {
    let actual: Vec<String> = output.lines().map(|l| mask(l, id)).collect();
    let mut next = 0;
    for want in shown {
        let want = mask(want, readme_id);
        let prefix = want.strip_suffix(" …");
        let found = actual[next..].iter().position(|got| match prefix {
            Some(p) => got.starts_with(p),
            None => *got == want,
        });
        match found {
            Some(k) => next += k + 1,
            None => return Err(format!("README line not in the output: {want}")),
        }
    }
    Ok(())
}

fn sh(command: &str) -> String {
    let o = Command::new("sh")
        .args(["-c", command])
        .output()
        .expect("sh runs");
    assert!(
        o.status.success(),
        "{command}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// Poll the study until it has ended (the README's "poll it"), bounded.
fn wait_for_end(addr: &str, id: &str) {
    let deadline = Instant::now() + Duration::from_secs(180);
    loop {
        let body = sh(&format!("curl -s {addr}/v1/studies/{id}"));
        let v: Value = serde_json::from_str(&body).unwrap_or(Value::Null);
        match v["status"].as_str() {
            Some("succeeded") => return,
            Some("failed") | Some("cancelled") => panic!("the study ended badly: {body}"),
            _ if Instant::now() > deadline => panic!("the study did not end: {body}"),
            _ => std::thread::sleep(Duration::from_millis(200)),
        }
    }
}

fn id_in_location(output: &str) -> Option<String> {
    output.lines().find_map(|l| {
        l.trim()
            .strip_prefix("location: /v1/studies/")
            .map(str::to_string)
    })
}

#[test]
fn the_curl_session_runs_as_shown() {
    tool_present("curl");
    tool_present("jq");
    let readme = read("README.md");
    let steps = session_steps(&readme[block_after(&readme, "## A session with curl")]);
    assert!(steps.len() >= 4, "the session has {} commands", steps.len());
    let readme_id = id_in_location(&steps[0].shown.join("\n")).expect("README shows a location");
    let server = serve();
    let mut id = String::new();
    let mut report = String::new();
    for (k, step) in steps.iter().enumerate() {
        let command = step
            .command
            .replace("localhost:8080", &server.addr)
            .replace(&readme_id, if id.is_empty() { &readme_id } else { &id });
        let output = sh(&command);
        if k == 0 {
            id = id_in_location(&output).unwrap_or_else(|| panic!("no location: {output}"));
            wait_for_end(&server.addr, &id);
        }
        if let Err(e) = shown_in(&step.shown, &readme_id, &output, &id) {
            let _ = writeln!(
                report,
                "$ {}\n{e}\nactual output:\n{output}\n",
                step.command
            );
        }
    }
    assert!(
        report.is_empty(),
        "the README's curl session differs:\n{report}"
    );
}

// ---------------------------------------------------------------------------
// docs/reference-vehicle.md
// ---------------------------------------------------------------------------

/// Symbol, meaning and unit of every parameter of the preset, in its order.
const PARAMETERS: &[(&str, &str, &str, &str)] = &[
    (
        "geometry.l",
        "l",
        "half the distance between the bogie pivots",
        "m",
    ),
    ("geometry.a", "a", "half the bogie wheelbase", "m"),
    (
        "geometry.b1",
        "b1",
        "half the lateral spacing of the axle-box sets",
        "m",
    ),
    (
        "geometry.b2",
        "b2",
        "half the lateral spacing of the central sets",
        "m",
    ),
    (
        "geometry.s",
        "s",
        "half the spacing of the wheel–rail contact points",
        "m",
    ),
    (
        "geometry.l_c",
        "l_c",
        "distance of each coupler from the car centre",
        "m",
    ),
    ("body.mass", "M", "body mass", "kg"),
    ("body.pitch_inertia", "J_by", "body pitch inertia", "kg·m²"),
    ("body.roll_inertia", "J_bx", "body roll inertia", "kg·m²"),
    ("bogie.mass", "m_t", "bogie mass (each)", "kg"),
    (
        "bogie.pitch_inertia",
        "J_ty",
        "bogie pitch inertia",
        "kg·m²",
    ),
    ("bogie.roll_inertia", "J_tx", "bogie roll inertia", "kg·m²"),
    ("wheelset.mass", "m_w", "wheelset mass (each)", "kg"),
    (
        "wheelset.roll_inertia",
        "J_wx",
        "wheelset roll inertia",
        "kg·m²",
    ),
    ("primary.k1", "k1", "stiffness of one axle-box set", "N/m"),
    ("primary.c1", "c1", "damping of one axle-box set", "N·s/m"),
    (
        "track_support.k3",
        "k3",
        "track and contact stiffness under one wheel",
        "N/m",
    ),
    (
        "track_support.c3",
        "c3",
        "track and contact damping under one wheel",
        "N·s/m",
    ),
    (
        "variants.spring.k2",
        "k2",
        "stiffness of one central set (spring variant)",
        "N/m",
    ),
    (
        "variants.spring.c2",
        "c2",
        "damping of one central set (spring variant)",
        "N·s/m",
    ),
    (
        "variants.electromechanical.k2",
        "k2",
        "spring of one absorber",
        "N/m",
    ),
    (
        "variants.electromechanical.c2",
        "c2",
        "parasitic damping of one absorber",
        "N·s/m",
    ),
    (
        "variants.electromechanical.k_e",
        "k_e",
        "machine constant",
        "V·s/m",
    ),
    (
        "variants.electromechanical.r_a",
        "R_a",
        "armature resistance",
        "Ω",
    ),
    (
        "variants.electromechanical.l_a",
        "L_a",
        "armature inductance",
        "H",
    ),
    (
        "variants.electromechanical.r_n",
        "R_n",
        "load resistance",
        "Ω",
    ),
];

/// The numeric parameters of the preset by dotted path.
fn numeric_leaves(v: &Value, path: &str, out: &mut Vec<String>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                if path.is_empty() && matches!(k.as_str(), "sources" | "fit") {
                    continue;
                }
                numeric_leaves(child, &p, out);
            }
        }
        Value::Number(_) => out.push(path.to_string()),
        _ => {}
    }
}

fn reference_vehicle_page(preset: &Value) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# The reference vehicle: metro car 81-717\n\n\
         <!-- Generated from src/sim/car/metro-81-717.json by tests/readme.rs; edit the preset and \
         run `UPDATE_DOCS=1 cargo test --test readme` rather than this page. -->\n\n\
         The preset `{}` is the car of the paper cited in [model.md](model.md), embedded in the \
         binary from `src/sim/car/metro-81-717.json`. A study uses it with `\"vehicle\": {{\"preset\": \
         \"{0}\"}}` and may override any value by its dotted path, e.g. `\"overrides\": \
         {{\"body.mass\": 30000}}` (docs/model.md §7).\n\n{}\n",
        preset["name"].as_str().unwrap(),
        preset["description"].as_str().unwrap()
    );
    let _ = writeln!(out, "## Parameters\n");
    let _ = writeln!(
        out,
        "| parameter | symbol | meaning | value | unit | source |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|");
    let mut leaves = Vec::new();
    numeric_leaves(preset, "", &mut leaves);
    let mut present: Vec<&str> = leaves.iter().map(String::as_str).collect();
    let mut documented: Vec<&str> = PARAMETERS.iter().map(|p| p.0).collect();
    present.sort_unstable();
    documented.sort_unstable();
    assert_eq!(
        present, documented,
        "the preset's parameters and the table of tests/readme.rs differ: give each a symbol, \
         a meaning and a unit"
    );
    for (path, symbol, meaning, unit) in PARAMETERS {
        let value = preset
            .pointer(&format!("/{}", path.replace('.', "/")))
            .unwrap();
        let source = preset["sources"][path]
            .as_str()
            .unwrap_or_else(|| panic!("the preset gives no source for {path}"));
        let _ = writeln!(
            out,
            "| `{path}` | {symbol} | {meaning} | {value} | {unit} | {source} |"
        );
    }
    let fit = &preset["fit"];
    let _ = writeln!(
        out,
        "\n## The fit to Table 3\n\n{}.\n\nNatural frequencies in Hz: the paper's Table 3, the \
         fitting program's own implementation of the model, and the difference. A unit test \
         (`src/sim/car/modal.rs`) keeps metrodyn's model within 5e-5 Hz of these values; \
         `metrodyn validate` prints metrodyn's beside the paper's.\n",
        fit["method"].as_str().unwrap()
    );
    let _ = writeln!(
        out,
        "| kind of motion | spring: paper | model | difference | electromechanical: paper | model | difference |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    let kinds = fit["table3_paper_hz"]["spring"].as_object().unwrap();
    for kind in kinds.keys() {
        let mut row = format!("| {kind} |");
        for variant in ["spring", "electromechanical"] {
            let at = |section: &str| fit[section][variant][kind].as_f64().unwrap();
            let _ = write!(
                row,
                " {} | {} | {:+.2} % |",
                at("table3_paper_hz"),
                at("model_hz"),
                at("residuals_percent")
            );
        }
        let _ = writeln!(out, "{row}");
    }
    out
}

#[test]
fn the_reference_vehicle_page_is_the_preset() {
    let preset: Value = serde_json::from_str(metrodyn::sim::car::vehicle::PRESET_81_717).unwrap();
    let want = reference_vehicle_page(&preset);
    let path = "docs/reference-vehicle.md";
    if updating() {
        std::fs::write(repo_file(path), &want).unwrap();
        return;
    }
    let have = read(path);
    assert!(
        have == want,
        "{path} is stale: UPDATE_DOCS=1 cargo test --test readme rewrites it from the preset"
    );
}
