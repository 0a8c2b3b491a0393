//! Parsing and checking a description file into a [`Graph`].
//!
//! The whole file is checked in one pass: every unknown type or key, wrong
//! type, out-of-range value, missing reference and cycle is collected (with
//! its span) before anything is reported. `--set node.key=value` overrides
//! are appended to the source as a commented section so their errors point
//! at the override text.

//!
//! Stages, a file each: [`document`](self) (the TOML text, the embedded
//! table, framing keys, raw `[nodes]`), `set` (`--set` overrides), `node`
//! (one node against its type's parameters), `refs` (names, references,
//! outputs, cycles); `value` holds the raw entries and TOML readers they
//! share.

mod document;
mod node;
mod refs;
mod set;
mod value;

pub use set::{append_overrides, split_set, SetText};

use crate::error::{Diags, ErrorKind, GraphError};
use crate::registry;
use crate::spec::{NodeSpec, ValueType};
use std::ops::Range;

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
        let args = vec![
            Arg::Ref(out.node),
            Arg::Num(strength),
            Arg::Text(if opengl { "opengl" } else { "directx" }.into()),
        ];
        self.push_color_output(name.clone(), spec, args, out.span);
        Ok(name)
    }

    /// Appends a node `name` of type `spec` with `args` (no spans of their
    /// own: they point at `span`, the output it derives from) and an output
    /// of the same name reading it, as a colour. For outputs the bake adds
    /// (`--normal-map`, gradients).
    pub(crate) fn push_color_output(
        &mut self,
        name: String,
        spec: &'static NodeSpec,
        args: Vec<Arg>,
        span: Range<usize>,
    ) {
        let arg_spans = vec![None; args.len()];
        self.nodes.push(Node {
            name: name.clone(),
            spec,
            args,
            span: span.clone(),
            arg_spans,
        });
        self.outputs.push(Output {
            name,
            node: self.nodes.len() - 1,
            ty: ValueType::Color,
            span,
        });
    }
}

/// Parses and checks the description at `path` of `combined` (the first
/// `file_len` bytes are the document; the `--set` section follows), with
/// overrides `ovr` as [`Graph::parse_with`] lays them out.
fn parse_inner(
    d: &mut Diags<'_>,
    file: &str,
    combined: &str,
    file_len: usize,
    ovr: &[(usize, usize, String)],
    path: &[&str],
) -> Option<Graph> {
    let table = document::parse_toml(d, &combined[..file_len])?;
    let (top, whole) = document::find_table(d, table.get_ref(), path)?;
    let header = document::read_header(d, top, &whole);
    let mut raws = document::raw_nodes(d, header.nodes);
    let ovr_values = set::values(combined, ovr);
    let mut sets = set::sets(d, combined, &ovr_values);
    for r in &mut raws {
        set::apply_sets(r, &mut sets);
    }
    // Check every node (inline nodes are appended to `raws` as found).
    let mut nodes: Vec<Option<Node>> = Vec::new();
    let mut pending: Vec<refs::Pending> = Vec::new();
    let mut i = 0;
    while i < raws.len() {
        let node = node::check_node(d, &mut raws, i, &mut pending, &mut sets);
        nodes.push(node);
        i += 1;
    }
    set::unused(d, &sets, &raws);
    let index = refs::name_index(d, &raws);
    refs::resolve(d, &raws, &index, &mut nodes, &pending);
    let outputs = refs::outputs(d, header.output, &whole, &index, &nodes, &raws);
    // Cycles (only meaningful when every node checked).
    if nodes.iter().all(Option::is_some) {
        let nodes: Vec<&Node> = nodes.iter().flatten().collect();
        refs::find_cycles(d, &nodes, &pending);
    }
    if !d.is_empty() {
        return None;
    }
    Some(Graph {
        file: file.to_owned(),
        src: combined.to_owned(),
        name: header.name,
        summary: header.summary,
        scale: header.scale,
        z: header.z,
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

#[cfg(test)]
mod tests;
