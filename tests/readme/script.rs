//! An `sh` block: a script that must succeed. A line that would start a long-running server,
//! a benchmark, a container or the test suite itself, or install a client into a reader's
//! virtual environment, is checked instead of run: its arguments parse as `metrodyn`'s, and
//! the benchmark, test, file, package or service it names exists. Servers
//! and workers on PostgreSQL are then started for real (`cluster.rs`).

use clap::Parser;

use crate::cluster;
use crate::shell::{Workspace, stdout};
use crate::{read, repo_file};

/// Run the block: check the lines that are not run, then run the rest as one script.
pub fn run(block: &str, ws: &mut Workspace) -> Result<(), String> {
    let (script, checked) = split(block);
    for line in &checked {
        check(line).map_err(|e| format!("{line}\n{e}"))?;
    }
    let nodes: Vec<Vec<String>> = checked
        .iter()
        .map(|line| words(line))
        .filter(|w| cluster::is_node_on_postgres(w))
        .map(|w| w.iter().map(|s| s.to_string()).collect())
        .collect();
    if !nodes.is_empty() {
        cluster::run(&nodes, ws)?;
    }
    // curl --fail-with-body: an HTTP error fails the script as a shell error would.
    let body = format!(
        "set -euo pipefail\ncurl() {{ command curl --fail-with-body \"$@\"; }}\n{}",
        ws.localize(&script)
    );
    stdout(ws.bash(&body), &format!("the script\n{block}"));
    Ok(())
}

/// The script with the checked lines replaced by `:` (one per line, so that line numbers in
/// bash's messages stay the page's), and those lines, continuations joined.
pub fn split(block: &str) -> (String, Vec<String>) {
    let mut script = String::new();
    let mut checked = Vec::new();
    let mut heredoc: Option<String> = None;
    let mut pending: Vec<&str> = Vec::new();
    for line in block.lines() {
        if let Some(end) = &heredoc {
            if line.trim() == end {
                heredoc = None;
            }
            script += line;
            script += "\n";
            continue;
        }
        pending.push(line);
        if line.ends_with('\\') {
            continue;
        }
        let logical = pending
            .iter()
            .map(|l| l.trim_end_matches('\\').trim())
            .collect::<Vec<_>>()
            .join(" ");
        heredoc = heredoc_end(&logical);
        if is_checked(&logical) {
            checked.push(logical);
            script += &":\n".repeat(pending.len());
        } else {
            for l in &pending {
                script += l;
                script += "\n";
            }
        }
        pending.clear();
    }
    (script, checked)
}

/// The word that ends a heredoc this line opens (`<<'JSON'`, `<<JSON`).
fn heredoc_end(line: &str) -> Option<String> {
    let rest = line.split_once("<<")?.1.trim_start_matches('-');
    let word = rest.split_whitespace().next()?.trim_matches(['\'', '"']);
    Some(word.to_string())
}

/// The words of a command line: its code before a `# comment`, leading assignments dropped.
fn words(line: &str) -> Vec<&str> {
    let code = line.split(" #").next().unwrap();
    code.split_whitespace()
        .skip_while(|w| w.contains('=') && !w.starts_with('-'))
        .collect()
}

fn is_checked(line: &str) -> bool {
    match words(line).as_slice() {
        ["cargo", ..] | ["docker", ..] | ["npm", ..] | ["node", ..] => true,
        ["python3", "-m", "venv", ..] => true,
        [pip, ..] if pip.ends_with("/bin/pip") => true,
        ["metrodyn", sub, ..] => matches!(*sub, "serve" | "worker" | "validate"),
        _ => false,
    }
}

/// A line that is not run: what can be known of it without running it.
pub fn check(line: &str) -> Result<(), String> {
    match words(line).as_slice() {
        ["cargo", rest @ ..] => check_cargo(rest),
        ["metrodyn", args @ ..] => parses(args),
        ["docker", "compose", "up", rest @ ..] => check_compose(rest),
        ["npm", "ci"] => exists("package-lock.json"),
        ["node", "--test", path] => exists(path),
        // A reader's virtual environment for a client: the tests run the page's Python in
        // one of their own, made from the same package (`provision.rs`).
        ["python3", "-m", "venv", dir] if !dir.starts_with('-') => Ok(()),
        [pip, "install", paths @ ..] if pip.ends_with("/bin/pip") && !paths.is_empty() => {
            paths.iter().try_for_each(|p| exists(p))
        }
        _ => Err("a command the test neither runs nor knows how to check".into()),
    }
}

/// `metrodyn`'s own parser accepts the arguments.
fn parses(args: &[&str]) -> Result<(), String> {
    let argv = std::iter::once("metrodyn").chain(args.iter().copied());
    metrodyn::cli::Cli::try_parse_from(argv)
        .map(drop)
        .map_err(|e| e.to_string())
}

fn check_cargo(args: &[&str]) -> Result<(), String> {
    let named = |flag: &str| {
        args.iter()
            .position(|a| *a == flag)
            .map(|k| args.get(k + 1).copied().unwrap_or(""))
    };
    match args.first().copied() {
        Some("run") => {
            let k = args
                .iter()
                .position(|a| *a == "--")
                .ok_or("`cargo run` without `--`")?;
            parses(&args[k + 1..])
        }
        Some("test") => match named("--test") {
            Some(name) => exists(&format!("tests/{name}.rs"))
                .or_else(|_| exists(&format!("tests/{name}/main.rs"))),
            None => Ok(()),
        },
        Some("bench") => {
            let name = named("--bench").ok_or("`cargo bench` without `--bench NAME`")?;
            exists(&format!("benches/{name}.rs"))?;
            if read("Cargo.toml").contains(&format!("name = \"{name}\"")) {
                Ok(())
            } else {
                Err(format!("Cargo.toml declares no bench {name}"))
            }
        }
        Some("install") if args == ["install", "--path", "."] => Ok(()),
        _ => Err("a cargo command the test does not know".into()),
    }
}

/// `--scale SERVICE=N`: docker-compose.yml has that service.
fn check_compose(args: &[&str]) -> Result<(), String> {
    let compose = read("docker-compose.yml");
    for pair in args.windows(2).filter(|w| w[0] == "--scale") {
        let service = pair[1].split('=').next().unwrap();
        if !compose.contains(&format!("\n  {service}:")) {
            return Err(format!("docker-compose.yml has no service {service}"));
        }
    }
    Ok(())
}

fn exists(path: &str) -> Result<(), String> {
    if repo_file(path).exists() {
        Ok(())
    } else {
        Err(format!("{path} does not exist"))
    }
}

#[test]
fn lines_that_are_not_run_are_checked() {
    let block = "cat > a.json <<'JSON'\ncargo test\nJSON\ncargo bench --bench sim \\\n  # x\n\
                 metrodyn run a.json\nmetrodyn serve --workers 0   # HTTP only\n";
    let (script, checked) = split(block);
    assert_eq!(
        checked,
        [
            "cargo bench --bench sim # x",
            "metrodyn serve --workers 0   # HTTP only"
        ]
    );
    assert_eq!(
        script,
        "cat > a.json <<'JSON'\ncargo test\nJSON\n:\n:\nmetrodyn run a.json\n:\n"
    );
    assert_eq!(check(&checked[1]), Ok(()));
    assert!(check("metrodyn serve --no-such-flag").is_err());
    assert!(check("cargo bench --bench no-such-bench").is_err());
    assert!(check("cargo test --test no-such-suite").is_err());
    assert!(check("docker compose up --scale nobody=3").is_err());
    let (script, checked) =
        split("python3 -m venv .venv\n.venv/bin/pip install ./clients/python\n");
    assert_eq!((script.as_str(), checked.len()), (":\n:\n", 2));
    assert_eq!(check(&checked[1]), Ok(()));
    assert!(check(".venv/bin/pip install ./clients/no-such-client").is_err());
    assert!(check(".venv/bin/pip install").is_err());
}
