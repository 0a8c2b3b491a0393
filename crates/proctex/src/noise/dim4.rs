//! Tests of the 4D lattice noises (value, lecture Perlin, improved Perlin,
//! white) and fractal sums over them: the same properties the 2D/3D tests
//! check, written once here for the fourth axis (time, or the second
//! coordinate of a seamless loop's circle).

use super::perlin::gradient_tests::maximise;
use super::testutil::{check_continuous_run, check_derivative, check_range, pearson};
use super::*;
use crate::field::{Field, Line, Reseed, ValueGrad};
use crate::fractal::{Fractal, FractalParams};
use crate::interp::Interp;
use crate::kernel::gradient::{
    improved_gradient, improved_gradient4, lecture_term_bound, lecture_weight,
};
use crate::lattice::Period;
use crate::seed::Seed;
use crate::simd::lattice::tests::check_line;
use glam::{DVec4, Vec4};
use proptest::prelude::*;

fn perlin(seed: u64, amp: f32, freq: f64, period: Period<4>) -> Perlin4 {
    Perlin4::new(PerlinParams {
        seed: Seed(seed),
        frequency: freq,
        period,
        value_amplitude: amp,
    })
    .unwrap()
}

fn improved(seed: u64, freq: f64, period: Period<4>) -> ImprovedPerlin4 {
    ImprovedPerlin4::new(ImprovedParams {
        seed: Seed(seed),
        frequency: freq,
        period,
    })
    .unwrap()
}

fn value(seed: u64, freq: f64, period: Period<4>, interp: Interp) -> ValueNoise4 {
    ValueNoise4::new(ValueParams {
        seed: Seed(seed),
        frequency: freq,
        period,
        interp,
    })
    .unwrap()
}

/// `n x n` samples on an oblique 2D plane through 4D (every axis varies).
fn grid4(f: &(impl Field<DVec4> + ?Sized), n: usize, step: f64) -> Vec<f32> {
    let mut out = vec![0.0; n * n];
    f.fill_grid(
        DVec4::new(0.123, 0.456, 0.789, 0.321),
        DVec4::new(step, 0.0, 0.37 * step, 0.23 * step),
        DVec4::new(0.0, step, 0.61 * step, -0.41 * step),
        n,
        &mut out,
    );
    out
}

#[test]
fn the_4d_gradient_set_is_perlins_32_vectors_uniformly() {
    let mut counts = std::collections::HashMap::new();
    for h in 0..64_000u32 {
        let g = improved_gradient4(crate::hash::lowbias32(h));
        assert_eq!(g.iter().filter(|&&x| x == 0.0).count(), 1, "{g:?}");
        assert_eq!(g.iter().filter(|x| x.abs() == 1.0).count(), 3, "{g:?}");
        assert_eq!(improved_gradient::<4>(crate::hash::lowbias32(h)), g);
        *counts.entry(g.map(f32::to_bits)).or_insert(0) += 1;
    }
    assert_eq!(counts.len(), 32);
    assert!(
        counts.values().all(|&n| (1800..2200).contains(&n)),
        "{counts:?}"
    );
    // Index layout: zero axis from bits 3-4, signs from bits 0-2.
    assert_eq!(improved_gradient4(0), [0.0, 1.0, 1.0, 1.0]);
    assert_eq!(improved_gradient4(31 << 27), [-1.0, -1.0, -1.0, 0.0]);
    assert_eq!(improved_gradient4(0b01010 << 27), [1.0, 0.0, -1.0, 1.0]);
}

/// The documented 4D normalisations are the maxima of the bound functions
/// (`sum_n W_n(q) max_g g . (q - n)` for improved Perlin, `sum_n W_n(q) |q -
/// n|` for the lecture's), and the f32 constant does not cut below it.
#[test]
fn normalisations_are_the_4d_maxima() {
    let quintic = |x: f64, c: usize| {
        let s = x * x * x * (x * (x * 6.0 - 15.0) + 10.0);
        if c == 0 {
            1.0 - s
        } else {
            s
        }
    };
    let improved_bound = |q: [f64; 4]| -> f64 {
        (0..16usize)
            .map(|c| {
                let mut w = 1.0;
                let d: [f64; 4] = std::array::from_fn(|a| {
                    let o = (c >> a) & 1;
                    w *= quintic(q[a], o);
                    (q[a] - o as f64).abs()
                });
                let min = d.iter().copied().fold(f64::MAX, f64::min);
                w * (d.iter().sum::<f64>() - min)
            })
            .sum()
    };
    let (m, at) = maximise::<4>(improved_bound, 12);
    assert!((m - 1.536_582_334).abs() < 1e-8, "{m} at {at:?}");
    assert!(f64::from(improved::RAW_BOUND_4D) >= m);
    assert!(f64::from(improved::RAW_BOUND_4D) - m < 2e-7);
    let lecture_bound = |q: [f64; 4]| -> f64 {
        (0..16usize)
            .map(|c| {
                let (mut w, mut r2) = (1.0, 0.0);
                for (a, &x) in q.iter().enumerate() {
                    let t = x - ((c >> a) & 1) as f64;
                    w *= f64::from(lecture_weight(t as f32).0);
                    r2 += t * t;
                }
                w * r2.sqrt()
            })
            .sum()
    };
    let (m, at) = maximise::<4>(lecture_bound, 8);
    assert!(
        (m - f64::from(lecture_term_bound(4))).abs() < 1e-6,
        "{m} at {at:?}"
    );
}

/// The 4D noises of the range test: name, constructor, bound, and the
/// observed maximum the field must exceed (it gets near its bound).
fn range_case(k: usize, seed: u64) -> (&'static str, Box<dyn Field<DVec4>>, f32, f32) {
    let n = Period::NONE;
    match k {
        0 => ("perlin", Box::new(perlin(seed, 0.0, 1.0, n)), 1.0, 0.5),
        1 => (
            "perlin a=0.5",
            Box::new(perlin(seed, 0.5, 1.0, n)),
            1.0,
            0.4,
        ),
        2 => ("improved", Box::new(improved(seed, 1.0, n)), 1.0, 0.6),
        3 => (
            "value quintic",
            Box::new(value(seed, 1.0, n, Interp::Quintic)),
            1.0,
            0.8,
        ),
        _ => (
            "value catmull-rom",
            Box::new(value(seed, 1.0, n, Interp::CatmullRom)),
            1.25f32.powi(4),
            0.8,
        ),
    }
}

#[test]
fn ranges_hold_and_seeds_decorrelate() {
    for k in 0..5 {
        let (name, a, bound, min_max) = range_case(k, 1);
        let b = range_case(k, 2).1;
        let (g1, g2) = (grid4(&*a, 256, 0.71), grid4(&*b, 256, 0.71));
        let m = check_range(&g1, bound, name);
        assert!(m > min_max, "{name}: observed max {m}");
        let r = pearson(&g1, &g2);
        assert!(r.abs() < 0.05, "{name}: seeds 1, 2: r = {r}");
    }
}

/// Slices of 4D noise a whole number of cells apart in `w` are
/// uncorrelated (time moves through independent lattice layers), and the
/// f64 path keeps full detail at 1e9 along `w`.
#[test]
fn time_slices_decorrelate_and_w_keeps_detail() {
    let n = improved(3, 1.0, Period::NONE);
    let mut a = vec![0.0; 128 * 128];
    let mut b = a.clone();
    let (du, dv) = (DVec4::X * 0.37, DVec4::Y * 0.37);
    n.fill_grid(DVec4::new(0.1, 0.2, 0.3, 0.5), du, dv, 128, &mut a);
    n.fill_grid(DVec4::new(0.1, 0.2, 0.3, 7.5), du, dv, 128, &mut b);
    let r = pearson(&a, &b);
    assert!(r.abs() < 0.05, "w = 0.5 vs 7.5: r = {r}");
    let run: Vec<f32> = (0..1000)
        .map(|i| n.sample64(DVec4::new(0.3, -0.2, 0.7, 1e9 + i as f64 * 0.01)))
        .collect();
    check_continuous_run(&run, 0.1, "4D along w at 1e9");
}

#[test]
fn classic_4d_perlin_is_zero_at_nodes_and_non_finite_input_is_zero() {
    let (p, q) = (
        perlin(5, 0.0, 1.0, Period::NONE),
        improved(5, 1.0, Period::NONE),
    );
    for i in -6..6 {
        for j in -6..6 {
            let c = DVec4::new(i as f64, j as f64, (i - j) as f64, (i * j) as f64);
            assert_eq!(p.sample64(c), 0.0);
            assert_eq!(q.sample64(c + DVec4::new(0.0, 0.0, 0.0, -1e9)), 0.0);
            assert_eq!(q.sample(c.as_vec4()), 0.0);
        }
    }
    for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let pt = DVec4::new(0.3, 0.4, 0.5, v);
        assert_eq!(p.sample64(pt), 0.0);
        let g = q.sample_grad64(pt);
        assert_eq!((g.value, g.grad), (0.0, Vec4::ZERO));
        assert_eq!(q.sample(pt.as_vec4()), 0.0);
    }
}

/// Periodic variants tile bit for bit one period away on every axis,
/// values and gradients, on a dyadic grid.
#[test]
fn periodic_4d_variants_tile() {
    let per = Period([3, 5, 2, 4]);
    let freq = 2.0;
    let fields: Vec<Box<dyn Field<DVec4>>> = vec![
        Box::new(perlin(4, 0.5, freq, per)),
        Box::new(improved(4, freq, per)),
        Box::new(value(4, freq, per, Interp::CatmullRom)),
        Box::new(
            WhiteNoise4::new(WhiteParams {
                seed: Seed(4),
                frequency: freq,
                period: per,
            })
            .unwrap(),
        ),
    ];
    for f in &fields {
        for i in 0..150 {
            let p = DVec4::new(
                (i % 37) as f64 / 16.0 - 1.0,
                (i * 5 % 64) as f64 / 32.0,
                (i * 3 % 64) as f64 / 32.0 - 0.5,
                (i * 7 % 64) as f64 / 64.0,
            );
            for a in 0..4 {
                let mut q = p;
                q[a] += f64::from(per.0[a]) / freq;
                assert_eq!(f.sample_grad64(p), f.sample_grad64(q), "axis {a} at {p}");
                assert_eq!(f.sample(p.as_vec4()), f.sample(q.as_vec4()));
            }
        }
    }
}

/// The 2D/3D lecture table white noise has no 4D form: it says so instead
/// of panicking.
#[test]
fn table_white_noise_refuses_4d() {
    let e = TableWhiteNoise::<4>::new(WhiteParams::default()).unwrap_err();
    assert!(matches!(e, NoiseError::Dimension { dims: 4, .. }), "{e}");
    assert!(TableWhiteNoise::<3>::new(WhiteParams::default()).is_ok());
}

fn kernels(
    seed: u64,
    amp: f32,
    freq: f64,
    period: u32,
    k: usize,
) -> Vec<crate::kernel::Lattice<4>> {
    let per = Period::splat(period);
    vec![
        *perlin(seed, amp, freq, per).kernel(),
        *improved(seed, freq, per).kernel(),
        *value(seed, freq, per, Interp::ALL[k]).kernel(),
        *WhiteNoise4::new(WhiteParams {
            seed: Seed(seed),
            frequency: freq,
            period: per,
        })
        .unwrap()
        .kernel(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Every level's 4D lines (values and gradients) equal the scalar
    /// reference bit for bit, for rows along x (the grid rows of a frame at
    /// time w) and oblique lines.
    #[test]
    fn lines_are_bit_identical_at_every_level(
        seed in 0u64..1000, amp in prop_oneof![Just(0.0f32), 0.0f32..2.0],
        period in prop_oneof![Just(0u32), 1u32..9], k in 0usize..6,
        (x0, dx, freq, n) in crate::simd::lattice::tests::row_strategy(),
        y in -1e3f64..1e3, z in -1e3f64..1e3, w in prop_oneof![-1e3f64..1e3, Just(-0.0)],
        oblique in proptest::bool::weighted(0.2),
    ) {
        let step = if oblique { DVec4::new(dx, 0.1, -0.2, 0.05) } else { DVec4::new(dx, 0.0, 0.0, 0.0) };
        let line = Line::new(DVec4::new(x0, y, z, w), step).to_d();
        for kern in kernels(seed, amp, freq, period, k) {
            check_line::<4, Vec4>(&kern, &line, n);
        }
    }

    /// The point batches equal the per-point entries bit for bit.
    #[test]
    fn point_batches_equal_per_point(seed in 0u64..1000, k in 0usize..6,
        pts in proptest::collection::vec((-1e4f64..1e4, -50.0f64..50.0, -5.0f64..5.0, -1e3f64..1e3), 0..40),
    ) {
        let pts: Vec<DVec4> = pts.into_iter().map(|(x, y, z, w)| DVec4::new(x, y, z, w)).collect();
        let fields: Vec<Box<dyn Field<DVec4>>> = vec![
            Box::new(perlin(seed, 0.5, 1.3, Period::NONE)),
            Box::new(improved(seed, 0.7, Period::splat(5))),
            Box::new(value(seed, 2.1, Period::NONE, Interp::ALL[k])),
        ];
        for f in &fields {
            let mut v = vec![0.0; pts.len()];
            let mut g = vec![ValueGrad::<Vec4>::default(); pts.len()];
            f.sample_points(&pts, &mut v);
            f.sample_points_grad(&pts, &mut g);
            for (i, p) in pts.iter().enumerate() {
                prop_assert_eq!(v[i].to_bits(), f.sample64(*p).to_bits());
                prop_assert_eq!(g[i], f.sample_grad64(*p));
            }
        }
    }

    /// Analytic 4D gradients match a fourth-order central difference inside
    /// a cell, on every axis, for each noise (and fBm over one).
    #[test]
    fn analytic_gradients_match_finite_differences(
        seed in 0u64..1000, amp in 0.0f32..2.0, k in 0usize..6,
        x in -50.0f64..50.0, y in -50.0f64..50.0, z in -50.0f64..50.0, w in -50.0f64..50.0,
    ) {
        let freq = 1.7;
        prop_assume!(super::testutil::stencil_inside(&[x, y, z, w], freq, k == 0));
        let p = DVec4::new(x, y, z, w);
        let fields: Vec<(&str, Box<dyn Field<DVec4>>)> = vec![
            ("perlin", Box::new(perlin(seed, amp, freq, Period::NONE))),
            ("improved", Box::new(improved(seed, freq, Period::NONE))),
            ("value", Box::new(value(seed, freq, Period::NONE, Interp::ALL[k]))),
        ];
        for (name, f) in &fields {
            prop_assert!(f.has_analytic_gradient());
            let g = f.sample_grad64(p);
            prop_assert_eq!(g.value, f.sample64(p));
            for a in 0..4 {
                let e = DVec4::from_array(std::array::from_fn(|i| if i == a { 1.0 } else { 0.0 }));
                check_derivative(|s| { let g = f.sample_grad64(p + e * s); (g.value, g.grad[a]) }, name);
            }
        }
    }

    /// fBm / turbulence / ridged over 4D noise: in range, lines equal the
    /// per-point path bit for bit, and integer lacunarity keeps the period.
    #[test]
    fn fractal_sums_in_4d(seed in 0u64..1000, kind in 0usize..3,
        (x0, dx, _f, n) in crate::simd::lattice::tests::row_strategy(), w in -100.0f64..100.0,
    ) {
        let params = match kind {
            0 => FractalParams::fbm(4),
            1 => FractalParams::turbulence(4),
            _ => FractalParams::ridged(4),
        }.with_frequency(1.0);
        let f = Fractal::new(improved(seed, 1.0, Period::splat(4)), Seed(seed), params).unwrap();
        let line = Line::along_x(DVec4::new(x0, 0.25, -0.5, w), dx);
        let mut out = vec![f32::NAN; n];
        f.sample_line(&line, &mut out);
        let mut g = vec![ValueGrad::<Vec4>::default(); n];
        f.sample_line_grad(&line, &mut g);
        for i in 0..n {
            let p = line.point(i);
            let v = f.sample64(p);
            prop_assert_eq!(out[i].to_bits(), v.to_bits());
            prop_assert_eq!(g[i], f.sample_grad64(p));
            let lo = if kind == 0 { -1.0 } else { 0.0 };
            prop_assert!((lo..=1.0).contains(&v), "{}", v);
        }
        let p = DVec4::new(0.5, 0.25, 0.125, 0.75);
        for a in 0..4 {
            let mut q = p;
            q[a] += 4.0;
            prop_assert_eq!(f.sample64(p).to_bits(), f.sample64(q).to_bits());
        }
    }
}

/// Reseeding a 4D noise gives the noise built with that seed.
#[test]
fn reseed_is_the_same_noise() {
    let a = improved(9, 1.3, Period::NONE).reseed(Seed(2));
    let b = improved(2, 1.3, Period::NONE);
    assert_eq!(grid4(&a, 32, 0.3), grid4(&b, 32, 0.3));
}
