//! Wood (lecture 9): rings around a trunk axis, perturbed by noise.
//!
//! `D(p)` is the distance of `p` from the ideal trunk axis
//! ([`AxisDistance`]) and `B` a periodic ring ramp. The lecture gives
//! `B(D + Noise)` and the refined `B(D (1 + Noise1) + Noise2)`; [`Wood`]
//! evaluates the parameterised form
//!
//! ```text
//! r(p) = rings * D(p) * (1 + k1 * Noise1(f1 p)) + k2 * Noise2(f2 p)
//! colour(p) = B(r(p) mod 1) * (1 - grain * g(p))
//! ```
//!
//! With `k1 = 0` this is the lecture's first form (`B(D + Noise)` with the
//! noise in ring units). `Noise1` stretches rings unevenly (wide and narrow
//! years), `Noise2` wobbles them. `g(p)` is an optional fine *grain*: a noise
//! stretched along the trunk axis (long thin fibres), remapped to `[0, 1]`
//! and sharpened, that darkens the colour a little.

use super::distance::AxisDistance;
use super::SolidError;
use crate::color::ramp::{Interpolation, Ramp};
use crate::field::{sample_line_scaled, ColorField, Field, Line};
use crate::fractal::{presets, Fractal};
use crate::noise::perlin::Perlin3;
use crate::param::Range;
use crate::seed::Seed;
use glam::{DVec3, Vec3};

/// Parameters of [`Wood`]. Units: domain units unless stated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WoodParams {
    /// The trunk axis.
    pub axis: AxisDistance,
    /// Rings per domain unit of distance from the axis, `(0, 1e6]`.
    pub rings: f64,
    /// `k1`: relative ring-width distortion, `[0, 4]` (0.1 - 0.4 looks natural).
    pub k1: f32,
    /// Frequency `f1` of `Noise1`, `(0, 1e6]`.
    pub f1: f64,
    /// `k2`: additive ring wobble, in rings, `[0, 16]` (0.3 - 1.5).
    pub k2: f32,
    /// Frequency `f2` of `Noise2`, `(0, 1e6]`.
    pub f2: f64,
    /// Grain darkening, `[0, 1]` (0 = no grain).
    pub grain: f32,
    /// Grain frequency across the fibres, `(0, 1e6]`.
    pub grain_frequency: f64,
    /// How much longer than wide the fibres are, `[1, 1e3]`.
    pub grain_stretch: f64,
}

impl Default for WoodParams {
    /// A trunk along `y`, tilted 14 degrees out of the `z = 0` plane, passing
    /// 0.35 units behind it at `x = 0.5`: the slice `z = 0` over `[0, 1]^2`
    /// shows a flat-sawn board with cathedral arches. 12 rings per unit,
    /// `k1 = 0.3` (f1 = 1), `k2 = 0.15` (f2 = 3), grain 0.25.
    fn default() -> Self {
        WoodParams {
            axis: AxisDistance::new(DVec3::new(0.5, 0.0, -0.35), DVec3::new(0.0, 1.0, 0.25))
                .expect("valid constants"),
            rings: 12.0,
            k1: 0.3,
            f1: 1.0,
            k2: 0.15,
            f2: 3.0,
            grain: 0.25,
            grain_frequency: 40.0,
            grain_stretch: 25.0,
        }
    }
}

impl WoodParams {
    /// The range of [`WoodParams::rings`].
    pub const RINGS: Range = Range::open_closed(0.0, 1e6);
    /// The range of [`WoodParams::k1`].
    pub const K1: Range = Range::closed(0.0, 4.0);
    /// The range of [`WoodParams::k2`].
    pub const K2: Range = Range::closed(0.0, 16.0);
    /// The range of the frequencies `f1`, `f2` and `grain_frequency`.
    pub const FREQUENCY: Range = Range::open_closed(0.0, 1e6);
    /// The range of [`WoodParams::grain`].
    pub const GRAIN: Range = Range::closed(0.0, 1.0);
    /// The range of [`WoodParams::grain_stretch`].
    pub const GRAIN_STRETCH: Range = Range::closed(1.0, 1e3);

    /// Checks every parameter against its documented range.
    ///
    /// # Errors
    /// [`SolidError::Range`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), SolidError> {
        Self::RINGS.check("rings", self.rings)?;
        Self::K1.check("k1", f64::from(self.k1))?;
        Self::FREQUENCY.check("f1", self.f1)?;
        Self::K2.check("k2", f64::from(self.k2))?;
        Self::FREQUENCY.check("f2", self.f2)?;
        Self::GRAIN.check("grain", f64::from(self.grain))?;
        Self::FREQUENCY.check("grain_frequency", self.grain_frequency)?;
        Self::GRAIN_STRETCH.check("grain_stretch", self.grain_stretch)?;
        Ok(())
    }
}

/// The default periodic ring ramp: pale earlywood darkening through the
/// year into a narrow dark latewood band, then a sharp return (linear RGB).
#[must_use]
pub fn ring_ramp() -> Ramp {
    Ramp::from_srgb8(
        [
            (0.0, [230, 184, 130]),
            (0.55, [219, 168, 112]),
            (0.76, [200, 145, 90]),
            (0.86, [156, 100, 56]),
            (0.92, [146, 92, 50]),
            (1.0, [230, 184, 130]),
        ],
        Interpolation::Linear,
    )
    .and_then(Ramp::into_periodic)
    .expect("valid constant stops")
}

/// Wood as a colour field over space (see the [module docs](self)).
///
/// Generic over the noise type `N` (any [`Field<DVec3>`], typically in `[-1, 1]`:
/// a noise or a fractal sum). Output: linear RGB within the ramp's colours,
/// darkened by at most `grain`. NaN input gives the ramp colour at 0.
#[derive(Clone, Debug)]
pub struct Wood<N> {
    params: WoodParams,
    noise1: N,
    noise2: N,
    grain: N,
    ramp: Ramp,
}

impl<N: Field<DVec3>> Wood<N> {
    /// Wood from its parameters, three noises (`Noise1`, `Noise2`, the grain
    /// noise; give them different seeds) and a ring ramp (make it periodic,
    /// e.g. [`ring_ramp`], for repeating rings).
    ///
    /// # Errors
    /// [`SolidError::Range`] naming the first bad parameter.
    pub fn new(
        params: WoodParams,
        noise1: N,
        noise2: N,
        grain: N,
        ramp: Ramp,
    ) -> Result<Self, SolidError> {
        params.validate()?;
        Ok(Wood {
            params,
            noise1,
            noise2,
            grain,
            ramp,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &WoodParams {
        &self.params
    }

    /// The ring coordinate `r(p)` (in rings; the ramp sees `r mod 1`).
    #[must_use]
    pub fn rings_at(&self, p: DVec3) -> f32 {
        self.rings_with(
            p,
            self.noise1.sample64(p * self.params.f1),
            self.noise2.sample64(p * self.params.f2),
        )
    }

    /// `r(p)` for given `Noise1(f1 p)` and `Noise2(f2 p)` values.
    #[inline]
    fn rings_with(&self, p: DVec3, n1: f32, n2: f32) -> f32 {
        if !p.is_finite() {
            return 0.0;
        }
        let w = &self.params;
        let d = w.axis.eval(p).0;
        let (n1, n2) = (f64::from(n1), f64::from(n2));
        (w.rings * d * (1.0 + f64::from(w.k1) * n1) + f64::from(w.k2) * n2) as f32
    }

    /// The grain term `g(p)` in `[0, 1]` (1 = darkest fibre).
    #[must_use]
    pub fn grain_at(&self, p: DVec3) -> f32 {
        if self.params.grain == 0.0 || !p.is_finite() {
            return 0.0;
        }
        Self::grain_shape(self.grain.sample64(self.grain_point(p)))
    }

    /// Where the grain noise is sampled for `p`: across the fibres at
    /// `grain_frequency`, along them `grain_stretch` times slower.
    #[inline]
    fn grain_point(&self, p: DVec3) -> DVec3 {
        let w = &self.params;
        let q = p - w.axis.point();
        let dir = w.axis.direction();
        let along = q.dot(dir);
        let across = q - dir * along;
        (across + dir * (along / w.grain_stretch)) * w.grain_frequency
    }

    /// The grain noise value to `g`: only the upper part of the noise
    /// counts (sparse dark fibres), sharpened.
    #[inline]
    fn grain_shape(g: f32) -> f32 {
        let t = ((g - 0.1) / 0.4).clamp(0.0, 1.0);
        t * t
    }
}

impl Wood<Fractal<Perlin3>> {
    /// Ready-made wood: [`WoodParams::default`], [`ring_ramp`], `Noise1` and
    /// `Noise2` 3-octave Perlin fBm, a 2-octave grain; seeds derived from
    /// `seed`. Shows well on the slice `z = 0` over `[0, 1]^2` (a flat-sawn
    /// board with cathedral arches).
    #[must_use]
    pub fn classic(seed: Seed) -> Self {
        let fbm = |salt: u64, octaves: u32| presets::fbm3(seed.derive(salt), octaves);
        Wood::new(
            WoodParams::default(),
            fbm(1, 3),
            fbm(2, 3),
            fbm(3, 2),
            ring_ramp(),
        )
        .expect("valid constant parameters")
    }
}

impl<N: Field<DVec3>> ColorField<DVec3> for Wood<N> {
    fn color(&self, p: DVec3) -> Vec3 {
        let c = self.ramp.eval(self.rings_at(p));
        c * (1.0 - self.params.grain * self.grain_at(p))
    }
    /// `Noise1` and `Noise2` of the whole line come from the noises' own
    /// lines at their frequencies (SIMD kernels for fractal sums of kernel
    /// noises); the grain's points are no line the kernels take, so the
    /// line's grain points go to the grain noise's point batch. Equals
    /// [`Wood::color`] bit for bit.
    fn color_line(&self, line: &Line<DVec3>, out: &mut [Vec3]) {
        let n = out.len();
        let mut buf = vec![0.0f32; 3 * n];
        let (n1, rest) = buf.split_at_mut(n);
        let (n2, g) = rest.split_at_mut(n);
        sample_line_scaled(&self.noise1, line, self.params.f1, n1);
        sample_line_scaled(&self.noise2, line, self.params.f2, n2);
        let grain = self.params.grain != 0.0;
        if grain {
            let pts: Vec<DVec3> = (0..n).map(|i| self.grain_point(line.point(i))).collect();
            self.grain.sample_points(&pts, g);
        }
        for (i, o) in out.iter_mut().enumerate() {
            let p = line.point(i);
            let c = self.ramp.eval(self.rings_with(p, n1[i], n2[i]));
            let t = if grain && p.is_finite() {
                Self::grain_shape(g[i])
            } else {
                0.0
            };
            *o = c * (1.0 - self.params.grain * t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fractal::sum::test_field::Sines;

    fn wood(params: WoodParams) -> Wood<Sines> {
        let n = |s| Sines {
            seed: Seed(s),
            period: 0,
        };
        Wood::new(params, n(1), n(2), n(3), ring_ramp()).unwrap()
    }

    #[test]
    fn noiseless_rings_repeat_with_the_ring_spacing() {
        let params = WoodParams {
            axis: AxisDistance::new(DVec3::ZERO, DVec3::Z).unwrap(),
            rings: 4.0,
            k1: 0.0,
            k2: 0.0,
            grain: 0.0,
            ..Default::default()
        };
        let w = wood(params);
        // On the axis: the ramp at 0.
        assert_eq!(w.color(DVec3::new(0.0, 0.0, 3.0)), ring_ramp().eval(0.0));
        for k in 0..50 {
            let r = 0.05 + 0.013 * f64::from(k);
            let a = w.color(DVec3::new(r, 0.0, 0.0));
            // One ring further out, and around the axis, and along it.
            let b = w.color(DVec3::new(0.0, r + 0.25, 7.0));
            assert!((a - b).abs().max_element() < 1e-4, "{r}");
        }
    }

    #[test]
    fn refined_form_is_the_documented_formula() {
        let p0 = WoodParams::default();
        let w = wood(p0);
        let n = |s| Sines {
            seed: Seed(s),
            period: 0,
        };
        for k in 0..100 {
            let p = DVec3::new(f64::from(k) * 0.031, (f64::from(k) * 0.7).sin(), 0.2);
            let d = p0.axis.eval(p).0;
            let want = p0.rings
                * d
                * (1.0 + f64::from(p0.k1) * f64::from(Field::<DVec3>::sample64(&n(1), p * p0.f1)))
                + f64::from(p0.k2) * f64::from(Field::<DVec3>::sample64(&n(2), p * p0.f2));
            assert!((f64::from(w.rings_at(p)) - want).abs() < 1e-4);
        }
    }

    #[test]
    fn looks_like_wood_colours() {
        let w = wood(WoodParams::default());
        for k in 0..500 {
            let p = DVec3::new(f64::from(k % 23) / 23.0, f64::from(k / 23) / 22.0, 0.0);
            let c = w.color(p);
            // Warm browns: red > green > blue, never black or white.
            assert!(c.x > c.y && c.y > c.z, "{c}");
            assert!(c.x > 0.1 && c.x < 0.85, "{c}");
        }
        assert!(w.color(DVec3::NAN).is_finite());
    }

    /// The batch row equals the per-point colours bit for bit (classic
    /// fractal-Perlin wood and the test field; rows as for marble).
    #[test]
    fn rows_equal_per_point_colours() {
        let classic = Wood::classic(Seed(3));
        let sines = wood(WoodParams::default());
        crate::solid::test_rows::assert_rows_equal_points(&[&classic, &sines]);
    }

    #[test]
    fn bad_params_are_named() {
        let e = |p: WoodParams| {
            let n = |s| Sines {
                seed: Seed(s),
                period: 0,
            };
            Wood::new(p, n(1), n(2), n(3), ring_ramp()).unwrap_err()
        };
        let d = WoodParams::default();
        assert!(matches!(
            e(WoodParams { rings: 0.0, ..d }),
            SolidError::Range(crate::param::RangeError { name: "rings", .. })
        ));
        assert!(matches!(
            e(WoodParams { k1: -1.0, ..d }),
            SolidError::Range(crate::param::RangeError { name: "k1", .. })
        ));
        assert!(matches!(
            e(WoodParams {
                grain: f32::NAN,
                ..d
            }),
            SolidError::Range(crate::param::RangeError { name: "grain", .. })
        ));
        assert!(matches!(
            e(WoodParams {
                grain_stretch: 0.5,
                ..d
            }),
            SolidError::Range(crate::param::RangeError {
                name: "grain_stretch",
                ..
            })
        ));
    }
}
