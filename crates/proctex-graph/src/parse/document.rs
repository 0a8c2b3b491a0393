//! The document around the nodes: the TOML text itself, the table that
//! is the description (a whole file, or a scene's `[texture.NAME]`), its
//! framing keys (`version`, `name`, `summary`, `scale`, `z`) and the raw
//! `[nodes]` tables.

use super::value::{as_int, as_number, toml_text, type_name, Entry, Raw};
use super::{TOP_KEYS, VERSION};
use crate::error::{did_you_mean, Diags, ErrorKind};
use std::ops::Range;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// The TOML document `text`, or a problem for each syntax error.
pub(super) fn parse_toml<'a>(d: &mut Diags<'_>, text: &'a str) -> Option<Spanned<DeTable<'a>>> {
    let (table, errors) = DeTable::parse_recoverable(text);
    if errors.is_empty() {
        return Some(table);
    }
    for e in errors {
        let span = e.span().unwrap_or(0..0);
        d.push(
            ErrorKind::Syntax,
            span,
            format!("TOML syntax: {}", e.message().trim()),
            "here",
            None,
        );
    }
    None
}

/// The table at `path` inside `top` (`top` itself for an empty path) and
/// the span problems about the whole description point at: the file's
/// start, or the embedded table's key.
pub(super) fn find_table<'t, 'a>(
    d: &mut Diags<'_>,
    mut top: &'t DeTable<'a>,
    path: &[&str],
) -> Option<(&'t DeTable<'a>, Range<usize>)> {
    let mut whole = 0..0;
    for (i, key) in path.iter().enumerate() {
        match top.iter().find(|(k, _)| k.get_ref().as_ref() == *key) {
            Some((k, v)) => match v.get_ref() {
                DeValue::Table(t) => {
                    top = t;
                    whole = k.span();
                }
                other => {
                    d.push(
                        ErrorKind::WrongType,
                        v.span(),
                        format!(
                            "`{}` must be a table (a texture description), found {}",
                            path[..=i].join("."),
                            type_name(other)
                        ),
                        "expected a table",
                        None,
                    );
                    return None;
                }
            },
            None => {
                d.push(
                    ErrorKind::Syntax,
                    0..0,
                    format!("no table `{}`", path[..=i].join(".")),
                    "missing table",
                    None,
                );
                return None;
            }
        }
    }
    Some((top, whole))
}

/// The framing keys of a description, and its `output` and `nodes`
/// values, checked later.
pub(super) struct Header<'t, 'a> {
    pub name: Option<String>,
    pub summary: Option<String>,
    pub scale: f64,
    pub z: f64,
    pub output: Option<&'t Spanned<DeValue<'a>>>,
    pub nodes: Option<&'t Spanned<DeValue<'a>>>,
}

/// Reads the top-level keys of `top`: a problem for each unknown key,
/// wrong type or range, and for a missing or unsupported `version`.
pub(super) fn read_header<'t, 'a>(
    d: &mut Diags<'_>,
    top: &'t DeTable<'a>,
    whole: &Range<usize>,
) -> Header<'t, 'a> {
    let mut version = None;
    let mut name = None;
    let mut summary = None;
    let mut scale = 1.0;
    let mut z = 0.0;
    let mut output_val = None;
    let mut nodes_val = None;
    for (k, v) in top.iter() {
        let key = k.get_ref().as_ref();
        let kspan = k.span();
        match key {
            "version" => match as_int(v.get_ref()) {
                Some(VERSION) => version = Some(VERSION),
                _ => d.push(
                    ErrorKind::Version,
                    v.span(),
                    format!("unsupported version {}", toml_text(v.get_ref())),
                    "this version",
                    Some(format!("this proctex reads `version = {VERSION}`")),
                ),
            },
            "name" | "summary" => match v.get_ref().as_str() {
                Some(s) if key == "name" => name = Some(s.to_owned()),
                Some(s) => summary = Some(s.to_owned()),
                None => d.push(
                    ErrorKind::WrongType,
                    v.span(),
                    format!("`{key}` must be a string, found {}", type_name(v.get_ref())),
                    "expected a string",
                    None,
                ),
            },
            "scale" | "z" => match as_number(v.get_ref()) {
                Some(x) if key == "scale" && x.is_finite() && x > 0.0 && x <= 1e9 => scale = x,
                Some(x) if key == "z" && x.is_finite() && x.abs() <= 1e9 => z = x,
                Some(x) => d.push(
                    ErrorKind::OutOfRange,
                    v.span(),
                    format!("`{key}` = {x} is out of range"),
                    "out of range",
                    Some(if key == "scale" {
                        "allowed: (0, 1e9]".into()
                    } else {
                        "allowed: [-1e9, 1e9]".into()
                    }),
                ),
                None => d.push(
                    ErrorKind::WrongType,
                    v.span(),
                    format!("`{key}` must be a number, found {}", type_name(v.get_ref())),
                    "expected a number",
                    None,
                ),
            },
            "output" => output_val = Some(v),
            "nodes" => nodes_val = Some(v),
            _ => d.push(
                ErrorKind::UnknownKey,
                kspan,
                format!("unknown top-level key `{key}`"),
                "unknown key",
                Some(did_you_mean(key, TOP_KEYS.iter().copied()).map_or_else(
                    || format!("top-level keys are: {}", TOP_KEYS.join(", ")),
                    |s| format!("did you mean `{s}`?"),
                )),
            ),
        }
    }
    if version.is_none() && !d.problems.iter().any(|p| p.kind == ErrorKind::Version) {
        d.push(
            ErrorKind::Version,
            whole.clone(),
            "missing `version` key",
            "add `version = 1` at the top",
            Some(format!("start the file with `version = {VERSION}`")),
        );
    }
    Header {
        name,
        summary,
        scale,
        z,
        output: output_val,
        nodes: nodes_val,
    }
}

/// The declared nodes of the `[nodes]` value, unchecked.
pub(super) fn raw_nodes<'a>(
    d: &mut Diags<'_>,
    nodes: Option<&'a Spanned<DeValue<'a>>>,
) -> Vec<Raw<'a>> {
    let mut raws: Vec<Raw<'_>> = Vec::new();
    if let Some(v) = nodes {
        match v.get_ref() {
            DeValue::Table(t) => {
                for (k, nv) in t.iter() {
                    let nname = k.get_ref().as_ref();
                    match nv.get_ref() {
                        DeValue::Table(nt) => raws.push(Raw {
                            name: nname.to_owned(),
                            span: k.span(),
                            entries: nt
                                .iter()
                                .map(|(k, v)| Entry {
                                    key: k.get_ref().as_ref(),
                                    key_span: k.span(),
                                    value: v,
                                    off: 0,
                                })
                                .collect(),
                            inline: false,
                        }),
                        other => d.push(
                            ErrorKind::WrongType,
                            nv.span(),
                            format!("node `{nname}` must be a table, found {}", type_name(other)),
                            "expected a table with a `type` key",
                            None,
                        ),
                    }
                }
            }
            other => d.push(
                ErrorKind::WrongType,
                v.span(),
                format!("`nodes` must be a table, found {}", type_name(other)),
                "expected [nodes.NAME] tables",
                None,
            ),
        }
    }

    raws
}
