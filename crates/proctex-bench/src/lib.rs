//! Benchmarks of proctex's kernels against peer crates; see
//! `benches/peers.rs` and `docs/bench.md`. This library holds the shared
//! grid definitions so every contender samples exactly the same points.

#![warn(missing_docs)]

/// Width and height of the 2D benchmark grid.
pub const GRID2: usize = 2048;
/// Width, height and depth of the 3D benchmark grid.
pub const GRID3: [usize; 3] = [256, 256, 64];
/// Lattice frequency of every benchmark (cells per sample step).
pub const FREQ: f64 = 0.01;
/// Number of fBm octaves.
pub const OCTAVES: u32 = 5;
