//! Table (image) textures on surfaces: the core library's
//! [`MipMap`] sampled with the footprint (trilinear minification, the
//! table's own interpolation for magnification), or a single level with no
//! minification filter (to show what mipmapping prevents).

use super::{ColorTex2, ScalarTex2, TexCoord2};
use glam::{Vec2, Vec3, Vec4};
use proctex::field::ValueGrad2;
use proctex::table::texture::expand_rgba;
use proctex::table::{Filter, MipMap, Texture, WrapMode};

/// An image texture for surfaces.
#[derive(Clone, Debug)]
pub struct ImageTexture {
    mip: MipMap,
    channels: usize,
    mipmapped: bool,
}

impl ImageTexture {
    /// A texture over `tex` with `filter` (magnification, and within each
    /// mip level) and `wrap`; `mipmapped` selects footprint filtering.
    #[must_use]
    pub fn new(tex: Texture, filter: Filter, wrap: WrapMode, mipmapped: bool) -> Self {
        let channels = tex.channels();
        ImageTexture {
            mip: MipMap::new(tex, filter, wrap),
            channels,
            mipmapped,
        }
    }

    fn rgba(&self, tc: &TexCoord2) -> Vec4 {
        if !tc.st.is_finite() {
            return Vec4::ZERO;
        }
        let v = if self.mipmapped {
            self.mip
                .sample(tc.st, tc.dstdx.x, tc.dstdx.y, tc.dstdy.x, tc.dstdy.y)
        } else {
            self.mip.level(0).sample(tc.st)
        };
        expand_rgba(v, self.channels)
    }
}

impl ColorTex2 for ImageTexture {
    fn color(&self, tc: &TexCoord2) -> Vec3 {
        self.rgba(tc).truncate()
    }
}

impl ScalarTex2 for ImageTexture {
    /// Channel 0 (grey tables: the value; colour tables: red).
    fn value(&self, tc: &TexCoord2) -> f32 {
        self.rgba(tc).x
    }
    /// Channel 0 and its analytic derivative at full resolution.
    fn grad(&self, tc: &TexCoord2) -> ValueGrad2 {
        if !tc.st.is_finite() {
            return ValueGrad2::constant(0.0);
        }
        let g = self.mip.level(0).sample_grad(tc.st);
        ValueGrad2::new(self.value(tc), Vec2::new(g.dx.x, g.dy.x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn mipmapping_averages_a_minified_checker_and_point_sampling_does_not() {
        let t = Texture::from_fn(16, 16, 1, |x, y| Vec4::splat(((x + y) % 2) as f32)).unwrap();
        let mm = ImageTexture::new(t.clone(), Filter::Bilinear, WrapMode::default(), true);
        let pt = ImageTexture::new(t, Filter::Nearest, WrapMode::default(), false);
        // A footprint of 4 texture repeats per pixel.
        let tc = TexCoord2 {
            st: DVec2::new(0.3 / 16.0, 0.3 / 16.0),
            dstdx: DVec2::new(4.0, 0.0),
            dstdy: DVec2::new(0.0, 4.0),
            ..TexCoord2::default()
        };
        assert!((mm.value(&tc) - 0.5).abs() < 1e-3, "{}", mm.value(&tc));
        assert!(pt.value(&tc) == 0.0 || pt.value(&tc) == 1.0);
        // Zero footprint: full resolution.
        let c = TexCoord2 {
            st: DVec2::new(1.5 / 16.0, 0.5 / 16.0),
            ..TexCoord2::default()
        };
        assert_eq!(mm.value(&c), 1.0);
    }
}
