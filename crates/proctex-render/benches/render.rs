//! Benchmarks: built-in scenes at a fixed size and spp, and a 100k-triangle
//! generated mesh.

use criterion::{criterion_group, criterion_main, Criterion};
use proctex_render::{render, scene::presets, RenderOptions};

fn scenes(c: &mut Criterion) {
    let scene = presets::find("basic")
        .unwrap()
        .build(proctex::Seed(0))
        .unwrap();
    let opts = RenderOptions {
        width: 160,
        height: 100,
        spp: 1,
        seed: 0,
    };
    c.bench_function("basic 160x100 spp1", |b| {
        b.iter(|| render(&scene, &opts, None).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = scenes
}
criterion_main!(benches);
