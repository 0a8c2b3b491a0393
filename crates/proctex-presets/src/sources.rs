//! The presets' description files (`presets/NAME.toml`), embedded in the
//! binary. [`crate::all`] builds every preset listed here through the
//! graph, so `proctex show NAME` prints exactly what is baked.

use crate::{BuildCtx, Built};

macro_rules! sources {
    ($($name:literal),* $(,)?) => {
        /// `(preset name, TOML source)`.
        pub(crate) const SOURCES: &[(&str, &str)] = &[$(($name, include_str!(concat!("../presets/", $name, ".toml")))),*];

        /// The graph-backed builder of preset `name`.
        pub(crate) fn builder(name: &str) -> Option<fn(&BuildCtx) -> Result<Built, String>> {
            match name {
                $($name => Some(|c| crate::graph_build($name, c)),)*
                _ => None,
            }
        }
    };
}

sources!(
    "bricks",
    "checker",
    "clouds",
    "fbm",
    "fbm-tileable",
    "gabor",
    "gabor-anisotropic",
    "improved-perlin",
    "improved-perlin-3d",
    "julia",
    "mandelbrot",
    "marble",
    "perlin",
    "perlin-3d",
    "perlin-value",
    "reaction-labyrinth",
    "reaction-leopard",
    "reaction-spots",
    "reaction-stripes",
    "ridged",
    "sparse-convolution",
    "sparse-convolution-tileable",
    "spectral",
    "spectral-band",
    "stripes",
    "table-bicubic",
    "table-bilinear",
    "table-bspline",
    "table-bspline-approx",
    "table-nearest",
    "turbulence",
    "value-noise",
    "value-noise-bspline",
    "white-noise",
    "white-noise-table",
    "wood",
);

#[cfg(test)]
mod tests {
    use super::SOURCES;
    use crate::{rust_presets, BuildCtx};
    use glam::DVec2;
    use proctex::raster::{render_color, Frame};
    use proctex::Seed;
    use sha2::{Digest, Sha256};
    use std::fmt::Write as _;

    fn frame(scale: f64) -> Frame {
        Frame {
            origin: DVec2::ZERO,
            size: DVec2::splat(scale),
        }
    }

    fn bits(v: &[glam::Vec3]) -> Vec<u32> {
        v.iter()
            .flat_map(|c| [c.x.to_bits(), c.y.to_bits(), c.z.to_bits()])
            .collect()
    }

    /// Each description file bakes exactly the pixels of the preset's Rust
    /// builder (bit for bit, two seeds), and carries its name, summary and
    /// scale.
    #[test]
    fn description_files_reproduce_the_rust_presets() {
        for p in rust_presets() {
            let Some(src) = crate::source(p.name) else {
                continue;
            };
            let g = proctex_graph::Graph::parse(p.name, src, &[])
                .unwrap_or_else(|e| panic!("{}", e.plain()));
            assert_eq!(g.name.as_deref(), Some(p.name));
            assert_eq!(g.summary.as_deref(), Some(p.summary), "{}", p.name);
            assert_eq!(g.scale, p.scale, "{}", p.name);
            // Reaction-diffusion runs take ~1 s each: one seed for those.
            let seeds: &[u64] = if p.name.starts_with("reaction-") {
                &[0]
            } else {
                &[0, 7]
            };
            for &seed in seeds {
                let ctx = BuildCtx { seed: Seed(seed) };
                let rust = (p.build)(&ctx).unwrap();
                let graph = crate::graph_build(p.name, &ctx).unwrap();
                let a = render_color(&*rust.color, 64, 64, frame(p.scale));
                let b = render_color(&*graph.color, 64, 64, frame(p.scale));
                assert!(
                    bits(&a) == bits(&b),
                    "{} (seed {seed}): the TOML bake differs from the Rust preset",
                    p.name
                );
            }
        }
    }

    /// Every preset is a description file (so `proctex show NAME` prints
    /// it), and every description file is a preset.
    #[test]
    fn every_preset_has_a_description_file() {
        let names: Vec<&str> = rust_presets().iter().map(|p| p.name).collect();
        for n in &names {
            assert!(
                crate::source(n).is_some(),
                "preset {n} has no presets/{n}.toml"
            );
        }
        for (n, _) in SOURCES {
            assert!(names.contains(n), "presets/{n}.toml is no preset");
        }
    }

    /// Golden hashes of every description file's 64x64 sRGB bake. Set
    /// `PROCTEX_UPDATE_GOLDEN=1` to rewrite `presets/golden.txt` on purpose.
    #[test]
    fn golden_hashes() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/presets/golden.txt");
        let mut text = String::new();
        // Reaction-diffusion presets take ~1 s each to build: their 64x64
        // hashes are checked by tests/golden.rs (every preset, built from
        // these files) and their pixels against the Rust builders above.
        for (name, _) in SOURCES.iter().filter(|(n, _)| !n.starts_with("reaction-")) {
            let scale = crate::all()
                .into_iter()
                .find(|p| p.name == *name)
                .map_or(1.0, |p| p.scale);
            let built = crate::graph_build(name, &BuildCtx::default()).unwrap();
            let px = render_color(&*built.color, 64, 64, frame(scale));
            let bytes: Vec<u8> = px
                .iter()
                .flat_map(|c| [c.x, c.y, c.z])
                .map(proctex::color::linear_to_srgb8)
                .collect();
            let _ = writeln!(text, "{name} {:x}", Sha256::digest(&bytes));
        }
        if std::env::var_os("PROCTEX_UPDATE_GOLDEN").is_some() {
            std::fs::write(path, &text).unwrap();
            return;
        }
        let stored = std::fs::read_to_string(path).unwrap_or_default();
        for line in text.lines() {
            assert!(stored.lines().any(|l| l == line), "golden mismatch or missing: `{line}` (run with PROCTEX_UPDATE_GOLDEN=1 if intended)");
        }
    }
}
