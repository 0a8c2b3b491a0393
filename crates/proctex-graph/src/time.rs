//! The bake's time: what a description's `time` input reads, how frames of
//! an animation are spaced, and how a seamless loop puts time on a circle
//! through 4D.
//!
//! A description reads the time through a `time` node (`w = "time"` on a
//! noise node refers to one without declaring it; see [`NODE`]). A 4D
//! noise node whose `w` is the time samples `(x, y, z, t)`. Under a loop
//! ([`Circle`]) it samples `(x, y, z + r cos 2πu, r sin 2πu)` instead, where
//! `u` is the phase in turns and `r = period / 2π`, so the path through the
//! noise is as long as the linear one and the last frame leads back into
//! the first exactly: phase 1 is phase 0, bit for bit.
//!
//! Frames: frame `i` of `N` over `t0..t1` is at `t0 + (t1 - t0) * (i / N)`,
//! the end excluded (`N` frames cover the half-open range, so frame `N`
//! would be the next loop's frame 0). A `time` node used as a plain scalar
//! (anything but a 4D node's `w`) cannot loop; [`time_uses`] lists the uses
//! so callers can refuse `--loop` naming the node and key.

use crate::parse::{Arg, Graph};

/// The node type (and the implicit node name) of the bake's time.
pub const NODE: &str = "time";

/// The time a program is evaluated at (every row of a frame shares it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Time {
    /// The time value: what a `time` node outputs (rounded to f32) and the
    /// `w` of a 4D node reading it when not looping.
    pub t: f64,
    /// `Some` for a seamless loop.
    pub circle: Option<Circle>,
}

/// Where a looping frame sits on the loop's circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Position on the loop in turns, in `[0, 1)`.
    pub phase: f64,
    /// The circle's radius in domain units: the loop period over 2π.
    pub radius: f64,
}

impl Time {
    /// Time 0, not looping (the default of every program).
    pub const ZERO: Time = Time {
        t: 0.0,
        circle: None,
    };

    /// Time `t`, not looping.
    #[must_use]
    pub const fn at(t: f64) -> Time {
        Time { t, circle: None }
    }

    /// Time `t` on the loop of period `t1 - t0` starting at `t0`: the phase
    /// is `(t - t0) / (t1 - t0)` reduced to `[0, 1)`, so `t1` (and every
    /// whole number of periods away) gives exactly the time of `t0`.
    #[must_use]
    pub fn looped(t0: f64, t1: f64, t: f64) -> Time {
        Time::on_loop(t0, t1, (t - t0) / (t1 - t0))
    }

    /// The looping time at `turns` around the loop over `t0..t1`.
    fn on_loop(t0: f64, t1: f64, turns: f64) -> Time {
        let mut phase = turns.rem_euclid(1.0);
        // `rem_euclid` rounds tiny negative turns up to exactly 1.
        if phase >= 1.0 || !phase.is_finite() {
            phase = 0.0;
        }
        Time {
            t: t0 + (t1 - t0) * phase,
            circle: Some(Circle {
                phase,
                radius: (t1 - t0) / std::f64::consts::TAU,
            }),
        }
    }

    /// The `(z, w)` a 4D node reading the time samples at domain `z`:
    /// `(z, t)`, or on the loop's circle `(z + r cos 2πu, r sin 2πu)`.
    #[inline]
    #[must_use]
    pub fn zw(&self, z: f64) -> (f64, f64) {
        match self.circle {
            None => (z, self.t),
            Some(c) => {
                let (s, co) = (std::f64::consts::TAU * c.phase).sin_cos();
                (z + c.radius * co, c.radius * s)
            }
        }
    }
}

/// The frames of an animation: `count` frames over `t0..t1`, end excluded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frames {
    /// Time of frame 0.
    pub t0: f64,
    /// End of the range (the time frame `count` would have).
    pub t1: f64,
    /// Number of frames (at least 1).
    pub count: u32,
    /// A seamless loop of period `t1 - t0`.
    pub looped: bool,
}

impl Frames {
    /// The time of frame `i` (any `i`: frame `count` of a loop is frame 0).
    #[must_use]
    pub fn time(&self, i: u32) -> Time {
        let n = f64::from(self.count.max(1));
        if self.looped {
            let k = i % self.count.max(1);
            Time::on_loop(self.t0, self.t1, f64::from(k) / n)
        } else {
            Time::at(self.t0 + (self.t1 - self.t0) * (f64::from(i) / n))
        }
    }
}

/// One place a description reads the time.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TimeUse {
    /// The node reading it (or the output name, for an output showing the
    /// time).
    pub node: String,
    /// The key (`w`, or the input's key; `output` for an output).
    pub key: String,
    /// Whether it is the `w` of a node with a 4D form (which can loop).
    pub as_w: bool,
}

/// Every place `graph` reads the time, in node order.
#[must_use]
pub fn time_uses(graph: &Graph) -> Vec<TimeUse> {
    let is_time = |t: usize| graph.nodes[t].spec.name == NODE;
    let mut uses = Vec::new();
    for n in &graph.nodes {
        for (a, p) in n.args.iter().zip(n.spec.params) {
            if let Arg::Ref(t) = a {
                if is_time(*t) {
                    uses.push(TimeUse {
                        node: n.name.clone(),
                        key: p.name.to_owned(),
                        as_w: p.name == "w",
                    });
                }
            }
        }
    }
    for o in &graph.outputs {
        if is_time(o.node) {
            uses.push(TimeUse {
                node: o.name.clone(),
                key: "output".into(),
                as_w: false,
            });
        }
    }
    uses
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_spaced_over_the_half_open_range() {
        let f = Frames {
            t0: 1.0,
            t1: 3.0,
            count: 4,
            looped: false,
        };
        let t: Vec<f64> = (0..5).map(|i| f.time(i).t).collect();
        assert_eq!(t, [1.0, 1.5, 2.0, 2.5, 3.0]);
        assert!(f.time(2).circle.is_none());
        assert_eq!(f.time(0).zw(0.25), (0.25, 1.0));
    }

    /// The loop's frame `N` is its frame 0 bit for bit, and so is the time
    /// `t1` (and `t0 + k * period`) given directly.
    #[test]
    fn a_loop_returns_exactly_to_its_start() {
        for (t0, t1, n) in [
            (0.0, 1.0, 24),
            (0.1, 0.3, 7),
            (-5.0, 1e3, 100),
            (2.5, 2.75, 3),
        ] {
            let f = Frames {
                t0,
                t1,
                count: n,
                looped: true,
            };
            assert_eq!(f.time(n), f.time(0));
            assert_eq!(f.time(2 * n + 1), f.time(1));
            assert_eq!(Time::looped(t0, t1, t1), f.time(0));
            let z = 0.37;
            assert_eq!(
                f.time(0).zw(z),
                (z + (t1 - t0) / std::f64::consts::TAU, 0.0)
            );
            // Consecutive frames move by the same chord, the wrap included.
            let d = |a: Time, b: Time| {
                let ((z0, w0), (z1, w1)) = (a.zw(z), b.zw(z));
                ((z1 - z0).powi(2) + (w1 - w0).powi(2)).sqrt()
            };
            let step = d(f.time(0), f.time(1));
            assert!(step > 0.0);
            for i in 0..n {
                assert!((d(f.time(i), f.time(i + 1)) - step).abs() <= 1e-9 * (1.0 + step));
            }
        }
        // Phases stay in [0, 1) for times just below a whole period.
        let t = Time::looped(0.0, 1.0, -1e-17);
        assert_eq!(t.circle.map(|c| c.phase), Some(0.0));
    }
}
