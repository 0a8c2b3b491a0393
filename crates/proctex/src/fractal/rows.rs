//! The batch paths of a fractal sum: whole octave rows from the base
//! noise's batch entries (its SIMD kernels), summed sample by sample with
//! the per-point path's operations in its order, so every batch result
//! equals `sample64` / `sample_grad64` at each point bit for bit.

use super::params::FractalKind;
use super::sum::{ping_pong, Acc, Fractal, Octave};
use crate::field::{GradVec, Line, Point, ValueGrad};

impl<N> Fractal<N> {
    /// The octave lines of `line` (`point(i) * f_i + offset_i`), when every
    /// one composes exactly ([`Line::then_affine`]).
    fn octave_lines<P: Point>(&self, line: &Line<P>) -> Option<Vec<Line<P>>> {
        self.octaves
            .iter()
            .map(|o| line.then_affine(o.freq, P::from_dvec4(o.offset)))
            .collect()
    }

    /// Values of `line`: octave rows from `by_line` (the base noise's
    /// `sample_line`) on the octave lines, or from `by_points` on the line's
    /// points when they do not compose.
    pub(super) fn sum_line<P: Point>(
        &self,
        line: &Line<P>,
        out: &mut [f32],
        by_line: impl Fn(&N, &Line<P>, &mut [f32]),
        by_points: impl Fn(&N, &[P], &mut [f32]),
    ) {
        let Some(lines) = self.octave_lines(line) else {
            let points: Vec<P> = (0..out.len()).map(|i| line.point(i)).collect();
            return self.sum_points(&points, out, by_points);
        };
        let mut k = 0;
        self.sum_rows(out, |o, row| {
            by_line(&o.noise, &lines[k], row);
            k += 1;
        });
        zero_non_finite(out.len(), |i| line.point(i), |i| out[i] = 0.0);
    }

    /// Values at `points`: octave rows from `by_points` (the base noise's
    /// `sample_points`) at `p * f_i + offset_i`.
    pub(super) fn sum_points<P: Point>(
        &self,
        points: &[P],
        out: &mut [f32],
        by_points: impl Fn(&N, &[P], &mut [f32]),
    ) {
        let n = out.len().min(points.len());
        let out = &mut out[..n];
        let mut q = Vec::with_capacity(n);
        self.sum_rows(out, |o, row| {
            q.clear();
            q.extend(points[..n].iter().map(|&p| Self::octave_point(o, p)));
            by_points(&o.noise, &q, row);
        });
        for (v, p) in out.iter_mut().zip(points) {
            if !p.is_finite() {
                *v = 0.0;
            }
        }
    }

    /// Values and gradients of `line`, as [`Fractal::sum_line`].
    pub(super) fn sum_line_grad<P: Point>(
        &self,
        line: &Line<P>,
        out: &mut [ValueGrad<P::G>],
        by_line: impl Fn(&N, &Line<P>, &mut [ValueGrad<P::G>]),
        by_points: impl Fn(&N, &[P], &mut [ValueGrad<P::G>]),
    ) {
        let Some(lines) = self.octave_lines(line) else {
            let points: Vec<P> = (0..out.len()).map(|i| line.point(i)).collect();
            return self.sum_points_grad(&points, out, by_points);
        };
        let mut k = 0;
        self.sum_grad_rows(
            out,
            |o, row| {
                by_line(&o.noise, &lines[k], row);
                k += 1;
            },
            |i| line.point(i).is_finite(),
        );
    }

    /// Values and gradients at `points`, as [`Fractal::sum_points`].
    pub(super) fn sum_points_grad<P: Point>(
        &self,
        points: &[P],
        out: &mut [ValueGrad<P::G>],
        by_points: impl Fn(&N, &[P], &mut [ValueGrad<P::G>]),
    ) {
        let n = out.len().min(points.len());
        let mut q = Vec::with_capacity(n);
        self.sum_grad_rows(
            &mut out[..n],
            |o, row| {
                q.clear();
                q.extend(points[..n].iter().map(|&p| Self::octave_point(o, p)));
                by_points(&o.noise, &q, row);
            },
            |i| points[i].is_finite(),
        );
        // (Points are not monotone: zero the non-finite ones explicitly.)
        for (o, p) in out.iter_mut().zip(points) {
            if !p.is_finite() {
                *o = ValueGrad::default();
            }
        }
    }

    /// The batch path: sums whole octave rows (each from the base noise's line or
    /// point batch, i.e. its SIMD kernel) in the order and with the
    /// operations of [`Fractal::combine`] with every octave kept, so the
    /// result equals the per-sample path bit for bit. Ridged carries each
    /// sample's previous signal in a second row. The per-sample loops are
    /// plain arithmetic and selects, which the compiler vectorises.
    fn sum_rows(&self, out: &mut [f32], mut octave_row: impl FnMut(&Octave<N>, &mut [f32])) {
        let o = self.params.ridge_offset;
        let g = self.params.ridge_weight;
        // `combine` with every octave kept: weight 1, mean term 0 (unused).
        let (w_real, mean_term) = (1.0f32, 0.0f32);
        let ridged = self.params.kind == FractalKind::Ridged;
        let n_out = out.len();
        let mut bufs = ROW_BUFS
            .with(|b| b.try_borrow_mut().map(|mut b| std::mem::take(&mut *b)))
            .unwrap_or_default();
        bufs.resize(if ridged { 2 * n_out } else { n_out }, 0.0);
        let (row, prev) = bufs.split_at_mut(n_out);
        if self.octaves.is_empty() {
            out.fill(0.0);
        }
        for (i, oct) in self.octaves.iter().enumerate() {
            octave_row(oct, row);
            if i == 0 {
                // The sum starts at 0, as in `combine`.
                out.fill(0.0);
            }
            match self.params.kind {
                FractalKind::Fbm => {
                    let a = oct.amp * w_real;
                    for (s, &n) in out.iter_mut().zip(&*row) {
                        *s += a * n;
                    }
                }
                FractalKind::Turbulence => {
                    for (s, &n) in out.iter_mut().zip(&*row) {
                        let t = w_real * n.abs() + (1.0 - w_real) * mean_term;
                        *s += oct.amp * t;
                    }
                }
                FractalKind::Ridged => {
                    for ((s, &n), ps) in out.iter_mut().zip(&*row).zip(prev.iter_mut()) {
                        let r = (o - n.abs()).max(0.0);
                        let term = w_real * r * r + (1.0 - w_real) * mean_term;
                        // `combine`'s clamp exactly (`clamp` keeps `-0.0`).
                        #[allow(clippy::manual_clamp)]
                        let w = if i == 0 {
                            1.0
                        } else {
                            let x = g * *ps;
                            if x <= 0.0 {
                                0.0
                            } else if x >= 1.0 {
                                1.0
                            } else {
                                x
                            }
                        };
                        let sig = w * term;
                        *s += oct.amp * sig;
                        *ps = sig;
                    }
                }
                FractalKind::PingPong => {
                    let st = self.params.ping_pong_strength;
                    for (s, &n) in out.iter_mut().zip(&*row) {
                        let (t, _) = ping_pong((n + 1.0) * st);
                        let term = w_real * ((t - 0.5) * 2.0) + (1.0 - w_real) * mean_term;
                        *s += oct.amp * term;
                    }
                }
            }
        }
        for s in out.iter_mut() {
            *s *= self.norm;
        }
        ROW_BUFS.with(|b| {
            if let Ok(mut b) = b.try_borrow_mut() {
                *b = bufs;
            }
        });
    }

    /// The batch gradient path: each octave's row of values and gradients
    /// from `octave_row` (the base noise's line or point batch, i.e. its SIMD
    /// kernel, at the octave points `p * f_i + offset_i`), folded
    /// sample by sample through [`Fractal::add_octave`] with every octave
    /// kept, as [`Fractal::combine`] does per point; so the result equals
    /// `sample_grad64` bit for bit. Samples where `finite(i)` is false (a
    /// non-finite row point) are 0 with a zero gradient, as per point.
    fn sum_grad_rows<G: GradVec>(
        &self,
        out: &mut [ValueGrad<G>],
        mut octave_row: impl FnMut(&Octave<N>, &mut [ValueGrad<G>]),
        finite: impl Fn(usize) -> bool,
    ) {
        // `out` holds each octave's row; the states start at 0 (`combine`)
        // and take octave 0 as they are built (no separate zeroing pass).
        let mut acc: Vec<Acc<G>> = Vec::with_capacity(out.len());
        for (i, oct) in self.octaves.iter().enumerate() {
            octave_row(oct, out);
            // `combine` with every octave kept: weight 1, mean term 0.
            let f = oct.freq as f32;
            let add = |a: &mut Acc<G>, r: &ValueGrad<G>| {
                let (n, dn) = (r.value, r.grad);
                self.add_octave(i, oct, 1.0, 0.0, n, dn * f, a);
            };
            if i == 0 {
                acc.extend(out.iter().map(|r| {
                    let mut a = Acc::default();
                    add(&mut a, r);
                    a
                }));
            } else {
                for (a, r) in acc.iter_mut().zip(&*out) {
                    add(a, r);
                }
            }
        }
        acc.resize(out.len(), Acc::default());
        // Lines are monotone per axis: finite ends mean every point is
        // finite, and the per-sample check is skipped.
        let n = out.len();
        let check = n > 0 && !(finite(0) && finite(n - 1));
        for (k, (o, a)) in out.iter_mut().zip(&acc).enumerate() {
            *o = if !check || finite(k) {
                ValueGrad::new(a.sum * self.norm, a.grad * self.norm)
            } else {
                ValueGrad::default()
            };
        }
    }
}

/// Calls `zero(i)` for every `i < n` whose `point(i)` is not finite. Each
/// axis of a line is monotone in `i`, so finite ends mean every point is
/// finite and only then is the check skipped.
fn zero_non_finite<P: Point>(n: usize, point: impl Fn(usize) -> P, mut zero: impl FnMut(usize)) {
    if n == 0 || (point(0).is_finite() && point(n - 1).is_finite()) {
        return;
    }
    for i in 0..n {
        if !point(i).is_finite() {
            zero(i);
        }
    }
}

thread_local! {
    /// Octave-row buffers of [`Fractal::sum_rows`], reused across rows.
    static ROW_BUFS: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) };
}
