//! Checks the lecture's claim (8.5) that sparse convolution is "more
//! efficient at the same quality" than interpolation (lattice) noise: time
//! per sample of value noise, Perlin noise and sparse convolution at the
//! densities the spectral tests use (1, 3, 10, 30 impulses per filter area),
//! table vs direct kernel, plus Gabor noise; in 2D and 3D.
//!
//! Every case fills the same 256 x 256 grid (65 536 samples) on one thread
//! through `fill_grid`, over 16 feature sizes (lattice cells / filter radii).
//! Run: `cargo bench -p proctex --bench sparse_vs_lattice`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::{DVec2, DVec3};
use proctex::field::Field;
use proctex::noise::gabor::{GaborNoise2, GaborParams};
use proctex::noise::perlin::{Perlin2, Perlin3, PerlinParams};
use proctex::noise::sparse::{KernelEval, SparseNoise2, SparseNoise3, SparseParams};
use proctex::noise::value::{ValueNoise2, ValueNoise3, ValueParams};
use std::hint::black_box;
use std::time::Duration;

const SIDE: usize = 256;
const STEP: f64 = 16.0 / SIDE as f64;

fn grid2(f: &dyn Field<DVec2>, out: &mut [f32]) {
    f.fill_grid(
        DVec2::splat(0.5 * STEP),
        DVec2::new((DVec2::splat(STEP)).x, 0.0),
        DVec2::new(0.0, (DVec2::splat(STEP)).y),
        SIDE,
        out,
    );
}

fn grid3(f: &dyn Field<DVec3>, out: &mut [f32]) {
    let o = DVec3::new(0.5 * STEP, 0.5 * STEP, 0.37);
    f.fill_grid(o, DVec3::X * STEP, DVec3::Y * STEP, SIDE, out);
}

fn bench_2d(c: &mut Criterion) {
    let mut g = c.benchmark_group("noise2d_256x256");
    g.throughput(Throughput::Elements((SIDE * SIDE) as u64));
    let mut out = vec![0.0f32; SIDE * SIDE];
    let value = ValueNoise2::new(ValueParams::default()).unwrap();
    let perlin = Perlin2::new(PerlinParams::default()).unwrap();
    g.bench_function("value-quintic", |b| {
        b.iter(|| grid2(black_box(&value), &mut out))
    });
    g.bench_function("perlin", |b| b.iter(|| grid2(black_box(&perlin), &mut out)));
    for eval in [KernelEval::Table, KernelEval::Direct] {
        for density in [1.0f32, 3.0, 10.0, 30.0] {
            let n = SparseNoise2::new(SparseParams {
                density,
                eval,
                ..Default::default()
            })
            .unwrap();
            let id = BenchmarkId::new(format!("sparse-{eval:?}").to_lowercase(), density);
            g.bench_with_input(id, &n, |b, n| b.iter(|| grid2(black_box(n), &mut out)));
        }
    }
    let gabor = GaborNoise2::new(GaborParams::default()).unwrap();
    g.bench_function("gabor-16", |b| {
        b.iter(|| grid2(black_box(&gabor), &mut out))
    });
    g.finish();
}

fn bench_3d(c: &mut Criterion) {
    let mut g = c.benchmark_group("noise3d_slice_256x256");
    g.throughput(Throughput::Elements((SIDE * SIDE) as u64));
    let mut out = vec![0.0f32; SIDE * SIDE];
    let value = ValueNoise3::new(ValueParams::default()).unwrap();
    let perlin = Perlin3::new(PerlinParams::default()).unwrap();
    g.bench_function("value-quintic", |b| {
        b.iter(|| grid3(black_box(&value), &mut out))
    });
    g.bench_function("perlin", |b| b.iter(|| grid3(black_box(&perlin), &mut out)));
    for density in [3.0f32, 10.0] {
        let n = SparseNoise3::new(SparseParams {
            density,
            ..Default::default()
        })
        .unwrap();
        let id = BenchmarkId::new("sparse-table", density);
        g.bench_with_input(id, &n, |b, n| b.iter(|| grid3(black_box(n), &mut out)));
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(15)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! { name = benches; config = config(); targets = bench_2d, bench_3d }
criterion_main!(benches);
