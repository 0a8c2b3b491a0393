//! Compiling a [`Graph`] into a [`Program`]: a flat list of ops over typed
//! slot indices, evaluated one image row at a time into scratch buffers
//! ([`Rows`]). No map look-ups or strings happen per sample; constants live
//! in slots filled once per scratch.
//!
//! Gradients (with respect to the image-plane domain coordinates x, y) are
//! compiled on request: a node's *grad variant* runs every op's analytic
//! `run_grad`; when any op on the path has no analytic gradient, the value
//! is compiled four more times on shifted coordinates and a central
//! difference (step [`proctex::field::FD_STEP`]) is used instead.

use crate::spec::ValueType;
use crate::time::Time;
use glam::{DVec2, DVec3, Vec2, Vec3};
use proctex::Seed;

mod args;
mod builder;
mod ops;
mod program;

pub use args::Args;
pub use builder::Builder;
pub(crate) use program::find_output;
pub use program::{Encoding, Program, ProgramOutput, Solid};

/// A typed slot: index into the scalar, colour or point pool.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Slot {
    /// Value type.
    pub ty: ValueType,
    /// Index into that type's pool.
    pub idx: usize,
}

/// Scratch buffers for one row: every slot's values (and gradients where
/// compiled), plus the row's geometry.
#[derive(Clone, Debug)]
pub struct Rows {
    /// Samples in the row.
    pub len: usize,
    /// Scalar slots.
    pub s: Vec<Vec<f32>>,
    /// Colour slots (linear RGB).
    pub c: Vec<Vec<Vec3>>,
    /// Point slots.
    pub p: Vec<Vec<DVec3>>,
    /// Scalar gradients d/dx, d/dy (empty for slots without gradients).
    pub sg: Vec<Vec<Vec2>>,
    /// Point Jacobians [dp/dx, dp/dy] (empty for slots without gradients).
    pub pj: Vec<Vec<[DVec3; 2]>>,
    /// Domain x of the first sample.
    pub x0: f64,
    /// Domain step between samples.
    pub dx: f64,
    /// Domain y of the row.
    pub y: f64,
    /// Domain z of the row: `None` for the file's `z` (image bakes), `Some`
    /// when the program is evaluated at 3D points ([`Solid`]).
    pub z: Option<f64>,
    /// Explicit base points (arbitrary-point evaluation): when not empty,
    /// sample `i` is at `base[i]` instead of `(x0 + i dx, y)`, its `z`
    /// taken from the point when `z` is `Some` (solids).
    pub base: Vec<DVec3>,
    /// The time the row is evaluated at (`time` nodes, 4D `w = "time"`).
    pub time: Time,
    /// Added to a row's base coordinates (`(x0 + i dx) + shift.x`, `y +
    /// shift.y`) before any finite-difference offset: zero except in rows
    /// an op evaluates at offsets of its own row
    /// ([`Program::rows_scalar_shifted`]).
    pub shift: DVec2,
}

impl Rows {
    /// A row over the point slot 0 = `p` with base step `dx`, no other
    /// slot, at time zero (tests fill in the slots they need).
    #[cfg(test)]
    pub(crate) fn at_points(p: Vec<DVec3>, dx: f64) -> Rows {
        Rows {
            len: p.len(),
            s: vec![],
            c: vec![],
            p: vec![p],
            sg: vec![],
            pj: vec![],
            x0: 0.0,
            dx,
            y: 0.0,
            z: None,
            base: Vec::new(),
            time: Time::ZERO,
            shift: DVec2::ZERO,
        }
    }
    /// Takes scalar slot `i` out (to write it while reading others).
    #[inline]
    pub fn take_s(&mut self, i: usize) -> Vec<f32> {
        std::mem::take(&mut self.s[i])
    }
    /// Takes colour slot `i` out.
    #[inline]
    pub fn take_c(&mut self, i: usize) -> Vec<Vec3> {
        std::mem::take(&mut self.c[i])
    }
    /// Takes point slot `i` out.
    #[inline]
    pub fn take_p(&mut self, i: usize) -> Vec<DVec3> {
        std::mem::take(&mut self.p[i])
    }
    /// Takes scalar gradient slot `i` out.
    #[inline]
    pub fn take_sg(&mut self, i: usize) -> Vec<Vec2> {
        std::mem::take(&mut self.sg[i])
    }
    /// Takes point Jacobian slot `i` out.
    #[inline]
    pub fn take_pj(&mut self, i: usize) -> Vec<[DVec3; 2]> {
        std::mem::take(&mut self.pj[i])
    }
}

/// One step of a program: reads some slots, writes one.
pub trait Op: Send + Sync {
    /// Computes values for the whole row.
    fn run(&self, r: &mut Rows);
    /// Computes values and analytic gradients (only called when
    /// [`Op::analytic`] is true).
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
    }
    /// Whether `run_grad` is analytic.
    fn analytic(&self) -> bool {
        false
    }
}

/// Options of a compilation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The bake's `--seed`; each node's own `seed` is derived from it.
    pub seed: Seed,
    /// `Some(extent)` for `--tileable`: the domain rectangle
    /// `[0, extent.x] x [0, extent.y]` must tile.
    pub tile: Option<DVec2>,
}

impl std::default::Default for Options {
    fn default() -> Self {
        Options {
            seed: Seed(0),
            tile: None,
        }
    }
}
