use super::kernel::{cell_value, for_shell, Found};
use super::*;
use crate::field::Field;
use crate::noise::testutil::*;
use glam::{DVec2, DVec3, DVec4, Vec2};
use proptest::prelude::*;

const METRICS: [Metric; 7] = [
    Metric::Euclidean,
    Metric::EuclideanSquared,
    Metric::Manhattan,
    Metric::Chebyshev,
    Metric::Minkowski(1.5),
    Metric::Minkowski(3.0),
    Metric::Hybrid,
];

/// Parameters at frequency 1, not periodic.
fn params<const D: usize>(
    seed: u64,
    jitter: f32,
    metric: Metric,
    output: CellularReturn,
) -> CellularParams<D> {
    CellularParams {
        seed: Seed(seed),
        frequency: 1.0,
        period: Period::NONE,
        jitter,
        metric,
        output,
    }
}

fn make<const D: usize>(
    seed: u64,
    jitter: f32,
    metric: Metric,
    output: CellularReturn,
) -> Cellular<D> {
    Cellular::new(params(seed, jitter, metric, output)).unwrap()
}

/// A tiny deterministic sequence in `[0, 1)`.
fn unit(i: u64) -> f64 {
    (crate::seed::splitmix64(i) >> 11) as f64 / (1u64 << 53) as f64
}

/// F1/F2 (raw) and the nearest cell over every cell within `r` (axis 0
/// fastest), with the kernel's own per-cell arithmetic.
fn brute<const D: usize>(
    k: &CellKernel<D>,
    cell: &[i32; D],
    frac: &[f32; D],
    r: i32,
) -> (f32, f32, [i32; D]) {
    let (mut d1, mut d2, mut k1) = (f32::INFINITY, f32::INFINITY, [0; D]);
    for_shell(r, true, |kk: [i32; D]| {
        let d = k.metric.raw(&k.delta(frac, &kk, k.hash(cell, &kk)));
        if d < d1 {
            (d2, d1, k1) = (d1, d, kk);
        } else if d < d2 {
            d2 = d;
        }
    });
    (d1, d2, k1)
}

/// The edge distance over every other point within `r`.
fn brute_edge<const D: usize>(
    k: &CellKernel<D>,
    cell: &[i32; D],
    frac: &[f32; D],
    r: i32,
    near: &Found<D>,
) -> f32 {
    let mut e = f32::INFINITY;
    for_shell(r, true, |kk: [i32; D]| {
        if kk == near.k1 {
            return;
        }
        let dk = k.delta(frac, &kk, k.hash(cell, &kk));
        let w: [f32; D] = std::array::from_fn(|a| dk[a] - near.delta1[a]);
        let (mut ww, mut num) = (0.0f32, 0.0f32);
        for a in 0..D {
            ww += w[a] * w[a];
            num += w[a] * (dk[a] + near.delta1[a]);
        }
        let len = ww.sqrt();
        if len > 0.0 {
            e = e.min(num / (2.0 * len));
        }
    });
    if e > 0.0 {
        e
    } else {
        0.0
    }
}

/// The smallest radius whose outside holds no point nearer than `dist`
/// (finished units): every point beyond radius `r` is at least `r - 1`
/// away on some axis.
fn radius_for(m: Metric, dist: f32) -> i32 {
    (2..)
        .find(|&r| m.of_gaps(f64::from(r - 1), 0.0, 0) > f64::from(dist))
        .unwrap()
}

/// The search equals the brute force exactly (F1, F2 bits, nearest cell,
/// edge distance); returns how many samples needed a shell beyond 3^D.
fn check_brute<const D: usize>(samples: u64, metrics: &[Metric], seed0: u64) -> usize {
    let mut shells = 0;
    for s in 0..samples {
        let jitter = [1.0, 0.0, 0.5, unit(s * 7 + 1) as f32][(s % 4) as usize];
        let metric = metrics[(s / 4) as usize % metrics.len()];
        let output = if s % 3 == 0 {
            CellularReturn::F1
        } else {
            CellularReturn::F2
        };
        let n = make::<D>(seed0 + s, jitter, metric, output);
        let k = n.kernel();
        let cell: [i32; D] = std::array::from_fn(|a| (unit(s * 11 + a as u64) * 2e6 - 1e6) as i32);
        let frac: [f32; D] = std::array::from_fn(|a| unit(s * 13 + a as u64 + 5) as f32);
        let got = k.search(&cell, &frac);
        let f2max = make::<D>(0, jitter, metric, CellularReturn::F2).range().1;
        let (d1, d2, k1) = brute(k, &cell, &frac, radius_for(metric, f2max));
        assert_eq!(got.d1.to_bits(), d1.to_bits(), "{metric:?} j {jitter} F1");
        if output == CellularReturn::F2 {
            assert_eq!(got.d2.to_bits(), d2.to_bits(), "{metric:?} j {jitter} F2");
        }
        if d1 < d2 {
            assert_eq!(got.k1, k1);
        }
        // Did the 3^D block alone differ from the full answer?
        let (b1, b2, _) = brute(k, &cell, &frac, 1);
        shells += usize::from(b1 != d1 || (output == CellularReturn::F2 && b2 != d2));
        if metric.is_euclidean() && s % 2 == 0 {
            let e = make::<D>(seed0 + s, jitter, Metric::Euclidean, CellularReturn::Edge);
            let near = e.kernel().search(&cell, &frac);
            let (v, _) = e.kernel().edge(&cell, &frac, &near);
            let f1max = make::<D>(0, jitter, Metric::Euclidean, CellularReturn::F1)
                .range()
                .1;
            let f2max = make::<D>(0, jitter, Metric::Euclidean, CellularReturn::F2)
                .range()
                .1;
            let r = radius_for(Metric::Euclidean, 2.0 * f1max + f2max);
            assert_eq!(
                v.to_bits(),
                brute_edge(e.kernel(), &cell, &frac, r, &near).to_bits()
            );
        }
    }
    shells
}

#[test]
fn search_equals_brute_force_2d() {
    let shells = check_brute::<2>(40_000, &METRICS, 0);
    // The shell path is exercised: these inputs are fixed, and 5 of them
    // need a point beyond the 3 x 3 block.
    assert!(shells >= 3, "{shells} samples needed a shell");
}

#[test]
fn search_equals_brute_force_3d() {
    let shells = check_brute::<3>(5_000, &METRICS, 1 << 20);
    // One of these fixed inputs needs a point beyond the 3^3 block.
    assert!(shells >= 1, "{shells} samples needed a shell");
}

#[test]
fn search_equals_brute_force_4d() {
    // The 3^4 block is rarely insufficient (none of these 400 inputs): the
    // equality is the test here.
    check_brute::<4>(400, &METRICS, 1 << 30);
}

#[test]
fn known_answers_on_the_regular_grid() {
    let n = |m, o| make::<2>(3, 0.0, m, o);
    let e = Metric::Euclidean;
    // Cell centre: F1 = 0, F2 = 1 (the four neighbours), F1/F2 = 0.
    let c = DVec2::new(0.5, 0.5);
    assert_eq!(n(e, CellularReturn::F1).sample64(c), 0.0);
    assert_eq!(n(e, CellularReturn::F2).sample64(c), 1.0);
    assert_eq!(n(e, CellularReturn::F1DivF2).sample64(c), 0.0);
    assert_eq!(n(e, CellularReturn::F2DivF1).sample64(c), f32::MAX);
    // A lattice corner: four centres at sqrt(1/2); the bound is attained.
    let f1 = n(e, CellularReturn::F1);
    let v = f1.sample64(DVec2::new(3.0, -2.0));
    assert_eq!(v, 0.5f32.sqrt());
    assert!(v <= f1.range().1 && v > f1.range().1 * 0.9999);
    assert_eq!(
        n(Metric::Manhattan, CellularReturn::F1).sample64(DVec2::ZERO),
        1.0
    );
    assert_eq!(
        n(Metric::Chebyshev, CellularReturn::F1).sample64(DVec2::ZERO),
        0.5
    );
    assert_eq!(
        n(Metric::EuclideanSquared, CellularReturn::F1).sample64(DVec2::ZERO),
        0.5
    );
    assert_eq!(
        n(Metric::Hybrid, CellularReturn::F1).sample64(DVec2::ZERO),
        1.5
    );
    // The edge distance on the regular grid is the distance to the
    // nearest cell face: 0.5 - |f - 0.5| on the nearer axis.
    let ed = n(e, CellularReturn::Edge);
    for (p, want) in [
        ((0.5, 0.5), 0.5),
        ((0.75, 0.5), 0.25),
        ((0.5, 0.125), 0.125),
        ((2.0, 0.3), 0.0),
    ] {
        let got = ed.sample64(DVec2::new(p.0, p.1));
        assert!((got - want).abs() < 1e-6, "{p:?}: {got}");
    }
    // The value is the own cell's value at its centre.
    let val = n(e, CellularReturn::Value);
    let k = val.kernel();
    assert_eq!(
        val.sample64(DVec2::new(5.5, -1.5)),
        cell_value(k.hash(&[5, -2], &[0, 0]))
    );
}

/// Every output and metric stays in its documented range on a dense grid
/// (2D, 3D, 4D) and at random far points; F1 at jitter 0 reaches its bound.
#[test]
fn ranges_hold() {
    for jitter in [0.0f32, 0.5, 1.0] {
        for m in METRICS {
            for out in CellularReturn::ALL {
                if out == CellularReturn::Edge && !m.is_euclidean() {
                    continue;
                }
                let n2 = make::<2>(1, jitter, m, out);
                let (lo, hi) = n2.range();
                let check = |v: f32, what: &str| {
                    assert!(
                        v.is_finite() && v >= lo && v <= hi,
                        "{m:?} {out:?} j {jitter} {what}: {v} outside [{lo}, {hi}]"
                    );
                };
                for v in grid2(&n2, 160, 0.093) {
                    check(v, "2D");
                }
                let n3 = make::<3>(1, jitter, m, out);
                let (lo3, hi3) = n3.range();
                for v in grid3(&n3, 48, 0.21) {
                    assert!(v >= lo3 && v <= hi3, "{m:?} {out:?} 3D {v} > {hi3}");
                }
                let n4 = make::<4>(1, jitter, m, out);
                let (lo4, hi4) = n4.range();
                for i in 0..300u64 {
                    let p = DVec4::new(
                        unit(i) * 40.0,
                        unit(i + 1000) * 40.0,
                        unit(i + 2000) * 40.0,
                        unit(i + 3000) * 40.0,
                    );
                    let v = n4.sample64(p);
                    assert!(v >= lo4 && v <= hi4, "{m:?} {out:?} 4D {v}");
                }
            }
        }
    }
}

/// The F2 bound's max-min over the per-axis offsets is at equal offsets:
/// random offset vectors never exceed it.
#[test]
fn f2_bound_is_the_max_min_over_offsets() {
    fn gaps_metric(m: Metric, g: &[f64]) -> f64 {
        match m {
            Metric::Euclidean => g.iter().map(|x| x * x).sum::<f64>().sqrt(),
            Metric::EuclideanSquared => g.iter().map(|x| x * x).sum(),
            Metric::Manhattan => g.iter().sum(),
            Metric::Chebyshev => g.iter().fold(0.0, |a, &b| a.max(b)),
            Metric::Minkowski(p) => g
                .iter()
                .map(|x| x.powf(f64::from(p)))
                .sum::<f64>()
                .powf(1.0 / f64::from(p)),
            Metric::Hybrid => g.iter().map(|x| x * x + x).sum(),
        }
    }
    for d in 2..=4usize {
        for m in METRICS {
            for j in [0.0f64, 0.3, 1.0] {
                let bound = match d {
                    2 => make::<2>(0, j as f32, m, CellularReturn::F2).range().1,
                    3 => make::<3>(0, j as f32, m, CellularReturn::F2).range().1,
                    _ => make::<4>(0, j as f32, m, CellularReturn::F2).range().1,
                };
                for i in 0..4000u64 {
                    let u: Vec<f64> = (0..d).map(|a| 0.5 * unit(i * 5 + a as u64)).collect();
                    let own: Vec<f64> = u.iter().map(|x| x + 0.5 * j).collect();
                    let b2 = (0..d)
                        .map(|a| {
                            let mut g = own.clone();
                            g[a] = 1.0 - u[a] + 0.5 * j;
                            gaps_metric(m, &g)
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert!(b2 <= f64::from(bound), "{d}D {m:?} j {j}: {b2} > {bound}");
                }
            }
        }
    }
}

#[test]
fn periodic_variants_tile_bit_for_bit() {
    for out in CellularReturn::ALL {
        for m in [Metric::Euclidean, Metric::Manhattan, Metric::Hybrid] {
            if out == CellularReturn::Edge && !m.is_euclidean() {
                continue;
            }
            let a = Cellular2::new(CellularParams {
                seed: Seed(6),
                frequency: 2.0,
                period: Period([4, 6]),
                metric: m,
                output: out,
                ..Default::default()
            })
            .unwrap();
            let b = Cellular3::new(CellularParams {
                seed: Seed(6),
                frequency: 4.0,
                period: Period([3, 5, 2]),
                metric: m,
                output: out,
                ..Default::default()
            })
            .unwrap();
            for i in 0..256 {
                let p = DVec2::new(i as f64 / 32.0 - 2.0, (i * 5 % 64) as f64 / 32.0);
                for s in [
                    DVec2::new(2.0, 0.0),
                    DVec2::new(0.0, 3.0),
                    DVec2::new(-2.0, -3.0),
                ] {
                    assert_eq!(
                        a.sample_grad64(p).value.to_bits(),
                        a.sample_grad64(p + s).value.to_bits(),
                        "{out:?}"
                    );
                    assert_eq!(a.sample_grad64(p), a.sample_grad64(p + s), "{out:?}");
                    assert_eq!(a.nearest64(p), a.nearest64(p + s));
                }
                let q = DVec3::new(p.x, p.y, (i * 3 % 64) as f64 / 32.0);
                for s in [DVec3::X * 0.75, DVec3::Y * 1.25, DVec3::Z * 0.5] {
                    assert_eq!(b.sample_grad64(q), b.sample_grad64(q + s), "{out:?}");
                }
            }
        }
    }
}

#[test]
fn periodic_4d_tiles_bit_for_bit() {
    for out in [
        CellularReturn::F1,
        CellularReturn::F2MinusF1,
        CellularReturn::Value,
        CellularReturn::Edge,
    ] {
        let n = Cellular4::new(CellularParams {
            seed: Seed(8),
            frequency: 2.0,
            period: Period([2, 3, 4, 5]),
            output: out,
            ..Default::default()
        })
        .unwrap();
        for i in 0..300u64 {
            let p = DVec4::new(
                (i % 29) as f64 / 8.0,
                (i * 7 % 31) as f64 / 8.0 - 2.0,
                (i * 3 % 17) as f64 / 16.0,
                (i * 5 % 23) as f64 / 4.0,
            );
            let v = n.sample_grad64(p);
            for s in [
                DVec4::X * 1.0,
                DVec4::Y * 1.5,
                DVec4::Z * -2.0,
                DVec4::W * 2.5,
            ] {
                assert_eq!(v, n.sample_grad64(p + s), "{out:?}");
            }
        }
    }
}

#[test]
fn nearest_point_is_the_cell_identity() {
    let n = Cellular2::new(CellularParams {
        seed: Seed(2),
        frequency: 3.0,
        period: Period([5, 0]),
        ..Default::default()
    })
    .unwrap();
    for i in 0..2000u64 {
        let p = DVec2::new(unit(i) * 20.0 - 10.0, unit(i + 7) * 20.0 - 10.0);
        let near = n.nearest64(p);
        // The point lies in its (wrapped) cell, inside the first tile on x.
        let x = near.point.x * 3.0;
        assert!(x >= near.cell.x - 1e-9 && x < near.cell.x + 1.0 + 1e-9);
        assert!((0.0..5.0).contains(&near.cell.x));
        assert_eq!(near.value, n.nearest64(near.point).value);
        assert!(near.distance >= 0.0 && near.distance == n.sample64(p));
    }
    // The lookup point is shared by every sample of the cell.
    let a = n.nearest64(DVec2::new(0.1, 0.1));
    let b = n.nearest64(a.point);
    assert_eq!((a.cell, a.point), (b.cell, b.point));
    assert!(b.distance < 1e-6);
}

#[test]
fn gradient_matches_central_differences() {
    let mut checked = 0;
    for i in 0..3000u64 {
        let m = METRICS[(i % 7) as usize];
        let out = CellularReturn::ALL[(i / 7 % 9) as usize];
        if (out == CellularReturn::Edge && !m.is_euclidean()) || out == CellularReturn::Value {
            continue;
        }
        let n = Cellular2::new(CellularParams {
            seed: Seed(i),
            frequency: 1.3,
            jitter: 0.9,
            metric: m,
            output: out,
            ..Default::default()
        })
        .unwrap();
        let k = *n.kernel();
        let p = DVec2::new(unit(i) * 30.0, unit(i + 99) * 30.0);
        // Smooth where the stencil keeps the same two nearest points, away
        // from the metric's kinks (an axis difference at 0, Chebyshev's
        // largest axis changing) and F2/F1's pole.
        let split = |x: DVec2| Cell::from_f64([x.x * 1.3, x.y * 1.3]);
        let found = |x: DVec2| {
            let c = split(x);
            (c.cell, k.search(&c.cell, &c.frac))
        };
        let (c0, f0) = found(p);
        let smooth = [-2.0, -1.0, 1.0, 2.0].iter().all(|&s| {
            [DVec2::X, DVec2::Y].iter().all(|&e| {
                let (c, f) = found(p + e * (s * FD_H));
                let same = |a: [i32; 2], b: [i32; 2]| {
                    (0..2).all(|x| c[x].wrapping_add(a[x]) == c0[x].wrapping_add(b[x]))
                };
                same(f.k1, f0.k1) && same(f.k2, f0.k2)
            })
        });
        let kinks = f0.delta1.iter().chain(&f0.delta2).any(|d| d.abs() < 0.05)
            || (m == Metric::Chebyshev
                && ((f0.delta1[0].abs() - f0.delta1[1].abs()).abs() < 0.05
                    || (f0.delta2[0].abs() - f0.delta2[1].abs()).abs() < 0.05))
            || m.finish(f0.d1) < 0.2;
        if !smooth || kinks {
            continue;
        }
        if out == CellularReturn::Edge {
            // The nearest bisector must not change across the stencil.
            let g0 = n.sample_grad64(p).grad;
            let same = [-2.0, -1.0, 1.0, 2.0].iter().all(|&s| {
                [DVec2::X, DVec2::Y]
                    .iter()
                    .all(|&e| n.sample_grad64(p + e * (s * FD_H)).grad == g0)
            });
            if !same {
                continue;
            }
        }
        let g = n.sample_grad64(p);
        assert_eq!(g.value, n.sample64(p));
        for (a, e) in [DVec2::X, DVec2::Y].into_iter().enumerate() {
            check_derivative(
                |s| {
                    let g = n.sample_grad64(p + e * s);
                    (g.value, g.grad[a])
                },
                &format!("{m:?} {out:?}"),
            );
        }
        checked += 1;
    }
    assert!(checked > 500, "{checked}");
}

#[test]
fn value_has_a_zero_gradient_and_seeds_decorrelate() {
    let v = make::<2>(1, 1.0, Metric::Euclidean, CellularReturn::Value);
    assert!(v.has_analytic_gradient());
    assert_eq!(v.sample_grad(Vec2::new(0.3, 0.4)).grad, Vec2::ZERO);
    for out in [
        CellularReturn::F1,
        CellularReturn::Value,
        CellularReturn::F2MinusF1,
    ] {
        let a = grid2(&make::<2>(1, 1.0, Metric::Euclidean, out), 256, 0.37);
        let b = grid2(&make::<2>(2, 1.0, Metric::Euclidean, out), 256, 0.37);
        let r = pearson(&a, &b);
        assert!(r.abs() < 0.05, "{out:?}: r = {r}");
        let a = grid3(&make::<3>(1, 1.0, Metric::Euclidean, out), 128, 0.37);
        let b = grid3(&make::<3>(2, 1.0, Metric::Euclidean, out), 128, 0.37);
        let r = pearson(&a, &b);
        assert!(r.abs() < 0.05, "3D {out:?}: r = {r}");
    }
}

#[test]
fn full_detail_at_1e9_and_non_finite_input() {
    let a = make::<2>(4, 1.0, Metric::Euclidean, CellularReturn::F1);
    let b = make::<3>(4, 1.0, Metric::Euclidean, CellularReturn::F1);
    let r2: Vec<f32> = (0..1000)
        .map(|i| a.sample64(DVec2::new(1e9 + i as f64 * 0.01, -1e9 + 0.3)))
        .collect();
    let r3: Vec<f32> = (0..1000)
        .map(|i| b.sample64(DVec3::new(-1e9, 1e9 + i as f64 * 0.01, 0.3)))
        .collect();
    check_continuous_run(&r2, 0.05, "2D at 1e9");
    check_continuous_run(&r3, 0.05, "3D at 1e9");
    for out in CellularReturn::ALL {
        let n = make::<3>(4, 1.0, Metric::Euclidean, out);
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(n.sample64(DVec3::new(0.5, v, 0.5)), 0.0);
            let g = n.sample_grad64(DVec3::new(v, 0.5, 0.5));
            assert_eq!((g.value, g.grad), (0.0, glam::Vec3::ZERO));
            assert_eq!(n.sample(glam::Vec3::new(0.5, 0.5, v as f32)), 0.0);
        }
    }
}

#[test]
fn f32_entry_agrees_and_batches_equal_points() {
    let n = make::<3>(9, 0.8, Metric::Hybrid, CellularReturn::F1PlusF2);
    let pts: Vec<DVec3> = (0..500u64)
        .map(|i| DVec3::new(unit(i) * 9.0, unit(i + 1) * 9.0, unit(i + 2) * 9.0))
        .collect();
    let mut out = vec![0.0; pts.len()];
    n.sample_points(&pts, &mut out);
    for (p, v) in pts.iter().zip(&out) {
        assert_eq!(v.to_bits(), n.sample64(*p).to_bits());
        let p32 = p.as_vec3();
        assert!((n.sample(p32) - n.sample64(p32.as_dvec3())).abs() < 1e-5);
    }
    let r = n.reseed(Seed(9));
    assert_eq!(grid3(&r, 16, 0.3), grid3(&n, 16, 0.3));
}

#[test]
fn invalid_params_are_rejected() {
    let bad = |p: CellularParams<2>| Cellular2::new(p).unwrap_err().to_string();
    for j in [-0.1f32, 1.5, f32::NAN] {
        let e = bad(CellularParams {
            jitter: j,
            ..Default::default()
        });
        assert!(e.contains("jitter") && e.contains("[0, 1]"), "{e}");
    }
    for p in [0.0f32, -1.0, 0.5, 0.99, 20.0] {
        let e = bad(CellularParams {
            metric: Metric::Minkowski(p),
            ..Default::default()
        });
        assert!(e.contains("minkowski_p"), "{e}");
    }
    let e = bad(CellularParams {
        metric: Metric::Manhattan,
        output: CellularReturn::Edge,
        ..Default::default()
    });
    assert!(e.contains("Euclidean") && e.contains("manhattan"), "{e}");
    assert!(Cellular2::new(CellularParams {
        frequency: 0.0,
        ..Default::default()
    })
    .is_err());
    for (i, n) in CellularReturn::NAMES.iter().enumerate() {
        assert_eq!(CellularReturn::from_name(n), Some(CellularReturn::ALL[i]));
        assert_eq!(CellularReturn::ALL[i].name(), *n);
    }
    assert_eq!(CellularReturn::from_name("F1"), None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn grids_equal_points_through_the_line_kernels(
        seed in 0u64..1000, out in 0usize..9, m in 0usize..7, jitter in 0.0f32..1.0,
        ox in -100.0f64..100.0, oy in -100.0f64..100.0, step in 0.01f64..0.7,
    ) {
        let metric = METRICS[m];
        let output = CellularReturn::ALL[out];
        prop_assume!(output != CellularReturn::Edge || metric.is_euclidean());
        let n = make::<2>(seed, jitter, metric, output);
        let mut g = vec![0.0; 64];
        n.fill_grid(DVec2::new(ox, oy), DVec2::new(step, 0.0), DVec2::new(0.0, step), 16, &mut g);
        for (i, v) in g.iter().enumerate() {
            let p = DVec2::new(ox + (i % 16) as f64 * step, oy + (i / 16) as f64 * step);
            prop_assert_eq!(v.to_bits(), n.sample64(p).to_bits());
        }
    }
}

/// Pins every metric and output in 2D, 3D and 4D (value and gradient bits
/// at a few points) by one FNV-1a hash: any change of the function fails
/// here (and the presets' golden images).
#[test]
fn pinned_bits() {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: f32| {
        h ^= u64::from(x.to_bits());
        h = h.wrapping_mul(0x100_0000_01b3);
    };
    fn pinned<const D: usize>(metric: Metric, output: CellularReturn) -> Cellular<D> {
        Cellular::new(CellularParams {
            frequency: 1.5,
            ..params(7, 0.9, metric, output)
        })
        .unwrap()
    }
    for m in METRICS {
        for out in CellularReturn::ALL {
            if out == CellularReturn::Edge && !m.is_euclidean() {
                continue;
            }
            let n2 = pinned::<2>(m, out);
            let n3 = pinned::<3>(m, out);
            let n4 = pinned::<4>(m, out);
            for q in [
                DVec4::new(0.3, 0.7, 0.2, 0.9),
                DVec4::new(-12.25, 3.1, 5.5, -1.0),
                DVec4::new(1e6 + 0.4, -7.9, 2.2, 3e5),
            ] {
                let g = n2.sample_grad64(q.truncate().truncate());
                [g.value, g.grad.x, g.grad.y].into_iter().for_each(&mut eat);
                let g = n3.sample_grad64(q.truncate());
                [g.value, g.grad.x, g.grad.y, g.grad.z]
                    .into_iter()
                    .for_each(&mut eat);
                let g = n4.sample_grad64(q);
                [g.value, g.grad.x, g.grad.y, g.grad.z, g.grad.w]
                    .into_iter()
                    .for_each(&mut eat);
            }
        }
    }
    assert_eq!(
        h, 7073630548951768950,
        "update the pin only when the function changes on purpose"
    );
}

/// How often the `3^D` block is not enough to be sure (the shell test
/// fails), at jitter 1, Euclidean: the samples the SIMD kernels hand to the
/// scalar reference. Printed for docs/cellular.md; bounded so that a
/// regression of the bound shows.
#[test]
fn shell_rate_at_jitter_1_is_small() {
    fn rate<const D: usize>(n: u64, need2: bool) -> f64 {
        let c = make::<D>(3, 1.0, Metric::Euclidean, CellularReturn::F1);
        let k = c.kernel();
        let mut hits = 0;
        for s in 0..n {
            let cell: [i32; D] = std::array::from_fn(|a| (unit(s * 5 + a as u64) * 1e6) as i32);
            let frac: [f32; D] = std::array::from_fn(|a| unit(s * 7 + a as u64 + 3) as f32);
            let (d1, d2, _) = brute(k, &cell, &frac, 1);
            let gap = super::kernel::shell_gap(2, 1.0, super::kernel::margin_to_faces(&frac));
            let need = if need2 { d2 } else { d1 };
            hits += usize::from(Metric::Euclidean.axis_raw(gap) < need);
        }
        hits as f64 / n as f64
    }
    let r = [
        rate::<2>(200_000, false),
        rate::<2>(200_000, true),
        rate::<3>(50_000, false),
        rate::<3>(50_000, true),
    ];
    eprintln!(
        "shell rates at jitter 1: 2D F1 {:.5}, 2D F2 {:.5}, 3D F1 {:.5}, 3D F2 {:.5}",
        r[0], r[1], r[2], r[3]
    );
    assert!(
        r[0] < 0.001 && r[1] < 0.02 && r[2] < 0.01 && r[3] < 0.1,
        "{r:?}"
    );
}
