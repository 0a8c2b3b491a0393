//! The lattice kernels: what a lattice noise *is*, below the noise types and
//! the SIMD layer.
//!
//! Each lattice noise (`noise::{perlin, improved, value, white}`) validates
//! its parameters and hands down a [`Lattice`]: a small plain description
//! (kind, seed, frequency, period, normalisation). This module holds the
//! scalar reference evaluation of such a description, one cell at a time
//! ([`Lattice::eval`]) and at a point ([`Lattice::sample64`] and friends);
//! `crate::simd` evaluates the same description over lines and point sets
//! with vector kernels that reproduce the reference bit for bit. Neither
//! layer knows the noise types.
//!
//! # Entry points (the same for every lattice noise)
//! `sample(p)` scales `p` by the frequency in f32, `sample64(p)` in f64; the
//! scaled point `q` is split into a wrapping `i32` cell and an f32 fraction
//! ([`crate::lattice`]) and the kernel works on `(cell, frac)` only. If any
//! component of `q` is NaN or infinite the result is exactly `0` with a zero
//! gradient. Gradients are analytic, in field units (chain rule: the lattice
//! gradient times the frequency).

pub(crate) mod gradient;
pub(crate) mod simplex;
pub(crate) mod simplex_grads;
pub(crate) mod value;

use crate::hash::{hash_cell, to_signed_unit};
use crate::interp::Interp;
use crate::lattice::{Cell, Period};
use gradient::{gradient_core, improved_gradient, lecture_node, lecture_weights};

/// Which lattice function a [`Lattice`] evaluates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// The lecture's Perlin noise: random unit gradients plus node values
    /// of amplitude `amp`, cubic weights.
    Perlin {
        /// Node value amplitude (`0` = classic gradient noise).
        amp: f32,
    },
    /// Improved Perlin noise: fixed gradient sets, quintic weights.
    Improved,
    /// Value noise with the given interpolation kernel.
    Value(Interp),
    /// Hash white noise: one value per cell.
    White,
}

/// A lattice noise's description: everything its value depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lattice<const D: usize> {
    pub kind: Kind,
    /// The seed hashed to 32 bits.
    pub seed: u32,
    /// Lattice cells per field unit (f64 entry points).
    pub freq: f64,
    /// The same in f32 (f32 entry points, gradient scale).
    pub freq32: f32,
    /// Periods per axis (0 = none).
    pub period: Period<D>,
    /// Output scale of the raw sum (1 for value and white noise).
    pub norm: f32,
}

/// The node `cell + offset` (wrapping), reduced by the period on each
/// periodic axis.
#[inline(always)]
pub(crate) fn node<const D: usize>(period: &Period<D>, cell: [i32; D], off: [i32; D]) -> [i32; D] {
    std::array::from_fn(|i| period.wrap(i, cell[i].wrapping_add(off[i])))
}

impl<const D: usize> Lattice<D> {
    /// Value and lattice-unit gradient on one cell (the reference every
    /// kernel reproduces).
    #[inline(always)]
    pub(crate) fn eval(&self, cell: [i32; D], frac: [f32; D]) -> (f32, [f32; D]) {
        let (seed, period) = (self.seed, &self.period);
        let hash = |off: [i32; D]| hash_cell(seed, node(period, cell, off));
        match self.kind {
            Kind::Perlin { amp } => {
                let corner = |off| lecture_node::<D>(hash(off), amp);
                let (v, g) = gradient_core(frac, lecture_weights, corner);
                (v * self.norm, g.map(|x| x * self.norm))
            }
            Kind::Improved => {
                let corner = |off| (improved_gradient::<D>(hash(off)), 0.0);
                let (v, g) = gradient_core(frac, crate::interp::quintic, corner);
                (v * self.norm, g.map(|x| x * self.norm))
            }
            Kind::Value(k) => value::value_interp(k, frac, |off| to_signed_unit(hash(off))),
            Kind::White => (to_signed_unit(hash([0; D])), [0.0; D]),
        }
    }

    /// Value and field-unit gradient at an f32 point.
    #[inline(always)]
    pub(crate) fn grad32(&self, p: [f32; D]) -> (f32, [f32; D]) {
        let q = p.map(|x| x * self.freq32);
        if !q.iter().all(|x| x.is_finite()) {
            return (0.0, [0.0; D]);
        }
        let c = Cell::from_f32(q);
        let (v, g) = self.eval(c.cell, c.frac);
        (v, g.map(|x| x * self.freq32))
    }

    /// Value and field-unit gradient at an f64 point (split in f64).
    #[inline(always)]
    pub(crate) fn grad64(&self, p: [f64; D]) -> (f32, [f32; D]) {
        let q = p.map(|x| x * self.freq);
        if !q.iter().all(|x| x.is_finite()) {
            return (0.0, [0.0; D]);
        }
        let c = Cell::from_f64(q);
        let (v, g) = self.eval(c.cell, c.frac);
        (v, g.map(|x| x * self.freq32))
    }

    /// The value at an f32 point (the reference of the f32 entry; the
    /// noises run `simd::points::one32`).
    #[cfg(test)]
    #[inline(always)]
    pub(crate) fn sample32(&self, p: [f32; D]) -> f32 {
        self.grad32(p).0
    }

    /// The value at an f64 point.
    #[inline(always)]
    pub(crate) fn sample64(&self, p: [f64; D]) -> f32 {
        self.grad64(p).0
    }
}
