//! A procedural uv test grid: 4 x 4 cells, red growing with `s`, green
//! with `1 - t` (so the image's bottom-left is dark and the top-right
//! yellow), light grid lines, and an "F" glyph in every cell that shows at a
//! glance whether a mapping mirrors or rotates the image.

use glam::{DVec2, Vec3};
use proctex::field::ColorField;

/// The uv test grid on the unit square, repeating outside it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UvGrid;

const CELLS: f64 = 4.0;

impl ColorField<DVec2> for UvGrid {
    fn color(&self, p: DVec2) -> Vec3 {
        if !p.is_finite() {
            return Vec3::ZERO;
        }
        let q = DVec2::new(p.x.rem_euclid(1.0), p.y.rem_euclid(1.0));
        let cell = (q * CELLS).floor();
        let f = q * CELLS - cell;
        // Cell colour from its position; alternate brightness like a checker.
        let base = Vec3::new(
            ((cell.x + 0.5) / CELLS) as f32,
            (1.0 - (cell.y + 0.5) / CELLS) as f32,
            0.15,
        );
        let odd = (cell.x + cell.y) as i64 % 2 == 1;
        let mut c = if odd { base * 0.6 } else { base };
        let line = 0.04;
        if f.x < line || f.y < line || f.x > 1.0 - line || f.y > 1.0 - line {
            c = Vec3::splat(0.9);
        }
        // "F": a vertical bar and two arms pointing right (+s), top arm at
        // the top (-t).
        let in_rect =
            |x0: f64, y0: f64, x1: f64, y1: f64| f.x >= x0 && f.x < x1 && f.y >= y0 && f.y < y1;
        if in_rect(0.3, 0.2, 0.42, 0.8)
            || in_rect(0.3, 0.2, 0.72, 0.32)
            || in_rect(0.3, 0.45, 0.6, 0.57)
        {
            c = Vec3::splat(0.02);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_layout() {
        let g = UvGrid;
        // Cell centres away from the glyph: red grows with s.
        let left = g.color(DVec2::new(0.8 / 4.0, 0.9 / 4.0 + 0.5));
        let right = g.color(DVec2::new(3.8 / 4.0, 0.9 / 4.0 + 0.5));
        assert!(right.x > left.x);
        // The glyph is dark, the lines light; periodic.
        assert!(g.color(DVec2::new(0.35 / 4.0, 0.5 / 4.0)).x < 0.05);
        assert!(g.color(DVec2::new(0.0, 0.3)).x > 0.8);
        assert_eq!(
            g.color(DVec2::new(0.3, 0.2)),
            g.color(DVec2::new(1.3, -0.8))
        );
    }
}
