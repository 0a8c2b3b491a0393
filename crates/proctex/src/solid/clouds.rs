//! Clouds (lecture 8.7: "turbulence: fog, clouds"): a fractal sum mapped
//! through a sky ramp.
//!
//! The noise value `n(f p)` (typically fBm) becomes a cloud density with a
//! soft threshold,
//!
//! ```text
//! density = smoothstep(threshold, threshold + softness, n(f p))
//! colour  = B(density)
//! ```
//!
//! so `threshold` sets the coverage (lower = more cloud) and `softness` how
//! wispy the edges are; `B` runs from sky blue (density 0) to white.

use super::SolidError;
use crate::color::ramp::{Interpolation, Ramp};
use crate::field::{sample_line_scaled, sample_points_scaled, ColorField, Field, Line, Point};
use crate::fractal::{presets, Fractal, FractalParams};
use crate::noise::perlin::Perlin2;
use crate::param::Range;
use crate::seed::Seed;
use glam::Vec3;

/// Parameters of [`Clouds`] (in the units of the noise's value).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CloudParams {
    /// Noise value where clouds begin, finite (about `-0.1` for a Perlin
    /// fBm in `[-1, 1]`: roughly half cover).
    pub threshold: f32,
    /// Width of the soft edge, `(0, 16]`.
    pub softness: f32,
    /// Frequency applied to the point before sampling, `(0, 1e6]`.
    pub frequency: f64,
}

impl CloudParams {
    /// The defaults ([`Default::default`] returns them), a constant so that
    /// the description format's node specs read them.
    pub const DEFAULT: Self = Self {
        threshold: -0.05,
        softness: 0.45,
        frequency: 1.0,
    };
}

impl Default for CloudParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl CloudParams {
    /// The range of [`CloudParams::softness`].
    pub const SOFTNESS: Range = Range::open_closed(0.0, 16.0);
    /// The range of [`CloudParams::frequency`].
    pub const FREQUENCY: Range = Range::open_closed(0.0, 1e6);

    /// Checks every parameter against its documented range.
    ///
    /// # Errors
    /// [`SolidError::Range`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), SolidError> {
        Range::finite().check("threshold", f64::from(self.threshold))?;
        Self::SOFTNESS.check("softness", f64::from(self.softness))?;
        Self::FREQUENCY.check("frequency", self.frequency)?;
        Ok(())
    }
}

/// The default sky ramp over density: deep sky blue, a pale haze, grey-white
/// cloud bodies, white tops (linear RGB).
#[must_use]
pub fn sky_ramp() -> Ramp {
    Ramp::from_srgb8(
        [
            (0.0, [58, 116, 200]),
            (0.35, [150, 185, 228]),
            (0.7, [228, 234, 242]),
            (1.0, [255, 255, 255]),
        ],
        Interpolation::Smooth,
    )
    .expect("valid constant stops")
}

/// Clouds over the plane (`N: Field<DVec2>`) or in space (`N: Field<DVec3>`).
///
/// Output: linear RGB within the ramp's colours. NaN input gives the noise's
/// NaN value mapped like any other.
#[derive(Clone, Debug)]
pub struct Clouds<N> {
    params: CloudParams,
    noise: N,
    ramp: Ramp,
}

impl<N> Clouds<N> {
    /// Clouds from a noise (e.g. an fBm), parameters and a ramp over
    /// density `[0, 1]` (e.g. [`sky_ramp`]).
    ///
    /// # Errors
    /// [`SolidError::Range`] naming the first bad parameter.
    pub fn new(params: CloudParams, noise: N, ramp: Ramp) -> Result<Self, SolidError> {
        params.validate()?;
        Ok(Clouds {
            params,
            noise,
            ramp,
        })
    }

    /// Cloud density in `[0, 1]` for a noise value.
    #[must_use]
    pub fn density(&self, n: f32) -> f32 {
        let t = ((n - self.params.threshold) / self.params.softness).clamp(0.0, 1.0);
        if t.is_nan() {
            return 0.0;
        }
        t * t * (3.0 - 2.0 * t)
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &CloudParams {
        &self.params
    }
}

impl Clouds<Fractal<Perlin2>> {
    /// Ready-made 2D clouds: [`CloudParams::default`], [`sky_ramp`] and a
    /// 7-octave Perlin fBm seeded by `seed`. Shows well over `[0, 4]^2`.
    #[must_use]
    pub fn classic(seed: Seed) -> Self {
        let fbm = presets::perlin2(seed, FractalParams::fbm(7)).expect("valid constant parameters");
        Clouds::new(CloudParams::default(), fbm, sky_ramp()).expect("valid constant parameters")
    }
}

impl<P: Point, N: Field<P>> ColorField<P> for Clouds<N> {
    fn color(&self, p: P) -> Vec3 {
        self.ramp
            .eval(self.density(self.noise.sample64(p * self.params.frequency)))
    }
    /// The noise of the whole line from its own line at frequency `f`
    /// (SIMD kernels for a fractal sum of a kernel noise) when that
    /// composes exactly, else from its point batch; equals
    /// [`ColorField::color`] bit for bit.
    fn color_line(&self, line: &Line<P>, out: &mut [Vec3]) {
        let mut v = vec![0.0f32; out.len()];
        sample_line_scaled(&self.noise, line, self.params.frequency, &mut v);
        for (o, v) in out.iter_mut().zip(v) {
            *o = self.ramp.eval(self.density(v));
        }
    }
    fn color_points(&self, points: &[P], out: &mut [Vec3]) {
        let mut v = vec![0.0f32; out.len().min(points.len())];
        sample_points_scaled(&self.noise, points, self.params.frequency, &mut v);
        for (o, v) in out.iter_mut().zip(v) {
            *o = self.ramp.eval(self.density(v));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fractal::sum::test_field::Sines;
    use glam::DVec2;

    fn clouds(threshold: f32) -> Clouds<Sines> {
        let p = CloudParams {
            threshold,
            ..Default::default()
        };
        Clouds::new(
            p,
            Sines {
                seed: Seed(3),
                period: 0,
            },
            sky_ramp(),
        )
        .unwrap()
    }

    #[test]
    fn density_is_a_soft_threshold() {
        let c = clouds(0.0);
        assert_eq!(c.density(-0.1), 0.0);
        assert_eq!(c.density(0.0), 0.0);
        assert!((c.density(0.225) - 0.5).abs() < 1e-6);
        assert_eq!(c.density(0.45), 1.0);
        assert_eq!(c.density(f32::NAN), 0.0);
    }

    #[test]
    fn threshold_sets_coverage() {
        let cover = |t: f32| {
            let c = clouds(t);
            let sky = sky_ramp().eval(0.0);
            (0..1000)
                .filter(|&k| {
                    let p = DVec2::new(f64::from(k % 40) * 0.3, f64::from(k / 40) * 0.3);
                    ColorField::<DVec2>::color(&c, p) != sky
                })
                .count()
        };
        assert_eq!(cover(2.0), 0); // noise never exceeds 1: clear sky
        assert_eq!(cover(-1.5), 1000); // all cloud
        let (a, b) = (cover(0.3), cover(-0.3));
        assert!(a < b && a > 0 && b < 1000, "{a} {b}");
    }

    /// 2D and 3D batch rows equal the per-point colours bit for bit, with
    /// the classic 7-octave fBm (kernels), a non-dyadic frequency and
    /// lacunarity, and the test field.
    #[test]
    fn rows_equal_per_point_colours() {
        use crate::solid::test_rows::{bits, rows3};
        let odd = FractalParams::fbm(5).with_lacunarity(2.37);
        let p = CloudParams {
            frequency: 0.73,
            ..Default::default()
        };
        let c2 = [
            Clouds::classic(Seed(5)),
            Clouds::new(
                p,
                presets::perlin2(Seed(2), odd.clone()).unwrap(),
                sky_ramp(),
            )
            .unwrap(),
        ];
        let c3 = Clouds::new(p, presets::perlin3(Seed(2), odd).unwrap(), sky_ramp()).unwrap();
        let sines = clouds(0.1);
        crate::solid::test_rows::assert_rows_equal_points(&[&c3]);
        for (o, step, n) in rows3() {
            let mut row = vec![Vec3::NAN; n];
            let (o2, dx) = (o.truncate(), step.x);
            let fields: [&dyn ColorField<DVec2>; 3] = [&c2[0], &c2[1], &sines];
            for f in fields {
                let want: Vec<Vec3> = (0..n)
                    .map(|i| f.color(DVec2::new(o2.x + i as f64 * dx, o2.y)))
                    .collect();
                f.fill_row_rgb(o2, DVec2::new(dx, 0.0), &mut row);
                assert_eq!(bits(&row), bits(&want), "{o2} {dx} {n}");
            }
        }
    }

    #[test]
    fn sky_is_blue_clouds_are_white() {
        let r = sky_ramp();
        let s = r.eval(0.0);
        assert!(s.z > s.x + 0.3);
        assert_eq!(r.eval(1.0), Vec3::ONE);
        let e = Clouds::new(
            CloudParams {
                softness: 0.0,
                ..Default::default()
            },
            (),
            r,
        )
        .unwrap_err();
        assert!(matches!(
            e,
            SolidError::Range(crate::param::RangeError {
                name: "softness",
                ..
            })
        ));
    }
}
