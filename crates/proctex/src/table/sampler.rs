//! [`TableTexture`]: a texel table with a wrap mode and an interpolation
//! filter, sampled at any point, with analytic derivatives.
//!
//! Coordinate spaces are in the method names (as in image-rs):
//! `interpolate*` take *texel* coordinates (`x` in `[0, width)` covers the
//! table once, texel `i` centred at `i + 0.5`), `sample*` take *texture*
//! coordinates (`u` in `[0, 1)`, `x = u * width`).
//!
//! # Non-finite coordinates
//! A NaN or infinite coordinate is replaced by 0 on that axis (the
//! table's corner), so the result is always the filtered value at some
//! point: finite whenever the table is finite. Finite texel coordinates
//! beyond `+-2^52` (where an `f64` has no fraction left) are clamped to
//! `+-2^52`.

use super::filter::{Filter, Taps};
use super::prefilter::{coefficient, prefilter, Coefficients};
use super::texture::{expand_rgba, Texture};
use super::wrap::WrapMode;
use crate::field::{ColorField2, Field2, Grad2};
use glam::{DVec2, Vec2, Vec3, Vec4};

/// Texel coordinates are clamped to `[-LIMIT, LIMIT]` (`2^52`).
const LIMIT: f64 = 4_503_599_627_370_496.0;

/// A value with its derivatives along the two coordinate axes (per
/// channel, in the units of the call that produced it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexelGrad {
    /// The interpolated value.
    pub value: Vec4,
    /// Derivative along `x` (texel calls) or `u` (texture calls).
    pub dx: Vec4,
    /// Derivative along `y` or `v`.
    pub dy: Vec4,
}

/// A table texture: texels + wrap mode + filter (+ B-spline coefficients
/// when the filter is [`Filter::BSpline`], computed once in the
/// constructor).
///
/// As a [`ColorField2`] it returns the RGB of [`TableTexture::sample`]
/// (grey expanded to `(g, g, g)`); as a [`Field2`] channel 0 with its
/// analytic gradient in texture units (`d/du`, `d/dv`). Point `p` is the
/// texture coordinate `(u, v)` in both.
#[derive(Clone, Debug)]
pub struct TableTexture {
    texels: Texture,
    wrap: WrapMode,
    filter: Filter,
    coef: Option<Coefficients>,
}

impl TableTexture {
    /// Builds a sampler; prefilters the table when `filter` is
    /// [`Filter::BSpline`] (cost: one pass over the table per axis).
    #[must_use]
    pub fn new(texels: Texture, filter: Filter, wrap: WrapMode) -> Self {
        let coef = filter.needs_prefilter().then(|| prefilter(&texels, wrap));
        TableTexture {
            texels,
            wrap,
            filter,
            coef,
        }
    }

    /// The texel table.
    #[must_use]
    pub fn texels(&self) -> &Texture {
        &self.texels
    }

    /// The filter.
    #[must_use]
    pub fn filter(&self) -> Filter {
        self.filter
    }

    /// The wrap mode.
    #[must_use]
    pub fn wrap(&self) -> WrapMode {
        self.wrap
    }

    /// The same table with another filter (re-prefiltering if needed).
    #[must_use]
    pub fn with_filter(self, filter: Filter) -> Self {
        TableTexture::new(self.texels, filter, self.wrap)
    }

    /// Width and height in texels.
    #[must_use]
    pub fn size(&self) -> [usize; 2] {
        [self.texels.width(), self.texels.height()]
    }

    /// The value the filter reads at logical index `(ix, iy)`: a wrapped
    /// texel, the border colour, or a B-spline coefficient.
    #[inline]
    fn fetch(&self, ix: i64, iy: i64) -> Vec4 {
        match &self.coef {
            Some(c) => coefficient(c, &self.wrap, self.size(), ix, iy),
            None => {
                let [w, h] = self.size();
                match (self.wrap.u.index(ix, w), self.wrap.v.index(iy, h)) {
                    (Some(x), Some(y)) => self.texels.texel(x, y),
                    _ => self.wrap.border,
                }
            }
        }
    }

    #[inline]
    fn taps(&self, x: f64, y: f64) -> (Taps, Taps) {
        // Beyond 2^52 an f64 has no fraction left; clamping keeps the tap
        // indices far from i64 overflow.
        let fin = |t: f64| {
            if t.is_finite() {
                t.clamp(-LIMIT, LIMIT)
            } else {
                0.0
            }
        };
        (self.filter.taps(fin(x)), self.filter.taps(fin(y)))
    }

    /// The filtered value at texel coordinates `(x, y)` (unused channels
    /// 0). Range: for `nearest`, `bilinear` and both B-splines within the
    /// range of the texels (and border colour); `bicubic` may overshoot by
    /// up to 25% of the local step (its negative lobes).
    #[must_use]
    pub fn interpolate(&self, x: f64, y: f64) -> Vec4 {
        let (tx, ty) = self.taps(x, y);
        let mut acc = Vec4::ZERO;
        for j in 0..ty.count {
            let mut row = Vec4::ZERO;
            for i in 0..tx.count {
                row += tx.w[i] * self.fetch(tx.first + i as i64, ty.first + j as i64);
            }
            acc += ty.w[j] * row;
        }
        acc
    }

    /// The filtered value and its analytic derivatives along `x` and `y`
    /// (per texel) at texel coordinates `(x, y)`. `nearest` has zero
    /// derivatives (piecewise constant); `bilinear`'s jump at texel centres
    /// (the one-sided derivative towards `+x` / `+y` is returned there).
    #[must_use]
    pub fn interpolate_grad(&self, x: f64, y: f64) -> TexelGrad {
        let (tx, ty) = self.taps(x, y);
        let mut out = TexelGrad::default();
        for j in 0..ty.count {
            let mut row = Vec4::ZERO;
            let mut drow = Vec4::ZERO;
            for i in 0..tx.count {
                let t = self.fetch(tx.first + i as i64, ty.first + j as i64);
                row += tx.w[i] * t;
                drow += tx.dw[i] * t;
            }
            out.value += ty.w[j] * row;
            out.dx += ty.w[j] * drow;
            out.dy += ty.dw[j] * row;
        }
        out
    }

    /// The filtered value at texture coordinates `uv` (`[0, 1)^2` covers the
    /// table once; outside, the wrap mode decides).
    #[must_use]
    pub fn sample(&self, uv: DVec2) -> Vec4 {
        let [w, h] = self.size();
        self.interpolate(uv.x * w as f64, uv.y * h as f64)
    }

    /// The filtered value and its derivatives with respect to `u` and `v`
    /// (texel derivatives times width / height).
    #[must_use]
    pub fn sample_grad(&self, uv: DVec2) -> TexelGrad {
        let [w, h] = self.size();
        let g = self.interpolate_grad(uv.x * w as f64, uv.y * h as f64);
        TexelGrad {
            value: g.value,
            dx: g.dx * w as f32,
            dy: g.dy * h as f32,
        }
    }

    /// [`TableTexture::sample`] expanded to RGBA for display (grey `g` ->
    /// `(g, g, g, 1)`).
    #[must_use]
    pub fn sample_rgba(&self, uv: DVec2) -> Vec4 {
        expand_rgba(self.sample(uv), self.texels.channels())
    }
}

impl ColorField2 for TableTexture {
    fn color(&self, p: DVec2) -> Vec3 {
        self.sample_rgba(p).truncate()
    }
}

impl Field2 for TableTexture {
    fn sample(&self, p: Vec2) -> f32 {
        TableTexture::sample(self, p.as_dvec2()).x
    }
    fn sample64(&self, p: DVec2) -> f32 {
        TableTexture::sample(self, p).x
    }
    fn sample_grad64(&self, p: DVec2) -> Grad2 {
        let g = TableTexture::sample_grad(self, p);
        Grad2::new(g.value.x, Vec2::new(g.dx.x, g.dy.x))
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::wrap::Wrap;

    fn random_table(w: usize, h: usize, seed: u32) -> Texture {
        let mut s = seed.wrapping_mul(0x9E37_79B9) | 1;
        Texture::from_fn(w, h, 1, |_, _| {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            Vec4::splat((s >> 8) as f32 / (1 << 24) as f32)
        })
        .unwrap()
    }

    fn table_of(w: usize, h: usize, f: impl Fn(f64, f64) -> f64) -> Texture {
        Texture::from_fn(w, h, 1, |x, y| Vec4::splat(f(x as f64, y as f64) as f32)).unwrap()
    }

    #[test]
    fn interpolating_filters_reproduce_texels_at_centres() {
        let t = random_table(9, 7, 3);
        for wrap in Wrap::ALL {
            for filter in Filter::ALL.into_iter().filter(|f| f.interpolates()) {
                let tt = TableTexture::new(t.clone(), filter, WrapMode::uniform(wrap));
                for y in 0..7 {
                    for x in 0..9 {
                        let v = tt.interpolate(x as f64 + 0.5, y as f64 + 0.5).x;
                        let e = t.texel(x, y).x;
                        assert!((v - e).abs() < 2e-6, "{filter} {wrap} ({x},{y}) {v} vs {e}");
                    }
                }
            }
        }
    }

    #[test]
    fn bspline_approx_does_not_interpolate() {
        let t = random_table(9, 7, 3);
        let tt = TableTexture::new(t.clone(), Filter::BSplineApprox, WrapMode::default());
        let max = (0..9)
            .map(|x| (tt.interpolate(x as f64 + 0.5, 3.5).x - t.texel(x, 3).x).abs())
            .fold(0.0f32, f32::max);
        assert!(max > 0.05, "{max}");
    }

    /// Reproduction of polynomials away from the border (clamp wrap, points
    /// at least 3 texels inside): bilinear linear, bicubic quadratic,
    /// interpolating B-spline cubic.
    #[test]
    fn polynomial_reproduction() {
        let lin = |x: f64, y: f64| 0.3 + 0.05 * x - 0.02 * y;
        let quad = |x: f64, y: f64| 0.1 + 0.01 * x * x - 0.02 * x * y + 0.005 * y * y + 0.03 * y;
        let cubic = |x: f64, y: f64| 0.001 * x * x * x - 0.002 * x * y * y + 0.01 * y + 0.2;
        type Poly<'a> = &'a dyn Fn(f64, f64) -> f64;
        let cases: [(Filter, Poly, f32); 3] = [
            (Filter::Bilinear, &lin, 1e-5),
            (Filter::Bicubic, &quad, 1e-4),
            (Filter::BSpline, &cubic, 2e-4),
        ];
        for (filter, f, tol) in cases {
            // Texel centre i + 0.5 holds f(i): sample f at (x - 0.5).
            let t = table_of(40, 40, f);
            let tt = TableTexture::new(t, filter, WrapMode::uniform(Wrap::Clamp));
            for k in 0..200 {
                let x = 14.0 + (k as f64 * 0.6180339).fract() * 12.0;
                let y = 14.0 + (k as f64 * 0.4142135).fract() * 12.0;
                let got = tt.interpolate(x, y).x;
                let want = f(x - 0.5, y - 0.5) as f32;
                assert!(
                    (got - want).abs() < tol,
                    "{filter} ({x},{y}) {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn analytic_derivatives_match_finite_differences() {
        let t = random_table(8, 8, 11);
        for filter in [
            Filter::Bilinear,
            Filter::Bicubic,
            Filter::BSpline,
            Filter::BSplineApprox,
        ] {
            let tt = TableTexture::new(t.clone(), filter, WrapMode::default());
            for k in 0..100 {
                // Keep clear of texel centres where bilinear has kinks.
                let x = (k as f64 * 0.6180339).fract() * 8.0;
                let y = (k as f64 * 0.7548776).fract() * 8.0;
                if filter == Filter::Bilinear
                    && ((x - 0.5).fract().min(1.0 - (x - 0.5).fract()) < 0.01
                        || (y - 0.5).fract().min(1.0 - (y - 0.5).fract()) < 0.01)
                {
                    continue;
                }
                let uv = DVec2::new(x / 8.0, y / 8.0);
                let g = tt.sample_grad(uv);
                let h = 1e-5;
                let fx = (tt.sample(uv + DVec2::X * h).x - tt.sample(uv - DVec2::X * h).x) as f64
                    / (2.0 * h);
                let fy = (tt.sample(uv + DVec2::Y * h).x - tt.sample(uv - DVec2::Y * h).x) as f64
                    / (2.0 * h);
                let tol = 2e-2 * (1.0 + fx.abs().max(fy.abs()));
                assert!(
                    (g.dx.x as f64 - fx).abs() < tol,
                    "{filter} dx {} vs {fx}",
                    g.dx.x
                );
                assert!(
                    (g.dy.x as f64 - fy).abs() < tol,
                    "{filter} dy {} vs {fy}",
                    g.dy.x
                );
                assert_eq!(g.value, tt.sample(uv));
            }
        }
    }

    /// Continuity across texel boundaries, measured: the jump of the value
    /// (all but nearest) and of the first derivative (C1/C2 filters) and
    /// second derivative (B-splines) across each tap boundary `x = i + 0.5`.
    #[test]
    fn continuity_across_tap_boundaries() {
        let t = random_table(8, 1, 5);
        let eps = 1e-6;
        let jumps = |filter: Filter| {
            let tt = TableTexture::new(t.clone(), filter, WrapMode::default());
            let d2 = |x: f64| {
                let h = 1e-3;
                (tt.interpolate_grad(x + h, 0.5).dx.x - tt.interpolate_grad(x - h, 0.5).dx.x) as f64
                    / (2.0 * h)
            };
            let mut j = [0.0f64; 3];
            for i in 0..8 {
                let b = i as f64 + 0.5;
                let (l, r) = (
                    tt.interpolate_grad(b - eps, 0.5),
                    tt.interpolate_grad(b + eps, 0.5),
                );
                j[0] = j[0].max((l.value.x - r.value.x).abs() as f64);
                j[1] = j[1].max((l.dx.x - r.dx.x).abs() as f64);
                j[2] = j[2].max((d2(b - 0.01) - d2(b + 0.01)).abs());
            }
            j
        };
        let nearest = {
            let tt = TableTexture::new(t.clone(), Filter::Nearest, WrapMode::default());
            (1..8)
                .map(|i| {
                    (tt.interpolate(i as f64 - eps, 0.5).x - tt.interpolate(i as f64 + eps, 0.5).x)
                        .abs()
                })
                .fold(0.0f32, f32::max)
        };
        assert!(nearest > 0.05, "nearest should jump: {nearest}");
        let bl = jumps(Filter::Bilinear);
        assert!(bl[0] < 1e-4 && bl[1] > 0.05, "bilinear {bl:?}");
        let bc = jumps(Filter::Bicubic);
        assert!(
            bc[0] < 1e-4 && bc[1] < 1e-3 && bc[2] > 0.05,
            "bicubic {bc:?}"
        );
        for f in [Filter::BSpline, Filter::BSplineApprox] {
            let bs = jumps(f);
            // Second derivative: the jump over +-0.01 is O(0.02 * |f'''|).
            assert!(bs[0] < 1e-4 && bs[1] < 1e-3 && bs[2] < 0.2, "{f} {bs:?}");
        }
    }

    #[test]
    fn border_reads_border_colour_and_non_finite_is_defined() {
        let t = random_table(4, 4, 9);
        let b = Vec4::new(0.25, 0.5, 0.75, 1.0);
        for filter in Filter::ALL {
            let tt = TableTexture::new(
                t.clone(),
                filter,
                WrapMode::uniform(Wrap::Border).with_border(b),
            );
            let far = tt.interpolate(-10.0, 30.0);
            assert!((far - b).abs().max_element() < 1e-5, "{filter} {far}");
            for p in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let v = tt.interpolate(p, 1.3);
                assert_eq!(v, tt.interpolate(0.0, 1.3), "{filter}");
                assert!(v.is_finite());
            }
            assert!(tt.interpolate(1e300, -1e300).is_finite());
        }
    }

    #[test]
    fn repeat_is_periodic_and_fields_agree() {
        let t = random_table(6, 5, 2);
        for filter in Filter::ALL {
            let tt = TableTexture::new(t.clone(), filter, WrapMode::default());
            let p = DVec2::new(0.3141, 0.2718);
            let a = tt.sample(p).x;
            let b = tt.sample(p + DVec2::new(3.0, -2.0)).x;
            assert!((a - b).abs() < 1e-5, "{filter}");
            assert_eq!(Field2::sample64(&tt, p), a);
            assert_eq!(tt.color(p), Vec3::splat(a));
        }
    }
}
