//! Runs one kernel over a few rows of the benchmark grid, for instruction
//! counting under callgrind (`docs/bench.md`):
//!
//! ```text
//! cargo build --release -p proctex-bench --example kcount
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/kcount perlin2d 64
//! ```
//!
//! prints nothing but runs `rows` rows twice (the first warms the node-table
//! cache); compare the total instruction counts of two row counts to get the
//! per-sample cost without start-up. Valgrind does not run AVX-512, so under
//! callgrind the AVX2 path runs (16-lane counts are about half).
//!
//! `cellular2d`, `cellular-value2d`, `cellular3d` are F1 Euclidean and the
//! cell value at jitter 1; `cellular-points2d` samples the 2D grid's points
//! through `sample_points`.
//!
//! `fbm-grad` fills `rows` gradient rows (`fill_row_grad`, value and
//! analytic gradient: the normal-map case) of the fBm-5 of `fbm2d`.
//!
//! `points-NAME` / `one-NAME` (NAME: `perlin3d`, `improved3d`, `fbm3d`,
//! `perlin2d`, `improved2d`, `fbm2d`) sample `rows x 2048` of the `peers`
//! bench's random points through `sample_points` / one `sample64` per point;
//! `points-none` only generates them (subtract its count: the points are
//! generated per row too).
//!
//! `table-bilinear`, `table-bicubic` (per point) and `table-*-batch`
//! (`interpolate_many`) sample a 256 x 256 RGBA f32 table (clamp) at the
//! same 2048 random points `rows` times (the benchmark's case).

use proctex::field::{Field, Line, ValueGrad2};
use proctex::fractal::FractalParams;
use proctex::glam::{DVec2, DVec3};
use proctex::noise::gabor::{GaborNoise2, GaborParams};
use proctex::noise::improved::{ImprovedParams, ImprovedPerlin2, ImprovedPerlin3};
use proctex::noise::perlin::{Perlin2, Perlin3, PerlinParams};
use proctex::noise::sparse::{SparseNoise2, SparseNoise3, SparseParams};
use proctex::noise::value::{ValueNoise2, ValueNoise3, ValueParams};
use proctex::noise::white::{WhiteNoise2, WhiteParams};
use proctex_bench::{fractal2, FREQ, GRID2, GRID3};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kernel = args.get(1).map_or("perlin2d", String::as_str);
    let rows: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(64);
    let mut out = vec![0.0f32; GRID2 * rows.max(1)];
    let w3 = GRID3[0];
    match kernel {
        "perlin2d" => {
            let f = Perlin2::new(PerlinParams {
                frequency: FREQ,
                ..Default::default()
            })
            .unwrap();
            f.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        }
        "value2d" => {
            let f = ValueNoise2::new(ValueParams {
                frequency: FREQ,
                ..Default::default()
            })
            .unwrap();
            f.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        }
        "fbm2d" | "ridged2d" | "turbulence2d" => {
            let f = fractal2(match kernel {
                "fbm2d" => FractalParams::fbm,
                "ridged2d" => FractalParams::ridged,
                _ => FractalParams::turbulence,
            });
            f.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        }
        "fbm-grad" => {
            let f = fractal2(FractalParams::fbm);
            let mut g = vec![ValueGrad2::default(); GRID2];
            for y in 0..rows {
                f.sample_line_grad(&Line::along_x(DVec2::new(0.0, y as f64), 1.0), &mut g);
                black_box(&g);
            }
        }
        "improved2d" => {
            let f = ImprovedPerlin2::new(ImprovedParams {
                frequency: FREQ,
                ..Default::default()
            })
            .unwrap();
            f.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        }
        "white2d" => {
            // One cell per sample (pixels), the hash-per-sample case.
            let f = WhiteNoise2::new(WhiteParams {
                frequency: 1.0,
                ..Default::default()
            })
            .unwrap();
            f.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        }
        "perlin2d_d" => {
            let f = Perlin2::new(PerlinParams {
                frequency: FREQ,
                value_amplitude: 0.5,
                ..Default::default()
            })
            .unwrap();
            f.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        }
        "improved3d" | "value3d" => {
            let o = &mut out[..w3 * rows];
            let (a, b) = (DVec3::new(0.0, 0.0, 3.0), (DVec3::X, DVec3::Y));
            if kernel == "value3d" {
                let f = ValueNoise3::new(ValueParams {
                    frequency: FREQ,
                    ..Default::default()
                })
                .unwrap();
                f.fill_grid(a, b.0, b.1, w3, o);
            } else {
                let f = ImprovedPerlin3::new(ImprovedParams {
                    frequency: FREQ,
                    ..Default::default()
                })
                .unwrap();
                f.fill_grid(a, b.0, b.1, w3, o);
            }
        }
        "cellular2d" | "cellular-value2d" | "cellular-points2d" => {
            use proctex::noise::cellular::{Cellular2, CellularParams, CellularReturn};
            let f = Cellular2::new(CellularParams {
                frequency: FREQ,
                output: if kernel == "cellular-value2d" {
                    CellularReturn::Value
                } else {
                    CellularReturn::F1
                },
                ..Default::default()
            })
            .unwrap();
            if kernel == "cellular-points2d" {
                // The grid's points through the point batch.
                let pts: Vec<DVec2> = (0..GRID2 * rows)
                    .map(|i| DVec2::new((i % GRID2) as f64, (i / GRID2) as f64))
                    .collect();
                f.sample_points(&pts, &mut out);
            } else {
                f.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
            }
        }
        "cellular3d" => {
            use proctex::noise::cellular::{Cellular3, CellularParams};
            let f = Cellular3::new(CellularParams {
                frequency: FREQ,
                ..Default::default()
            })
            .unwrap();
            let o = &mut out[..w3 * rows];
            f.fill_grid(DVec3::new(0.0, 0.0, 3.0), DVec3::X, DVec3::Y, w3, o);
        }
        "perlin3d" => {
            let f = Perlin3::new(PerlinParams {
                frequency: FREQ,
                ..Default::default()
            })
            .unwrap();
            // `rows` rows of 256 samples in one z slice (8 per 2048 block).
            let o = &mut out[..w3 * rows];
            f.fill_grid(DVec3::new(0.0, 0.0, 3.0), DVec3::X, DVec3::Y, w3, o);
        }
        // Sparse convolution (density 10, radius 1) and isotropic Gabor at
        // 1/256 field unit per sample (the presets' scale at 2048^2):
        // `_point` samples one point at a time (no impulse cache).
        "sparse2d" | "sparse2d_point" | "gabor2d" | "gabor2d_point" => {
            let f: Box<dyn Field<DVec2>> = if kernel.starts_with("sparse") {
                Box::new(SparseNoise2::new(SparseParams::default()).unwrap())
            } else {
                Box::new(GaborNoise2::new(GaborParams::default()).unwrap())
            };
            let step = 1.0 / 256.0;
            for (y, row) in out.chunks_mut(GRID2).take(rows).enumerate() {
                let o = DVec2::new(0.0, y as f64 * step);
                if kernel.ends_with("_point") {
                    for (i, v) in row.iter_mut().enumerate() {
                        *v = f.sample64(DVec2::new(o.x + i as f64 * step, o.y));
                    }
                } else {
                    f.sample_line(&Line::along_x(o, step), row);
                }
            }
        }
        "sparse3d" | "sparse3d_point" => {
            let f = SparseNoise3::new(SparseParams::default()).unwrap();
            let step = DVec3::new(1.0 / 256.0, 0.0, 0.0);
            for (y, row) in out.chunks_mut(w3).take(rows).enumerate() {
                let o = DVec3::new(0.0, y as f64 / 256.0, 0.5);
                if kernel.ends_with("_point") {
                    for (i, v) in row.iter_mut().enumerate() {
                        *v = f.sample64(o + step * i as f64);
                    }
                } else {
                    f.fill_row(o, step, row);
                }
            }
        }
        "table-bilinear" | "table-bicubic" | "table-bilinear-batch" | "table-bicubic-batch" => {
            table(kernel, rows);
        }
        // Simplex-lattice noises: `simplex2d`, `opensimplex2_3d`,
        // `opensimplex2s_4d`, ... (2D: 2048-sample rows; 3D and 4D: rows
        // of 256 samples in one slice).
        k if k.starts_with("simplex") || k.starts_with("opensimplex2") => {
            use proctex::glam::DVec4;
            use proctex::noise::{OpenSimplex2, OpenSimplex2S, Simplex, SimplexParams};
            fn p<const D: usize>() -> SimplexParams<D> {
                SimplexParams {
                    frequency: FREQ,
                    ..Default::default()
                }
            }
            let (name, dim) = k.split_at(k.len() - 2);
            let name = name.trim_end_matches('_');
            let o3 = &mut out[..w3 * rows];
            match (name, dim) {
                ("simplex", "2d") => Simplex::<2>::new(p()).unwrap().fill_grid(
                    DVec2::ZERO,
                    DVec2::X,
                    DVec2::Y,
                    GRID2,
                    &mut out,
                ),
                ("opensimplex2", "2d") => OpenSimplex2::<2>::new(p()).unwrap().fill_grid(
                    DVec2::ZERO,
                    DVec2::X,
                    DVec2::Y,
                    GRID2,
                    &mut out,
                ),
                ("opensimplex2s", "2d") => OpenSimplex2S::<2>::new(p()).unwrap().fill_grid(
                    DVec2::ZERO,
                    DVec2::X,
                    DVec2::Y,
                    GRID2,
                    &mut out,
                ),
                ("simplex", "3d") => Simplex::<3>::new(p()).unwrap().fill_grid(
                    DVec3::new(0.0, 0.0, 3.0),
                    DVec3::X,
                    DVec3::Y,
                    w3,
                    o3,
                ),
                ("opensimplex2", "3d") => OpenSimplex2::<3>::new(p()).unwrap().fill_grid(
                    DVec3::new(0.0, 0.0, 3.0),
                    DVec3::X,
                    DVec3::Y,
                    w3,
                    o3,
                ),
                ("opensimplex2s", "3d") => OpenSimplex2S::<3>::new(p()).unwrap().fill_grid(
                    DVec3::new(0.0, 0.0, 3.0),
                    DVec3::X,
                    DVec3::Y,
                    w3,
                    o3,
                ),
                ("simplex", "4d") => Simplex::<4>::new(p()).unwrap().fill_grid(
                    DVec4::new(0.0, 0.0, 3.0, 5.0),
                    DVec4::X,
                    DVec4::Y,
                    w3,
                    o3,
                ),
                ("opensimplex2", "4d") => OpenSimplex2::<4>::new(p()).unwrap().fill_grid(
                    DVec4::new(0.0, 0.0, 3.0, 5.0),
                    DVec4::X,
                    DVec4::Y,
                    w3,
                    o3,
                ),
                ("opensimplex2s", "4d") => OpenSimplex2S::<4>::new(p()).unwrap().fill_grid(
                    DVec4::new(0.0, 0.0, 3.0, 5.0),
                    DVec4::X,
                    DVec4::Y,
                    w3,
                    o3,
                ),
                _ => panic!("unknown kernel {k}"),
            }
        }
        k if k.starts_with("points-") || k.starts_with("one-") => points(k, rows),
        other => panic!("unknown kernel {other}"),
    }
    black_box(&out);
}

/// `points-NAME` samples the `peers` bench's random points (2048 per row)
/// through the batch entry `sample_points`, `one-NAME` one `sample64` call
/// per point; NAME is `perlin3d`, `improved3d`, `fbm3d` (fBm-5 of Perlin
/// 3D), `perlin2d`, `improved2d` or `fbm2d`. Each row evaluates new points.
fn points(kernel: &str, rows: usize) {
    use proctex::fractal::{Fractal, Offsets};
    let (mode, name) = kernel.split_once('-').expect("a dash");
    let p3 = proctex_bench::random_points3(GRID2 * rows.max(1));
    let p2: Vec<DVec2> = p3.iter().map(|p| p.truncate()).collect();
    let mut out = vec![0.0f32; p3.len()];
    fn run<P: proctex::Point, F: Field<P>>(f: &F, one: bool, p: &[P], out: &mut [f32]) {
        for (p, o) in p.chunks(GRID2).zip(out.chunks_mut(GRID2)) {
            if one {
                for (o, p) in o.iter_mut().zip(p) {
                    *o = f.sample64(*p);
                }
            } else {
                f.sample_points(p, o);
            }
            black_box(&o);
        }
    }
    let one = mode == "one";
    fn perlin<const D: usize>() -> PerlinParams<D> {
        PerlinParams {
            frequency: FREQ,
            ..Default::default()
        }
    }
    fn improved<const D: usize>() -> ImprovedParams<D> {
        ImprovedParams {
            frequency: FREQ,
            ..Default::default()
        }
    }
    let fbm = FractalParams::fbm(5)
        .with_frequency(FREQ)
        .with_offsets(Offsets::Random);
    match name {
        "perlin3d" => run(&Perlin3::new(perlin()).unwrap(), one, &p3, &mut out),
        "improved3d" => run(
            &ImprovedPerlin3::new(improved()).unwrap(),
            one,
            &p3,
            &mut out,
        ),
        "fbm3d" => {
            let base = Perlin3::new(PerlinParams::default()).unwrap();
            let f = Fractal::new(base, proctex::Seed(1), fbm).unwrap();
            run(&f, one, &p3, &mut out);
        }
        "perlin2d" => run(&Perlin2::new(perlin()).unwrap(), one, &p2, &mut out),
        "improved2d" => run(
            &ImprovedPerlin2::new(improved()).unwrap(),
            one,
            &p2,
            &mut out,
        ),
        "fbm2d" => {
            let base = Perlin2::new(PerlinParams::default()).unwrap();
            let f = Fractal::new(base, proctex::Seed(1), fbm).unwrap();
            run(&f, one, &p2, &mut out);
        }
        "none" => {}
        other => panic!("unknown point kernel {other}"),
    }
}

/// Samples a 256 x 256 RGBA table at 2048 fixed random points, `rows` times.
fn table(kernel: &str, rows: usize) {
    use proctex::glam::Vec4;
    use proctex::table::{Filter, TableTexture, Texture, Wrap, WrapMode};
    let mut s = 7u32;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        (s >> 8) as f32 / (1 << 24) as f32
    };
    let t = Texture::from_fn(256, 256, 4, |_, _| Vec4::new(r(), r(), r(), r())).unwrap();
    let filter = if kernel.starts_with("table-bilinear") {
        Filter::Bilinear
    } else {
        Filter::Bicubic
    };
    let tt = TableTexture::new(t, filter, WrapMode::uniform(Wrap::Clamp));
    let pts: Vec<DVec2> = (0..GRID2)
        .map(|_| DVec2::new(0.5 + r() as f64 * 255.0, 0.5 + r() as f64 * 255.0))
        .collect();
    let mut out = vec![Vec4::ZERO; GRID2];
    for _ in 0..rows {
        if kernel.ends_with("-batch") {
            tt.interpolate_many(&pts, &mut out);
        } else {
            for (o, p) in out.iter_mut().zip(&pts) {
                *o = tt.interpolate(p.x, p.y);
            }
        }
        black_box(&out);
    }
}
