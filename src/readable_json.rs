//! JSON for people to read and edit (`metrodyn run --print-defaults`, the study document of
//! docs/study.md): a value that fits on its line stays on one line, a longer one gets one
//! member a line, and fields keep the order the type declares them in.
//!
//! serde_json's pretty printer breaks every array (the seven default speeds would take seven
//! lines), and going through `serde_json::Value` would sort the fields alphabetically, so
//! this re-lays the compact text serde_json writes, keeping every token as written.

use serde::Serialize;

/// Longest line aimed at.
const WIDTH: usize = 92;

/// `value` as readable JSON, without a trailing newline.
pub fn to_string<T: Serialize>(value: &T) -> serde_json::Result<String> {
    let compact = serde_json::to_string(value)?;
    let mut tokens = Tokens {
        text: &compact,
        at: 0,
    };
    Ok(layout(&tokens.node(), 0, 0))
}

/// A JSON value with its scalars as serde_json wrote them.
enum Node {
    Scalar(String),
    Array(Vec<Node>),
    Object(Vec<(String, Node)>),
}

/// A reader of serde_json's compact output (valid JSON without whitespace).
struct Tokens<'a> {
    text: &'a str,
    at: usize,
}

impl Tokens<'_> {
    fn peek(&self) -> u8 {
        self.text.as_bytes()[self.at]
    }

    fn node(&mut self) -> Node {
        match self.peek() {
            b'[' => {
                let mut items = Vec::new();
                self.members(b']', |t| items.push(t.node()));
                Node::Array(items)
            }
            b'{' => {
                let mut fields = Vec::new();
                self.members(b'}', |t| {
                    let key = t.string();
                    t.at += 1; // ':'
                    fields.push((key, t.node()));
                });
                Node::Object(fields)
            }
            b'"' => Node::Scalar(self.string()),
            _ => {
                let rest = &self.text[self.at..];
                let len = rest.find([',', ']', '}']).unwrap_or(rest.len());
                self.at += len;
                Node::Scalar(rest[..len].to_string())
            }
        }
    }

    /// Members of an array or object up to `close`, each read by `member`.
    fn members(&mut self, close: u8, mut member: impl FnMut(&mut Self)) {
        self.at += 1;
        if self.peek() == close {
            self.at += 1;
            return;
        }
        loop {
            member(self);
            let sep = self.peek();
            self.at += 1;
            if sep == close {
                return;
            }
        }
    }

    /// A string token with its quotes and escapes, as written.
    fn string(&mut self) -> String {
        let bytes = self.text.as_bytes();
        let start = self.at;
        let mut i = start + 1;
        while bytes[i] != b'"' {
            i += if bytes[i] == b'\\' { 2 } else { 1 };
        }
        self.at = i + 1;
        self.text[start..self.at].to_string()
    }
}

/// One line, with a space after each `:` and `,`.
fn inline(node: &Node) -> String {
    match node {
        Node::Scalar(s) => s.clone(),
        Node::Array(items) => {
            let items: Vec<String> = items.iter().map(inline).collect();
            format!("[{}]", items.join(", "))
        }
        Node::Object(fields) => {
            let fields: Vec<String> = fields
                .iter()
                .map(|(k, v)| format!("{k}: {}", inline(v)))
                .collect();
            format!("{{{}}}", fields.join(", "))
        }
    }
}

/// `node` starting at `column`, its members indented by `indent + 2` when it must break.
fn layout(node: &Node, indent: usize, column: usize) -> String {
    let one_line = inline(node);
    let inner = indent + 2;
    let (open, close, members): (char, char, Vec<String>) = match node {
        _ if column + one_line.chars().count() <= WIDTH => return one_line,
        Node::Scalar(_) => return one_line,
        Node::Array(items) => ('[', ']', {
            items.iter().map(|v| layout(v, inner, inner)).collect()
        }),
        Node::Object(fields) => ('{', '}', {
            fields
                .iter()
                .map(|(k, v)| {
                    let at = inner + k.chars().count() + 2;
                    format!("{k}: {}", layout(v, inner, at))
                })
                .collect()
        }),
    };
    let pad = " ".repeat(inner);
    let body: Vec<String> = members.iter().map(|m| format!("{pad}{m}")).collect();
    format!(
        "{open}\n{}\n{}{close}",
        body.join(",\n"),
        " ".repeat(indent)
    )
}

#[cfg(test)]
mod tests {
    use serde_json::{Value, json};

    use super::to_string;

    #[test]
    fn short_values_stay_on_one_line_and_long_ones_break() {
        let v = json!({"a": [1, 2, 3], "b": {"c": "x,y}\"", "d": null}, "e": []});
        assert_eq!(
            to_string(&v).unwrap(),
            r#"{"a": [1, 2, 3], "b": {"c": "x,y}\"", "d": null}, "e": []}"#
        );
        let long = json!({"list": (0..40).collect::<Vec<_>>(), "k": {}});
        let text = to_string(&long).unwrap();
        assert!(
            text.starts_with("{\n  \"k\": {},\n  \"list\": [\n    0,\n"),
            "{text}"
        );
        assert!(text.lines().all(|l| l.chars().count() <= super::WIDTH));
    }

    #[test]
    fn the_text_reads_back_as_the_same_value() {
        let v = json!({"s": "é \\ \u{1}", "n": -1.5e-7, "t": true, "nested": [[{"a": [1.0]}], {}],
            "long": ["aaaaaaaaaaaaaaaaaaaa", "bbbbbbbbbbbbbbbbbbbbbbbb", "cccccccccccccccccccccc",
            "dddddddddddddddddddddddd"]});
        let back: Value = serde_json::from_str(&to_string(&v).unwrap()).unwrap();
        assert_eq!(back, v);
    }

    #[derive(serde::Serialize)]
    struct Declared {
        zeta: u8,
        alpha: u8,
    }

    #[test]
    fn fields_keep_their_declared_order() {
        let text = to_string(&Declared { zeta: 1, alpha: 2 }).unwrap();
        assert_eq!(text, r#"{"zeta": 1, "alpha": 2}"#);
    }
}
