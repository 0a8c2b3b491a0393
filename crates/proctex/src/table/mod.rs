//! Table (bitmap) textures (lecture 4.1, 5): a prepared array of texels,
//! sampled at arbitrary points with a chosen interpolation.
//!
//! - [`texture`]: the texel table and the texel-centre convention (texel `i`
//!   covers `[i, i + 1)`, centre `i + 0.5`, `u` in `[0, 1)` -> `[0, width)`);
//! - [`wrap`]: repeat, clamp, mirror, border;
//! - [`filter`]: nearest, bilinear, bicubic (Keys, `a = -0.5`), interpolating
//!   cubic B-spline, approximating cubic B-spline;
//! - [`prefilter`]: Unser's recursive B-spline prefilter;
//! - [`sampler`]: [`TableTexture`], the sampler with analytic derivatives;
//! - [`batch`]: `TableTexture::sample_many` / `interpolate_many`, the
//!   same values at many points at once (split in SIMD, 128-bit texel
//!   gathers);
//! - [`mipmap`]: the pyramid and trilinear filtering with pbrt-style
//!   footprint derivatives;
//! - [`mod@load`] / [`mod@save`]: PNG (8/16 bit), JPEG, OpenEXR in and out, linear or
//!   sRGB;
//! - [`mod@resample`]: magnify or minify a whole table.
//!
//! ```
//! use proctex::table::{Filter, TableTexture, Texture, WrapMode};
//! let t = Texture::from_grey(2, 1, vec![0.0, 1.0]).unwrap();
//! let tt = TableTexture::new(t, Filter::Bilinear, WrapMode::default());
//! // Halfway between the two texel centres (0.5 and 1.5).
//! assert_eq!(tt.interpolate(1.0, 0.5).x, 0.5);
//! ```

pub mod batch;
pub mod error;
pub mod filter;
mod grid;
pub mod load;
pub mod mipmap;
pub mod prefilter;
pub mod resample;
pub mod sampler;
pub mod save;
pub mod texture;
pub mod wrap;

#[cfg(test)]
mod native_tests;

pub use error::TableError;
pub use filter::{Filter, FILTER_NAMES};
pub use load::{load, BitDepth, ColorSpace, ImageFormat, LoadedImage};
pub use mipmap::MipMap;
pub use resample::{resample, resample_into, Resampler};
pub use sampler::{TableTexture, TexelGrad};
pub use save::{encode, save, SaveOptions};
pub use texture::Texture;
pub use wrap::{Wrap, WrapMode, WRAP_NAMES};
