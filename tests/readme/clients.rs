//! The examples that use the clients: a `python` block runs with the Python of the tests'
//! virtual environment, a `js` block (an ES module) with `node`; each must print the `text`
//! block that follows it. Both clients are there without any set-up by hand (`provision.rs`):
//! the virtual environment holds `./clients/python` and `standardwebhooks` at the pins of
//! `tests/requirements.txt`, as a reader's `.venv` made by the page's `pip install` holds
//! them; the example's directory is given `node_modules/metrodyn-client`, a link to the
//! TypeScript client installed with its locked npm dependencies.

use crate::markdown::Block;
use crate::shell::{Workspace, stdout, tool_present};
use crate::{provision, session};

pub fn python(block: &Block, after: Option<&Block>, ws: &mut Workspace) -> Result<(), String> {
    let python = provision::python().to_str().unwrap();
    run(python, "example.py", block, after, ws)
}

pub fn node(block: &Block, after: Option<&Block>, ws: &mut Workspace) -> Result<(), String> {
    tool_present("node");
    link_typescript_client(ws);
    run("node", "example.mjs", block, after, ws)
}

fn run(
    program: &str,
    file: &str,
    block: &Block,
    after: Option<&Block>,
    ws: &mut Workspace,
) -> Result<(), String> {
    let source = ws.localize(&block.body);
    std::fs::write(ws.file(file), source).unwrap();
    let output = stdout(ws.run(program, &[file]), &format!("{program} {file}"));
    let shown = after
        .filter(|b| b.kind == "text")
        .ok_or("an example must be followed by the text block of what it prints")?;
    let lines: Vec<String> = shown.body.lines().map(str::to_string).collect();
    session::shown_in(&lines, &output).map_err(|e| format!("{e}\nactual output:\n{output}"))
}

/// `node_modules/metrodyn-client` in the example's directory, a link to the installed client:
/// node resolves the link to where it points, beside its dependencies.
fn link_typescript_client(ws: &Workspace) {
    let modules = ws.file("node_modules");
    let link = modules.join("metrodyn-client");
    if link.exists() {
        return;
    }
    std::fs::create_dir_all(&modules).unwrap();
    std::os::unix::fs::symlink(provision::typescript_client(), link).unwrap();
}
