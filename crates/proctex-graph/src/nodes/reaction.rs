//! Reaction-diffusion nodes (lecture 4 "mixed methods", 6 "animal skin"):
//! `gray_scott` and `turing` run their simulation ([`proctex::reaction`])
//! once at compile time, with a progress bar on a terminal, normalise it
//! to `[0, 1]` and sample it as a periodic table covering `[0, 1)^2`
//! (`nodes/table.rs`: filter, wrap, `--tileable`). A run is shared by
//! every compilation alive in the process that asks for the same
//! parameters and seed.

use super::table::{filter, sample, BORDER, WRAP};
use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, ParamSpec, Tiling, ValueType};
use proctex::reaction::{GrayScott, ReactionError, Turing};
use proctex::table::Texture;
use proctex::Seed;

/// The table side parameters of the reaction nodes.
const fn side(name: &'static str, default: i64) -> ParamSpec {
    p::int_in(
        name,
        proctex::reaction::SIDE,
        default,
        "simulation grid = table size in texels (cost grows with width x height x steps)",
    )
}

/// Runs a reaction-diffusion simulation with a progress bar on stderr
/// (see [`crate::progress`]).
fn with_progress(
    name: &str,
    steps: u32,
    sim: impl FnOnce(&(dyn Fn(u32) + Sync)) -> Result<Texture, ReactionError>,
) -> Result<Texture, ReactionError> {
    let bar = crate::progress::bar(name, u64::from(steps), "steps");
    let r = sim(&|done| bar.set_position(u64::from(done)));
    bar.finish_and_clear();
    r
}

fn int_u32(a: &Args, k: &str) -> u32 {
    u32::try_from(a.int(k)).unwrap_or(0)
}

fn int_usize(a: &Args, k: &str) -> usize {
    usize::try_from(a.int(k)).unwrap_or(0)
}

/// The [`GrayScott`] parameters of a `gray_scott` node.
fn gray_scott_params(a: &Args) -> GrayScott {
    let c = |k: &str| a.constant(k).unwrap_or(0.0);
    GrayScott {
        feed: c("feed"),
        kill: c("kill"),
        du: c("du"),
        dv: c("dv"),
        dt: c("dt"),
        steps: int_u32(a, "steps"),
        width: int_usize(a, "width"),
        height: int_usize(a, "height"),
        seeds: int_u32(a, "seeds"),
    }
}

/// The [`Turing`] parameters of a `turing` node.
fn turing_params(a: &Args) -> Turing {
    let c = |k: &str| a.constant(k).unwrap_or(0.0);
    Turing {
        s: c("s"),
        da: c("da"),
        db: c("db"),
        beta: c("beta"),
        jitter: c("jitter"),
        dt: c("dt"),
        steps: int_u32(a, "steps"),
        width: int_usize(a, "width"),
        height: int_usize(a, "height"),
    }
}

/// A simulation's `table(params, seed, progress)` ([`GrayScott::table`],
/// [`Turing::table`]).
type Run<P> = fn(&P, Seed, &(dyn Fn(u32) + Sync)) -> Result<Texture, ReactionError>;

/// Samples the run of `params` (validated by the caller) with `table`,
/// shared with every live compilation of the same parameters and seed.
fn build_run<P: std::fmt::Debug>(
    b: &mut Builder,
    a: &Args,
    params: &P,
    steps: u32,
    table: Run<P>,
) -> Result<usize, BuildError> {
    let (seed, name) = (a.seed(), a.name().to_owned());
    let key = format!("{params:?} {seed:?}");
    sample(b, a, true, Some(key), || {
        Ok(with_progress(&name, steps, |cb| table(params, seed, cb))?)
    })
}

fn build_gray_scott(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let params = gray_scott_params(a);
    params.validate()?;
    build_run(b, a, &params, params.steps, GrayScott::table)
}

fn build_turing(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let params = turing_params(a);
    params.validate()?;
    build_run(b, a, &params, params.steps, Turing::table)
}

const GS: GrayScott = GrayScott::DEFAULT;
const TU: Turing = Turing::DEFAULT;

const STEPS_DOC: &str = "explicit Euler steps (0 ..= 10000000; the pattern needs thousands)";
const DT_DOC: &str = "time step; dt * max(diffusion) <= 3/8 and the reaction bound must hold (checked, named in the error)";

/// The reaction-diffusion node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "gray_scott",
        category: "table",
        summary: "Gray-Scott reaction-diffusion (Pearson 1993) run once at compile time: v normalised to [0, 1] as a periodic table covering [0, 1)^2 (spots, stripes, labyrinths by feed and kill)",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::SEED,
            p::cnum("feed", GrayScott::FEED, GS.feed, "feed rate F of u (spots 0.03, stripes 0.026, labyrinth 0.029)"),
            p::cnum("kill", GrayScott::KILL, GS.kill, "kill rate k of v (spots 0.062, stripes 0.055, labyrinth 0.057)"),
            p::cnum("du", GrayScott::DU, GS.du, "diffusion rate of u, texels^2 per unit time"),
            p::cnum("dv", GrayScott::DV, GS.dv, "diffusion rate of v"),
            p::cnum("dt", GrayScott::DT, GS.dt, DT_DOC),
            p::int_in("steps", GrayScott::STEPS, GS.steps as i64, STEPS_DOC),
            side("width", GS.width as i64),
            side("height", GS.height as i64),
            p::int_in("seeds", GrayScott::SEEDS, GS.seeds as i64, "number of initial squares of v"),
            filter("bspline"),
            WRAP,
            BORDER,
        ],
        tiling: Tiling::Variant,
        build: build_gray_scott,
    },
    NodeSpec {
        name: "turing",
        category: "table",
        summary: "Turing's two-morphogen reaction-diffusion as Turk (1991) used it for animal skins, run once at compile time: b normalised to [0, 1] as a periodic table covering [0, 1)^2",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::SEED,
            p::cnum("s", Turing::S, TU.s, "reaction rate s (smaller: larger spots; 0.0125 leopard-like)"),
            p::cnum("da", Turing::DA, TU.da, "diffusion rate of a"),
            p::cnum("db", Turing::DB, TU.db, "diffusion rate of b"),
            p::cnum("beta", Turing::BETA, TU.beta, "mean of the per-cell beta"),
            p::cnum("jitter", Turing::JITTER, TU.jitter, "half-width of the uniform beta jitter"),
            p::cnum("dt", Turing::DT, TU.dt, DT_DOC),
            p::int_in("steps", Turing::STEPS, TU.steps as i64, STEPS_DOC),
            side("width", TU.width as i64),
            side("height", TU.height as i64),
            filter("bspline"),
            WRAP,
            BORDER,
        ],
        tiling: Tiling::Variant,
        build: build_turing,
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_library_defaults() {
        assert_eq!(GS, GrayScott::default());
        assert_eq!(TU, Turing::default());
    }
}
