//! Sparse convolution noise (Lewis 1989, lecture 8.5).
//!
//! The noise is the convolution of a radially symmetric filter `h` with a
//! Poisson process of weighted impulses,
//! `n(p) = sum_k a_k h(|p - x_k|^2 / R^2)`, with uniform random positions
//! `x_k`, weights `a_k` uniform in `[-1, 1]` and filter radius `R`.
//!
//! # How it is evaluated (the lecture's efficient implementation)
//! Space is cut into square (cubic) cells of side `R`. Cell `c` owns a
//! Poisson-distributed number of impulses (mean `lambda` per cell), drawn by a
//! [`CellRng`] seeded with `hash(c, seed)`: nothing is stored and nothing
//! repeats (up to the 2^32 wrap of the cell index). A sample visits the 3x3
//! (3D: 3x3x3) block of cells around its own and skips every cell whose box
//! lies at least `R` away from the point, so it visits 9 cells in the worst
//! case and `5 + pi = 8.14` on average (3D: 27 worst, `7 + 3pi + 4pi/3 = 20.6`
//! on average), the lecture's "4 to 9 (8 to 27)". Why not the 2x2 block: that
//! needs cells of side `2R`, i.e. four times the impulses per cell, so
//! `16 lambda` impulse tests per sample instead of at most `9 lambda`.
//!
//!
//! Rows ([`Field::<DVec2>::fill_row`] and friends) replay the impulses of the cells
//! already visited from a small cache instead of drawing them again for every
//! neighbouring sample (same numbers in the same order, so rows equal
//! per-point sampling bit for bit), and skip the gradient when only values
//! are asked for; value rows also gather the impulses of the block around
//! each centre cell into columns for one distance pass, and sum the hits in
//! the per-point order: 2.9x fewer instructions per sample in 2D, 2.8x in 3D.
//!
//! # Density and quality
//! [`SparseParams::density`] is the mean number of impulses per *filter area*
//! (the disc of radius `R`; in 3D the ball), the lecture's measure. Per cell
//! that is `lambda = density / pi` (3D: `density / (4 pi / 3)`). Below about
//! 3 the noise is visibly a scatter of separate blobs; from about 10 on (the
//! lecture's threshold) it looks like smooth Gaussian noise; the cost grows
//! linearly: about `2.6 * density` kernel evaluations per 2D sample (3D:
//! `4.9 * density`). `docs/spectra.md` has the measured spectra and timings.
//!
//! # Normalisation and range
//! The variance of the raw sum is `lambda * E[a^2] * integral h^2`
//! (Campbell's theorem), so the output is divided by its square root and
//! multiplied by [`SPARSE_STD`]: mean 0 and standard deviation 1/3 for
//! *every* density (tested), so about 99.7 % of values lie in `[-1, 1]` once
//! the noise is Gaussian (density >= 10). The sum of impulses has no tight
//! bound; [`SparseNoise2::bound`] gives the hard (very loose) bound.
//!
//! # Kernels
//! [`RadialKernel`] profiles are functions of `s = (d / R)^2` with support
//! `s < 1`, so no square root is taken. [`KernelEval::Table`] reads `h(s)`
//! and `h'(s)` from a 1024-interval table (linear interpolation, error below
//! 5e-6); [`KernelEval::Direct`] evaluates the polynomial/exponential, for
//! comparison (and the benchmark). The analytic gradient sums `a_k h'(s) ds/dp`.
//!
//! # Periodic variant
//! With [`SparseParams::period`] set, the cell index is wrapped modulo an
//! integer period (in cells, i.e. in units of `R`) before hashing, so the
//! field tiles exactly: `f(p + P R e_x) == f(p)` bit for bit on lattice-aligned
//! points.
//!
//! # Non-finite input
//! A NaN or infinite coordinate gives value 0 and gradient 0.

use crate::field::{arr, Dim, Dims, Field, GradVec, Line, Point, PointOf, Reseed, ValueGrad};
use crate::hash::{hash_cell, CellRng};
use crate::kernel::node;
use crate::lattice::{Cell, Period};
use crate::noise::impulses::{
    cells, for_hits, neighbour, out_of_reach, visit, Block, Cached, Impulses,
};
use crate::noise::NoiseError;
use crate::param::Range;
use crate::seed::Seed;
use std::f64::consts::PI;
use std::sync::Arc;

/// The standard deviation every normalised sparse-convolution and Gabor noise
/// has, whatever its density.
pub const SPARSE_STD: f32 = 1.0 / 3.0;

/// Largest accepted [`SparseParams::density`] (impulses per filter area).
pub const MAX_DENSITY: f32 = 300.0;

/// Number of intervals of the `h(s)` table over `s in [0, 1]`.
pub const TABLE_INTERVALS: usize = 1024;

/// A radially symmetric filter profile `h(s)` of `s = (d / R)^2`, zero for
/// `s >= 1`, with `h(0) = 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum RadialKernel {
    /// `(1 - s)^2`: the quartic bump `(1 - d^2)^2`, C1 at the support edge.
    Bump2,
    /// `(1 - s)^3`: the sextic bump `(1 - d^2)^3`, C2 at the support edge.
    #[default]
    Bump3,
    /// `exp(-4 s) (1 - s)^2`: a Gaussian truncated at `d = R` (where it has
    /// fallen to `e^-4 = 1.8 %`) and windowed to be C1 at the edge.
    Gaussian,
}

impl RadialKernel {
    /// `h(s)` for `s >= 0`; 0 outside the support.
    #[must_use]
    #[inline]
    pub fn profile(self, s: f32) -> f32 {
        if s >= 1.0 {
            return 0.0;
        }
        let t = 1.0 - s;
        match self {
            RadialKernel::Bump2 => t * t,
            RadialKernel::Bump3 => t * t * t,
            RadialKernel::Gaussian => (-4.0 * s).exp() * t * t,
        }
    }

    /// `dh/ds` for `s >= 0`; 0 outside the support.
    #[must_use]
    #[inline]
    pub fn profile_deriv(self, s: f32) -> f32 {
        if s >= 1.0 {
            return 0.0;
        }
        let t = 1.0 - s;
        match self {
            RadialKernel::Bump2 => -2.0 * t,
            RadialKernel::Bump3 => -3.0 * t * t,
            RadialKernel::Gaussian => (-4.0 * s).exp() * (-4.0 * t * t - 2.0 * t),
        }
    }

    /// Order of continuity at the support edge (1 = C1, 2 = C2).
    #[must_use]
    pub fn continuity(self) -> u32 {
        match self {
            RadialKernel::Bump3 => 2,
            RadialKernel::Bump2 | RadialKernel::Gaussian => 1,
        }
    }
}

/// How the filter profile is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum KernelEval {
    /// From the precomputed `h(s)`, `h'(s)` table (no square root, no `exp`).
    #[default]
    Table,
    /// Direct evaluation of [`RadialKernel::profile`], for comparison.
    Direct,
}

/// Parameters of sparse convolution noise (`D` = 2 or 3). See the
/// [module docs](self).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SparseParams<const D: usize> {
    /// Source of randomness. Default `Seed(0)`.
    pub seed: Seed,
    /// Mean number of impulses per filter area (disc of radius `radius`; in
    /// 3D the ball). Range `(0, 300]`; default 10 (the lecture's quality
    /// threshold).
    pub density: f32,
    /// Filter radius `R` in field units, also the cell side. Range
    /// `(0, 1e6]`; default 1.
    pub radius: f32,
    /// The filter profile. Default [`RadialKernel::Bump3`].
    pub kernel: RadialKernel,
    /// Table or direct kernel evaluation. Default [`KernelEval::Table`].
    pub eval: KernelEval,
    /// Optional period per axis in cells (field units `period * radius`);
    /// 0 = not periodic. Default none.
    pub period: Period<D>,
}

impl<const D: usize> SparseParams<D> {
    /// The defaults ([`Default::default`] returns them), a constant so that
    /// the description format's node specs read them.
    pub const DEFAULT: Self = Self {
        seed: Seed(0),
        density: 10.0,
        radius: 1.0,
        kernel: RadialKernel::Bump3,
        eval: KernelEval::Table,
        period: Period::NONE,
    };
}

impl<const D: usize> Default for SparseParams<D> {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl<const D: usize> SparseParams<D> {
    /// The range of [`SparseParams::density`].
    pub const DENSITY: Range = Range::open_closed(0.0, MAX_DENSITY as f64);
    /// The range of [`SparseParams::radius`].
    pub const RADIUS: Range = Range::open_closed(0.0, 1e6);

    /// Checks every parameter.
    ///
    /// # Errors
    /// [`NoiseError::Range`] naming `density` or `radius`.
    pub fn validate(&self) -> Result<(), NoiseError> {
        Self::DENSITY.check("density", f64::from(self.density))?;
        Self::RADIUS.check("radius", f64::from(self.radius))?;
        Ok(())
    }
}

/// A Poisson sampler by inversion of the CDF stored as `u32` thresholds: one
/// random number per cell.
#[derive(Clone, Debug)]
pub(crate) struct Poisson {
    /// `thresholds[k] = P(N <= k) * 2^32`; the count is the number of
    /// thresholds `<= u`.
    thresholds: Arc<[u32]>,
}

impl Poisson {
    pub(crate) fn new(mean: f64) -> Self {
        let mut t = Vec::new();
        let mut p = (-mean).exp();
        let mut cdf = p;
        let mut k = 0u32;
        // Stop when the tail is below 2^-32 (the resolution of `u`), or at the
        // hard cap: k <= mean + 12 sqrt(mean) + 16.
        let cap = (mean + 12.0 * mean.sqrt() + 16.0) as u32;
        while cdf < 1.0 - 2.0f64.powi(-32) && k < cap {
            t.push((cdf * 4_294_967_296.0) as u32);
            k += 1;
            p *= mean / k as f64;
            cdf += p;
        }
        Poisson {
            thresholds: t.into(),
        }
    }

    /// The count for the uniform 32-bit number `u`.
    #[inline(always)]
    pub(crate) fn sample(&self, u: u32) -> u32 {
        let mut n = 0;
        for &t in self.thresholds.iter() {
            if u < t {
                break;
            }
            n += 1;
        }
        n
    }

    /// The largest count [`Poisson::sample`] can return.
    pub(crate) fn max_count(&self) -> u32 {
        self.thresholds.len() as u32
    }
}

/// `min(trunc(x), TABLE_INTERVALS)` for `x >= 0` (and 0 for NaN), as
/// `x as usize` would give, through the cheaper signed conversion (`f32` to
/// `usize` is a long saturating sequence on x86-64).
#[inline(always)]
fn table_index(x: f32) -> usize {
    (x as i32).clamp(0, TABLE_INTERVALS as i32) as usize
}

/// `h(s)` and `h'(s)` tabulated at `s = i / TABLE_INTERVALS`.
#[derive(Clone, Debug)]
pub(crate) struct KernelTable {
    entries: Arc<[[f32; 2]]>,
}

impl KernelTable {
    pub(crate) fn new(h: impl Fn(f64) -> (f64, f64)) -> Self {
        let entries: Vec<[f32; 2]> = (0..=TABLE_INTERVALS + 1)
            .map(|i| {
                let s = (i as f64 / TABLE_INTERVALS as f64).min(1.0);
                let (v, d) = if s >= 1.0 { (0.0, 0.0) } else { h(s) };
                [v as f32, d as f32]
            })
            .collect();
        KernelTable {
            entries: entries.into(),
        }
    }

    /// `(h(s), h'(s))` by linear interpolation, for `0 <= s < 1`.
    #[inline(always)]
    pub(crate) fn lookup(&self, s: f32) -> (f32, f32) {
        let x = s * TABLE_INTERVALS as f32;
        let i = table_index(x);
        let t = x - i as f32;
        let a = self.entries[i];
        let b = self.entries[i + 1];
        (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
    }

    /// `h(s)` alone, bit-identical to `lookup(s).0`.
    #[inline(always)]
    pub(crate) fn lookup_value(&self, s: f32) -> f32 {
        let x = s * TABLE_INTERVALS as f32;
        let i = table_index(x);
        let t = x - i as f32;
        let a = self.entries[i][0];
        let b = self.entries[i + 1][0];
        a + t * (b - a)
    }
}

/// The state shared by the 2D and 3D noises.
#[derive(Clone, Debug)]
struct Core {
    kernel: RadialKernel,
    eval: KernelEval,
    seed32: u32,
    inv_radius: f64,
    /// Output scale: `SPARSE_STD / sqrt(raw variance)`.
    norm: f32,
    poisson: Poisson,
    table: KernelTable,
}

impl Core {
    fn new<const D: usize>(params: &SparseParams<D>) -> Result<Self, NoiseError> {
        params.validate()?;
        let dim = D;
        let kernel = params.kernel;
        // Filter area in cell units (cell side = R): pi (2D) or 4 pi / 3 (3D).
        let filter_volume = if dim == 2 { PI } else { 4.0 * PI / 3.0 };
        let lambda = params.density as f64 / filter_volume;
        // integral of h(|d|^2)^2 over the support (unit disc or ball), by
        // Simpson's rule in r.
        let shell = |r: f64| {
            let h = kernel.profile((r * r) as f32) as f64;
            let area = if dim == 2 {
                2.0 * PI * r
            } else {
                4.0 * PI * r * r
            };
            h * h * area
        };
        let energy = simpson(shell, 0.0, 1.0, 2048);
        let variance = lambda * (1.0 / 3.0) * energy;
        let table = KernelTable::new(|s| {
            (
                kernel.profile(s as f32) as f64,
                kernel.profile_deriv(s as f32) as f64,
            )
        });
        Ok(Core {
            kernel,
            eval: params.eval,
            seed32: params.seed.hash32(),
            inv_radius: 1.0 / params.radius as f64,
            norm: (SPARSE_STD as f64 / variance.sqrt()) as f32,
            poisson: Poisson::new(lambda),
            table,
        })
    }

    #[inline(always)]
    fn profile(&self, s: f32) -> (f32, f32) {
        match self.eval {
            KernelEval::Table => self.table.lookup(s),
            KernelEval::Direct => (self.kernel.profile(s), self.kernel.profile_deriv(s)),
        }
    }

    /// `h(s)` alone, bit-identical to `profile(s).0`.
    #[inline(always)]
    fn profile_value(&self, s: f32) -> f32 {
        match self.eval {
            KernelEval::Table => self.table.lookup_value(s),
            KernelEval::Direct => self.kernel.profile(s),
        }
    }

    /// `(h, h')` when `GRAD`, else `(h, 0)`.
    #[inline(always)]
    fn profile_for<const GRAD: bool>(&self, s: f32) -> (f32, f32) {
        if GRAD {
            self.profile(s)
        } else {
            (self.profile_value(s), 0.0)
        }
    }

    fn bound(&self, cells: u32) -> f32 {
        self.norm * self.poisson.max_count() as f32 * cells as f32
    }
}

/// Draws the impulses of a cell: `D` coordinates in `[0, 1)` then the
/// amplitude, stored as `[c_0, .., c_{D-1}, a, ..]` (the raw index is
/// wrapped by the period first).
struct Draw<'a, const D: usize> {
    core: &'a Core,
    period: &'a Period<D>,
}

impl<const D: usize> Impulses<[i32; D], 4> for Draw<'_, D> {
    #[inline(always)]
    fn each(&mut self, cell: [i32; D], mut f: impl FnMut(&[f32; 4])) {
        let cell = node(self.period, cell, [0; D]);
        let mut rng = CellRng::new(hash_cell(self.core.seed32, cell));
        let count = self.core.poisson.sample(rng.next_u32());
        for _ in 0..count {
            let mut imp = [0.0f32; 4];
            for c in &mut imp[..D] {
                *c = rng.next_unit();
            }
            imp[D] = rng.next_signed();
            f(&imp);
        }
    }
    fn max_count(&self) -> usize {
        self.core.poisson.max_count() as usize
    }
}

/// Composite Simpson's rule with `n` (even) intervals.
pub(crate) fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + i as f64 * h);
    }
    s * h / 3.0
}

/// Lewis sparse convolution noise over the plane (`D = 2`) or space
/// (`D = 3`).
///
/// Output: mean 0, standard deviation [`SPARSE_STD`] (1/3) for every density;
/// no tight bound (see [`SparseNoise::bound`]). Gradient: analytic, in
/// value units per field unit.
///
/// ```
/// use proctex::noise::sparse::{SparseNoise2, SparseParams};
/// use proctex::{Field, Seed};
/// let n = SparseNoise2::new(SparseParams { seed: Seed(1), ..Default::default() }).unwrap();
/// let v = n.sample(glam::Vec2::new(0.3, 4.5));
/// assert!(v.abs() < n.bound());
/// ```
#[derive(Clone, Debug)]
pub struct SparseNoise<const D: usize> {
    core: Core,
    params: SparseParams<D>,
}

/// 2D sparse convolution noise.
pub type SparseNoise2 = SparseNoise<2>;
/// 3D sparse convolution noise.
pub type SparseNoise3 = SparseNoise<3>;

impl<const D: usize> SparseNoise<D> {
    /// The noise for `params` (periodic when `params.period` is).
    ///
    /// # Errors
    /// [`NoiseError::Range`] when a parameter is out of range.
    pub fn new(params: SparseParams<D>) -> Result<Self, NoiseError> {
        Ok(SparseNoise {
            core: Core::new(&params)?,
            params,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &SparseParams<D> {
        &self.params
    }

    /// A hard bound on `|value|` (loose: every visited cell holding its
    /// maximum count of impulses, all of weight 1 at the centre).
    #[must_use]
    pub fn bound(&self) -> f32 {
        self.core.bound(cells(D) as u32)
    }

    /// The value and gradient in cell units (before the `1 / R` chain rule;
    /// the gradient is zero unless `GRAD`), with the impulses from `src`.
    #[inline(always)]
    fn eval_with<const GRAD: bool>(
        &self,
        p: [f64; D],
        src: &mut impl Impulses<[i32; D], 4>,
    ) -> (f32, [f32; D]) {
        if !p.iter().all(|x| x.is_finite()) {
            return (0.0, [0.0; D]);
        }
        let c = Cell::from_f64(p.map(|x| x * self.core.inv_radius));
        let mut v = 0.0f32;
        let mut g = [0.0f32; D];
        visit(c, src, |d, s, imp| {
            let a = imp[D];
            let (h, dh) = self.core.profile_for::<GRAD>(s);
            v += a * h;
            if GRAD {
                let w = 2.0 * a * dh;
                for (gk, dk) in g.iter_mut().zip(d) {
                    *gk += w * dk;
                }
            }
        });
        (v * self.core.norm, g.map(|x| x * self.core.norm))
    }

    fn draw(&self) -> Draw<'_, D> {
        Draw {
            core: &self.core,
            period: &self.params.period,
        }
    }

    /// Value and field-unit gradient at `p`, with impulses from `src`.
    #[inline]
    fn grad_with(&self, p: [f64; D], src: &mut impl Impulses<[i32; D], 4>) -> (f32, [f32; D]) {
        let (v, g) = self.eval_with::<true>(p, src);
        (v, g.map(|x| x * self.core.inv_radius as f32))
    }

    /// `out[i] = value at point(i)`: the impulses cached along the points
    /// and gathered per centre cell into a [`Block`], the distances to all
    /// of them in one vectorised pass, then the hits summed in the per-point
    /// order (so each value equals `sample64` bit for bit).
    fn fill_points(&self, point: impl Fn(usize) -> [f64; D], out: &mut [f32]) {
        let mut src = Cached::new(self.draw());
        let mut blk = Block::<[i32; D], 4, D>::new();
        let mut dist = Vec::new();
        for (i, o) in out.iter_mut().enumerate() {
            let p = point(i);
            if !p.iter().all(|x| x.is_finite()) {
                *o = 0.0;
                continue;
            }
            let c = Cell::from_f64(p.map(|x| x * self.core.inv_radius));
            let f = c.frac;
            blk.gather(c.cell, |k| neighbour(c.cell, k), &mut src);
            let skip = out_of_reach(f);
            let n = blk.len();
            dist.resize(n, 0.0f32);
            // One pass per axis over sliced columns (no bounds checks, so
            // it vectorises); the sum runs in axis order as in `visit`.
            let (off, col) = (&blk.off[0][..n], &blk.cols[0][..n]);
            for ((s, &o), &x) in dist.iter_mut().zip(off).zip(col) {
                let d = (f[0] - o) - x;
                *s = d * d;
            }
            for (a, &fa) in f.iter().enumerate().skip(1) {
                let (off, col) = (&blk.off[a][..n], &blk.cols[a][..n]);
                for ((s, &o), &x) in dist.iter_mut().zip(off).zip(col) {
                    let d = (fa - o) - x;
                    *s += d * d;
                }
            }
            let amp = &blk.cols[D][..n];
            let mut v = 0.0f32;
            for_hits(&dist, |j| {
                if !skip[usize::from(blk.cell[j])] {
                    v += amp[j] * self.core.profile_value(dist[j]);
                }
            });
            *o = v * self.core.norm;
        }
    }

    /// `out[i] = (value, gradient) at point(i)`, with the impulses cached
    /// along the points.
    fn fill_points_grad<G: GradVec>(
        &self,
        point: impl Fn(usize) -> [f64; D],
        out: &mut [ValueGrad<G>],
    ) {
        let mut src = Cached::new(self.draw());
        for (i, o) in out.iter_mut().enumerate() {
            let (v, g) = self.grad_with(point(i), &mut src);
            *o = ValueGrad::new(v, G::from_fn(|a| g[a]));
        }
    }
}

impl<const D: usize> Field<PointOf<D>> for SparseNoise<D>
where
    Dim<D>: Dims,
{
    fn sample(&self, p: <PointOf<D> as Point>::F32) -> f32 {
        self.sample64(PointOf::<D>::from_f32(p))
    }
    fn sample64(&self, p: PointOf<D>) -> f32 {
        self.eval_with::<false>(arr(p), &mut self.draw()).0
    }
    fn sample_grad(&self, p: <PointOf<D> as Point>::F32) -> ValueGrad<<PointOf<D> as Point>::G> {
        self.sample_grad64(PointOf::<D>::from_f32(p))
    }
    fn sample_grad64(&self, p: PointOf<D>) -> ValueGrad<<PointOf<D> as Point>::G> {
        let (v, g) = self.grad_with(arr(p), &mut self.draw());
        ValueGrad::new(v, GradVec::from_fn(|a| g[a]))
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
    fn sample_line(&self, line: &Line<PointOf<D>>, out: &mut [f32]) {
        let l = line.to_d::<D>();
        self.fill_points(|i| l.point(i), out);
    }
    fn sample_line_grad(
        &self,
        line: &Line<PointOf<D>>,
        out: &mut [ValueGrad<<PointOf<D> as Point>::G>],
    ) {
        let l = line.to_d::<D>();
        self.fill_points_grad(|i| l.point(i), out);
    }
    fn sample_points(&self, points: &[PointOf<D>], out: &mut [f32]) {
        let n = out.len().min(points.len());
        self.fill_points(|i| arr(points[i]), &mut out[..n]);
    }
    fn sample_points_grad(
        &self,
        points: &[PointOf<D>],
        out: &mut [ValueGrad<<PointOf<D> as Point>::G>],
    ) {
        let n = out.len().min(points.len());
        self.fill_points_grad(|i| arr(points[i]), &mut out[..n]);
    }
}

impl<const D: usize> Reseed for SparseNoise<D> {
    fn reseed(&self, seed: Seed) -> Self {
        let mut n = self.clone();
        n.params.seed = seed;
        n.core.seed32 = seed.hash32();
        n
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::field::{ValueGrad2, ValueGrad3};
    use glam::{DVec2, DVec3, Vec2};

    fn noise2(density: f32, eval: KernelEval) -> SparseNoise2 {
        SparseNoise2::new(SparseParams {
            density,
            eval,
            seed: Seed(7),
            ..SparseParams::default()
        })
        .unwrap()
    }

    /// Sample variance at `n` well separated points (3 radii apart, so the
    /// samples are independent).
    fn variance(f: impl Fn(f64, f64) -> f32, n: usize) -> f64 {
        let side = (n as f64).sqrt() as usize;
        let mut sum = 0.0;
        let mut sum2 = 0.0;
        for j in 0..side {
            for i in 0..side {
                let v = f(i as f64 * 3.0 + 0.37, j as f64 * 3.0 + 0.61) as f64;
                sum += v;
                sum2 += v * v;
            }
        }
        let m = (side * side) as f64;
        sum2 / m - (sum / m) * (sum / m)
    }

    #[test]
    fn kernels_are_one_at_centre_and_vanish_smoothly_at_the_edge() {
        for k in [
            RadialKernel::Bump2,
            RadialKernel::Bump3,
            RadialKernel::Gaussian,
        ] {
            assert_eq!(k.profile(0.0), 1.0);
            assert_eq!(k.profile(1.0), 0.0);
            assert_eq!(k.profile(5.0), 0.0);
            // C1: h and dh/ds tend to 0 at s = 1.
            assert!(k.profile(0.9999) < 1e-6, "{k:?}");
            assert!(k.profile_deriv(0.9999).abs() < 1e-3, "{k:?}");
            // The derivative matches a central difference inside.
            for s in [0.1f32, 0.4, 0.8] {
                let fd = (k.profile(s + 1e-3) - k.profile(s - 1e-3)) / 2e-3;
                assert!((fd - k.profile_deriv(s)).abs() < 1e-2, "{k:?} {s}");
            }
        }
    }

    #[test]
    fn table_index_is_the_saturating_truncation() {
        for x in [
            0.0,
            0.5,
            1.0,
            3.99,
            1023.999,
            1024.0,
            1024.5,
            5e9,
            f32::INFINITY,
            -0.0,
            f32::NAN,
        ] {
            assert_eq!(table_index(x), (x as usize).min(TABLE_INTERVALS), "{x}");
        }
    }

    #[test]
    fn table_matches_direct_kernel() {
        for kernel in [
            RadialKernel::Bump2,
            RadialKernel::Bump3,
            RadialKernel::Gaussian,
        ] {
            let t = KernelTable::new(|s| {
                (
                    kernel.profile(s as f32) as f64,
                    kernel.profile_deriv(s as f32) as f64,
                )
            });
            let mut worst = 0.0f32;
            for i in 0..10_000 {
                let s = i as f32 / 10_000.0;
                let (h, _) = t.lookup(s);
                worst = worst.max((h - kernel.profile(s)).abs());
            }
            assert!(worst < 5e-6, "{kernel:?}: {worst}");
        }
        // And the whole noise agrees between the two evaluation modes.
        let a = noise2(10.0, KernelEval::Table);
        let b = noise2(10.0, KernelEval::Direct);
        for i in 0..500 {
            let p = Vec2::new(i as f32 * 0.173, i as f32 * 0.291 - 40.0);
            assert!((a.sample(p) - b.sample(p)).abs() < 1e-4);
        }
    }

    #[test]
    fn poisson_counts_have_the_right_mean_and_variance() {
        for mean in [0.3, 3.2, 30.0] {
            let p = Poisson::new(mean);
            let mut rng = CellRng::new(99);
            let n = 200_000;
            let (mut s, mut s2) = (0.0, 0.0);
            for _ in 0..n {
                let k = p.sample(rng.next_u32()) as f64;
                s += k;
                s2 += k * k;
            }
            let m = s / n as f64;
            let var = s2 / n as f64 - m * m;
            assert!(
                (m - mean).abs() < 0.02 * mean.max(1.0),
                "mean {m} vs {mean}"
            );
            assert!(
                (var - mean).abs() < 0.05 * mean.max(1.0),
                "var {var} vs {mean}"
            );
        }
    }

    #[test]
    fn variance_does_not_depend_on_density() {
        let target = (SPARSE_STD * SPARSE_STD) as f64;
        for density in [1.0, 3.0, 10.0, 30.0, 100.0] {
            let n = noise2(density, KernelEval::Table);
            let v = variance(|x, y| n.sample64(DVec2::new(x, y)), 20_000);
            assert!(
                (v / target - 1.0).abs() < 0.08,
                "density {density}: variance {v}, expected {target}"
            );
        }
        for kernel in [RadialKernel::Bump2, RadialKernel::Gaussian] {
            let n = SparseNoise2::new(SparseParams {
                kernel,
                seed: Seed(3),
                ..SparseParams::default()
            })
            .unwrap();
            let v = variance(|x, y| n.sample64(DVec2::new(x, y)), 20_000);
            assert!((v / target - 1.0).abs() < 0.08, "{kernel:?}: {v}");
        }
        for density in [2.0, 20.0] {
            let n = SparseNoise3::new(SparseParams {
                density,
                seed: Seed(5),
                ..SparseParams::default()
            })
            .unwrap();
            let v = variance(|x, y| n.sample64(DVec3::new(x, y, 0.5 * x - y)), 20_000);
            assert!((v / target - 1.0).abs() < 0.08, "3D {density}: {v}");
        }
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let h = 1e-3;
        for eval in [KernelEval::Table, KernelEval::Direct] {
            let n = SparseNoise2::new(SparseParams {
                radius: 0.7,
                eval,
                seed: Seed(11),
                ..SparseParams::default()
            })
            .unwrap();
            assert!(n.has_analytic_gradient());
            for i in 0..300 {
                let p = DVec2::new(i as f64 * 0.137 - 9.0, i as f64 * 0.071 + 3.0);
                let g = n.sample_grad64(p);
                let fx = (n.sample64(p + DVec2::X * h) - n.sample64(p - DVec2::X * h)) as f64
                    / (2.0 * h);
                let fy = (n.sample64(p + DVec2::Y * h) - n.sample64(p - DVec2::Y * h)) as f64
                    / (2.0 * h);
                assert_eq!(g.value, n.sample64(p));
                let err = (g.grad.x as f64 - fx)
                    .abs()
                    .max((g.grad.y as f64 - fy).abs());
                assert!(
                    err < 2e-2 * (1.0 + g.grad.length() as f64),
                    "{eval:?} {p}: {g:?} vs {fx} {fy}"
                );
            }
        }
        let n = SparseNoise3::new(SparseParams {
            seed: Seed(2),
            ..SparseParams::default()
        })
        .unwrap();
        for i in 0..200 {
            let p = DVec3::new(i as f64 * 0.131, i as f64 * -0.077, i as f64 * 0.053 + 1.0);
            let g = n.sample_grad64(p);
            for (axis, e) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
                let fd = (n.sample64(p + e * h) - n.sample64(p - e * h)) as f64 / (2.0 * h);
                assert!((g.grad[axis] as f64 - fd).abs() < 2e-2 * (1.0 + g.grad.length() as f64));
            }
        }
    }

    /// Row origins and steps that stress the cache: small and large steps,
    /// negative steps, huge coordinates, non-finite values.
    pub(crate) fn row_cases() -> Vec<(f64, f64, f64)> {
        vec![
            (0.13, 0.0371, 2.4),
            (-3.7, 0.5, -1.25),
            (5.0, -0.29, 0.999),
            (1e9 + 0.3, 0.061, -1e9),
            (0.0, 3.3, 7.0),
            (2.5, 0.0, 0.5),
            (f64::NAN, 0.1, 0.5),
            (0.5, f64::INFINITY, 0.5),
        ]
    }

    #[test]
    fn rows_equal_per_point_sampling_bit_for_bit() {
        for (eval, period) in [
            (KernelEval::Table, Period::NONE),
            (KernelEval::Direct, Period::NONE),
            (KernelEval::Table, Period([3, 5])),
        ] {
            for density in [2.0, 10.0, 40.0] {
                let n = SparseNoise2::new(SparseParams {
                    density,
                    eval,
                    period,
                    seed: Seed(11),
                    ..SparseParams::default()
                })
                .unwrap();
                for (x0, dx, y) in row_cases() {
                    let o = DVec2::new(x0, y);
                    let pt = |i: usize| DVec2::new(x0 + i as f64 * dx, y);
                    let mut row = vec![0.0; 150];
                    n.sample_line(&Line::along_x(o, dx), &mut row);
                    let mut aff = vec![0.0; 150];
                    let (k, off) = (1.7, DVec2::new(-0.4, 9.1));
                    n.sample_line(&Line::along_x(o, dx).then_affine(k, off).unwrap(), &mut aff);
                    let mut grad = vec![ValueGrad2::constant(0.0); 150];
                    n.sample_line_grad(&Line::along_x(o, dx), &mut grad);
                    for i in 0..150 {
                        assert_eq!(
                            row[i].to_bits(),
                            n.sample64(pt(i)).to_bits(),
                            "{x0} {dx} {i}"
                        );
                        let want = n.sample64(pt(i) * k + off);
                        assert_eq!(aff[i].to_bits(), want.to_bits(), "affine {x0} {dx} {i}");
                        let g = n.sample_grad64(pt(i));
                        assert_eq!(grad[i].value.to_bits(), g.value.to_bits());
                        assert_eq!(grad[i].grad.x.to_bits(), g.grad.x.to_bits());
                        assert_eq!(grad[i].grad.y.to_bits(), g.grad.y.to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn rows_equal_per_point_sampling_bit_for_bit_3d() {
        for period in [Period::NONE, Period([2, 3, 4])] {
            let n = SparseNoise3::new(SparseParams {
                density: 10.0,
                period,
                seed: Seed(5),
                ..SparseParams::default()
            })
            .unwrap();
            for (x0, dx, y) in row_cases() {
                let o = DVec3::new(x0, y, 0.37);
                // Along x, and along a skew direction crossing cells on all axes.
                for step in [
                    DVec3::new(dx, 0.0, 0.0),
                    DVec3::new(dx, 0.3 * dx, -0.7 * dx),
                ] {
                    let pt = |i: usize| Line::new(o, step).point(i);
                    let mut row = vec![0.0; 120];
                    n.fill_row(o, step, &mut row);
                    let mut aff = vec![0.0; 120];
                    let (k, off) = (0.6, DVec3::new(3.0, -2.0, 0.5));
                    n.sample_line(&Line::new(o, step).then_affine(k, off).unwrap(), &mut aff);
                    let mut grad = vec![ValueGrad3::constant(0.0); 120];
                    n.sample_line_grad(&Line::new(o, step), &mut grad);
                    for i in 0..120 {
                        assert_eq!(row[i].to_bits(), n.sample64(pt(i)).to_bits());
                        assert_eq!(aff[i].to_bits(), n.sample64(pt(i) * k + off).to_bits());
                        let g = n.sample_grad64(pt(i));
                        assert_eq!(grad[i].value.to_bits(), g.value.to_bits());
                        for a in 0..3 {
                            assert_eq!(grad[i].grad[a].to_bits(), g.grad[a].to_bits());
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn periodic_variant_tiles_exactly() {
        let n = SparseNoise2::new(SparseParams {
            seed: Seed(4),
            period: Period([5, 3]),
            ..SparseParams::default()
        })
        .unwrap();
        for j in 0..40 {
            for i in 0..40 {
                let p = DVec2::new(i as f64 / 8.0 - 2.0, j as f64 / 8.0 - 1.0);
                let a = n.sample_grad64(p);
                let bx = n.sample_grad64(p + DVec2::new(5.0, 0.0));
                let by = n.sample_grad64(p + DVec2::new(-10.0, 3.0));
                assert_eq!(a.value.to_bits(), bx.value.to_bits());
                assert_eq!(a.value.to_bits(), by.value.to_bits());
                assert_eq!(a.grad, bx.grad);
                assert_eq!(a.grad, by.grad);
            }
        }
        // Radius 0.5: the period is 4 cells = 2 field units.
        let n = SparseNoise3::new(SparseParams {
            radius: 0.5,
            period: Period::splat(4),
            seed: Seed(4),
            ..SparseParams::default()
        })
        .unwrap();
        for i in 0..200 {
            let p = DVec3::new(i as f64 / 16.0, (i % 7) as f64 / 4.0, (i % 5) as f64 / 8.0);
            assert_eq!(
                n.sample64(p).to_bits(),
                n.sample64(p + DVec3::new(2.0, -2.0, 4.0)).to_bits()
            );
        }
        // The non-periodic noise does not repeat there.
        let m = SparseNoise2::new(SparseParams {
            seed: Seed(4),
            ..SparseParams::default()
        })
        .unwrap();
        let p = DVec2::new(0.3, 0.4);
        assert_ne!(m.sample64(p), m.sample64(p + DVec2::new(5.0, 0.0)));
    }

    #[test]
    fn deterministic_and_seed_dependent() {
        let a = noise2(10.0, KernelEval::Table);
        let b = noise2(10.0, KernelEval::Table);
        let c = a.reseed(Seed(8));
        let mut differ = 0;
        for i in 0..100 {
            let p = Vec2::new(i as f32 * 0.31, 1.7);
            assert_eq!(a.sample(p).to_bits(), b.sample(p).to_bits());
            differ += usize::from(a.sample(p) != c.sample(p));
        }
        assert!(differ > 90);
    }

    #[test]
    fn values_stay_in_the_hard_bound_and_mostly_in_unit_range() {
        let n = noise2(10.0, KernelEval::Table);
        let mut inside = 0;
        let total = 40_000;
        for i in 0..total {
            let p = DVec2::new((i % 200) as f64 * 0.41, (i / 200) as f64 * 0.43);
            let v = n.sample64(p);
            assert!(v.abs() <= n.bound());
            inside += usize::from(v.abs() <= 1.0);
        }
        // Gaussian 3-sigma: 99.7 %.
        assert!(inside as f64 / total as f64 > 0.99, "{inside}");
    }

    #[test]
    fn huge_and_non_finite_coordinates() {
        let n = noise2(10.0, KernelEval::Table);
        assert_eq!(n.sample64(DVec2::new(f64::NAN, 1.0)), 0.0);
        assert_eq!(n.sample(Vec2::new(f32::INFINITY, 1.0)), 0.0);
        let g = n.sample_grad64(DVec2::new(1.0, f64::NEG_INFINITY));
        assert_eq!(g, ValueGrad2::constant(0.0));
        // Full detail at 1e9: small steps change the value continuously.
        let base = DVec2::new(1e9, -1e9);
        let mut prev = n.sample64(base);
        let mut distinct = 0;
        for i in 1..100 {
            let v = n.sample64(base + DVec2::new(i as f64 * 0.01, 0.0));
            assert!(v.is_finite());
            assert!((v - prev).abs() < 0.2, "jump at step {i}");
            distinct += usize::from(v != prev);
            prev = v;
        }
        assert!(distinct > 90);
    }

    #[test]
    fn bad_parameters_are_rejected_with_their_name() {
        let bad = [
            (
                SparseParams {
                    density: -1.0,
                    ..SparseParams::default()
                },
                "density",
            ),
            (
                SparseParams {
                    density: 0.0,
                    ..SparseParams::default()
                },
                "density",
            ),
            (
                SparseParams {
                    density: f32::NAN,
                    ..SparseParams::default()
                },
                "density",
            ),
            (
                SparseParams {
                    density: 301.0,
                    ..SparseParams::default()
                },
                "density",
            ),
            (
                SparseParams {
                    radius: 0.0,
                    ..SparseParams::default()
                },
                "radius",
            ),
            (
                SparseParams {
                    radius: -2.0,
                    ..SparseParams::default()
                },
                "radius",
            ),
            (
                SparseParams {
                    radius: f32::INFINITY,
                    ..SparseParams::default()
                },
                "radius",
            ),
        ];
        for (p, name) in bad {
            let e = SparseNoise2::new(p).unwrap_err();
            assert!(e.to_string().contains(&format!("`{name}`")), "{e}");
            let q = SparseParams::<3> {
                density: p.density,
                radius: p.radius,
                ..Default::default()
            };
            assert!(SparseNoise3::new(q).is_err());
        }
    }
}
