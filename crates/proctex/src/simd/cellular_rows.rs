//! Cellular noise over lines: the row kernel behind `Cellular::sample_line`.
//!
//! A grid row has fixed `y` (and `z`), so the `3^(D-1)` rows of cells its
//! samples search are fixed too. Per row, every cell column the row
//! touches (plus one on each side) gets, for each of those cell rows, its
//! feature offset on x, the metric's `rest` term of the fixed axes (the
//! fold of `term(delta_1), term(delta_2)` the reference forms) and its
//! value, computed by the reference's own functions. The per-sample loop
//! then only splits x ([`Backend::split_row`]), fetches the 3 columns per
//! cell row with in-register permutes (valid while a chunk of `LANES`
//! samples spans fewer than `LANES - 2` cells), forms `combine(term(f_x -
//! (k + o)), rest)` and keeps the two smallest with the reference's
//! strict-less updates in the reference's visiting order. So a sample's
//! F1, F2 and value are the reference's bits; the finishing pass (`sqrt`,
//! the combinations) is the reference's own function.
//!
//! Samples whose `3^D` block may miss a nearer point (the shell bound
//! fails: rare, see `noise::cellular`), chunks spanning too many cells and the
//! row's tail are flagged and recomputed by the scalar reference. Lines
//! not along x, 4D, Minkowski, the edge distance, rows beyond `2^30`
//! cells, non-finite input and `Level::Scalar` take the reference for the
//! whole line; gradients always do (the default per-point entries).

use super::backend::{split_q, Backend, RowX};
use super::plan::with_scratch;
use super::{active, Level};
use crate::field::LineD;
use crate::noise::cellular::{
    cell_value, finish_value, offset, unit_fields, CellKernel, CellularReturn, Metric, MARGIN,
};

/// Values of `line` (`out[i] = k.sample64(line.point(i))`) at the active
/// level.
pub(crate) fn line<const D: usize>(k: &CellKernel<D>, line: &LineD<D>, out: &mut [f32]) {
    line_at(k, active(), line, out);
}

/// The largest |q| of the row kernel: cells stay far from the i32 wrap.
const ROW_LIMIT: f64 = (1u64 << 30) as f64;

/// The metric's per-axis term as the kernel computes it.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Term {
    /// `d * d` (Euclidean, Euclidean squared).
    Square,
    /// `|d|` (Manhattan).
    Abs,
    /// `|d|`, combined by max (Chebyshev).
    Max,
    /// `d * d + |d|` (hybrid).
    Hybrid,
}

/// [`line`] at `level`.
pub(crate) fn line_at<const D: usize>(
    k: &CellKernel<D>,
    level: Level,
    line: &LineD<D>,
    out: &mut [f32],
) {
    if !(level > Level::Scalar
        && (D == 2 || D == 3)
        && line.is_along_x()
        && rows(k, level, line, out))
    {
        for (i, v) in out.iter_mut().enumerate() {
            *v = k.sample64(line.point(i));
        }
    }
}

/// The row kernel's description of one row (see [`crow`]).
struct CRow {
    x: RowX,
    n: usize,
    /// `combos` groups of 3 tables (`o`, `rest`, `value`), `len` floats
    /// each, column `t` = cell `cmin - 1 + t`.
    tab: *const f32,
    len: usize,
    combos: usize,
    cmin: i32,
    /// Whether the value is tracked (the `value` output).
    value: bool,
    /// `(2 - 0.5) - 0.5 * jitter`, the shell-2 gap before `+ m`.
    gap_base: f32,
    /// `min(f, 1 - f)` over the fixed axes.
    m_fixed: f32,
    need2: bool,
    /// Outputs: raw F1 (into the caller's `out`), raw F2, value, flag
    /// (nonzero: recompute with the reference).
    d1: *mut f32,
    d2: *mut f32,
    v: *mut f32,
    flag: *mut f32,
}

/// The row kernel of `k` on a line along x; false (nothing written) when it
/// does not apply.
fn rows<const D: usize>(k: &CellKernel<D>, level: Level, line: &LineD<D>, out: &mut [f32]) -> bool {
    let n = out.len();
    let term = match k.metric {
        Metric::Euclidean | Metric::EuclideanSquared => Term::Square,
        Metric::Manhattan => Term::Abs,
        Metric::Chebyshev => Term::Max,
        Metric::Hybrid => Term::Hybrid,
        Metric::Minkowski(_) => return false,
    };
    if n == 0 || k.output == CellularReturn::Edge {
        return n == 0;
    }
    // The fixed axes, split as the reference splits them.
    let mut cell = [0i32; D];
    let mut frac = [0.0f32; D];
    for a in 1..D {
        let q = ((line.origin[a] * line.pre) * line.scale + line.offset[a]) * k.freq;
        let Some((c, f)) = split_q(q) else {
            return false;
        };
        if q.abs() >= ROW_LIMIT {
            return false;
        }
        (cell[a], frac[a]) = (c, f);
    }
    let x = RowX {
        x0: line.origin[0],
        dx: line.step[0],
        s: line.pre,
        a: line.scale,
        b: line.offset[0],
        c: k.freq,
    };
    let (q0, q1) = (x.q(0), x.q(n - 1));
    if !(q0.abs() < ROW_LIMIT && q1.abs() < ROW_LIMIT) {
        return false;
    }
    let (Some((c0, _)), Some((c1, _))) = (split_q(q0), split_q(q1)) else {
        return false;
    };
    let (cmin, cmax) = (c0.min(c1), c0.max(c1));
    let cols = (cmax - cmin) as usize + 3;
    if cols > n + 8 {
        // More than a cell per sample: tables would not pay.
        return false;
    }
    let len = cols + 16;
    let combos = 3usize.pow(D as u32 - 1);
    let mut m_fixed = f32::INFINITY;
    for &f in &frac[1..] {
        let e = if f <= 1.0 - f { f } else { 1.0 - f };
        if e < m_fixed {
            m_fixed = e;
        }
    }
    with_scratch(combos * 3 * len + 3 * n, |buf| {
        let (tab, outs) = buf.split_at_mut(combos * 3 * len);
        for combo in 0..combos {
            // Offsets of the fixed axes, axis 1 fastest (the reference order).
            let mut kk = [0i32; D];
            let mut rem = combo;
            for ka in kk[1..].iter_mut() {
                *ka = (rem % 3) as i32 - 1;
                rem /= 3;
            }
            let group = &mut tab[combo * 3 * len..(combo + 1) * 3 * len];
            let (to, rest) = group.split_at_mut(len);
            let (tr, tv) = rest.split_at_mut(len);
            for t in 0..cols {
                cell[0] = cmin.wrapping_sub(1).wrapping_add(t as i32);
                let h = k.hash(&cell, &kk);
                let delta = k.delta(&frac, &kk, h);
                let mut r = k.metric.term(delta[1]);
                for &d in &delta[2..] {
                    r = k.metric.combine(r, k.metric.term(d));
                }
                let u = unit_fields::<D>(h);
                to[t] = offset(u[0], k.jitter);
                tr[t] = r;
                tv[t] = cell_value(h);
            }
        }
        let (d2, rest) = outs.split_at_mut(n);
        let (v, flag) = rest.split_at_mut(n);
        let r = CRow {
            x,
            n,
            tab: tab.as_ptr(),
            len,
            combos,
            cmin,
            value: k.output == CellularReturn::Value,
            gap_base: (2.0f32 - 0.5) - 0.5 * k.jitter,
            m_fixed,
            need2: k.needs_f2(),
            d1: out.as_mut_ptr(),
            d2: d2.as_mut_ptr(),
            v: v.as_mut_ptr(),
            flag: flag.as_mut_ptr(),
        };
        // SAFETY: the pointers cover `n` values each; the tables cover
        // every window the kernel loads (see `crow`).
        unsafe {
            match term {
                Term::Square => crow_square(level, &r),
                Term::Abs => crow_abs(level, &r),
                Term::Max => crow_max(level, &r),
                Term::Hybrid => crow_hybrid(level, &r),
            }
        };
        finish_all(k.metric, k.output, out, d2, v);
        for (i, (o, &f)) in out.iter_mut().zip(&*flag).enumerate() {
            if f != 0.0 {
                *o = k.sample64(line.point(i));
            }
        }
    });
    true
}

/// `d1[i] = finish_value(metric, output, d1[i], d2[i], v[i])` for every
/// sample, with the common cases as plain loops the compiler vectorises
/// (`sqrtps` rounds as `sqrtss` does: the same bits).
fn finish_all(metric: Metric, output: CellularReturn, d1: &mut [f32], d2: &[f32], v: &[f32]) {
    match (metric, output) {
        (Metric::Euclidean, CellularReturn::F1) => {
            for x in d1.iter_mut() {
                *x = x.sqrt();
            }
        }
        (_, CellularReturn::Value) => d1.copy_from_slice(v),
        // The raw distance is the distance for the metrics without a root.
        (
            Metric::EuclideanSquared | Metric::Manhattan | Metric::Chebyshev | Metric::Hybrid,
            CellularReturn::F1,
        ) => {}
        _ => {
            for ((a, &b), &c) in d1.iter_mut().zip(d2).zip(v) {
                *a = finish_value(metric, output, *a, b, c);
            }
        }
    }
}

/// One entry per metric term, so that the term is a constant of the loop.
macro_rules! crow_entries {
    ($($entry:ident $imp:ident $t:literal),*) => {$(
        /// [`crow`] for one metric term, tracking the value or not.
        ///
        /// # Safety
        /// As [`crow`].
        unsafe fn $imp<B: Backend>(r: &CRow) {
            // SAFETY: forwarded.
            unsafe {
                if r.value {
                    crow::<B, $t, true>(r)
                } else {
                    crow::<B, $t, false>(r)
                }
            }
        }
        super::entry!(
            /// Dispatches the row loop of one metric term at `level`.
            ///
            /// # Safety
            /// As [`crow`].
            fn $entry = $imp(r: &CRow)
        );
    )*};
}
crow_entries!(crow_square crow_square_imp 0, crow_abs crow_abs_imp 1, crow_max crow_max_imp 2, crow_hybrid crow_hybrid_imp 3);

/// The per-row loop (see the module docs).
///
/// # Safety
/// `r`'s output pointers must be valid for `r.n` writes; its tables hold
/// `combos * 3` runs of `len >= (cmax - cmin + 3) + LANES` floats.
/// `T` is the metric term (0 `d * d`, 1 `|d|`, 2 `|d|` combined by max,
/// 3 `d * d + |d|`); `VALUE` tracks the nearest cell's value.
#[inline(always)]
unsafe fn crow<B: Backend, const T: u8, const VALUE: bool>(r: &CRow) {
    // SAFETY: the caller's contract; every window starts at a column
    // `lo - 1 >= cmin - 1` and reads `LANES` floats below `len`.
    unsafe {
        let lanes = B::LANES;
        let mut i = 0;
        let one = B::splat(1.0);
        let margin = B::splat(MARGIN);
        let gap_base = B::splat(r.gap_base);
        let m_fixed = B::splat(r.m_fixed);
        let ks = [B::splat(-1.0), B::splat(0.0), B::splat(1.0)];
        let term = |d: B::F| match T {
            0 => B::mul(d, d),
            1 | 2 => B::abs(d),
            _ => B::add(B::mul(d, d), B::abs(d)),
        };
        let combine = |a: B::F, b: B::F| {
            if T == 2 {
                B::select(B::ge(a, b), a, b)
            } else {
                B::add(a, b)
            }
        };
        while i + lanes <= r.n {
            let (c, fx) = B::split_row(&r.x, i);
            let (a, b) = B::first_last(c);
            let (lo, hi) = (a.min(b), a.max(b));
            if (hi - lo) as usize + 2 >= lanes {
                for l in 0..lanes {
                    *r.flag.add(i + l) = 1.0;
                }
                i += lanes;
                continue;
            }
            let base = (lo - r.cmin) as usize;
            let idx0 = B::isub(c, B::isplat(lo));
            let mut d1 = B::splat(f32::INFINITY);
            let mut d2 = d1;
            let mut val = B::splat(0.0);
            for combo in 0..r.combos {
                let g = r.tab.add(combo * 3 * r.len + base);
                let (to, tr, tv) = (g, g.add(r.len), g.add(2 * r.len));
                for (kk, kf) in ks.iter().enumerate() {
                    let idx = B::iadd(idx0, B::isplat(kk as i32));
                    let o = B::lookup(to, idx);
                    let rest = B::lookup(tr, idx);
                    let delta = B::sub(fx, B::add(*kf, o));
                    let d = combine(term(delta), rest);
                    let g1 = B::ge(d, d1);
                    let second = B::select(B::ge(d, d2), d2, d);
                    d2 = B::select(g1, second, d1);
                    if VALUE {
                        val = B::select(g1, val, B::lookup(tv, idx));
                    }
                    d1 = B::select(g1, d1, d);
                }
            }
            // The shell-2 bound, as `margin_to_faces` and `shell_gap` form it.
            let ex = B::sub(one, fx);
            let ex = B::select(B::ge(ex, fx), fx, ex);
            let m = B::select(B::ge(m_fixed, ex), ex, m_fixed);
            let gap = B::sub(B::add(gap_base, m), margin);
            let need = if r.need2 { d2 } else { d1 };
            let fine = B::ge(term(gap), need);
            B::store(r.d1.add(i), d1);
            B::store(r.d2.add(i), d2);
            B::store(r.v.add(i), val);
            B::store(r.flag.add(i), B::select(fine, B::splat(0.0), one));
            i += lanes;
        }
        while i < r.n {
            *r.flag.add(i) = 1.0;
            i += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Line;
    use crate::lattice::Period;
    use crate::noise::cellular::{Cellular, CellularParams};
    use crate::seed::Seed;
    use glam::{DVec2, DVec3};
    use proptest::prelude::*;

    fn kernel<const D: usize>(
        seed: u64,
        freq: f64,
        period: u32,
        jitter: f32,
        m: usize,
        out: usize,
    ) -> CellKernel<D> {
        let metric = [
            Metric::Euclidean,
            Metric::EuclideanSquared,
            Metric::Manhattan,
            Metric::Chebyshev,
            Metric::Hybrid,
            Metric::Minkowski(3.0),
        ][m];
        let mut output = CellularReturn::ALL[out];
        if output == CellularReturn::Edge && !metric.is_euclidean() {
            output = CellularReturn::F1;
        }
        *Cellular::<D>::new(CellularParams {
            seed: Seed(seed),
            frequency: freq,
            period: Period::splat(period),
            jitter,
            metric,
            output,
        })
        .unwrap()
        .kernel()
    }

    /// Every level's line equals the reference at each point, bit for bit;
    /// returns how many samples were compared.
    fn check<const D: usize>(k: &CellKernel<D>, line: &LineD<D>, n: usize) {
        let want: Vec<u32> = (0..n)
            .map(|i| k.sample64(line.point(i)).to_bits())
            .collect();
        for level in crate::simd::tested_levels() {
            let mut out = vec![f32::NAN; n];
            line_at(k, level, line, &mut out);
            let got: Vec<u32> = out.iter().map(|x| x.to_bits()).collect();
            assert_eq!(got, want, "{level:?}");
        }
    }

    fn strategy() -> impl Strategy<Value = (f64, f64, f64, usize)> {
        (
            prop_oneof![-50.0f64..50.0, -3e9f64..3e9, Just(0.0)],
            prop_oneof![
                -0.3f64..0.3,
                0.001f64..0.02,
                -2.0f64..2.0,
                Just(0.0),
                Just(0.125)
            ],
            prop_oneof![0.5f64..4.0, Just(1.0), 0.01f64..0.1],
            0usize..90,
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(160))]
        #[test]
        fn rows_are_bit_identical(
            seed in 0u64..1000, period in prop_oneof![Just(0u32), 1u32..9],
            jitter in prop_oneof![Just(0.0f32), Just(1.0f32), 0.0f32..1.0],
            m in 0usize..6, out in 0usize..9,
            (x0, dx, freq, n) in strategy(), y in -1e3f64..1e3, z in -1e3f64..1e3,
            pre in prop_oneof![Just(1.0f64), 0.01f64..40.0], ox in prop_oneof![Just(-0.0f64), -300.0f64..300.0],
        ) {
            let k2 = kernel::<2>(seed, freq, period, jitter, m, out);
            let l2 = LineD { origin: [x0, y], step: [dx, 0.0], pre, scale: 1.0, offset: [ox, -0.0] };
            check(&k2, &l2, n);
            let k3 = kernel::<3>(seed, freq, period, jitter, m, out);
            let l3 = LineD { origin: [x0, y, z], step: [dx, 0.0, 0.0], pre, scale: 1.0, offset: [ox, -0.0, 1.5] };
            check(&k3, &l3, n);
        }
    }

    #[test]
    fn dyadic_regular_grid_rows_with_ties_are_bit_identical() {
        // Jitter 0 on a dyadic grid: many samples are equidistant from two
        // or more centres, so the visiting order decides the value.
        for out in [0, 1, 2, 7] {
            let k = kernel::<2>(5, 1.0, 0, 0.0, 0, out);
            for j in 0..16 {
                let l = Line::along_x(DVec2::new(-4.0, j as f64 * 0.25), 0.25).to_d();
                check(&k, &l, 64);
            }
            let k = kernel::<3>(5, 1.0, 0, 0.0, 3, out);
            let l = Line::along_x(DVec3::new(-4.0, 0.5, 0.0), 0.125).to_d();
            check(&k, &l, 128);
        }
    }

    #[test]
    fn non_finite_and_huge_rows_fall_back() {
        let k = kernel::<2>(1, 1.0, 0, 1.0, 0, 0);
        for l in [
            Line::along_x(DVec2::new(f64::NAN, 0.5), 0.1),
            Line::along_x(DVec2::new(0.5, f64::INFINITY), 0.1),
            Line::along_x(DVec2::new(1e300, 0.5), 1e300),
            Line::along_x(DVec2::new(-2f64.powi(31), 0.5), 0.37),
            Line::new(DVec2::new(0.5, 0.5), DVec2::new(0.1, 0.2)),
        ] {
            check(&k, &l.to_d(), 40);
        }
    }
}
