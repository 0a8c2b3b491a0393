//! Simple geometric patterns (lecture 6): checkerboard, stripes.

pub mod checker;
pub mod stripes;
