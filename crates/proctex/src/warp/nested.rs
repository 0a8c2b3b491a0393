//! Quilez's nested domain warp, `p + a fbm(p + b fbm(p))`.

use super::fractal::{plus_identity, FractalWarp};
use super::params::NestedParams;
use super::{compose, DomainWarp, Jacobian, WarpError};
use crate::field::{Dim, Dims, Field, Point, PointOf, Reseed};
use crate::seed::Seed;

/// Inigo Quilez's nested warp ("Warp", 2002): `W(p) = p + a V2(p + b
/// V1(p))`, with `V1`, `V2` independent vector fBms (the inner and outer
/// levels, each an independent [`FractalWarp`] of amplitude `b`, `a`;
/// seeds `seed.derive(0x6e65_7374_0001)` and `...0002`). Sampling a field
/// through it gives Quilez's `f(p + a fbm(p + b fbm(p)))`.
///
/// Each coordinate stays within `a` of `p` (a basis in `[-1, 1]`).
/// Jacobian `I + A2(q) (I + A1(p))` with `q = p + b V1(p)`.
///
/// ```
/// use proctex::warp::{gradient_basis, DomainWarp, NestedParams, NestedWarp};
/// use proctex::{Period, Seed};
/// let w = NestedWarp::<_, 2>::new(gradient_basis::<2>(Period::NONE), Seed(3), NestedParams::DEFAULT).unwrap();
/// let p = glam::DVec2::new(0.5, 0.25);
/// assert!((w.warp(p) - p).abs().max_element() <= 1.0);
/// ```
#[derive(Clone, Debug)]
pub struct NestedWarp<N, const D: usize> {
    pub(super) inner: FractalWarp<N, D>,
    pub(super) outer: FractalWarp<N, D>,
    params: NestedParams,
}

impl<N, const D: usize> NestedWarp<N, D>
where
    Dim<D>: Dims,
    N: Field<PointOf<D>> + Reseed,
{
    /// The nested warp over `basis` (built at frequency 1).
    ///
    /// # Errors
    /// [`WarpError::Range`] naming the first parameter out of range (`a`,
    /// `b`, `frequency`, `octaves`, `lacunarity`, `gain`).
    pub fn new(basis: N, seed: Seed, params: NestedParams) -> Result<Self, WarpError> {
        params.validate()?;
        // (`reseed` only copies the basis: every octave and axis reseeds it.)
        let inner = FractalWarp::new(
            basis.reseed(seed),
            seed.derive(0x6e65_7374_0001),
            params.level(params.b),
        )?;
        let outer = FractalWarp::new(basis, seed.derive(0x6e65_7374_0002), params.level(params.a))?;
        Ok(NestedWarp {
            inner,
            outer,
            params,
        })
    }
}

impl<N, const D: usize> NestedWarp<N, D> {
    /// The parameters this warp was built with.
    #[must_use]
    pub fn params(&self) -> &NestedParams {
        &self.params
    }
}

#[inline]
fn arr<const D: usize>(p: PointOf<D>) -> [f64; D]
where
    Dim<D>: Dims,
{
    std::array::from_fn(|k| p.axis(k))
}

impl<N, const D: usize> DomainWarp<D> for NestedWarp<N, D>
where
    Dim<D>: Dims,
    N: Field<PointOf<D>>,
{
    fn warp(&self, p: PointOf<D>) -> PointOf<D> {
        let x = arr(p);
        let mut q = x;
        self.inner.add_sum(&x, &mut q);
        let mut r = x;
        self.outer.add_sum(&q, &mut r);
        Point::from_fn(|k| r[k])
    }

    fn warp_jacobian(&self, p: PointOf<D>) -> (PointOf<D>, Jacobian<D>) {
        let x = arr(p);
        let mut q = x;
        let a1 = self.inner.add_sum_jac(&x, &mut q);
        let mut r = x;
        let a2 = self.outer.add_sum_jac(&q, &mut r);
        let j = plus_identity(compose(&a2, &plus_identity(a1)));
        (Point::from_fn(|k| r[k]), j)
    }

    fn has_analytic_jacobian(&self) -> bool {
        self.inner.has_analytic_jacobian() && self.outer.has_analytic_jacobian()
    }

    fn warp_points(&self, points: &[PointOf<D>], out: &mut [PointOf<D>]) {
        let n = points.len().min(out.len());
        let x: Vec<[f64; D]> = points[..n].iter().map(|&p| arr(p)).collect();
        let mut q = x.clone();
        self.inner.add_sum_points(&x, &mut q);
        let mut r = x;
        self.outer.add_sum_points(&q, &mut r);
        for (o, r) in out.iter_mut().zip(r) {
            *o = Point::from_fn(|k| r[k]);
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
        let mut q = x.clone();
        let mut a1 = vec![[[0.0; D]; D]; n];
        self.inner.add_sum_points_jac(&x, &mut q, &mut a1);
        let mut r = x;
        self.outer.add_sum_points_jac(&q, &mut r, &mut jac[..n]);
        for (j, a1) in jac.iter_mut().zip(&a1) {
            *j = plus_identity(compose(j, &plus_identity(*a1)));
        }
        for (o, r) in out.iter_mut().zip(r) {
            *o = Point::from_fn(|k| r[k]);
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // Jacobian entries indexed by axis
mod tests {
    use super::super::fractal::gradient_basis;
    use super::super::fractal::tests::{edge_points2, perlin, points2, points3};
    use super::*;
    use crate::lattice::Period;
    use crate::warp::{WarpMode, WarpedField};
    use glam::{DVec2, DVec3};

    fn nested2(a: f64, b: f64) -> NestedWarp<crate::noise::Perlin<2>, 2> {
        NestedWarp::new(
            perlin::<2>(0),
            Seed(11),
            NestedParams {
                a,
                b,
                frequency: 1.5,
                octaves: 3,
                ..NestedParams::DEFAULT
            },
        )
        .unwrap()
    }

    #[test]
    fn bad_params_are_named() {
        let e = |p: NestedParams| match NestedWarp::<_, 2>::new(perlin::<2>(0), Seed(0), p) {
            Err(WarpError::Range(r)) => r.name,
            other => panic!("{other:?}"),
        };
        let d = NestedParams::DEFAULT;
        assert_eq!(e(NestedParams { a: -0.5, ..d }), "a");
        assert_eq!(
            e(NestedParams {
                b: f64::INFINITY,
                ..d
            }),
            "b"
        );
        assert_eq!(e(NestedParams { octaves: 0, ..d }), "octaves");
        assert_eq!(e(NestedParams { gain: 2.0, ..d }), "gain");
    }

    /// `p + a V2(p + b V1(p))` with the levels' own independent warps: the
    /// inner point is `V1`'s warp of `p`, the result `p` plus `V2`'s
    /// displacement there.
    #[test]
    fn nested_is_quilez_formula() {
        let w = nested2(0.6, 0.9);
        assert_eq!(w.inner.params().mode, WarpMode::Independent);
        for p in points2(200, 10.0) {
            let q = w.inner.warp(p);
            // V2's displacement at q, added to p: outer.warp(q) - q is
            // exact on these inputs only up to rounding, so compare
            // against the definition through the octave sums.
            let mut r = [p.x, p.y];
            w.outer.add_sum(&[q.x, q.y], &mut r);
            assert_eq!(w.warp(p), DVec2::from_array(r));
            let d = w.outer.warp(q) - q;
            assert!((w.warp(p) - (p + d)).abs().max_element() < 1e-12);
            assert!((w.warp(p) - p).abs().max_element() <= 0.6 + 1e-9);
        }
        // b = 0: the outer level alone, at p.
        let w0 = nested2(0.6, 0.0);
        for p in points2(50, 10.0) {
            assert_eq!(w0.warp(p), w0.outer.warp(p));
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        // f32 noise values: a smaller step would measure their rounding.
        let h = 1e-5;
        let w = nested2(0.6, 0.9);
        for p in points2(200, 6.0) {
            let (_, j) = w.warp_jacobian(p);
            for c in 0..2 {
                let e = if c == 0 { DVec2::X } else { DVec2::Y } * h;
                let fd = (w.warp(p + e) - w.warp(p - e)) / (2.0 * h);
                for k in 0..2 {
                    assert!(
                        (fd[k] - j[k][c]).abs() < 2e-2 * (1.0 + fd[k].abs()),
                        "{p} d{k}/d{c}: {} vs {}",
                        j[k][c],
                        fd[k]
                    );
                }
            }
        }
        let w3 = NestedWarp::<_, 3>::new(perlin::<3>(0), Seed(2), NestedParams::DEFAULT).unwrap();
        for p in points3(100, 5.0) {
            let (_, j) = w3.warp_jacobian(p);
            for c in 0..3 {
                let e = DVec3::from_array(std::array::from_fn(|k| if k == c { h } else { 0.0 }));
                let fd = (w3.warp(p + e) - w3.warp(p - e)) / (2.0 * h);
                for k in 0..3 {
                    assert!((fd[k] - j[k][c]).abs() < 2e-2 * (1.0 + fd[k].abs()));
                }
            }
        }
    }

    #[test]
    fn batches_equal_per_point_bit_for_bit() {
        let w = nested2(0.6, 0.9);
        let pts = edge_points2();
        let mut out = vec![DVec2::ZERO; pts.len()];
        let mut jac = vec![[[0.0; 2]; 2]; pts.len()];
        w.warp_points(&pts, &mut out);
        for (p, o) in pts.iter().zip(&out) {
            let (a, b) = (w.warp(*p), *o);
            assert_eq!(
                [a.x.to_bits(), a.y.to_bits()],
                [b.x.to_bits(), b.y.to_bits()]
            );
        }
        w.warp_points_jacobian(&pts, &mut out, &mut jac);
        for ((p, o), j) in pts.iter().zip(&out).zip(&jac) {
            let (q, jj) = w.warp_jacobian(*p);
            assert_eq!(
                [q.x.to_bits(), q.y.to_bits()],
                [o.x.to_bits(), o.y.to_bits()]
            );
            assert_eq!(
                jj.map(|r| r.map(f64::to_bits)),
                j.map(|r| r.map(f64::to_bits))
            );
        }
    }

    #[test]
    fn periodic_nested_warp_is_exactly_periodic() {
        let w = NestedWarp::<_, 2>::new(
            gradient_basis::<2>(Period::splat(2)),
            Seed(5),
            NestedParams {
                a: 0.8,
                b: 0.55,
                frequency: 2.0,
                ..NestedParams::DEFAULT
            },
        )
        .unwrap();
        let f = WarpedField {
            field: perlin::<2>(1),
            warp: w,
        };
        for j in 0..16 {
            for i in 0..16 {
                let p = DVec2::new((f64::from(i) + 0.5) / 16.0, (f64::from(j) + 0.5) / 16.0);
                for s in [DVec2::new(1.0, 0.0), DVec2::new(-2.0, 3.0)] {
                    assert_eq!(f.sample64(p + s).to_bits(), f.sample64(p).to_bits());
                    assert_eq!(f.sample_grad64(p + s), f.sample_grad64(p));
                }
            }
        }
    }
}
