//! Resampling a whole table to another size (`proctex resample`).
//!
//! - An axis that **shrinks** is reduced with the area (box) filter: output
//!   texel `j` of `m` is the exact area-weighted mean of the input over
//!   `[j * n / m, (j + 1) * n / m)` (fractional texels weighted by
//!   coverage). This is the antialiasing prefilter a mipmap level uses
//!   ([`box_downsample`]); point-sampling with a small kernel would alias.
//! - An axis that **grows** (or keeps its size) is sampled with the chosen
//!   [`Filter`] and wrap mode at the output texel centres: output texel `i`
//!   of `m` reads texel coordinate `(i + 0.5) * n / m`, so the image keeps
//!   its extent (texel-centre convention, see [`super::texture`]).
//!
//! An axis that keeps its size therefore reproduces the input exactly for
//! every interpolating filter.

use super::error::TableError;
use super::filter::Filter;
use super::grid::{grid_rows_into, Source};
use super::prefilter::prefilter;
use super::texture::{check_size, Texture};
use super::wrap::WrapMode;
use crate::simd::mem::output_buffer;
use rayon::prelude::*;

/// Area-weighted box reduction to `new_w x new_h` (each no larger than the
/// input's side). Preserves the mean of every channel exactly (up to
/// rounding).
///
/// # Errors
/// [`TableError::ZeroSize`] for a zero target side.
///
/// # Panics
/// If a target side is larger than the input's.
pub fn box_downsample(tex: &Texture, new_w: usize, new_h: usize) -> Result<Texture, TableError> {
    check_size("box_downsample target", new_w, new_h)?;
    assert!(
        new_w <= tex.width() && new_h <= tex.height(),
        "box_downsample only shrinks"
    );
    let ch = tex.channels();
    // Along x.
    let wx = weights(tex.width(), new_w);
    let mut tmp = vec![0.0f32; new_w * tex.height() * ch];
    tmp.par_chunks_mut(new_w * ch)
        .enumerate()
        .for_each_init(Vec::new, |line, (y, row)| {
            let n = tex.width() * ch;
            let src: &[f32] = match tex.data() {
                Some(d) => &d[y * n..(y + 1) * n],
                None => {
                    line.resize(n, 0.0);
                    tex.samples_into(y * n, line);
                    line
                }
            };
            for (j, taps) in wx.iter().enumerate() {
                for &(i, w) in taps {
                    for c in 0..ch {
                        row[j * ch + c] += w * src[i * ch + c];
                    }
                }
            }
        });
    // Along y.
    let wy = weights(tex.height(), new_h);
    let mut out = vec![0.0f32; new_w * new_h * ch];
    out.par_chunks_mut(new_w * ch)
        .enumerate()
        .for_each(|(j, row)| {
            for &(i, w) in &wy[j] {
                let src = &tmp[i * new_w * ch..(i + 1) * new_w * ch];
                for (o, s) in row.iter_mut().zip(src) {
                    *o += w * s;
                }
            }
        });
    Texture::new(new_w, new_h, ch, out)
}

/// For each of `m` output texels, the input texels of `n` it covers and
/// their normalised coverage weights.
fn weights(n: usize, m: usize) -> Vec<Vec<(usize, f32)>> {
    let s = n as f64 / m as f64;
    (0..m)
        .map(|j| {
            let (a, b) = (j as f64 * s, (j + 1) as f64 * s);
            let (i0, i1) = (a.floor() as usize, (b.ceil() as usize).min(n));
            (i0..i1)
                .filter_map(|i| {
                    let cover = (b.min(i as f64 + 1.0) - a.max(i as f64)) / s;
                    (cover > 1e-12).then_some((i, cover as f32))
                })
                .collect()
        })
        .collect()
}

/// Resamples `tex` to `new_w x new_h`: box reduction on shrinking axes,
/// `filter` (with `wrap`) on growing ones. See the module docs.
///
/// # Errors
/// [`TableError::ZeroSize`] / [`TableError::TooLarge`] for a bad target size.
pub fn resample(
    tex: &Texture,
    new_w: usize,
    new_h: usize,
    filter: Filter,
    wrap: WrapMode,
) -> Result<Texture, TableError> {
    check_size("resample target", new_w, new_h)?;
    let mut out = Texture::new(
        new_w,
        new_h,
        tex.channels(),
        output_buffer(new_w * new_h * tex.channels()),
    )?;
    resample_into(tex, filter, wrap, &mut out)?;
    Ok(out)
}

/// [`resample`] into `out`, whose size is the target size (its texels are
/// overwritten). Reusing `out` across calls saves the page faults of a
/// fresh allocation (a quarter of the time of a 4x magnification).
///
/// # Errors
/// [`TableError::ChannelMismatch`] when `out` has another channel count than
/// `tex`.
pub fn resample_into(
    tex: &Texture,
    filter: Filter,
    wrap: WrapMode,
    out: &mut Texture,
) -> Result<(), TableError> {
    if out.channels() != tex.channels() {
        return Err(TableError::ChannelMismatch {
            expected: tex.channels(),
            got: out.channels(),
        });
    }
    Resampler::new(tex, out.width(), out.height(), filter, wrap)?.rows_into(0, out.data_mut());
    Ok(())
}

/// A resampling prepared once (the box reduction of shrinking axes and the
/// B-spline coefficients), whose output rows are then computed band by
/// band with [`Resampler::rows_into`]: what `proctex resample` streams, so
/// the output image is never held whole. Rows are the same bits as
/// [`resample`]'s, whatever the bands.
pub struct Resampler<'a> {
    base: std::borrow::Cow<'a, Texture>,
    coef: Option<super::prefilter::Coefficients>,
    filter: Filter,
    wrap: WrapMode,
    size: [usize; 2],
}

impl<'a> Resampler<'a> {
    /// Prepares resampling `tex` to `new_w x new_h` (see [`resample`]).
    /// The output is never allocated here, so it may be larger than a
    /// table: each side up to [`Resampler::MAX_SIDE`].
    ///
    /// # Errors
    /// [`TableError::ZeroSize`] / [`TableError::TooLarge`] for a bad target
    /// size.
    pub fn new(
        tex: &'a Texture,
        new_w: usize,
        new_h: usize,
        filter: Filter,
        wrap: WrapMode,
    ) -> Result<Self, TableError> {
        let name = "resample target";
        if new_w == 0 || new_h == 0 {
            check_size(name, new_w, new_h)?;
        }
        if new_w > Self::MAX_SIDE || new_h > Self::MAX_SIDE {
            return Err(TableError::TooLarge {
                name: name.to_owned(),
                width: new_w,
                height: new_h,
                max_side: Self::MAX_SIDE,
                max_texels: Self::MAX_SIDE * Self::MAX_SIDE,
            });
        }
        let (bw, bh) = (new_w.min(tex.width()), new_h.min(tex.height()));
        let base = if (bw, bh) == (tex.width(), tex.height()) {
            std::borrow::Cow::Borrowed(tex)
        } else {
            std::borrow::Cow::Owned(box_downsample(tex, bw, bh)?)
        };
        // The filter reads the texels, or their B-spline coefficients.
        let magnifies = (bw, bh) != (new_w, new_h);
        let coef = (magnifies && filter.needs_prefilter()).then(|| prefilter(&base, wrap));
        Ok(Resampler {
            base,
            coef,
            filter,
            wrap,
            size: [new_w, new_h],
        })
    }

    /// Largest output side: 65536 (rows are computed band by band, so
    /// only the input is held whole).
    pub const MAX_SIDE: usize = 1 << 16;

    /// Output width and height.
    #[must_use]
    pub fn size(&self) -> [usize; 2] {
        self.size
    }

    /// Channels per texel (the input's).
    #[must_use]
    pub fn channels(&self) -> usize {
        self.base.channels()
    }

    /// Output rows `y0..` into `out` (as many whole rows as it holds,
    /// interleaved channels).
    ///
    /// # Panics
    /// If `out` is not whole rows or the rows pass the output height.
    pub fn rows_into(&self, y0: usize, out: &mut [f32]) {
        let [new_w, new_h] = self.size;
        let line = new_w * self.channels();
        let rows = out.len() / line;
        assert!(
            out.len() == rows * line && y0 + rows <= new_h,
            "rows_into: whole rows inside the output"
        );
        let base = &*self.base;
        let (bw, bh) = (base.width(), base.height());
        if (bw, bh) == (new_w, new_h) {
            base.samples_into(y0 * line, out);
            return;
        }
        let (sx, sy) = (bw as f64 / new_w as f64, bh as f64 / new_h as f64);
        let (tab, pad) = self
            .coef
            .as_ref()
            .map_or((base, [0, 0]), |c| (&c.grid, c.pad));
        let src = Source {
            tab,
            pad,
            size: [bw, bh],
            wrap: self.wrap,
        };
        // Grid coordinates are finite and below 2^15: `Filter::taps` needs
        // none of the sampler's range policy, and the result equals one
        // `TableTexture::interpolate` per output texel, bit for bit.
        let filter = self.filter;
        grid_rows_into(&src, &|t| filter.taps(t), new_w, new_h, [sx, sy], y0, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    fn ramp(w: usize, h: usize) -> Texture {
        Texture::from_fn(w, h, 2, |x, y| {
            Vec4::new(x as f32, (x * y % 7) as f32, 0.0, 0.0)
        })
        .unwrap()
    }

    fn mean(t: &Texture, c: usize) -> f64 {
        let ch = t.channels();
        t.data()
            .unwrap()
            .iter()
            .skip(c)
            .step_by(ch)
            .map(|&v| v as f64)
            .sum::<f64>()
            / (t.width() * t.height()) as f64
    }

    #[test]
    fn box_preserves_the_mean_for_any_ratio() {
        let t = ramp(13, 9);
        for (w, h) in [(6, 4), (5, 9), (1, 1), (13, 2), (7, 7)] {
            let d = box_downsample(&t, w, h).unwrap();
            for c in 0..2 {
                assert!((mean(&d, c) - mean(&t, c)).abs() < 1e-4, "{w}x{h} c{c}");
            }
        }
        // 2:1 is the plain average of pairs.
        let d = box_downsample(&ramp(4, 1), 2, 1).unwrap();
        assert_eq!(d.texel(0, 0).x, 0.5);
        assert_eq!(d.texel(1, 0).x, 2.5);
    }

    #[test]
    fn same_size_is_identity_and_magnify_keeps_centres() {
        let t = ramp(6, 5);
        for f in Filter::ALL.into_iter().filter(|f| f.interpolates()) {
            assert_eq!(resample(&t, 6, 5, f, WrapMode::default()).unwrap(), t);
            // 3x magnification: output texel 3i+1 has centre (3i+1.5)/3 = i + 0.5.
            let m = resample(&t, 18, 15, f, WrapMode::default()).unwrap();
            for y in 0..5 {
                for x in 0..6 {
                    let d = (m.texel(3 * x + 1, 3 * y + 1) - t.texel(x, y))
                        .abs()
                        .max_element();
                    assert!(d < 1e-4, "{f} ({x},{y}) {d}");
                }
            }
        }
        assert!(resample(&t, 0, 5, Filter::Bilinear, WrapMode::default()).is_err());
        assert!(resample(&t, 100_000, 5, Filter::Bilinear, WrapMode::default()).is_err());
    }

    #[test]
    fn resample_into_equals_resample_and_checks_channels() {
        let t = ramp(7, 6);
        for f in Filter::ALL {
            for (w, h) in [(20, 9), (3, 14), (7, 6), (2, 2)] {
                let want = resample(&t, w, h, f, WrapMode::default()).unwrap();
                let mut got = Texture::new(w, h, 2, vec![f32::NAN; w * h * 2]).unwrap();
                resample_into(&t, f, WrapMode::default(), &mut got).unwrap();
                assert_eq!(got, want, "{f} {w}x{h}");
            }
        }
        let mut rgb = Texture::new(4, 4, 3, vec![0.0; 48]).unwrap();
        assert!(matches!(
            resample_into(&t, Filter::Bilinear, WrapMode::default(), &mut rgb),
            Err(TableError::ChannelMismatch {
                expected: 2,
                got: 3
            })
        ));
    }

    #[test]
    fn large_output_buffers_are_zeroed() {
        // Above the huge-page advice threshold (4 MiB) and below it.
        for len in [(5 << 20) / 4 + 3, 1000] {
            let v = output_buffer(len);
            assert_eq!(v.len(), len);
            assert!(v.iter().all(|&x| x.to_bits() == 0));
        }
    }

    #[test]
    fn rows_in_any_bands_equal_the_whole_resample() {
        let t = ramp(9, 7);
        for f in Filter::ALL {
            for (w, h) in [(31, 23), (4, 30), (9, 7), (3, 2)] {
                let want = resample(&t, w, h, f, WrapMode::default()).unwrap();
                let r = Resampler::new(&t, w, h, f, WrapMode::default()).unwrap();
                assert_eq!((r.size(), r.channels()), ([w, h], 2));
                for band in [1, 2, 5, h] {
                    let mut got = vec![f32::NAN; w * h * 2];
                    for (k, chunk) in got.chunks_mut(band * w * 2).enumerate() {
                        r.rows_into(k * band, chunk);
                    }
                    let same = got
                        .iter()
                        .zip(want.data().unwrap())
                        .all(|(a, b)| a.to_bits() == b.to_bits());
                    assert!(same, "{f} {w}x{h} band {band}");
                }
            }
        }
    }
}
