//! Presets of the solid-texture family (lecture 3, 9, 10): wood, marble and
//! clouds. Wood and marble are 3D colour fields shown on the slice `z = 0`
//! through the block (the plane their default trunk axis and layer plane are
//! set up for: a flat-sawn board, a polished slab).

use crate::{Built, Preset};
use proctex::field::Slice;
use proctex::solid::{clouds::Clouds, marble::Marble, wood::Wood};

pub(crate) fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "clouds",
            summary: "clouds: 7-octave Perlin fBm through a sky ramp with a coverage threshold",
            scale: 4.0,
            build: |c| Ok(Built { color: Box::new(Clouds::classic(c.seed)), scalar: None }),
        },
        Preset {
            name: "wood",
            summary: "wood (solid): ring ramp B(D (1 + k1 Noise1) + k2 Noise2) around a tilted trunk, with grain; slice z = 0",
            scale: 1.0,
            build: |c| Ok(Built { color: Box::new(Slice { field: Wood::classic(c.seed), z: 0.0 }), scalar: None }),
        },
        Preset {
            name: "marble",
            summary: "marble (solid): vein ramp B(D + Turb) across a layer plane; slice z = 0",
            scale: 4.0,
            build: |c| Ok(Built { color: Box::new(Slice { field: Marble::classic(c.seed), z: 0.0 }), scalar: None }),
        },
    ]
}
