//! The examples that use the clients: a `python` block runs with `python3`, a `js` block
//! (an ES module) with `node`; each must print the `text` block that follows it. A block that
//! imports a client needs it installed: the Python one by `python3 -m pip install
//! ./clients/python`, the TypeScript one by the root's `npm ci` (a workspace; the example's
//! directory is given a link to it). Without it the block fails in CI (`.ci/run` installs
//! both) and is skipped, visibly, otherwise (the rule of `tests/service/skip.rs`).

use crate::markdown::Block;
use crate::shell::{Workspace, stdout, tool_present};
use crate::{repo_file, session, skip};

/// How a kind of block runs: its interpreter, the file it is written to, the client it may
/// import and how to install that client.
struct Runner {
    program: &'static str,
    file: &'static str,
    client: &'static str,
    install: &'static str,
}

const PYTHON: Runner = Runner {
    program: "python3",
    file: "example.py",
    client: "metrodyn_client",
    install: "python3 -m pip install ./clients/python",
};

const NODE: Runner = Runner {
    program: "node",
    file: "example.mjs",
    client: "metrodyn-client",
    install: "npm ci (at the root of the clone)",
};

pub fn python(block: &Block, after: Option<&Block>, ws: &mut Workspace) -> Result<(), String> {
    run(&PYTHON, block, after, ws)
}

pub fn node(block: &Block, after: Option<&Block>, ws: &mut Workspace) -> Result<(), String> {
    link_typescript_client(ws);
    run(&NODE, block, after, ws)
}

fn run(r: &Runner, block: &Block, after: Option<&Block>, ws: &mut Workspace) -> Result<(), String> {
    tool_present(r.program);
    if block.body.contains(r.client) && !importable(r, ws) {
        let reason = format!("{} is not installed: {}", r.client, r.install);
        if skip::in_ci() {
            return Err(reason);
        }
        skip::report_skipped(&format!("a {} example of the docs", r.program), &reason);
        return Ok(());
    }
    let source = ws.localize(&block.body);
    std::fs::write(ws.file(r.file), source).unwrap();
    let what = format!("{} {}", r.program, r.file);
    let output = stdout(ws.run(r.program, &[r.file]), &what);
    let shown = after
        .filter(|b| b.kind == "text")
        .ok_or("an example must be followed by the text block of what it prints")?;
    let lines: Vec<String> = shown.body.lines().map(str::to_string).collect();
    session::shown_in(&lines, &output).map_err(|e| format!("{e}\nactual output:\n{output}"))
}

/// Whether the interpreter, in the example's directory, imports the client.
fn importable(r: &Runner, ws: &Workspace) -> bool {
    let probe = match r.program {
        "node" => format!("await import({:?})", r.client),
        _ => format!("import {}", r.client),
    };
    let args: &[&str] = match r.program {
        "node" => &["--input-type=module", "-e", &probe],
        _ => &["-c", &probe],
    };
    ws.run(r.program, args).status.success()
}

/// `node_modules/metrodyn-client` in the example's directory, a link to clients/typescript:
/// node follows it to the clone, where the root's `npm ci` put openapi-fetch.
fn link_typescript_client(ws: &Workspace) {
    let modules = ws.file("node_modules");
    let link = modules.join(NODE.client);
    if link.exists() {
        return;
    }
    std::fs::create_dir_all(&modules).unwrap();
    std::os::unix::fs::symlink(repo_file("clients/typescript"), link).unwrap();
}
