//! # proctex-graph: the texture description format
//!
//! A description file is TOML: a `version`, optional framing keys, a table
//! of named nodes (each with a `type` and parameters) and one or several
//! named outputs. [`Graph::parse`] checks the whole file in one pass
//! (every unknown type or key, wrong type, range, missing reference, cycle
//! and missing output, each with file, line, column and span);
//! [`Program::compile`] turns one output into a flat list of ops over slots
//! evaluated a row at a time.
//!
//! ```
//! use proctex_graph::{Graph, Program, Options, bake::Bake};
//! use proctex::raster::Frame;
//! let src = r#"
//! version = 1
//! output = "g"
//! [nodes.x]
//! type = "coordinate"
//! [nodes.g]
//! type = "grey"
//! input = "x"
//! "#;
//! let graph = Graph::parse("ramp.toml", src, &[]).unwrap();
//! let program = Program::compile(&graph, None, Options::default()).unwrap();
//! let px = Bake::new(&program, 4, 4, Frame::of_image(graph.scale, 4, 4)).image_rgb();
//! assert_eq!(px[0].x, 0.125); // pixel centre x = 0.5 / 4
//! ```
//!
//! Module map: [`spec`] (node descriptions), [`registry`] (all node types),
//! [`parse`] (TOML to a checked [`Graph`]), [`compile`] (the evaluator),
//! [`nodes`] (one file per node category), [`bake`] (parallel row bands),
//! [`mod@reference`] (the generated node reference), [`error`], [`window`]
//! (tile-exact windows of a virtual image), [`gradient`] (a scalar output's
//! gradient as an output), [`cost`] (the work estimate checked before a
//! bake), [`time`] (the bake's time, animation frames and seamless loops),
//! [`progress`] (the progress bars of long table computations).

#![warn(missing_docs)]
// `GraphError` (source text, every problem, the count of omitted ones) is
// 128+ bytes and returned only on the cold error path; boxing it is a
// follow-up of issue 13's error redesign.
#![allow(clippy::result_large_err)]

pub mod bake;
pub mod compile;
pub mod cost;
pub mod error;
pub mod gradient;
pub mod node_docs;
pub mod nodes;
pub mod parse;
pub mod progress;
pub mod registry;
pub mod spec;
pub mod time;
pub mod window;

pub use compile::{Encoding, Options, Program, ProgramOutput, Solid};
pub use error::{BuildError, ErrorKind, GraphError, Problem};
pub use parse::{Graph, Override};
pub use spec::{NodeSpec, ParamKind, ParamSpec, ValueType};
