//! Ops the compiler inserts itself: the base coordinates, a central
//! difference of four shifted variants, a gradient read as a colour.

use super::{Op, Rows};
use glam::{DVec2, DVec3, Vec2, Vec3};

pub(super) struct BaseOp {
    pub(super) out: usize,
    pub(super) off: DVec2,
    pub(super) z: f64,
}

impl Op for BaseOp {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_p(self.out);
        if r.base.is_empty() {
            // With `shift` zero these are `(x0 + i dx) + off.x` and `y +
            // off.y` bit for bit (adding 0.0 only turns -0.0 into 0.0).
            let y = (r.y + r.shift.y) + self.off.y;
            let z = r.z.unwrap_or(self.z);
            for (i, p) in o.iter_mut().enumerate() {
                let x = (r.x0 + i as f64 * r.dx) + r.shift.x;
                *p = DVec3::new(x + self.off.x, y, z);
            }
        } else {
            // The one-sample row at `q` (`x0 = q.x`, `dx = 0`), point by
            // point: `(q.x + 0 * 0) + off.x`, bit for bit.
            let solid = r.z.is_some();
            for (p, q) in o.iter_mut().zip(&r.base) {
                let z = if solid { q.z } else { self.z };
                *p = DVec3::new((q.x + 0.0) + self.off.x, q.y + self.off.y, z);
            }
        }
        r.p[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
        for j in &mut r.pj[self.out] {
            *j = [DVec3::X, DVec3::Y];
        }
    }
    fn analytic(&self) -> bool {
        true
    }
}

pub(super) struct FdOp {
    pub(super) v: usize,
    pub(super) sh: [usize; 4],
    pub(super) out: usize,
    pub(super) h: f64,
}

impl Op for FdOp {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        o.copy_from_slice(&r.s[self.v]);
        r.s[self.out] = o;
        let mut g = r.take_sg(self.out);
        let inv = (0.5 / self.h) as f32;
        let [xp, xm, yp, ym] = self.sh.map(|k| &r.s[k]);
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = Vec2::new((xp[i] - xm[i]) * inv, (yp[i] - ym[i]) * inv);
        }
        r.sg[self.out] = g;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
    }
    fn analytic(&self) -> bool {
        true
    }
}

/// `(dh/dx, dh/dy, 0)` of a scalar slot with gradients, as a colour (the
/// output of a gradient [`Builder::input_field`]).
pub(super) struct GradientRgb {
    pub(super) h: usize,
    pub(super) out: usize,
}

impl Op for GradientRgb {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        for (v, g) in o.iter_mut().zip(&r.sg[self.h]) {
            *v = Vec3::new(g.x, g.y, 0.0);
        }
        r.c[self.out] = o;
    }
}
