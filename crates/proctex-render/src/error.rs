//! The renderer's error type.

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
    #[error("cannot load mesh '{}': {message}", path.display())]
    Mesh {
        /// The OBJ file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// A texture could not be built or loaded.
    #[error("texture '{name}': {message}")]
    Texture {
        /// The texture reference (preset name or file).
        name: String,
        /// The cause.
        message: String,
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
    Scene(#[from] Box<crate::scene::file::SceneDiagnostic>),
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
