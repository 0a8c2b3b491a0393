//! One file per subcommand.

pub mod bake;
pub mod bake_anim;
pub mod bake_volume;
pub mod completions;
pub mod gallery;
pub mod list;
pub mod man;
pub mod nodes;
pub mod normalmap;
pub mod render;
pub mod resample;
pub mod serve;
pub mod show;
pub mod spectrum;

use crate::error::CliError;
use glam::Vec3;
use proctex::raster::render_color;
use proctex_presets::{BuildCtx, Preset};

/// Refuses `--output NAME` on `bake` and `normalmap`, where it used to pick
/// a named output while every other command's `-o/--out` names the file.
pub fn renamed_output(old: Option<&str>) -> Result<(), CliError> {
    match old {
        None => Ok(()),
        Some(v) => Err(CliError::Invalid {
            option: "--output",
            message: format!(
                "--output was renamed: `--output-name {v}` picks a named output of the \
                 description; the file to write is `-o/--out FILE`"
            ),
        }),
    }
}

/// Refuses a bake whose estimated work ([`proctex_graph::cost`]) exceeds
/// `budget` samples, before any table is computed. `factor` scales the
/// per-pixel work (a normal map evaluates its height about four times).
///
/// # Errors
/// [`CliError::Invalid`] naming `--budget`, the estimate, the dominant
/// node and the value that would allow it.
pub fn check_budget(
    graph: &proctex_graph::Graph,
    output: Option<&str>,
    pixels: f64,
    factor: f64,
    budget: f64,
) -> Result<(), CliError> {
    check_budget_set(graph, &[output], pixels, factor, budget)
}

/// [`check_budget`] for a set of outputs baked together: their estimates
/// add up (an upper bound, since the set computes shared nodes once).
///
/// # Errors
/// As [`check_budget`].
pub fn check_budget_set(
    graph: &proctex_graph::Graph,
    outputs: &[Option<&str>],
    pixels: f64,
    factor: f64,
    budget: f64,
) -> Result<(), CliError> {
    let mut total = 0.0;
    let mut dominant: Option<(f64, String, &'static str)> = None;
    for output in outputs {
        // No such output: compiling reports it with the file's outputs.
        let Some(mut cost) = proctex_graph::cost::estimate(graph, *output, pixels) else {
            continue;
        };
        cost.per_pixel *= factor;
        let t = cost.total(pixels);
        total += t;
        if let Some((n, ty)) = cost.dominant {
            if dominant.as_ref().is_none_or(|d| t > d.0) {
                dominant = Some((t, n, ty));
            }
        }
    }
    if total <= budget {
        return Ok(());
    }
    let fmt = proctex::param::fmt_num;
    let dominant = dominant
        .map(|(_, n, t)| format!(", mostly node `{n}` ({t})"))
        .unwrap_or_default();
    Err(CliError::Invalid {
        option: "--budget",
        message: format!(
            "this bake would take about {} samples{dominant}, above the budget of {}; \
             lower the parameters or the size, or allow it with --budget {} (or --budget none); \
             about 10^8 to 10^9 samples run per second per core",
            fmt(total),
            fmt(budget),
            fmt(round_up_2(total))
        ),
    })
}

/// `v` rounded up to two significant digits (2.63e11 -> 2.7e11).
fn round_up_2(v: f64) -> f64 {
    let mag = 10f64.powf(v.log10().floor() - 1.0);
    (v / mag).ceil() * mag
}

/// Validates `--scale`.
pub fn check_scale(scale: f64) -> Result<f64, CliError> {
    if scale.is_finite() && scale > 0.0 && scale <= 1e9 {
        Ok(scale)
    } else {
        Err(CliError::Invalid {
            option: "--scale",
            message: format!("{} is not in (0, 1e9]", proctex::param::fmt_num(scale)),
        })
    }
}

/// Most worker threads `--threads` accepts: this multiple of the cores.
pub const THREADS_PER_CORE: usize = 8;

/// The largest `--threads` on this machine ([`THREADS_PER_CORE`] x cores).
pub fn max_threads() -> usize {
    THREADS_PER_CORE * std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `--threads N` for clap: 0 (every core) up to [`max_threads`].
///
/// # Errors
/// The message clap prints (exit code 2) for a non-number or too many.
pub fn parse_threads(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a whole number of threads (0 uses every core)"))?;
    let max = max_threads();
    if n > max {
        return Err(format!(
            "{n} is more than {THREADS_PER_CORE} per core ({max} on this machine); 0 uses every core"
        ));
    }
    Ok(n)
}

/// Runs `f` on a rayon pool of `threads` threads (0 = all cores).
///
/// # Errors
/// [`CliError::Invalid`] naming `--threads` above [`max_threads`] (more
/// threads than that only cost memory and scheduling; without a cap a
/// typo like 100000 spawns threads until the OS refuses), or when the pool
/// cannot be built.
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T, CliError> {
    let max = max_threads();
    if threads > max {
        return Err(CliError::Invalid {
            option: "--threads",
            message: format!(
                "{threads} is more than {THREADS_PER_CORE} per core ({max} on this machine); 0 uses every core"
            ),
        });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Invalid {
            option: "--threads",
            message: e.to_string(),
        })?;
    Ok(pool.install(f))
}

/// Builds and renders a preset into linear RGB.
pub fn render_preset(
    preset: &Preset,
    seed: u64,
    width: u32,
    height: u32,
    scale: Option<f64>,
) -> Result<Vec<Vec3>, CliError> {
    let built = preset.instantiate(&BuildCtx {
        seed: proctex::Seed(seed),
    })?;
    let scale = check_scale(scale.unwrap_or(preset.scale))?;
    Ok(render_color(
        &*built.color,
        width as usize,
        height as usize,
        proctex::raster::Frame::of_image(scale, width, height),
    ))
}
