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
use super::prefilter::{coefficient, padded_index, prefilter, Coefficients};
use super::texture::{expand_rgba, on_samples, Samples, Texture};
use super::wrap::WrapMode;
use crate::field::{ColorField, Field, ValueGrad2};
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
/// As a [`ColorField<DVec2>`] it returns the RGB of [`TableTexture::sample`]
/// (grey expanded to `(g, g, g)`); as a [`Field<DVec2>`] channel 0 with its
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

    /// The table the filter reads (the texels, or the B-spline
    /// coefficients) and its padding per axis.
    #[inline]
    pub(super) fn store(&self) -> (&Texture, [usize; 2]) {
        match &self.coef {
            Some(c) => (&c.grid, c.pad),
            None => (&self.texels, [0, 0]),
        }
    }

    /// The stored column read by logical index `ix` (`None`: border).
    #[inline]
    pub(super) fn column(&self, ix: i64, pad: usize) -> Option<usize> {
        padded_index(self.wrap.u, ix, self.texels.width(), pad)
    }

    /// The stored row read by logical index `iy` (`None`: border).
    #[inline]
    pub(super) fn row(&self, iy: i64, pad: usize) -> Option<usize> {
        padded_index(self.wrap.v, iy, self.texels.height(), pad)
    }

    /// The stored indices of the taps `t` on an axis of `n` logical
    /// samples: `first + k + pad` inside the table, else through `index`.
    #[inline(always)]
    fn resolve<const N: usize>(
        t: &Taps,
        n: usize,
        pad: usize,
        index: impl Fn(i64) -> Option<usize>,
    ) -> [Option<usize>; N] {
        let mut out = [None; N];
        if t.first >= 0 && t.first + N as i64 <= n as i64 {
            let f = t.first as usize + pad;
            for (k, o) in out.iter_mut().enumerate() {
                *o = Some(f + k);
            }
        } else {
            for (k, o) in out.iter_mut().enumerate() {
                *o = index(t.first + k as i64);
            }
        }
        out
    }

    /// [`TableTexture::interpolate`] for `C` channels and `N` taps per axis:
    /// the same sums in the same order (so the same bits) as the generic
    /// definition, with the wrap resolved once per tap instead of once per
    /// texel and texels read straight from the table.
    #[inline(always)]
    fn kernel<const C: usize, const N: usize>(&self, tx: &Taps, ty: &Taps) -> Vec4 {
        let (tab, _) = self.store();
        on_samples!(tab, |s| self.kernel_on::<_, C, N>(s, tx, ty))
    }

    /// [`Self::kernel`] on the samples `data` of the stored table.
    #[inline(always)]
    fn kernel_on<S: Samples + ?Sized, const C: usize, const N: usize>(
        &self,
        data: &S,
        tx: &Taps,
        ty: &Taps,
    ) -> Vec4 {
        let (tab, pad) = self.store();
        let [w, h] = self.size();
        let stride = tab.width() * C;
        let inside = |t: &Taps, n: usize| t.first >= 0 && t.first + N as i64 <= n as i64;
        if inside(tx, w) && inside(ty, h) {
            // Every tap inside the table: straight loads, no wrap.
            let (x0, y0) = (tx.first as usize + pad[0], ty.first as usize + pad[1]);
            let mut acc = Vec4::ZERO;
            for j in 0..N {
                let base = (y0 + j) * stride + x0 * C;
                let mut row = Vec4::ZERO;
                for i in 0..N {
                    row += tx.w[i] * data.texel::<C>(base + i * C);
                }
                acc += ty.w[j] * row;
            }
            return acc;
        }
        let xs: [Option<usize>; N] = Self::resolve(tx, w, pad[0], |i| self.column(i, pad[0]));
        let ys: [Option<usize>; N] = Self::resolve(ty, h, pad[1], |i| self.row(i, pad[1]));
        let border = self.wrap.border;
        let mut acc = Vec4::ZERO;
        for (j, y) in ys.iter().enumerate() {
            let mut row = Vec4::ZERO;
            for (i, x) in xs.iter().enumerate() {
                let t = match (x, y) {
                    (Some(x), Some(y)) => data.texel::<C>(y * stride + x * C),
                    _ => border,
                };
                row += tx.w[i] * t;
            }
            acc += ty.w[j] * row;
        }
        acc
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

    /// The 1D taps at texel coordinate `t` (non-finite -> 0).
    #[inline]
    fn taps1(&self, t: f64) -> Taps {
        // Beyond 2^52 an f64 has no fraction left; clamping keeps the tap
        // indices far from i64 overflow.
        let t = if t.is_finite() {
            t.clamp(-LIMIT, LIMIT)
        } else {
            0.0
        };
        self.filter.taps(t)
    }

    #[inline]
    fn taps(&self, x: f64, y: f64) -> (Taps, Taps) {
        (self.taps1(x), self.taps1(y))
    }

    /// [`TableTexture::interpolate`] at the points `((i + 0.5) * sx, (j +
    /// 0.5) * sy)` of a `new_w x new_h` grid, as interleaved rows of
    /// `channels` floats: the same bits as one `interpolate` per point,
    /// computed separably (each stored row filtered along `x` once
    /// per output column, then rows combined along `y`). Rows run in parallel
    /// (rayon); the result does not depend on the thread count.
    #[must_use]
    pub fn interpolate_grid(&self, new_w: usize, new_h: usize, sx: f64, sy: f64) -> Vec<f32> {
        let mut out = crate::simd::mem::output_buffer(new_w * new_h * self.texels.channels());
        self.interpolate_grid_into(new_w, new_h, sx, sy, &mut out);
        out
    }

    /// [`TableTexture::interpolate_grid`] into a caller's buffer (reused
    /// across calls, it saves the page faults of a fresh allocation).
    ///
    /// # Panics
    /// If `out.len() != new_w * new_h * channels`.
    pub fn interpolate_grid_into(
        &self,
        new_w: usize,
        new_h: usize,
        sx: f64,
        sy: f64,
        out: &mut [f32],
    ) {
        let (tab, pad) = self.store();
        let src = super::grid::Source {
            tab,
            pad,
            size: self.size(),
            wrap: self.wrap,
        };
        super::grid::grid_into(&src, &|t| self.taps1(t), new_w, new_h, [sx, sy], out);
    }

    /// The filtered value at texel coordinates `(x, y)` (unused channels
    /// 0). Range: for `nearest`, `bilinear` and both B-splines within the
    /// range of the texels (and border colour); `bicubic` may overshoot by
    /// up to 25% of the local step (its negative lobes).
    #[must_use]
    #[inline]
    pub fn interpolate(&self, x: f64, y: f64) -> Vec4 {
        let (tx, ty) = self.taps(x, y);
        match (self.texels.channels(), tx.count) {
            (1, 2) => self.kernel::<1, 2>(&tx, &ty),
            (1, 4) => self.kernel::<1, 4>(&tx, &ty),
            (3, 2) => self.kernel::<3, 2>(&tx, &ty),
            (3, 4) => self.kernel::<3, 4>(&tx, &ty),
            (4, 2) => self.kernel::<4, 2>(&tx, &ty),
            (4, 4) => self.kernel::<4, 4>(&tx, &ty),
            _ => self.interpolate_generic(&tx, &ty),
        }
    }

    /// The definition of [`TableTexture::interpolate`]: every tap through
    /// [`TableTexture::fetch`].
    fn interpolate_generic(&self, tx: &Taps, ty: &Taps) -> Vec4 {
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

impl ColorField<DVec2> for TableTexture {
    fn color(&self, p: DVec2) -> Vec3 {
        self.sample_rgba(p).truncate()
    }
}

impl Field<DVec2> for TableTexture {
    fn sample(&self, p: Vec2) -> f32 {
        TableTexture::sample(self, p.as_dvec2()).x
    }
    fn sample64(&self, p: DVec2) -> f32 {
        TableTexture::sample(self, p).x
    }
    fn sample_grad64(&self, p: DVec2) -> ValueGrad2 {
        let g = TableTexture::sample_grad(self, p);
        ValueGrad2::new(g.value.x, Vec2::new(g.dx.x, g.dy.x))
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
            assert_eq!(Field::<DVec2>::sample64(&tt, p), a);
            assert_eq!(tt.color(p), Vec3::splat(a));
        }
    }

    /// The specialised kernels return the same bits as the generic
    /// definition (every tap through `fetch`) for every filter, wrap mode
    /// and channel count, inside, across and far outside the table.
    #[test]
    fn fast_kernels_equal_the_generic_definition_bit_for_bit() {
        let mut s = 0x1234_5678u32;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            s
        };
        for ch in 1..=4 {
            let t = Texture::from_fn(7, 5, ch, |x, y| {
                Vec4::new(x as f32 * 0.1 - 0.3, y as f32 * 0.37, (x * y) as f32, -1.5)
            })
            .unwrap();
            for wrap in Wrap::ALL {
                let mode = WrapMode {
                    u: wrap,
                    v: Wrap::ALL[(wrap as usize + 1) % 4],
                    border: Vec4::new(0.25, -0.5, 0.75, 1.0),
                };
                for filter in Filter::ALL {
                    let tt = TableTexture::new(t.clone(), filter, mode);
                    for _ in 0..300 {
                        let x = (next() as f64 / u32::MAX as f64) * 24.0 - 8.0;
                        let y = (next() as f64 / u32::MAX as f64) * 20.0 - 7.0;
                        let (tx, ty) = tt.taps(x, y);
                        let fast = tt.interpolate(x, y).to_array().map(f32::to_bits);
                        let slow = tt
                            .interpolate_generic(&tx, &ty)
                            .to_array()
                            .map(f32::to_bits);
                        assert_eq!(fast, slow, "{ch} ch {filter} {wrap} ({x}, {y})");
                    }
                }
            }
        }
    }

    /// The separable grid evaluation equals one `interpolate` per point,
    /// bit for bit, when magnifying, shrinking or keeping an axis.
    #[test]
    fn grid_equals_pointwise_bit_for_bit() {
        for ch in [1, 2, 3, 4] {
            let t = Texture::from_fn(6, 5, ch, |x, y| {
                Vec4::new(x as f32 * 0.3, (x * y) as f32 * 0.11 - 0.4, y as f32, 0.5)
            })
            .unwrap();
            for wrap in Wrap::ALL {
                let mode = WrapMode::uniform(wrap).with_border(Vec4::new(0.2, -0.7, 0.9, 1.0));
                for filter in Filter::ALL {
                    let tt = TableTexture::new(t.clone(), filter, mode);
                    for (nw, nh) in [(17, 11), (6, 13), (4, 5), (1, 1)] {
                        let (sx, sy) = (6.0 / nw as f64, 5.0 / nh as f64);
                        let g = tt.interpolate_grid(nw, nh, sx, sy);
                        for j in 0..nh {
                            for i in 0..nw {
                                let v =
                                    tt.interpolate((i as f64 + 0.5) * sx, (j as f64 + 0.5) * sy);
                                let o = (j * nw + i) * ch;
                                for c in 0..ch {
                                    assert_eq!(
                                        g[o + c].to_bits(),
                                        v[c].to_bits(),
                                        "{ch} ch {filter} {wrap} {nw}x{nh} ({i},{j}) c{c}"
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}
