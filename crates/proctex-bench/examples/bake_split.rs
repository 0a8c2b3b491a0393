//! One preset bake split into its phases, for wall-clock, CPU-time and
//! instruction-count measurements (`docs/bench.md`, bake section):
//!
//! ```text
//! cargo build --release -p proctex-bench --example bake_split
//! target/release/examples/bake_split fbm 4096 2      # preset, rows of 4096 px, threads
//! valgrind --tool=callgrind target/release/examples/bake_split fbm 256 1
//! ```
//!
//! Prints, for a `4096 x rows` image: evaluation alone (`Bake::band_bytes`
//! over all rows), encoding alone (`encode::write_png` of the ready bytes:
//! filtering and compression) and the whole bake (`write_png` with
//! evaluation as its fill, what `proctex bake` does) and, for comparison,
//! the `png` crate's serial fast encoder on the same bytes, each as wall seconds
//! and process CPU seconds (user + system, from `/proc/self/stat`, so
//! rayon's idle spinning counts too).

use proctex::encode;
use proctex_graph::bake::Bake;
use proctex_graph::{Graph, Options, Program};
use std::hint::black_box;
use std::time::Instant;

const WIDTH: u32 = 4096;
/// The CLI's band: 2^20 pixels.
const BAND_ROWS: usize = (1 << 20) / WIDTH as usize;

fn timed(name: &str, f: impl FnOnce()) {
    let (t, c) = (Instant::now(), proctex_bench::cpu_seconds());
    f();
    let (wall, busy) = (t.elapsed().as_secs_f64(), proctex_bench::cpu_seconds() - c);
    println!(
        "{name:<8} wall {wall:>7.3} s  cpu {busy:>7.2} s  ({:.2} cores busy)",
        busy / wall
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("fbm", String::as_str);
    let rows: u32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(4096);
    let threads: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let src = proctex_presets::source(name).expect("preset");
    let g = Graph::parse(&format!("{name}.toml"), src, &[]).expect("parses");
    let p = Program::compile(&g, None, Options::default()).expect("compiles");
    let layout = proctex_bench::bake_layout(&p);
    let b = Bake::new(
        &p,
        WIDTH,
        WIDTH,
        proctex::raster::Frame::of_image(g.scale, WIDTH, WIDTH),
    );
    let stride = WIDTH as usize * layout.bytes_per_pixel();
    let mut bytes = vec![0u8; rows as usize * stride];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    println!("{name}: 4096 x {rows}, {threads} thread(s), band {BAND_ROWS} rows");
    pool.install(|| {
        timed("eval", || b.band_bytes(0, layout, &mut bytes));
        // Both encoders read the evaluated bytes.
        let copy = |y0: usize, o: &mut [u8]| {
            o.copy_from_slice(&bytes[y0 * stride..y0 * stride + o.len()]);
        };
        let mut out = Vec::new();
        timed("encode", || {
            encode::write_png(&mut out, WIDTH, rows, layout, BAND_ROWS, &copy, &mut |_| {})
                .expect("encode");
        });
        let size = out.len();
        out.clear();
        // The png crate's own fast encoder over the same bytes (adaptive
        // filters and one fdeflate stream on one thread), what `write_png`
        // did before it compressed in parallel segments.
        let mut reference = Vec::new();
        timed("png-crate", || {
            encode::write_png_serial(
                &mut reference,
                WIDTH,
                rows,
                layout,
                BAND_ROWS,
                &copy,
                &mut |_| {},
            )
            .expect("png crate");
        });
        println!("png crate's file {:.2} MB", reference.len() as f64 / 1e6);
        timed("bake", || {
            encode::write_png(
                &mut out,
                WIDTH,
                rows,
                layout,
                BAND_ROWS,
                &|y0, o| {
                    b.band_bytes(y0, layout, o);
                },
                &mut |_| {},
            )
            .expect("bake");
        });
        assert_eq!(out.len(), size);
        println!(
            "png {:.2} MB ({:.1}% of raw)",
            size as f64 / 1e6,
            100.0 * size as f64 / bytes.len() as f64
        );
        black_box(&out);
    });
}
