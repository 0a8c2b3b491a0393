//! # proctex: procedural, solid and table textures
//!
//! The core library of the proctex texturing system. Everything is a *field*
//! (see [`field`]): a pure, deterministic function from a 2D or 3D point to a
//! scalar or a linear-RGB colour.
//!
//! ```
//! use proctex::field::{Field, FnField};
//! let f = FnField(|p: glam::DVec2| (p.x + p.y) as f32);
//! assert_eq!(f.sample(glam::Vec2::new(1.0, 2.0)), 3.0);
//! ```
//!
//! Module map (one concept a file, a folder a stage):
//! - [`seed`], [`hash`], [`lattice`]: randomness and the integer lattice;
//! - [`field`]: the scalar/colour field traits and their batch paths;
//! - [`color`]: sRGB and colour ramps;
//! - [`raster`]: parallel, deterministic rasterisation into pixel buffers;
//! - [`interp`]: 1D interpolation kernels shared by lattice noise and tables;
//! - [`noise`]: white, value, Perlin, improved Perlin, sparse convolution, Gabor;
//! - [`fractal`]: fractal sums (fBm, turbulence, ridged) and escape-time sets;
//! - [`pattern`]: checkerboard, stripes;
//! - [`solid`]: wood, marble, clouds;
//! - [`spectral`]: Fourier synthesis and the spectrum analyser;
//! - [`table`]: image (table) textures, wrap modes, interpolation, mipmaps;
//! - [`mapping`]: inverse mapping functions;
//! - [`reaction`]: reaction-diffusion tables;
//! - [`erosion`]: hydraulic and thermal erosion of a height grid;
//! - [`bump`]: Blinn's bump mapping;
//! - [`input`]: bounded reading of input files and decode memory budgets;
//! - [`warp`]: domain warping (gradient, fractal and nested warps).

#![warn(missing_docs)]

pub mod bump;
pub mod color;
pub mod encode;
pub mod erosion;
pub mod field;
pub mod fractal;
pub mod hash;
pub mod input;
pub mod interp;
pub(crate) mod kernel;
pub mod lattice;
pub mod mapping;
pub mod noise;
pub mod param;
pub mod pattern;
pub mod raster;
pub mod reaction;
pub mod seed;
pub mod simd;
pub mod solid;
pub mod spectral;
pub mod table;
pub mod warp;

pub use field::{
    ColorField, Field, Line, Point, Reseed, ValueGrad, ValueGrad2, ValueGrad3, ValueGrad4,
};
pub use glam;
pub use lattice::{Cell, Period};
pub use param::{Range, RangeError};
pub use seed::Seed;

/// The README's code blocks, compiled and run as doctests so the library
/// example there stays true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
