//! The parsing context: the source text with its `--set` section, the
//! scene's own texture descriptions, and errors at a span of the source.

use super::set::TexSet;
use super::textures::HINT_2D;
use crate::error::{RenderError, SceneDiagnostic};
use crate::texture::library::{LookupError, Tex2};
use miette::NamedSource;
use proctex::Seed;
use proctex_graph::error::line_col;
use std::collections::HashMap;
use std::ops::Range;
use std::path::PathBuf;

/// What every stage of the parser reads: the source and what earlier
/// stages found in it.
pub(super) struct Ctx<'a> {
    pub(super) name: &'a str,
    /// The scene file with its `--set` section appended.
    pub(super) src: &'a str,
    pub(super) base: PathBuf,
    pub(super) seed: Seed,
    /// The scene's own texture descriptions (`[texture.NAME]`).
    pub(super) graphs: HashMap<String, proctex_graph::Graph>,
    /// Every `--set` text, in command-line order.
    pub(super) sets: Vec<&'a str>,
    /// Their spans in `src`.
    pub(super) set_spans: Vec<Range<usize>>,
    /// The `--set texture.NAME.` overrides.
    pub(super) tex_sets: Vec<TexSet>,
    /// Description files the scene refers to (for `--set` messages).
    pub(super) files: std::cell::RefCell<Vec<String>>,
}

pub(super) type Res<T> = Result<T, RenderError>;

/// A library error kept as the cause of a scene diagnostic.
pub(super) type Cause = Box<dyn std::error::Error + Send + Sync + 'static>;

impl Ctx<'_> {
    /// `file:line:column` of byte `offset` of the source.
    pub(super) fn location(&self, offset: usize) -> String {
        let (line, col) = line_col(self.src, offset);
        format!("{}:{line}:{col}", self.name)
    }

    /// A [`RenderError::Scene`] at `span`.
    pub(super) fn err(
        &self,
        span: Range<usize>,
        message: impl Into<String>,
        help: Option<String>,
    ) -> RenderError {
        self.err_caused(span, message, help, None)
    }

    /// [`Ctx::err`] keeping the library error `cause` as the source.
    pub(super) fn err_caused(
        &self,
        span: Range<usize>,
        message: impl Into<String>,
        help: Option<String>,
        cause: Option<Cause>,
    ) -> RenderError {
        let mut message = message.into();
        // A problem inside a `--set` text names the key it sets.
        if let Some(i) = self.set_spans.iter().position(|s| s.contains(&span.start)) {
            if !message.starts_with("--set") {
                let text = self.sets[i];
                let key = text.split_once('=').map_or(text, |(k, _)| k).trim();
                message = format!("--set `{key}`: {message}");
            }
        }
        RenderError::Scene(Box::new(SceneDiagnostic {
            message,
            location: self.location(span.start),
            src: NamedSource::new(self.name, self.src.to_owned()),
            span: (span.start, span.end.saturating_sub(span.start)).into(),
            help,
            cause,
        }))
    }

    /// Wraps a library error (bad radius, degenerate camera) at `span`.
    pub(super) fn at(&self, span: Range<usize>, e: RenderError) -> RenderError {
        match e {
            RenderError::Scene(_) => e,
            other => self.err_caused(span, other.to_string(), None, Some(Box::new(other))),
        }
    }

    pub(super) fn lookup(&self, span: Range<usize>, r: Result<Tex2, LookupError>) -> Res<Tex2> {
        r.map_err(|e| self.lookup_err(span, e, HINT_2D))
    }

    pub(super) fn lookup_err(&self, span: Range<usize>, e: LookupError, hint: &str) -> RenderError {
        let msg = match e.suggestion() {
            Some(s) => format!("{e} (did you mean '{s}'?)"),
            None => e.to_string(),
        };
        self.err_caused(span, msg, Some(hint.into()), Some(Box::new(e)))
    }
    pub(super) fn check_keys(
        &self,
        span: Range<usize>,
        t: &toml::Table,
        allowed: &[&str],
    ) -> Res<()> {
        for k in t.keys() {
            if !allowed.contains(&k.as_str()) {
                let sugg = proctex_presets::closest(k, allowed)
                    .map(|s| format!(" (did you mean `{s}`?)"))
                    .unwrap_or_default();
                return Err(self.err(
                    self.key_span(span.clone(), k),
                    format!("unknown key `{k}`{sugg}"),
                    Some(format!("allowed keys: {}", allowed.join(", "))),
                ));
            }
        }
        Ok(())
    }

    /// The span of key `k` inside the table spanning `span`, or `span`.
    pub(super) fn key_span(&self, span: Range<usize>, k: &str) -> Range<usize> {
        let s = &self.src[span.clone()];
        s.find(k)
            .map_or(span.clone(), |i| span.start + i..span.start + i + k.len())
    }

    pub(super) fn name_err(
        &self,
        span: Range<usize>,
        what: &str,
        got: &str,
        allowed: &[&str],
    ) -> RenderError {
        let sugg = proctex_presets::closest(got, allowed)
            .map(|s| format!(" (did you mean '{s}'?)"))
            .unwrap_or_default();
        self.err(
            span,
            format!("unknown {what} '{got}'{sugg}"),
            Some(format!("allowed: {}", allowed.join(", "))),
        )
    }

    /// The span of the string value `"name"` inside `span`, or `span`.
    pub(super) fn value_span(&self, span: Range<usize>, name: &str) -> Range<usize> {
        let s = &self.src[span.clone()];
        let quoted = format!("\"{name}\"");
        s.find(&quoted).map_or(span.clone(), |i| {
            span.start + i..span.start + i + quoted.len()
        })
    }
}
