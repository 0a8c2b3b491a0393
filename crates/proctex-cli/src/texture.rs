//! What a bake renders: a description file (`FILE.toml`) or a built-in
//! preset, compiled into something that renders row bands.

use crate::error::CliError;
use glam::DVec2;
use proctex_graph::{Graph, Options, Program};
use std::path::Path;

/// Whether `name` designates a description file rather than a preset: it
/// ends in `.toml`, or a file of that name exists (a file that shadows a
/// preset of the same name is announced by [`announce_shadowing`]).
pub fn is_file(name: &str) -> bool {
    name.to_ascii_lowercase().ends_with(".toml") || Path::new(name).is_file()
}

/// A note on stderr when `name` is both a file and a built-in preset (the
/// file is used), unless `quiet`.
pub fn announce_shadowing(name: &str, quiet: bool) {
    if !quiet
        && !name.to_ascii_lowercase().ends_with(".toml")
        && Path::new(name).is_file()
        && proctex_presets::find(name).is_ok()
    {
        crate::console::note!(
            "note: using the file '{name}', not the built-in preset `{name}` (which has the same name)"
        );
    }
}

/// A description file or a preset ([`is_file`] decides), parsed with
/// `sets` applied.
///
/// # Errors
/// As [`load_file`] and [`load_preset`].
pub fn load(name: &str, sets: &[String]) -> Result<Graph, CliError> {
    if is_file(name) {
        load_file(name, sets)
    } else {
        load_preset(name, sets)
    }
}

/// What every baking command loads: [`load`], after announcing a file that
/// shadows a preset ([`announce_shadowing`]), with an `engine`'s
/// conventions applied as `--set`s before the user's own (which still
/// win).
///
/// # Errors
/// As [`load`].
pub fn open(
    name: &str,
    sets: &[String],
    engine: Option<crate::engine::Engine>,
    quiet: bool,
) -> Result<Graph, CliError> {
    announce_shadowing(name, quiet);
    let graph = load(name, sets)?;
    let Some(engine) = engine else {
        return Ok(graph);
    };
    let mut first = engine.overrides(&graph);
    if first.is_empty() {
        return Ok(graph);
    }
    first.extend(sets.iter().cloned());
    load(name, &first)
}

/// The name a built-in preset's problems are reported under, in place of
/// a file name (there is no file): see [`CliError::report`].
pub fn preset_label(name: &str) -> String {
    format!("built-in preset `{name}`")
}

/// Reads and checks a description file; relative paths in it (an `image`
/// node's `path`) resolve against the file's folder.
pub fn load_file(path: &str, sets: &[String]) -> Result<Graph, CliError> {
    let src = proctex::input::read_text_capped(
        Path::new(path),
        proctex::input::TEXT_CAP,
        "description files",
    )
    .map_err(|source| CliError::Read {
        path: path.into(),
        source,
    })?;
    let mut g = Graph::parse(path, &src, sets).map_err(|e| CliError::Graph(Box::new(e)))?;
    g.base_dir = Some(proctex_graph::parse::base_dir_of(Path::new(path)));
    Ok(g)
}

/// The description file of a preset, parsed with `sets` applied. Every
/// preset ships one (tested in proctex-presets), so a missing source is
/// reported as an error rather than assumed away.
pub fn load_preset(name: &str, sets: &[String]) -> Result<Graph, CliError> {
    let (name, src) = preset_source(name)?;
    Graph::parse(&preset_label(name), src, sets).map_err(|e| CliError::Graph(Box::new(e)))
}

/// A preset's canonical name and description file (TOML source).
///
/// # Errors
/// An unknown name (with a suggestion), or a preset without a file.
pub fn preset_source(name: &str) -> Result<(&'static str, &'static str), CliError> {
    let preset = proctex_presets::find(name)?;
    let src = proctex_presets::source(preset.name).ok_or_else(|| CliError::Invalid {
        option: "NAME",
        message: format!("preset '{}' has no description file", preset.name),
    })?;
    Ok((preset.name, src))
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
