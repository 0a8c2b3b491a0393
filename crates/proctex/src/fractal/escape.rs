//! Deterministic fractals (lecture 1): the Mandelbrot and Julia sets with
//! smooth (continuous) escape-time colouring.
//!
//! Both iterate `z_{k+1} = z_k^2 + c` in the complex plane. For the
//! **Mandelbrot** set the pixel is `c` and `z_0 = 0`; for a **Julia** set the
//! pixel is `z_0` and `c` is a fixed constant. A point *escapes* at the first
//! `n` with `|z_n| > R` (the bailout radius); points that do not escape within
//! `max_iter` iterations are *inside*.
//!
//! The integer escape time `n` gives banded pictures. The smooth (normalised)
//! iteration count
//!
//! ```text
//! mu = n + 1 - log2( ln|z_n| / ln R )      (= n + 1 - log2 ln|z_n| + log2 ln R)
//! ```
//!
//! is continuous across the bands: just before a point escapes one
//! iteration earlier, `|z_n| -> R` and `mu -> n + 1`; just after, it escapes
//! at `n + 1` with `|z_{n+1}| ~ R^2` and `mu -> n + 1` as well. Since
//! `R < |z_n| <= R^2 + |c|`, `mu` lies in `[n - e, n + 1)` with a tiny `e`
//! (`mu` is clamped at 0). A large bailout (256, the default) makes the
//! approximation `z^2 + c ~ z^2` behind this formula accurate.
//!
//! The domain of the texture maps to the complex plane through an affine
//! `plane_from_domain` transform ([`EscapeParams::plane_from_domain`]), so a
//! preset can show the interesting region in the unit square.

use crate::color::ramp::{Interpolation, Ramp};
use crate::field::{ColorField, Field};
use crate::param::{Range, RangeError};
use glam::{DAffine2, DVec2, Vec2, Vec3};

/// Parameters shared by the Mandelbrot and Julia sets.
///
/// Defaults: 256 iterations, bailout 256, identity transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EscapeParams {
    /// Iteration limit, `1..=1_000_000`. Points not escaping by then are inside.
    pub max_iter: u32,
    /// Bailout radius `R`, finite and `>= 2` (2 is the smallest radius that
    /// proves escape; 256 gives smooth colouring).
    pub bailout: f64,
    /// Maps a domain point to the complex plane (`re = x`, `im = y`).
    pub plane_from_domain: DAffine2,
}

impl EscapeParams {
    /// The defaults ([`Default::default`] returns them), a constant so that
    /// the description format's node specs read them.
    pub const DEFAULT: Self = Self {
        max_iter: 256,
        bailout: 256.0,
        plane_from_domain: DAffine2::IDENTITY,
    };
}

impl Default for EscapeParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl EscapeParams {
    /// The unit square `[0, 1]^2` mapped onto the square of side `span`
    /// centred on `center` in the complex plane, with the imaginary axis
    /// pointing up (domain `y` grows down the image rows).
    #[must_use]
    pub fn unit_square_view(center: DVec2, span: f64) -> DAffine2 {
        DAffine2::from_translation(center)
            * DAffine2::from_scale(DVec2::new(span, -span))
            * DAffine2::from_translation(DVec2::splat(-0.5))
    }

    /// The range of [`EscapeParams::max_iter`].
    pub const MAX_ITER: Range = Range::closed(1.0, 1e6);
    /// The range of [`EscapeParams::bailout`].
    pub const BAILOUT: Range = Range::closed(2.0, f64::MAX);
    /// The range of a colour cycle length (iterations per ramp repeat).
    pub const CYCLE: Range = Range::positive();

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`EscapeError`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), EscapeError> {
        Self::MAX_ITER.check("max_iter", f64::from(self.max_iter))?;
        Self::BAILOUT.check("bailout", self.bailout)?;
        if !(self.plane_from_domain.matrix2.is_finite()
            && self.plane_from_domain.translation.is_finite())
        {
            return Err(EscapeError::Transform);
        }
        Ok(())
    }
}

/// A bad escape-time parameter.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EscapeError {
    /// A numeric parameter is outside its range (see the `EscapeParams`
    /// range constants).
    #[error(transparent)]
    Range(#[from] RangeError),
    /// The Julia constant must be finite.
    #[error("julia constant c must be finite")]
    Constant,
    /// The domain transform must be finite.
    #[error("plane_from_domain must be finite")]
    Transform,
}

/// The outcome of iterating one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Escape {
    /// Did not escape within `max_iter` iterations.
    Inside,
    /// Escaped: first `n` with `|z_n| > R`, and the smooth count `mu >= 0`.
    Escaped {
        /// Integer escape time.
        n: u32,
        /// Smooth iteration count (see the [module docs](self)).
        mu: f64,
    },
}

#[inline]
fn iterate(mut z: DVec2, c: DVec2, p: &EscapeParams) -> Escape {
    if !(z.is_finite() && c.is_finite()) {
        return Escape::Inside;
    }
    let r2 = p.bailout * p.bailout;
    for n in 0..=p.max_iter {
        let m2 = z.length_squared();
        if m2 > r2 {
            // ln|z| = ln(|z|^2) / 2
            let mu = f64::from(n) + 1.0 - (0.5 * m2.ln() / p.bailout.ln()).log2();
            return Escape::Escaped { n, mu: mu.max(0.0) };
        }
        if n == p.max_iter {
            break;
        }
        z = DVec2::new(z.x * z.x - z.y * z.y + c.x, 2.0 * z.x * z.y + c.y);
    }
    Escape::Inside
}

/// Something iterated per point: [`Mandelbrot`] or [`Julia`].
pub trait EscapeSet: Send + Sync {
    /// The parameters.
    fn params(&self) -> &EscapeParams;
    /// Iterates the point of the complex plane `q` (already transformed).
    fn escape_at(&self, q: DVec2) -> Escape;
    /// Iterates the domain point `p` (through `plane_from_domain`).
    fn escape(&self, p: DVec2) -> Escape {
        self.escape_at(self.params().plane_from_domain.transform_point2(p))
    }
}

/// The scalar value both sets share: `mu / max_iter` clamped to `[0, 1)` for
/// escaping points, exactly 1 for points inside.
#[inline]
fn normalised(e: Escape, max_iter: u32) -> f32 {
    match e {
        Escape::Inside => 1.0,
        Escape::Escaped { mu, .. } => ((mu / f64::from(max_iter)) as f32).clamp(0.0, 0.999_999_94),
    }
}

/// The Mandelbrot set: pixel `c`, `z_0 = 0`.
///
/// As a [`Field<DVec2>`]: the normalised smooth iteration count `mu / max_iter` in
/// `[0, 1)` outside the set and exactly **1 inside**. Non-finite input counts
/// as inside (1). The gradient is the default finite difference.
///
/// ```
/// use proctex::fractal::escape::{Mandelbrot, Escape, EscapeSet};
/// let m = Mandelbrot::default();
/// assert_eq!(m.escape(glam::DVec2::ZERO), Escape::Inside);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Mandelbrot {
    params: EscapeParams,
}

impl Mandelbrot {
    /// The Mandelbrot set with `params`.
    ///
    /// # Errors
    /// [`EscapeError`] naming the first bad parameter.
    pub fn new(params: EscapeParams) -> Result<Self, EscapeError> {
        params.validate()?;
        Ok(Mandelbrot { params })
    }

    /// The whole set in the unit square: centre `-0.6 + 0i`, span 3.0,
    /// 256 iterations, bailout 256.
    #[must_use]
    pub fn classic() -> Self {
        Mandelbrot {
            params: EscapeParams {
                plane_from_domain: EscapeParams::unit_square_view(DVec2::new(-0.6, 0.0), 3.0),
                ..Default::default()
            },
        }
    }
}

impl EscapeSet for Mandelbrot {
    fn params(&self) -> &EscapeParams {
        &self.params
    }
    fn escape_at(&self, q: DVec2) -> Escape {
        iterate(DVec2::ZERO, q, &self.params)
    }
}

/// A Julia set: pixel `z_0`, fixed constant `c`.
///
/// As a [`Field<DVec2>`]: like [`Mandelbrot`], `mu / max_iter` in `[0, 1)` outside
/// and 1 inside. Julia sets of `z^2 + c` are point-symmetric:
/// `f(z) == f(-z)` exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Julia {
    c: DVec2,
    params: EscapeParams,
}

impl Julia {
    /// The Julia set of `z^2 + c` (`c = re + i im`).
    ///
    /// # Errors
    /// [`EscapeError::Constant`] for a non-finite `c`, or a bad parameter.
    pub fn new(c: DVec2, params: EscapeParams) -> Result<Self, EscapeError> {
        params.validate()?;
        if !c.is_finite() {
            return Err(EscapeError::Constant);
        }
        Ok(Julia { c, params })
    }

    /// The Douady-rabbit-like set `c = -0.8 + 0.156i` in the unit square
    /// (centre 0, span 3.2), 256 iterations, bailout 256.
    #[must_use]
    pub fn classic() -> Self {
        Julia {
            c: DVec2::new(-0.8, 0.156),
            params: EscapeParams {
                plane_from_domain: EscapeParams::unit_square_view(DVec2::ZERO, 3.2),
                ..Default::default()
            },
        }
    }

    /// The constant `c`.
    #[must_use]
    pub fn constant(&self) -> DVec2 {
        self.c
    }
}

impl EscapeSet for Julia {
    fn params(&self) -> &EscapeParams {
        &self.params
    }
    fn escape_at(&self, q: DVec2) -> Escape {
        iterate(q, self.c, &self.params)
    }
}

macro_rules! escape_field {
    ($t:ty) => {
        impl Field<DVec2> for $t {
            fn sample(&self, p: Vec2) -> f32 {
                self.sample64(p.as_dvec2())
            }
            fn sample64(&self, p: DVec2) -> f32 {
                normalised(self.escape(p), self.params.max_iter)
            }
        }
    };
}
escape_field!(Mandelbrot);
escape_field!(Julia);

/// An escape-time set coloured through a ramp.
///
/// Escaping points get `ramp(mu / cycle)` (use a periodic ramp to repeat the
/// palette every `cycle` iterations); inside points get `interior`. Output:
/// linear RGB within the ramp's range.
#[derive(Clone, Debug)]
pub struct EscapeColor<S> {
    set: S,
    ramp: Ramp,
    interior: Vec3,
    cycle: f64,
}

impl<S: EscapeSet> EscapeColor<S> {
    /// Colours `set` with `ramp` over `cycle` iterations: escaping points
    /// get `ramp(mu / cycle)` (a periodic ramp repeats every `cycle`
    /// iterations, a clamped one saturates past it).
    ///
    /// # Errors
    /// [`EscapeError::Range`] unless `cycle` is finite and `> 0`.
    pub fn new(set: S, ramp: Ramp, interior: Vec3, cycle: f64) -> Result<Self, EscapeError> {
        EscapeParams::CYCLE.check("cycle", cycle)?;
        Ok(EscapeColor {
            set,
            ramp,
            interior,
            cycle,
        })
    }

    /// The set being coloured.
    #[must_use]
    pub fn set(&self) -> &S {
        &self.set
    }
}

/// The default escape palette: a periodic ramp deep blue - white - orange -
/// dark, in linear RGB.
#[must_use]
pub fn classic_palette() -> Ramp {
    Ramp::from_srgb8(
        [
            (0.0, [0, 7, 100]),
            (0.16, [32, 107, 203]),
            (0.42, [237, 255, 255]),
            (0.6425, [255, 170, 0]),
            (0.8575, [0, 2, 0]),
            (1.0, [0, 7, 100]),
        ],
        Interpolation::CatmullRom,
    )
    .and_then(Ramp::into_periodic)
    .expect("valid constant stops")
}

impl EscapeColor<Mandelbrot> {
    /// [`Mandelbrot::classic`] in the unit square, [`classic_palette`]
    /// repeated every 32 iterations, black inside.
    #[must_use]
    pub fn mandelbrot_classic() -> Self {
        EscapeColor::new(Mandelbrot::classic(), classic_palette(), Vec3::ZERO, 32.0)
            .expect("valid constants")
    }
}

impl EscapeColor<Julia> {
    /// [`Julia::classic`] in the unit square, [`classic_palette`] repeated
    /// every 32 iterations, black inside.
    #[must_use]
    pub fn julia_classic() -> Self {
        EscapeColor::new(Julia::classic(), classic_palette(), Vec3::ZERO, 32.0)
            .expect("valid constants")
    }
}

impl<S: EscapeSet> ColorField<DVec2> for EscapeColor<S> {
    fn color(&self, p: DVec2) -> Vec3 {
        match self.set.escape(p) {
            Escape::Inside => self.interior,
            Escape::Escaped { mu, .. } => self.ramp.eval((mu / self.cycle) as f32),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(bailout: f64) -> Mandelbrot {
        Mandelbrot::new(EscapeParams {
            bailout,
            ..Default::default()
        })
        .unwrap()
    }

    #[test]
    fn known_points() {
        let m = raw(2.0);
        assert_eq!(m.escape(DVec2::ZERO), Escape::Inside);
        assert_eq!(m.escape(DVec2::new(-1.0, 0.0)), Escape::Inside); // period-2 cycle
        assert_eq!(m.escape(DVec2::new(-2.0, 0.0)), Escape::Inside); // tip of the antenna
        assert!(matches!(
            m.escape(DVec2::new(2.0, 2.0)),
            Escape::Escaped { n: 1, .. }
        ));
        // c = 1: 0, 1, 2, 5 -> escapes at n = 3 with R = 2.
        assert!(matches!(
            m.escape(DVec2::new(1.0, 0.0)),
            Escape::Escaped { n: 3, .. }
        ));
        assert_eq!(Field::<DVec2>::sample64(&m, DVec2::ZERO), 1.0);
        assert_eq!(Field::<DVec2>::sample64(&m, DVec2::NAN), 1.0);
        let v = Field::<DVec2>::sample64(&m, DVec2::new(2.0, 2.0));
        assert!((0.0..0.01).contains(&v), "{v}");
    }

    #[test]
    fn smooth_count_is_continuous_across_bands() {
        let m = Mandelbrot::default();
        // The real axis right of the cusp at 1/4 is outside the set.
        let mut prev: Option<(u32, f64)> = None;
        let mut band_changes = 0;
        let mut max_jump = 0.0f64;
        for k in 0..=20_000 {
            let c = DVec2::new(0.35 + 1.65 * f64::from(k) / 20_000.0, 0.0);
            let Escape::Escaped { n, mu } = m.escape(c) else {
                panic!("{c} is outside the set");
            };
            assert!(
                mu >= f64::from(n) - 0.01 && mu < f64::from(n) + 1.0,
                "{n} {mu}"
            );
            if let Some((pn, pmu)) = prev {
                if pn != n {
                    band_changes += 1;
                }
                max_jump = max_jump.max((mu - pmu).abs());
            }
            prev = Some((n, mu));
        }
        assert!(band_changes >= 3, "{band_changes}");
        // Raw n jumps by 1 at every band change; mu moves by far less.
        assert!(max_jump < 0.05, "max |d mu| = {max_jump}");
        // Without the smooth correction the same walk jumps by a whole band.
        let n_of = |x: f64| match m.escape(DVec2::new(x, 0.0)) {
            Escape::Escaped { n, .. } => n,
            Escape::Inside => u32::MAX,
        };
        assert_ne!(n_of(0.35), n_of(2.0));
    }

    #[test]
    fn julia_is_point_symmetric() {
        let j = Julia::new(DVec2::new(-0.8, 0.156), EscapeParams::default()).unwrap();
        let mut inside = 0;
        for k in 0..2000 {
            let z = DVec2::new(
                (f64::from(k) * 0.618).fract() * 3.2 - 1.6,
                (f64::from(k) * 0.414).fract() * 2.4 - 1.2,
            );
            let a = Field::<DVec2>::sample64(&j, z);
            assert_eq!(
                a.to_bits(),
                Field::<DVec2>::sample64(&j, -z).to_bits(),
                "{z}"
            );
            if a == 1.0 {
                inside += 1;
            }
        }
        assert!(inside > 10 && inside < 1990, "{inside}");
    }

    #[test]
    fn range_and_classic_views() {
        let m = Mandelbrot::classic();
        let j = Julia::classic();
        let (mut saw_inside, mut saw_out) = (false, false);
        for y in 0..64 {
            for x in 0..64 {
                let p = DVec2::new((f64::from(x) + 0.5) / 64.0, (f64::from(y) + 0.5) / 64.0);
                for v in [
                    Field::<DVec2>::sample64(&m, p),
                    Field::<DVec2>::sample64(&j, p),
                ] {
                    assert!((0.0..=1.0).contains(&v));
                    saw_inside |= v == 1.0;
                    saw_out |= v < 1.0;
                }
            }
        }
        assert!(saw_inside && saw_out);
        // The unit-square view maps the centre of the square to the centre.
        let c = m
            .params()
            .plane_from_domain
            .transform_point2(DVec2::splat(0.5));
        assert!((c - DVec2::new(-0.6, 0.0)).length() < 1e-12);
        // and the top of the image to positive imaginary parts.
        assert!(
            m.params()
                .plane_from_domain
                .transform_point2(DVec2::new(0.5, 0.0))
                .y
                > 0.0
        );
        let col = EscapeColor::mandelbrot_classic();
        assert_eq!(col.color(DVec2::splat(0.5)), Vec3::ZERO); // c = -0.6 is inside
    }

    #[test]
    fn bad_params_are_named() {
        let p = EscapeParams {
            max_iter: 0,
            ..Default::default()
        };
        assert!(matches!(
            Mandelbrot::new(p),
            Err(EscapeError::Range(RangeError {
                name: "max_iter",
                ..
            }))
        ));
        let p = EscapeParams {
            bailout: 1.0,
            ..Default::default()
        };
        assert!(matches!(
            Mandelbrot::new(p),
            Err(EscapeError::Range(RangeError {
                name: "bailout",
                ..
            }))
        ));
        assert_eq!(
            Julia::new(DVec2::NAN, EscapeParams::default()),
            Err(EscapeError::Constant)
        );
    }
}
