//! Same-run comparison of proctex's kernels with the peer crates `noise`
//! (0.9), `fastnoise-lite`, `bracket-noise` and `simdnoise` on the same grids
//! (2048x2048 2D, 256x256x64 3D, frequency 0.01, single thread, output into
//! a reused f32 buffer), printing throughput and ratios at the end.
//!
//! Cellular noise rows (`cellular2d`, `cellular3d`, `cellular_value2d`)
//! compare F1 Euclidean and the cell value with noise-rs's `Worley` and
//! fastnoise-lite's cellular noise.
//!
//! Run: `cargo bench -p proctex-bench --bench peers` (set `PROCTEX_SIMD` to
//! force a level; a filter such as `-- perlin3d` runs one group). Each
//! contender runs 10 samples of about one second, so the whole suite takes a
//! few minutes. `simdnoise` offers simplex only (no Perlin or value
//! noise), and allocates its output; it is listed beside the closest kernel.

use criterion::{criterion_group, criterion_main, Criterion};
use proctex::field::Field;
use proctex::fractal::FractalParams;
use proctex::glam::{DVec2, DVec3, DVec4};
use proctex::noise::improved::{ImprovedParams, ImprovedPerlin2, ImprovedPerlin3, ImprovedPerlin4};
use proctex::noise::perlin::{Perlin2, Perlin3, Perlin4, PerlinParams};
use proctex::noise::value::{ValueNoise2, ValueNoise3, ValueNoise4, ValueParams};
use proctex_bench::{fractal2, FREQ, GRID2, GRID3, OCTAVES};
use std::collections::BTreeMap;
use std::hint::black_box;
use std::sync::Mutex;
use std::time::{Duration, Instant};

#[path = "peers/simplex.rs"]
mod simplex;

/// Best observed nanoseconds per sample, per (kernel, contender).
static RESULTS: Mutex<BTreeMap<(String, String), f64>> = Mutex::new(BTreeMap::new());

fn record(kernel: &str, who: &str, samples: usize, per_iter: Duration) {
    let ns = per_iter.as_secs_f64() * 1e9 / samples as f64;
    let mut r = RESULTS.lock().unwrap();
    let e = r
        .entry((kernel.to_string(), who.to_string()))
        .or_insert(f64::INFINITY);
    *e = e.min(ns);
}

/// Benchmarks `f` (one full grid per call) as `kernel/who`, recording its
/// best per-sample time.
fn run(c: &mut Criterion, kernel: &str, who: &str, samples: usize, mut f: impl FnMut()) {
    c.benchmark_group(kernel)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(1))
        .bench_function(who, |b| {
            b.iter_custom(|iters| {
                let t = Instant::now();
                for _ in 0..iters {
                    f();
                }
                let d = t.elapsed();
                record(kernel, who, samples, d / iters as u32);
                d
            })
        });
}

fn grid2(out: &mut [f32], mut f: impl FnMut(f64, f64) -> f32) {
    for (y, row) in out.chunks_mut(GRID2).enumerate() {
        for (x, o) in row.iter_mut().enumerate() {
            *o = f(x as f64, y as f64);
        }
    }
}

fn grid3(out: &mut [f32], mut f: impl FnMut(f64, f64, f64) -> f32) {
    let [w, h, _] = GRID3;
    for (z, slab) in out.chunks_mut(w * h).enumerate() {
        for (y, row) in slab.chunks_mut(w).enumerate() {
            for (x, o) in row.iter_mut().enumerate() {
                *o = f(x as f64, y as f64, z as f64);
            }
        }
    }
}

/// simdnoise's 3D gradient (simplex) noise at `freq` over the 3D grid.
fn simdnoise_grid3(out: &mut [f32], freq: f32) {
    let [w, h, d] = GRID3;
    let v = simdnoise::NoiseBuilder::gradient_3d(w, h, d)
        .with_freq(freq)
        .generate()
        .0;
    out.copy_from_slice(&v);
}

fn ours_grid3(f: &impl Field<DVec3>, out: &mut [f32]) {
    let [w, h, _] = GRID3;
    for (z, slab) in out.chunks_mut(w * h).enumerate() {
        f.fill_grid(DVec3::new(0.0, 0.0, z as f64), DVec3::X, DVec3::Y, w, slab);
    }
}

fn benches(c: &mut Criterion) {
    use noise::{MultiFractal, NoiseFn};
    let n2 = GRID2 * GRID2;
    let n3 = GRID3.iter().product::<usize>();
    let mut out = vec![0.0f32; n2];
    let f32q = FREQ as f32;

    // ---- Perlin 2D
    let ours = Perlin2::new(PerlinParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    run(c, "perlin2d", "proctex", n2, || {
        ours.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        black_box(&out);
    });
    let nr = noise::Perlin::new(1);
    run(c, "perlin2d", "noise", n2, || {
        grid2(&mut out, |x, y| nr.get([x * FREQ, y * FREQ]) as f32);
        black_box(&out);
    });
    let mut fl = fastnoise_lite::FastNoiseLite::with_seed(1);
    fl.set_noise_type(Some(fastnoise_lite::NoiseType::Perlin));
    fl.set_frequency(Some(f32q));
    run(c, "perlin2d", "fastnoise-lite", n2, || {
        grid2(&mut out, |x, y| fl.get_noise_2d(x as f32, y as f32));
        black_box(&out);
    });
    let mut br = bracket_noise::prelude::FastNoise::seeded(1);
    br.set_noise_type(bracket_noise::prelude::NoiseType::Perlin);
    br.set_frequency(f32q);
    run(c, "perlin2d", "bracket-noise", n2, || {
        grid2(&mut out, |x, y| br.get_noise(x as f32, y as f32));
        black_box(&out);
    });
    run(c, "perlin2d", "simdnoise(simplex)", n2, || {
        let v = simdnoise::NoiseBuilder::gradient_2d(GRID2, GRID2)
            .with_freq(f32q)
            .generate()
            .0;
        out.copy_from_slice(&v);
        black_box(&out);
    });

    // ---- Perlin 3D
    let ours3 = Perlin3::new(PerlinParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    let o3 = &mut out[..n3];
    run(c, "perlin3d", "proctex", n3, || {
        ours_grid3(&ours3, o3);
        black_box(&o3);
    });
    run(c, "perlin3d", "noise", n3, || {
        grid3(o3, |x, y, z| nr.get([x * FREQ, y * FREQ, z * FREQ]) as f32);
        black_box(&o3);
    });
    run(c, "perlin3d", "fastnoise-lite", n3, || {
        grid3(o3, |x, y, z| fl.get_noise_3d(x as f32, y as f32, z as f32));
        black_box(&o3);
    });
    run(c, "perlin3d", "bracket-noise", n3, || {
        grid3(o3, |x, y, z| br.get_noise3d(x as f32, y as f32, z as f32));
        black_box(&o3);
    });
    run(c, "perlin3d", "simdnoise(simplex)", n3, || {
        simdnoise_grid3(o3, f32q);
        black_box(&o3);
    });

    // ---- improved Perlin (quintic fade, 12 edge gradients): the algorithm
    // noise-rs's `Perlin` implements
    let imp2 = ImprovedPerlin2::new(ImprovedParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    run(c, "improved2d", "proctex", n2, || {
        imp2.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        black_box(&out);
    });
    run(c, "improved2d", "noise", n2, || {
        grid2(&mut out, |x, y| nr.get([x * FREQ, y * FREQ]) as f32);
        black_box(&out);
    });
    let imp3 = ImprovedPerlin3::new(ImprovedParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    let o3 = &mut out[..n3];
    run(c, "improved3d", "proctex", n3, || {
        ours_grid3(&imp3, o3);
        black_box(&o3);
    });
    run(c, "improved3d", "noise", n3, || {
        grid3(o3, |x, y, z| nr.get([x * FREQ, y * FREQ, z * FREQ]) as f32);
        black_box(&o3);
    });

    // ---- value 2D (quintic interpolation, as the peers use)
    let val = ValueNoise2::new(ValueParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    run(c, "value2d", "proctex", n2, || {
        val.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        black_box(&out);
    });
    let nv = noise::Value::new(1);
    run(c, "value2d", "noise", n2, || {
        grid2(&mut out, |x, y| nv.get([x * FREQ, y * FREQ]) as f32);
        black_box(&out);
    });
    let mut flv = fastnoise_lite::FastNoiseLite::with_seed(1);
    flv.set_noise_type(Some(fastnoise_lite::NoiseType::Value));
    flv.set_frequency(Some(f32q));
    run(c, "value2d", "fastnoise-lite", n2, || {
        grid2(&mut out, |x, y| flv.get_noise_2d(x as f32, y as f32));
        black_box(&out);
    });
    let mut brv = bracket_noise::prelude::FastNoise::seeded(1);
    brv.set_noise_type(bracket_noise::prelude::NoiseType::Value);
    brv.set_frequency(f32q);
    run(c, "value2d", "bracket-noise", n2, || {
        grid2(&mut out, |x, y| brv.get_noise(x as f32, y as f32));
        black_box(&out);
    });

    // ---- value 3D
    let val3 = ValueNoise3::new(ValueParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    let o3 = &mut out[..n3];
    run(c, "value3d", "proctex", n3, || {
        ours_grid3(&val3, o3);
        black_box(&o3);
    });
    run(c, "value3d", "noise", n3, || {
        grid3(o3, |x, y, z| nv.get([x * FREQ, y * FREQ, z * FREQ]) as f32);
        black_box(&o3);
    });
    run(c, "value3d", "fastnoise-lite", n3, || {
        grid3(o3, |x, y, z| flv.get_noise_3d(x as f32, y as f32, z as f32));
        black_box(&o3);
    });

    // ---- fBm, 5 octaves of Perlin 2D
    let fbm = fractal2(FractalParams::fbm);
    run(c, "fbm5_perlin2d", "proctex", n2, || {
        fbm.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        black_box(&out);
    });
    let nf = noise::Fbm::<noise::Perlin>::new(1)
        .set_octaves(OCTAVES as usize)
        .set_frequency(1.0);
    run(c, "fbm5_perlin2d", "noise", n2, || {
        grid2(&mut out, |x, y| nf.get([x * FREQ, y * FREQ]) as f32);
        black_box(&out);
    });
    let mut flf = fastnoise_lite::FastNoiseLite::with_seed(1);
    flf.set_noise_type(Some(fastnoise_lite::NoiseType::Perlin));
    flf.set_fractal_type(Some(fastnoise_lite::FractalType::FBm));
    flf.set_fractal_octaves(Some(OCTAVES as i32));
    flf.set_frequency(Some(f32q));
    run(c, "fbm5_perlin2d", "fastnoise-lite", n2, || {
        grid2(&mut out, |x, y| flf.get_noise_2d(x as f32, y as f32));
        black_box(&out);
    });
    let mut brf = bracket_noise::prelude::FastNoise::seeded(1);
    brf.set_noise_type(bracket_noise::prelude::NoiseType::PerlinFractal);
    brf.set_fractal_type(bracket_noise::prelude::FractalType::FBM);
    brf.set_fractal_octaves(OCTAVES as i32);
    brf.set_frequency(f32q);
    run(c, "fbm5_perlin2d", "bracket-noise", n2, || {
        grid2(&mut out, |x, y| brf.get_noise(x as f32, y as f32));
        black_box(&out);
    });
    run(c, "fbm5_perlin2d", "simdnoise(simplex)", n2, || {
        let v = simdnoise::NoiseBuilder::fbm_2d(GRID2, GRID2)
            .with_freq(f32q)
            .with_octaves(OCTAVES as u8)
            .generate()
            .0;
        out.copy_from_slice(&v);
        black_box(&out);
    });

    // ---- ridged multifractal, 5 octaves of Perlin 2D (the formulas differ
    // between crates: Musgrave's with weights in all three)
    let ridged = fractal2(FractalParams::ridged);
    run(c, "ridged5_perlin2d", "proctex", n2, || {
        ridged.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        black_box(&out);
    });
    let nrm = noise::RidgedMulti::<noise::Perlin>::new(1)
        .set_octaves(OCTAVES as usize)
        .set_frequency(1.0);
    run(c, "ridged5_perlin2d", "noise", n2, || {
        grid2(&mut out, |x, y| nrm.get([x * FREQ, y * FREQ]) as f32);
        black_box(&out);
    });
    let mut flr = fastnoise_lite::FastNoiseLite::with_seed(1);
    flr.set_noise_type(Some(fastnoise_lite::NoiseType::Perlin));
    flr.set_fractal_type(Some(fastnoise_lite::FractalType::Ridged));
    flr.set_fractal_octaves(Some(OCTAVES as i32));
    flr.set_frequency(Some(f32q));
    run(c, "ridged5_perlin2d", "fastnoise-lite", n2, || {
        grid2(&mut out, |x, y| flr.get_noise_2d(x as f32, y as f32));
        black_box(&out);
    });

    // ---- 4D (animation's `w = time`): GRID4 points, rows along x; noise-rs
    // is the only peer crate with 4D Perlin (fastnoise-lite and
    // bracket-noise stop at 3D)
    let n4 = GRID4.iter().product::<usize>();
    let o4 = &mut out[..n4];
    let p4 = Perlin4::new(PerlinParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    run(c, "perlin4d", "proctex", n4, || {
        ours_grid4(GRID4, &p4, o4);
        black_box(&o4);
    });
    run(c, "perlin4d", "noise", n4, || {
        grid4(GRID4, o4, |x, y, z, w| {
            nr.get([x * FREQ, y * FREQ, z * FREQ, w * FREQ]) as f32
        });
        black_box(&o4);
    });
    let i4 = ImprovedPerlin4::new(ImprovedParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    run(c, "improved4d", "proctex", n4, || {
        ours_grid4(GRID4, &i4, o4);
        black_box(&o4);
    });
    run(c, "improved4d", "noise", n4, || {
        grid4(GRID4, o4, |x, y, z, w| {
            nr.get([x * FREQ, y * FREQ, z * FREQ, w * FREQ]) as f32
        });
        black_box(&o4);
    });
    let v4 = ValueNoise4::new(ValueParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    run(c, "value4d", "proctex", n4, || {
        ours_grid4(GRID4, &v4, o4);
        black_box(&o4);
    });
    run(c, "value4d", "noise", n4, || {
        grid4(GRID4, o4, |x, y, z, w| {
            nv.get([x * FREQ, y * FREQ, z * FREQ, w * FREQ]) as f32
        });
        black_box(&o4);
    });
}

/// The 4D grid: `x, y, z, w` sizes (1M samples, rows of 256 along x).
const GRID4: [usize; 4] = [256, 64, 8, 8];

/// Samples `f` over a 4D `grid` (`x, y, z, w` sizes) into `out`, rows
/// along x.
fn grid4(grid: [usize; 4], out: &mut [f32], mut f: impl FnMut(f64, f64, f64, f64) -> f32) {
    let [w, h, d, _] = grid;
    for (i, row) in out.chunks_mut(w).enumerate() {
        let (y, z, t) = (i % h, i / h % d, i / (h * d));
        for (x, o) in row.iter_mut().enumerate() {
            *o = f(x as f64, y as f64, z as f64, t as f64);
        }
    }
}

/// proctex's `fill_grid` over the same 4D `grid`, one `x, y` slice at a
/// time.
fn ours_grid4(grid: [usize; 4], f: &impl Field<DVec4>, out: &mut [f32]) {
    let [w, h, d, _] = grid;
    for (k, slab) in out.chunks_mut(w * h).enumerate() {
        let origin = DVec4::new(0.0, 0.0, (k % d) as f64, (k / d) as f64);
        f.fill_grid(origin, DVec4::X, DVec4::Y, w, slab);
    }
}

/// Cellular noise rows: F1 Euclidean 2D and 3D, the cell value 2D (jitter 1
/// in proctex, each peer's default jitter; the search work is the same
/// 3^D block).
fn cellular(c: &mut Criterion) {
    use noise::core::worley::ReturnType;
    use noise::NoiseFn;
    use proctex::noise::cellular::{Cellular2, Cellular3, CellularParams, CellularReturn};
    let n2 = GRID2 * GRID2;
    let n3 = GRID3.iter().product::<usize>();
    let mut out = vec![0.0f32; n2];
    let f32q = FREQ as f32;
    for (kernel, ret, fl_ret, nr_ret) in [
        (
            "cellular2d",
            CellularReturn::F1,
            fastnoise_lite::CellularReturnType::Distance,
            ReturnType::Distance,
        ),
        (
            "cellular_value2d",
            CellularReturn::Value,
            fastnoise_lite::CellularReturnType::CellValue,
            ReturnType::Value,
        ),
    ] {
        let ours = Cellular2::new(CellularParams {
            frequency: FREQ,
            output: ret,
            ..Default::default()
        })
        .unwrap();
        run(c, kernel, "proctex", n2, || {
            ours.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
            black_box(&out);
        });
        let nr = noise::Worley::new(1)
            .set_frequency(FREQ)
            .set_return_type(nr_ret);
        run(c, kernel, "noise", n2, || {
            grid2(&mut out, |x, y| nr.get([x, y]) as f32);
            black_box(&out);
        });
        let mut fl = fastnoise_lite::FastNoiseLite::with_seed(1);
        fl.set_noise_type(Some(fastnoise_lite::NoiseType::Cellular));
        fl.set_cellular_distance_function(Some(
            fastnoise_lite::CellularDistanceFunction::Euclidean,
        ));
        fl.set_cellular_return_type(Some(fl_ret));
        fl.set_frequency(Some(f32q));
        run(c, kernel, "fastnoise-lite", n2, || {
            grid2(&mut out, |x, y| fl.get_noise_2d(x as f32, y as f32));
            black_box(&out);
        });
    }
    let mut out = vec![0.0f32; n3];
    let ours = Cellular3::new(CellularParams {
        frequency: FREQ,
        ..Default::default()
    })
    .unwrap();
    run(c, "cellular3d", "proctex", n3, || {
        ours_grid3(&ours, &mut out);
        black_box(&out);
    });
    let nr = noise::Worley::new(1)
        .set_frequency(FREQ)
        .set_return_type(ReturnType::Distance);
    run(c, "cellular3d", "noise", n3, || {
        grid3(&mut out, |x, y, z| nr.get([x, y, z]) as f32);
        black_box(&out);
    });
    let mut fl = fastnoise_lite::FastNoiseLite::with_seed(1);
    fl.set_noise_type(Some(fastnoise_lite::NoiseType::Cellular));
    fl.set_cellular_distance_function(Some(fastnoise_lite::CellularDistanceFunction::Euclidean));
    fl.set_cellular_return_type(Some(fastnoise_lite::CellularReturnType::Distance));
    fl.set_frequency(Some(f32q));
    run(c, "cellular3d", "fastnoise-lite", n3, || {
        grid3(&mut out, |x, y, z| {
            fl.get_noise_3d(x as f32, y as f32, z as f32)
        });
        black_box(&out);
    });
}

/// Arbitrary points (issue 15): 2^20 random points in `[0, 1000)^3` (their
/// `(x, y)` for 2D) at frequency 0.01, one thread. `proctex` is the batch
/// entry (`sample_points`, the SIMD point kernels); `proctex-sample64` and
/// `proctex-sample-f32` call `sample64` / `sample` once per point (as a
/// renderer or a game does); the peers are called once per point.
/// FastNoise2 (`GenPositionArray2D/3D`) is not in this bench (C++, no Rust
/// binding here).
fn points(c: &mut Criterion) {
    use noise::{MultiFractal, NoiseFn};
    use proctex::fractal::{Fractal, Offsets};
    use proctex_bench::{random_points3, POINTS};
    let n = POINTS;
    let p3 = random_points3(n);
    let p2: Vec<DVec2> = p3.iter().map(|p| p.truncate()).collect();
    let mut out = vec![0.0f32; n];
    let f32q = FREQ as f32;

    macro_rules! ours {
        ($group:expr, $f:expr, $pts:expr, $f32:ident) => {{
            let f = &$f;
            let pts = $pts.as_slice();
            run(c, $group, "proctex", n, || {
                f.sample_points(pts, &mut out);
                black_box(&out);
            });
            run(c, $group, "proctex-sample64", n, || {
                for (o, p) in out.iter_mut().zip(pts.iter()) {
                    *o = f.sample64(*p);
                }
                black_box(&out);
            });
            run(c, $group, "proctex-sample-f32", n, || {
                for (o, p) in out.iter_mut().zip(pts.iter()) {
                    *o = f.sample(p.$f32());
                }
                black_box(&out);
            });
        }};
    }

    let nr = noise::Perlin::new(1);
    let mut fl = fastnoise_lite::FastNoiseLite::with_seed(1);
    fl.set_noise_type(Some(fastnoise_lite::NoiseType::Perlin));
    fl.set_frequency(Some(f32q));
    let mut flf = fastnoise_lite::FastNoiseLite::with_seed(1);
    flf.set_noise_type(Some(fastnoise_lite::NoiseType::Perlin));
    flf.set_fractal_type(Some(fastnoise_lite::FractalType::FBm));
    flf.set_fractal_octaves(Some(OCTAVES as i32));
    flf.set_frequency(Some(f32q));
    let nf = noise::Fbm::<noise::Perlin>::new(1)
        .set_octaves(OCTAVES as usize)
        .set_frequency(1.0);
    let peers3 = |c: &mut Criterion, group: &str, out: &mut [f32], fbm: bool| {
        run(c, group, "noise", n, || {
            for (o, p) in out.iter_mut().zip(&p3) {
                let q = [p.x * FREQ, p.y * FREQ, p.z * FREQ];
                *o = if fbm { nf.get(q) } else { nr.get(q) } as f32;
            }
            black_box(&out);
        });
        let fl = if fbm { &flf } else { &fl };
        run(c, group, "fastnoise-lite", n, || {
            for (o, p) in out.iter_mut().zip(&p3) {
                *o = fl.get_noise_3d(p.x as f32, p.y as f32, p.z as f32);
            }
            black_box(&out);
        });
    };
    let peers2 = |c: &mut Criterion, group: &str, out: &mut [f32], fbm: bool| {
        run(c, group, "noise", n, || {
            for (o, p) in out.iter_mut().zip(&p2) {
                let q = [p.x * FREQ, p.y * FREQ];
                *o = if fbm { nf.get(q) } else { nr.get(q) } as f32;
            }
            black_box(&out);
        });
        let fl = if fbm { &flf } else { &fl };
        run(c, group, "fastnoise-lite", n, || {
            for (o, p) in out.iter_mut().zip(&p2) {
                *o = fl.get_noise_2d(p.x as f32, p.y as f32);
            }
            black_box(&out);
        });
    };

    fn fbm<N: proctex::field::Reseed>(base: N) -> Fractal<N> {
        let params = FractalParams::fbm(OCTAVES)
            .with_frequency(FREQ)
            .with_offsets(Offsets::Random);
        Fractal::new(base, proctex::Seed(1), params).expect("valid constant parameters")
    }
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

    ours!(
        "points_perlin3d",
        Perlin3::new(perlin()).unwrap(),
        p3,
        as_vec3
    );
    peers3(c, "points_perlin3d", &mut out, false);
    ours!(
        "points_improved3d",
        ImprovedPerlin3::new(improved()).unwrap(),
        p3,
        as_vec3
    );
    peers3(c, "points_improved3d", &mut out, false);
    let f3 = fbm(Perlin3::new(PerlinParams::default()).unwrap());
    ours!("points_fbm5_perlin3d", f3, p3, as_vec3);
    peers3(c, "points_fbm5_perlin3d", &mut out, true);
    let f3i = fbm(ImprovedPerlin3::new(ImprovedParams::default()).unwrap());
    ours!("points_fbm5_improved3d", f3i, p3, as_vec3);

    ours!(
        "points_perlin2d",
        Perlin2::new(perlin()).unwrap(),
        p2,
        as_vec2
    );
    peers2(c, "points_perlin2d", &mut out, false);
    ours!(
        "points_improved2d",
        ImprovedPerlin2::new(improved()).unwrap(),
        p2,
        as_vec2
    );
    peers2(c, "points_improved2d", &mut out, false);
    let f2 = fbm(Perlin2::new(PerlinParams::default()).unwrap());
    ours!("points_fbm5_perlin2d", f2, p2, as_vec2);
    peers2(c, "points_fbm5_perlin2d", &mut out, true);
}

/// The targets: minimum proctex speedup over noise-rs per kernel.
const TARGETS: [(&str, f64); 4] = [
    ("perlin2d", 10.0),
    ("perlin3d", 16.0),
    ("value2d", 10.0),
    ("fbm5_perlin2d", 12.0),
];

fn summary(_: &mut Criterion) {
    let r = RESULTS.lock().unwrap();
    println!(
        "\nproctex SIMD level: {:?} (detected {:?})",
        proctex::simd::active(),
        proctex::simd::detected()
    );
    println!(
        "{:<16} {:<20} {:>10} {:>12} {:>14}",
        "kernel", "contender", "ns/sample", "Msamples/s", "proctex speedup"
    );
    let kernels: Vec<String> = {
        let mut k: Vec<String> = r.keys().map(|(k, _)| k.clone()).collect();
        k.dedup();
        k
    };
    for k in kernels {
        let ours = r.get(&(k.clone(), "proctex".to_string())).copied();
        for ((kk, who), ns) in r.iter() {
            if *kk != k {
                continue;
            }
            let ratio = ours.map_or(String::from("-"), |o| format!("{:.1}x", ns / o));
            println!(
                "{:<16} {:<20} {:>10.2} {:>12.1} {:>14}",
                k,
                who,
                ns,
                1e3 / ns,
                ratio
            );
        }
    }
}

fn targets(_: &mut Criterion) {
    let r = RESULTS.lock().unwrap();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "\nTargets (proctex speedup over noise-rs, this run; load average {})",
        load.trim()
    );
    for (k, t) in TARGETS {
        let get = |who: &str| r.get(&(k.to_string(), who.to_string())).copied();
        if let (Some(ours), Some(theirs)) = (get("proctex"), get("noise")) {
            let x = theirs / ours;
            let met = if x >= t { "met" } else { "NOT met" };
            println!("{k:<16} {x:>6.1}x  (target >= {t:.0}x: {met})");
        }
    }
}

criterion_group!(
    peers,
    benches,
    simplex::benches,
    cellular,
    points,
    summary,
    targets
);
criterion_main!(peers);
