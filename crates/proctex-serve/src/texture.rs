//! From a request's text and options to a compiled [`Program`]: parsing
//! with the same diagnostics as `proctex bake`, the server's own checks
//! (file access confined to the folder, compile-time cost), and a small
//! per-session cache so the coarse and the full preview, the probe and the
//! 3D passes of one edit compile once.

use crate::diag::{self, Diagnostic};
use crate::paths;
use proctex::raster::Frame;
use proctex_graph::parse::Arg;
use proctex_graph::{Graph, Options, Program};
use serde::Deserialize;
use std::collections::VecDeque;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// Reaction-diffusion cell updates allowed per second of the time limit
/// (about a quarter of the measured single-core rate, so the estimate
/// errs on the side of refusing).
pub const REACTION_UPDATES_PER_SECOND: f64 = 4.0e8;

/// A normal-map view or export of a scalar output.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct NormalReq {
    /// The height output (None: `height`, else the first scalar output).
    #[serde(default)]
    pub height: Option<String>,
    /// Bump strength (multiplies the slope), `[0, 1e6]`.
    #[serde(default = "one")]
    pub strength: f64,
    /// `opengl` (+Y up) or `directx` (-Y).
    #[serde(default = "opengl")]
    pub convention: String,
}

fn one() -> f64 {
    1.0
}

fn opengl() -> String {
    "opengl".into()
}

fn default_side() -> u32 {
    512
}

/// What every texture request carries: the text and the bake options.
#[derive(Clone, Debug, Deserialize)]
pub struct TexReq {
    /// The page's session (one per tab): newer generations on the same
    /// session and channel cancel older computations.
    #[serde(default)]
    pub session: Option<String>,
    /// The edit generation (grows with every edit).
    #[serde(default)]
    pub gen: Option<u64>,
    /// The description text.
    pub text: String,
    /// The output to show (None: `color`, else the first, as `bake`).
    #[serde(default)]
    pub output: Option<String>,
    /// Show the normal map of a height output instead.
    #[serde(default)]
    pub normal: Option<NormalReq>,
    /// Image width in pixels.
    #[serde(default = "default_side")]
    pub width: u32,
    /// Image height in pixels.
    #[serde(default = "default_side")]
    pub height: u32,
    /// The bake seed.
    #[serde(default)]
    pub seed: u64,
    /// Domain extent of the image height (None: the description's).
    #[serde(default)]
    pub scale: Option<f64>,
    /// Bake the periodic variant (`--tileable`).
    #[serde(default)]
    pub tileable: bool,
    /// Show a scalar stretched from its minimum to its maximum instead of
    /// as stored (`[0, 1]`, clipped): a display option, it changes no value.
    #[serde(default)]
    pub auto_range: bool,
}

pub use proctex_graph::Encoding;

/// A compiled output, ready to render.
pub struct Compiled {
    /// The checked graph (with the normal-map output added when asked).
    pub graph: Graph,
    /// The evaluator of the shown output.
    pub program: Program,
    /// How its values are stored.
    pub encoding: Encoding,
    /// The domain extent of the image height.
    pub scale: f64,
}

impl Compiled {
    /// The frame of a `width x height` image (as `proctex bake`).
    #[must_use]
    pub fn frame(&self, width: u32, height: u32) -> Frame {
        proctex::raster::Frame::of_image(self.scale, width, height)
    }
}

/// Why a request could not be compiled.
#[non_exhaustive]
pub enum Failure {
    /// The description has problems (shown inline).
    Problems(Vec<Diagnostic>),
}

/// What the server serves: a preset (no folder) or a file in a folder.
#[derive(Clone, Copy, Debug)]
pub struct Context<'a> {
    /// The file name used in messages (`marble.toml`, `my.toml`).
    pub file: &'a str,
    /// The description's folder (file mode), canonical.
    pub dir: Option<&'a Path>,
    /// The per-render time limit, in seconds (scales the cost budget).
    pub time_limit: f64,
}

/// Parses `text` and applies the server's checks (images only from the
/// folder, reaction-diffusion within the time budget).
///
/// # Errors
/// Every problem, with its span.
pub fn parse(ctx: &Context<'_>, text: &str) -> Result<Graph, Vec<Diagnostic>> {
    let mut g = Graph::parse(ctx.file, text, &[]).map_err(|e| diag::of_graph_error(&e, text))?;
    g.base_dir = ctx.dir.map(Path::to_path_buf);
    let mut problems = Vec::new();
    let budget = ctx.time_limit * REACTION_UPDATES_PER_SECOND;
    for n in &g.nodes {
        let arg = |name: &str| -> Option<(&Arg, Option<std::ops::Range<usize>>)> {
            let (i, _) = n.spec.param(name)?;
            Some((&n.args[i], n.arg_spans[i].clone()))
        };
        let span = |s: Option<std::ops::Range<usize>>| s.unwrap_or_else(|| n.span.clone());
        match n.spec.name {
            "image" => {
                if let Some((Arg::Text(p), s)) = arg("path") {
                    let refused = match ctx.dir {
                        Some(dir) => paths::resolve_in(dir, p).err(),
                        None => Some(paths::PathError::NoFolder(p.clone())),
                    };
                    if let Some(e) = refused {
                        problems.push(Diagnostic::serve(
                            ctx.file,
                            text,
                            span(s),
                            format!("node `{}` (image): {e}", n.name),
                            "this path",
                            Some(
                                "the playground reads images from the description's folder only"
                                    .into(),
                            ),
                        ));
                    }
                }
            }
            "gray_scott" | "turing" => {
                let int = |k: &str| match arg(k) {
                    Some((Arg::Int(v), _)) => *v as f64,
                    _ => 0.0,
                };
                let updates = int("width") * int("height") * int("steps");
                if updates > budget {
                    let s = arg("steps").and_then(|(_, s)| s);
                    problems.push(Diagnostic::serve(
                        ctx.file,
                        text,
                        span(s),
                        format!(
                            "node `{}` ({}): {} x {} cells x {} steps = {updates:.2e} cell updates would take longer than the preview's {:.0} s limit",
                            n.name,
                            n.spec.name,
                            int("width"),
                            int("height"),
                            int("steps"),
                            ctx.time_limit
                        ),
                        "too many steps for a live preview",
                        Some(format!(
                            "at most {budget:.1e} updates; lower `steps` or the grid, or bake it with `proctex bake` (no limit)"
                        )),
                    ));
                }
            }
            _ => {}
        }
    }
    if problems.is_empty() {
        Ok(g)
    } else {
        Err(problems)
    }
}

/// Checks the size and scale of a request.
///
/// # Errors
/// A message naming the bad option.
pub fn check_frame(req: &TexReq, max_side: u32) -> Result<(), String> {
    if req.width == 0 || req.height == 0 || req.width > max_side || req.height > max_side {
        return Err(format!(
            "size {}x{} is outside 1..={max_side} per side (the server's limit for this view)",
            req.width, req.height
        ));
    }
    if let Some(s) = req.scale {
        if !(s.is_finite() && s > 0.0 && s <= 1e9) {
            return Err(format!("scale {s} is not in (0, 1e9]"));
        }
    }
    if let Some(n) = &req.normal {
        if !(n.strength.is_finite() && (0.0..=1e6).contains(&n.strength)) {
            return Err(format!(
                "normal-map strength {} is not in [0, 1e6]",
                n.strength
            ));
        }
        if n.convention != "opengl" && n.convention != "directx" {
            return Err(format!(
                "normal-map convention `{}` is not opengl or directx",
                n.convention
            ));
        }
    }
    Ok(())
}

/// Everything a compilation depends on.
#[derive(Clone, Debug, PartialEq)]
struct Key {
    text: String,
    output: Option<String>,
    normal: Option<NormalReq>,
    seed: u64,
    scale: Option<f64>,
    aspect: Option<(u32, u32)>,
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The last few compilations of one session.
#[derive(Default)]
pub struct Cache {
    entries: Mutex<VecDeque<(Key, Arc<Compiled>)>>,
}

/// How many compilations a session keeps (the colour view, the height and
/// normal map of the probe, the 3D textures).
const CACHE_ENTRIES: usize = 6;

impl Cache {
    /// The compiled program for `req` at `width x height`, from the cache
    /// or compiled now.
    ///
    /// # Errors
    /// [`Failure::Problems`] for an invalid description.
    pub fn get(
        &self,
        ctx: &Context<'_>,
        req: &TexReq,
        width: u32,
        height: u32,
    ) -> Result<Arc<Compiled>, Failure> {
        // A tileable program depends on the frame's extent, which depends
        // on the image's aspect ratio only (its height spans the scale).
        let g = gcd(width, height).max(1);
        let key = Key {
            text: req.text.clone(),
            output: req.output.clone(),
            normal: req.normal.clone(),
            seed: req.seed,
            scale: req.scale,
            aspect: req.tileable.then_some((width / g, height / g)),
        };
        if let Some((_, c)) = self.lock().iter().find(|(k, _)| *k == key) {
            return Ok(c.clone());
        }
        let compiled = Arc::new(compile(ctx, req, width, height)?);
        let mut entries = self.lock();
        entries.retain(|(k, _)| *k != key);
        entries.push_front((key, compiled.clone()));
        entries.truncate(CACHE_ENTRIES);
        Ok(compiled)
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, VecDeque<(Key, Arc<Compiled>)>> {
        self.entries.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// Compiles `req` for a `width x height` image (no cache).
///
/// # Errors
/// [`Failure::Problems`] for an invalid description.
pub fn compile(
    ctx: &Context<'_>,
    req: &TexReq,
    width: u32,
    height: u32,
) -> Result<Compiled, Failure> {
    let mut graph = parse(ctx, &req.text).map_err(Failure::Problems)?;
    let scale = req.scale.unwrap_or(graph.scale);
    let output = match &req.normal {
        Some(n) => Some(
            graph
                .add_normal_map(n.height.as_deref(), n.strength, n.convention == "opengl")
                .map_err(|e| Failure::Problems(diag::of_graph_error(&e, &req.text)))?,
        ),
        None => req.output.clone(),
    };
    let frame = proctex::raster::Frame::of_image(scale, width, height);
    let program = Program::compile(
        &graph,
        output.as_deref(),
        Options {
            seed: proctex::Seed(req.seed),
            tile: req.tileable.then_some(frame.size),
        },
    )
    .map_err(|e| Failure::Problems(diag::of_graph_error(&e, &req.text)))?;
    Ok(Compiled {
        encoding: program.encoding(),
        graph,
        program,
        scale,
    })
}
