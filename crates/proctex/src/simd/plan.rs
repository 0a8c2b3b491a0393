//! The row machinery shared by the lattice kernels: the row's cell range, the
//! per-row *x plan* (the split and the x-axis weights of every sample,
//! computed once and reused by every row of a grid), the chunk loop with its
//! fallbacks, and the per-thread caches.
//!
//! A row is `q_i = (((x0 + i * dx) * s) * a + b) * c`, `i in 0..n` (f64, each step
//! rounded), split into cells `c_i` and fractions. `q_i` and `c_i` are
//! monotone in `i` (rounding and floor are monotone), so the cells of the
//! first and last sample bound the whole row, and a finite first and last
//! sample inside the split range put every sample there.
//!
//! # Why a plan
//! The x coordinates of a row do not depend on the row's `y` (or `z`): every
//! row of a grid, and every octave row of a fractal sum over it, splits the
//! same x values. The split (f64, so that results equal the scalar f64
//! path) and the x weights are about half of a 2D kernel's work, so
//! [`plan`] computes them once per distinct row line into an [`XPlan`] kept
//! in a small per-thread cache, and the per-row kernels only load them.

use super::backend::{split_one, Backend, Lane1, RowX};
use super::taps::{weights, Weights};
use crate::interp;
use crate::lattice::FAST_SPLIT;
use std::cell::RefCell;
use std::rc::Rc;

/// The lattice cells a row of `n` samples touches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct RowRange {
    /// The smallest cell, wrapped to i32 as the scalar path wraps it.
    pub cmin: i32,
    /// `cmax - cmin` (exact, computed in i64).
    pub span: usize,
}

#[inline]
fn cell64(r: &RowX, i: usize) -> Option<i64> {
    let q = r.q(i);
    if q.is_nan() || q.abs() >= FAST_SPLIT {
        return None;
    }
    let f = q.floor();
    let fr = (q - f) as f32;
    Some(f as i64 + i64::from(fr >= 1.0))
}

impl RowRange {
    /// The range of a row, or `None` when the fast path does not apply: a
    /// non-finite or huge coordinate, or more cells than `n + 2` (a row
    /// stepping more than a cell per sample, where tables do not pay).
    #[inline]
    pub(crate) fn new(r: &RowX, n: usize) -> Option<RowRange> {
        if n == 0 {
            return None;
        }
        let a = cell64(r, 0)?;
        let b = cell64(r, n - 1)?;
        let (lo, hi) = (a.min(b), a.max(b));
        let span = usize::try_from(hi - lo).ok()?;
        if span > n + 2 {
            return None;
        }
        Some(RowRange {
            cmin: lo as i32,
            span,
        })
    }

    /// Number of meaningful table entries per component: nodes
    /// `cmin - 1 ..= cmax + 2` (index `m = node - cmin + 1`).
    #[inline]
    pub(crate) fn nodes(&self) -> usize {
        self.span + 4
    }

    /// Table length per component: [`RowRange::nodes`] plus padding for the
    /// windowed loads (`LANES` entries read from any tap's index).
    #[inline]
    pub(crate) fn table_len(&self) -> usize {
        self.span + 4 + 20
    }
}

/// The x-axis interpolation a plan precomputes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum XKind {
    /// Two taps with the vectorised weights of [`Weights`].
    Two(Weights),
    /// `interp::nearest`: one tap at `cell + (t >= 0.5)`, weight 1.
    Nearest,
    /// White noise: one tap at `cell`, weight 1.
    Cell,
    /// `interp::catmull_rom`: four taps from `cell - 1`.
    CatmullRom,
    /// `interp::bspline`: four taps from `cell - 1`.
    BSpline,
}

impl XKind {
    /// Number of taps per axis.
    pub(crate) const fn taps(self) -> usize {
        match self {
            XKind::Two(_) => 2,
            XKind::Nearest | XKind::Cell => 1,
            XKind::CatmullRom | XKind::BSpline => 4,
        }
    }

    /// First tap offset, weights and derivative weights of one fraction
    /// (scalar; the same functions the reference path calls).
    pub(crate) fn scalar(self, t: f32) -> (i32, [f32; 4], [f32; 4]) {
        let mut w = [0.0; 4];
        let mut dw = [0.0; 4];
        let first = match self {
            XKind::Two(k) => {
                // SAFETY: the one-lane backend is plain scalar code.
                let (a, b) = unsafe { weights::<Lane1>(k, t) };
                w[..2].copy_from_slice(&a);
                dw[..2].copy_from_slice(&b);
                0
            }
            XKind::Nearest => {
                let (f, a, b) = interp::nearest(t);
                w[0] = a[0];
                dw[0] = b[0];
                f
            }
            XKind::Cell => {
                w[0] = 1.0;
                0
            }
            XKind::CatmullRom | XKind::BSpline => {
                let (a, b) = if self == XKind::CatmullRom {
                    interp::catmull_rom(t)
                } else {
                    interp::bspline(t)
                };
                w = a;
                dw = b;
                -1
            }
        };
        (first, w, dw)
    }
}

/// The split and x weights of every sample of one row line, for chunks of
/// `lanes` samples.
///
/// Sample `i` takes table index `m_i = cell_i + first_i - cmin + 1` for its
/// first tap. For chunk `j` (samples `j * lanes ..`), `base[j]` is the
/// smallest `m` of the chunk and `kl[i] = m_i - base[j] < lanes`, or
/// `base[j] == u32::MAX` when the chunk spans too many cells; then, as for
/// the tail samples past the last whole chunk, `kl[i] = m_i`.
pub(crate) struct XPlan {
    pub range: RowRange,
    pub n: usize,
    pub base: Vec<u32>,
    pub kl: Vec<i32>,
    /// Fractions.
    pub fx: Vec<f32>,
    /// Tap weights, tap `t` at `w[t * n + i]`.
    pub w: Vec<f32>,
    /// Tap derivative weights, same layout.
    pub dw: Vec<f32>,
}

impl XPlan {
    /// Pointer to the weights of tap `t` from sample `i`.
    ///
    /// # Safety
    /// `t` is below the plan's tap count and `i + LANES <= n` for the
    /// `LANES` values the caller reads (a chunk inside the row).
    #[inline(always)]
    pub(crate) unsafe fn w(&self, t: usize, i: usize) -> *const f32 {
        debug_assert!(t * self.n + i < self.w.len());
        // SAFETY: inside `self.w` by the caller's contract.
        unsafe { self.w.as_ptr().add(t * self.n + i) }
    }

    /// Pointer to the derivative weights of tap `t` from sample `i`.
    ///
    /// # Safety
    /// As [`XPlan::w`].
    #[inline(always)]
    pub(crate) unsafe fn dw(&self, t: usize, i: usize) -> *const f32 {
        debug_assert!(t * self.n + i < self.dw.len());
        // SAFETY: inside `self.dw` by the caller's contract.
        unsafe { self.dw.as_ptr().add(t * self.n + i) }
    }

    /// Pointer to the fractions from sample `i`.
    ///
    /// # Safety
    /// `i + LANES <= n` for the `LANES` values the caller reads.
    #[inline(always)]
    pub(crate) unsafe fn fx(&self, i: usize) -> *const f32 {
        debug_assert!(i < self.fx.len());
        // SAFETY: inside `self.fx` by the caller's contract.
        unsafe { self.fx.as_ptr().add(i) }
    }
}

/// Builds the plan of a row at backend `B` (the split and the 2-tap weights
/// vectorised, the other weights by the scalar functions).
#[inline(always)]
unsafe fn build_impl<B: Backend>(x: &RowX, n: usize, kind: XKind) -> Option<XPlan> {
    // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
    unsafe {
        let range = RowRange::new(x, n)?;
        let taps = kind.taps();
        let l = B::LANES;
        let nch = n / l;
        let mut p = XPlan {
            range,
            n,
            base: Vec::with_capacity(nch),
            kl: vec![0; n],
            fx: vec![0.0; n],
            w: vec![0.0; taps * n],
            dw: vec![0.0; taps * n],
        };
        let cmin = B::isplat(range.cmin.wrapping_sub(1));
        for c in 0..nch {
            let i0 = c * l;
            let (cell, f) = B::split_row(x, i0);
            B::istore(p.kl.as_mut_ptr().add(i0), B::isub(cell, cmin));
            B::store(p.fx.as_mut_ptr().add(i0), f);
            if let XKind::Two(k) = kind {
                let (w, dw) = weights::<B>(k, f);
                for t in 0..2 {
                    B::store(p.w.as_mut_ptr().add(t * n + i0), w[t]);
                    B::store(p.dw.as_mut_ptr().add(t * n + i0), dw[t]);
                }
            }
        }
        for i in nch * l..n {
            let (cell, f) = split_one(x, i).unwrap_or((range.cmin, 0.0));
            p.kl[i] = cell.wrapping_sub(range.cmin.wrapping_sub(1));
            p.fx[i] = f;
        }
        let vector_weights = matches!(kind, XKind::Two(_));
        for i in 0..n {
            if !vector_weights || i >= nch * l {
                let (first, w, dw) = kind.scalar(p.fx[i]);
                p.kl[i] = p.kl[i].wrapping_add(first);
                for t in 0..taps {
                    p.w[t * n + i] = w[t];
                    p.dw[t * n + i] = dw[t];
                }
            }
        }
        for c in 0..nch {
            let i0 = c * l;
            let (a, b) = (p.kl[i0], p.kl[i0 + l - 1]);
            let lo = a.min(b);
            if a.abs_diff(b) < l as u32 && lo >= 0 {
                for k in &mut p.kl[i0..i0 + l] {
                    *k -= lo;
                }
                p.base.push(lo as u32);
            } else {
                p.base.push(u32::MAX);
            }
        }
        Some(p)
    }
}

super::entry!(
    /// Builds a row's plan at `level` into `out` (`None`: no fast path).
    fn build_at = build_into(x: &RowX, n: usize, kind: XKind, out: &mut Option<XPlan>)
);

#[inline(always)]
unsafe fn build_into<B: Backend>(x: &RowX, n: usize, kind: XKind, out: &mut Option<XPlan>) {
    // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
    unsafe {
        *out = build_impl::<B>(x, n, kind);
    }
}

/// What a plan depends on, compared exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct PlanKey {
    x: [u64; 6],
    n: usize,
    kind: XKind,
    lanes: usize,
}

const PLANS: usize = 16;

/// The plan cache: entries, the next slot to replace, the last hit.
type PlanCache = (Vec<(PlanKey, Rc<XPlan>)>, usize, usize);

thread_local! {
    static PLAN_CACHE: RefCell<PlanCache> = const { RefCell::new((Vec::new(), 0, 0)) };
}

/// The plan of a row line at `level`, from the per-thread cache (rows of a
/// grid and octave rows share it) or built; `None` when the fast path does
/// not apply.
#[inline(always)]
pub(crate) fn plan(level: super::Level, x: &RowX, n: usize, kind: XKind) -> Option<Rc<XPlan>> {
    let key = PlanKey {
        x: [x.x0, x.dx, x.s, x.a, x.b, x.c].map(f64::to_bits),
        n,
        kind,
        lanes: level.lanes(),
    };
    let hit = PLAN_CACHE.with(|c| {
        let mut c = c.borrow_mut();
        // The last hit first: a fractal's octaves alternate, a grid's rows
        // repeat one line.
        let last = c.2;
        if let Some((k, p)) = c.0.get(last) {
            if *k == key {
                return Some(p.clone());
            }
        }
        let i = c.0.iter().position(|(k, _)| *k == key)?;
        c.2 = i;
        Some(c.0[i].1.clone())
    });
    if let Some(p) = hit {
        return Some(p);
    }
    let mut out = None;
    // SAFETY: `build_into` writes only through `out`.
    unsafe { build_at(level, x, n, kind, &mut out) };
    let p = Rc::new(out?);
    PLAN_CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if c.0.len() < PLANS {
            c.0.push((key, p.clone()));
        } else {
            let i = c.1;
            c.0[i] = (key, p.clone());
            c.1 = (i + 1) % PLANS;
        }
    });
    Some(p)
}

/// Output pointers: values, and optionally the gradient components.
#[derive(Clone, Copy)]
pub(crate) struct Out<const D: usize> {
    pub v: *mut f32,
    pub g: Option<[*mut f32; D]>,
}

/// A kernel run by [`run`]: `chunk::<B>(i0, m, kl)` fills samples
/// `i0 .. i0 + B::LANES`, where sample `i0 + l` reads its first tap at
/// table index `m + kl[l]`, `kl[l]` in `0..LANES`.
pub(crate) trait Chunk {
    /// One chunk of `B::LANES` samples.
    unsafe fn chunk<B: Backend>(&mut self, i0: usize, m: usize, kl: B::I);
}

/// Runs `k` over the plan's row in chunks of `B::LANES` (the plan must have
/// been built for `B::LANES`). Chunks spanning too many cells and the tail
/// run the one-lane kernel sample by sample (the same code with
/// [`Lane1`]). A trait rather than closures, so that everything inlines
/// into the `#[target_feature]` entry point.
#[inline(always)]
pub(crate) unsafe fn run<B: Backend, K: Chunk>(p: &XPlan, k: &mut K) {
    // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
    unsafe {
        let l = B::LANES;
        for (c, &b) in p.base.iter().enumerate() {
            let i0 = c * l;
            if b != u32::MAX {
                k.chunk::<B>(i0, b as usize, B::iload(p.kl.as_ptr().add(i0)));
            } else {
                slow(p, i0, i0 + l, k);
            }
        }
        slow(p, p.base.len() * l, p.n, k);
    }
}

/// Samples `a .. b` one by one through the one-lane kernel.
#[inline(never)]
unsafe fn slow<K: Chunk>(p: &XPlan, a: usize, b: usize, k: &mut K) {
    // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
    unsafe {
        for i in a..b {
            k.chunk::<Lane1>(i, p.kl[i] as usize, 0);
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` with a per-thread scratch buffer of at least `len` initialised
/// floats (contents unspecified). Re-entrant calls get a fresh buffer.
#[inline(always)]
pub(crate) fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f32]) -> R) -> R {
    let mut buf = SCRATCH
        .with(|s| s.try_borrow_mut().map(|mut b| std::mem::take(&mut *b)))
        .unwrap_or_default();
    if buf.len() < len {
        buf.resize(len, 0.0);
    }
    let r = f(&mut buf[..len]);
    SCRATCH.with(|s| {
        if let Ok(mut b) = s.try_borrow_mut() {
            if b.len() < buf.len() {
                *b = buf;
            }
        }
    });
    r
}
