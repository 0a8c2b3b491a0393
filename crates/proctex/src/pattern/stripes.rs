//! Regular stripes in 2D and 3D (lecture 6): a square wave along a direction.

use super::PatternError;
use crate::field::{Field, ValueGrad2, ValueGrad3};
use crate::param::Range;
use glam::{DVec2, DVec3, Vec2, Vec3};

#[inline]
fn smoothstep01(x: f64) -> (f64, f64) {
    if x <= 0.0 {
        (0.0, 0.0)
    } else if x >= 1.0 {
        (1.0, 0.0)
    } else {
        (x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x))
    }
}

/// A periodic square wave of period 1: 1 on `[0, duty)`, 0 on `[duty, 1)`
/// (each period), optionally with smoothstep edges of width `edge` centred on
/// the jumps at `0` and `duty`.
///
/// Output in `[0, 1]`. With `edge = 0` the value at a jump is the right-hand
/// limit (`s(0) = 1`, `s(duty) = 0`) and the derivative is 0 everywhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SquareWave {
    duty: f64,
    edge: f64,
}

impl SquareWave {
    /// The range of the duty cycle.
    pub const DUTY: Range = Range::closed(0.0, 1.0);

    /// A square wave with the given duty cycle (`[0, 1]`) and edge width
    /// (`[0, min(duty, 1 - duty)]`, in periods).
    ///
    /// # Errors
    /// [`PatternError::Range`] for a bad duty cycle or edge width.
    pub fn new(duty: f32, edge: f64) -> Result<Self, PatternError> {
        Self::DUTY.check("duty", f64::from(duty))?;
        let d = f64::from(duty);
        Range::closed(0.0, d.min(1.0 - d)).check("edge", edge)?;
        Ok(SquareWave { duty: d, edge })
    }

    /// The value and its derivative at `t` (in periods). Non-finite `t`
    /// gives `(0, 0)`.
    #[inline]
    #[must_use]
    pub fn eval(&self, t: f64) -> (f32, f32) {
        if !t.is_finite() {
            return (0.0, 0.0);
        }
        let u = t - t.floor();
        let u = if u >= 1.0 { 0.0 } else { u };
        let d = self.duty;
        if self.edge == 0.0 {
            return (if u < d { 1.0 } else { 0.0 }, 0.0);
        }
        let w = self.edge;
        // Rising edge at 0 (and 1), falling edge at `duty`.
        let (a, da) = smoothstep01((u + 0.5 * w) / w);
        let (b, db) = smoothstep01((u - d + 0.5 * w) / w);
        let (c, dc) = smoothstep01((u - 1.0 + 0.5 * w) / w);
        ((a - b + c) as f32, ((da - db + dc) / w) as f32)
    }
}

/// Parallel stripes: the square wave of `(p . direction) / period + phase`.
///
/// A scalar field in `[0, 1]` (1 on the stripes) in 3D; the 2D field is the
/// plane `z = 0` (so use a direction with `z = 0` for 2D stripes). The
/// gradient is `s'(t) * direction / period` (0 a.e. for hard edges).
///
/// ```
/// use proctex::pattern::Stripes;
/// use proctex::field::Field;
/// use glam::{DVec2, DVec3};
/// let s = Stripes::new(DVec3::X, 1.0, 0.5, 0.0).unwrap();
/// assert_eq!(s.sample64(DVec2::new(0.25, 9.0)), 1.0);
/// assert_eq!(s.sample64(DVec3::new(0.75, 9.0, 1.0)), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stripes {
    dir: DVec3,
    period: f64,
    phase: f64,
    wave: SquareWave,
}

impl Stripes {
    /// Stripes across `direction` (normalised internally), `period` domain
    /// units apart, each covering a `duty` fraction of the period, with
    /// smooth edges `edge` periods wide (`0` = hard edges).
    ///
    /// # Errors
    /// [`PatternError::Direction`] for a zero or non-finite direction,
    /// [`PatternError::Range`] for a bad period, and the errors of
    /// [`SquareWave::new`].
    pub fn new(direction: DVec3, period: f64, duty: f32, edge: f64) -> Result<Self, PatternError> {
        let dir = direction.try_normalize().ok_or(PatternError::Direction)?;
        Range::positive().check("period", period)?;
        Ok(Stripes {
            dir,
            period,
            phase: 0.0,
            wave: SquareWave::new(duty, edge)?,
        })
    }

    /// Vertical stripes in the plane (`direction = x`), period 1, half duty.
    #[must_use]
    pub fn classic() -> Self {
        Stripes::new(DVec3::X, 1.0, 0.5, 0.0).expect("valid constants")
    }

    /// The same stripes shifted by `phase` periods along the direction.
    #[must_use]
    pub fn with_phase(mut self, phase: f64) -> Self {
        self.phase = if phase.is_finite() { phase } else { 0.0 };
        self
    }

    #[inline]
    fn eval(&self, p: DVec3) -> (f32, DVec3) {
        let (v, dv) = self.wave.eval(p.dot(self.dir) / self.period + self.phase);
        (v, self.dir * (f64::from(dv) / self.period))
    }
}

impl Field<DVec3> for Stripes {
    fn sample(&self, p: Vec3) -> f32 {
        self.eval(p.as_dvec3()).0
    }
    fn sample64(&self, p: DVec3) -> f32 {
        self.eval(p).0
    }
    fn sample_grad(&self, p: Vec3) -> ValueGrad3 {
        Field::<DVec3>::sample_grad64(self, p.as_dvec3())
    }
    fn sample_grad64(&self, p: DVec3) -> ValueGrad3 {
        let (v, g) = self.eval(p);
        ValueGrad3::new(v, g.as_vec3())
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

impl Field<DVec2> for Stripes {
    fn sample(&self, p: Vec2) -> f32 {
        self.eval(p.as_dvec2().extend(0.0)).0
    }
    fn sample64(&self, p: DVec2) -> f32 {
        self.eval(p.extend(0.0)).0
    }
    fn sample_grad(&self, p: Vec2) -> ValueGrad2 {
        Field::<DVec2>::sample_grad64(self, p.as_dvec2())
    }
    fn sample_grad64(&self, p: DVec2) -> ValueGrad2 {
        let (v, g) = self.eval(p.extend(0.0));
        ValueGrad2::new(v, g.truncate().as_vec2())
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_wave_known_values() {
        let s = SquareWave::new(0.25, 0.0).unwrap();
        assert_eq!(s.eval(0.0), (1.0, 0.0));
        assert_eq!(s.eval(0.2499), (1.0, 0.0));
        assert_eq!(s.eval(0.25), (0.0, 0.0));
        assert_eq!(s.eval(0.99), (0.0, 0.0));
        assert_eq!(s.eval(-0.9), (1.0, 0.0));
        assert_eq!(s.eval(7.1), (1.0, 0.0));
        assert_eq!(s.eval(f64::NAN), (0.0, 0.0));
        assert_eq!(s.eval(f64::INFINITY), (0.0, 0.0));
        assert_eq!(SquareWave::new(0.0, 0.0).unwrap().eval(0.0).0, 0.0);
        assert_eq!(SquareWave::new(1.0, 0.0).unwrap().eval(0.7).0, 1.0);
    }

    #[test]
    fn smooth_wave_is_half_at_edges_and_matches_fd() {
        let s = SquareWave::new(0.4, 0.1).unwrap();
        assert!((s.eval(0.0).0 - 0.5).abs() < 1e-6);
        assert!((s.eval(0.4).0 - 0.5).abs() < 1e-6);
        assert_eq!(s.eval(0.2).0, 1.0);
        assert_eq!(s.eval(0.7).0, 0.0);
        let h = 1e-4;
        for k in 0..400 {
            let t = -1.0 + k as f64 / 137.0;
            let fd = (f64::from(s.eval(t + h).0) - f64::from(s.eval(t - h).0)) / (2.0 * h);
            assert!(
                (fd - f64::from(s.eval(t).1)).abs() < 2e-2 * (1.0 + fd.abs()),
                "t={t}"
            );
            let v = s.eval(t).0;
            assert!((0.0..=1.0).contains(&v));
        }
    }

    #[test]
    fn bad_wave_params() {
        assert!(matches!(
            SquareWave::new(1.5, 0.0),
            Err(PatternError::Range(_))
        ));
        assert!(matches!(
            SquareWave::new(f32::NAN, 0.0),
            Err(PatternError::Range(_))
        ));
        assert!(matches!(
            SquareWave::new(0.2, 0.3),
            Err(PatternError::Range(_))
        ));
        assert!(matches!(
            SquareWave::new(0.5, -0.1),
            Err(PatternError::Range(_))
        ));
        assert_eq!(
            Stripes::new(DVec3::ZERO, 1.0, 0.5, 0.0),
            Err(PatternError::Direction)
        );
        assert_eq!(
            Stripes::new(DVec3::NAN, 1.0, 0.5, 0.0),
            Err(PatternError::Direction)
        );
        assert!(matches!(
            Stripes::new(DVec3::X, 0.0, 0.5, 0.0),
            Err(PatternError::Range(_))
        ));
    }

    #[test]
    fn stripe_membership_along_a_diagonal() {
        // Direction (1, 1) normalised, period 2: t = (x + y) / (2 sqrt 2).
        let s = Stripes::new(DVec3::new(1.0, 1.0, 0.0), 2.0, 0.3, 0.0).unwrap();
        for k in 0..500 {
            let p = DVec2::new(k as f64 * 0.037 - 9.0, (k * 7 % 13) as f64 - 6.0);
            let t = (p.x + p.y) / (2.0 * 2f64.sqrt());
            let want = if t - t.floor() < 0.3 { 1.0 } else { 0.0 };
            assert_eq!(Field::<DVec2>::sample64(&s, p), want, "{p}");
            assert_eq!(Field::<DVec2>::sample_grad64(&s, p).grad, Vec2::ZERO);
        }
        // 3D stripes ignore the perpendicular coordinates.
        let s3 = Stripes::new(DVec3::Z, 1.0, 0.5, 0.0).unwrap();
        assert_eq!(
            Field::<DVec3>::sample64(&s3, DVec3::new(123.0, -4.0, 0.25)),
            1.0
        );
        assert_eq!(
            Field::<DVec3>::sample64(&s3, DVec3::new(-7.0, 9.0, 0.75)),
            0.0
        );
        assert_eq!(
            Field::<DVec3>::sample64(&s3, DVec3::new(f64::NAN, 9.0, 0.75)),
            0.0
        );
    }

    #[test]
    fn smooth_stripes_gradient_matches_fd() {
        let s = Stripes::new(DVec3::new(0.3, -1.0, 0.5), 0.7, 0.5, 0.25)
            .unwrap()
            .with_phase(0.1);
        let h = 1e-4;
        for k in 0..200 {
            let p = DVec3::new(k as f64 * 0.0191, (k as f64 * 0.37).sin(), 0.2);
            let g = Field::<DVec3>::sample_grad64(&s, p).grad.as_dvec3();
            for (e, gi) in [(DVec3::X, g.x), (DVec3::Y, g.y), (DVec3::Z, g.z)] {
                let fd = (f64::from(Field::<DVec3>::sample64(&s, p + e * h))
                    - f64::from(Field::<DVec3>::sample64(&s, p - e * h)))
                    / (2.0 * h);
                assert!((fd - gi).abs() < 1e-2 * (1.0 + fd.abs()), "{p} {fd} {gi}");
            }
        }
    }
}
