//! References between nodes: the name index, resolving each reference a
//! parameter or an output makes (with its expected value type), and the
//! cycle check.

use super::value::{type_name, Raw};
use super::{implicit_time_node, Arg, Node, Output};
use crate::error::{Diags, ErrorKind};
use crate::spec::ValueType;
use std::collections::HashMap;
use std::ops::Range;
use toml::de::DeValue;
use toml::Spanned;

pub(super) enum Pending {
    Ref {
        node: usize,
        param: usize,
        target: String,
        span: Range<usize>,
        want: ValueType,
    },
}

/// Every node's index by name, refusing an inline node's `parent.key`
/// that equals a declared name.
pub(super) fn name_index<'r>(d: &mut Diags<'_>, raws: &'r [Raw<'_>]) -> HashMap<&'r str, usize> {
    // Names of every node (for references and suggestions). Declared names
    // are unique (TOML keys); an inline node's `parent.key` can still equal
    // a declared name with a dot in it, and references by that name would
    // be ambiguous (they once reported a false cycle): refuse the clash.
    let mut index: HashMap<&str, usize> = HashMap::with_capacity(raws.len());
    for (i, r) in raws.iter().enumerate() {
        if let Some(&first) = index.get(r.name.as_str()) {
            let (declared, inline) = if raws[first].inline {
                (i, first)
            } else {
                (first, i)
            };
            d.push(
                ErrorKind::NameClash,
                raws[declared].span.clone(),
                format!(
                    "node `{}` has the name of an inline node: the table at line {} is named `{}` too",
                    r.name,
                    crate::error::line_col(d.src, raws[inline].span.start).0,
                    r.name
                ),
                "this name is taken by an inline node",
                Some("inline nodes are named `parent.key`; rename the declared node (for example without the dot)".into()),
            );
            continue;
        }
        index.insert(r.name.as_str(), i);
    }
    index
}

/// Points each pending reference at its node (checking its value type),
/// or reports it missing. `time` names the bake's time without a
/// declaration (one implicit node, appended to `nodes`, shared by every
/// reference), unless a node has that name.
pub(super) fn resolve(
    d: &mut Diags<'_>,
    raws: &[Raw<'_>],
    index: &HashMap<&str, usize>,
    nodes: &mut Vec<Option<Node>>,
    pending: &[Pending],
) {
    let mut implicit_time: Option<usize> = None;
    for p in pending {
        let Pending::Ref {
            node,
            param,
            target,
            span,
            want,
        } = p;
        let found = match index.get(target.as_str()) {
            Some(&t) => Some(t),
            None if target == crate::time::NODE => Some(*implicit_time.get_or_insert_with(|| {
                nodes.push(Some(implicit_time_node(span.clone())));
                nodes.len() - 1
            })),
            None => None,
        };
        match found {
            Some(t) => {
                let target_spec = nodes[t].as_ref().map(|tn| tn.spec);
                if let (Some(tspec), Some(n)) = (target_spec, nodes[*node].as_mut()) {
                    if tspec.output != *want {
                        d.push(
                            ErrorKind::WrongType,
                            span.clone(),
                            format!(
                                "node `{}`: `{}` expects a {want} node, but `{target}` ({}) is a {}",
                                n.name, n.spec.params[*param].name, tspec.name, tspec.output
                            ),
                            format!("a {} node", tspec.output),
                            None,
                        );
                    }
                    n.args[*param] = Arg::Ref(t);
                }
            }
            None => {
                let n = &raws[*node].name;
                d.push(
                    ErrorKind::MissingReference,
                    span.clone(),
                    format!("node `{n}`: reference to a missing node `{target}`"),
                    "no node of this name",
                    d.suggest(target, raws.iter().map(|r| r.name.as_str()))
                        .map(|s| format!("did you mean `{s}`?")),
                );
            }
        }
    }
}

/// The outputs `output` declares (a node name, or a table of them),
/// each resolved through `index`; `whole` is the span a missing `output`
/// key points at.
pub(super) fn outputs(
    d: &mut Diags<'_>,
    output: Option<&Spanned<DeValue<'_>>>,
    whole: &Range<usize>,
    index: &HashMap<&str, usize>,
    nodes: &[Option<Node>],
    raws: &[Raw<'_>],
) -> Vec<Output> {
    let mut outputs = Vec::new();
    let mut out_refs: Vec<(String, &str, Range<usize>)> = Vec::new();
    match output {
        None => d.push(ErrorKind::NoOutput, whole.clone(), "the file declares no output", "no `output` key", Some("add `output = \"NODE\"` or an [output] table (color = \"NODE\", height = \"NODE\")".into())),
        Some(v) => match v.get_ref() {
            DeValue::String(s) => out_refs.push(("color".into(), s.as_ref(), v.span())),
            DeValue::Table(t) if !t.is_empty() => {
                for (k, ov) in t.iter() {
                    match ov.get_ref() {
                        DeValue::String(s) => out_refs.push((k.get_ref().to_string(), s.as_ref(), ov.span())),
                        other => d.push(ErrorKind::WrongType, ov.span(), format!("output `{}` must name a node, found {}", k.get_ref(), type_name(other)), "expected a node name", None),
                    }
                }
            }
            DeValue::Table(_) => d.push(ErrorKind::NoOutput, v.span(), "the [output] table is empty", "no outputs", None),
            other => d.push(ErrorKind::WrongType, v.span(), format!("`output` must be a node name or a table, found {}", type_name(other)), "expected a string or table", None),
        },
    }
    for (oname, target, span) in out_refs {
        match index.get(target) {
            Some(&t) => {
                if let Some(n) = &nodes[t] {
                    if n.spec.output == ValueType::Points {
                        d.push(ErrorKind::WrongType, span, format!("output `{oname}`: `{target}` is a domain node, not a scalar or colour"), "a domain node", None);
                    } else {
                        outputs.push(Output {
                            name: oname,
                            node: t,
                            ty: n.spec.output,
                            span,
                        });
                    }
                }
            }
            None => d.push(
                ErrorKind::MissingReference,
                span,
                format!("output `{oname}`: reference to a missing node `{target}`"),
                "no node of this name",
                d.suggest(target, raws.iter().map(|r| r.name.as_str()))
                    .map(|s| format!("did you mean `{s}`?")),
            ),
        }
    }

    outputs
}

/// Reports a reference cycle (the first found), once.
pub(super) fn find_cycles(d: &mut Diags<'_>, nodes: &[&Node], pending: &[Pending]) {
    // 0 = unvisited, 1 = on stack, 2 = done.
    let mut state = vec![0u8; nodes.len()];
    let mut reported = false;
    for start in 0..nodes.len() {
        if state[start] != 0 || reported {
            continue;
        }
        // Iterative DFS keeping the path.
        let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
        state[start] = 1;
        while let Some(&mut (n, ref mut next)) = stack.last_mut() {
            let refs: Vec<(usize, usize)> = nodes[n]
                .args
                .iter()
                .enumerate()
                .filter_map(|(pi, a)| {
                    if let Arg::Ref(t) = a {
                        Some((pi, *t))
                    } else {
                        None
                    }
                })
                .collect();
            if *next < refs.len() {
                let (pi, t) = refs[*next];
                *next += 1;
                if state[t] == 1 {
                    let pos = stack.iter().position(|(s, _)| *s == t).unwrap_or(0);
                    let mut path: Vec<&str> = stack[pos..]
                        .iter()
                        .map(|(s, _)| nodes[*s].name.as_str())
                        .collect();
                    path.push(&nodes[t].name);
                    let span = pending
                        .iter()
                        .find_map(|p| {
                            let Pending::Ref {
                                node, param, span, ..
                            } = p;
                            (*node == n && *param == pi).then(|| span.clone())
                        })
                        .unwrap_or_else(|| nodes[n].span.clone());
                    d.push(
                        ErrorKind::Cycle,
                        span,
                        format!("cycle: {}", path.join(" -> ")),
                        "this reference closes the cycle",
                        Some("a node cannot depend on itself".into()),
                    );
                    reported = true;
                    break;
                } else if state[t] == 0 {
                    state[t] = 1;
                    stack.push((t, 0));
                }
            } else {
                state[n] = 2;
                stack.pop();
            }
        }
    }
}
