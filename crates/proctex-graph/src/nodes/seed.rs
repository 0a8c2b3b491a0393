//! `seed_offset` (FastNoise2's SeedOffset): re-seeds a whole subgraph.
//! Every random node under `input` is built with its seed plus `offset`
//! (on top of the bake's `--seed` and its own `seed` key), so one
//! description gives many decorrelated variants, e.g. the x and y
//! displacements of a warp from one noise node. The input is compiled
//! again for the shifted seeds: the same node read inside and outside the
//! `seed_offset` is two different fields.

use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, Tiling, ValueType};

fn build(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let offset = u64::try_from(a.int("offset")).unwrap_or(0);
    b.input_reseeded(a, "input", offset)
}

/// The seed node types.
pub const SPECS: &[NodeSpec] = &[NodeSpec {
    name: "seed_offset",
    category: "math",
    summary: "the scalar input with every seed in its subgraph shifted by `offset` (a decorrelated variant of it)",
    output: ValueType::Scalar,
    params: &[
        p::input("input", ValueType::Scalar, "the subgraph to re-seed (a scalar node)"),
        p::int("offset", 0, u32::MAX as i64, 1, "added to the seed of every node under `input`"),
    ],
    tiling: Tiling::Transparent,
    build,
}];

#[cfg(test)]
mod tests {
    use crate::{Graph, Options, Program};
    use glam::DVec3;
    use proctex::Seed;

    fn eval(src: &str, seed: u64) -> Vec<f32> {
        let g = Graph::parse("s.toml", src, &[]).unwrap();
        let p = Program::compile(
            &g,
            None,
            Options {
                seed: Seed(seed),
                tile: None,
            },
        )
        .unwrap_or_else(|e| panic!("{}", e.plain()));
        let pts: Vec<DVec3> = (0..200)
            .map(|i| DVec3::new(0.037 * f64::from(i), 0.3 + 0.011 * f64::from(i), 0.0))
            .collect();
        let mut out = vec![0.0; pts.len()];
        p.points_scalar(&pts, false, &mut out);
        out
    }

    const NOISE: &str = "[nodes.n]\ntype = \"fbm\"\nfrequency = 3\noctaves = 3\nseed = 5\n";

    /// A shift of `k` is the bake seed plus `k` for the whole subgraph
    /// (nested shifts add); outside it nothing changes.
    #[test]
    fn offsets_reseed_the_subgraph() {
        let plain = |s| eval(&format!("version = 1\noutput = \"n\"\n{NOISE}"), s);
        let shifted = |k: u64, s| {
            eval(
                &format!("version = 1\noutput = \"o\"\n{NOISE}[nodes.o]\ntype = \"seed_offset\"\ninput = \"n\"\noffset = {k}\n"),
                s,
            )
        };
        assert_eq!(shifted(3, 0), plain(3));
        assert_eq!(shifted(3, 10), plain(13));
        assert_eq!(shifted(0, 7), plain(7));
        assert_ne!(shifted(1, 0), plain(0));
        let nested = eval(
            &format!("version = 1\noutput = \"o\"\n{NOISE}[nodes.o]\ntype = \"seed_offset\"\noffset = 2\ninput = {{ type = \"seed_offset\", input = \"n\", offset = 4 }}\n"),
            0,
        );
        assert_eq!(nested, plain(6));
        // The same node inside and outside: two fields (and the difference
        // of the node with itself at offset 0 is exactly 0).
        let diff = |k: u64| {
            eval(
                &format!("version = 1\noutput = \"d\"\n{NOISE}[nodes.o]\ntype = \"seed_offset\"\ninput = \"n\"\noffset = {k}\n[nodes.d]\ntype = \"sub\"\na = \"n\"\nb = \"o\"\n"),
                0,
            )
        };
        assert!(diff(0).iter().all(|&v| v == 0.0));
        assert!(diff(1).iter().any(|&v| v.abs() > 0.05));
    }
}
