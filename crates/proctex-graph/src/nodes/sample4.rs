//! Sampling a 4D library field at `(x, y, z, w)`: the domain point plus a
//! fourth coordinate from a constant, a scalar node, or the bake's time
//! ([`crate::time`]). Every noise node with `dims = 4` compiles to this.

use crate::compile::{Op, Rows};
use glam::{DVec3, DVec4, Vec2};
use proctex::field::Line;
use proctex::{Field, ValueGrad, ValueGrad4};

/// Where a 4D node's `w` comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WSource {
    /// A constant (kept in f64: `w = 0.3` samples `0.3`, not its f32).
    Const(f64),
    /// A scalar slot (a node), varying per sample.
    Slot(usize),
    /// The bake's time: `w = t`, or under a loop the circle through
    /// `(z, w)` ([`crate::time::Time::zw`]).
    Time,
}

/// Samples a 4D field at the domain points extended by `w`, times the
/// frequency slot if any: `(x, y, z, w) * f`.
///
/// A row whose 4D points are exactly a [`Line`] bit for bit (a grid row at
/// a constant or time `w`) goes to the field's line entry, any other row to
/// its point entry; both give the per-point values bit for bit.
pub struct Sample4 {
    /// The field.
    pub field: Box<dyn Field<DVec4>>,
    /// Domain points.
    pub pts: usize,
    /// The fourth coordinate.
    pub w: WSource,
    /// Frequency slot (None: the field applies its own frequency).
    pub freq: Option<usize>,
    /// Output slot.
    pub out: usize,
}

impl Sample4 {
    /// The row's 4D points before a frequency slot scales them.
    fn points(&self, r: &Rows) -> Vec<DVec4> {
        let p = &r.p[self.pts];
        match self.w {
            WSource::Const(w) => p.iter().map(|q| q.extend(w)).collect(),
            WSource::Slot(s) => p
                .iter()
                .zip(&r.s[s])
                .map(|(q, &w)| q.extend(f64::from(w)))
                .collect(),
            WSource::Time => p
                .iter()
                .map(|q| {
                    let (z, w) = r.time.zw(q.z);
                    DVec4::new(q.x, q.y, z, w)
                })
                .collect(),
        }
    }

    /// The points the field sees (scaled by the frequency slot) and the
    /// base step to try as a line (0: only an exact difference step).
    fn field_points(&self, r: &Rows, q: &[DVec4]) -> (Vec<DVec4>, f64) {
        match self.freq {
            None => (q.to_vec(), r.dx),
            Some(f) => (
                q.iter()
                    .zip(&r.s[f])
                    .map(|(p, &f)| *p * f64::from(f))
                    .collect(),
                0.0,
            ),
        }
    }
}

/// The [`Line`] whose points are `p` bit for bit, trying the base step
/// `(dx, 0, 0, 0)` and the difference of the first two points; `None` for
/// any other row (warped, varying `w`, non-finite).
fn exact_line(p: &[DVec4], dx: f64) -> Option<Line<DVec4>> {
    let o = *p.first()?;
    let diff = if p.len() > 1 { p[1] - o } else { DVec4::ZERO };
    let same =
        |a: DVec4, b: DVec4| (0..4).all(|k| a[k].is_finite() && a[k].to_bits() == b[k].to_bits());
    [DVec4::new(dx, 0.0, 0.0, 0.0), diff]
        .into_iter()
        .map(|d| Line::new(o, d))
        .find(|l| p.iter().enumerate().all(|(i, q)| same(*q, l.point(i))))
}

impl Op for Sample4 {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let q = self.points(r);
        let (pts, dx) = self.field_points(r, &q);
        match exact_line(&pts, dx) {
            Some(line) => self.field.sample_line(&line, &mut o),
            None => self.field.sample_points(&pts, &mut o),
        }
        r.s[self.out] = o;
    }

    fn run_grad(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let mut go = r.take_sg(self.out);
        let q = self.points(r);
        let (pts, dx) = self.field_points(r, &q);
        let mut g = vec![ValueGrad4::default(); o.len()];
        match exact_line(&pts, dx) {
            Some(line) => self.field.sample_line_grad(&line, &mut g),
            None => self.field.sample_points_grad(&pts, &mut g),
        }
        let j = &r.pj[self.pts];
        for i in 0..o.len() {
            let (s, ds) = match self.freq {
                None => (1.0, Vec2::ZERO),
                Some(f) => (f64::from(r.s[f][i]), r.sg[f][i]),
            };
            // d(w)/d(x, y): a node's gradient; constants and the time are
            // constant over the image (a loop's z shift too).
            let dw = match self.w {
                WSource::Slot(w) => r.sg[w][i],
                _ => Vec2::ZERO,
            };
            o[i] = g[i].value;
            go[i] = chain4(g[i], s, q[i], &j[i], ds, dw);
        }
        r.s[self.out] = o;
        r.sg[self.out] = go;
    }

    fn analytic(&self) -> bool {
        self.field.has_analytic_gradient()
    }
}

/// Chain rule for `v = f(q * s)`, `q = (p, w)`: `dv/dx = s (g_xyz . J_x +
/// g_w dw/dx) + (g . q) ds/dx`, with `g` the field gradient at `q * s`.
#[inline]
fn chain4(g: ValueGrad<glam::Vec4>, s: f64, q: DVec4, j: &[DVec3; 2], ds: Vec2, dw: Vec2) -> Vec2 {
    let g = g.grad.as_dvec4();
    let (g3, gw) = (g.truncate(), g.w);
    let gq = g.dot(q);
    let d = |k: usize| {
        let (dsk, dwk) = (f64::from(ds[k]), f64::from(dw[k]));
        (s * (g3.dot(j[k]) + gw * dwk) + gq * dsk) as f32
    };
    Vec2::new(d(0), d(1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::{Frames, Time};
    use proctex::noise::{ImprovedParams, ImprovedPerlin4};

    fn rows(p: Vec<DVec3>, dx: f64, w: Vec<f32>, time: Time) -> Rows {
        let n = p.len();
        Rows {
            s: vec![vec![0.0; n], w],
            sg: vec![vec![Vec2::ZERO; n], vec![Vec2::new(0.5, -2.0); n]],
            pj: vec![vec![[DVec3::X, DVec3::Y]; n]],
            time,
            ..Rows::at_points(p, dx)
        }
    }

    fn noise() -> ImprovedPerlin4 {
        ImprovedPerlin4::new(ImprovedParams {
            frequency: 3.0,
            ..Default::default()
        })
        .unwrap()
    }

    /// Rows at a constant, a per-sample and a time `w` (linear and looping)
    /// give the field's per-point values bit for bit, on the line path
    /// (grid rows) and the point path (rows with a varying `w`).
    #[test]
    fn sample4_equals_per_point_sampling() {
        let f = noise();
        let frames = Frames {
            t0: 0.5,
            t1: 2.5,
            count: 5,
            looped: true,
        };
        for (x0, dx, n) in [(0.1, 0.013, 70usize), (-1e6, 1.0 / 3.0, 33), (0.5, 0.0, 1)] {
            let p: Vec<DVec3> = (0..n)
                .map(|i| DVec3::new(x0 + i as f64 * dx, 0.7, -0.25))
                .collect();
            let w: Vec<f32> = (0..n).map(|i| (i as f32 * 0.37).sin()).collect();
            let cases = [
                (WSource::Const(0.3), Time::ZERO),
                (WSource::Slot(1), Time::ZERO),
                (WSource::Time, Time::at(1.75)),
                (WSource::Time, frames.time(3)),
            ];
            for (ws, time) in cases {
                let mut r = rows(p.clone(), dx, w.clone(), time);
                let op = Sample4 {
                    field: Box::new(f.clone()),
                    pts: 0,
                    w: ws,
                    freq: None,
                    out: 0,
                };
                assert!(op.analytic());
                // The 4D point sample i is taken at.
                let point = |i: usize, q: &DVec3| match ws {
                    WSource::Const(c) => q.extend(c),
                    WSource::Slot(_) => q.extend(f64::from(w[i])),
                    WSource::Time => {
                        let (z, w) = time.zw(q.z);
                        DVec4::new(q.x, q.y, z, w)
                    }
                };
                op.run(&mut r);
                let want: Vec<u32> = p
                    .iter()
                    .enumerate()
                    .map(|(i, q)| f.sample64(point(i, q)).to_bits())
                    .collect();
                let got: Vec<u32> = r.s[0].iter().map(|v| v.to_bits()).collect();
                assert_eq!(got, want, "{ws:?} {time:?}");
                // The gradient path gives the same values, and its x/y
                // derivatives are the field's plus dw/dx through g_w.
                op.run_grad(&mut r);
                let got: Vec<u32> = r.s[0].iter().map(|v| v.to_bits()).collect();
                assert_eq!(got, want, "grad values {ws:?}");
                for (i, q) in p.iter().enumerate() {
                    let g = f.sample_grad64(point(i, q)).grad;
                    let dw = if ws == WSource::Slot(1) {
                        Vec2::new(0.5, -2.0)
                    } else {
                        Vec2::ZERO
                    };
                    let want = Vec2::new(g.x + g.w * dw.x, g.y + g.w * dw.y);
                    assert!(
                        (r.sg[0][i] - want).length() <= 1e-5 * (1.0 + want.length()),
                        "{ws:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn rows_with_a_constant_w_are_lines() {
        let p: Vec<DVec4> = (0..9)
            .map(|i| DVec4::new(0.1 + i as f64 * 0.3, 0.5, 0.25, 7.0))
            .collect();
        let l = exact_line(&p, 0.3).unwrap();
        assert_eq!(l.step, DVec4::new(0.3, 0.0, 0.0, 0.0));
        let mut q = p.clone();
        q[4].w += 1e-9;
        assert!(exact_line(&q, 0.3).is_none());
        assert!(exact_line(&[], 0.3).is_none());
    }
}
