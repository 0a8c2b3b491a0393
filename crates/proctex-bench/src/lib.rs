//! Benchmarks of proctex's kernels against peer crates; see
//! `benches/peers.rs` and `docs/bench.md`. This library holds the shared
//! grid definitions so every contender samples exactly the same points, and
//! the helpers the bake benches and the split examples share.

#![warn(missing_docs)]

/// Width and height of the 2D benchmark grid.
pub const GRID2: usize = 2048;
/// Width, height and depth of the 3D benchmark grid.
pub const GRID3: [usize; 3] = [256, 256, 64];
/// Lattice frequency of every benchmark (cells per sample step).
pub const FREQ: f64 = 0.01;
/// Number of fBm octaves.
pub const OCTAVES: u32 = 5;

/// The benchmark fractal of `kind` (`FractalParams::fbm(OCTAVES)` and the
/// like): `OCTAVES` octaves of the default Perlin 2D at `FREQ`, random
/// octave offsets, seed 1.
#[must_use]
pub fn fractal2(
    kind: fn(u32) -> proctex::fractal::FractalParams,
) -> proctex::fractal::Fractal<proctex::noise::perlin::Perlin2> {
    use proctex::fractal::{Fractal, Offsets};
    use proctex::noise::perlin::{Perlin2, PerlinParams};
    Fractal::new(
        Perlin2::new(PerlinParams::default()).expect("default parameters"),
        proctex::Seed(1),
        kind(OCTAVES)
            .with_frequency(FREQ)
            .with_offsets(Offsets::Random),
    )
    .expect("valid constant parameters")
}

/// The stored layout `proctex bake` picks by default for a program's
/// output: sRGB (or linear for data) RGB8 for colour, linear grey16 for
/// scalars.
#[must_use]
pub fn bake_layout(p: &proctex_graph::Program) -> proctex::encode::Layout {
    use proctex::encode::Layout;
    if p.is_color() {
        Layout {
            channels: 3,
            depth: 8,
            srgb: !p.is_data(),
        }
    } else {
        Layout {
            channels: 1,
            depth: 16,
            srgb: false,
        }
    }
}

/// CPU seconds (user + system) this process has used so far, from
/// `/proc/self/stat` (Linux; 0 elsewhere), at clock-tick (10 ms) resolution.
#[must_use]
pub fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = s.rsplit(')').next().unwrap_or("");
    let f: Vec<f64> = after
        .split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect();
    // Fields 14 and 15 of stat (utime, stime), in clock ticks (100 Hz).
    (f.get(11).copied().unwrap_or(0.0) + f.get(12).copied().unwrap_or(0.0)) / 100.0
}

/// Number of points of the random-point benchmarks (2^20).
pub const POINTS: usize = 1 << 20;

/// `n` pseudo-random 3D points uniform in `[0, 1000)^3` (coordinate `a` of
/// point `i` from `lowbias32(4 i + a + 0x5EED)`, so another program can
/// generate the same ones), the points of the `points_*` groups of the
/// `peers` bench and of `kcount points-*`.
#[must_use]
pub fn random_points3(n: usize) -> Vec<proctex::glam::DVec3> {
    let c = |i: usize, a: u32| {
        let h = proctex::hash::lowbias32((i as u32).wrapping_mul(4).wrapping_add(a + 0x5EED));
        f64::from(h >> 8) / 16_777_216.0 * 1000.0
    };
    (0..n)
        .map(|i| proctex::glam::DVec3::new(c(i, 0), c(i, 1), c(i, 2)))
        .collect()
}
