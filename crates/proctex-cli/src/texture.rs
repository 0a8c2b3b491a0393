//! What a bake renders: a description file (`FILE.toml`) or a built-in
//! preset, compiled into something that renders row bands.

use crate::error::CliError;
use crate::stream::{BandSource, Encoding};
use glam::{DVec2, Vec3};
use proctex::raster::Frame;
use proctex_graph::{Graph, Options, Program};
use rayon::prelude::*;
use std::path::Path;

/// Whether `name` designates a description file rather than a preset.
pub fn is_file(name: &str) -> bool {
    name.to_ascii_lowercase().ends_with(".toml") || Path::new(name).is_file()
}

/// Reads and checks a description file; relative paths in it (an `image`
/// node's `path`) resolve against the file's folder.
pub fn load_file(path: &str, sets: &[String]) -> Result<Graph, CliError> {
    let src = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.into(),
        source,
    })?;
    let mut g = Graph::parse(path, &src, sets).map_err(|e| CliError::Graph(Box::new(e)))?;
    g.base_dir = Some(proctex_graph::parse::base_dir_of(Path::new(path)));
    Ok(g)
}

/// The description file of a preset, parsed with `sets` applied (None:
/// the preset has no description file).
pub fn load_preset(name: &str, sets: &[String]) -> Result<Option<Graph>, CliError> {
    let preset = proctex_presets::find(name)?;
    match proctex_presets::source(preset.name) {
        Some(src) => Graph::parse(&format!("{}.toml", preset.name), src, sets)
            .map(Some)
            .map_err(|e| CliError::Graph(Box::new(e))),
        None => Ok(None),
    }
}

/// The domain frame of a `width x height` image of extent `scale`.
pub fn frame(scale: f64, width: u32, height: u32) -> Frame {
    proctex_graph::bake::frame(scale, width, height)
}

/// Compiles an output of a graph.
pub fn compile(
    graph: &Graph,
    output: Option<&str>,
    seed: u64,
    tile: Option<DVec2>,
) -> Result<Program, CliError> {
    Program::compile(
        graph,
        output,
        Options {
            seed: proctex::Seed(seed),
            tile,
        },
    )
    .map_err(|e| CliError::Graph(Box::new(e)))
}

/// The encoding of a compiled output.
pub fn encoding(p: &Program) -> Encoding {
    if !p.is_color() {
        Encoding::Scalar
    } else if p.is_data() {
        Encoding::Data
    } else {
        Encoding::Color
    }
}

/// A preset built by its Rust builder, rendered in bands.
pub struct PresetBands {
    /// The built preset.
    pub built: proctex_presets::Built,
    /// The frame.
    pub frame: Frame,
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
}

impl BandSource for PresetBands {
    fn width(&self) -> usize {
        self.width
    }
    fn height(&self) -> usize {
        self.height
    }
    fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        let step = self.frame.step(self.width, self.height);
        out.par_chunks_mut(self.width)
            .enumerate()
            .for_each(|(k, row)| {
                let o = self.frame.pixel_center(0, y0 + k, self.width, self.height);
                self.built.color.fill_row_rgb(o, step.x, row);
            });
    }
    fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        let step = self.frame.step(self.width, self.height);
        out.par_chunks_mut(self.width)
            .enumerate()
            .for_each(|(k, row)| {
                let o = self.frame.pixel_center(0, y0 + k, self.width, self.height);
                match &self.built.scalar {
                    Some(f) => f.fill_row(o, step.x, row),
                    None => {
                        for (i, v) in row.iter_mut().enumerate() {
                            let c = self
                                .built
                                .color
                                .color(DVec2::new(o.x + i as f64 * step.x, o.y));
                            *v = 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
                        }
                    }
                }
            });
    }
}
