//! Reaction-diffusion throughput: Gray-Scott steps on a 512 x 512 grid
//! (the presets' stepper: 9-point Laplacian, explicit Euler) at 1 and 2
//! rayon threads, in cell updates per second, set against the machine's
//! limits measured in the same run: memory bandwidth (a copy loop over a
//! buffer far larger than the caches, and one the size of the grid's
//! working set) and an estimate of peak f32 throughput.
//!
//! Run: `cargo bench -p proctex-bench --bench reaction`

mod util;

use criterion::{criterion_group, criterion_main, Criterion};
use proctex::reaction::GrayScott;
use proctex::Seed;
use std::hint::black_box;

const SIDE: usize = 512;
const STEPS: u32 = 100;
/// Floating-point operations per cell update (Gray-Scott): two 9-point
/// Laplacians of 11 (6 adds for the edge and corner sums, 4 x edge, +
/// corner, 20 x centre, -, x 1/6) and the reaction terms (u v^2: 2;
/// u' = u + dt (du Lu - uvv + F (1 - u)): 7; v' = v + dt (dv Lv + uvv -
/// (F + k) v): 6).
const FLOPS_PER_CELL: f64 = 22.0 + 2.0 + 7.0 + 6.0;
/// Bytes moved per cell update when the neighbour rows stay in cache:
/// read u, v and write u', v' (f32).
const BYTES_PER_CELL: f64 = 16.0;

fn benches(c: &mut Criterion) {
    let gs = GrayScott {
        width: SIDE,
        height: SIDE,
        steps: STEPS,
        feed: 0.03,
        kill: 0.062,
        seeds: 40,
        ..GrayScott::default()
    };
    for t in [1, 2] {
        let pool = util::pool(t);
        util::run(c, "gray-scott-512", &format!("{t}t"), 5, || {
            black_box(pool.install(|| gs.simulate(Seed(3), &|_| {}).unwrap()));
        });
    }
    // Copy bandwidth (read + write bytes per second) for a 256 MiB buffer
    // (DRAM) and a 4 MiB one (the grid's two species, old and new).
    for (name, mib) in [("copy-256MiB", 256usize), ("copy-4MiB", 4)] {
        let n = mib << 18; // f32s
        let src = vec![1.0f32; n];
        let mut dst = vec![0.0f32; n];
        let reps = (1024 / mib).max(1);
        util::run(c, "bandwidth", name, 3, || {
            for _ in 0..reps {
                dst.copy_from_slice(black_box(&src));
                black_box(&mut dst);
            }
        });
    }

    util::header("reaction");
    let cells = (SIDE * SIDE) as f64 * STEPS as f64;
    let init = {
        let t = std::time::Instant::now();
        black_box(gs.initial(Seed(3)));
        t.elapsed().as_secs_f64()
    };
    let bw = |name: &str, mib: usize| {
        let reps = (1024 / mib).max(1) as f64;
        2.0 * (mib << 20) as f64 * reps / util::best("bandwidth", name)
    };
    let (dram, cache) = (bw("copy-256MiB", 256), bw("copy-4MiB", 4));
    println!(
        "copy bandwidth (read + write): 256 MiB {:.1} GB/s, 4 MiB {:.1} GB/s (one thread)",
        dram / 1e9,
        cache / 1e9
    );
    for t in [1, 2] {
        let s = util::best("gray-scott-512", &format!("{t}t")) - init;
        let rate = cells / s;
        println!(
            "Gray-Scott {SIDE}x{SIDE}, {STEPS} steps, {t} thread(s): {:.1} ms, {:.0} M cell updates/s = {:.1} GFLOP/s ({FLOPS_PER_CELL} flops/cell), {:.1} GB/s ({BYTES_PER_CELL} B/cell): {:.0}% of the 4 MiB copy bandwidth x {t}",
            s * 1e3,
            rate / 1e6,
            rate * FLOPS_PER_CELL / 1e9,
            rate * BYTES_PER_CELL / 1e9,
            100.0 * rate * BYTES_PER_CELL / (cache * t as f64),
        );
    }
    println!(
        "peak estimate: Zen 4 issues 2 FADD + 2 FMUL of 256 bits per cycle = 32 f32 flops/cycle/core (no FMA: results must be bit-identical); at 2.6 GHz 83 GFLOP/s per core"
    );
}

criterion_group!(reaction_benches, benches);
criterion_main!(reaction_benches);
