//! The fenced blocks of a Markdown page: what the examples are.

use std::ops::Range;

/// One fenced block: its info string's first word (`console`, `sh`, …) and its body.
#[derive(Debug)]
pub struct Block {
    pub kind: String,
    pub body: String,
    /// Where the body lies in the page, to tell one block from another.
    pub range: Range<usize>,
    /// The line of the opening fence, 1-based, for messages.
    pub line: usize,
}

/// Every fenced block of `text`, in order. Fences are "```" at the start of a line; the pages
/// do not nest them.
pub fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut open: Option<(String, usize, usize)> = None;
    let mut at = 0;
    for (k, line) in text.split_inclusive('\n').enumerate() {
        let next = at + line.len();
        if let Some(info) = line.strip_prefix("```") {
            match open.take() {
                None => {
                    let kind = info.split_whitespace().next().unwrap_or("").to_string();
                    open = Some((kind, next, k + 1));
                }
                Some((kind, start, line)) => out.push(Block {
                    kind,
                    body: text[start..at].to_string(),
                    range: start..at,
                    line,
                }),
            }
        }
        at = next;
    }
    assert!(open.is_none(), "a fenced block is not closed");
    out
}

/// The body of the first fenced block after `marker`: its byte range in `text`.
pub fn block_after(text: &str, marker: &str) -> Range<usize> {
    let at = text
        .find(marker)
        .unwrap_or_else(|| panic!("the page has no {marker:?}"));
    blocks(text)
        .into_iter()
        .find(|b| b.range.start > at)
        .unwrap_or_else(|| panic!("no fenced block follows {marker:?}"))
        .range
}

#[test]
fn blocks_are_found_with_their_kind_and_body() {
    let text = "intro\n```sh\necho a\n```\n\n```\nplain\n```\n";
    let found = blocks(text);
    assert_eq!(found.len(), 2);
    assert_eq!(
        (found[0].kind.as_str(), found[0].body.as_str()),
        ("sh", "echo a\n")
    );
    assert_eq!((found[1].kind.as_str(), found[1].line), ("", 6));
    assert_eq!(&text[block_after(text, "intro")], "echo a\n");
}
