//! Colour ramps `B(r)`: a colour as a function of one scalar (lecture 9, 10).
//!
//! Wood applies a periodic ramp to the distance from the trunk axis, marble a
//! ramp to the distance from a layer plane plus turbulence, clouds a sky ramp
//! to turbulence. A [`Ramp`] is a sorted list of stops (position, linear RGB
//! colour) with an [`Interpolation`] between neighbouring stops:
//! - below the first stop and above the last the colour is clamped to the end
//!   stop's colour, unless the ramp is periodic ([`Ramp::periodic`]), in which
//!   case `r` is first reduced to `r - floor(r)` in `[0, 1)`;
//! - at a stop position the ramp returns that stop's colour exactly;
//! - two stops at the same position make a hard edge (the later stop wins at
//!   the position itself).

use glam::Vec3;

/// How a [`Ramp`] blends between neighbouring stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Interpolation {
    /// Piecewise linear (C0).
    #[default]
    Linear,
    /// Smoothstep between stops: `t^2 (3 - 2t)`; zero slope at every stop (C1).
    Smooth,
    /// Uniform Catmull-Rom through the stop colours, with the end stops
    /// repeated. C1 for evenly spaced stops where it does not overshoot;
    /// each channel is clamped between the segment's two stops, so the ramp
    /// never leaves the range of its stops (no ringing past white, black or
    /// a saturated stop; the curve is then flat where it would overshoot).
    CatmullRom,
    /// Each segment takes the colour of its left stop (a step function).
    Constant,
}

/// A bad list of ramp stops.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RampError {
    /// A ramp needs at least one stop.
    #[error("colour ramp has no stops")]
    Empty,
    /// Stop positions must be non-decreasing.
    #[error("colour ramp stop {index} at {position} comes before the previous stop at {previous}: positions must be non-decreasing")]
    Unsorted {
        /// Index of the offending stop.
        index: usize,
        /// Its position.
        position: f32,
        /// The previous stop's position.
        previous: f32,
    },
    /// A position or colour component is NaN or infinite.
    #[error("colour ramp stop {index} has a non-finite position or colour")]
    NonFinite {
        /// Index of the offending stop.
        index: usize,
    },
    /// A periodic ramp needs its stops inside `[0, 1]`.
    #[error("periodic colour ramp stop {index} at {position} is outside [0, 1]")]
    OutsidePeriod {
        /// Index of the offending stop.
        index: usize,
        /// Its position.
        position: f32,
    },
}

/// A colour ramp `B(r)`: stops of linear RGB colour along a line.
///
/// Output: linear RGB; with [`Interpolation::Linear`], [`Interpolation::Smooth`]
/// or [`Interpolation::Constant`] every channel stays within the range of the
/// stops' values on that channel. NaN `r` returns the first stop's colour;
/// infinite `r` the last (or first) stop's, and for a periodic ramp the colour
/// at 0.
///
/// ```
/// use proctex::color::ramp::{Interpolation, Ramp};
/// use glam::Vec3;
/// let r = Ramp::new([(0.0, Vec3::ZERO), (1.0, Vec3::ONE)], Interpolation::Linear).unwrap();
/// assert_eq!(r.eval(0.25), Vec3::splat(0.25));
/// assert_eq!(r.eval(7.0), Vec3::ONE); // clamped
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Ramp {
    pos: Vec<f32>,
    col: Vec<Vec3>,
    interp: Interpolation,
    periodic: bool,
}

impl Ramp {
    /// A clamped ramp from `(position, linear RGB)` stops.
    ///
    /// # Errors
    /// [`RampError::Empty`], [`RampError::NonFinite`] or
    /// [`RampError::Unsorted`], naming the offending stop.
    pub fn new(
        stops: impl IntoIterator<Item = (f32, Vec3)>,
        interp: Interpolation,
    ) -> Result<Self, RampError> {
        let (pos, col): (Vec<f32>, Vec<Vec3>) = stops.into_iter().unzip();
        if pos.is_empty() {
            return Err(RampError::Empty);
        }
        for i in 0..pos.len() {
            if !pos[i].is_finite() || !col[i].is_finite() {
                return Err(RampError::NonFinite { index: i });
            }
            if i > 0 && pos[i] < pos[i - 1] {
                return Err(RampError::Unsorted {
                    index: i,
                    position: pos[i],
                    previous: pos[i - 1],
                });
            }
        }
        Ok(Ramp {
            pos,
            col,
            interp,
            periodic: false,
        })
    }

    /// A periodic ramp: `eval(r) = eval_clamped(r - floor(r))`. For a seamless
    /// repeat give the stops at 0 and 1 the same colour.
    ///
    /// # Errors
    /// As [`Ramp::new`], plus [`RampError::OutsidePeriod`] for a stop outside
    /// `[0, 1]`.
    pub fn periodic(
        stops: impl IntoIterator<Item = (f32, Vec3)>,
        interp: Interpolation,
    ) -> Result<Self, RampError> {
        let mut r = Self::new(stops, interp)?;
        if let Some(i) = r.pos.iter().position(|p| !(0.0..=1.0).contains(p)) {
            return Err(RampError::OutsidePeriod {
                index: i,
                position: r.pos[i],
            });
        }
        r.periodic = true;
        Ok(r)
    }

    /// A ramp from sRGB-encoded 8-bit colours (as colour pickers give them),
    /// converted to linear RGB.
    ///
    /// # Errors
    /// As [`Ramp::new`].
    pub fn from_srgb8(
        stops: impl IntoIterator<Item = (f32, [u8; 3])>,
        interp: Interpolation,
    ) -> Result<Self, RampError> {
        Self::new(stops.into_iter().map(|(p, c)| (p, srgb8(c))), interp)
    }

    /// The same ramp made periodic (see [`Ramp::periodic`]).
    ///
    /// # Errors
    /// [`RampError::OutsidePeriod`] for a stop outside `[0, 1]`.
    pub fn into_periodic(self) -> Result<Self, RampError> {
        let interp = self.interp;
        Self::periodic(self.pos.into_iter().zip(self.col), interp)
    }

    /// True for a periodic ramp.
    #[must_use]
    pub fn is_periodic(&self) -> bool {
        self.periodic
    }

    /// The stops, as `(position, colour)` pairs.
    pub fn stops(&self) -> impl Iterator<Item = (f32, Vec3)> + '_ {
        self.pos.iter().copied().zip(self.col.iter().copied())
    }

    /// The colour at `r` (linear RGB). See the [type docs](Ramp) for ranges.
    #[must_use]
    pub fn eval(&self, r: f32) -> Vec3 {
        if r.is_nan() {
            return self.col[0];
        }
        let r = if self.periodic {
            let f = r - r.floor();
            // r - floor(r) rounds to 1.0 for tiny negative r, and is NaN
            // for infinite r (no phase): both give the colour at 0.
            if f >= 1.0 || f.is_nan() {
                0.0
            } else {
                f
            }
        } else {
            r
        };
        let n = self.pos.len();
        if r <= self.pos[0] {
            // At the first position, the last of any duplicated stops wins.
            let last_dup = self
                .pos
                .iter()
                .rposition(|&p| p == self.pos[0])
                .unwrap_or(0);
            return if r == self.pos[0] {
                self.col[last_dup]
            } else {
                self.col[0]
            };
        }
        if r >= self.pos[n - 1] {
            return self.col[n - 1];
        }
        // The segment [pos[i], pos[i+1]) containing r (pos[i] <= r < pos[i+1]).
        let i = self.pos.partition_point(|&p| p <= r) - 1;
        let (p0, p1) = (self.pos[i], self.pos[i + 1]);
        let t = (r - p0) / (p1 - p0);
        let (a, b) = (self.col[i], self.col[i + 1]);
        match self.interp {
            Interpolation::Constant => a,
            Interpolation::Linear => a + (b - a) * t,
            Interpolation::Smooth => a + (b - a) * (t * t * (3.0 - 2.0 * t)),
            Interpolation::CatmullRom => {
                let c0 = if i == 0 { a } else { self.col[i - 1] };
                let c3 = if i + 2 < n { self.col[i + 2] } else { b };
                let t2 = t * t;
                let t3 = t2 * t;
                let v = (a * 2.0
                    + (b - c0) * t
                    + (c0 * 2.0 - a * 5.0 + b * 4.0 - c3) * t2
                    + (a * 3.0 - c0 - b * 3.0 + c3) * t3)
                    * 0.5;
                v.clamp(a.min(b), a.max(b))
            }
        }
    }
}

fn srgb8(c: [u8; 3]) -> Vec3 {
    use crate::color::srgb8_to_linear;
    Vec3::new(
        srgb8_to_linear(c[0]),
        srgb8_to_linear(c[1]),
        srgb8_to_linear(c[2]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stops() -> Vec<(f32, Vec3)> {
        vec![
            (0.0, Vec3::new(0.1, 0.2, 0.3)),
            (0.3, Vec3::new(0.9, 0.1, 0.5)),
            (0.5, Vec3::new(0.2, 0.8, 0.0)),
            (1.0, Vec3::new(0.1, 0.2, 0.3)),
        ]
    }

    const ALL: [Interpolation; 4] = [
        Interpolation::Linear,
        Interpolation::Smooth,
        Interpolation::CatmullRom,
        Interpolation::Constant,
    ];

    #[test]
    fn hits_stop_colours_exactly() {
        for interp in ALL {
            let r = Ramp::new(stops(), interp).unwrap();
            for (p, c) in stops() {
                assert_eq!(r.eval(p), c, "{interp:?} at {p}");
            }
        }
    }

    #[test]
    fn clamps_outside() {
        let r = Ramp::new(stops(), Interpolation::Linear).unwrap();
        assert_eq!(r.eval(-5.0), stops()[0].1);
        assert_eq!(r.eval(1e30), stops()[3].1);
        assert_eq!(r.eval(f32::INFINITY), stops()[3].1);
        assert_eq!(r.eval(f32::NEG_INFINITY), stops()[0].1);
        assert_eq!(r.eval(f32::NAN), stops()[0].1);
    }

    #[test]
    fn segments_are_monotone_and_bounded() {
        for interp in [Interpolation::Linear, Interpolation::Smooth] {
            let r = Ramp::new(stops(), interp).unwrap();
            let mut prev = r.eval(0.3);
            // On [0.3, 0.5] red falls, green rises.
            for k in 1..=200 {
                let c = r.eval(0.3 + 0.2 * k as f32 / 200.0);
                assert!(c.x <= prev.x + 1e-7 && c.y >= prev.y - 1e-7, "{interp:?}");
                assert!(c.x >= 0.2 - 1e-6 && c.x <= 0.9 + 1e-6);
                prev = c;
            }
        }
    }

    #[test]
    fn linear_midpoint_and_smooth_slope() {
        let r = Ramp::new([(0.0, Vec3::ZERO), (2.0, Vec3::ONE)], Interpolation::Linear).unwrap();
        assert_eq!(r.eval(0.5), Vec3::splat(0.25));
        let s = Ramp::new([(0.0, Vec3::ZERO), (2.0, Vec3::ONE)], Interpolation::Smooth).unwrap();
        assert_eq!(s.eval(1.0), Vec3::splat(0.5));
        // Zero slope at the stops.
        assert!(s.eval(0.01).x < 1e-4 && s.eval(1.99).x > 1.0 - 1e-4);
    }

    #[test]
    fn catmull_rom_reproduces_a_linear_ramp() {
        let stops = (0..5).map(|i| (i as f32, Vec3::splat(i as f32 * 0.25)));
        let r = Ramp::new(stops, Interpolation::CatmullRom).unwrap();
        for k in 0..=40 {
            let x = 1.0 + 2.0 * k as f32 / 40.0; // interior segments
            assert!((r.eval(x).x - x * 0.25).abs() < 1e-6);
        }
    }

    /// Catmull-Rom stays between the stops of each segment: a spike stop
    /// between two low ones does not push its neighbours' segments below
    /// their stops (unclamped, the curve dips to -0.0625 next to it).
    #[test]
    fn catmull_rom_does_not_overshoot_its_stops() {
        let stops = [0.0, 0.0, 1.0, 0.0, 0.0]
            .iter()
            .enumerate()
            .map(|(i, v)| (i as f32, Vec3::splat(*v)));
        let r = Ramp::new(stops, Interpolation::CatmullRom).unwrap();
        for k in 0..=400 {
            let x = k as f32 / 100.0;
            let v = r.eval(x).x;
            assert!((0.0..=1.0).contains(&v), "{x}: {v}");
            if !(1.0..=3.0).contains(&x) {
                assert_eq!(v, 0.0, "{x}");
            }
        }
        // Still through the stops, and curved between them.
        assert_eq!(r.eval(2.0).x, 1.0);
        assert!(r.eval(1.5).x > 0.5);
    }

    #[test]
    fn periodic_repeat_identity() {
        let r = Ramp::periodic(stops(), Interpolation::Smooth).unwrap();
        assert!(r.is_periodic());
        for k in 0..100 {
            let x = k as f32 / 100.0;
            for n in [-3.0f32, -1.0, 1.0, 2.0, 5.0] {
                let a = r.eval(x);
                let b = r.eval(x + n);
                assert!((a - b).abs().max_element() < 1e-4, "{x} {n}");
            }
        }
        // Dyadic points repeat bit for bit.
        assert_eq!(r.eval(0.25), r.eval(3.25));
        assert_eq!(r.eval(-0.75), r.eval(0.25));
        assert_eq!(r.eval(-1e-12), r.eval(0.0));
        // Infinite input has no phase: the colour at 0 (it used to index
        // out of bounds).
        assert_eq!(r.eval(f32::INFINITY), r.eval(0.0));
        assert_eq!(r.eval(f32::NEG_INFINITY), r.eval(0.0));
    }

    #[test]
    fn hard_edge_from_duplicate_positions() {
        let r = Ramp::new(
            [
                (0.0, Vec3::ZERO),
                (0.5, Vec3::ZERO),
                (0.5, Vec3::ONE),
                (1.0, Vec3::ONE),
            ],
            Interpolation::Linear,
        )
        .unwrap();
        assert_eq!(r.eval(0.4999), Vec3::ZERO);
        assert_eq!(r.eval(0.5), Vec3::ONE);
        let r0 = Ramp::new([(0.0, Vec3::ZERO), (0.0, Vec3::ONE)], Interpolation::Linear).unwrap();
        assert_eq!(r0.eval(0.0), Vec3::ONE);
        assert_eq!(r0.eval(-1.0), Vec3::ZERO);
    }

    #[test]
    fn bad_stops_are_named() {
        assert_eq!(Ramp::new([], Interpolation::Linear), Err(RampError::Empty));
        assert_eq!(
            Ramp::new([(0.5, Vec3::ZERO), (0.2, Vec3::ONE)], Interpolation::Linear),
            Err(RampError::Unsorted {
                index: 1,
                position: 0.2,
                previous: 0.5
            })
        );
        assert_eq!(
            Ramp::new(
                [(0.0, Vec3::ZERO), (f32::NAN, Vec3::ONE)],
                Interpolation::Linear
            ),
            Err(RampError::NonFinite { index: 1 })
        );
        assert_eq!(
            Ramp::new(
                [(0.0, Vec3::new(0.0, f32::INFINITY, 0.0))],
                Interpolation::Linear
            ),
            Err(RampError::NonFinite { index: 0 })
        );
        assert_eq!(
            Ramp::periodic([(0.0, Vec3::ZERO), (1.5, Vec3::ONE)], Interpolation::Linear),
            Err(RampError::OutsidePeriod {
                index: 1,
                position: 1.5
            })
        );
        let msg = RampError::Unsorted {
            index: 1,
            position: 0.2,
            previous: 0.5,
        }
        .to_string();
        assert!(
            msg.contains("stop 1") && msg.contains("non-decreasing"),
            "{msg}"
        );
    }

    #[test]
    fn srgb_stops_are_linearised() {
        let r = Ramp::from_srgb8([(0.0, [255, 188, 0])], Interpolation::Linear).unwrap();
        let c = r.eval(0.0);
        assert_eq!(c.x, 1.0);
        assert!((c.y - 0.5).abs() < 0.003);
        assert_eq!(c.z, 0.0);
    }

    proptest::proptest! {
        #[test]
        fn linear_and_smooth_stay_within_the_stops(
            mut pos in proptest::collection::vec(-10.0f32..10.0, 1..8),
            vals in proptest::collection::vec(0.0f32..1.0, 8),
            r in -20.0f32..20.0,
        ) {
            pos.sort_by(f32::total_cmp);
            let stops: Vec<(f32, Vec3)> = pos.iter().zip(&vals).map(|(&p, &v)| (p, Vec3::new(v, 1.0 - v, 0.5))).collect();
            let lo = stops.iter().map(|s| s.1.x).fold(f32::MAX, f32::min);
            let hi = stops.iter().map(|s| s.1.x).fold(f32::MIN, f32::max);
            for interp in [Interpolation::Linear, Interpolation::Smooth, Interpolation::Constant] {
                let c = Ramp::new(stops.clone(), interp).unwrap().eval(r);
                proptest::prop_assert!(c.x >= lo - 1e-6 && c.x <= hi + 1e-6, "{interp:?} {c}");
            }
        }
    }
}
