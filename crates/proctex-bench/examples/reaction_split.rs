//! Gray-Scott steps at a given thread count, for wall-clock, CPU-time and
//! instruction-count comparisons of the parallel stepper
//! (`docs/bench.md`, reaction-diffusion section):
//!
//! ```text
//! cargo build --release -p proctex-bench --example reaction_split
//! target/release/examples/reaction_split 512 400 2    # side, steps, threads
//! ```
//!
//! Prints wall seconds, process CPU seconds (user + system, from
//! `/proc/self/stat`; rayon's idle spinning counts too) and cell updates
//! per second of wall time. On a loaded machine the CPU seconds at 1 and 2
//! threads show whether the parallel run does extra work; the wall times
//! show scaling only on a quiet machine.

use proctex::reaction::GrayScott;
use proctex::Seed;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let side: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(512);
    let steps: u32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(400);
    let threads: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let gs = GrayScott {
        width: side,
        height: side,
        steps,
        feed: 0.03,
        kill: 0.062,
        seeds: 40,
        ..GrayScott::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    let (t, c) = (Instant::now(), proctex_bench::cpu_seconds());
    let s = pool.install(|| gs.simulate(Seed(3), &|_| {}).expect("runs"));
    let (wall, busy) = (t.elapsed().as_secs_f64(), proctex_bench::cpu_seconds() - c);
    black_box(&s);
    let cells = (side * side) as f64 * f64::from(steps);
    println!(
        "{side}x{side}, {steps} steps, {threads} thread(s): wall {wall:.3} s, cpu {busy:.2} s ({:.2} cores busy), {:.0} M cell updates/s, checksum {:08x}",
        busy / wall,
        cells / wall / 1e6,
        s.b.iter().fold(0u32, |h, v| h.rotate_left(5) ^ v.to_bits())
    );
}
