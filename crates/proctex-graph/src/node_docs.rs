//! The node reference, generated from the [`NodeSpec`]s: plain text for
//! `proctex nodes` and Markdown for `docs/nodes.md`.

use crate::registry;
use crate::spec::{DefaultValue, NodeSpec, ParamKind, Tiling};
use std::fmt::Write as _;

fn kind(k: &ParamKind) -> String {
    match k {
        ParamKind::Number { range, varying } => {
            let r = if *range == proctex::Range::finite() {
                String::new()
            } else {
                format!(" in {range}")
            };
            format!(
                "{}{r}",
                if *varying {
                    "number or scalar node"
                } else {
                    "number"
                }
            )
        }
        ParamKind::Int { min, max } => format!("integer in [{min}, {max}]"),
        ParamKind::Bool => "true/false".into(),
        ParamKind::Choice(o) => format!(
            "one of {}",
            o.iter()
                .map(|s| format!("\"{s}\""))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        ParamKind::Text => "string".into(),
        ParamKind::Color => "[r, g, b] or colour node".into(),
        ParamKind::Vec3 => "[x, y, z]".into(),
        ParamKind::Mat3 => "9 numbers (row-major 3x3)".into(),
        ParamKind::Stops => "[[position, r, g, b], ...]".into(),
        ParamKind::Input(t) => format!("{t} node"),
    }
}

fn default(d: &DefaultValue) -> String {
    match d {
        DefaultValue::Required => "required".into(),
        DefaultValue::Num(x) => format!("{x}"),
        DefaultValue::Int(x) => format!("{x}"),
        DefaultValue::Bool(b) => format!("{b}"),
        DefaultValue::Text(s) => format!("\"{s}\""),
        DefaultValue::Color(c) => format!("[{}, {}, {}]", c[0], c[1], c[2]),
        DefaultValue::Vec3(v) => format!("[{}, {}, {}]", v[0], v[1], v[2]),
        DefaultValue::Coordinates => "image coordinates".into(),
        DefaultValue::Absent => "none".into(),
    }
}

fn tiling(t: Tiling) -> &'static str {
    match t {
        Tiling::Transparent => "tiles when its inputs do",
        Tiling::Variant => "periodic variant under --tileable",
        Tiling::Never => "cannot be used with --tileable (except where noted)",
    }
}

/// `proctex nodes` text: every node type with its parameters.
#[must_use]
pub fn text() -> String {
    let mut s = String::new();
    for spec in registry::all() {
        let _ = writeln!(
            s,
            "{} ({}, -> {}): {}",
            spec.name, spec.category, spec.output, spec.summary
        );
        params_text(&mut s, spec);
    }
    s
}

/// One node type as text (for `proctex nodes NAME`).
#[must_use]
pub fn text_one(spec: &NodeSpec) -> String {
    let mut s = format!(
        "{} ({}, -> {}): {}\n  tiling: {}\n",
        spec.name,
        spec.category,
        spec.output,
        spec.summary,
        tiling(spec.tiling)
    );
    params_text(&mut s, spec);
    s
}

/// The node's parameters, one indented line each.
fn params_text(s: &mut String, spec: &NodeSpec) {
    for p in spec.params {
        let _ = writeln!(
            s,
            "    {:<12} {} (default {}): {}",
            p.name,
            kind(&p.kind),
            default(&p.default),
            p.doc
        );
    }
}

/// The Markdown node reference (`docs/nodes.md`).
#[must_use]
pub fn markdown() -> String {
    let mut s = String::from(
        "# Node reference\n\n<!-- Generated from the node descriptions by `proctex nodes --markdown`; do not edit. \
         A test checks it is up to date. -->\n\n\
         Every node has a `type` key and the parameters below. A parameter marked \
         \"number or scalar node\" takes a constant, the name of a scalar node, or an inline \
         table `{ type = \"...\", ... }`. See [format.md](format.md) for the file layout.\n",
    );
    let mut cat = "";
    for spec in registry::all() {
        if spec.category != cat {
            cat = spec.category;
            let _ = write!(s, "\n## {cat}\n");
        }
        let _ = write!(
            s,
            "\n### `{}`\n\n{}. Output: {}; {}.\n\n",
            spec.name,
            spec.summary[..1].to_uppercase() + &spec.summary[1..],
            spec.output,
            tiling(spec.tiling)
        );
        if spec.params.is_empty() {
            s.push_str("No parameters.\n");
            continue;
        }
        s.push_str("| key | accepts | default | meaning |\n| --- | --- | --- | --- |\n");
        for p in spec.params {
            let _ = writeln!(
                s,
                "| `{}` | {} | {} | {} |",
                p.name,
                kind(&p.kind).replace('|', "\\|"),
                default(&p.default),
                p.doc.replace('|', "\\|")
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    /// `docs/nodes.md` is generated from the specs; this keeps it current.
    /// Set `PROCTEX_BLESS=1` to rewrite it.
    #[test]
    fn docs_nodes_md_is_up_to_date() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/nodes.md");
        let want = super::markdown();
        if std::env::var_os("PROCTEX_BLESS").is_some() {
            std::fs::write(path, &want).unwrap();
        }
        let have = std::fs::read_to_string(path).unwrap_or_default();
        assert!(have == want, "docs/nodes.md is stale: run `PROCTEX_BLESS=1 cargo test -p proctex-graph docs_nodes` or `proctex nodes --markdown > docs/nodes.md`");
    }

    #[test]
    fn text_lists_every_node_and_key() {
        let t = super::text();
        for s in crate::registry::all() {
            assert!(t.contains(&format!("{} (", s.name)), "{}", s.name);
            for p in s.params {
                assert!(t.contains(p.name), "{}.{}", s.name, p.name);
            }
        }
    }
}
