//! The core's checkerboard ([`proctex::pattern::Checker`]) in two colours,
//! box-filtered over the footprint with [`Checker::box_filtered`]: the box
//! is the footprint's axis-aligned extent in texture space
//! ([`TexCoord2::width`]). With zero footprint, or unfiltered, it is the
//! plain point-sampled checker.

use super::{ColorTex2, ScalarTex2, TexCoord2};
use glam::{DVec2, Vec2, Vec3};
use proctex::field::ValueGrad2;
use proctex::pattern::Checker;

/// A box-filtered two-colour checkerboard in `st`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilteredChecker {
    /// The cells (their size; the edge width is not used).
    pub checker: Checker,
    /// Colour of the cell at the origin (even `floor(s) + floor(t)`).
    pub a: Vec3,
    /// Colour of the odd cells.
    pub b: Vec3,
    /// When false, the footprint is ignored (point sampling, aliases).
    pub filtered: bool,
}

impl FilteredChecker {
    /// Unit cells in colours `a` (at the origin) and `b`.
    #[must_use]
    pub fn new(a: Vec3, b: Vec3, filtered: bool) -> Self {
        FilteredChecker {
            checker: Checker::classic(),
            a,
            b,
            filtered,
        }
    }

    /// The mix weight of colour `a` in `[0, 1]` (1 on `a` cells).
    #[must_use]
    pub fn weight(&self, tc: &TexCoord2) -> f64 {
        let w = if self.filtered {
            tc.width()
        } else {
            DVec2::ZERO
        };
        self.checker.box_filtered(tc.st, w)
    }
}

impl ColorTex2 for FilteredChecker {
    fn color(&self, tc: &TexCoord2) -> Vec3 {
        let k = self.weight(tc) as f32;
        self.b + (self.a - self.b) * k
    }
}

impl ScalarTex2 for FilteredChecker {
    fn value(&self, tc: &TexCoord2) -> f32 {
        self.weight(tc) as f32
    }
    fn grad(&self, tc: &TexCoord2) -> ValueGrad2 {
        // Piecewise constant: zero gradient almost everywhere.
        ValueGrad2::new(self.value(tc), Vec2::ZERO)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(st: DVec2, w: f64) -> TexCoord2 {
        TexCoord2 {
            st,
            dstdx: DVec2::new(w, 0.0),
            dstdy: DVec2::new(0.0, w),
            ..TexCoord2::default()
        }
    }

    #[test]
    fn filters_over_the_footprint_unless_unfiltered() {
        let c = FilteredChecker::new(Vec3::ONE, Vec3::ZERO, true);
        let tc = at(DVec2::new(0.3, 0.7), 0.5);
        assert_eq!(
            c.weight(&tc),
            Checker::classic().box_filtered(tc.st, DVec2::splat(0.5))
        );
        assert!((c.weight(&at(DVec2::new(0.37, 0.81), 40.0)) - 0.5).abs() < 0.02);
        assert_eq!(c.weight(&at(DVec2::new(0.5, 0.5), 0.0)), 1.0);
        assert_eq!(c.color(&at(DVec2::new(1.5, 0.5), 0.0)), Vec3::ZERO);
        let un = FilteredChecker {
            filtered: false,
            ..c
        };
        assert_eq!(un.weight(&at(DVec2::new(0.5, 0.5), 40.0)), 1.0);
        assert_eq!(c.weight(&at(DVec2::splat(f64::NAN), 1.0)), 0.5);
    }
}
