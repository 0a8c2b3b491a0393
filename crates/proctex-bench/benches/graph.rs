//! The compiled graph evaluator against the same texture hand-written on
//! the library: the `marble` preset (one `marble` node) and the tutorial's
//! node-by-node marble (docs/examples/marble.toml: plane_distance,
//! turbulence, mul/add/sin/abs, ramp) through `Program` + `Bake`, against
//! `Slice { Marble::classic }` (the preset's Rust builder) rendered with
//! `proctex::raster::render_color`; 512 x 512, single thread.
//!
//! Run: `cargo bench -p proctex-bench --bench graph`

mod util;

use criterion::{criterion_group, criterion_main, Criterion};
use proctex::field::Slice;
use proctex::raster::render_color;
use proctex::solid::marble::Marble;
use proctex::Seed;
use proctex_graph::bake::Bake;
use proctex_graph::{Graph, Options, Program};
use std::hint::black_box;

const SIDE: u32 = 512;

fn compile(file: &str, src: &str) -> (Program, f64) {
    let g = Graph::parse(file, src, &[]).expect("parses");
    let p = Program::compile(&g, None, Options::default()).expect("compiles");
    (p, g.scale)
}

fn benches(c: &mut Criterion) {
    let pool = util::pool(1);
    let (preset, scale) = compile("marble.toml", proctex_presets::source("marble").unwrap());
    let (nodes, nodes_scale) = compile(
        "docs/examples/marble.toml",
        include_str!("../../../docs/examples/marble.toml"),
    );
    let frame = proctex::raster::Frame::of_image(scale, SIDE, SIDE);
    let hand = Slice {
        field: Marble::classic(Seed(0)),
        at: 0.0,
    };
    util::run(c, "marble-512", "hand-written", 4, || {
        black_box(pool.install(|| render_color(&hand, SIDE as usize, SIDE as usize, frame)));
    });
    let b = Bake::new(&preset, SIDE, SIDE, frame);
    util::run(c, "marble-512", "graph-preset", 4, || {
        black_box(pool.install(|| b.image_rgb()));
    });
    let b = Bake::new(
        &nodes,
        SIDE,
        SIDE,
        proctex::raster::Frame::of_image(nodes_scale, SIDE, SIDE),
    );
    util::run(c, "marble-512", "graph-nodes", 4, || {
        black_box(pool.install(|| b.image_rgb()));
    });

    util::header("graph");
    let hand = util::best("marble-512", "hand-written");
    for name in ["graph-preset", "graph-nodes"] {
        let t = util::best("marble-512", name);
        println!(
            "marble {SIDE}x{SIDE}, 1 thread: {name} {:.1} ms vs hand-written {:.1} ms: {:.2}x (target <= 1.5x)",
            t * 1e3,
            hand * 1e3,
            t / hand
        );
    }
}

criterion_group!(graph_benches, benches);
criterion_main!(graph_benches);
