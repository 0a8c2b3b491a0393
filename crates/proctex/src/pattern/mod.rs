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

pub use bricks::Bricks;
pub use checker::Checker;
pub use stripes::{SquareWave, Stripes};

/// A pattern parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PatternError {
    /// A period or size must be finite and `> 0`.
    #[error("{name} = {value}: must be finite and > 0")]
    Size {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The duty cycle must be in `[0, 1]`.
    #[error("duty = {0}: must be in [0, 1]")]
    Duty(f32),
    /// The edge width must be in `[0, max]`.
    #[error("{name} = {value}: must be in [0, {max}]")]
    Edge {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The largest allowed value for the other parameters given.
        max: f64,
    },
    /// A direction must be finite and non-zero.
    #[error("direction must be finite and non-zero")]
    Direction,
    /// Another parameter must be finite and within its range.
    #[error("{name} = {value}: must be finite and in {range}")]
    Range {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range, as text.
        range: &'static str,
    },
}
