//! Noise functions (lecture 8): white noise, lattice value noise, Perlin
//! gradient noise (the lecture's form and Perlin 2002), Lewis sparse
//! convolution and Gabor noise.

pub(crate) mod common;
pub mod gabor;
pub mod improved;
pub(crate) mod impulses;
pub mod perlin;
pub mod sparse;
pub mod value;
pub mod white;

pub use common::NoiseError;
