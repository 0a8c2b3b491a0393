//! Rewriting one parameter value in the text, keeping everything else
//! (comments, blank lines, key order, quoting, the other values' spelling)
//! as the user wrote it: a format-preserving edit through `toml_edit`.
//!
//! The parameter panel calls this when a slider moves. A node is named as
//! the graph names it: `turb` for `[nodes.turb]`, `layer.a` for the inline
//! table at key `a` of node `layer`. A value already in the text is
//! replaced in place (its surrounding whitespace and trailing comment
//! kept); a parameter left at its default is added at the end of its node.

use proctex_graph::{registry, ParamKind};
use serde_json::Value as Json;
use toml_edit::{DocumentMut, Item, TableLike, Value};

/// Why an edit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EditError {
    /// The text is not valid TOML, so no value can be located.
    #[error("the text is not valid TOML ({0}); fix it before using the panel")]
    Syntax(String),
    /// No node of this name in the text.
    #[error("no node `{0}` in the text")]
    NoNode(String),
    /// The node has no (known) `type`.
    #[error("node `{0}` has no known `type`")]
    NoType(String),
    /// The node type has no such parameter.
    #[error("node `{node}` ({ty}) has no parameter `{key}`")]
    NoParam {
        /// The node.
        node: String,
        /// Its type.
        ty: String,
        /// The key asked for.
        key: String,
    },
    /// The value does not fit the parameter.
    #[error("`{key}`: {message}")]
    BadValue {
        /// The key.
        key: String,
        /// What is wrong.
        message: String,
    },
}

/// The inline-or-standard table of node `name` under `[nodes]`.
fn find_node<'d>(nodes: &'d mut dyn TableLike, name: &str) -> Option<&'d mut dyn TableLike> {
    // A top-level node name may itself contain dots (a quoted key), so try
    // every key that is a prefix of `name` at a dot boundary.
    let keys: Vec<String> = nodes.iter().map(|(k, _)| k.to_owned()).collect();
    let key = keys.into_iter().find(|k| {
        name == k || (name.starts_with(k.as_str()) && name.as_bytes().get(k.len()) == Some(&b'.'))
    })?;
    let rest = &name[key.len()..];
    let mut t = nodes.get_mut(&key)?.as_table_like_mut()?;
    for seg in rest.split('.').filter(|s| !s.is_empty()) {
        t = t.get_mut(seg)?.as_table_like_mut()?;
    }
    Some(t)
}

fn num(key: &str, v: &Json) -> Result<f64, EditError> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| EditError::BadValue {
            key: key.into(),
            message: format!("expected a finite number, got {v}"),
        })
}

/// The TOML value for `v` as parameter kind `kind`.
fn to_value(key: &str, kind: ParamKind, v: &Json) -> Result<Value, EditError> {
    let bad = |m: String| EditError::BadValue {
        key: key.into(),
        message: m,
    };
    Ok(match kind {
        ParamKind::Number { .. } => Value::from(num(key, v)?),
        ParamKind::Int { .. } => {
            let x = num(key, v)?;
            if x.fract() != 0.0 || x.abs() > 9.0e15 {
                return Err(bad(format!("expected an integer, got {v}")));
            }
            Value::from(x as i64)
        }
        ParamKind::Bool => Value::from(
            v.as_bool()
                .ok_or_else(|| bad(format!("expected true or false, got {v}")))?,
        ),
        ParamKind::Choice(options) => {
            let s = v.as_str().unwrap_or_default();
            if !options.contains(&s) {
                return Err(bad(format!(
                    "expected one of {}, got {v}",
                    options.join(", ")
                )));
            }
            Value::from(s)
        }
        ParamKind::Text => Value::from(
            v.as_str()
                .ok_or_else(|| bad(format!("expected a string, got {v}")))?,
        ),
        ParamKind::Color | ParamKind::Vec3 => {
            let a = v
                .as_array()
                .filter(|a| a.len() == 3)
                .ok_or_else(|| bad(format!("expected three numbers, got {v}")))?;
            let mut arr = toml_edit::Array::new();
            for x in a {
                arr.push(num(key, x)?);
            }
            Value::Array(arr)
        }
        ParamKind::Mat3 | ParamKind::Stops | ParamKind::Input(_) => {
            return Err(bad(
                "this parameter is edited in the text, not from the panel".into(),
            ))
        }
    })
}

/// `text` with parameter `key` of node `node` set to `value`.
///
/// # Errors
/// [`EditError`] when the text is not TOML, the node or parameter does not
/// exist, or the value does not fit the parameter's kind.
pub fn set_param(text: &str, node: &str, key: &str, value: &Json) -> Result<String, EditError> {
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| EditError::Syntax(e.message().trim().to_owned()))?;
    let nodes = doc
        .get_mut("nodes")
        .and_then(Item::as_table_like_mut)
        .ok_or_else(|| EditError::NoNode(node.into()))?;
    let table = find_node(nodes, node).ok_or_else(|| EditError::NoNode(node.into()))?;
    let ty = table
        .get("type")
        .and_then(Item::as_str)
        .ok_or_else(|| EditError::NoType(node.into()))?
        .to_owned();
    let spec = registry::find(&ty).ok_or_else(|| EditError::NoType(node.into()))?;
    let (_, param) = spec.param(key).ok_or_else(|| EditError::NoParam {
        node: node.into(),
        ty: ty.clone(),
        key: key.into(),
    })?;
    let mut new = to_value(key, param.kind, value)?;
    match table.get_mut(key) {
        Some(Item::Value(old)) => {
            // Keep the spaces around the value and a trailing comment.
            *new.decor_mut() = old.decor().clone();
            *old = new;
        }
        Some(other) => {
            // A sub-table (`[nodes.n.key]`) or an inline node: replaced by
            // the constant.
            *other = Item::Value(new);
        }
        None => {
            table.insert(key, Item::Value(new));
        }
    }
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    const SRC: &str = r#"version = 1   # the format
scale = 4.0

[output]
color = "marble"

# the noise under the veins
[nodes.turb]
type = "turbulence"
dims = 3
frequency = 0.7    # cells per unit
octaves = 6

[nodes.layer]          # D + 2 Turb
type = "add"
a = { type = "mul", a = 1.1, b = { type = "plane_distance", normal = [1.0, 0.6, 0.3] } }
b = { type = "mul", a = 2.0, b = "turb" }

[nodes.marble]
type = "ramp"
input = "layer"
"#;

    /// The lines of `a` that differ from `b` (same line count).
    fn changed_lines<'a>(a: &'a str, b: &'a str) -> Vec<(&'a str, &'a str)> {
        assert_eq!(a.lines().count(), b.lines().count(), "{b}");
        a.lines().zip(b.lines()).filter(|(x, y)| x != y).collect()
    }

    #[test]
    fn a_value_changes_and_nothing_else() {
        let out = set_param(SRC, "turb", "frequency", &json!(1.25)).unwrap();
        assert_eq!(
            changed_lines(SRC, &out),
            [(
                "frequency = 0.7    # cells per unit",
                "frequency = 1.25    # cells per unit"
            )]
        );
        let out = set_param(SRC, "turb", "octaves", &json!(8)).unwrap();
        assert_eq!(changed_lines(SRC, &out), [("octaves = 6", "octaves = 8")]);
    }

    #[test]
    fn inline_nodes_are_reached_by_their_graph_name() {
        let out = set_param(SRC, "layer.a", "a", &json!(0.5)).unwrap();
        assert_eq!(
            changed_lines(SRC, &out),
            [(
                r#"a = { type = "mul", a = 1.1, b = { type = "plane_distance", normal = [1.0, 0.6, 0.3] } }"#,
                r#"a = { type = "mul", a = 0.5, b = { type = "plane_distance", normal = [1.0, 0.6, 0.3] } }"#
            )]
        );
        let out = set_param(SRC, "layer.a.b", "normal", &json!([0.0, 1.0, 0.0])).unwrap();
        assert!(out.contains("normal = [0.0, 1.0, 0.0] }"), "{out}");
        assert!(out.parse::<DocumentMut>().is_ok());
    }

    #[test]
    fn a_default_parameter_is_added_to_its_node() {
        let out = set_param(SRC, "turb", "gain", &json!(0.4)).unwrap();
        assert!(out.contains("octaves = 6\ngain = 0.4\n"), "{out}");
        // Comments and the following table are untouched.
        assert!(out.contains("[nodes.layer]          # D + 2 Turb\n"));
        assert!(out.starts_with("version = 1   # the format\n"));
        let g = proctex_graph::Graph::parse("t.toml", &out, &[]);
        assert!(g.is_ok(), "{}", g.unwrap_err().plain());
    }

    #[test]
    fn kinds_are_checked() {
        assert!(matches!(
            set_param(SRC, "turb", "octaves", &json!(2.5)),
            Err(EditError::BadValue { .. })
        ));
        assert!(matches!(
            set_param(SRC, "turb", "frequency", &json!("x")),
            Err(EditError::BadValue { .. })
        ));
        assert!(matches!(
            set_param(SRC, "turb", "nope", &json!(1)),
            Err(EditError::NoParam { .. })
        ));
        assert!(matches!(
            set_param(SRC, "nothing", "frequency", &json!(1)),
            Err(EditError::NoNode(_))
        ));
        assert!(matches!(
            set_param("version = [", "a", "b", &json!(1)),
            Err(EditError::Syntax(_))
        ));
    }

    #[test]
    fn choices_and_flags() {
        let src = "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"fbm\"\nbase = \"perlin\"\n";
        let spec = registry::find("fbm").unwrap();
        let choice = spec
            .params
            .iter()
            .find_map(|p| match p.kind {
                ParamKind::Choice(o) => Some((p.name, o)),
                _ => None,
            })
            .unwrap();
        let out = set_param(src, "n", choice.0, &json!(choice.1[choice.1.len() - 1])).unwrap();
        assert!(out.contains(&format!(
            "{} = \"{}\"",
            choice.0,
            choice.1[choice.1.len() - 1]
        )));
        assert!(set_param(src, "n", choice.0, &json!("no-such-choice")).is_err());
    }
}
