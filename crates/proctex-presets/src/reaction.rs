//! Presets of the reaction family (lecture 4 "mixed methods", 6): a
//! reaction-diffusion simulation run once at build time (Gray-Scott
//! 128 x 128, Turing 96 x 96; periodic, so it tiles) into a table texture, sampled with the
//! interpolating B-spline and shown through a colour ramp. The domain is
//! `(u, v)`: `scale = 2` shows 2 x 2 tiles. Long runs show a progress bar
//! on a terminal (stderr).
//!
//! The presets are built from their description files
//! (`presets/reaction-*.toml`, a `gray_scott` or `turing` node and a
//! `ramp`); these Rust builders are kept as the reference the files are
//! tested against, bit for bit.

use crate::{ramped, Built, Preset};
use indicatif::{ProgressBar, ProgressStyle};
use proctex::color::ramp::{Interpolation, Ramp};
use proctex::reaction::{GrayScott, ReactionError, Turing};
use proctex::table::{Filter, TableTexture, Texture, WrapMode};
use proctex::Seed;

/// Runs `sim` with a progress bar named `name` over `steps`.
fn with_progress(
    name: &str,
    steps: u32,
    sim: impl FnOnce(&(dyn Fn(u32) + Sync)) -> Result<Texture, ReactionError>,
) -> Result<Texture, String> {
    let bar = ProgressBar::new(steps as u64);
    if let Ok(style) = ProgressStyle::with_template("{msg} {bar:30} {pos}/{len} steps") {
        bar.set_style(style);
    }
    bar.set_message(name.to_owned());
    let r = sim(&|done| bar.set_position(done as u64));
    bar.finish_and_clear();
    r.map_err(|e| e.to_string())
}

fn ramp(stops: &[(f32, [u8; 3])]) -> Ramp {
    Ramp::from_srgb8(stops.iter().copied(), Interpolation::Smooth).expect("valid stops")
}

fn show(t: Texture, r: Ramp) -> Built {
    ramped(
        TableTexture::new(t, Filter::BSpline, WrapMode::default()),
        r,
    )
}

fn gray_scott(name: &str, feed: f64, kill: f64, seed: Seed, r: Ramp) -> Result<Built, String> {
    let p = GrayScott {
        feed,
        kill,
        ..GrayScott::default()
    };
    let t = with_progress(name, p.steps, |cb| p.table(seed, cb))?;
    Ok(show(t, r))
}

fn turing(name: &str, s: f64, steps: u32, seed: Seed, r: Ramp) -> Result<Built, String> {
    let p = Turing {
        s,
        steps,
        width: 96,
        height: 96,
        ..Turing::default()
    };
    let t = with_progress(name, p.steps, |cb| p.table(seed, cb))?;
    Ok(show(t, r))
}

pub(crate) fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "reaction-spots",
            summary: "Gray-Scott reaction-diffusion, feed 0.03 kill 0.062: spots (tiling table)",
            scale: 2.0,
            build: |c| {
                gray_scott(
                    "reaction-spots",
                    0.03,
                    0.062,
                    c.seed,
                    ramp(&[
                        (0.0, [18, 28, 60]),
                        (0.6, [80, 150, 200]),
                        (1.0, [240, 250, 255]),
                    ]),
                )
            },
        },
        Preset {
            name: "reaction-stripes",
            summary: "Gray-Scott reaction-diffusion, feed 0.026 kill 0.055: stripes (tiling table)",
            scale: 2.0,
            build: |c| {
                gray_scott(
                    "reaction-stripes",
                    0.026,
                    0.055,
                    c.seed,
                    ramp(&[
                        (0.0, [245, 240, 230]),
                        (0.5, [120, 110, 100]),
                        (1.0, [15, 15, 18]),
                    ]),
                )
            },
        },
        Preset {
            name: "reaction-labyrinth",
            summary:
                "Gray-Scott reaction-diffusion, feed 0.029 kill 0.057: labyrinth (tiling table)",
            scale: 2.0,
            build: |c| {
                gray_scott(
                    "reaction-labyrinth",
                    0.029,
                    0.057,
                    c.seed,
                    ramp(&[
                        (0.0, [250, 225, 200]),
                        (0.55, [230, 120, 90]),
                        (1.0, [120, 30, 40]),
                    ]),
                )
            },
        },
        Preset {
            name: "reaction-leopard",
            summary:
                "Turing/Turk reaction-diffusion, s 0.0125: dark spots on tan, leopard-like (tiling)",
            scale: 2.0,
            build: |c| {
                turing(
                    "reaction-leopard",
                    0.0125,
                    12000,
                    c.seed,
                    ramp(&[
                        (0.0, [30, 20, 12]),
                        (0.35, [60, 40, 20]),
                        (0.6, [200, 150, 80]),
                        (1.0, [235, 200, 130]),
                    ]),
                )
            },
        },
    ]
}
