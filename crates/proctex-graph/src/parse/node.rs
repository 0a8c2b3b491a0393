//! Checking one node: its `type`, then each `key = value` against the
//! type's [`ParamSpec`] (kind, range), then defaults and required
//! parameters. A string or inline table in a node slot becomes a pending
//! reference; an inline table becomes a raw node of its own, checked
//! after this one.

use super::refs::Pending;
use super::set::{apply_sets, Set};
use super::value::{as_int, as_number, numbers, shift, toml_text, type_name, Entry, Raw};
use super::{Arg, Node};
use crate::error::{did_you_mean, Diags, ErrorKind};
use crate::registry;
use crate::spec::{DefaultValue, NodeSpec, ParamKind, ParamSpec, ValueType};
use std::ops::Range;
use toml::de::DeValue;

/// Checks raw node `raws[i]`; `None` if it has problems (each reported).
pub(super) fn check_node<'a>(
    d: &mut Diags<'_>,
    raws: &mut Vec<Raw<'a>>,
    i: usize,
    pending: &mut Vec<Pending>,
    sets: &mut [Set<'a>],
) -> Option<Node> {
    let name = raws[i].name.clone();
    let spec = node_type(d, &raws[i])?;
    let mut args: Vec<Option<Arg>> = vec![None; spec.params.len()];
    let mut arg_spans: Vec<Option<Range<usize>>> = vec![None; spec.params.len()];
    let mut ok = true;
    for ei in 0..raws[i].entries.len() {
        let (key, key_span, value, off) = {
            let e = &raws[i].entries[ei];
            (e.key, e.key_span.clone(), e.value, e.off)
        };
        if key == "type" {
            continue;
        }
        let Some((pi, ps)) = spec.param(key) else {
            unknown_key(d, &name, spec, key, key_span);
            ok = false;
            continue;
        };
        let cx = Value {
            name: &name,
            spec,
            key,
            ps,
            span: shift(value.span(), off),
            v: value.get_ref(),
            off,
        };
        let mut link = Link {
            raws: &mut *raws,
            pending: &mut *pending,
            sets: &mut *sets,
            node: i,
            param: pi,
        };
        match convert(d, &cx, &mut link) {
            Some(a) => {
                args[pi] = Some(a);
                arg_spans[pi] = Some(cx.span.clone());
            }
            None => ok = false,
        }
    }
    let args = with_defaults(d, spec, &raws[i], args, ok);
    Some(Node {
        name,
        spec,
        args,
        span: raws[i].span.clone(),
        arg_spans,
    })
}

/// The node type `r`'s `type` key names, or a problem.
fn node_type(d: &mut Diags<'_>, r: &Raw<'_>) -> Option<&'static NodeSpec> {
    let name = &r.name;
    let Some((tyv, toff)) = r
        .entries
        .iter()
        .find(|e| e.key == "type")
        .map(|e| (e.value, e.off))
    else {
        d.push(
            ErrorKind::MissingParam,
            r.span.clone(),
            format!("node `{name}` has no `type`"),
            "missing `type = \"...\"`",
            Some("see `proctex nodes` for the node types".into()),
        );
        return None;
    };
    let Some(tname) = tyv.get_ref().as_str() else {
        d.push(
            ErrorKind::WrongType,
            shift(tyv.span(), toff),
            format!(
                "node `{name}`: `type` must be a string, found {}",
                type_name(tyv.get_ref())
            ),
            "expected a node type name",
            None,
        );
        return None;
    };
    let spec = registry::find(tname);
    if spec.is_none() {
        d.push(
            ErrorKind::UnknownType,
            shift(tyv.span(), toff),
            format!("node `{name}`: unknown node type `{tname}`"),
            "unknown type",
            Some(
                d.suggest(tname, registry::all().iter().map(|s| s.name))
                    .map_or_else(
                        || "see `proctex nodes` for the node types".to_owned(),
                        |s| format!("did you mean `{s}`?"),
                    ),
            ),
        );
    }
    spec
}

fn unknown_key(d: &mut Diags<'_>, name: &str, spec: &NodeSpec, key: &str, span: Range<usize>) {
    d.push(
        ErrorKind::UnknownKey,
        span,
        format!("node `{name}` ({}): unknown key `{key}`", spec.name),
        "unknown key",
        Some(
            did_you_mean(key, spec.params.iter().map(|p| p.name)).map_or_else(
                || {
                    format!(
                        "`{}` takes: {}",
                        spec.name,
                        spec.params
                            .iter()
                            .map(|p| p.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                },
                |s| format!("did you mean `{s}`?"),
            ),
        ),
    );
}

/// One parameter value being checked, and how its problems are worded.
struct Value<'x, 'a> {
    name: &'x str,
    spec: &'static NodeSpec,
    key: &'x str,
    ps: &'static ParamSpec,
    /// The value's span in the combined source.
    span: Range<usize>,
    v: &'a DeValue<'a>,
    /// Offset of the value's own spans (a `--set` or inline table).
    off: usize,
}

impl Value<'_, '_> {
    /// "`key` expects {expected}, found {type}".
    fn wrong(&self, d: &mut Diags<'_>, expected: &str) {
        d.push(
            ErrorKind::WrongType,
            self.span.clone(),
            format!(
                "node `{}` ({}): `{}` expects {expected}, found {}",
                self.name,
                self.spec.name,
                self.key,
                type_name(self.v)
            ),
            format!("expected {expected}"),
            Some(self.ps.doc.to_owned()),
        );
    }

    /// "`key` = {shown} is out of range", allowed: {allowed}.
    fn range(&self, d: &mut Diags<'_>, shown: &str, allowed: &str) {
        d.push(
            ErrorKind::OutOfRange,
            self.span.clone(),
            format!(
                "node `{}` ({}): `{}` = {shown} is out of range",
                self.name, self.spec.name, self.key
            ),
            "out of range",
            Some(format!("allowed: {allowed}")),
        );
    }
}

/// Where a reference made by parameter `param` of node `node` goes.
struct Link<'l, 'a> {
    raws: &'l mut Vec<Raw<'a>>,
    pending: &'l mut Vec<Pending>,
    sets: &'l mut [Set<'a>],
    node: usize,
    param: usize,
}

impl<'a> Link<'_, 'a> {
    /// A string (a node name) or an inline table (a node of its own,
    /// named `node.key`) as a pending reference to a `want` node; `None`
    /// for any other value.
    fn reference(&mut self, cx: &Value<'_, 'a>, want: ValueType) -> Option<Arg> {
        let target = match cx.v {
            DeValue::String(s) => s.to_string(),
            DeValue::Table(t) => {
                let iname = format!("{}.{}", cx.name, cx.key);
                let off = cx.off;
                let mut r = Raw {
                    name: iname.clone(),
                    span: cx.span.clone(),
                    entries: t
                        .iter()
                        .map(|(k, v)| Entry {
                            key: k.get_ref().as_ref(),
                            key_span: shift(k.span(), off),
                            value: v,
                            off,
                        })
                        .collect(),
                    inline: true,
                };
                apply_sets(&mut r, self.sets);
                self.raws.push(r);
                iname
            }
            _ => return None,
        };
        self.pending.push(Pending::Ref {
            node: self.node,
            param: self.param,
            target,
            span: cx.span.clone(),
            want,
        });
        Some(Arg::Absent)
    }
}

/// The checked value of `cx` for its parameter's kind, or `None` after
/// reporting why not.
fn convert<'a>(d: &mut Diags<'_>, cx: &Value<'_, 'a>, link: &mut Link<'_, 'a>) -> Option<Arg> {
    let v = cx.v;
    match cx.ps.kind {
        ParamKind::Number { range: r, varying } => match as_number(v) {
            Some(x) if r.contains(x) => Some(Arg::Num(x)),
            Some(x) => {
                cx.range(d, &proctex::param::fmt_num(x), &r.to_string());
                None
            }
            None if varying => {
                let r = link.reference(cx, ValueType::Scalar);
                if r.is_none() {
                    cx.wrong(d, "a number or a scalar node (name or inline table)");
                }
                r
            }
            None => {
                cx.wrong(d, "a number (this parameter cannot vary in space)");
                None
            }
        },
        ParamKind::Int { min, max } => {
            let allowed = format!("integers in [{min}, {max}]");
            match as_int(v) {
                Some(x) if x >= min && x <= max => Some(Arg::Int(x)),
                Some(x) => {
                    cx.range(d, &x.to_string(), &allowed);
                    None
                }
                // An integer TOML holds but i64 does not: out of range,
                // not a wrong type.
                None if matches!(v, DeValue::Integer(_)) => {
                    cx.range(d, &toml_text(v), &allowed);
                    None
                }
                None => {
                    cx.wrong(d, "an integer");
                    None
                }
            }
        }
        ParamKind::Bool => {
            if let DeValue::Boolean(b) = v {
                Some(Arg::Bool(*b))
            } else {
                cx.wrong(d, "true or false");
                None
            }
        }
        ParamKind::Choice(options) => match v.as_str() {
            Some(s) if options.contains(&s) => Some(Arg::Text(s.to_owned())),
            Some(s) => {
                d.push(
                    ErrorKind::OutOfRange,
                    cx.span.clone(),
                    format!(
                        "node `{}` ({}): `{}` = \"{s}\" is not one of {}",
                        cx.name,
                        cx.spec.name,
                        cx.key,
                        options.join(", ")
                    ),
                    "not an allowed choice",
                    did_you_mean(s, options.iter().copied())
                        .map(|c| format!("did you mean \"{c}\"?")),
                );
                None
            }
            None => {
                cx.wrong(d, &format!("one of the strings {}", options.join(", ")));
                None
            }
        },
        ParamKind::Text => match v.as_str() {
            Some(s) => Some(Arg::Text(s.to_owned())),
            None => {
                cx.wrong(d, "a string");
                None
            }
        },
        ParamKind::Color if !matches!(v, DeValue::Array(_)) => {
            let r = link.reference(cx, ValueType::Color);
            if r.is_none() {
                cx.wrong(d, "[r, g, b] or a colour node");
            }
            r
        }
        ParamKind::Color | ParamKind::Vec3 | ParamKind::Mat3 | ParamKind::Stops => array(d, cx),
        ParamKind::Input(t) => {
            let r = link.reference(cx, t);
            if r.is_none() {
                cx.wrong(d, &format!("a {t} node (name or inline table)"));
            }
            r
        }
    }
}

/// The array-valued kinds: a colour, a vector, a 3x3 matrix, ramp stops.
fn array(d: &mut Diags<'_>, cx: &Value<'_, '_>) -> Option<Arg> {
    let finite = |c: &[f64], bound: f64| c.iter().all(|x| x.is_finite() && x.abs() <= bound);
    let a = match cx.v {
        DeValue::Array(a) => Some(a),
        _ => None,
    };
    match cx.ps.kind {
        ParamKind::Color => match a.and_then(|a| numbers(a, 3)) {
            Some(c) if finite(&c, 1e6) => Some(Arg::Color([c[0] as f32, c[1] as f32, c[2] as f32])),
            Some(_) => {
                cx.range(d, "this colour", "finite components");
                None
            }
            None => {
                cx.wrong(d, "[r, g, b] (three numbers) or a colour node");
                None
            }
        },
        ParamKind::Vec3 => match a.map(|a| numbers(a, 3)) {
            Some(Some(c)) if finite(&c, 1e9) => Some(Arg::Vec3([c[0], c[1], c[2]])),
            Some(_) => {
                cx.wrong(d, "[x, y, z] (three finite numbers)");
                None
            }
            None => {
                cx.wrong(d, "[x, y, z]");
                None
            }
        },
        ParamKind::Mat3 => match a.map(|a| numbers(a, 9)) {
            Some(Some(c)) if finite(&c, 1e9) => {
                let mut m = [0.0; 9];
                m.copy_from_slice(&c);
                Some(Arg::Mat3(m))
            }
            Some(_) => {
                cx.wrong(d, "nine finite numbers (a row-major 3x3 matrix)");
                None
            }
            None => {
                cx.wrong(d, "an array of nine numbers");
                None
            }
        },
        _ => match a.filter(|a| !a.is_empty()) {
            Some(a) => {
                let stops: Option<Vec<[f32; 4]>> = a
                    .iter()
                    .map(|s| match s.get_ref() {
                        DeValue::Array(sa) => numbers(sa, 4)
                            .filter(|c| finite(c, 1e6))
                            .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32, c[3] as f32]),
                        _ => None,
                    })
                    .collect();
                match stops {
                    None => {
                        cx.wrong(d, "stops [[position, r, g, b], ...] of finite numbers");
                        None
                    }
                    Some(s) if s.windows(2).any(|w| w[1][0] < w[0][0]) => {
                        cx.range(d, "these stops", "positions in non-decreasing order");
                        None
                    }
                    Some(s) => Some(Arg::Stops(s)),
                }
            }
            None => {
                cx.wrong(d, "a non-empty array of [position, r, g, b]");
                None
            }
        },
    }
}

/// Every parameter's value: the checked one, else the spec's default; a
/// missing required parameter is a problem (when the node was otherwise
/// fine, or the key was not given at all: a bad value was reported
/// already).
fn with_defaults(
    d: &mut Diags<'_>,
    spec: &NodeSpec,
    r: &Raw<'_>,
    mut args: Vec<Option<Arg>>,
    mut ok: bool,
) -> Vec<Arg> {
    let mut out = Vec::with_capacity(spec.params.len());
    for (pi, ps) in spec.params.iter().enumerate() {
        let a = match args[pi].take() {
            Some(a) => a,
            None => match ps.default {
                DefaultValue::Required => {
                    if ok || !r.entries.iter().any(|e| e.key == ps.name) {
                        d.push(
                            ErrorKind::MissingParam,
                            r.span.clone(),
                            format!(
                                "node `{}` ({}): missing required `{}`",
                                r.name, spec.name, ps.name
                            ),
                            format!("needs `{}`", ps.name),
                            Some(ps.doc.to_owned()),
                        );
                    }
                    ok = false;
                    Arg::Absent
                }
                DefaultValue::Num(x) => Arg::Num(x),
                DefaultValue::Int(x) => Arg::Int(x),
                DefaultValue::Bool(b) => Arg::Bool(b),
                DefaultValue::Text(s) => Arg::Text(s.to_owned()),
                DefaultValue::Color(c) => Arg::Color(c),
                DefaultValue::Vec3(v) => Arg::Vec3(v),
                DefaultValue::Coordinates => Arg::Coordinates,
                DefaultValue::Absent => Arg::Absent,
            },
        };
        out.push(a);
    }
    out
}
