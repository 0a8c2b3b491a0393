//! Solid (3D) textures (lecture 3, 9, 10): wood, marble, clouds and their
//! building blocks.
//!
//! A solid texture maps a point of space straight to a colour; no inverse
//! mapping is needed. Wood and marble follow the lecture: a simple distance
//! `D` (from a trunk axis, from a layer plane, [`distance`]) is perturbed by
//! noise or turbulence and sent through a colour ramp `B`
//! ([`crate::color::ramp`]).

pub mod clouds;
pub mod distance;
pub mod marble;
pub mod wood;

pub use distance::{AxisDistance, PlaneDistance};

/// A solid-texture parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolidError {
    /// A direction or normal must be finite and non-zero.
    #[error("{0} must be finite and non-zero")]
    Direction(&'static str),
    /// A point must be finite.
    #[error("{0} must be finite")]
    Point(&'static str),
    /// A numeric parameter is out of range.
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
