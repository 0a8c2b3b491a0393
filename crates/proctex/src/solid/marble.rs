//! Marble (lecture 10): layers of a ramp across a plane, bent by turbulence.
//!
//! `D(p)` is the signed distance from an ideal layer plane
//! ([`PlaneDistance`]) and `B` a colour ramp. The lecture's `B(D + Turb)`
//! becomes, with the classic sine veins,
//!
//! ```text
//! r(p) = veins * D(p) + k * Turb(f p)
//! colour(p) = B( |sin(pi r(p))| )
//! ```
//!
//! `|sin(pi r)|` is 0 on the thin vein surfaces `r = integer` (a sharp V, so
//! the veins stay thin) and 1 between them; the ramp maps 0 to a dark vein
//! colour and 1 to white stone.

use super::distance::PlaneDistance;
use super::SolidError;
use crate::color::ramp::{Interpolation, Ramp};
use crate::field::{sample_line_scaled, sample_points_scaled, ColorField, Field, Line};
use crate::fractal::{presets, Fractal};
use crate::noise::perlin::Perlin3;
use crate::param::Range;
use crate::seed::Seed;
use glam::{DVec3, Vec3};

/// Parameters of [`Marble`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarbleParams {
    /// The layer plane.
    pub plane: PlaneDistance,
    /// Veins per domain unit across the plane, `(0, 1e6]`.
    pub veins: f64,
    /// Turbulence strength `k`, in veins, `[0, 64]` (2 - 6 looks natural).
    pub k: f32,
    /// Frequency `f` of the turbulence, `(0, 1e6]`.
    pub frequency: f64,
}

impl Default for MarbleParams {
    /// Layers tilted in the `xy` plane, 1.1 veins per unit, `k = 2`,
    /// turbulence frequency 0.7: the slice `z = 0` over `[0, 4]^2` shows
    /// about five bent veins.
    fn default() -> Self {
        MarbleParams {
            plane: PlaneDistance::new(DVec3::ZERO, DVec3::new(1.0, 0.6, 0.3))
                .expect("valid constants"),
            veins: 1.1,
            k: 2.0,
            frequency: 0.7,
        }
    }
}

impl MarbleParams {
    /// The range of [`MarbleParams::veins`].
    pub const VEINS: Range = Range::open_closed(0.0, 1e6);
    /// The range of [`MarbleParams::k`].
    pub const K: Range = Range::closed(0.0, 64.0);
    /// The range of [`MarbleParams::frequency`].
    pub const FREQUENCY: Range = Range::open_closed(0.0, 1e6);

    /// Checks every parameter against its documented range.
    ///
    /// # Errors
    /// [`SolidError::Range`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), SolidError> {
        Self::VEINS.check("veins", self.veins)?;
        Self::K.check("k", f64::from(self.k))?;
        Self::FREQUENCY.check("frequency", self.frequency)?;
        Ok(())
    }
}

/// The default marble ramp over `|sin|`: dark grey-green veins, a grey halo,
/// white stone (linear RGB).
#[must_use]
pub fn vein_ramp() -> Ramp {
    Ramp::from_srgb8(
        [
            (0.0, [52, 58, 60]),
            (0.08, [110, 116, 118]),
            (0.25, [196, 198, 196]),
            (0.55, [232, 232, 228]),
            (1.0, [246, 245, 240]),
        ],
        Interpolation::Smooth,
    )
    .expect("valid constant stops")
}

/// Marble as a colour field over space (see the [module docs](self)).
///
/// Generic over the turbulence type `N` (any [`Field<DVec3>`], typically a
/// turbulence sum in `[0, 1]`). Output: linear RGB within the ramp's colours.
/// NaN input gives the ramp colour at 0.
#[derive(Clone, Debug)]
pub struct Marble<N> {
    params: MarbleParams,
    turb: N,
    ramp: Ramp,
}

impl<N: Field<DVec3>> Marble<N> {
    /// Marble from its parameters, a turbulence field and a ramp over
    /// `[0, 1]` (e.g. [`vein_ramp`]).
    ///
    /// # Errors
    /// [`SolidError::Range`] naming the first bad parameter.
    pub fn new(params: MarbleParams, turb: N, ramp: Ramp) -> Result<Self, SolidError> {
        params.validate()?;
        Ok(Marble { params, turb, ramp })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &MarbleParams {
        &self.params
    }

    /// The layer coordinate `r(p) = veins * D(p) + k * Turb(f p)`.
    #[must_use]
    pub fn layer_at(&self, p: DVec3) -> f64 {
        if !p.is_finite() {
            return 0.0;
        }
        let m = &self.params;
        m.veins * m.plane.eval(p) + f64::from(m.k) * f64::from(self.turb.sample64(p * m.frequency))
    }

    /// The ramp input `|sin(pi r(p))|` in `[0, 1]` (0 on a vein).
    #[must_use]
    pub fn vein_at(&self, p: DVec3) -> f32 {
        (std::f64::consts::PI * self.layer_at(p)).sin().abs() as f32
    }
}

impl Marble<Fractal<Perlin3>> {
    /// Ready-made marble: [`MarbleParams::default`], [`vein_ramp`] and a
    /// 6-octave Perlin turbulence seeded by `seed`. Shows well on the slice
    /// `z = 0` over `[0, 4]^2`.
    #[must_use]
    pub fn classic(seed: Seed) -> Self {
        Marble::new(
            MarbleParams::default(),
            presets::turbulence3(seed, 6),
            vein_ramp(),
        )
        .expect("valid constant parameters")
    }
}

impl<N: Field<DVec3>> Marble<N> {
    /// The colour for a point and its turbulence value `t = Turb(f p)`:
    /// [`Marble::layer_at`] and [`Marble::vein_at`] with the noise given.
    #[inline]
    fn color_with(&self, p: DVec3, t: f32) -> Vec3 {
        let m = &self.params;
        let r = if p.is_finite() {
            m.veins * m.plane.eval(p) + f64::from(m.k) * f64::from(t)
        } else {
            0.0
        };
        self.ramp
            .eval((std::f64::consts::PI * r).sin().abs() as f32)
    }
}

impl<N: Field<DVec3>> ColorField<DVec3> for Marble<N> {
    fn color(&self, p: DVec3) -> Vec3 {
        self.ramp.eval(self.vein_at(p))
    }
    /// The turbulence of the whole line from the noise's own line at the
    /// marble's frequency (the SIMD kernels for a fractal sum of a kernel
    /// noise); the colours equal [`Marble::color`] bit for bit.
    fn color_line(&self, line: &Line<DVec3>, out: &mut [Vec3]) {
        let mut t = vec![0.0f32; out.len()];
        sample_line_scaled(&self.turb, line, self.params.frequency, &mut t);
        for (i, (o, t)) in out.iter_mut().zip(t).enumerate() {
            *o = self.color_with(line.point(i), t);
        }
    }
    fn color_points(&self, points: &[DVec3], out: &mut [Vec3]) {
        let mut t = vec![0.0f32; out.len().min(points.len())];
        sample_points_scaled(&self.turb, points, self.params.frequency, &mut t);
        for ((o, t), &p) in out.iter_mut().zip(t).zip(points) {
            *o = self.color_with(p, t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fractal::sum::test_field::Sines;

    fn marble(params: MarbleParams) -> Marble<Sines> {
        Marble::new(
            params,
            Sines {
                seed: Seed(1),
                period: 0,
            },
            vein_ramp(),
        )
        .unwrap()
    }

    #[test]
    fn without_turbulence_layers_follow_the_plane() {
        let params = MarbleParams {
            plane: PlaneDistance::new(DVec3::ZERO, DVec3::Y).unwrap(),
            veins: 2.0,
            k: 0.0,
            ..Default::default()
        };
        let m = marble(params);
        // Veins at y = n / 2: the darkest colour.
        for n in -3..3 {
            let y = f64::from(n) * 0.5;
            assert!(m.vein_at(DVec3::new(0.3, y, 0.0)) < 1e-6);
            assert!(m.vein_at(DVec3::new(0.3, y + 0.25, 0.0)) > 0.999);
        }
        // Constant on planes parallel to the layer.
        for k in 0..50 {
            let p = DVec3::new(f64::from(k) * 0.37, 0.123, f64::from(k) * -0.11);
            assert_eq!(m.color(p), m.color(DVec3::new(0.0, 0.123, 0.0)));
        }
    }

    #[test]
    fn turbulence_bends_the_veins_by_k() {
        let params = MarbleParams::default();
        let m = marble(params);
        let t = Sines {
            seed: Seed(1),
            period: 0,
        };
        for k in 0..100 {
            let p = DVec3::new(f64::from(k) * 0.05, (f64::from(k) * 0.3).cos(), 0.0);
            let want = params.veins * params.plane.eval(p)
                + f64::from(params.k)
                    * f64::from(Field::<DVec3>::sample64(&t, p * params.frequency));
            assert!((m.layer_at(p) - want).abs() < 1e-9);
            let v = m.vein_at(p);
            assert!((0.0..=1.0).contains(&v));
        }
    }

    #[test]
    fn marble_colours_are_grey_white_with_dark_veins() {
        let r = vein_ramp();
        let lum = crate::color::luminance;
        assert!(lum(r.eval(0.0)) < 0.06);
        assert!(lum(r.eval(1.0)) > 0.85);
        let m = marble(MarbleParams::default());
        let mut dark = 0;
        let n = 4000;
        for k in 0..n {
            let p = DVec3::new(f64::from(k % 64) / 64.0, f64::from(k / 64) / 64.0, 0.0) * 4.0;
            let c = m.color(p);
            // Near-neutral greys.
            assert!((c.x - c.z).abs() < 0.08, "{c}");
            if lum(c) < 0.3 {
                dark += 1;
            }
        }
        // Veins are thin: a minority of the area, but present.
        assert!(dark > n / 100 && dark < n / 4, "{dark}");
        assert_eq!(m.color(DVec3::NAN), r.eval(0.0));
    }

    /// The batch row (turbulence through the kernels) equals the per-point
    /// colours bit for bit, for the classic (fractal Perlin) marble and the
    /// test field, on rows along x, rotated and zero-step rows, and rows
    /// with huge, non-finite and `-0.0` coordinates.
    #[test]
    fn rows_equal_per_point_colours() {
        let classic = Marble::classic(Seed(7));
        let sines = marble(MarbleParams::default());
        crate::solid::test_rows::assert_rows_equal_points(&[&classic, &sines]);
    }

    #[test]
    fn bad_params_are_named() {
        let d = MarbleParams::default();
        let e = |p| {
            Marble::new(
                p,
                Sines {
                    seed: Seed(1),
                    period: 0,
                },
                vein_ramp(),
            )
            .unwrap_err()
        };
        assert!(matches!(
            e(MarbleParams { veins: -1.0, ..d }),
            SolidError::Range(crate::param::RangeError { name: "veins", .. })
        ));
        assert!(matches!(
            e(MarbleParams { k: f32::NAN, ..d }),
            SolidError::Range(crate::param::RangeError { name: "k", .. })
        ));
        assert!(matches!(
            e(MarbleParams {
                frequency: f64::INFINITY,
                ..d
            }),
            SolidError::Range(crate::param::RangeError {
                name: "frequency",
                ..
            })
        ));
    }
}
