//! A `console` block: `$ command` lines, each followed by what it prints. Each command runs
//! against the page's server; its output must show the page's lines in order, with ids,
//! timestamps and lengths masked and a line ending in ` …` read as a prefix. An id the page
//! shows stands for the one the server gave in its place, in the commands after it.

use std::time::{Duration, Instant};

use serde_json::Value;

use crate::shell::{Workspace, stdout, tool_present};

/// One `$ command` and the lines the page shows after it.
pub struct Step {
    pub command: String,
    pub shown: Vec<String>,
}

pub fn steps(block: &str) -> Vec<Step> {
    let mut steps: Vec<Step> = Vec::new();
    for line in block.lines() {
        if let Some(command) = line.strip_prefix("$ ") {
            steps.push(Step {
                command: command.to_string(),
                shown: Vec::new(),
            });
        } else if let Some(step) = steps.last_mut() {
            step.shown.push(line.to_string());
        } else {
            panic!("a console block starts with {line:?}, not with `$ `");
        }
    }
    for step in &mut steps {
        while step.shown.last().is_some_and(|l| l.trim().is_empty()) {
            step.shown.pop();
        }
    }
    steps
}

/// Run the session; the differences from the page, or nothing.
pub fn run(block: &str, ws: &mut Workspace) -> Result<(), String> {
    for tool in ["curl", "jq"] {
        if block.contains(tool) {
            tool_present(tool);
        }
    }
    let steps = steps(block);
    waits_before_reading(&steps)?;
    let mut ids: Vec<(String, String)> = Vec::new();
    let mut report = String::new();
    for step in steps {
        let mut command = ws.localize(&step.command);
        for (shown, actual) in &ids {
            command = command.replace(shown, actual);
        }
        let output = stdout(ws.bash(&command), &step.command);
        let shown_ids = uuids(&step.shown.join("\n"));
        for (shown, actual) in shown_ids.iter().zip(uuids(&output)) {
            if ids.iter().all(|(s, _)| s != shown) {
                ids.push((shown.clone(), actual.clone()));
                if is_submission(&command) {
                    wait_for_end(ws, &actual);
                }
            }
        }
        if let Err(e) = shown_in(&step.shown, &output) {
            report += &format!("$ {}\n{e}\nactual output:\n{output}\n", step.command);
        }
    }
    if report.is_empty() {
        Ok(())
    } else {
        Err(report)
    }
}

/// A study the session submits is read (results, charts, report, power) only after a command
/// that waits for its end, as a reader who pastes the commands must: its events up to `end`,
/// or a read of the study shown ended (the reader polls until it says so). The test itself
/// waits after every submission (`wait_for_end`), so without this a session that reads too
/// early would pass here and show a reader partial results.
fn waits_before_reading(steps: &[Step]) -> Result<(), String> {
    let mut waiting: Vec<String> = Vec::new();
    for step in steps {
        if is_submission(&step.command) {
            waiting.extend(uuids(&step.shown.join("\n")));
            continue;
        }
        let study = |id: &String| format!("/v1/studies/{id}");
        if let Some(k) = waiting.iter().position(|id| waits_for(step, &study(id))) {
            waiting.remove(k);
        }
        let reads = ["results", "plots/", "report", "power"];
        let early = waiting.iter().find(|id| {
            reads
                .iter()
                .any(|r| step.command.contains(&format!("{}/{r}", study(id))))
        });
        if let Some(id) = early {
            return Err(format!(
                "$ {}\nreads study {id} before the session waits for its end (show \
                 `curl -sN …/v1/studies/{{id}}/events | grep -m1 '^event: end'`, or a read \
                 of the study that shows it ended)",
                step.command
            ));
        }
    }
    Ok(())
}

/// The step waits for the end of the study at `path` (`/v1/studies/<id>`).
fn waits_for(step: &Step, path: &str) -> bool {
    let ended = ["succeeded", "failed", "cancelled"].iter().any(|s| {
        step.shown
            .iter()
            .any(|l| l.contains(&format!("\"status\":\"{s}\"")))
    });
    let read = step.command.contains(&format!("{path} ")) || step.command.ends_with(path);
    step.command.contains(&format!("{path}/events")) || (read && ended)
}

fn is_submission(command: &str) -> bool {
    command.contains("-X POST") && command.contains("/v1/studies ")
}

/// Poll the study until it has ended (the README's "poll it"), bounded.
fn wait_for_end(ws: &mut Workspace, id: &str) {
    let addr = ws.server_addr().to_string();
    let deadline = Instant::now() + Duration::from_secs(300);
    loop {
        let body = stdout(ws.bash(&format!("curl -s {addr}/v1/studies/{id}")), "poll");
        let v: Value = serde_json::from_str(&body).unwrap_or(Value::Null);
        match v["status"].as_str() {
            Some("succeeded") | Some("cancelled") => return,
            Some("failed") => panic!("the study failed: {body}"),
            _ if Instant::now() > deadline => panic!("the study did not end: {body}"),
            _ => std::thread::sleep(Duration::from_millis(200)),
        }
    }
}

/// The page's lines must appear in the output in order; ` …` ends a prefix.
pub fn shown_in(shown: &[String], output: &str) -> Result<(), String> {
    let actual: Vec<String> = output.lines().map(mask).collect();
    let mut next = 0;
    for want in shown {
        let want = mask(want);
        let prefix = want.strip_suffix(" …");
        if prefix.is_some_and(|p| p.trim().is_empty()) {
            return Err("a line ` …` shows nothing to compare".into());
        }
        let found = actual[next..].iter().position(|got| match prefix {
            Some(p) => got.starts_with(p),
            None => *got == want,
        });
        match found {
            Some(k) => next += k + 1,
            None => return Err(format!("a line of the page is not in the output: {want}")),
        }
    }
    Ok(())
}

/// What differs from run to run: ids, times, the length of a body that holds them; and how
/// jq prints a whole number (1.6 drops the `.0` that serde_json and jq 1.7 write).
fn mask(line: &str) -> String {
    let mut line = whole_numbers(&mask_times(line));
    for id in uuids(&line) {
        line = line.replace(&id, "<id>");
    }
    match line.split_once("content-length: ") {
        Some((head, _)) => format!("{head}content-length: <n>"),
        None => line,
    }
}

/// `3400.0` → `3400` wherever a digit precedes the `.0` and no digit follows it.
fn whole_numbers(line: &str) -> String {
    let b = line.as_bytes();
    let mut out = String::new();
    let mut i = 0;
    while i < b.len() {
        let whole = b[i] == b'.'
            && i > 0
            && b[i - 1].is_ascii_digit()
            && b.get(i + 1) == Some(&b'0')
            && !b.get(i + 2).is_some_and(u8::is_ascii_digit);
        if whole {
            i += 2;
            continue;
        }
        let ch = line[i..].chars().next().unwrap();
        out.push(ch);
        i += ch.len_utf8();
    }
    out
}

/// Every UUID in `text` (8-4-4-4-12 hexadecimal digits), first occurrences in order.
fn uuids(text: &str) -> Vec<String> {
    const SHAPE: &[u8] = b"xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx";
    let b = text.as_bytes();
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i + SHAPE.len() <= b.len() {
        let fits = SHAPE.iter().zip(&b[i..]).all(|(s, c)| match s {
            b'x' => c.is_ascii_hexdigit(),
            other => other == c,
        });
        if fits {
            let id = text[i..i + SHAPE.len()].to_string();
            if !out.contains(&id) {
                out.push(id);
            }
            i += SHAPE.len();
        } else {
            i += 1;
        }
    }
    out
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

#[test]
fn a_session_waits_for_a_study_before_it_reads_its_results() {
    let post = "$ curl -s -X POST localhost:8080/v1/studies -d '{}' | jq -r .id\n\
                01a26932-00ea-763a-bae1-a9a90c9467b5\n";
    let id = "01a26932-00ea-763a-bae1-a9a90c9467b5";
    let read = format!("$ curl -s localhost:8080/v1/studies/{id}/results | jq .pieces\n");
    let events = format!("$ curl -sN localhost:8080/v1/studies/{id}/events | grep -m1 end\n");
    let poll = format!("$ curl -s localhost:8080/v1/studies/{id}\n{{\"status\":\"succeeded\"}}\n");
    let running = format!("$ curl -s localhost:8080/v1/studies/{id}\n{{\"status\":\"running\"}}\n");
    let check = |session: String| waits_before_reading(&steps(&session));
    assert!(check(format!("{post}{read}")).is_err());
    assert!(check(format!("{post}{running}{read}")).is_err());
    assert_eq!(check(format!("{post}{events}{read}")), Ok(()));
    assert_eq!(check(format!("{post}{poll}{read}")), Ok(()));
    assert_eq!(check(read), Ok(()), "a study the session did not submit");
}

#[test]
fn ids_times_and_lengths_are_masked_and_prefixes_match() {
    let shown = vec![
        "location: /v1/studies/01a26932-00ea-763a-bae1-a9a90c9467b5".to_string(),
        "{\"created_at\":\"2026-12-12T07:40:14 …".to_string(),
    ];
    let output = "x\nlocation: /v1/studies/01b00000-0000-7000-8000-0000000000ff\n\
                  {\"created_at\":\"2027-01-02T03:04:05.678Z\",\"more\":1}\n";
    assert_eq!(shown_in(&shown, output), Ok(()));
    assert!(shown_in(&shown[1..], "{\"created_at\":null}").is_err());
    assert!(shown_in(&[shown[1].clone(), shown[0].clone()], output).is_err());
    assert_eq!(mask("content-length: 1281"), "content-length: <n>");
    assert_eq!(
        mask("{\"k_e\":3400.0,\"x\":[0.0,2.05,1.0]}"),
        "{\"k_e\":3400,\"x\":[0,2.05,1]}"
    );
    assert_eq!(uuids(output), ["01b00000-0000-7000-8000-0000000000ff"]);
}
