//! Per-axis tap weights shared by the row plans and the row kernels: the
//! two-tap weight functions written once against [`Backend`] (the scalar
//! reference is their one-lane instance) and the fixed-axis quantities of
//! a row.

use super::backend::Backend;

/// The per-axis weight function of a gradient noise.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Weights {
    /// `w(t) = 2|t|^3 - 3t^2 + 1`, `w'(t) = 6t(|t| - 1)`, at `t = f`, `f - 1`.
    Lecture,
    /// Quintic fade `s = t^3 (t (6t - 15) + 10)`: weights `(1 - s, s)`,
    /// derivatives `(-ds, ds)` with `ds = 30 t^2 (t - 1)^2`.
    Quintic,
    /// `interp::linear`: `(1 - t, t)`, derivatives `(-1, 1)`.
    Linear,
    /// `interp::smoothstep`: `s = t^2 (3 - 2t)`, `ds = 6t(1 - t)`.
    Smoothstep,
}

/// Weights and derivative weights of nodes 0 and 1 on one axis, exactly as
/// the scalar code computes them.
#[inline(always)]
pub(crate) unsafe fn weights<B: Backend>(kind: Weights, f: B::F) -> ([B::F; 2], [B::F; 2]) {
    // SAFETY: the caller guarantees the CPU supports the backend's level.
    unsafe {
        let one = B::splat(1.0);
        match kind {
            Weights::Lecture => {
                let (w0, d0) = lecture::<B>(f);
                let (w1, d1) = lecture::<B>(B::sub(f, one));
                ([w0, w1], [d0, d1])
            }
            Weights::Quintic => {
                let t2 = B::mul(f, f);
                let inner = B::add(
                    B::mul(f, B::sub(B::mul(f, B::splat(6.0)), B::splat(15.0))),
                    B::splat(10.0),
                );
                let s = B::mul(B::mul(t2, f), inner);
                let u = B::sub(f, one);
                let ds = B::mul(B::mul(B::splat(30.0), t2), B::mul(u, u));
                // `-ds` is a sign flip (not `0 - ds`, which differs at 0).
                ([B::sub(one, s), s], [B::mul(ds, B::splat(-1.0)), ds])
            }
            Weights::Linear => ([B::sub(one, f), f], [B::splat(-1.0), one]),
            Weights::Smoothstep => {
                let s = B::mul(
                    B::mul(f, f),
                    B::sub(B::splat(3.0), B::mul(B::splat(2.0), f)),
                );
                let ds = B::mul(B::mul(B::splat(6.0), f), B::sub(one, f));
                ([B::sub(one, s), s], [B::mul(ds, B::splat(-1.0)), ds])
            }
        }
    }
}

/// The lecture weight `2|t|^3 - 3t^2 + 1` and its derivative `6t(|t| - 1)`.
#[inline(always)]
unsafe fn lecture<B: Backend>(t: B::F) -> (B::F, B::F) {
    // SAFETY: the caller guarantees the CPU supports the backend's level.
    unsafe {
        let one = B::splat(1.0);
        let a = B::abs(t);
        let w = B::add(
            B::mul(
                B::mul(a, a),
                B::sub(B::mul(B::splat(2.0), a), B::splat(3.0)),
            ),
            one,
        );
        let d = B::mul(B::mul(B::splat(6.0), t), B::sub(a, one));
        (w, d)
    }
}

/// The fixed-axis quantities of a row, per node offset `o` of each fixed
/// axis: weight, derivative weight, and `frac - o` (value noise: up to four
/// taps of weights; `t` unused).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fixed {
    pub w: [f32; 4],
    pub dw: [f32; 4],
    pub t: [f32; 2],
}
