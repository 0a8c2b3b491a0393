//! Node metadata for the page: every node type's parameters (kind, range,
//! default, doc) from the same [`NodeSpec`]s that drive parsing and
//! `proctex nodes`, and the current values of a parsed graph's nodes for
//! the parameter panel.

use proctex_graph::parse::Arg;
use proctex_graph::spec::DefaultValue as D;
use proctex_graph::{registry, Graph, NodeSpec, ParamKind, ParamSpec};
use serde_json::{json, Value};

/// A byte range of `src` in UTF-16 code units (the editor's positions).
fn u16_range(src: &str, r: &std::ops::Range<usize>) -> [usize; 2] {
    [
        crate::diag::utf16_offset(src, r.start),
        crate::diag::utf16_offset(src, r.end),
    ]
}

fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// A parameter's kind as JSON: `{"type": "number", "min", "max",
/// "min_open", "max_open", "range", "varying"}` (`range` as `proctex nodes`
/// and the diagnostics print it, e.g. `"(0, 1]"`; null when any finite
/// number is allowed), `{"type": "int", ...}`, `{"type": "choice",
/// "options"}`, ...
#[must_use]
pub fn kind(k: &ParamKind) -> Value {
    match *k {
        ParamKind::Number { range, varying } => {
            let text = (range != proctex::Range::finite()).then(|| range.to_string());
            json!({"type": "number", "min": finite(range.min), "max": finite(range.max),
                   "min_open": range.min_end == proctex::param::End::Open,
                   "max_open": range.max_end == proctex::param::End::Open,
                   "range": text, "varying": varying})
        }
        ParamKind::Int { min, max } => json!({"type": "int", "min": min, "max": max}),
        ParamKind::Bool => json!({"type": "bool"}),
        ParamKind::Choice(o) => json!({"type": "choice", "options": o}),
        ParamKind::Text => json!({"type": "text"}),
        ParamKind::Color => json!({"type": "color"}),
        ParamKind::Vec3 => json!({"type": "vec3"}),
        ParamKind::Mat3 => json!({"type": "mat3"}),
        ParamKind::Stops => json!({"type": "stops"}),
        ParamKind::Input(t) => json!({"type": "input", "of": t.to_string()}),
    }
}

fn default(d: &D) -> Value {
    match *d {
        D::Required => json!({"required": true}),
        D::Num(x) => finite(x),
        D::Int(i) => json!(i),
        D::Bool(b) => json!(b),
        D::Text(t) => json!(t),
        D::Color(c) => json!(c),
        D::Vec3(v) => json!(v),
        D::Coordinates => json!("coordinates"),
        D::Absent => Value::Null,
    }
}

fn param(p: &ParamSpec) -> Value {
    json!({
        "name": p.name,
        "kind": kind(&p.kind),
        "default": default(&p.default),
        "doc": p.doc,
    })
}

fn spec(s: &NodeSpec) -> Value {
    json!({
        "name": s.name,
        "category": s.category,
        "summary": s.summary,
        "output": s.output.to_string(),
        "params": s.params.iter().map(param).collect::<Vec<_>>(),
    })
}

/// Every node type.
#[must_use]
pub fn all_specs() -> Value {
    Value::Array(registry::all().iter().map(|s| spec(s)).collect())
}

/// The nodes of `g` with their current values, in file order, for the
/// panel. Nodes the server added (a normal-map view) are left out.
#[must_use]
pub fn panel(g: &Graph) -> Value {
    let nodes: Vec<Value> = g
        .nodes
        .iter()
        .filter(|n| !(n.spec.name == "normal_map" && n.arg_spans.iter().all(Option::is_none)))
        .map(|n| {
            let params: Vec<Value> = n
                .spec
                .params
                .iter()
                .zip(&n.args)
                .zip(&n.arg_spans)
                .map(|((p, a), span)| {
                    let value = match a {
                        Arg::Num(x) => finite(*x),
                        Arg::Int(i) => json!(i),
                        Arg::Bool(b) => json!(b),
                        Arg::Text(t) => json!(t),
                        Arg::Color(c) => json!(c),
                        Arg::Vec3(v) => json!(v),
                        Arg::Mat3(m) => json!(m),
                        Arg::Stops(s) => json!(s),
                        Arg::Ref(i) => json!({"ref": g.nodes[*i].name}),
                        Arg::Coordinates | Arg::Absent => Value::Null,
                    };
                    json!({
                        "name": p.name,
                        "value": value,
                        "given": span.is_some(),
                        "span": span.as_ref().map(|s| [s.start, s.end]),
                        "range16": span.as_ref().map(|s| u16_range(&g.src, s)),
                    })
                })
                .collect();
            json!({
                "name": n.name,
                "type": n.spec.name,
                "range16": u16_range(&g.src, &n.span),
                "inline": n.name.contains('.') && g.node(n.name.split('.').next().unwrap_or("")).is_some(),
                "params": params,
            })
        })
        .collect();
    let outputs: Vec<Value> = g
        .outputs
        .iter()
        .map(|o| json!({"name": o.name, "type": o.ty.to_string()}))
        .collect();
    json!({ "nodes": nodes, "outputs": outputs, "scale": g.scale, "z": g.z })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_spec_is_listed_with_its_parameters() {
        let v = all_specs();
        let a = v.as_array().unwrap();
        assert_eq!(a.len(), registry::all().len());
        let perlin = a.iter().find(|s| s["name"] == "perlin").unwrap();
        let f = perlin["params"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == "frequency")
            .unwrap();
        assert_eq!(f["kind"]["type"], "number");
        assert_eq!(f["default"], 1.0);
        assert!(f["doc"].as_str().unwrap().contains("lattice"));
    }

    #[test]
    fn number_ranges_say_which_ends_are_open() {
        let v = all_specs();
        let param = |node: &str, name: &str| {
            let s = v
                .as_array()
                .unwrap()
                .iter()
                .find(|s| s["name"] == node)
                .unwrap();
            let p = s["params"]
                .as_array()
                .unwrap()
                .iter()
                .find(|p| p["name"] == name);
            p.unwrap()["kind"].clone()
        };
        // fbm's gain is (0, 1]: 0 is not a value, 1 is.
        let gain = param("fbm", "gain");
        assert_eq!(
            (
                &gain["min"],
                &gain["max"],
                &gain["min_open"],
                &gain["max_open"]
            ),
            (&json!(0.0), &json!(1.0), &json!(true), &json!(false))
        );
        assert_eq!(gain["range"], "(0, 1]");
        // Any finite number: no range text (as `proctex nodes` prints it).
        let offset = param("clouds", "threshold");
        assert_eq!(offset["type"], "number");
        assert_eq!(offset["range"], Value::Null);
        assert_eq!(
            (&offset["min_open"], &offset["max_open"]),
            (&json!(false), &json!(false))
        );
    }

    #[test]
    fn the_panel_shows_values_and_references() {
        let src = proctex_presets::source("marble").unwrap();
        let g = Graph::parse("marble.toml", src, &[]).unwrap();
        let p = panel(&g);
        let node = &p["nodes"][0];
        assert_eq!(node["name"], "marble");
        let k = node["params"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == "k")
            .unwrap();
        assert_eq!(k["value"], 2.0);
        assert_eq!(k["given"], true);
        let [s, e] = [
            k["span"][0].as_u64().unwrap(),
            k["span"][1].as_u64().unwrap(),
        ];
        assert_eq!(&src[s as usize..e as usize], "2.0");
        assert_eq!(p["outputs"][0]["name"], "color");
    }
}
