//! Gabor noise (Lagae, Lefebvre, Drettakis, Dutre 2009): sparse convolution
//! (lecture 8.5) with a Gabor kernel, which gives direct control of the
//! spectrum (lecture 8.2).
//!
//! The kernel is a Gaussian envelope times a cosine,
//! `g(x) = e^(-pi a^2 |x|^2) cos(2 pi F0 <omega, x>)`. Its power spectrum is a
//! pair of Gaussian bumps centred at `+-F0 omega` with standard deviation
//! `a / (2 sqrt(pi)) = 0.282 a` per axis, so:
//! - [`GaborParams::frequency`] `F0` places the spectral peak (cycles per
//!   field unit);
//! - [`GaborParams::bandwidth`] `a` sets the width of the band;
//! - [`GaborOrientation`] either fixes `omega` (anisotropic noise: stripes
//!   along one direction) or draws it per impulse (isotropic noise: a ring of
//!   radius `F0` in the spectrum).
//!
//! # Evaluation
//! The envelope is cut at `|x| = R = sqrt(2) / a`, where it has fallen to
//! `e^(-2 pi) = 0.19 %`, and made C1 there by subtracting its tangent at the
//! cut (the envelope changes by at most 1.4 % of its peak). Cells of side `R`,
//! Poisson impulse counts seeded by `hash(cell, seed)`, the 3x3 neighbourhood
//! with distance culling and the envelope table indexed by `s = |x|^2 / R^2`
//! are shared with [`crate::noise::sparse`], and so is the row cache of
//! impulses (rows equal per-point sampling bit for bit; for isotropic noise
//! it also saves the `sin_cos` of each impulse's direction: 3.7x fewer
//! instructions per sample).
//!
//! # Density, normalisation, range
//! [`GaborParams::density`] is the mean number of impulses per kernel disc
//! (radius `R`). The output is normalised (Campbell's theorem, with the exact
//! integral of `g^2` via a Bessel function) to mean 0 and standard deviation
//! [`SPARSE_STD`] = 1/3 for every parameter set. No tight bound; see
//! [`GaborNoise2::bound`]. Analytic gradient. NaN/infinite input gives 0.

use crate::field::{Field, Line, Reseed, ValueGrad2};
use crate::hash::{hash_cell, CellRng};
use crate::kernel::node;
use crate::lattice::{Cell, Period};
use crate::noise::impulses::{visit, Cached, Impulses};
use crate::noise::sparse::{simpson, KernelTable, Poisson, MAX_DENSITY, SPARSE_STD};
use crate::noise::NoiseError;
use crate::param::Range;
use crate::seed::Seed;
use glam::{DVec2, Vec2};
use std::f64::consts::{PI, TAU};

/// Largest accepted ratio `frequency / bandwidth`.
pub const MAX_FREQUENCY_RATIO: f32 = 100.0;

/// How kernel directions are chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum GaborOrientation {
    /// Every kernel oscillates along the direction at this angle (radians,
    /// counter-clockwise from +x): anisotropic noise whose spectrum is two
    /// bumps at `+-F0 (cos angle, sin angle)`.
    Fixed(f32),
    /// Every impulse draws its own uniform direction: isotropic noise whose
    /// spectrum is a ring of radius `F0`.
    Isotropic,
}

/// Parameters of Gabor noise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaborParams {
    /// Source of randomness. Default `Seed(0)`.
    pub seed: Seed,
    /// Peak frequency `F0` in cycles per field unit. Range
    /// `[0, 100 * bandwidth]`; default 4.
    pub frequency: f32,
    /// Bandwidth `a` (the Gaussian's inverse width) in cycles per field unit;
    /// the spectral bump has standard deviation `0.282 a`. Range `(0, 1e6]`;
    /// default 2.
    pub bandwidth: f32,
    /// Fixed or random-per-impulse direction. Default isotropic.
    pub orientation: GaborOrientation,
    /// Mean impulses per kernel disc of radius `sqrt(2) / bandwidth`. Range
    /// `(0, 300]`; default 16.
    pub density: f32,
    /// Optional period per axis in cells of side [`GaborParams::radius`]
    /// (0 = not periodic). Default none.
    pub period: Period<2>,
}

impl GaborParams {
    /// The defaults ([`Default::default`] returns them), a constant so that
    /// the description format's node specs read them.
    pub const DEFAULT: Self = Self {
        seed: Seed(0),
        frequency: 4.0,
        bandwidth: 2.0,
        orientation: GaborOrientation::Isotropic,
        density: 16.0,
        period: Period::NONE,
    };
}

impl Default for GaborParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl GaborParams {
    /// The range of [`GaborParams::bandwidth`], cycles per unit.
    pub const BANDWIDTH: Range = Range::open_closed(0.0, 1e6);
    /// The range of [`GaborParams::density`], impulses per kernel disc.
    pub const DENSITY: Range = Range::open_closed(0.0, MAX_DENSITY as f64);
    /// The range of a fixed orientation angle, radians.
    pub const ORIENTATION: Range = Range::closed(-1e6, 1e6);

    /// The range of [`GaborParams::frequency`] for this bandwidth: `[0,
    /// 100 * bandwidth]` cycles per unit.
    #[must_use]
    pub fn frequency_range(&self) -> Range {
        Range::closed(0.0, f64::from(MAX_FREQUENCY_RATIO * self.bandwidth))
    }

    /// Checks every parameter.
    ///
    /// # Errors
    /// [`NoiseError::Range`] naming `bandwidth`, `frequency`, `density` or
    /// `orientation`.
    pub fn validate(&self) -> Result<(), NoiseError> {
        Self::BANDWIDTH.check("bandwidth", f64::from(self.bandwidth))?;
        self.frequency_range()
            .check("frequency", f64::from(self.frequency))?;
        Self::DENSITY.check("density", f64::from(self.density))?;
        if let GaborOrientation::Fixed(a) = self.orientation {
            Self::ORIENTATION.check("orientation", f64::from(a))?;
        }
        Ok(())
    }

    /// The kernel's truncation radius `R = sqrt(2) / bandwidth` (field units).
    #[must_use]
    pub fn radius(&self) -> f32 {
        std::f32::consts::SQRT_2 / self.bandwidth
    }
}

/// The truncated, C1-corrected Gaussian envelope as a function of
/// `s = |x|^2 / R^2` and its derivative, normalised to 1 at `s = 0`.
fn envelope(s: f64) -> (f64, f64) {
    let c = TAU;
    let e1 = (-c).exp();
    let k = 1.0 / (1.0 - e1 * (1.0 + c));
    let e = (-c * s).exp();
    (k * (e - e1 + c * e1 * (s - 1.0)), k * (-c * e + c * e1))
}

/// Bessel function of the first kind, order 0 (power series below 20,
/// Hankel's asymptotic expansion above; absolute error below 1e-8).
pub(crate) fn bessel_j0(x: f64) -> f64 {
    let x = x.abs();
    if x < 20.0 {
        let q = x * x / 4.0;
        let mut term = 1.0;
        let mut sum = 1.0;
        for k in 1..80 {
            term *= -q / (k * k) as f64;
            sum += term;
            if term.abs() < 1e-17 {
                break;
            }
        }
        sum
    } else {
        let y = 1.0 / (x * x);
        let p = 1.0 - 9.0 / 128.0 * y + 3675.0 / 32768.0 * y * y;
        let q = (-1.0 / 8.0 + 75.0 / 1024.0 * y - 59535.0 / 262_144.0 * y * y) / x;
        let t = x - PI / 4.0;
        (2.0 / (PI * x)).sqrt() * (p * t.cos() - q * t.sin())
    }
}

/// Isotropic or anisotropic Gabor noise over the plane.
///
/// Output: mean 0, standard deviation 1/3; analytic gradient. See the
/// [module docs](self).
///
/// ```
/// use proctex::noise::gabor::{GaborNoise2, GaborOrientation, GaborParams};
/// use proctex::{Field, Seed};
/// let p = GaborParams {
///     orientation: GaborOrientation::Fixed(0.5),
///     seed: Seed(3),
///     ..GaborParams::default()
/// };
/// let n = GaborNoise2::new(p).unwrap();
/// assert!(n.sample(glam::Vec2::new(0.1, 0.2)).abs() < n.bound());
/// ```
#[derive(Clone, Debug)]
pub struct GaborNoise2 {
    params: GaborParams,
    seed32: u32,
    inv_radius: f64,
    /// `2 pi F0 R`: the phase advance per cell unit.
    k_f: f32,
    /// Fixed direction (unused when isotropic).
    omega: Vec2,
    norm: f32,
    poisson: Poisson,
    table: KernelTable,
}

impl GaborNoise2 {
    /// A non-periodic Gabor noise.
    ///
    /// # Errors
    /// [`NoiseError::Range`] when a parameter is out of range.
    pub fn new(params: GaborParams) -> Result<Self, NoiseError> {
        params.validate()?;
        let radius = params.radius() as f64;
        let k_f = TAU * params.frequency as f64 * radius;
        let lambda = params.density as f64 / PI;
        // integral over the unit disc of env(r^2)^2 cos^2(k_f r cos phi):
        // the angular integral is pi (1 + J0(2 k_f r)).
        let energy = simpson(
            |r| {
                let e = envelope(r * r).0;
                PI * r * e * e * (1.0 + bessel_j0(2.0 * k_f * r))
            },
            0.0,
            1.0,
            8192,
        );
        let variance = lambda / 3.0 * energy;
        let omega = match params.orientation {
            GaborOrientation::Fixed(a) => Vec2::new(a.cos(), a.sin()),
            GaborOrientation::Isotropic => Vec2::X,
        };
        Ok(GaborNoise2 {
            params,
            seed32: params.seed.hash32(),
            inv_radius: 1.0 / radius,
            k_f: k_f as f32,
            omega,
            norm: (SPARSE_STD as f64 / variance.sqrt()) as f32,
            poisson: Poisson::new(lambda),
            table: KernelTable::new(envelope),
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &GaborParams {
        &self.params
    }

    /// A hard (loose) bound on `|value|`.
    #[must_use]
    pub fn bound(&self) -> f32 {
        self.norm * self.poisson.max_count() as f32 * 9.0
    }

    /// The value and gradient in cell units (zero gradient unless `GRAD`),
    /// with the impulses `[x, y, a, omega_x, omega_y]` from `src`.
    #[inline(always)]
    fn eval_with<const GRAD: bool>(
        &self,
        p: DVec2,
        src: &mut impl Impulses<[i32; 2], 5>,
    ) -> (f32, Vec2) {
        if !p.is_finite() {
            return (0.0, Vec2::ZERO);
        }
        let c = Cell::from_f64((p * self.inv_radius).to_array());
        let mut v = 0.0f32;
        let mut g = Vec2::ZERO;
        visit(c, src, |[dx, dy], s, &[_, _, a, wx, wy]| {
            let (omega, d) = (Vec2::new(wx, wy), Vec2::new(dx, dy));
            if GRAD {
                let (e, de) = self.table.lookup(s);
                let (sn, cs) = (self.k_f * omega.dot(d)).sin_cos();
                v += a * e * cs;
                g += a * ((2.0 * de * cs) * d - (e * sn * self.k_f) * omega);
            } else {
                // `sin_cos` is `(sin, cos)`: the same bits.
                let e = self.table.lookup_value(s);
                v += a * e * (self.k_f * omega.dot(d)).cos();
            }
        });
        (v * self.norm, g * self.norm)
    }

    fn draw(&self) -> Draw<'_> {
        Draw { noise: self }
    }

    fn eval(&self, p: DVec2) -> (f32, Vec2) {
        self.eval_with::<true>(p, &mut self.draw())
    }

    /// `out[i] = value at point(i)`, the impulses cached along the row
    /// (bit-identical to [`Field::<DVec2>::sample64`]). Unlike sparse convolution
    /// it does not gather a [`crate::noise::impulses::Block`]: its cost is
    /// the `cos` per hit, and the gathered form measured 10% more
    /// instructions.
    fn fill_points(&self, point: impl Fn(usize) -> DVec2, out: &mut [f32]) {
        let mut src = Cached::new(self.draw());
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.eval_with::<false>(point(i), &mut src).0;
        }
    }

    /// Values and gradients at `point(i)`, the impulses cached along the
    /// points.
    fn fill_points_grad(&self, point: impl Fn(usize) -> DVec2, out: &mut [ValueGrad2]) {
        let mut src = Cached::new(self.draw());
        for (i, o) in out.iter_mut().enumerate() {
            let (v, g) = self.eval_with::<true>(point(i), &mut src);
            *o = ValueGrad2::new(v, g * self.inv_radius as f32);
        }
    }
}

/// Draws the impulses `[x, y, a, omega_x, omega_y]` of a cell.
struct Draw<'a> {
    noise: &'a GaborNoise2,
}

impl Impulses<[i32; 2], 5> for Draw<'_> {
    #[inline(always)]
    fn each(&mut self, cell: [i32; 2], mut f: impl FnMut(&[f32; 5])) {
        let n = self.noise;
        let isotropic = matches!(n.params.orientation, GaborOrientation::Isotropic);
        let cell = node(&n.params.period, cell, [0; 2]);
        let mut rng = CellRng::new(hash_cell(n.seed32, cell));
        let count = n.poisson.sample(rng.next_u32());
        for _ in 0..count {
            let x = rng.next_unit();
            let y = rng.next_unit();
            let a = rng.next_signed();
            let omega = if isotropic {
                let (s, c) = (std::f32::consts::TAU * rng.next_unit()).sin_cos();
                Vec2::new(c, s)
            } else {
                n.omega
            };
            f(&[x, y, a, omega.x, omega.y]);
        }
    }
    fn max_count(&self) -> usize {
        self.noise.poisson.max_count() as usize
    }
}

impl Field<DVec2> for GaborNoise2 {
    fn sample(&self, p: Vec2) -> f32 {
        self.eval(p.as_dvec2()).0
    }
    fn sample64(&self, p: DVec2) -> f32 {
        self.eval(p).0
    }
    fn sample_grad(&self, p: Vec2) -> ValueGrad2 {
        self.sample_grad64(p.as_dvec2())
    }
    fn sample_grad64(&self, p: DVec2) -> ValueGrad2 {
        let (v, g) = self.eval(p);
        ValueGrad2::new(v, g * self.inv_radius as f32)
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
    fn sample_line(&self, line: &Line<DVec2>, out: &mut [f32]) {
        self.fill_points(|i| line.point(i), out);
    }
    fn sample_line_grad(&self, line: &Line<DVec2>, out: &mut [ValueGrad2]) {
        self.fill_points_grad(|i| line.point(i), out);
    }
    fn sample_points(&self, points: &[DVec2], out: &mut [f32]) {
        let n = out.len().min(points.len());
        self.fill_points(|i| points[i], &mut out[..n]);
    }
    fn sample_points_grad(&self, points: &[DVec2], out: &mut [ValueGrad2]) {
        let n = out.len().min(points.len());
        self.fill_points_grad(|i| points[i], &mut out[..n]);
    }
}

impl Reseed for GaborNoise2 {
    fn reseed(&self, seed: Seed) -> Self {
        let mut n = self.clone();
        n.params.seed = seed;
        n.seed32 = seed.hash32();
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_equal_per_point_sampling_bit_for_bit() {
        for orientation in [GaborOrientation::Isotropic, GaborOrientation::Fixed(0.7)] {
            for period in [Period::NONE, Period([4, 2])] {
                let n = GaborNoise2::new(GaborParams {
                    seed: Seed(3),
                    orientation,
                    period,
                    ..GaborParams::default()
                })
                .unwrap();
                for (x0, dx, y) in crate::noise::sparse::tests::row_cases() {
                    let o = DVec2::new(x0, y);
                    let pt = |i: usize| DVec2::new(x0 + i as f64 * dx, y);
                    let mut row = vec![0.0; 100];
                    n.sample_line(&Line::along_x(o, dx), &mut row);
                    let mut aff = vec![0.0; 100];
                    let (k, off) = (2.3, DVec2::new(0.25, -5.0));
                    n.sample_line(&Line::along_x(o, dx).then_affine(k, off).unwrap(), &mut aff);
                    let mut grad = vec![ValueGrad2::constant(0.0); 100];
                    n.sample_line_grad(&Line::along_x(o, dx), &mut grad);
                    for i in 0..100 {
                        assert_eq!(
                            row[i].to_bits(),
                            n.sample64(pt(i)).to_bits(),
                            "{x0} {dx} {i}"
                        );
                        assert_eq!(aff[i].to_bits(), n.sample64(pt(i) * k + off).to_bits());
                        let g = n.sample_grad64(pt(i));
                        assert_eq!(grad[i].value.to_bits(), g.value.to_bits());
                        assert_eq!(grad[i].grad.x.to_bits(), g.grad.x.to_bits());
                        assert_eq!(grad[i].grad.y.to_bits(), g.grad.y.to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn bessel_j0_matches_its_integral() {
        for x in [
            0.0,
            0.5,
            1.0,
            2.404_825_557_695_773,
            5.0,
            12.0,
            19.9,
            20.1,
            35.0,
            300.0,
        ] {
            // J0(x) = (1/pi) integral_0^pi cos(x sin t) dt (trapezoid is
            // spectrally accurate for this periodic integrand).
            let n = 4000;
            let num: f64 = (0..n)
                .map(|i| (x * (PI * (i as f64 + 0.5) / n as f64).sin()).cos())
                .sum::<f64>()
                / n as f64;
            assert!(
                (bessel_j0(x) - num).abs() < 1e-8,
                "J0({x}) = {} vs {num}",
                bessel_j0(x)
            );
        }
    }

    #[test]
    fn envelope_is_c1_at_the_cut() {
        let (e0, _) = envelope(0.0);
        assert!((e0 - 1.0).abs() < 1e-12);
        let (e1, d1) = envelope(1.0);
        assert!(e1.abs() < 1e-12 && d1.abs() < 1e-12);
        // Within 1.5 % of the pure Gaussian e^(-2 pi s).
        for i in 0..=100 {
            let s = i as f64 / 100.0;
            assert!((envelope(s).0 - (-TAU * s).exp()).abs() < 0.015);
        }
    }

    fn variance(n: &GaborNoise2, spacing: f64) -> f64 {
        let (mut s, mut s2) = (0.0, 0.0);
        let side = 140;
        for j in 0..side {
            for i in 0..side {
                let v = n.sample64(DVec2::new(
                    i as f64 * spacing + 0.1,
                    j as f64 * spacing + 0.3,
                )) as f64;
                s += v;
                s2 += v * v;
            }
        }
        let m = (side * side) as f64;
        s2 / m - (s / m).powi(2)
    }

    #[test]
    fn variance_is_normalised() {
        let target = (SPARSE_STD * SPARSE_STD) as f64;
        for (frequency, bandwidth, orientation, density) in [
            (4.0, 2.0, GaborOrientation::Isotropic, 16.0),
            (0.0, 1.0, GaborOrientation::Isotropic, 4.0),
            (8.0, 1.0, GaborOrientation::Fixed(0.3), 30.0),
            (1.0, 1.0, GaborOrientation::Fixed(1.0), 8.0),
        ] {
            let n = GaborNoise2::new(GaborParams {
                frequency,
                bandwidth,
                orientation,
                density,
                seed: Seed(21),
                ..GaborParams::default()
            })
            .unwrap();
            let v = variance(&n, 2.2 * n.params().radius() as f64);
            assert!(
                (v / target - 1.0).abs() < 0.08,
                "F0 {frequency} a {bandwidth}: {v}"
            );
        }
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let h = 1e-4;
        for orientation in [GaborOrientation::Isotropic, GaborOrientation::Fixed(0.7)] {
            let n = GaborNoise2::new(GaborParams {
                orientation,
                seed: Seed(5),
                ..GaborParams::default()
            })
            .unwrap();
            for i in 0..300 {
                let p = DVec2::new(i as f64 * 0.0137 - 1.0, i as f64 * 0.0071 + 3.0);
                let g = n.sample_grad64(p);
                let fx = (n.sample64(p + DVec2::X * h) - n.sample64(p - DVec2::X * h)) as f64
                    / (2.0 * h);
                let fy = (n.sample64(p + DVec2::Y * h) - n.sample64(p - DVec2::Y * h)) as f64
                    / (2.0 * h);
                let scale = 1.0 + g.grad.length() as f64;
                assert!(
                    (g.grad.x as f64 - fx).abs() < 2e-2 * scale,
                    "{p}: {g:?} vs {fx}"
                );
                assert!(
                    (g.grad.y as f64 - fy).abs() < 2e-2 * scale,
                    "{p}: {g:?} vs {fy}"
                );
            }
        }
    }

    #[test]
    fn periodic_variant_tiles_exactly() {
        let params = GaborParams {
            bandwidth: std::f32::consts::SQRT_2,
            seed: Seed(9),
            period: Period([4, 6]),
            ..GaborParams::default()
        };
        // R = sqrt(2) / sqrt(2) = 1 exactly, so the period is 4 x 6 field units.
        let n = GaborNoise2::new(params).unwrap();
        assert_eq!(n.inv_radius, 1.0);
        for i in 0..300 {
            let p = DVec2::new((i % 20) as f64 * 0.25, (i / 20) as f64 * 0.25);
            let a = n.sample_grad64(p);
            let b = n.sample_grad64(p + DVec2::new(4.0, -6.0));
            assert_eq!(a.value.to_bits(), b.value.to_bits());
            assert_eq!(a.grad, b.grad);
        }
    }

    #[test]
    fn bad_parameters_are_rejected_with_their_name() {
        let d = GaborParams::default();
        for (p, name) in [
            (
                GaborParams {
                    bandwidth: 0.0,
                    ..d
                },
                "bandwidth",
            ),
            (
                GaborParams {
                    bandwidth: f32::NAN,
                    ..d
                },
                "bandwidth",
            ),
            (
                GaborParams {
                    frequency: -1.0,
                    ..d
                },
                "frequency",
            ),
            (
                GaborParams {
                    frequency: 201.0,
                    bandwidth: 2.0,
                    ..d
                },
                "frequency",
            ),
            (GaborParams { density: 0.0, ..d }, "density"),
            (
                GaborParams {
                    orientation: GaborOrientation::Fixed(f32::NAN),
                    ..d
                },
                "orientation",
            ),
        ] {
            let e = GaborNoise2::new(p).unwrap_err();
            assert!(e.to_string().contains(&format!("`{name}`")), "{e}");
        }
        assert_eq!(
            GaborNoise2::new(d)
                .unwrap()
                .sample64(DVec2::new(f64::NAN, 0.0)),
            0.0
        );
    }
}
