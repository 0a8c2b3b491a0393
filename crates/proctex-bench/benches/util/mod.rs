//! Shared helpers of the throughput benches (bake, sampling, reaction,
//! graph): Criterion runs that also record their best time per iteration,
//! so each bench can print same-run ratios at the end, and rayon pools of
//! a given size.

#![allow(dead_code)] // each bench uses a subset

use criterion::Criterion;
use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Best observed seconds per iteration, by "group/name".
static BEST: Mutex<BTreeMap<String, f64>> = Mutex::new(BTreeMap::new());

/// The best seconds per iteration recorded for `group/name` (NaN if none).
pub fn best(group: &str, name: &str) -> f64 {
    BEST.lock()
        .unwrap()
        .get(&format!("{group}/{name}"))
        .copied()
        .unwrap_or(f64::NAN)
}

/// Benchmarks `f` (one unit of work per call) as `group/name`: sample
/// size 10, short warm-up and measurement, recording the best time.
pub fn run(c: &mut Criterion, group: &str, name: &str, secs: u64, mut f: impl FnMut()) {
    let key = format!("{group}/{name}");
    c.benchmark_group(group)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(secs))
        .bench_function(name, |b| {
            b.iter_custom(|iters| {
                let t = Instant::now();
                for _ in 0..iters {
                    f();
                }
                let d = t.elapsed();
                let per = d.as_secs_f64() / iters as f64;
                let mut m = BEST.lock().unwrap();
                let e = m.entry(key.clone()).or_insert(f64::INFINITY);
                *e = e.min(per);
                d
            })
        });
}

/// A rayon pool of exactly `n` threads.
pub fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .expect("rayon pool")
}

/// The 1-, 5- and 15-minute load averages (Linux), for the report.
pub fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

/// Prints a header line for the summary of `bench`.
pub fn header(bench: &str) {
    println!();
    println!(
        "== {bench} summary (best of each run; load average {}) ==",
        load_average()
    );
}
