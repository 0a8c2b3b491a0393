//! Presets of the pattern family (lecture 6): checkerboard, stripes, bricks.

use crate::{ramped, Preset};
use glam::{DVec2, DVec3};
use proctex::color::ramp::{Interpolation, Ramp};
use proctex::pattern::bricks::Bricks;
use proctex::pattern::checker::Checker;
use proctex::pattern::stripes::Stripes;

fn two_colour(a: [u8; 3], b: [u8; 3]) -> Ramp {
    Ramp::from_srgb8([(0.0, a), (1.0, b)], Interpolation::Linear).expect("valid stops")
}

pub(crate) fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "checker",
            summary: "checkerboard of unit cells, hard edges (2D; the same pattern exists in 3D)",
            scale: 8.0,
            build: |_| {
                Ok(ramped(
                    Checker::classic(),
                    two_colour([40, 44, 52], [235, 232, 220]),
                ))
            },
        },
        Preset {
            name: "stripes",
            summary:
                "regular stripes: a square wave along a direction, period 1, duty 0.5, soft edges",
            scale: 8.0,
            build: |_| {
                let s = Stripes::new(DVec3::new(1.0, 0.35, 0.0), 1.0, 0.5, 0.06)
                    .map_err(|e| e.to_string())?;
                Ok(ramped(s, two_colour([30, 60, 110], [240, 200, 80])))
            },
        },
        Preset {
            name: "bricks",
            summary: "running-bond bricks with mortar joints (2D pattern)",
            scale: 6.0,
            build: |_| {
                let b = Bricks::new(DVec2::new(1.0, 0.45), 0.05, 0.5, 0.02)
                    .map_err(|e| e.to_string())?;
                Ok(ramped(b, two_colour([200, 195, 185], [150, 60, 40])))
            },
        },
    ]
}
