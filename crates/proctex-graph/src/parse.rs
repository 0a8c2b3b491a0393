//! Parsing and checking a description file into a [`Graph`].
//!
//! The whole file is checked in one pass: every unknown type or key, wrong
//! type, out-of-range value, missing reference and cycle is collected (with
//! its span) before anything is reported. `--set node.key=value` overrides
//! are appended to the source as a commented section so their errors point
//! at the override text.

use crate::error::{did_you_mean, Diags, ErrorKind, GraphError};
use crate::registry;
use crate::spec::{DefaultValue, NodeSpec, ParamKind, ValueType};
use std::collections::HashMap;
use std::ops::Range;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// The format version this crate reads.
pub const VERSION: i64 = 1;

/// Top-level keys of a description file.
const TOP_KEYS: &[&str] = &[
    "version", "name", "summary", "scale", "z", "output", "nodes",
];

/// A checked parameter value (one per parameter of the node's spec).
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    /// A number.
    Num(f64),
    /// A reference to node `nodes[i]`.
    Ref(usize),
    /// An integer.
    Int(i64),
    /// A boolean.
    Bool(bool),
    /// A choice or text.
    Text(String),
    /// A constant colour.
    Color([f32; 3]),
    /// A constant vector.
    Vec3([f64; 3]),
    /// A row-major 3x3 matrix.
    Mat3([f64; 9]),
    /// Ramp stops `[position, r, g, b]`.
    Stops(Vec<[f32; 4]>),
    /// The image coordinates (default domain).
    Coordinates,
    /// Not given and optional.
    Absent,
}

/// A checked node.
#[derive(Clone, Debug)]
pub struct Node {
    /// Its name (`parent.key` for inline nodes).
    pub name: String,
    /// Its type.
    pub spec: &'static NodeSpec,
    /// One value per `spec.params` entry.
    pub args: Vec<Arg>,
    /// Span of the node's name (or inline table) in the source.
    pub span: Range<usize>,
    /// Per `spec.params` entry: the span of its value in the source, when
    /// the file (or a `--set`) gives one (None for defaults).
    pub arg_spans: Vec<Option<Range<usize>>>,
}

/// A named output.
#[derive(Clone, Debug)]
pub struct Output {
    /// Output name (`color`, `height`, ...).
    pub name: String,
    /// The node it shows.
    pub node: usize,
    /// Its value type (scalar or colour).
    pub ty: ValueType,
    /// Span in the source.
    pub span: Range<usize>,
}

/// A checked description: nodes, outputs and the framing keys.
#[derive(Clone, Debug)]
pub struct Graph {
    /// File name used in messages.
    pub file: String,
    /// The source text (with any `--set` section appended).
    pub src: String,
    /// `name` key, if any.
    pub name: Option<String>,
    /// `summary` key, if any.
    pub summary: Option<String>,
    /// Domain extent shown by the image height (default 1).
    pub scale: f64,
    /// Height of the slicing plane for 3D nodes (default 0).
    pub z: f64,
    /// Nodes, inline ones included.
    pub nodes: Vec<Node>,
    /// Outputs in file order.
    pub outputs: Vec<Output>,
    /// The folder relative file paths in the description (an `image`
    /// node's `path`) are resolved against: the description file's own
    /// folder. [`Graph::parse`] leaves it `None` (a description from a
    /// string or an embedded preset has no folder; relative paths are then
    /// refused); [`Graph::parse_file`] and callers that read the file set it.
    pub base_dir: Option<std::path::PathBuf>,
}

impl Graph {
    /// Parses and checks `src` (named `file` in messages) with `--set`
    /// overrides of the form `node.key=value` (the value in TOML syntax; a
    /// bare word is taken as a string).
    ///
    /// # Errors
    /// [`GraphError`] listing every problem found.
    pub fn parse(file: &str, src: &str, overrides: &[String]) -> Result<Graph, GraphError> {
        let ovr: Vec<Override<'_>> = overrides
            .iter()
            .map(|o| Override {
                text: o,
                start: Some(0),
            })
            .collect();
        Graph::parse_with(file, src, &[], &ovr)
    }

    /// Parses and checks the description that is the table at `path`
    /// (e.g. `["texture", "rings"]`) inside a larger TOML document `src`
    /// (a scene file embedding a texture graph). Every location (line,
    /// column, span) refers to `src` itself, so messages point into the
    /// embedding file.
    ///
    /// # Errors
    /// [`GraphError`] listing every problem found; an
    /// [`ErrorKind::Syntax`] problem if `src` is not TOML or `path` names no
    /// table.
    pub fn parse_table(file: &str, src: &str, path: &[&str]) -> Result<Graph, GraphError> {
        Graph::parse_with(file, src, path, &[])
    }

    /// The general form of [`Graph::parse`] and [`Graph::parse_table`]: the
    /// description at table `path` of `src` (the whole document when `path`
    /// is empty) with `--set` overrides that may be written with a prefix
    /// addressing the description inside the larger document (a scene's
    /// `texture.rings.base.frequency=8`). The overrides are appended to the
    /// source as a commented section, as [`append_overrides`] lays it out,
    /// so problems with them point at their text; an embedding document
    /// that appends the same overrides the same way gets the same line
    /// numbers for them.
    ///
    /// # Errors
    /// [`GraphError`] listing every problem found.
    pub fn parse_with(
        file: &str,
        src: &str,
        path: &[&str],
        overrides: &[Override<'_>],
    ) -> Result<Graph, GraphError> {
        let (combined, spans) = append_overrides(src, overrides.iter().map(|o| o.text));
        let ovr: Vec<(usize, usize, String)> = overrides
            .iter()
            .zip(&spans)
            .filter_map(|(o, span)| {
                let start = span.start + o.start?;
                // A start past the text or inside a character: the whole text.
                let start = if combined.get(start..span.end).is_some() {
                    start
                } else {
                    span.start
                };
                Some((span.start, start, combined[start..span.end].to_owned()))
            })
            .collect();
        let mut d = Diags::new(file, &combined);
        let g = parse_inner(&mut d, file, &combined, src.len(), &ovr, path);
        match g {
            Some(g) if d.is_empty() => Ok(g),
            _ => Err(d.into_error()),
        }
    }

    /// Reads and parses the description file at `path`: [`Graph::parse`]
    /// with the file's path as its name in messages and
    /// [`Graph::base_dir`] set to its folder.
    ///
    /// # Errors
    /// [`GraphError`] listing every problem found; a file that cannot be
    /// read is one problem naming the path and the OS error.
    pub fn parse_file(path: &std::path::Path, overrides: &[String]) -> Result<Graph, GraphError> {
        let file = path.display().to_string();
        let src =
            proctex::input::read_text_capped(path, proctex::input::TEXT_CAP, "description files")
                .map_err(|e| {
                let mut d = Diags::new(&file, "");
                d.push(
                    ErrorKind::Build,
                    0..0,
                    format!("cannot read '{file}': {e}"),
                    "this file",
                    None,
                );
                d.into_error()
            })?;
        let mut g = Graph::parse(&file, &src, overrides)?;
        g.base_dir = Some(base_dir_of(path));
        Ok(g)
    }

    /// The node called `name`.
    #[must_use]
    pub fn node(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }

    /// The scalar output `height` (None: `height` if present, else the
    /// first scalar output) that a derived output is taken of; `needs`
    /// ("a normal map needs a scalar height") and `of` ("a normal map") word
    /// the errors.
    ///
    /// # Errors
    /// When there is no such output or it is a colour.
    pub(crate) fn scalar_output(
        &self,
        height: Option<&str>,
        needs: &str,
        of: &str,
    ) -> Result<Output, GraphError> {
        let mut d = Diags::new(&self.file, &self.src);
        let out = match height {
            Some(h) => self.outputs.iter().find(|o| o.name == h),
            None => self
                .outputs
                .iter()
                .find(|o| o.name == "height" && o.ty == ValueType::Scalar)
                .or_else(|| self.outputs.iter().find(|o| o.ty == ValueType::Scalar)),
        };
        match out {
            Some(o) if o.ty == ValueType::Scalar => Ok(o.clone()),
            Some(o) => {
                d.push(
                    ErrorKind::WrongType,
                    o.span.clone(),
                    format!("output `{}` is a colour; {needs}", o.name),
                    "a colour output",
                    None,
                );
                Err(d.into_error())
            }
            None => {
                let names: Vec<&str> = self.outputs.iter().map(|o| o.name.as_str()).collect();
                d.push(
                    ErrorKind::NoOutput,
                    0..0,
                    format!(
                        "no scalar output{} to take {of} of",
                        height.map(|h| format!(" named `{h}`")).unwrap_or_default()
                    ),
                    "outputs are declared under [output]",
                    Some(format!("this file's outputs: {}", names.join(", "))),
                );
                Err(d.into_error())
            }
        }
    }

    /// Adds an output `normal` showing the normal map of scalar output
    /// `height` (None: `height` if present, else the first scalar output),
    /// and returns its name.
    ///
    /// # Errors
    /// When there is no such scalar output, or `strength` is out of range.
    pub fn add_normal_map(
        &mut self,
        height: Option<&str>,
        strength: f64,
        opengl: bool,
    ) -> Result<String, GraphError> {
        let mut d = Diags::new(&self.file, &self.src);
        let out =
            self.scalar_output(height, "a normal map needs a scalar height", "a normal map")?;
        if !(strength.is_finite() && (0.0..=1e6).contains(&strength)) {
            d.push(
                ErrorKind::OutOfRange,
                0..0,
                format!("normal-map strength {strength} is out of range"),
                "strength",
                Some("allowed: [0, 1e6]".into()),
            );
            return Err(d.into_error());
        }
        let spec = registry::find("normal_map")
            .ok_or_else(|| Diags::new(&self.file, &self.src).into_error())?;
        let name = format!("{}.normal", out.name);
        self.nodes.push(Node {
            name: name.clone(),
            spec,
            args: vec![
                Arg::Ref(out.node),
                Arg::Num(strength),
                Arg::Text(if opengl { "opengl" } else { "directx" }.into()),
            ],
            span: out.span.clone(),
            arg_spans: vec![None; 3],
        });
        self.outputs.push(Output {
            name: name.clone(),
            node: self.nodes.len() - 1,
            ty: ValueType::Color,
            span: out.span,
        });
        Ok(name)
    }
}

struct Entry<'a> {
    key: &'a str,
    key_span: Range<usize>,
    value: &'a Spanned<DeValue<'a>>,
    /// Offset added to the value's spans (non-zero for `--set` values).
    off: usize,
}

/// A parsed `--set`: value start, `node.key`, its line span, the key's
/// start and the value.
type OvrValue<'a> = (
    usize,
    &'a str,
    Range<usize>,
    Option<(usize, Spanned<DeValue<'a>>)>,
);

/// A `--set` override waiting for its node.
struct Set<'a> {
    node: &'a str,
    key: &'a str,
    key_span: Range<usize>,
    value: &'a Spanned<DeValue<'a>>,
    off: usize,
    span: Range<usize>,
    used: bool,
}

fn apply_sets<'a>(r: &mut Raw<'a>, sets: &mut [Set<'a>]) {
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

struct Raw<'a> {
    name: String,
    span: Range<usize>,
    entries: Vec<Entry<'a>>,
    /// For inline nodes: the span offset of their table.
    off: usize,
    /// An inline node (named `parent.key`), not a declared one.
    inline: bool,
}

enum Pending {
    Ref {
        node: usize,
        param: usize,
        target: String,
        span: Range<usize>,
        want: ValueType,
    },
}

fn shift(r: Range<usize>, off: usize) -> Range<usize> {
    r.start + off..r.end + off
}

fn type_name(v: &DeValue<'_>) -> &'static str {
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
fn toml_text(v: &DeValue<'_>) -> String {
    match v {
        DeValue::Integer(i) => cut(i.as_str()),
        DeValue::Float(f) => cut(f.as_str()),
        DeValue::String(s) => format!("\"{}\"", cut(s)),
        DeValue::Boolean(b) => b.to_string(),
        other => type_name(other).to_owned(),
    }
}

/// `s`, cut to 40 characters (with `…`) for messages.
fn cut(s: &str) -> String {
    if s.chars().count() <= 40 {
        s.to_owned()
    } else {
        s.chars().take(39).chain(['…']).collect()
    }
}

fn as_number(v: &DeValue<'_>) -> Option<f64> {
    match v {
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
            .ok()
            .map(|i| i as f64),
        DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
        _ => None,
    }
}

fn as_int(v: &DeValue<'_>) -> Option<i64> {
    match v {
        DeValue::Integer(i) => i64::from_str_radix(&i.as_str().replace('_', ""), i.radix()).ok(),
        _ => None,
    }
}

#[allow(clippy::too_many_lines)]
fn parse_inner(
    d: &mut Diags<'_>,
    file: &str,
    combined: &str,
    file_len: usize,
    ovr: &[(usize, usize, String)],
    path: &[&str],
) -> Option<Graph> {
    let (table, errors) = DeTable::parse_recoverable(&combined[..file_len]);
    if !errors.is_empty() {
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
        return None;
    }
    let mut top = table.get_ref();
    // The span problems about the whole description point at: the file's
    // start, or the embedded table.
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

    // Raw nodes from the [nodes] table.
    let mut raws: Vec<Raw<'_>> = Vec::new();
    if let Some(v) = nodes_val {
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
                            off: 0,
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

    // Apply --set overrides.
    let ovr_values: Vec<OvrValue<'_>> = ovr
        .iter()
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
        .collect();
    let mut sets: Vec<Set<'_>> = Vec::new();
    for (vs, lhs, span, parsed) in &ovr_values {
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
    for r in &mut raws {
        apply_sets(r, &mut sets);
    }

    // Check every node (inline nodes are appended to `raws` as found).
    let mut nodes: Vec<Option<Node>> = Vec::new();
    let mut pending: Vec<Pending> = Vec::new();
    let mut i = 0;
    while i < raws.len() {
        let node = check_node(d, &mut raws, i, &mut pending, &mut sets);
        nodes.push(node);
        i += 1;
    }

    for s in sets.iter().filter(|s| !s.used) {
        d.push(
            ErrorKind::MissingReference,
            s.span.clone(),
            format!("--set names no node `{}`", s.node),
            "no such node",
            (!d.full())
                .then(|| did_you_mean(s.node, raws.iter().map(|r| r.name.as_str())))
                .flatten()
                .map(|s| format!("did you mean `{s}`?")),
        );
    }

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
    // `time` names the bake's time without a declaration (one implicit
    // node shared by every reference), unless a node has that name.
    let mut implicit_time: Option<usize> = None;
    for p in &pending {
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
                    (!d.full())
                        .then(|| did_you_mean(target, raws.iter().map(|r| r.name.as_str())))
                        .flatten()
                        .map(|s| format!("did you mean `{s}`?")),
                );
            }
        }
    }

    // Outputs.
    let mut outputs = Vec::new();
    let mut out_refs: Vec<(String, &str, Range<usize>)> = Vec::new();
    match output_val {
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
                (!d.full())
                    .then(|| did_you_mean(target, raws.iter().map(|r| r.name.as_str())))
                    .flatten()
                    .map(|s| format!("did you mean `{s}`?")),
            ),
        }
    }

    // Cycles (only meaningful when every node checked).
    if nodes.iter().all(Option::is_some) {
        let nodes: Vec<&Node> = nodes.iter().flatten().collect();
        find_cycles(d, &nodes, &pending);
    }
    if !d.is_empty() {
        return None;
    }
    Some(Graph {
        file: file.to_owned(),
        src: combined.to_owned(),
        name,
        summary,
        scale,
        z,
        nodes: nodes.into_iter().flatten().collect(),
        base_dir: None,
        outputs,
    })
}

/// The node `w = "time"` refers to when the file declares none.
fn implicit_time_node(span: Range<usize>) -> Node {
    Node {
        name: crate::time::NODE.to_owned(),
        spec: registry::find(crate::time::NODE).expect("the time node type is registered"),
        args: Vec::new(),
        span,
        arg_spans: Vec::new(),
    }
}

fn find_cycles(d: &mut Diags<'_>, nodes: &[&Node], pending: &[Pending]) {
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

#[allow(clippy::too_many_lines)]
fn check_node<'a>(
    d: &mut Diags<'_>,
    raws: &mut Vec<Raw<'a>>,
    i: usize,
    pending: &mut Vec<Pending>,
    sets: &mut [Set<'a>],
) -> Option<Node> {
    let name = raws[i].name.clone();
    let span = raws[i].span.clone();
    let roff = raws[i].off;
    let ty = raws[i]
        .entries
        .iter()
        .find(|e| e.key == "type")
        .map(|e| (e.value, e.off));
    let Some((tyv, toff)) = ty else {
        d.push(
            ErrorKind::MissingParam,
            span,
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
    let Some(spec) = registry::find(tname) else {
        d.push(
            ErrorKind::UnknownType,
            shift(tyv.span(), toff),
            format!("node `{name}`: unknown node type `{tname}`"),
            "unknown type",
            Some(
                (!d.full())
                    .then(|| did_you_mean(tname, registry::all().iter().map(|s| s.name)))
                    .flatten()
                    .map_or_else(
                        || "see `proctex nodes` for the node types".to_owned(),
                        |s| format!("did you mean `{s}`?"),
                    ),
            ),
        );
        return None;
    };
    let _ = roff;
    let mut args: Vec<Option<Arg>> = vec![None; spec.params.len()];
    let mut arg_spans: Vec<Option<Range<usize>>> = vec![None; spec.params.len()];
    let mut ok = true;
    let n_entries = raws[i].entries.len();
    for ei in 0..n_entries {
        let (key, key_span, value, off) = {
            let e = &raws[i].entries[ei];
            (e.key, e.key_span.clone(), e.value, e.off)
        };
        if key == "type" {
            continue;
        }
        let Some((pi, ps)) = spec.param(key) else {
            d.push(
                ErrorKind::UnknownKey,
                key_span,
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
            ok = false;
            continue;
        };
        let vspan = shift(value.span(), off);
        let v = value.get_ref();
        let wrong = |d: &mut Diags<'_>, expected: &str| {
            d.push(
                ErrorKind::WrongType,
                vspan.clone(),
                format!(
                    "node `{name}` ({}): `{key}` expects {expected}, found {}",
                    spec.name,
                    type_name(v)
                ),
                format!("expected {expected}"),
                Some(ps.doc.to_owned()),
            );
        };
        let range = |d: &mut Diags<'_>, shown: String, allowed: String| {
            d.push(
                ErrorKind::OutOfRange,
                vspan.clone(),
                format!(
                    "node `{name}` ({}): `{key}` = {shown} is out of range",
                    spec.name
                ),
                "out of range",
                Some(format!("allowed: {allowed}")),
            );
        };
        // A string or inline table in a node slot becomes a reference.
        let mut reference =
            |_d: &mut Diags<'_>, raws: &mut Vec<Raw<'a>>, want: ValueType| -> Option<Arg> {
                match v {
                    DeValue::String(s) => {
                        pending.push(Pending::Ref {
                            node: i,
                            param: pi,
                            target: s.to_string(),
                            span: vspan.clone(),
                            want,
                        });
                        Some(Arg::Absent)
                    }
                    DeValue::Table(t) => {
                        let iname = format!("{name}.{key}");
                        let mut r = Raw {
                            name: iname.clone(),
                            span: vspan.clone(),
                            entries: t
                                .iter()
                                .map(|(k, v)| Entry {
                                    key: k.get_ref().as_ref(),
                                    key_span: shift(k.span(), off),
                                    value: v,
                                    off,
                                })
                                .collect(),
                            off,
                            inline: true,
                        };
                        apply_sets(&mut r, sets);
                        raws.push(r);
                        pending.push(Pending::Ref {
                            node: i,
                            param: pi,
                            target: iname,
                            span: vspan.clone(),
                            want,
                        });
                        Some(Arg::Absent)
                    }
                    _ => None,
                }
            };
        let arg = match ps.kind {
            ParamKind::Number { range: r, varying } => match as_number(v) {
                Some(x) if r.contains(x) => Some(Arg::Num(x)),
                Some(x) => {
                    range(d, proctex::param::fmt_num(x), r.to_string());
                    None
                }
                None if varying => {
                    let r = reference(d, raws, ValueType::Scalar);
                    if r.is_none() {
                        wrong(d, "a number or a scalar node (name or inline table)");
                    }
                    r
                }
                None => {
                    wrong(d, "a number (this parameter cannot vary in space)");
                    None
                }
            },
            ParamKind::Int { min, max } => match as_int(v) {
                Some(x) if x >= min && x <= max => Some(Arg::Int(x)),
                Some(x) => {
                    range(d, format!("{x}"), format!("integers in [{min}, {max}]"));
                    None
                }
                // An integer TOML holds but i64 does not: out of range, not
                // a wrong type.
                None if matches!(v, DeValue::Integer(_)) => {
                    range(d, toml_text(v), format!("integers in [{min}, {max}]"));
                    None
                }
                None => {
                    wrong(d, "an integer");
                    None
                }
            },
            ParamKind::Bool => {
                if let DeValue::Boolean(b) = v {
                    Some(Arg::Bool(*b))
                } else {
                    wrong(d, "true or false");
                    None
                }
            }
            ParamKind::Choice(options) => match v.as_str() {
                Some(s) if options.contains(&s) => Some(Arg::Text(s.to_owned())),
                Some(s) => {
                    d.push(
                        ErrorKind::OutOfRange,
                        vspan.clone(),
                        format!(
                            "node `{name}` ({}): `{key}` = \"{s}\" is not one of {}",
                            spec.name,
                            options.join(", ")
                        ),
                        "not an allowed choice",
                        did_you_mean(s, options.iter().copied())
                            .map(|c| format!("did you mean \"{c}\"?")),
                    );
                    None
                }
                None => {
                    wrong(d, &format!("one of the strings {}", options.join(", ")));
                    None
                }
            },
            ParamKind::Text => match v.as_str() {
                Some(s) => Some(Arg::Text(s.to_owned())),
                None => {
                    wrong(d, "a string");
                    None
                }
            },
            ParamKind::Color => match v {
                DeValue::Array(a) => match numbers(a, 3) {
                    Some(c) if c.iter().all(|x| x.is_finite() && x.abs() <= 1e6) => {
                        Some(Arg::Color([c[0] as f32, c[1] as f32, c[2] as f32]))
                    }
                    Some(_) => {
                        range(d, "this colour".into(), "finite components".into());
                        None
                    }
                    None => {
                        wrong(d, "[r, g, b] (three numbers) or a colour node");
                        None
                    }
                },
                _ => {
                    let r = reference(d, raws, ValueType::Color);
                    if r.is_none() {
                        wrong(d, "[r, g, b] or a colour node");
                    }
                    r
                }
            },
            ParamKind::Vec3 => match v {
                DeValue::Array(a) => match numbers(a, 3) {
                    Some(c) if c.iter().all(|x| x.is_finite() && x.abs() <= 1e9) => {
                        Some(Arg::Vec3([c[0], c[1], c[2]]))
                    }
                    _ => {
                        wrong(d, "[x, y, z] (three finite numbers)");
                        None
                    }
                },
                _ => {
                    wrong(d, "[x, y, z]");
                    None
                }
            },
            ParamKind::Mat3 => match v {
                DeValue::Array(a) => match numbers(a, 9) {
                    Some(c) if c.iter().all(|x| x.is_finite() && x.abs() <= 1e9) => {
                        let mut m = [0.0; 9];
                        m.copy_from_slice(&c);
                        Some(Arg::Mat3(m))
                    }
                    _ => {
                        wrong(d, "nine finite numbers (a row-major 3x3 matrix)");
                        None
                    }
                },
                _ => {
                    wrong(d, "an array of nine numbers");
                    None
                }
            },
            ParamKind::Stops => match v {
                DeValue::Array(a) if !a.is_empty() => {
                    let mut stops = Vec::new();
                    let mut bad = false;
                    for s in a.iter() {
                        match s.get_ref() {
                            DeValue::Array(sa) => match numbers(sa, 4) {
                                Some(c) if c.iter().all(|x| x.is_finite() && x.abs() <= 1e6) => {
                                    stops.push([c[0] as f32, c[1] as f32, c[2] as f32, c[3] as f32])
                                }
                                _ => bad = true,
                            },
                            _ => bad = true,
                        }
                    }
                    if bad {
                        wrong(d, "stops [[position, r, g, b], ...] of finite numbers");
                        None
                    } else if stops.windows(2).any(|w| w[1][0] < w[0][0]) {
                        range(
                            d,
                            "these stops".into(),
                            "positions in non-decreasing order".into(),
                        );
                        None
                    } else {
                        Some(Arg::Stops(stops))
                    }
                }
                _ => {
                    wrong(d, "a non-empty array of [position, r, g, b]");
                    None
                }
            },
            ParamKind::Input(t) => {
                let r = reference(d, raws, t);
                if r.is_none() {
                    wrong(d, &format!("a {t} node (name or inline table)"));
                }
                r
            }
        };
        match arg {
            Some(a) => {
                args[pi] = Some(a);
                arg_spans[pi] = Some(vspan.clone());
            }
            None => ok = false,
        }
    }
    // Defaults and missing required parameters.
    let mut out = Vec::with_capacity(spec.params.len());
    for (pi, ps) in spec.params.iter().enumerate() {
        let a = match args[pi].take() {
            Some(a) => a,
            None => match ps.default {
                DefaultValue::Required => {
                    if ok || !raws[i].entries.iter().any(|e| e.key == ps.name) {
                        d.push(
                            ErrorKind::MissingParam,
                            raws[i].span.clone(),
                            format!(
                                "node `{name}` ({}): missing required `{}`",
                                spec.name, ps.name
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
    Some(Node {
        name,
        spec,
        args: out,
        span: raws[i].span.clone(),
        arg_spans,
    })
}

/// The folder of a description file (`.` for a bare file name).
#[must_use]
pub fn base_dir_of(path: &std::path::Path) -> std::path::PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    }
}

/// A `--set` override given to [`Graph::parse_with`].
#[derive(Clone, Copy, Debug)]
pub struct Override<'a> {
    /// The override as the user wrote it (shown in messages).
    pub text: &'a str,
    /// Where `node.key=value` starts in `text`, after the prefix that
    /// picked this description (`texture.rings.` is 14 bytes); `None`: an
    /// override of another part of the embedding document, listed (so
    /// that line numbers agree with the document's own messages) but not
    /// applied here.
    pub start: Option<usize>,
}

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

fn numbers(a: &[Spanned<DeValue<'_>>], n: usize) -> Option<Vec<f64>> {
    if a.len() != n {
        return None;
    }
    a.iter().map(|v| as_number(v.get_ref())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Problem;

    fn err(src: &str) -> GraphError {
        match Graph::parse("t.toml", src, &[]) {
            Ok(_) => panic!("expected an error for:\n{src}"),
            Err(e) => e,
        }
    }

    /// The problem of `kind`, checking its message names the file and its
    /// location is `line`.
    fn problem<'e>(e: &'e GraphError, kind: ErrorKind, line: usize, needle: &str) -> &'e Problem {
        let p = e
            .problems
            .iter()
            .find(|p| p.kind == kind)
            .unwrap_or_else(|| panic!("no {kind:?} in:\n{}", e.plain()));
        assert_eq!(p.line, line, "{}", e.plain());
        let text = p.to_string();
        assert!(text.starts_with(&format!("t.toml:{line}:")), "{text}");
        assert!(text.contains(needle), "{text} should mention {needle}");
        // The fancy report renders without panicking and shows the file.
        assert!(e.report(false).contains("t.toml"));
        p
    }

    const OK: &str = "version = 1\noutput = \"g\"\n[nodes.x]\ntype = \"coordinate\"\n[nodes.g]\ntype = \"grey\"\ninput = \"x\"\n";

    #[test]
    fn a_valid_file_parses() {
        let g = Graph::parse("t.toml", OK, &[]).unwrap();
        assert_eq!(g.nodes.len(), 2);
        assert_eq!(g.outputs[0].name, "color");
        assert_eq!(g.nodes[1].args[0], Arg::Ref(0));
    }

    #[test]
    fn unknown_type_suggests() {
        let e = err("version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"gery\"\ninput = 1\n");
        problem(&e, ErrorKind::UnknownType, 4, "gery");
        assert_eq!(e.problems[0].help.as_deref(), Some("did you mean `grey`?"));
    }

    #[test]
    fn misspelt_key_suggests() {
        let e =
            err("version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = 1\nscael = 2\n");
        problem(&e, ErrorKind::UnknownKey, 6, "scael");
        assert!(e.problems[0].help.as_deref().unwrap().contains("`scale`"));
        let e = err("version = 1\noutptu = \"g\"\n");
        problem(&e, ErrorKind::UnknownKey, 2, "outptu");
    }

    #[test]
    fn wrong_type() {
        let e = err(
            "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = 1\nscale = true\n",
        );
        problem(&e, ErrorKind::WrongType, 6, "scale");
        // A colour node where a scalar is expected.
        let e = err("version = 1\noutput = \"g\"\n[nodes.c]\ntype = \"rgb\"\n[nodes.g]\ntype = \"grey\"\ninput = \"c\"\n");
        problem(&e, ErrorKind::WrongType, 7, "input");
    }

    #[test]
    fn out_of_range() {
        let e = err(
            "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"select\"\ninput = 1\nedge = -2\n",
        );
        problem(&e, ErrorKind::OutOfRange, 6, "edge");
        let e =
            err("version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"coordinate\"\naxis = \"w\"\n");
        problem(&e, ErrorKind::OutOfRange, 5, "axis");
    }

    #[test]
    fn missing_reference() {
        let e = err("version = 1\noutput = \"g\"\n[nodes.base]\ntype = \"coordinate\"\n[nodes.g]\ntype = \"grey\"\ninput = \"bsae\"\n");
        problem(&e, ErrorKind::MissingReference, 7, "bsae");
        assert_eq!(e.problems[0].help.as_deref(), Some("did you mean `base`?"));
    }

    #[test]
    fn cycle() {
        let e = err("version = 1\noutput = \"g\"\n[nodes.a]\ntype = \"abs\"\ninput = \"b\"\n[nodes.b]\ntype = \"abs\"\ninput = \"a\"\n[nodes.g]\ntype = \"grey\"\ninput = \"a\"\n");
        let p = e
            .problems
            .iter()
            .find(|p| p.kind == ErrorKind::Cycle)
            .unwrap();
        assert!(p.message.contains("a -> b -> a"), "{}", p.message);
        assert!(p.line == 5 || p.line == 8, "{}", p.line);
    }

    #[test]
    fn a_declared_name_like_an_inline_child_is_a_clash_not_a_cycle() {
        // `a.input` is both a declared node and the name the inline table
        // of `a`'s `input` gets: once reported as "cycle: a.input -> a.input".
        let e = err("version = 1\noutput = \"a\"\n[nodes.\"a.input\"]\ntype = \"fbm\"\n[nodes.a]\ntype = \"grey\"\ninput = { type = \"clamp\", input = \"a.input\", min = 0, max = 1 }\n");
        assert!(!e.has(ErrorKind::Cycle), "{}", e.plain());
        let p = problem(&e, ErrorKind::NameClash, 3, "a.input");
        assert!(p.message.contains("line 7"), "{}", p.message);
        assert_eq!(e.problems.len(), 1, "{}", e.plain());
    }

    #[test]
    fn no_output() {
        let e = err("version = 1\n[nodes.x]\ntype = \"coordinate\"\n");
        problem(&e, ErrorKind::NoOutput, 1, "no output");
    }

    #[test]
    fn missing_param_and_version() {
        let e = err("output = \"g\"\n[nodes.g]\ntype = \"grey\"\n");
        problem(&e, ErrorKind::MissingParam, 2, "input");
        assert!(e.has(ErrorKind::Version));
        let e = err("version = 7\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = 0\n");
        problem(&e, ErrorKind::Version, 1, "version");
    }

    #[test]
    fn syntax_error_has_a_location() {
        let e = err("version = 1\n[nodes.g\ntype = 3\n");
        problem(&e, ErrorKind::Syntax, 2, "TOML");
    }

    #[test]
    fn all_problems_in_one_pass() {
        let e = err("version = 1\noutput = \"g\"\n[nodes.a]\ntype = \"nope\"\n[nodes.b]\ntype = \"grey\"\ninput = 1\nsclae = 1\n[nodes.g]\ntype = \"grey\"\ninput = \"zzz\"\noffset = \"x\"\n");
        for k in [
            ErrorKind::UnknownType,
            ErrorKind::UnknownKey,
            ErrorKind::MissingReference,
        ] {
            assert!(e.has(k), "{k:?} missing from\n{}", e.plain());
        }
        assert!(e.problems.len() >= 4, "{}", e.plain());
        // Sorted by position.
        assert!(e.problems.windows(2).all(|w| w[0].line <= w[1].line));
    }

    #[test]
    fn inline_nodes_and_overrides() {
        let src = "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = { type = \"coordinate\", axis = \"y\" }\n";
        let g = Graph::parse("t.toml", src, &[]).unwrap();
        assert_eq!(g.nodes.len(), 2);
        assert_eq!(g.nodes[1].name, "g.input");
        let g = Graph::parse(
            "t.toml",
            src,
            &["g.input.axis=x".into(), "g.scale=2".into()],
        )
        .unwrap();
        assert_eq!(g.nodes[0].args[1], Arg::Num(2.0));
        assert_eq!(g.nodes[1].args[1], Arg::Text("x".into()));
        // Overrides are validated like the file, pointing at the override.
        let e = Graph::parse("t.toml", src, &["g.scael=2".into()]).unwrap_err();
        let p = &e.problems[0];
        assert_eq!(p.kind, ErrorKind::UnknownKey);
        assert!(p.line > 5, "{}", e.plain());
        let e = Graph::parse("t.toml", src, &["g.input.axis=w".into()]).unwrap_err();
        assert_eq!(e.problems[0].kind, ErrorKind::OutOfRange);
        let e = Graph::parse("t.toml", src, &["nope.scale=2".into()]).unwrap_err();
        assert_eq!(e.problems[0].kind, ErrorKind::MissingReference);
        let e = Graph::parse("t.toml", src, &["garbage".into()]).unwrap_err();
        assert_eq!(e.problems[0].kind, ErrorKind::Override);
    }

    #[test]
    fn split_set_keys_and_values() {
        let p = split_set(" g.scale = 2.5 ").unwrap();
        assert_eq!((p.key, p.key_span.clone()), ("g.scale", 1..8));
        assert_eq!(p.value_start, 11);
        assert_eq!(as_number(p.value.get_ref()), Some(2.5));
        // A bare word is a string; TOML arrays and quoted strings parse.
        let p = split_set("n.axis=y").unwrap();
        assert_eq!(p.value.get_ref().as_str(), Some("y"));
        assert_eq!(p.value.span(), 0..1);
        let p = split_set("n.c=[1, 0.5, 0]").unwrap();
        assert_eq!(p.value.get_ref().as_array().map(|a| a.len()), Some(3));
        assert_eq!(
            split_set("k=\"a b\"").unwrap().value.get_ref().as_str(),
            Some("a b")
        );
        // No `=`, an empty key, a value that is neither TOML nor a word.
        for bad in ["n.k", "=3", "n.k=", "n.k=a b", "n.k=[1,"] {
            assert!(split_set(bad).is_none(), "{bad}");
        }
    }

    #[test]
    fn append_overrides_layout() {
        let (c, spans) = append_overrides("a = 1", ["x.y=2", "p\nq"]);
        assert_eq!(c, "a = 1\n# --set overrides\n# --set x.y=2\n# --set p q\n");
        assert_eq!(&c[spans[0].clone()], "x.y=2");
        assert_eq!(&c[spans[1].clone()], "p q");
        let (c, spans) = append_overrides("a = 1\n", std::iter::empty());
        assert_eq!((c.as_str(), spans.len()), ("a = 1\n", 0));
    }

    /// A prefixed override sets the same value as the plain one; an
    /// override of another part is listed (same line numbers) but ignored.
    #[test]
    fn prefixed_and_listed_overrides() {
        let doc = format!(
            "[scene]\nx = 1\n[texture.t]\n{}",
            OK.replace("[nodes", "[texture.t.nodes")
        );
        let plain = Graph::parse("t.toml", OK, &["x.axis=y".into()]).unwrap();
        let ovr = [
            Override {
                text: "scene.x=2",
                start: None,
            },
            Override {
                text: "texture.t.x.axis=y",
                start: Some(10),
            },
        ];
        let g = Graph::parse_with("s.toml", &doc, &["texture", "t"], &ovr).unwrap();
        assert_eq!(g.nodes[0].args, plain.nodes[0].args);
        assert_eq!(g.nodes[0].args[1], Arg::Text("y".into()));
        // A bad value points at the prefixed text: the last line, column
        // of the value (after `# --set texture.t.x.axis=`).
        let ovr = [
            Override {
                text: "scene.x=2",
                start: None,
            },
            Override {
                text: "texture.t.x.axis=w",
                start: Some(10),
            },
        ];
        let e = Graph::parse_with("s.toml", &doc, &["texture", "t"], &ovr).unwrap_err();
        let p = &e.problems[0];
        assert_eq!(p.kind, ErrorKind::OutOfRange, "{}", e.plain());
        assert_eq!(p.line, doc.lines().count() + 3, "{}", e.plain());
        assert_eq!(
            p.column,
            "# --set texture.t.x.axis=".len() + 1,
            "{}",
            e.plain()
        );
        // A start inside a character or past the end: the whole text.
        let ovr = [Override {
            text: "x.axis=y",
            start: Some(99),
        }];
        assert!(Graph::parse_with("t.toml", OK, &[], &ovr).is_ok());
    }
}
