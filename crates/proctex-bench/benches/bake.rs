//! End-to-end bakes of the `marble`, `fbm`, `clouds` and `wood` presets through the
//! path `proctex bake` uses (description file -> `Program` -> `Bake` ->
//! `encode::write_png`), at 1 and 2 rayon threads in the same run, with the
//! split between evaluation and PNG encoding.
//!
//! Each iteration bakes a 4096 x 256 strip of the 4096 x 4096 image (rows
//! 0..256, in two 128-row bands so compression overlaps evaluation as in a
//! bake), so a full run stays under three minutes on a quiet machine; the
//! full image costs 16 strips. Set `PROCTEX_BENCH_FULL=1` to
//! also time one whole 4096 x 4096 bake per thread count (slow).
//!
//! Run: `cargo bench -p proctex-bench --bench bake`

mod util;

use criterion::{criterion_group, criterion_main, Criterion};
use proctex::encode::{self, Layout};
use proctex_graph::bake::Bake;
use proctex_graph::{Graph, Options, Program};
use std::hint::black_box;
use std::time::Instant;

const SIDE: u32 = 4096;
const STRIP: usize = 256;
/// Rows per band: half the CLI's (2^20 pixels, 256 rows at width 4096), so a
/// strip has two bands and compression overlaps evaluation as in a bake.
const BAND_ROWS: usize = 128;
const PRESETS: [&str; 4] = ["marble", "fbm", "clouds", "wood"];

fn program(name: &str) -> (Program, f64) {
    let src = proctex_presets::source(name).expect("preset has a description file");
    let g = Graph::parse(&format!("{name}.toml"), src, &[]).expect("preset parses");
    let p = Program::compile(&g, None, Options::default()).expect("preset compiles");
    (p, g.scale)
}

fn png(b: &Bake, layout: Layout, rows: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(8 << 20);
    encode::write_png(
        &mut out,
        SIDE,
        rows as u32,
        layout,
        BAND_ROWS,
        &|y0, bytes| b.band_bytes(y0, layout, bytes),
        &mut |_| {},
    )
    .expect("encode");
    out
}

fn benches(c: &mut Criterion) {
    let mut sizes = Vec::new();
    for name in PRESETS {
        let (p, scale) = program(name);
        let frame = proctex::raster::Frame::of_image(scale, SIDE, SIDE);
        let b = Bake::new(&p, SIDE, SIDE, frame);
        let lay = proctex_bench::bake_layout(&p);
        let stride = SIDE as usize * lay.bytes_per_pixel();
        let mut buf = vec![0u8; STRIP * stride];
        for t in [1, 2] {
            let pool = util::pool(t);
            util::run(c, &format!("bake-{name}"), &format!("eval-{t}t"), 6, || {
                pool.install(|| b.band_bytes(0, lay, &mut buf));
                black_box(&buf);
            });
            util::run(c, &format!("bake-{name}"), &format!("png-{t}t"), 6, || {
                black_box(pool.install(|| png(&b, lay, STRIP)));
            });
        }
        // Encoding alone: the pixels are ready, `fill` only copies them.
        util::pool(1).install(|| b.band_bytes(0, lay, &mut buf));
        let encode_only = |compression: png::Compression| {
            let mut out = Vec::with_capacity(8 << 20);
            if matches!(compression, png::Compression::Fast) {
                encode::write_png(
                    &mut out,
                    SIDE,
                    STRIP as u32,
                    lay,
                    BAND_ROWS,
                    &|y0, bytes| {
                        bytes.copy_from_slice(&buf[y0 * stride..y0 * stride + bytes.len()])
                    },
                    &mut |_| {},
                )
                .expect("encode");
            } else {
                let mut e = png::Encoder::new(&mut out, SIDE, STRIP as u32);
                e.set_color(png::ColorType::Rgb);
                e.set_depth(png::BitDepth::Eight);
                e.set_compression(compression);
                e.write_header()
                    .and_then(|mut w| w.write_image_data(&buf))
                    .expect("encode");
            }
            out
        };
        for t in [1, 2] {
            let pool = util::pool(t);
            util::run(
                c,
                &format!("bake-{name}"),
                &format!("encode-only-{t}t"),
                3,
                || {
                    black_box(pool.install(|| encode_only(png::Compression::Fast)));
                },
            );
        }
        let fast = encode_only(png::Compression::Fast).len();
        let t = Instant::now();
        let balanced = encode_only(png::Compression::Balanced).len();
        let balanced_s = t.elapsed().as_secs_f64();
        sizes.push((name, buf.len(), fast, balanced, balanced_s));
    }

    util::header("bake");
    println!(
        "per 4096x{STRIP} strip (x16 = the 4096x4096 image); seconds, best of 10; 't' = rayon threads"
    );
    println!(
        "{:<8} {:>9} {:>9} {:>7} {:>9} {:>9} {:>7} {:>11} {:>11} {:>8} {:>13}",
        "preset",
        "eval 1t",
        "eval 2t",
        "scale",
        "bake 1t",
        "bake 2t",
        "scale",
        "encode 1t",
        "encode 2t",
        "enc %",
        "Mpx/s (2t)"
    );
    for (name, raw, fast, balanced, balanced_s) in &sizes {
        let g = format!("bake-{name}");
        let (e1, e2) = (util::best(&g, "eval-1t"), util::best(&g, "eval-2t"));
        let (b1, b2) = (util::best(&g, "png-1t"), util::best(&g, "png-2t"));
        let enc = util::best(&g, "encode-only-1t");
        let enc2 = util::best(&g, "encode-only-2t");
        println!(
            "{name:<8} {e1:>9.3} {e2:>9.3} {:>6.2}x {b1:>9.3} {b2:>9.3} {:>6.2}x {enc:>11.4} {enc2:>11.4} {:>7.1}% {:>13.1}",
            e1 / e2,
            b1 / b2,
            100.0 * enc / b1,
            (SIDE as usize * STRIP) as f64 / b2 / 1e6
        );
        println!(
            "         file: raw {:.1} MB -> fast {:.2} MB ({:.1}%), balanced {:.2} MB ({:.1}%, {:.3} s to encode, 1 thread)",
            *raw as f64 / 1e6,
            *fast as f64 / 1e6,
            100.0 * *fast as f64 / *raw as f64,
            *balanced as f64 / 1e6,
            100.0 * *balanced as f64 / *raw as f64,
            balanced_s
        );
    }

    if std::env::var("PROCTEX_BENCH_FULL").is_ok_and(|v| v == "1") {
        println!("full 4096x4096 bakes (one run each):");
        for name in PRESETS {
            let (p, scale) = program(name);
            let b = Bake::new(
                &p,
                SIDE,
                SIDE,
                proctex::raster::Frame::of_image(scale, SIDE, SIDE),
            );
            let mut times = Vec::new();
            let mut files = Vec::new();
            for t in [1, 2] {
                let start = Instant::now();
                files.push(
                    util::pool(t)
                        .install(|| png(&b, proctex_bench::bake_layout(&p), SIDE as usize)),
                );
                times.push(start.elapsed().as_secs_f64());
            }
            assert_eq!(
                files[0], files[1],
                "{name}: output depends on the thread count"
            );
            println!(
                "  {name:<8} 1t {:.2} s, 2t {:.2} s, scaling {:.2}x, {:.2} MB",
                times[0],
                times[1],
                times[0] / times[1],
                files[0].len() as f64 / 1e6
            );
        }
    }
}

criterion_group!(bake_benches, benches);
criterion_main!(bake_benches);
