//! `--set node.key=value` overrides: the commented section they are
//! appended to the source as (so their problems point at their text), the
//! `KEY=VALUE` split every `--set` of the project shares, and applying
//! them to the raw nodes.

use super::value::{Entry, Raw};
use crate::error::{Diags, ErrorKind};
use std::ops::Range;
use toml::de::DeValue;
use toml::Spanned;

/// Appends `overrides` to `src` as the commented section every `--set`
/// user shares (a `# --set overrides` line, then one `# --set TEXT` line
/// each; newlines in a text become spaces), so that errors about an
/// override can point at its text. Returns the combined source and the
/// span of each override's text in it; `src` itself is returned unchanged
/// when there are no overrides.
#[must_use]
pub fn append_overrides<'s>(
    src: &str,
    overrides: impl IntoIterator<Item = &'s str>,
) -> (String, Vec<Range<usize>>) {
    let mut combined = src.to_owned();
    let mut spans = Vec::new();
    for (i, o) in overrides.into_iter().enumerate() {
        if i == 0 {
            if !combined.is_empty() && !combined.ends_with('\n') {
                combined.push('\n');
            }
            combined.push_str("# --set overrides\n");
        }
        combined.push_str("# --set ");
        let start = combined.len();
        combined.push_str(&o.replace('\n', " "));
        spans.push(start..combined.len());
        combined.push('\n');
    }
    (combined, spans)
}

/// One `--set KEY=VALUE` text split at its first `=`.
#[derive(Clone, Debug)]
pub struct SetText<'a> {
    /// The key, trimmed (`base.frequency`).
    pub key: &'a str,
    /// The key's span in the text.
    pub key_span: Range<usize>,
    /// The value: TOML (`8`, `[1, 0, 0]`, `"text"`), or a bare word
    /// (letters, digits, `_-.`) taken as a string, for node names and
    /// choices. Its spans are relative to `value_start`.
    pub value: Spanned<DeValue<'a>>,
    /// Where the value starts in the text.
    pub value_start: usize,
}

/// Splits a `--set` text into key and value, the rule every `--set` of
/// the project shares (description files, presets, scenes).
///
/// # Errors
/// `None` when there is no `=`, the key is empty, or the value is neither
/// TOML nor a bare word.
#[must_use]
pub fn split_set(text: &str) -> Option<SetText<'_>> {
    let (lhs, rhs) = text.split_once('=')?;
    let key = lhs.trim();
    if key.is_empty() {
        return None;
    }
    let key_start = lhs.len() - lhs.trim_start().len();
    let lead = rhs.len() - rhs.trim_start().len();
    let value_start = lhs.len() + 1 + lead;
    let vtext = text[value_start..].trim_end();
    let value = DeValue::parse(vtext).ok().or_else(|| {
        // A bare word is a string (node names, choices).
        (!vtext.is_empty()
            && vtext
                .chars()
                .all(|c| c.is_alphanumeric() || "_-.".contains(c)))
        .then(|| Spanned::new(0..vtext.len(), DeValue::String(vtext.into())))
    })?;
    Some(SetText {
        key,
        key_span: key_start..key_start + key.len(),
        value,
        value_start,
    })
}

/// A parsed `--set`: value start, `node.key`, its line span, the key's
/// start and the value.
pub(super) type OvrValue<'a> = (
    usize,
    &'a str,
    Range<usize>,
    Option<(usize, Spanned<DeValue<'a>>)>,
);

/// A `--set` override waiting for its node.
pub(super) struct Set<'a> {
    pub node: &'a str,
    pub key: &'a str,
    pub key_span: Range<usize>,
    pub value: &'a Spanned<DeValue<'a>>,
    pub off: usize,
    pub span: Range<usize>,
    pub used: bool,
}

/// Applies the overrides that name `r` to its entries, replacing what the
/// file gave for the same key.
pub(super) fn apply_sets<'a>(r: &mut Raw<'a>, sets: &mut [Set<'a>]) {
    for s in sets.iter_mut().filter(|s| s.node == r.name) {
        r.entries.retain(|e| e.key != s.key);
        r.entries.push(Entry {
            key: s.key,
            key_span: s.key_span.clone(),
            value: s.value,
            off: s.off,
        });
        s.used = true;
    }
}

/// Each override of `ovr` (`(section start, text start, text)`) split
/// into value start, `node.key`, its line span and the key's start and
/// value (`None`: no `KEY=VALUE`).
pub(super) fn values<'a>(
    combined: &'a str,
    ovr: &'a [(usize, usize, String)],
) -> Vec<OvrValue<'a>> {
    ovr.iter()
        .map(|(_, text_start, text)| {
            let line = *text_start..text_start + text.len();
            match split_set(&combined[line.clone()]) {
                Some(p) => (
                    text_start + p.value_start,
                    p.key,
                    line,
                    Some((text_start + p.key_span.start, p.value)),
                ),
                None => (*text_start, text.as_str(), line, None),
            }
        })
        .collect()
}

/// The well-formed overrides of `values`, waiting for their nodes; a
/// malformed one is a problem.
pub(super) fn sets<'a>(
    d: &mut Diags<'_>,
    combined: &str,
    values: &'a [OvrValue<'a>],
) -> Vec<Set<'a>> {
    let mut sets = Vec::new();
    for (vs, lhs, span, parsed) in values {
        let Some((key_start, parsed)) = parsed else {
            d.push(
                ErrorKind::Override,
                span.clone(),
                format!(
                    "--set expects node.key=value, got `{}`",
                    &combined[span.clone()]
                ),
                "malformed override",
                Some("e.g. --set base.frequency=8".into()),
            );
            continue;
        };
        let Some((node, key)) = lhs.rsplit_once('.') else {
            d.push(
                ErrorKind::Override,
                span.clone(),
                format!("--set `{lhs}` must be node.key"),
                "missing `.key`",
                None,
            );
            continue;
        };
        let key_span = *key_start..key_start + lhs.len();
        sets.push(Set {
            node,
            key,
            key_span,
            value: parsed,
            off: *vs,
            span: span.clone(),
            used: false,
        });
    }
    sets
}

/// A problem for each override that named no node.
pub(super) fn unused(d: &mut Diags<'_>, sets: &[Set<'_>], raws: &[Raw<'_>]) {
    for s in sets.iter().filter(|s| !s.used) {
        d.push(
            ErrorKind::MissingReference,
            s.span.clone(),
            format!("--set names no node `{}`", s.node),
            "no such node",
            d.suggest(s.node, raws.iter().map(|r| r.name.as_str()))
                .map(|s| format!("did you mean `{s}`?")),
        );
    }
}
