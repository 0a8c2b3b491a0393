//! Tests shared by the simplex-lattice noises (simplex, OpenSimplex2,
//! OpenSimplex2S): every check runs on each variant and dimension.

use super::{SimplexParams, Variant};
use crate::field::{Dim, Dims, Field, GradVec, Line, Point, PointOf, Reseed};
use crate::kernel::simplex::{skew, SimplexKernel};
use crate::lattice::Period;
use crate::noise::opensimplex2::{OpenSimplex2, OpenSimplex2S};
use crate::noise::perlin::gradient_tests::maximise;
use crate::noise::testutil::{check_continuous_run, check_range, pearson};
use crate::noise::{NoiseError, Simplex};
use crate::seed::Seed;
use crate::simd::{simplex_rows, tested_levels};
use glam::{DVec2, DVec3, DVec4};

/// A simplex-lattice noise with its kernel.
pub(crate) trait Noise<const D: usize>: Field<PointOf<D>> + Reseed
where
    Dim<D>: Dims,
{
    fn k(&self) -> &SimplexKernel<D>;
}

macro_rules! noise {
    ($($t:ident),*) => {$(
        impl<const D: usize> Noise<D> for $t<D>
        where
            Dim<D>: Dims,
        {
            fn k(&self) -> &SimplexKernel<D> {
                self.kernel()
            }
        }
    )*};
}
noise!(Simplex, OpenSimplex2, OpenSimplex2S);

/// The noise `new` makes at `seed` and `frequency`, not periodic.
pub(crate) fn make<const D: usize, N>(
    new: fn(SimplexParams<D>) -> Result<N, NoiseError>,
    seed: u64,
    frequency: f64,
) -> N
where
    SimplexParams<D>: Default,
{
    new(SimplexParams {
        seed: Seed(seed),
        frequency,
        ..Default::default()
    })
    .unwrap()
}

/// The exact unskew factor in f64.
fn unskew64(d: usize) -> f64 {
    (1.0 - 1.0 / ((d + 1) as f64).sqrt()) / d as f64
}

/// A tiny deterministic generator for test points.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Unskewed displacement `d = (f - o) - G sum(f - o)` in f64.
fn disp<const D: usize>(f: [f64; D], o: [i32; D]) -> [f64; D] {
    let g = unskew64(D);
    let t: f64 = (0..D).map(|a| f[a] - o[a] as f64).sum::<f64>() * g;
    std::array::from_fn(|a| f[a] - o[a] as f64 - t)
}

/// The rank of each axis in the descending order of `f` (ties: lower axis
/// first), as the kernel computes it.
fn ranks<const D: usize>(f: [f64; D]) -> [usize; D] {
    std::array::from_fn(|a| {
        (0..D)
            .filter(|&b| {
                if b < a {
                    f[b] >= f[a]
                } else {
                    b > a && f[b] > f[a]
                }
            })
            .count()
    })
}

/// The candidate offsets (axis space) at fraction `f`.
fn offsets_at<const D: usize>(k: &SimplexKernel<D>, f: [f64; D]) -> Vec<[i32; D]> {
    let r = ranks(f);
    k.cands
        .iter()
        .map(|c| {
            let o = SimplexKernel::<D>::offsets(c);
            std::array::from_fn(|a| o[r[a]])
        })
        .collect()
}

/// The bound function `sum_v w_v max_g g . d_v` at skewed fraction `f`.
fn bound_fn<const D: usize>(k: &SimplexKernel<D>, f: [f64; D]) -> f64 {
    let r2 = k.r2 as f64;
    let rows = &k.grads.rows[..k.grads.n as usize];
    offsets_at(k, f)
        .into_iter()
        .map(|o| {
            let d = disp(f, o);
            let w = r2 - d.iter().map(|x| x * x).sum::<f64>();
            if w <= 0.0 {
                return 0.0;
            }
            let best = rows
                .iter()
                .map(|g| (0..D).map(|a| g[a] as f64 * d[a]).sum::<f64>())
                .fold(f64::MIN, f64::max);
            w.powi(4) * best
        })
        .sum()
}

/// The searched maximum of the bound function over the skewed cell.
pub(crate) fn searched_bound<const D: usize>(k: &SimplexKernel<D>) -> f64 {
    let n = match D {
        2 => 48,
        3 => 20,
        _ => 8,
    };
    maximise::<D>(|f| bound_fn(k, f), n).0
}

/// The noise's raw bound is the searched maximum, rounded up to f32.
pub(crate) fn check_raw_bound<const D: usize>(n: &impl Noise<D>, raw: f32)
where
    Dim<D>: Dims,
{
    let m = searched_bound(n.k());
    eprintln!("{D}D r2 {}: searched raw bound {m:.9}", n.k().r2);
    // The constants are the searched maximum times 1 + 1e-4 (margin for
    // a finer search: grids of twice the resolution agree to 4e-5).
    assert!(
        raw as f64 >= m && (raw as f64) < m * (1.0 + 2e-4),
        "{D}D r2 {}: bound {raw} vs searched {m:.9}",
        n.k().r2
    );
    assert_eq!(n.k().norm, 1.0 / raw);
}

/// The kernel's candidate sum equals the sum over *every* lattice node
/// near the point (brute force, f64), and every candidate is reached
/// somewhere (the list is not padded).
pub(crate) fn all_candidates_are_needed_and_enough<const D: usize>(n: &impl Noise<D>)
where
    Dim<D>: Dims,
{
    let k = n.k();
    let mut rng = Lcg(D as u64 * 77 + k.cands.len() as u64);
    let mut used = vec![false; k.cands.len()];
    let (lo, hi) = if D == 4 { (-1, 2) } else { (-2, 3) };
    let span = (hi - lo + 1) as usize;
    for _ in 0..if D == 4 { 4000 } else { 20_000 } {
        let q: [f64; D] = std::array::from_fn(|_| rng.next() * 40.0 - 20.0);
        let sum: f64 = q.iter().sum();
        let s: [f64; D] = std::array::from_fn(|a| q[a] + sum * skew(D));
        let b: [i32; D] = s.map(|x| x.floor() as i32);
        let f: [f64; D] = std::array::from_fn(|a| s[a] - b[a] as f64);
        let mut brute = 0.0f64;
        for idx in 0..span.pow(D as u32) {
            let mut r = idx;
            let o: [i32; D] = std::array::from_fn(|_| {
                let v = (r % span) as i32 + lo;
                r /= span;
                v
            });
            let d = disp(f, o);
            let w = k.r2 as f64 - d.iter().map(|x| x * x).sum::<f64>();
            if w > 0.0 {
                let node = std::array::from_fn(|a| b[a].wrapping_add(o[a]));
                let g = k.grads.pick(k.node_hash(node));
                brute += w.powi(4) * (0..D).map(|a| g[a] as f64 * d[a]).sum::<f64>();
            }
        }
        let got = k.sample64(q);
        let want = brute * k.norm as f64;
        assert!(
            (got as f64 - want).abs() < 2e-5,
            "{D}D r2 {} at {q:?}: kernel {got} vs brute force {want}",
            k.r2
        );
    }
    // Every candidate reaches some point of the base simplex (its closest
    // point found by random starts and clamped coordinate descent inside
    // `1 >= f_0 >= ... >= f_{D-1} >= 0`).
    for (i, c) in k.cands.iter().enumerate() {
        let o4 = SimplexKernel::<D>::offsets(c);
        let o: [i32; D] = std::array::from_fn(|a| o4[a]);
        let dist = |f: [f64; D]| disp(f, o).iter().map(|x| x * x).sum::<f64>();
        let mut best = (f64::MAX, [0.0; D]);
        for _ in 0..2000 {
            let mut f: [f64; D] = std::array::from_fn(|_| rng.next());
            f.sort_by(|a, b| b.total_cmp(a));
            let v = dist(f);
            if v < best.0 {
                best = (v, f);
            }
        }
        let mut h = 0.05;
        while h > 1e-7 {
            let mut improved = false;
            for a in 0..D {
                for s in [h, -h] {
                    let mut f = best.1;
                    let hi = if a == 0 { 1.0 } else { f[a - 1] };
                    let lo = if a + 1 == D { 0.0 } else { f[a + 1] };
                    f[a] = (f[a] + s).clamp(lo, hi);
                    let v = dist(f);
                    if v < best.0 {
                        best = (v, f);
                        improved = true;
                    }
                }
            }
            if !improved {
                h *= 0.5;
            }
        }
        used[i] = best.0 < k.r2 as f64;
    }
    assert!(
        used.iter().all(|&u| u),
        "{D}D r2 {}: unused candidates {used:?}",
        k.r2
    );
}

/// `n x n` samples of a 4D field on an oblique plane (every axis varies).
fn grid4(f: &impl Field<DVec4>, n: usize, step: f64) -> Vec<f32> {
    let mut out = vec![0.0; n * n];
    f.fill_grid(
        DVec4::new(0.123, 0.456, 0.789, -0.321),
        DVec4::new(step, 0.0, 0.37 * step, 0.53 * step),
        DVec4::new(0.0, step, 0.61 * step, -0.29 * step),
        n,
        &mut out,
    );
    out
}

fn grid2(f: &impl Field<DVec2>, n: usize, step: f64) -> Vec<f32> {
    crate::noise::testutil::grid2(f, n, step)
}

fn grid3(f: &impl Field<DVec3>, n: usize, step: f64) -> Vec<f32> {
    crate::noise::testutil::grid3(f, n, step)
}

/// Range (with the observed max returned, for tightness), seed
/// decorrelation, detail at 1e9, non-finite input, determinism and
/// reseeding, for 2D, 3D and 4D.
pub(crate) fn common<A, B, C>(
    mk2: impl Fn(u64) -> A,
    mk3: impl Fn(u64) -> B,
    mk4: impl Fn(u64) -> C,
) -> (f32, f32, f32)
where
    A: Noise<2>,
    B: Noise<3>,
    C: Noise<4>,
{
    let (a1, b1, c1) = (mk2(1), mk3(1), mk4(1));
    let (a2, b2, c2) = (mk2(2), mk3(2), mk4(2));
    let g = [
        grid2(&a1, 400, 0.37),
        grid3(&b1, 400, 0.37),
        grid4(&c1, 400, 0.37),
    ];
    let h = [
        grid2(&a2, 400, 0.37),
        grid3(&b2, 400, 0.37),
        grid4(&c2, 400, 0.37),
    ];
    for d in 0..3 {
        let r = pearson(&g[d], &h[d]);
        assert!(r.abs() < 0.05, "{}D seeds 1, 2: r = {r}", d + 2);
    }
    let m = [
        check_range(&g[0], 1.0, "2D"),
        check_range(&g[1], 1.0, "3D"),
        check_range(&g[2], 1.0, "4D"),
    ];
    // Full detail at 1e9 on the f64 path.
    let r2: Vec<f32> = (0..1000)
        .map(|i| a1.sample64(DVec2::new(1e9 + i as f64 * 0.01, 3e8 + 0.3)))
        .collect();
    let r3: Vec<f32> = (0..1000)
        .map(|i| b1.sample64(DVec3::new(-1e9, 1e9 + i as f64 * 0.01, 0.3)))
        .collect();
    let r4: Vec<f32> = (0..1000)
        .map(|i| c1.sample64(DVec4::new(0.7, -1e9, 0.3, 1e9 + i as f64 * 0.01)))
        .collect();
    check_continuous_run(&r2, 0.15, "2D at 1e9");
    check_continuous_run(&r3, 0.15, "3D at 1e9");
    check_continuous_run(&r4, 0.15, "4D at 1e9");
    // Non-finite input.
    for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(a1.sample64(DVec2::new(0.3, v)), 0.0);
        assert_eq!(a1.sample(glam::Vec2::new(v as f32, 0.3)), 0.0);
        let g = b1.sample_grad64(DVec3::new(v, 0.3, 0.4));
        assert_eq!((g.value, g.grad), (0.0, glam::Vec3::ZERO));
        let g = c1.sample_grad(glam::Vec4::new(0.1, 0.3, 0.2, v as f32));
        assert_eq!((g.value, g.grad), (0.0, glam::Vec4::ZERO));
    }
    // Determinism, also through reseed.
    assert_eq!(g[0], grid2(&mk2(9).reseed(Seed(1)), 400, 0.37));
    assert_eq!(grid3(&b2, 32, 0.3), grid3(&mk3(5).reseed(Seed(2)), 32, 0.3));
    assert_eq!(grid4(&c2, 32, 0.3), grid4(&mk4(5).reseed(Seed(2)), 32, 0.3));
    assert!(a1.has_analytic_gradient() && b1.has_analytic_gradient() && c1.has_analytic_gradient());
    (m[0], m[1], m[2])
}

/// Analytic gradient vs a fourth-order central difference of the f64 path
/// along each axis, at random points and near 1e9; value consistency of
/// the entry points.
fn gradient_at<P: Point, F: Field<P>>(f: &F, p: P, h: f64, tol: f64, what: &str) {
    let g = f.sample_grad64(p);
    assert_eq!(
        g.value,
        f.sample64(p),
        "{what}: value of the gradient entry"
    );
    for a in 0..P::DIM {
        let e = P::unit(a) * h;
        let v = |s: f64| f.sample64(p + e * s) as f64;
        let fd = (8.0 * (v(1.0) - v(-1.0)) - (v(2.0) - v(-2.0))) / (12.0 * h);
        let ga: f64 = g.grad.axis(a).into();
        assert!(
            (ga - fd).abs() <= tol * (1.0 + ga.abs()),
            "{what} axis {a} at {p:?}: analytic {ga} vs fd {fd}"
        );
    }
}

pub(crate) fn gradients(f2: &impl Noise<2>, f3: &impl Noise<3>, f4: &impl Noise<4>) {
    let mut rng = Lcg(5);
    let mut r = || rng.next() * 20.0 - 10.0;
    for _ in 0..150 {
        gradient_at(f2, DVec2::new(r(), r()), 2e-3, 2e-3, "2D");
        gradient_at(f3, DVec3::new(r(), r(), r()), 2e-3, 2e-3, "3D");
        gradient_at(f4, DVec4::new(r(), r(), r(), r()), 2e-3, 2e-3, "4D");
    }
    for i in 0..20 {
        let o = 1e9 + i as f64 * 0.137;
        gradient_at(f2, DVec2::new(o, -o), 1e-2, 2e-2, "2D at 1e9");
        gradient_at(f3, DVec3::new(o, 0.3, -o), 1e-2, 2e-2, "3D at 1e9");
        gradient_at(f4, DVec4::new(0.1, o, -o, o), 1e-2, 2e-2, "4D at 1e9");
    }
    let p = glam::Vec3::new(0.31, -2.7, 4.4);
    assert!((f3.sample_grad(p).value - f3.sample64(p.as_dvec3())).abs() < 1e-4);
    assert_eq!(f3.sample_grad(p).value, f3.sample(p));
}

/// Lines to compare: along x, oblique, negative and zero steps, huge
/// origins, more than one cell per sample, non-finite components, and an
/// affine (fractal-octave-like) line.
fn test_lines<P: Point>() -> Vec<Line<P>> {
    let mut v = Vec::new();
    let f = |k: usize, a: f64, b: f64| P::from_fn(|i| if i == 0 { a } else { b * (k + i) as f64 });
    for k in 0..3 {
        v.push(Line::along_x(f(k, -3.1, 0.7), 0.031));
        v.push(Line::new(
            f(k, 1.3, -0.4),
            P::from_fn(|i| 0.011 * (i as f64 + 1.0) * (1.0 - 2.0 * (i % 2) as f64)),
        ));
        v.push(Line::along_x(f(k, 3e9, -2e9), 0.013));
        v.push(Line::along_x(f(k, -0.0, -0.0), -0.07));
        v.push(Line::along_x(f(k, 0.5, 0.25), 2.7));
    }
    v.push(Line::along_x(
        P::from_fn(|i| if i == 1 { f64::NAN } else { 0.5 }),
        0.1,
    ));
    v.push(Line::along_x(P::splat(0.5), f64::INFINITY));
    let l = Line::along_x(f(1, 0.2, 0.3), 0.01);
    v.push(l.then_affine(4.0, P::splat(17.25)).unwrap());
    v
}

fn lines_one<const D: usize>(n: &impl Noise<D>)
where
    Dim<D>: Dims,
{
    let k = n.k();
    for level in tested_levels() {
        for line in test_lines::<PointOf<D>>() {
            for len in [0usize, 1, 5, 16, 17, 40] {
                let ld = line.to_d::<D>();
                let mut out = vec![f32::NAN; len];
                simplex_rows::line(level, k, &ld, &mut out);
                let mut got = vec![(0.0f32, [0.0f32; D]); len];
                simplex_rows::line_grad(level, k, &ld, len, &mut |i, v, g| got[i] = (v, g));
                for i in 0..len {
                    let p = crate::field::arr::<D, _>(line.point(i));
                    let want = k.sample64(p);
                    assert_eq!(
                        out[i].to_bits(),
                        want.to_bits(),
                        "{D}D {level:?} {line:?} #{i}"
                    );
                    let (v, g) = k.grad64(p);
                    assert_eq!(
                        got[i].0.to_bits(),
                        v.to_bits(),
                        "{D}D {level:?} grad value #{i}"
                    );
                    assert_eq!(
                        got[i].1.map(f32::to_bits),
                        g.map(f32::to_bits),
                        "{D}D {level:?} #{i}"
                    );
                }
            }
        }
    }
    // The field's entries (active level).
    let line = Line::along_x(<PointOf<D> as Point>::splat(0.3), 0.05);
    let mut out = vec![0.0; 33];
    n.sample_line(&line, &mut out);
    let mut grads = vec![crate::field::ValueGrad::constant(0.0); 33];
    n.sample_line_grad(&line, &mut grads);
    for i in 0..33 {
        assert_eq!(out[i], n.sample64(line.point(i)));
        assert_eq!(grads[i], n.sample_grad64(line.point(i)));
    }
}

pub(crate) fn lines(f2: &impl Noise<2>, f3: &impl Noise<3>, f4: &impl Noise<4>) {
    lines_one(f2);
    lines_one(f3);
    lines_one(f4);
}

/// The periodic 3D variant repeats along each periodic axis (to rounding:
/// the skew mixes axes, so `p` and `p + P` split with different f64
/// roundings), lines still equal points, and periods the lattice does not
/// allow are refused with [`NoiseError::Period`].
pub(crate) fn periodic<A: Noise<3>, B: Noise<2>, C: Noise<4>>(
    v: Variant,
    mk3: impl Fn(SimplexParams<3>) -> Result<A, NoiseError>,
    mk2: impl Fn(SimplexParams<2>) -> Result<B, NoiseError>,
    mk4: impl Fn(SimplexParams<4>) -> Result<C, NoiseError>,
) {
    let p = SimplexParams {
        seed: Seed(8),
        frequency: 2.0,
        period: Period([6, 9, 0]),
    };
    let n = mk3(p).unwrap();
    let mut rng = Lcg(9);
    let mut changed = 0;
    for _ in 0..500 {
        let q = DVec3::new(rng.next() * 6.0, rng.next() * 6.0, rng.next() * 6.0 - 3.0);
        let g = n.sample_grad64(q);
        for s in [
            DVec3::new(3.0, 0.0, 0.0),
            DVec3::new(0.0, 4.5, 0.0),
            DVec3::new(-6.0, 9.0, 0.0),
        ] {
            let h = n.sample_grad64(q + s);
            assert!(
                (g.value - h.value).abs() < 1e-5,
                "{v:?} at {q}: {} vs {}",
                g.value,
                h.value
            );
            assert!((g.grad - h.grad).abs().max_element() < 1e-3, "{v:?} at {q}");
        }
        let z = n.sample64(q + DVec3::new(0.0, 0.0, 1.7));
        changed += usize::from((z - g.value).abs() > 1e-3);
    }
    assert!(changed > 400, "{v:?}: z is not periodic");
    lines_one(&n);
    let bad = |r: Result<(), NoiseError>, what: &str| match r {
        Err(NoiseError::Period { noise, reason }) => {
            assert!(noise.contains(match v {
                Variant::Simplex => "simplex",
                Variant::Fast => "opensimplex2",
                Variant::Smooth => "opensimplex2s",
            }));
            assert!(!reason.is_empty());
        }
        other => panic!("{v:?} {what}: {other:?}"),
    };
    bad(
        mk3(SimplexParams {
            period: Period([4, 0, 0]),
            ..p
        })
        .map(drop),
        "3D period 4",
    );
    bad(
        mk3(SimplexParams {
            period: Period([3, 3, 1]),
            ..p
        })
        .map(drop),
        "3D period 1",
    );
    bad(
        mk2(SimplexParams {
            seed: p.seed,
            frequency: 1.0,
            period: Period([3, 3]),
        })
        .map(drop),
        "2D",
    );
    bad(
        mk4(SimplexParams {
            seed: p.seed,
            frequency: 1.0,
            period: Period([0, 0, 0, 6]),
        })
        .map(drop),
        "4D",
    );
}

/// The gradient tables: unit rows, all distinct, closed under negation
/// (except the reference's 4D set), picked uniformly by the hash; the
/// OpenSimplex2 3D set is the reference's carried by the fallback rotation.
pub(crate) fn gradient_table_checks() {
    use crate::kernel::simplex_grads::*;
    let tables = [
        (&SIMPLEX_2D, 2, 8),
        (&SIMPLEX_3D, 3, 12),
        (&SIMPLEX_4D, 4, 32),
        (&OPENSIMPLEX2_2D, 2, 24),
        (&OPENSIMPLEX2_3D, 3, 48),
        (&OPENSIMPLEX2_4D, 4, 160),
    ];
    for (t, d, n) in tables {
        assert_eq!(t.n, n);
        let rows = &t.rows[..n as usize];
        for (i, r) in rows.iter().enumerate() {
            let len: f32 = r.iter().map(|x| x * x).sum();
            assert!(
                (len - 1.0).abs() < 1e-6,
                "row {i} of a {d}D table: |g|^2 = {len}"
            );
            assert!(r[d..].iter().all(|&x| x == 0.0));
            // K.jpg's 4D set is not closed under negation (row 54 has no
            // opposite); every other set is.
            assert!(
                n == 160
                    || rows
                        .iter()
                        .any(|s| (0..4).all(|a| (s[a] + r[a]).abs() < 1e-6)),
                "no -g for row {i}"
            );
            assert!(rows[..i]
                .iter()
                .all(|s| (0..4).any(|a| (s[a] - r[a]).abs() > 1e-4)));
        }
        let mut count = vec![0u32; n as usize];
        let draws = 1000 * n;
        for h in 0..draws {
            let g = t.pick(crate::hash::lowbias32(h));
            count[rows.iter().position(|r| r == g).unwrap()] += 1;
        }
        assert!(
            count.iter().all(|&c| (850..1150).contains(&c)),
            "{d}D {n}: {count:?}"
        );
    }
    // Reference row (2.22474487139, 2.22474487139, -1) / |.|, rotated by
    // M = (2/3) J - I.
    let g = [2.22474487139f64, 2.22474487139, -1.0];
    let len = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    let s: f64 = g.iter().sum::<f64>() / len;
    let m: [f64; 3] = std::array::from_fn(|a| 2.0 / 3.0 * s - g[a] / len);
    assert!(OPENSIMPLEX2_3D.rows[..48]
        .iter()
        .any(|r| (0..3).all(|a| (r[a] as f64 - m[a]).abs() < 1e-6)));
}

/// Every lattice node is a zero of simplex noise (only its own kernel
/// reaches it, and its ramp vanishes there); the OpenSimplex2 variants
/// are nearly so (their neighbours' falloff ends at or before the node).
pub(crate) fn zero_at_nodes<const D: usize>(n: &impl Noise<D>, exact: bool)
where
    Dim<D>: Dims,
{
    let k = n.k();
    let mut rng = Lcg(3);
    for _ in 0..500 {
        let cell: [i32; D] = std::array::from_fn(|_| (rng.next() * 2e6 - 1e6) as i32);
        let mut v = [0.0f32; 1];
        let mut g = [[0.0f32; 1]; D];
        k.eval_lanes::<1, false>(&cell.map(|c| [c]), &[[0.0]; D], &mut v, &mut g);
        if exact {
            assert_eq!(v[0], 0.0, "{D}D node {cell:?}");
        } else {
            assert!(v[0].abs() < 1e-6, "{D}D node {cell:?}: {}", v[0]);
        }
    }
}
