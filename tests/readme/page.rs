//! One page's examples, run in order in one workspace, each block by its kind.

use crate::markdown::{Block, block_after, blocks};
use crate::shell::Workspace;
use crate::{VALIDATE_MARKER, clients, read, script, session};

/// Run every example of the page at `path` (relative to the repository); panics with every
/// difference found.
pub fn run_page(path: &str) {
    let text = read(path);
    let found = blocks(&text);
    let validate_report = text
        .contains(VALIDATE_MARKER)
        .then(|| block_after(&text, VALIDATE_MARKER));
    let mut ws = Workspace::new();
    let mut failures = String::new();
    for (k, block) in found.iter().enumerate() {
        let before = k.checked_sub(1).map(|j| &found[j]);
        let after = found.get(k + 1);
        let outcome = match block.kind.as_str() {
            "console" => session::run(&block.body, &mut ws),
            "sh" => script::run(&block.body, &mut ws),
            "json" => study_document(block, &ws),
            "python" => clients::python(block, after, &mut ws),
            "js" => clients::node(block, after, &mut ws),
            // Output: compared by the block before it, or the validation report, which
            // `the_validation_report_is_what_validate_prints` compares.
            "text" if before.is_some_and(|b| matches!(b.kind.as_str(), "python" | "js")) => Ok(()),
            "text" if validate_report.as_ref() == Some(&block.range) => Ok(()),
            "text" => Err("output of nothing that runs: no test checks it".into()),
            other => Err(format!("a block of kind {other:?}, which no test runs")),
        };
        if let Err(e) = outcome {
            failures += &format!("{path}:{}: a `{}` block:\n{e}\n\n", block.line, block.kind);
        }
    }
    failures += &crate::kept_outputs(path, ws.dir());
    assert!(failures.is_empty(), "{failures}");
}

/// A study document: `metrodyn modes` reads it with the same strict parser as `run` and the
/// service, and is cheap.
fn study_document(block: &Block, ws: &Workspace) -> Result<(), String> {
    let file = format!("study-at-line-{}.json", block.line);
    std::fs::write(ws.file(&file), &block.body).unwrap();
    let out = ws.run(crate::BIN, &["modes", &file, "--json"]);
    if out.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned())
    }
}
