//! Splitting a point into an integer lattice cell and a fractional offset,
//! and wrapping cells for periodic (tileable) variants.
//!
//! Lattice noises never see raw coordinates: they see a [`Cell`]
//! (wrapping `i32` cell index plus `f32` fraction in `[0, 1)`). The f64 entry
//! points split in double precision, so at `|x| ~ 1e9` the fraction still has
//! ~24 bits of detail; the cell index wraps modulo 2^32 (the field repeats with
//! that period, far beyond anything a texture needs).
//!
//! # Non-finite input
//! A NaN or infinite coordinate yields cell 0 and fraction 0 on that axis (the
//! lattice origin), which every lattice noise documents as its NaN behaviour:
//! finite output (0 for gradient noises), never a panic.

/// A point split into a wrapping `i32` lattice cell and an `f32` fraction
/// in `[0, 1)` per axis (`D` axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell<const D: usize> {
    /// The cell index (`floor`), wrapped modulo 2^32.
    pub cell: [i32; D],
    /// The fraction `q - floor(q)` in `[0, 1)`.
    pub frac: [f32; D],
}

/// The split of one f32 coordinate (non-finite: the origin).
#[inline(always)]
pub(crate) fn split32(x: f32) -> (i32, f32) {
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

/// The split of one f64 coordinate in double precision (non-finite: the
/// origin).
#[inline(always)]
pub(crate) fn split64(x: f64) -> (i32, f32) {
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

/// Below this `|q|` (2^51) a split may take the fast integer conversion:
/// `floor(q) + MAGIC` holds the cell in its low mantissa bits. The SIMD
/// kernels run the scalar split beyond it (and for non-finite input).
pub(crate) const FAST_SPLIT: f64 = 2_251_799_813_685_248.0;

/// `1.5 * 2^52`: added to an integer-valued f64 below [`FAST_SPLIT`] in
/// magnitude, it leaves the integer's two's complement in the low mantissa
/// bits.
pub(crate) const MAGIC: f64 = 6_755_399_441_055_744.0;

impl<const D: usize> Cell<D> {
    /// Splits an f32 point (each axis independently; NaN/inf -> 0).
    #[inline(always)]
    #[must_use]
    pub fn from_f32(p: [f32; D]) -> Self {
        let s = p.map(split32);
        Cell {
            cell: s.map(|c| c.0),
            frac: s.map(|c| c.1),
        }
    }

    /// Splits an f64 point in double precision (full fraction detail at
    /// `|x| ~ 1e9`; NaN/inf -> 0).
    #[inline(always)]
    #[must_use]
    pub fn from_f64(p: [f64; D]) -> Self {
        let s = p.map(split64);
        Cell {
            cell: s.map(|c| c.0),
            frac: s.map(|c| c.1),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_basic() {
        let c = Cell::from_f32([1.25, -0.75]);
        assert_eq!(c.cell, [1, -1]);
        assert_eq!(c.frac, [0.25, 0.25]);
    }

    #[test]
    fn split_tiny_negative_stays_in_unit_interval() {
        let c = Cell::from_f32([-1e-12, 0.0]);
        assert!(c.frac[0] < 1.0 && c.frac[0] >= 0.0);
        let c = Cell::from_f64([-1e-30, 0.0]);
        assert!(c.frac[0] < 1.0 && c.frac[0] >= 0.0);
    }

    #[test]
    fn split_large_f64_keeps_fraction() {
        let c = Cell::from_f64([1e9 + 0.375, -1e9 - 0.25, 0.5]);
        assert_eq!(c.cell[0], 1_000_000_000);
        assert_eq!(c.frac[0], 0.375);
        assert_eq!(c.cell[1], -1_000_000_001);
        assert_eq!(c.frac[1], 0.75);
    }

    #[test]
    fn non_finite_goes_to_origin() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let c = Cell::from_f64([v, v]);
            assert_eq!(c.cell, [0, 0]);
            assert_eq!(c.frac, [0.0, 0.0]);
        }
        let c = Cell::from_f32([f32::NAN, 2.5, f32::INFINITY]);
        assert_eq!(c.cell, [0, 2, 0]);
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
