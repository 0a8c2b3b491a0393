//! Splitting a point into an integer lattice cell and a fractional offset,
//! and wrapping cells for periodic (tileable) variants.
//!
//! Lattice noises never see raw coordinates: they see a [`Cell2`]/[`Cell3`]
//! (wrapping `i32` cell index plus `f32` fraction in `[0, 1)`). The f64 entry
//! points split in double precision, so at `|x| ~ 1e9` the fraction still has
//! ~24 bits of detail; the cell index wraps modulo 2^32 (the field repeats with
//! that period, far beyond anything a texture needs).
//!
//! # Non-finite input
//! A NaN or infinite coordinate yields cell 0 and fraction 0 on that axis (the
//! lattice origin), which every lattice noise documents as its NaN behaviour:
//! finite output (0 for gradient noises), never a panic.

use glam::{DVec2, DVec3, IVec2, IVec3, Vec2, Vec3};

/// A 2D point as lattice cell + fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell2 {
    /// Integer cell (the lattice node at the lower-left corner).
    pub cell: IVec2,
    /// Offset inside the cell, each component in `[0, 1)`.
    pub frac: Vec2,
}

/// A 3D point as lattice cell + fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell3 {
    /// Integer cell.
    pub cell: IVec3,
    /// Offset inside the cell, each component in `[0, 1)`.
    pub frac: Vec3,
}

#[inline(always)]
fn split32(x: f32) -> (i32, f32) {
    if !x.is_finite() {
        return (0, 0.0);
    }
    let f = x.floor();
    let mut fr = x - f;
    // x - floor(x) can round up to exactly 1.0 for tiny negative x.
    if fr >= 1.0 {
        fr = 0.0;
        return ((f as i64 + 1) as i32, fr);
    }
    // `as i64` saturates; `as i32` of that wraps, keeping the lattice periodic.
    ((f as i64) as i32, fr)
}

#[inline(always)]
fn split64(x: f64) -> (i32, f32) {
    if !x.is_finite() {
        return (0, 0.0);
    }
    let f = x.floor();
    let mut fr = (x - f) as f32;
    let mut c = f as i64;
    if fr >= 1.0 {
        fr = 0.0;
        c = c.wrapping_add(1);
    }
    (c as i32, fr)
}

impl Cell2 {
    /// Splits an f32 point.
    #[inline(always)]
    #[must_use]
    pub fn from_f32(p: Vec2) -> Self {
        let (cx, fx) = split32(p.x);
        let (cy, fy) = split32(p.y);
        Cell2 {
            cell: IVec2::new(cx, cy),
            frac: Vec2::new(fx, fy),
        }
    }

    /// Splits an f64 point (full precision of the fraction at large `|p|`).
    #[inline(always)]
    #[must_use]
    pub fn from_f64(p: DVec2) -> Self {
        let (cx, fx) = split64(p.x);
        let (cy, fy) = split64(p.y);
        Cell2 {
            cell: IVec2::new(cx, cy),
            frac: Vec2::new(fx, fy),
        }
    }
}

impl Cell3 {
    /// Splits an f32 point.
    #[inline(always)]
    #[must_use]
    pub fn from_f32(p: Vec3) -> Self {
        let (cx, fx) = split32(p.x);
        let (cy, fy) = split32(p.y);
        let (cz, fz) = split32(p.z);
        Cell3 {
            cell: IVec3::new(cx, cy, cz),
            frac: Vec3::new(fx, fy, fz),
        }
    }

    /// Splits an f64 point.
    #[inline(always)]
    #[must_use]
    pub fn from_f64(p: DVec3) -> Self {
        let (cx, fx) = split64(p.x);
        let (cy, fy) = split64(p.y);
        let (cz, fz) = split64(p.z);
        Cell3 {
            cell: IVec3::new(cx, cy, cz),
            frac: Vec3::new(fx, fy, fz),
        }
    }
}

/// An optional integer period per axis, in lattice cells. `0` on an axis means
/// "not periodic" on that axis.
///
/// With period `P` on x, a lattice noise hashes cell `x mod P` instead of `x`,
/// so `f(x + P) == f(x)` bit for bit wherever `x` and `x + P` split into the
/// same fraction (every lattice-aligned grid, e.g. pixel centres of an image
/// whose size is a multiple of `P`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Period<const D: usize>(pub [u32; D]);

impl<const D: usize> Default for Period<D> {
    fn default() -> Self {
        Self::NONE
    }
}

impl<const D: usize> Period<D> {
    /// No periodicity on any axis.
    pub const NONE: Self = Period([0; D]);

    /// The same period on every axis.
    #[must_use]
    pub const fn splat(p: u32) -> Self {
        Period([p; D])
    }

    /// True when at least one axis is periodic.
    #[must_use]
    pub fn is_periodic(&self) -> bool {
        self.0.iter().any(|&p| p != 0)
    }

    /// Wraps a cell coordinate on `axis` into `[0, P)` (identity when `P = 0`).
    #[inline(always)]
    #[must_use]
    pub fn wrap(&self, axis: usize, c: i32) -> i32 {
        let p = self.0[axis];
        if p == 0 {
            c
        } else {
            (c as i64).rem_euclid(p as i64) as i32
        }
    }
}

/// Wraps a 2D cell.
#[inline(always)]
#[must_use]
pub fn wrap2(period: &Period<2>, c: IVec2) -> IVec2 {
    IVec2::new(period.wrap(0, c.x), period.wrap(1, c.y))
}

/// Wraps a 3D cell.
#[inline(always)]
#[must_use]
pub fn wrap3(period: &Period<3>, c: IVec3) -> IVec3 {
    IVec3::new(
        period.wrap(0, c.x),
        period.wrap(1, c.y),
        period.wrap(2, c.z),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_basic() {
        let c = Cell2::from_f32(Vec2::new(1.25, -0.75));
        assert_eq!(c.cell, IVec2::new(1, -1));
        assert_eq!(c.frac, Vec2::new(0.25, 0.25));
    }

    #[test]
    fn split_tiny_negative_stays_in_unit_interval() {
        let c = Cell2::from_f32(Vec2::new(-1e-12, 0.0));
        assert!(c.frac.x < 1.0 && c.frac.x >= 0.0);
        let c = Cell2::from_f64(DVec2::new(-1e-30, 0.0));
        assert!(c.frac.x < 1.0 && c.frac.x >= 0.0);
    }

    #[test]
    fn split_large_f64_keeps_fraction() {
        let c = Cell3::from_f64(DVec3::new(1e9 + 0.375, -1e9 - 0.25, 0.5));
        assert_eq!(c.cell.x, 1_000_000_000);
        assert_eq!(c.frac.x, 0.375);
        assert_eq!(c.cell.y, -1_000_000_001);
        assert_eq!(c.frac.y, 0.75);
    }

    #[test]
    fn non_finite_goes_to_origin() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let c = Cell2::from_f64(DVec2::new(v, v));
            assert_eq!(c.cell, IVec2::ZERO);
            assert_eq!(c.frac, Vec2::ZERO);
        }
        let c = Cell3::from_f32(Vec3::new(f32::NAN, 2.5, f32::INFINITY));
        assert_eq!(c.cell, IVec3::new(0, 2, 0));
    }

    #[test]
    fn period_wraps() {
        let p = Period::<2>([4, 0]);
        assert_eq!(p.wrap(0, -1), 3);
        assert_eq!(p.wrap(0, 9), 1);
        assert_eq!(p.wrap(1, -7), -7);
        assert!(p.is_periodic());
        assert!(!Period::<3>::NONE.is_periodic());
    }
}
