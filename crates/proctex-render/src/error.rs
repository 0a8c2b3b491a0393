//! The renderer's error types: [`RenderError`], and [`SceneDiagnostic`] for
//! a problem at a place in a scene file. Causes from other crates (a mesh
//! file, a preset, a texture description, an image, an I/O error) are kept
//! as typed [`std::error::Error::source`]s.

use miette::{NamedSource, SourceSpan};
use std::path::PathBuf;

/// Why a scene could not be built or rendered.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[non_exhaustive]
pub enum RenderError {
    /// A parameter is out of its allowed range.
    #[error("{what} {message}")]
    Invalid {
        /// The parameter (`sphere.radius`, `camera.fov`).
        what: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A mesh file could not be read.
    #[error("cannot load mesh '{}': {source}", path.display())]
    Mesh {
        /// The OBJ file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: crate::shape::MeshError,
    },
    /// A texture name did not resolve, or its preset failed to build.
    #[error("texture '{name}': {source}")]
    Texture {
        /// The texture reference (preset name).
        name: String,
        /// The cause (a [`proctex_presets::PresetError`] when the preset
        /// exists but does not build).
        #[source]
        source: crate::texture::library::LookupError,
    },
    /// A texture description (a TOML file or a graph embedded in the
    /// scene) has problems; `source` holds every problem with its file,
    /// line, column and suggestion.
    #[error("{location}: `{key}` = '{name}': {}", graph_summary(source))]
    TextureGraph {
        /// `scene-file:line:column` of the reference in the scene.
        location: String,
        /// The scene key that refers to it (`material.color.texture`).
        key: String,
        /// The file path or embedded texture name.
        name: String,
        /// The description's problems.
        source: Box<proctex_graph::GraphError>,
    },
    /// A scene file could not be read from disk.
    #[error("cannot read scene '{}': {source}", path.display())]
    Io {
        /// The scene file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A scene file is malformed; the diagnostic points at the offending span.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Scene(#[from] Box<SceneDiagnostic>),
    /// No built-in scene has this name.
    #[error("unknown scene '{name}'{}; built-in scenes: {}", suggestion.as_ref().map(|s| format!(" (did you mean '{s}'?)")).unwrap_or_default(), available.join(", "))]
    UnknownScene {
        /// The requested name.
        name: String,
        /// The closest built-in name.
        suggestion: Option<String>,
        /// Every built-in name.
        available: Vec<&'static str>,
    },
}

/// A scene-file error at a place in the file.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("{location}: {message}")]
pub struct SceneDiagnostic {
    /// What is wrong (with a did-you-mean suggestion when there is one).
    pub message: String,
    /// `file:line:column` (1-based, the column in characters).
    pub location: String,
    #[source_code]
    pub(crate) src: NamedSource<String>,
    #[label("here")]
    pub(crate) span: SourceSpan,
    /// The allowed values, when the error is about a name.
    #[help]
    pub help: Option<String>,
    /// The library error behind the message, when there is one (an
    /// invalid radius, a mesh or image file that fails to load, an
    /// unreadable description file); its text is part of `message`.
    #[source]
    pub cause: Option<Box<dyn std::error::Error + Send + Sync + 'static>>,
}

/// The first problem of a description with its help, and how many more.
fn graph_summary(e: &proctex_graph::GraphError) -> String {
    let mut s = match e.problems.first() {
        Some(p) => match &p.help {
            Some(h) => format!("{p} ({h})"),
            None => p.to_string(),
        },
        None => e.to_string(),
    };
    if e.problems.len() > 1 {
        s.push_str(&format!(" (and {} more problem(s))", e.problems.len() - 1));
    }
    s
}

impl RenderError {
    /// An [`RenderError::Invalid`] for parameter `what`.
    #[must_use]
    pub fn invalid(what: impl Into<String>, message: impl Into<String>) -> Self {
        RenderError::Invalid {
            what: what.into(),
            message: message.into(),
        }
    }
}
