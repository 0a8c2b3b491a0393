//! Reaction-diffusion tables (lecture 4 "mixed methods", 6 "animal skin"):
//! an expensive simulation run once, its result kept as a table texture
//! ([`crate::table::Texture`]) and then mapped, interpolated or used as a
//! bump height like any other texture.
//!
//! - [`gray_scott`]: the Gray-Scott model (Pearson 1993): spots, stripes,
//!   labyrinths, depending on feed and kill rates;
//! - [`turing`]: Turing's two-morphogen model as Turk (1991) used it for
//!   animal skins (spots that become stripes as the reaction slows);
//! - [`grid`]: the periodic grid (the result tiles), the isotropic 9-point
//!   Laplacian, the parallel explicit-Euler stepper and its stability
//!   bound.
//!
//! # Stability (the CFL-type condition)
//! Both models are integrated with explicit Euler steps of size `dt` on a
//! grid of unit spacing (one texel). For the diffusion part the scheme is
//! stable iff `dt * D * |lambda_min| <= 2` for every diffusion rate `D`,
//! where `lambda_min = -16/3` is the most negative eigenvalue of the
//! 9-point Laplacian (at the checkerboard mode). Hence
//!
//! ```text
//!     dt * max(D) <= 3/8
//! ```
//!
//! Each model adds a bound on its reaction rates (see its file). Parameters
//! outside the bounds are rejected with [`ReactionError::Unstable`] naming
//! the bound; as a safety net the state is checked every
//! [`grid::CHECK_EVERY`] steps and a run that still blows up stops with
//! [`ReactionError::Diverged`] instead of producing NaN.
//!
//! # Determinism
//! The initial state is drawn from the seed with the integer hash; every
//! step reads only the previous state, so the result is bit-identical for
//! any thread count.

pub mod gray_scott;
pub mod grid;
pub mod turing;

pub use gray_scott::GrayScott;
pub use turing::Turing;

/// Why a reaction-diffusion run was refused or stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReactionError {
    /// A parameter is outside its allowed range.
    #[error(transparent)]
    Range(#[from] crate::param::RangeError),
    /// The explicit scheme would be unstable for these parameters.
    #[error(
        "unstable reaction-diffusion parameters: {bound} is {value:.4}, must be <= {limit} ({why})"
    )]
    Unstable {
        /// The bounded quantity (`dt * max(du, dv)`).
        bound: &'static str,
        /// Its value.
        value: f64,
        /// Its limit.
        limit: f64,
        /// Where the bound comes from.
        why: &'static str,
    },
    /// The state left the finite range during the run.
    #[error("reaction-diffusion diverged at step {step} (values left [-1e6, 1e6]); reduce dt")]
    Diverged {
        /// The step at which divergence was detected.
        step: u32,
    },
}

/// The range of a grid side (`width`, `height`): `[3, 4096]`.
pub const SIDE: crate::param::Range = crate::param::Range::closed(3.0, grid::MAX_SIDE as f64);

/// Checks `value <= limit`.
pub(crate) fn check_bound(
    bound: &'static str,
    value: f64,
    limit: f64,
    why: &'static str,
) -> Result<(), ReactionError> {
    if value <= limit {
        Ok(())
    } else {
        Err(ReactionError::Unstable {
            bound,
            value,
            limit,
            why,
        })
    }
}
