//! Diagnostics for the browser: the same [`Problem`]s `proctex bake`
//! prints, with their spans also given in UTF-16 code units (what the
//! editor counts in).

use proctex_graph::{GraphError, Problem};
use serde::Serialize;
use std::ops::Range;

/// One problem, as the page shows it (an underline and a list entry).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Diagnostic {
    /// The problem class (`UnknownKey`, `OutOfRange`, ...), or `Serve` for
    /// the server's own checks (file access, cost limits).
    pub kind: String,
    /// `file:line:column`, as `proctex bake` prints it.
    pub location: String,
    /// What is wrong.
    pub message: String,
    /// The label under the span.
    pub label: String,
    /// A suggestion ("did you mean ...?", the allowed range).
    pub help: Option<String>,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// Byte span in the text.
    pub start: usize,
    /// End of the byte span.
    pub end: usize,
    /// The span start in UTF-16 code units.
    pub from: usize,
    /// The span end in UTF-16 code units.
    pub to: usize,
}

/// Byte offset `b` of `text` in UTF-16 code units (clamped to the text, and
/// down to a character boundary).
#[must_use]
pub fn utf16_offset(text: &str, b: usize) -> usize {
    let mut b = b.min(text.len());
    while !text.is_char_boundary(b) {
        b -= 1;
    }
    text[..b].encode_utf16().count()
}

/// 1-based line and column (characters) of a byte offset: the graph's
/// own, so the page and `proctex bake` always agree.
pub use proctex_graph::error::line_col;

impl Diagnostic {
    /// A graph problem; `text` is the text the spans refer to.
    #[must_use]
    pub fn from_problem(p: &Problem, text: &str) -> Self {
        let start = p.span.offset().min(text.len());
        let end = (start + p.span.len()).min(text.len());
        Diagnostic {
            kind: format!("{:?}", p.kind),
            location: p.location.clone(),
            message: p.message.clone(),
            label: p.label.clone(),
            help: p.help.clone(),
            line: p.line,
            column: p.column,
            start,
            end,
            from: utf16_offset(text, start),
            to: utf16_offset(text, end),
        }
    }

    /// A problem found by the server itself at `span` of `text` in `file`.
    #[must_use]
    pub fn serve(
        file: &str,
        text: &str,
        span: Range<usize>,
        message: impl Into<String>,
        label: &str,
        help: Option<String>,
    ) -> Self {
        let start = span.start.min(text.len());
        let end = span.end.clamp(start, text.len());
        let (line, column) = line_col(text, start);
        Diagnostic {
            kind: "Serve".into(),
            location: format!("{file}:{line}:{column}"),
            message: message.into(),
            label: label.into(),
            help,
            line,
            column,
            start,
            end,
            from: utf16_offset(text, start),
            to: utf16_offset(text, end),
        }
    }
}

/// Every problem of `e`, in source order.
#[must_use]
pub fn of_graph_error(e: &GraphError, text: &str) -> Vec<Diagnostic> {
    e.problems
        .iter()
        .map(|p| Diagnostic::from_problem(p, text))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_offsets_count_surrogate_pairs() {
        let s = "a\u{e9}\u{1F600}b";
        assert_eq!(utf16_offset(s, 0), 0);
        assert_eq!(utf16_offset(s, 1), 1);
        assert_eq!(utf16_offset(s, 3), 2);
        assert_eq!(utf16_offset(s, 7), 4);
        assert_eq!(utf16_offset(s, 8), 5);
        // Inside a character: rounded down; past the end: clamped.
        assert_eq!(utf16_offset(s, 5), 2);
        assert_eq!(utf16_offset(s, 100), 5);
    }

    #[test]
    fn the_bake_diagnostics_carry_over() {
        let text =
            "version = 1\noutput = \"n\"\n# \u{e9}\n[nodes.n]\ntype = \"perlin\"\nfrequncy = 4.0\n";
        let e = proctex_graph::Graph::parse("t.toml", text, &[]).unwrap_err();
        let d = of_graph_error(&e, text);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].kind, "UnknownKey");
        assert_eq!(d[0].line, 6);
        assert_eq!(d[0].location, "t.toml:6:1");
        assert_eq!(&text[d[0].start..d[0].end], "frequncy");
        assert_eq!(d[0].help.as_deref(), Some("did you mean `frequency`?"));
        // One two-byte character before the span: UTF-16 is one unit shorter.
        assert_eq!(d[0].from, d[0].start - 1);
        assert_eq!(line_col(text, d[0].start), (6, 1));
    }
}
