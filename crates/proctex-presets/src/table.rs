//! Presets of the table family (lecture 5): one small seeded table of
//! random colours (16 x 16 texels) magnified with each interpolation
//! filter, the way the lecture's slides compare them. The image shows the
//! table once (`scale = 1`: the domain is `(u, v)`); `repeat` wrap.
//!
//! The presets are built from their description files
//! (`presets/table-*.toml`, a `random_table` node); these Rust builders are
//! kept as the reference the files are tested against, bit for bit.

use crate::{Built, Preset};
use glam::Vec4;
use proctex::color::srgb::srgb_to_linear;
use proctex::hash::{hash3, to_unit};
use proctex::table::{Filter, TableTexture, Texture, WrapMode};
use proctex::Seed;

/// Side of the demonstration table, in texels.
const SIDE: usize = 16;

/// The 16 x 16 demonstration table for `seed`: random colours drawn in
/// sRGB (so they look evenly spread), stored linear.
pub(crate) fn demo_table(seed: Seed) -> Texture {
    let s = seed.hash32();
    Texture::from_fn(SIDE, SIDE, 3, |x, y| {
        let c = |k: i32| srgb_to_linear(to_unit(hash3(s, x as i32, y as i32, k)));
        Vec4::new(c(0), c(1), c(2), 1.0)
    })
    .expect("16x16 is a valid size")
}

fn build(seed: Seed, filter: Filter) -> Built {
    let tt = TableTexture::new(demo_table(seed), filter, WrapMode::default());
    Built {
        color: Box::new(tt.clone()),
        scalar: Some(Box::new(tt)),
    }
}

pub(crate) fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "table-nearest",
            summary: "16x16 random table magnified, nearest texel (no interpolation; blocky)",
            scale: 1.0,
            build: |c| Ok(build(c.seed, Filter::Nearest)),
        },
        Preset {
            name: "table-bilinear",
            summary: "16x16 random table magnified, bilinear (C0; visible creases at texel centres)",
            scale: 1.0,
            build: |c| Ok(build(c.seed, Filter::Bilinear)),
        },
        Preset {
            name: "table-bicubic",
            summary: "16x16 random table magnified, bicubic Keys a=-0.5 (C1, interpolating, slight overshoot)",
            scale: 1.0,
            build: |c| Ok(build(c.seed, Filter::Bicubic)),
        },
        Preset {
            name: "table-bspline",
            summary: "16x16 random table magnified, interpolating cubic B-spline (prefiltered, C2)",
            scale: 1.0,
            build: |c| Ok(build(c.seed, Filter::BSpline)),
        },
        Preset {
            name: "table-bspline-approx",
            summary: "16x16 random table magnified, cubic B-spline on raw texels (C2, smoothing)",
            scale: 1.0,
            build: |c| Ok(build(c.seed, Filter::BSplineApprox)),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn interpolating_presets_hit_the_texels() {
        let t = demo_table(Seed(0));
        for p in presets() {
            let b = p.instantiate(&crate::BuildCtx::default()).unwrap();
            let uv = DVec2::new(3.5 / 16.0, 7.5 / 16.0);
            let d = (b.color.color(uv) - t.texel(3, 7).truncate())
                .abs()
                .max_element();
            if p.name == "table-bspline-approx" {
                assert!(d > 1e-3, "{}", p.name);
            } else {
                assert!(d < 1e-5, "{} {d}", p.name);
            }
        }
    }
}
