//! Vector-noise displacement: the gradient warp and its fractal forms
//! (progressive and independent), over any basis noise.

use super::params::{WarpMode, WarpParams};
use super::{compose, identity, DomainWarp, Jacobian, WarpError};
use crate::field::{Dim, Dims, Field, GradVec, Point, PointOf, Reseed, ValueGrad};
use crate::hash::lowbias32;
use crate::interp::Interp;
use crate::lattice::Period;
use crate::noise::value::{ValueNoise, ValueParams};
use crate::seed::Seed;

/// Displacements are rounded to multiples of this (2^-32 domain units; see
/// the module docs: it makes `p + d` exact on dyadic grids).
const QUANTUM: f64 = 4_294_967_296.0;

/// The displacement of one axis: `amp * n`, rounded to a multiple of
/// 2^-32.
#[inline]
pub(super) fn displacement(amp: f64, n: f32) -> f64 {
    (amp * f64::from(n) * QUANTUM).round() / QUANTUM
}

/// FastNoise2's DomainWarpGradient basis: lattice value noise with
/// smoothstep (cubic Hermite) interpolation, frequency 1, so that `D`
/// reseeded copies give a random vector per lattice node, interpolated.
/// Range `[-1, 1]`; `period` in cells (`Period::NONE` for none).
#[must_use]
pub fn gradient_basis<const D: usize>(period: Period<D>) -> ValueNoise<D> {
    ValueNoise::new(ValueParams {
        interp: Interp::Smoothstep,
        period,
        ..Default::default()
    })
    .expect("frequency 1 is in range")
}

/// Offset of octave `i`'s coordinates: per axis a multiple of 1/256 in
/// `[0, 256)` derived from the seed (exact in f64, so periodic warps stay
/// bit-exact; different for every octave and seed, so lattices do not
/// line up).
fn octave_offset<const D: usize>(seed: Seed, i: u32) -> [f64; D] {
    let s = seed.derive(2000 + u64::from(i)).hash32();
    std::array::from_fn(|k| {
        f64::from(lowbias32(s ^ (k as u32 + 1).wrapping_mul(0x9E37_79B9)) >> 16) / 256.0
    })
}

#[inline]
fn arr<const D: usize>(p: PointOf<D>) -> [f64; D]
where
    Dim<D>: Dims,
{
    std::array::from_fn(|k| p.axis(k))
}

#[inline]
fn pt<const D: usize>(a: [f64; D]) -> PointOf<D>
where
    Dim<D>: Dims,
{
    Point::from_fn(|k| a[k])
}

/// One octave: `D` basis copies (one per axis), frequency, amplitude and
/// offset.
#[derive(Clone, Debug)]
pub(super) struct Octave<N, const D: usize> {
    pub comps: [N; D],
    pub freq: f64,
    pub amp: f64,
    pub offset: [f64; D],
}

impl<N, const D: usize> Octave<N, D>
where
    Dim<D>: Dims,
    N: Field<PointOf<D>>,
{
    /// The octave's noise coordinates of `x`: `x f_i + o_i`.
    #[inline]
    fn point(&self, x: &[f64; D]) -> PointOf<D> {
        Point::from_fn(|k| x[k] * self.freq + self.offset[k])
    }

    /// Adds the octave's displacement at `at` to `acc`.
    #[inline]
    fn add(&self, at: &[f64; D], acc: &mut [f64; D]) {
        let q = self.point(at);
        for (k, a) in acc.iter_mut().enumerate() {
            *a += displacement(self.amp, self.comps[k].sample64(q));
        }
    }

    /// Adds the octave's displacement at `at` to `acc` and returns the
    /// displacement's Jacobian with respect to `at` (`a_i f_i G_i`).
    #[inline]
    fn add_jac(&self, at: &[f64; D], acc: &mut [f64; D]) -> Jacobian<D> {
        let q = self.point(at);
        let mut a = [[0.0; D]; D];
        for k in 0..D {
            let g = self.comps[k].sample_grad64(q);
            acc[k] += displacement(self.amp, g.value);
            a[k] = self.row(&g);
        }
        a
    }

    /// Row `k` of the displacement's Jacobian from component `k`'s
    /// gradient.
    #[inline]
    fn row<G: GradVec>(&self, g: &ValueGrad<G>) -> [f64; D] {
        std::array::from_fn(|j| self.amp * self.freq * f64::from(g.grad.axis(j)))
    }
}

/// A vector-noise domain warp with `octaves` octaves (one octave: the
/// gradient warp), over any basis `N`; see the [module docs](super).
///
/// Output: `W(p)`, each coordinate within `amplitude` of `p` for a basis
/// in `[-1, 1]`. Octave `i`, axis `k` samples `basis.reseed(seed.derive(i)
/// .derive(k))`.
///
/// ```
/// use proctex::warp::{gradient_basis, DomainWarp, FractalWarp, WarpMode, WarpParams};
/// use proctex::{Period, Seed};
/// let params = WarpParams { amplitude: 0.25, ..WarpParams::fractal(WarpMode::Independent, 4) };
/// let w = FractalWarp::<_, 3>::new(gradient_basis::<3>(Period::NONE), Seed(7), params).unwrap();
/// let p = glam::DVec3::new(1.0, 2.0, 3.0);
/// assert!((w.warp(p) - p).abs().max_element() <= 0.25);
/// ```
#[derive(Clone, Debug)]
pub struct FractalWarp<N, const D: usize> {
    pub(super) octaves: Vec<Octave<N, D>>,
    params: WarpParams,
    seed: Seed,
    analytic: bool,
}

impl<N, const D: usize> FractalWarp<N, D>
where
    Dim<D>: Dims,
    N: Field<PointOf<D>> + Reseed,
{
    /// A warp displacing points by `basis` noise (built at frequency 1;
    /// `params.frequency` scales it), seeded from `seed`.
    ///
    /// # Errors
    /// [`WarpError::Range`] naming the first parameter out of range.
    pub fn new(basis: N, seed: Seed, params: WarpParams) -> Result<Self, WarpError> {
        params.validate()?;
        let total: f64 = (0..params.octaves)
            .map(|i| params.gain.powi(i as i32))
            .sum();
        let analytic = basis.has_analytic_gradient();
        let mut freq = params.frequency;
        let octaves = (0..params.octaves)
            .map(|i| {
                let s = seed.derive(u64::from(i));
                let o = Octave {
                    comps: std::array::from_fn(|k| basis.reseed(s.derive(k as u64))),
                    freq,
                    amp: params.amplitude * params.gain.powi(i as i32) / total,
                    offset: octave_offset(seed, i),
                };
                freq *= params.lacunarity;
                o
            })
            .collect();
        Ok(FractalWarp {
            octaves,
            params,
            seed,
            analytic,
        })
    }
}

impl<N, const D: usize> FractalWarp<N, D> {
    /// The parameters this warp was built with.
    #[must_use]
    pub fn params(&self) -> &WarpParams {
        &self.params
    }

    /// The seed this warp was built with.
    #[must_use]
    pub fn seed(&self) -> Seed {
        self.seed
    }
}

impl<N, const D: usize> FractalWarp<N, D>
where
    Dim<D>: Dims,
    N: Field<PointOf<D>>,
{
    /// Adds every octave's displacement at `at` to `acc` (the independent
    /// sum, whatever the mode: the nested warp's levels).
    pub(super) fn add_sum(&self, at: &[f64; D], acc: &mut [f64; D]) {
        for o in &self.octaves {
            o.add(at, acc);
        }
    }

    /// As [`FractalWarp::add_sum`], returning the sum's Jacobian with
    /// respect to `at`.
    pub(super) fn add_sum_jac(&self, at: &[f64; D], acc: &mut [f64; D]) -> Jacobian<D> {
        let mut a = [[0.0; D]; D];
        for o in &self.octaves {
            let ai = o.add_jac(at, acc);
            for (r, ri) in a.iter_mut().zip(&ai) {
                for (x, y) in r.iter_mut().zip(ri) {
                    *x += y;
                }
            }
        }
        a
    }

    /// The batch form of [`FractalWarp::add_sum`]: `acc[j] += sum at
    /// at[j]`, octave by octave over the whole slice with the basis's point
    /// batch, in the per-point order.
    pub(super) fn add_sum_points(&self, at: &[[f64; D]], acc: &mut [[f64; D]]) {
        let n = at.len();
        let mut q = vec![PointOf::<D>::default(); n];
        let mut v = vec![0.0f32; n];
        for o in &self.octaves {
            for (qj, a) in q.iter_mut().zip(at) {
                *qj = o.point(a);
            }
            for k in 0..D {
                o.comps[k].sample_points(&q, &mut v);
                for (x, &vj) in acc.iter_mut().zip(&v) {
                    x[k] += displacement(o.amp, vj);
                }
            }
        }
    }

    /// The batch form of [`FractalWarp::add_sum_jac`], the sums' Jacobians
    /// into `jac`.
    pub(super) fn add_sum_points_jac(
        &self,
        at: &[[f64; D]],
        acc: &mut [[f64; D]],
        jac: &mut [Jacobian<D>],
    ) {
        let n = at.len();
        let mut q = vec![PointOf::<D>::default(); n];
        let mut g = vec![ValueGrad::<<PointOf<D> as Point>::G>::default(); n];
        jac.fill([[0.0; D]; D]);
        for o in &self.octaves {
            for (qj, a) in q.iter_mut().zip(at) {
                *qj = o.point(a);
            }
            // Per point the octave's rows are complete before they are
            // added, row by row: the same additions in the same order.
            for k in 0..D {
                o.comps[k].sample_points_grad(&q, &mut g);
                for ((x, gj), jj) in acc.iter_mut().zip(&g).zip(jac.iter_mut()) {
                    x[k] += displacement(o.amp, gj.value);
                    for (y, r) in jj[k].iter_mut().zip(o.row(gj)) {
                        *y += r;
                    }
                }
            }
        }
    }
}

/// `I + a`.
#[inline]
pub(super) fn plus_identity<const D: usize>(mut a: Jacobian<D>) -> Jacobian<D> {
    for (k, r) in a.iter_mut().enumerate() {
        r[k] += 1.0;
    }
    a
}

impl<N, const D: usize> DomainWarp<D> for FractalWarp<N, D>
where
    Dim<D>: Dims,
    N: Field<PointOf<D>>,
{
    fn warp(&self, p: PointOf<D>) -> PointOf<D> {
        let x = arr(p);
        let mut acc = x;
        match self.params.mode {
            WarpMode::Independent => self.add_sum(&x, &mut acc),
            _ => {
                for o in &self.octaves {
                    let at = acc;
                    o.add(&at, &mut acc);
                }
            }
        }
        pt(acc)
    }

    fn warp_jacobian(&self, p: PointOf<D>) -> (PointOf<D>, Jacobian<D>) {
        let x = arr(p);
        let mut acc = x;
        let j = match self.params.mode {
            WarpMode::Independent => plus_identity(self.add_sum_jac(&x, &mut acc)),
            _ => {
                let mut j = identity();
                for o in &self.octaves {
                    let at = acc;
                    let a = o.add_jac(&at, &mut acc);
                    j = compose(&plus_identity(a), &j);
                }
                j
            }
        };
        (pt(acc), j)
    }

    fn has_analytic_jacobian(&self) -> bool {
        self.analytic
    }

    fn warp_points(&self, points: &[PointOf<D>], out: &mut [PointOf<D>]) {
        let n = points.len().min(out.len());
        let x: Vec<[f64; D]> = points[..n].iter().map(|&p| arr(p)).collect();
        let mut acc = x.clone();
        match self.params.mode {
            WarpMode::Independent => self.add_sum_points(&x, &mut acc),
            _ => {
                let mut q = vec![PointOf::<D>::default(); n];
                let mut v = vec![0.0f32; n];
                for o in &self.octaves {
                    for (qj, a) in q.iter_mut().zip(&acc) {
                        *qj = o.point(a);
                    }
                    for k in 0..D {
                        o.comps[k].sample_points(&q, &mut v);
                        for (a, &vj) in acc.iter_mut().zip(&v) {
                            a[k] += displacement(o.amp, vj);
                        }
                    }
                }
            }
        }
        for (o, a) in out.iter_mut().zip(acc) {
            *o = pt(a);
        }
    }

    fn warp_points_jacobian(
        &self,
        points: &[PointOf<D>],
        out: &mut [PointOf<D>],
        jac: &mut [Jacobian<D>],
    ) {
        let n = points.len().min(out.len()).min(jac.len());
        let x: Vec<[f64; D]> = points[..n].iter().map(|&p| arr(p)).collect();
        let mut acc = x.clone();
        let jac = &mut jac[..n];
        match self.params.mode {
            WarpMode::Independent => {
                self.add_sum_points_jac(&x, &mut acc, jac);
                for j in jac.iter_mut() {
                    *j = plus_identity(*j);
                }
            }
            _ => {
                let mut q = vec![PointOf::<D>::default(); n];
                let mut g = vec![ValueGrad::<<PointOf<D> as Point>::G>::default(); n];
                let mut a = vec![[[0.0; D]; D]; n];
                jac.fill(identity());
                for o in &self.octaves {
                    for (qj, x) in q.iter_mut().zip(&acc) {
                        *qj = o.point(x);
                    }
                    for k in 0..D {
                        o.comps[k].sample_points_grad(&q, &mut g);
                        for ((x, gj), aj) in acc.iter_mut().zip(&g).zip(a.iter_mut()) {
                            x[k] += displacement(o.amp, gj.value);
                            aj[k] = o.row(gj);
                        }
                    }
                    for (j, aj) in jac.iter_mut().zip(&a) {
                        *j = compose(&plus_identity(*aj), j);
                    }
                }
            }
        }
        for (o, a) in out.iter_mut().zip(acc) {
            *o = pt(a);
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // Jacobian entries indexed by axis
pub(super) mod tests {
    use super::*;
    use crate::noise::perlin::{Perlin, PerlinParams};
    use crate::warp::WarpedField;
    use glam::{DVec2, DVec3};

    pub fn perlin<const D: usize>(period: u32) -> Perlin<D> {
        Perlin::new(PerlinParams {
            period: Period::splat(period),
            ..Default::default()
        })
        .unwrap()
    }

    pub fn points2(n: usize, scale: f64) -> Vec<DVec2> {
        (0..n)
            .map(|k| {
                let h = |s: u32| f64::from(lowbias32(k as u32 * 2 + s)) / f64::from(u32::MAX);
                DVec2::new(h(0) - 0.5, h(1) - 0.5) * scale
            })
            .collect()
    }

    pub fn points3(n: usize, scale: f64) -> Vec<DVec3> {
        (0..n)
            .map(|k| {
                let h = |s: u32| f64::from(lowbias32(k as u32 * 3 + s)) / f64::from(u32::MAX);
                DVec3::new(h(0) - 0.5, h(1) - 0.5, h(2) - 0.5) * scale
            })
            .collect()
    }

    /// Ordinary, huge, signed-zero and non-finite points.
    pub fn edge_points2() -> Vec<DVec2> {
        let mut v = points2(40, 20.0);
        v.extend([
            DVec2::new(-0.0, 0.0),
            DVec2::new(3e9, -2e9),
            DVec2::new(f64::NAN, 0.5),
            DVec2::new(0.5, f64::INFINITY),
            DVec2::new(1e300, -1e300),
        ]);
        v
    }

    fn warps2(mode: WarpMode) -> Vec<FractalWarp<Perlin<2>, 2>> {
        [1, 3, 6]
            .into_iter()
            .map(|oct| {
                let p = WarpParams {
                    amplitude: 0.7,
                    frequency: 1.3,
                    lacunarity: 2.1,
                    gain: 0.6,
                    ..WarpParams::fractal(mode, oct)
                };
                FractalWarp::new(perlin::<2>(0), Seed(4), p).unwrap()
            })
            .collect()
    }

    const MODES: [WarpMode; 2] = [WarpMode::Progressive, WarpMode::Independent];

    #[test]
    fn bad_params_are_named() {
        let e = |p: WarpParams| match FractalWarp::<_, 2>::new(perlin::<2>(0), Seed(0), p) {
            Err(WarpError::Range(r)) => r.name,
            other => panic!("{other:?}"),
        };
        let d = WarpParams::DEFAULT;
        assert_eq!(
            e(WarpParams {
                amplitude: -1.0,
                ..d
            }),
            "amplitude"
        );
        assert_eq!(
            e(WarpParams {
                amplitude: f64::NAN,
                ..d
            }),
            "amplitude"
        );
        assert_eq!(
            e(WarpParams {
                frequency: 0.0,
                ..d
            }),
            "frequency"
        );
        assert_eq!(e(WarpParams { octaves: 0, ..d }), "octaves");
        assert_eq!(e(WarpParams { octaves: 17, ..d }), "octaves");
        assert_eq!(
            e(WarpParams {
                lacunarity: 1.0,
                ..d
            }),
            "lacunarity"
        );
        assert_eq!(e(WarpParams { gain: 0.0, ..d }), "gain");
    }

    #[test]
    fn zero_amplitude_is_the_identity_bit_for_bit() {
        for mode in MODES {
            let p = WarpParams {
                amplitude: 0.0,
                ..WarpParams::fractal(mode, 4)
            };
            let w = FractalWarp::<_, 2>::new(perlin::<2>(0), Seed(1), p).unwrap();
            for q in edge_points2() {
                let r = w.warp(q);
                assert!(r == q || (r.is_nan() && q.is_nan()), "{q} {r}");
                let (r, j) = w.warp_jacobian(q);
                if q.is_finite() {
                    assert_eq!(r, q);
                    assert_eq!(j, identity());
                }
            }
        }
    }

    /// Every coordinate moves by at most `amplitude` (the amplitudes sum
    /// to it and the bases are in `[-1, 1]`), and the bound is used: the
    /// largest observed move is a good part of it.
    #[test]
    fn displacement_is_bounded_by_the_amplitude() {
        for mode in MODES {
            for w in warps2(mode) {
                let mut max = 0.0f64;
                for q in points2(4000, 50.0) {
                    let d = (w.warp(q) - q).abs().max_element();
                    assert!(d <= 0.7 + 1e-9, "{d}");
                    max = max.max(d);
                }
                assert!(max > 0.2, "{mode:?} {max}");
            }
            let g = FractalWarp::<_, 3>::new(
                gradient_basis::<3>(Period::NONE),
                Seed(2),
                WarpParams {
                    amplitude: 2.0,
                    ..WarpParams::fractal(mode, 5)
                },
            )
            .unwrap();
            for q in points3(2000, 30.0) {
                assert!((g.warp(q) - q).abs().max_element() <= 2.0 + 1e-9);
            }
        }
    }

    /// The documented sums, computed from the octaves by hand.
    #[test]
    fn warps_are_the_documented_sums() {
        let c = |w: &FractalWarp<Perlin<2>, 2>, i: usize, k: usize, q: DVec2| {
            let o = &w.octaves[i];
            let at = DVec2::new(q.x * o.freq + o.offset[0], q.y * o.freq + o.offset[1]);
            displacement(o.amp, o.comps[k].sample64(at))
        };
        for w in warps2(WarpMode::Independent) {
            for q in points2(50, 10.0) {
                let mut want = q;
                for i in 0..w.octaves.len() {
                    want += DVec2::new(c(&w, i, 0, q), c(&w, i, 1, q));
                }
                assert_eq!(w.warp(q), want);
            }
        }
        for w in warps2(WarpMode::Progressive) {
            for q in points2(50, 10.0) {
                let mut x = q;
                for i in 0..w.octaves.len() {
                    x += DVec2::new(c(&w, i, 0, x), c(&w, i, 1, x));
                }
                assert_eq!(w.warp(q), x);
            }
        }
        // Amplitudes follow gain^i and sum to the amplitude; frequencies
        // follow lacunarity^i; axes and octaves have their own seeds.
        let w = &warps2(WarpMode::Progressive)[2];
        let sum: f64 = w.octaves.iter().map(|o| o.amp).sum();
        assert!((sum - 0.7).abs() < 1e-12);
        for (i, o) in w.octaves.iter().enumerate() {
            assert!((o.amp / w.octaves[0].amp - 0.6f64.powi(i as i32)).abs() < 1e-12);
            assert!((o.freq - 1.3 * 2.1f64.powi(i as i32)).abs() < 1e-9);
        }
        let q = DVec2::new(0.3, 0.4);
        let v = |i: usize, k: usize| w.octaves[i].comps[k].sample64(q);
        assert_ne!(v(0, 0), v(0, 1));
        assert_ne!(v(0, 0), v(1, 0));
        // One octave: both modes are the same warp.
        let one = |mode| {
            FractalWarp::<_, 2>::new(perlin::<2>(0), Seed(4), WarpParams::fractal(mode, 1)).unwrap()
        };
        let (a, b) = (one(WarpMode::Progressive), one(WarpMode::Independent));
        for q in points2(50, 10.0) {
            assert_eq!(a.warp(q), b.warp(q));
        }
    }

    #[test]
    fn seeds_decorrelate_and_repeat() {
        let w = |s: u64| {
            FractalWarp::<_, 2>::new(
                gradient_basis::<2>(Period::NONE),
                Seed(s),
                WarpParams::single(1.0, 1.0),
            )
            .unwrap()
        };
        let (a, a2, b) = (w(1), w(1), w(2));
        let (mut same, mut dot, mut na, mut nb) = (true, 0.0, 0.0, 0.0);
        for q in points2(3000, 40.0) {
            let (da, db) = (a.warp(q) - q, b.warp(q) - q);
            same &= a2.warp(q) == a.warp(q);
            dot += da.x * db.x;
            na += da.x * da.x;
            nb += db.x * db.x;
        }
        assert!(same);
        let r = dot / (na * nb).sqrt();
        assert!(r.abs() < 0.1, "displacement correlation {r}");
    }

    /// The analytic Jacobian (and the warped field's gradient) agree with
    /// central differences, in 2D and 3D, for both modes.
    #[test]
    fn jacobians_match_finite_differences() {
        // f32 noise values: a smaller step would measure their rounding.
        let h = 1e-5;
        for mode in MODES {
            for w in warps2(mode) {
                for q in points2(200, 8.0) {
                    let (_, j) = w.warp_jacobian(q);
                    for c in 0..2 {
                        let e = if c == 0 { DVec2::X } else { DVec2::Y } * h;
                        let fd = (w.warp(q + e) - w.warp(q - e)) / (2.0 * h);
                        for k in 0..2 {
                            assert!(
                                (fd[k] - j[k][c]).abs() < 2e-2 * (1.0 + fd[k].abs()),
                                "{mode:?} {q} d{k}/d{c}: {} vs {}",
                                j[k][c],
                                fd[k]
                            );
                        }
                    }
                }
            }
            let w = FractalWarp::<_, 3>::new(
                perlin::<3>(0),
                Seed(9),
                WarpParams {
                    amplitude: 0.8,
                    ..WarpParams::fractal(mode, 4)
                },
            )
            .unwrap();
            assert!(w.has_analytic_jacobian());
            for q in points3(100, 6.0) {
                let (_, j) = w.warp_jacobian(q);
                for c in 0..3 {
                    let e =
                        DVec3::from_array(std::array::from_fn(|k| if k == c { h } else { 0.0 }));
                    let fd = (w.warp(q + e) - w.warp(q - e)) / (2.0 * h);
                    for k in 0..3 {
                        assert!((fd[k] - j[k][c]).abs() < 2e-2 * (1.0 + fd[k].abs()));
                    }
                }
            }
            let f = WarpedField {
                field: perlin::<3>(0).reseed(Seed(77)),
                warp: w,
            };
            assert!(f.has_analytic_gradient());
            let hf = 1e-4;
            for q in points3(100, 6.0) {
                let g = f.sample_grad64(q);
                for c in 0..3 {
                    let e =
                        DVec3::from_array(std::array::from_fn(|k| if k == c { hf } else { 0.0 }));
                    let fd =
                        (f64::from(f.sample64(q + e)) - f64::from(f.sample64(q - e))) / (2.0 * hf);
                    assert!(
                        (fd - f64::from(g.grad[c])).abs() < 2e-2 * (1.0 + fd.abs()),
                        "{q} {c}: {} vs {fd}",
                        g.grad[c]
                    );
                }
            }
        }
    }

    fn bits2(p: DVec2) -> [u64; 2] {
        [p.x.to_bits(), p.y.to_bits()]
    }

    /// Batches (warp points, Jacobians, the warped field's point, line and
    /// gradient entries) equal the per-point results bit for bit.
    #[test]
    fn batches_equal_per_point_bit_for_bit() {
        let pts = edge_points2();
        for mode in MODES {
            for w in warps2(mode) {
                let mut out = vec![DVec2::ZERO; pts.len()];
                let mut jac = vec![[[0.0; 2]; 2]; pts.len()];
                w.warp_points(&pts, &mut out);
                for (p, o) in pts.iter().zip(&out) {
                    assert_eq!(bits2(w.warp(*p)), bits2(*o), "{p}");
                }
                w.warp_points_jacobian(&pts, &mut out, &mut jac);
                for ((p, o), j) in pts.iter().zip(&out).zip(&jac) {
                    let (q, jj) = w.warp_jacobian(*p);
                    assert_eq!(bits2(q), bits2(*o), "{p}");
                    let b = |m: &Jacobian<2>| m.map(|r| r.map(f64::to_bits));
                    assert_eq!(b(&jj), b(j), "{p}");
                }
                let f = WarpedField {
                    field: perlin::<2>(0).reseed(Seed(5)),
                    warp: w,
                };
                let mut v = vec![0.0f32; pts.len()];
                f.sample_points(&pts, &mut v);
                for (p, v) in pts.iter().zip(&v) {
                    assert_eq!(f.sample64(*p).to_bits(), v.to_bits());
                }
                let mut g = vec![crate::ValueGrad2::default(); pts.len()];
                f.sample_points_grad(&pts, &mut g);
                for (p, g) in pts.iter().zip(&g) {
                    assert_eq!(f.sample_grad64(*p), *g, "{p}");
                }
                let line = crate::Line::new(DVec2::new(-3.1, 0.7), DVec2::new(0.013, 0.002));
                let mut l = vec![0.0f32; 77];
                f.sample_line(&line, &mut l);
                for (i, v) in l.iter().enumerate() {
                    assert_eq!(f.sample64(line.point(i)).to_bits(), v.to_bits());
                }
            }
        }
    }

    /// With a periodic basis, integer frequency and lacunarity, the warp
    /// commutes with the period bit for bit on a dyadic grid, and a
    /// periodic field seen through it is exactly periodic.
    #[test]
    fn periodic_warps_are_exactly_periodic() {
        for mode in MODES {
            let params = WarpParams {
                amplitude: 0.37,
                frequency: 2.0,
                lacunarity: 3.0,
                gain: 0.45,
                ..WarpParams::fractal(mode, 4)
            };
            // Period 3 cells at frequency 2: the warp repeats every 1.5.
            let w =
                FractalWarp::<_, 2>::new(gradient_basis::<2>(Period::splat(3)), Seed(3), params)
                    .unwrap();
            let f = WarpedField {
                field: Perlin::<2>::new(PerlinParams {
                    frequency: 4.0,
                    period: Period::splat(6),
                    ..Default::default()
                })
                .unwrap(),
                warp: w,
            };
            for j in 0..24 {
                for i in 0..24 {
                    let p = DVec2::new((f64::from(i) + 0.5) / 16.0, (f64::from(j) + 0.5) / 16.0);
                    for shift in [DVec2::new(1.5, 0.0), DVec2::new(-3.0, 1.5)] {
                        assert_eq!(bits2(f.warp.warp(p + shift)), bits2(f.warp.warp(p) + shift));
                        assert_eq!(f.sample64(p + shift).to_bits(), f.sample64(p).to_bits());
                        assert_eq!(f.sample_grad64(p + shift), f.sample_grad64(p));
                    }
                }
            }
        }
    }
}
