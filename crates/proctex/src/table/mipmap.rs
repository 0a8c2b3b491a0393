//! Mipmaps: a pyramid of box-reduced copies of a table, and trilinear
//! filtering driven by texture-space footprint derivatives (as pbrt's
//! `MIPMap::Filter`).
//!
//! Level 0 is the table; level `k + 1` halves each side of level `k`
//! (rounding down, at least 1) with the exact area filter
//! ([`super::resample::box_downsample`]), until `1 x 1`. Every level keeps
//! the wrap mode and filter of the pyramid.
//!
//! # Level selection
//! [`MipMap::sample`] takes the derivatives of `(u, v)` with respect to the
//! screen `x` and `y` (`dudx, dvdx, dudy, dvdy`). As in pbrt-v4 the filter
//! width is twice the largest derivative, measured in level-0 texels:
//! `width = 2 * max(|dudx| w, |dvdx| h, |dudy| w, |dvdy| h)` and the
//! continuous level is `log2(width)`. At level `<= 0` (magnification) the
//! table is sampled with the chosen filter (magnification keeps the
//! interpolation); between levels the two neighbouring levels are sampled
//! and blended linearly (trilinear for the bilinear filter); beyond the
//! last level the `1 x 1` level is returned. Non-finite derivatives count
//! as 0.

use super::filter::Filter;
use super::resample::box_downsample;
use super::sampler::TableTexture;
use super::texture::Texture;
use super::wrap::WrapMode;
use glam::{DVec2, Vec4};

/// A mipmap pyramid with trilinear sampling.
#[derive(Clone, Debug)]
pub struct MipMap {
    levels: Vec<TableTexture>,
}

impl MipMap {
    /// Builds the pyramid of `tex` (about 4/3 of its memory), every level
    /// sampled with `filter` and `wrap`.
    #[must_use]
    pub fn new(tex: Texture, filter: Filter, wrap: WrapMode) -> Self {
        let mut tables = vec![tex];
        loop {
            let t = tables.last().expect("non-empty");
            if t.width() == 1 && t.height() == 1 {
                break;
            }
            let (w, h) = ((t.width() / 2).max(1), (t.height() / 2).max(1));
            let next = box_downsample(t, w, h).expect("halved size is valid");
            tables.push(next);
        }
        MipMap {
            levels: tables
                .into_iter()
                .map(|t| TableTexture::new(t, filter, wrap))
                .collect(),
        }
    }

    /// Number of levels (`1 + floor(log2(max side))`).
    #[must_use]
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// Level `i` (0 = full resolution).
    ///
    /// # Panics
    /// If `i >= levels()`.
    #[must_use]
    pub fn level(&self, i: usize) -> &TableTexture {
        &self.levels[i]
    }

    /// The continuous level for a footprint (see the module docs); may be
    /// negative (magnification). Returns `f64::NEG_INFINITY` for a zero
    /// footprint.
    #[must_use]
    pub fn level_for(&self, dudx: f64, dvdx: f64, dudy: f64, dvdy: f64) -> f64 {
        let [w, h] = self.levels[0].size();
        let a = |d: f64, n: usize| {
            if d.is_finite() {
                d.abs() * n as f64
            } else {
                0.0
            }
        };
        let width = 2.0 * a(dudx, w).max(a(dvdx, h)).max(a(dudy, w)).max(a(dvdy, h));
        width.log2()
    }

    /// The filtered value at `uv` for a pixel whose footprint has the
    /// texture-space derivatives `(dudx, dvdx)` along screen x and
    /// `(dudy, dvdy)` along screen y. Range: that of the levels' filter.
    #[must_use]
    pub fn sample(&self, uv: DVec2, dudx: f64, dvdx: f64, dudy: f64, dvdy: f64) -> Vec4 {
        let level = self.level_for(dudx, dvdx, dudy, dvdy);
        let last = self.levels.len() - 1;
        if level.is_nan() || level <= 0.0 {
            return self.levels[0].sample(uv);
        }
        if level >= last as f64 {
            return self.levels[last].sample(uv);
        }
        let i = level.floor() as usize;
        let t = (level - i as f64) as f32;
        let a = self.levels[i].sample(uv);
        if t == 0.0 {
            return a;
        }
        a * (1.0 - t) + self.levels[i + 1].sample(uv) * t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::wrap::Wrap;

    fn checker(n: usize) -> Texture {
        Texture::from_fn(n, n, 1, |x, y| Vec4::splat(((x + y) % 2) as f32)).unwrap()
    }

    #[test]
    fn pyramid_sizes_and_means() {
        let t = Texture::from_fn(37, 10, 1, |x, y| Vec4::splat((x * 3 + y) as f32)).unwrap();
        let m = MipMap::new(t.clone(), Filter::Bilinear, WrapMode::default());
        let sizes: Vec<[usize; 2]> = (0..m.levels()).map(|i| m.level(i).size()).collect();
        assert_eq!(
            sizes,
            vec![[37, 10], [18, 5], [9, 2], [4, 1], [2, 1], [1, 1]]
        );
        let mean = |t: &Texture| {
            t.data().unwrap().iter().map(|&v| v as f64).sum::<f64>()
                / t.data().unwrap().len() as f64
        };
        for i in 0..m.levels() {
            assert!(
                (mean(m.level(i).texels()) - mean(&t)).abs() < 1e-3,
                "level {i}"
            );
        }
    }

    #[test]
    fn level_selection_follows_pbrt() {
        let m = MipMap::new(checker(64), Filter::Bilinear, WrapMode::default());
        assert_eq!(m.levels(), 7);
        // One texel per pixel: width 2 texels -> level 1.
        assert_eq!(m.level_for(1.0 / 64.0, 0.0, 0.0, 1.0 / 64.0), 1.0);
        assert_eq!(m.level_for(0.0, 0.0, 8.0 / 64.0, 0.0), 4.0);
        assert_eq!(m.level_for(0.0, 0.0, 0.0, 0.0), f64::NEG_INFINITY);
        assert_eq!(m.level_for(f64::NAN, 0.0, 0.0, 0.0), f64::NEG_INFINITY);
    }

    #[test]
    fn minified_checker_goes_grey_magnified_keeps_texels() {
        let m = MipMap::new(
            checker(64),
            Filter::Bilinear,
            WrapMode::uniform(Wrap::Repeat),
        );
        // A footprint of 8+ texels: the average, 0.5, everywhere.
        for k in 0..50 {
            let uv = DVec2::new(k as f64 * 0.137, k as f64 * 0.291);
            let v = m.sample(uv, 0.2, 0.0, 0.0, 0.2).x;
            assert!((v - 0.5).abs() < 1e-5, "{v}");
            let v = m.sample(uv, 8.0 / 64.0, 0.0, 0.0, 0.1).x;
            assert!((v - 0.5).abs() < 1e-5, "{v}");
        }
        // Tiny footprint: the texel itself.
        let c = DVec2::new(3.5 / 64.0, 0.5 / 64.0);
        assert_eq!(m.sample(c, 1e-6, 0.0, 0.0, 1e-6).x, 1.0);
        assert_eq!(m.sample(c, f64::NAN, f64::INFINITY, 0.0, 0.0).x, 1.0);
    }

    #[test]
    fn sample_is_continuous_in_the_footprint() {
        let t = Texture::from_fn(32, 32, 1, |x, y| {
            Vec4::splat(((x * 7 + y * 13) % 5) as f32 / 4.0)
        })
        .unwrap();
        let m = MipMap::new(t, Filter::Bilinear, WrapMode::default());
        let uv = DVec2::new(0.3, 0.6);
        let mut prev = m.sample(uv, 1.0 / 32.0, 0.0, 0.0, 0.0).x;
        for k in 1..=400 {
            let d = (1.0 + k as f64 * 0.05) / 32.0;
            let v = m.sample(uv, d, 0.0, 0.0, 0.0).x;
            assert!(
                (v - prev).abs() < 0.05,
                "jump at footprint {d}: {prev} -> {v}"
            );
            prev = v;
        }
    }
}
