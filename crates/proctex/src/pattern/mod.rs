//! Simple geometric patterns (lecture 6): checkerboard, regular stripes and
//! bricks.
//!
//! Every pattern is a scalar field in `[0, 1]` built from a 1D square wave
//! ([`stripes::SquareWave`]). The hard-edged versions are piecewise constant:
//! their gradient is 0 almost everywhere (the jumps are not differentiable and
//! report 0 too). With a positive edge width, each jump becomes a smoothstep
//! ramp of that width centred on the edge, so the pattern is C1 and its
//! gradient is analytic.
//!
//! Non-finite coordinates give 0 with a zero gradient.

pub mod bricks;
pub mod checker;
pub mod stripes;

use crate::param::RangeError;

pub use bricks::Bricks;
pub use checker::Checker;
pub use stripes::{SquareWave, Stripes};

/// A pattern parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PatternError {
    /// A numeric parameter is outside its range.
    #[error(transparent)]
    Range(#[from] RangeError),
    /// A direction must be finite and non-zero.
    #[error("direction must be finite and non-zero")]
    Direction,
}
