//! Errors of the description format: every problem found in one pass, each
//! with its file, line, column and the offending span (rendered by miette).

use miette::{Diagnostic, NamedSource, SourceSpan};
use std::fmt;
use std::ops::Range;

/// What class of problem a [`Problem`] is (tests and tools match on it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file is not valid TOML.
    Syntax,
    /// `version` is missing or not a supported version.
    Version,
    /// A node's `type` names no node type.
    UnknownType,
    /// A key is not a parameter of the node (or of the file).
    UnknownKey,
    /// A value has the wrong TOML type, or a reference has the wrong value type.
    WrongType,
    /// A number is outside the parameter's range.
    OutOfRange,
    /// A required parameter is absent.
    MissingParam,
    /// A reference names no node.
    MissingReference,
    /// The references form a cycle.
    Cycle,
    /// A declared node has the name an inline node gets (`parent.key`).
    NameClash,
    /// The file declares no output, or `--output` names none.
    NoOutput,
    /// A node cannot be made periodic for `--tileable`.
    NotTileable,
    /// A library constructor rejected the node's parameters.
    Build,
    /// A `--set` override is malformed.
    Override,
}

/// Why a node's build function refused its arguments (see
/// [`crate::spec::BuildFn`]). The compiler turns it into a [`Problem`] at
/// the node: [`BuildError::NotTileable`] as [`ErrorKind::NotTileable`],
/// the others as [`ErrorKind::Build`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// A library constructor rejected the parameters; its error (a
    /// [`proctex::RangeError`] naming the parameter and range, a
    /// [`proctex::table::TableError`] naming the file, ...) is the source.
    #[error(transparent)]
    Library(Box<dyn std::error::Error + Send + Sync + 'static>),
    /// The node cannot be made periodic under `--tileable` (the reason).
    #[error("--tileable: {0}")]
    NotTileable(String),
    /// Any other refusal, named in words.
    #[error("{0}")]
    Invalid(String),
    /// The problem lies in the value of parameter `key` (the report points
    /// at that value rather than at the node).
    #[error("`{key}`: {source}")]
    At {
        /// The parameter.
        key: &'static str,
        /// What is wrong with it.
        source: Box<BuildError>,
    },
    /// A node this one reads failed and has been reported already.
    #[error("an input failed")]
    InputFailed,
}

impl BuildError {
    /// `self`, located at parameter `key`.
    #[must_use]
    pub fn at(self, key: &'static str) -> Self {
        BuildError::At {
            key,
            source: Box::new(self),
        }
    }
}

macro_rules! library_errors {
    ($($t:ty),*) => {$(
        impl From<$t> for BuildError {
            fn from(e: $t) -> Self {
                BuildError::Library(Box::new(e))
            }
        }
    )*};
}
library_errors!(
    proctex::RangeError,
    proctex::noise::NoiseError,
    proctex::noise::cellular::CellularError,
    proctex::pattern::PatternError,
    proctex::solid::SolidError,
    proctex::fractal::FractalError,
    proctex::fractal::escape::EscapeError,
    proctex::reaction::ReactionError,
    proctex::spectral::SpectralError,
    proctex::table::TableError,
    proctex::color::ramp::RampError,
    proctex::warp::WarpError
);

/// One problem in a description file.
#[derive(Debug, Clone, thiserror::Error, Diagnostic)]
#[error("{location}: {message}")]
pub struct Problem {
    /// The class of problem.
    pub kind: ErrorKind,
    /// `file:line:column` of the span start (1-based).
    pub location: String,
    /// What is wrong, naming the node and key.
    pub message: String,
    /// Byte span in the source.
    #[label("{label}")]
    pub span: SourceSpan,
    /// The label shown under the span.
    pub label: String,
    /// A suggestion ("did you mean ...?", the allowed range).
    #[help]
    pub help: Option<String>,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
}

/// Every problem found in a description file, with the file's text for
/// the report. `Display` gives a one-line summary; the miette report (or
/// [`GraphError::plain`]) lists every problem with its location.
#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("{file}: {} problem(s) found", problems.len() + omitted)]
pub struct GraphError {
    /// The file name used in locations.
    pub file: String,
    #[source_code]
    src: NamedSource<String>,
    /// The problems, in source order.
    #[related]
    pub problems: Vec<Problem>,
    /// Problems found beyond the first [`MAX_PROBLEMS`], counted but not
    /// kept.
    pub omitted: usize,
}

/// Problems kept and reported per description: the first 50 found; the
/// rest are counted ("and N more"), so a file with 60,000 bad keys is
/// reported in linear time and a few kilobytes.
pub const MAX_PROBLEMS: usize = 50;

/// Source lines longer than this (in bytes) are not echoed whole: the
/// report shows [`EXCERPT`] characters either side of the problem.
pub const MAX_ECHO: usize = 400;
/// Characters shown either side of a problem on a long line.
pub const EXCERPT: usize = 60;

/// The line holding byte `offset`, cut to [`EXCERPT`] characters either
/// side of it (with `…` where cut), and the column of `offset` in it.
fn excerpt(src: &str, offset: usize) -> (String, usize) {
    let mut off = offset.min(src.len());
    while !src.is_char_boundary(off) {
        off -= 1;
    }
    let start = src[..off].rfind('\n').map_or(0, |i| i + 1);
    let end = src[off..].find('\n').map_or(src.len(), |i| off + i);
    let before: Vec<char> = src[start..off].chars().rev().take(EXCERPT + 1).collect();
    let after: String = src[off..end].chars().take(EXCERPT + 1).collect();
    let mut line = String::new();
    let mut col = before.len().min(EXCERPT);
    if before.len() > EXCERPT {
        line.push('…');
        col += 1;
    }
    line.extend(before.iter().take(EXCERPT).rev());
    line.extend(after.chars().take(EXCERPT));
    if after.chars().count() > EXCERPT {
        line.push('…');
    }
    (line, col)
}

impl GraphError {
    /// One line: the first problem and how many more there are.
    #[must_use]
    pub fn summary(&self) -> String {
        match self.problems.as_slice() {
            [] => format!("{}: invalid description", self.file),
            [p] if self.omitted == 0 => p.to_string(),
            [p, rest @ ..] => format!("{p} (and {} more problem(s))", rest.len() + self.omitted),
        }
    }

    /// Every problem on its own line, `file:line:col: message (help)`.
    #[must_use]
    pub fn plain(&self) -> String {
        let mut s = String::new();
        for p in &self.problems {
            s.push_str(&p.to_string());
            if let Some(h) = &p.help {
                s.push_str(" (");
                s.push_str(h);
                s.push(')');
            }
            s.push('\n');
        }
        s.push_str(&self.omitted_line());
        s
    }

    /// `... and N more problem(s)` (empty when none were omitted).
    fn omitted_line(&self) -> String {
        if self.omitted == 0 {
            return String::new();
        }
        format!(
            "... and {} more problem(s) not shown (the first {MAX_PROBLEMS} are listed)\n",
            self.omitted
        )
    }

    /// Every problem with a cut excerpt of its line, for sources with
    /// lines too long to echo.
    fn excerpts(&self) -> String {
        let src = self.src.inner();
        let mut s = String::new();
        for p in &self.problems {
            let (line, col) = excerpt(src, p.span.offset());
            s.push_str(&format!(
                "error: {p}\n  | {line}\n  | {}^ {}\n",
                " ".repeat(col),
                p.label
            ));
            if let Some(h) = &p.help {
                s.push_str(&format!("  help: {h}\n"));
            }
        }
        s
    }

    /// The full miette report (no colours), as the CLI prints it.
    #[must_use]
    pub fn report(&self, color: bool) -> String {
        let handler = if color {
            miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode())
        } else {
            miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor())
        };
        let src = self.src.inner();
        let long_line = self.problems.iter().any(|p| {
            let off = p.span.offset().min(src.len());
            let start = src.as_bytes()[..off]
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |i| i + 1);
            let end = src.as_bytes()[off..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(src.len(), |i| off + i);
            end - start > MAX_ECHO
        });
        if long_line {
            let mut out = format!("error: {self}\n");
            out.push_str(&self.excerpts());
            out.push_str(&self.omitted_line());
            return out;
        }
        let mut out = String::new();
        if handler.render_report(&mut out, self).is_err() {
            return self.plain();
        }
        out.push_str(&self.omitted_line());
        out
    }

    /// Whether any problem is of `kind`.
    #[must_use]
    pub fn has(&self, kind: ErrorKind) -> bool {
        self.problems.iter().any(|p| p.kind == kind)
    }
}

/// `s` shortened to at most [`MAX_ECHO`] bytes (a message quoting a
/// 200 kB key must not echo it): the start and the end are kept, at char
/// boundaries, around an ellipsis.
fn cut(s: String) -> String {
    if s.len() <= MAX_ECHO {
        return s;
    }
    let half = MAX_ECHO / 2;
    let mut a = half;
    while !s.is_char_boundary(a) {
        a -= 1;
    }
    let mut b = s.len() - half;
    while !s.is_char_boundary(b) {
        b += 1;
    }
    format!("{} … {}", &s[..a], &s[b..])
}

/// Collects problems against one source text.
#[derive(Debug)]
pub(crate) struct Diags<'s> {
    pub file: String,
    pub src: &'s str,
    pub problems: Vec<Problem>,
    /// Problems past [`MAX_PROBLEMS`], counted only.
    pub omitted: usize,
}

impl<'s> Diags<'s> {
    pub fn new(file: &str, src: &'s str) -> Self {
        Diags {
            file: file.to_owned(),
            src,
            problems: Vec::new(),
            omitted: 0,
        }
    }

    /// Records a problem at `span`.
    pub fn push(
        &mut self,
        kind: ErrorKind,
        span: Range<usize>,
        message: impl fmt::Display,
        label: impl fmt::Display,
        help: Option<String>,
    ) {
        // Past the cap nothing is located or formatted: linear in the
        // number of problems, whatever their count.
        if self.problems.len() >= MAX_PROBLEMS {
            self.omitted += 1;
            return;
        }
        let start = span.start.min(self.src.len());
        let end = span.end.clamp(start, self.src.len());
        let (line, column) = line_col(self.src, start);
        self.problems.push(Problem {
            kind,
            location: format!("{}:{line}:{column}", self.file),
            message: cut(message.to_string()),
            span: (start, end - start).into(),
            label: cut(label.to_string()),
            help: help.map(cut),
            line,
            column,
        });
    }

    pub fn is_empty(&self) -> bool {
        self.problems.is_empty()
    }

    /// Whether the next problem would only be counted: callers skip the
    /// work of a suggestion then (a did-you-mean over every node name for
    /// each of 60,000 missing references took minutes).
    pub fn full(&self) -> bool {
        self.problems.len() >= MAX_PROBLEMS
    }

    /// [`did_you_mean`] for the next problem, or `None` without searching
    /// when that problem would only be counted ([`Diags::full`]).
    pub fn suggest<'a>(
        &self,
        name: &str,
        candidates: impl IntoIterator<Item = &'a str>,
    ) -> Option<&'a str> {
        if self.full() {
            None
        } else {
            did_you_mean(name, candidates)
        }
    }

    /// The collected problems as an error, sorted by position (stable).
    pub fn into_error(mut self) -> GraphError {
        self.problems.sort_by_key(|p| p.span.offset());
        GraphError {
            src: NamedSource::new(self.file.clone(), self.src.to_owned()),
            file: self.file,
            problems: self.problems,
            omitted: self.omitted,
        }
    }
}

/// 1-based line and column (in chars) of byte `offset`: an offset past the
/// end counts as the end, one inside a multi-byte character as that
/// character's start.
#[must_use]
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let mut off = offset.min(src.len());
    while !src.is_char_boundary(off) {
        off -= 1;
    }
    let before = &src[..off];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before, |i| &before[i + 1..])
        .chars()
        .count()
        + 1;
    (line, col)
}

/// The candidate closest to `name` by edit distance, if it is close enough
/// to be a plausible misspelling.
#[must_use]
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    // Bounded: a name longer than any plausible misspelling gets no
    // suggestion, and candidates whose length alone puts them out of reach
    // are skipped, so the search is linear in the candidates.
    let len = name.chars().count();
    if len > MAX_SUGGEST_LEN {
        return None;
    }
    let limit = (len / 3).max(2);
    candidates
        .into_iter()
        .filter(|c| c.chars().count().abs_diff(len) <= limit && c.len() <= 4 * MAX_SUGGEST_LEN)
        .map(|c| (levenshtein(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Longest name (in characters) that gets a "did you mean" suggestion.
pub const MAX_SUGGEST_LEN: usize = 64;

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column() {
        let s = "ab\ncdé\nf";
        assert_eq!(line_col(s, 0), (1, 1));
        assert_eq!(line_col(s, 3), (2, 1));
        assert_eq!(line_col(s, 7), (2, 4));
        assert_eq!(line_col(s, 8), (3, 1));
        // Inside `é` (bytes 5..7): the character's start.
        assert_eq!(line_col(s, 6), (2, 3));
        assert_eq!(line_col(s, 100), (3, 2));
    }

    #[test]
    fn suggestions() {
        assert_eq!(did_you_mean("octavs", ["octaves", "gain"]), Some("octaves"));
        assert_eq!(did_you_mean("zzzzzz", ["octaves", "gain"]), None);
        // Bounded: a very long name gets none, and a candidate of another
        // length than the limit allows is not compared.
        let long = "o".repeat(100_000);
        assert_eq!(did_you_mean(&long, ["octaves"]), None);
        assert_eq!(did_you_mean("octaves_and_more", ["octaves"]), None);
    }

    #[test]
    fn problems_past_the_cap_are_counted_not_kept() {
        let src = "x\n".repeat(200);
        let mut d = Diags::new("f.toml", &src);
        for i in 0..200 {
            d.push(ErrorKind::UnknownKey, 2 * i..2 * i + 1, "bad", "here", None);
        }
        let e = d.into_error();
        assert_eq!((e.problems.len(), e.omitted), (MAX_PROBLEMS, 150));
        assert!(e.to_string().contains("200 problem(s)"), "{e}");
        let r = e.report(false);
        assert!(r.contains("and 150 more problem(s)"), "{r}");
        assert!(e.plain().contains("and 150 more problem(s)"));
        assert!(e.summary().contains("and 199 more"), "{}", e.summary());
    }

    #[test]
    fn long_lines_are_cut_around_the_problem() {
        let src = format!("{}BAD{}", "a".repeat(100_000), "b".repeat(100_000));
        let mut d = Diags::new("f.toml", &src);
        d.push(ErrorKind::Syntax, 100_000..100_003, "bad", "here", None);
        let r = d.into_error().report(false);
        assert!(r.len() < 1000, "{} bytes", r.len());
        assert!(r.contains("f.toml:1:100001"), "{r}");
        let cut = format!("…{}BAD{}…", "a".repeat(EXCERPT), "b".repeat(EXCERPT - 3));
        assert!(r.contains(&cut), "{r}");
        // The caret sits under the problem.
        let lines: Vec<&str> = r.lines().collect();
        let i = lines.iter().position(|l| l.contains("BAD")).unwrap();
        let col = |l: &str, pat: &str| l[..l.find(pat).unwrap()].chars().count();
        assert_eq!(col(lines[i], "BAD"), col(lines[i + 1], "^"), "{r}");
    }
}
