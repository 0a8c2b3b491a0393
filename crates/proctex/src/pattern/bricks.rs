//! Running-bond bricks in the plane (lecture 6: simple geometric patterns).

use super::stripes::SquareWave;
use super::PatternError;
use crate::field::{Field, ValueGrad2};
use crate::param::{End, Range};
use glam::{DVec2, Vec2};

/// Bricks laid in rows: 1 on a brick, 0 in the mortar joints.
///
/// Row `j = floor(y / height)` is shifted by `j * row_offset` brick widths;
/// each brick cell `width x height` has a mortar joint of total width
/// `mortar` centred on its border. Output in `[0, 1]`; with a positive edge
/// width the joints have smoothstep edges and an analytic gradient (product
/// rule of the two square waves), otherwise the gradient is 0.
///
/// ```
/// use proctex::pattern::Bricks;
/// use proctex::field::Field;
/// let b = Bricks::classic();
/// assert_eq!(b.sample(glam::Vec2::new(0.5, 0.25)), 1.0); // inside a brick
/// assert_eq!(b.sample(glam::Vec2::new(0.0, 0.25)), 0.0); // a vertical joint
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bricks {
    size: DVec2,
    mortar: f64,
    row_offset: f64,
    wx: SquareWave,
    wy: SquareWave,
}

impl Bricks {
    /// The range of the row offset, in brick widths.
    pub const ROW_OFFSET: Range = Range::closed(0.0, 1.0);

    /// Bricks of `size` (domain units), joints `mortar` wide (less than both
    /// sides), rows shifted by `row_offset` brick widths (`[0, 1]`, 0.5 is
    /// running bond), joint edges `edge` domain units wide (`[0, mortar]`).
    ///
    /// # Errors
    /// [`PatternError::Range`] naming the parameter and its range.
    pub fn new(size: DVec2, mortar: f64, row_offset: f64, edge: f64) -> Result<Self, PatternError> {
        Range::positive().check("width", size.x)?;
        Range::positive().check("height", size.y)?;
        let min_side = size.x.min(size.y);
        // [0, min(width, height)).
        let mortar_range = Range {
            max_end: End::Open,
            ..Range::closed(0.0, min_side)
        };
        mortar_range.check("mortar", mortar)?;
        Self::ROW_OFFSET.check("row_offset", row_offset)?;
        Range::closed(0.0, mortar.min(min_side - mortar)).check("edge", edge)?;
        let wave = |side: f64| SquareWave::new((1.0 - mortar / side) as f32, edge / side);
        Ok(Bricks {
            size,
            mortar,
            row_offset,
            wx: wave(size.x)?,
            wy: wave(size.y)?,
        })
    }

    /// 1 x 0.5 bricks, 0.06 joints, running bond, slightly soft edges.
    #[must_use]
    pub fn classic() -> Self {
        Bricks::new(DVec2::new(1.0, 0.5), 0.06, 0.5, 0.02).expect("valid constants")
    }
}

impl Field<DVec2> for Bricks {
    fn sample(&self, p: Vec2) -> f32 {
        self.sample_grad64(p.as_dvec2()).value
    }
    fn sample64(&self, p: DVec2) -> f32 {
        self.sample_grad64(p).value
    }
    fn sample_grad(&self, p: Vec2) -> ValueGrad2 {
        self.sample_grad64(p.as_dvec2())
    }
    fn sample_grad64(&self, p: DVec2) -> ValueGrad2 {
        if !p.is_finite() {
            return ValueGrad2::constant(0.0);
        }
        let v = p.y / self.size.y;
        let row = v.floor();
        let u = p.x / self.size.x - row * self.row_offset;
        // Brick cell coordinate shifted so the joint is centred on the border.
        let (sx, dsx) = self.wx.eval(u - 0.5 * self.mortar / self.size.x);
        let (sy, dsy) = self.wy.eval(v - 0.5 * self.mortar / self.size.y);
        let g = DVec2::new(
            f64::from(dsx) / self.size.x * f64::from(sy),
            f64::from(sx) * f64::from(dsy) / self.size.y,
        );
        ValueGrad2::new(sx * sy, g.as_vec2())
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bricks_and_joints() {
        let b = Bricks::new(DVec2::new(1.0, 0.5), 0.1, 0.5, 0.0).unwrap();
        let at = |x: f64, y: f64| b.sample64(DVec2::new(x, y));
        assert_eq!(at(0.5, 0.25), 1.0);
        assert_eq!(at(0.96, 0.25), 0.0); // vertical joint of row 0
        assert_eq!(at(0.5, 0.02), 0.0); // horizontal joint
        assert_eq!(at(0.5, 0.49), 0.0);
        // Row 1 is shifted by half a brick: its joint is at x = 0.5.
        assert_eq!(at(0.5, 0.75), 0.0);
        assert_eq!(at(0.96, 0.75), 1.0);
        assert_eq!(at(f64::NAN, 0.75), 0.0);
        // Periodic over two rows and one width.
        for k in 0..100 {
            let p = DVec2::new(k as f64 * 0.0311, k as f64 * 0.0173);
            assert_eq!(b.sample64(p), b.sample64(p + DVec2::new(3.0, 1.0)));
        }
    }

    #[test]
    fn brick_params_are_checked() {
        assert!(matches!(
            Bricks::new(DVec2::new(0.0, 1.0), 0.1, 0.5, 0.0),
            Err(PatternError::Range(crate::param::RangeError {
                name: "width",
                ..
            }))
        ));
        assert!(matches!(
            Bricks::new(DVec2::ONE, 1.0, 0.5, 0.0),
            Err(PatternError::Range(crate::param::RangeError {
                name: "mortar",
                ..
            }))
        ));
        assert!(matches!(
            Bricks::new(DVec2::ONE, 0.1, 1.5, 0.0),
            Err(PatternError::Range(crate::param::RangeError {
                name: "row_offset",
                ..
            }))
        ));
        assert!(matches!(
            Bricks::new(DVec2::ONE, 0.1, 0.5, 0.2),
            Err(PatternError::Range(crate::param::RangeError {
                name: "edge",
                ..
            }))
        ));
    }

    #[test]
    fn soft_bricks_gradient_matches_fd() {
        let b = Bricks::classic();
        let h = 1e-5;
        for k in 0..400 {
            let p = DVec2::new(k as f64 * 0.0123, (k as f64 * 0.77).sin() * 2.0);
            let g = b.sample_grad64(p);
            assert!((0.0..=1.0).contains(&g.value));
            // Skip points within h of a row boundary (the row shift jumps there, inside the joint).
            let v = p.y / 0.5;
            if (v - v.round()).abs() < 1e-4 {
                continue;
            }
            for (e, gi) in [(DVec2::X, g.grad.x), (DVec2::Y, g.grad.y)] {
                let fd = (f64::from(b.sample64(p + e * h)) - f64::from(b.sample64(p - e * h)))
                    / (2.0 * h);
                // Central differences across the C1 kink at an edge's start
                // err by up to h * max|f''| / 2, with |f''| <= 6 / edge^2.
                let kink = h * 6.0 / (0.02f64 * 0.02) / 2.0;
                assert!(
                    (fd - f64::from(gi)).abs() < 2e-2 * (1.0 + fd.abs()) + kink,
                    "{p} {fd} {gi}"
                );
            }
        }
    }
}
