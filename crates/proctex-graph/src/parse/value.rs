//! What the checker walks: a node's raw `key = value` entries (from the
//! file, an inline table or a `--set`), and reading TOML values for
//! messages and parameters.

use std::ops::Range;
use toml::de::DeValue;
use toml::Spanned;

/// One `key = value` of a node, where it was written.
pub(super) struct Entry<'a> {
    pub key: &'a str,
    pub key_span: Range<usize>,
    pub value: &'a Spanned<DeValue<'a>>,
    /// Offset added to the value's spans (non-zero for `--set` values).
    pub off: usize,
}

/// A node before checking: a declared `[nodes.NAME]` table or an inline
/// table (named `parent.key`).
pub(super) struct Raw<'a> {
    pub name: String,
    pub span: Range<usize>,
    pub entries: Vec<Entry<'a>>,
    /// An inline node (named `parent.key`), not a declared one.
    pub inline: bool,
}

/// `r` moved by `off` bytes (the spans of `--set` values and inline
/// tables are relative to their own text).
pub(super) fn shift(r: Range<usize>, off: usize) -> Range<usize> {
    r.start + off..r.end + off
}

/// The TOML type of `v`, with its article, for messages.
pub(super) fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a datetime",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// A scalar value as the user wrote it (`2`, `2.5`, `"two"`), else its
/// type (`an array`), for messages.
pub(super) fn toml_text(v: &DeValue<'_>) -> String {
    match v {
        DeValue::Integer(i) => cut(i.as_str()),
        DeValue::Float(f) => cut(f.as_str()),
        DeValue::String(s) => format!("\"{}\"", cut(s)),
        DeValue::Boolean(b) => b.to_string(),
        other => type_name(other).to_owned(),
    }
}

/// `s`, cut to 40 characters (with `…`) for messages.
pub(super) fn cut(s: &str) -> String {
    if s.chars().count() <= 40 {
        s.to_owned()
    } else {
        s.chars().take(39).chain(['…']).collect()
    }
}

/// A TOML integer or float as a number.
pub(super) fn as_number(v: &DeValue<'_>) -> Option<f64> {
    match v {
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
            .ok()
            .map(|i| i as f64),
        DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
        _ => None,
    }
}

/// A TOML integer that fits `i64`.
pub(super) fn as_int(v: &DeValue<'_>) -> Option<i64> {
    match v {
        DeValue::Integer(i) => i64::from_str_radix(&i.as_str().replace('_', ""), i.radix()).ok(),
        _ => None,
    }
}

/// Exactly `n` numbers, or `None`.
pub(super) fn numbers(a: &[Spanned<DeValue<'_>>], n: usize) -> Option<Vec<f64>> {
    if a.len() != n {
        return None;
    }
    a.iter().map(|v| as_number(v.get_ref())).collect()
}
