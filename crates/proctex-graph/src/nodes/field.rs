//! Adapters that sample library fields ([`Field2`], [`Field3`],
//! [`ColorField3`]) at a node's domain points times its frequency. Every
//! library texture node compiles to one of these.

use crate::compile::{Args, Builder, Op, Rows};
use glam::{DVec3, Vec2};
use proctex::{ColorField2, ColorField3, Field2, Field3};

/// Samples a 2D field at `(p.x, p.y) * frequency`.
pub struct Sample2 {
    /// The field.
    pub field: Box<dyn Field2>,
    /// Domain points.
    pub pts: usize,
    /// Frequency slot (None: the field applies its own frequency).
    pub freq: Option<usize>,
    /// Output scalar.
    pub out: usize,
}

/// Samples a 3D field at `p * frequency`.
pub struct Sample3 {
    /// The field.
    pub field: Box<dyn Field3>,
    /// Domain points.
    pub pts: usize,
    /// Frequency slot (None: the field applies its own frequency).
    pub freq: Option<usize>,
    /// Output scalar.
    pub out: usize,
}

/// Samples a solid colour field at `p * frequency`.
pub struct SampleColor3 {
    /// The field.
    pub field: Box<dyn ColorField3>,
    /// Domain points.
    pub pts: usize,
    /// Frequency slot (None: no scaling).
    pub freq: Option<usize>,
    /// Output colour.
    pub out: usize,
}

/// Samples a planar colour field at `(p.x, p.y) * frequency`.
pub struct SampleColor2 {
    /// The field.
    pub field: Box<dyn ColorField2>,
    /// Domain points.
    pub pts: usize,
    /// Frequency slot (None: no scaling).
    pub freq: Option<usize>,
    /// Output colour.
    pub out: usize,
}

/// Chain rule for `v = f(p * s)` where `s` is a scalar slot: `dv/dx =
/// g . (s J_x + p ds/dx)` with `g` the field gradient at `p * s`.
#[inline]
fn chain(g: DVec3, s: f64, p: DVec3, j: &[DVec3; 2], ds: Vec2) -> Vec2 {
    let gp = g.dot(p);
    Vec2::new(
        (s * g.dot(j[0]) + gp * f64::from(ds.x)) as f32,
        (s * g.dot(j[1]) + gp * f64::from(ds.y)) as f32,
    )
}

impl Op for Sample2 {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let p = &r.p[self.pts];
        match self.freq {
            None => {
                for (v, q) in o.iter_mut().zip(p) {
                    *v = self.field.sample64(q.truncate());
                }
            }
            Some(f) => {
                let f = &r.s[f];
                for (i, v) in o.iter_mut().enumerate() {
                    *v = self.field.sample64(p[i].truncate() * f64::from(f[i]));
                }
            }
        }
        r.s[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let mut go = r.take_sg(self.out);
        let (p, j) = (&r.p[self.pts], &r.pj[self.pts]);
        for i in 0..o.len() {
            let (s, ds) = match self.freq {
                None => (1.0, Vec2::ZERO),
                Some(f) => (f64::from(r.s[f][i]), r.sg[f][i]),
            };
            let g = self.field.sample_grad64(p[i].truncate() * s);
            o[i] = g.value;
            go[i] = chain(g.grad.as_dvec2().extend(0.0), s, p[i], &j[i], ds);
        }
        r.s[self.out] = o;
        r.sg[self.out] = go;
    }
    fn analytic(&self) -> bool {
        self.field.has_analytic_gradient()
    }
}

impl Op for Sample3 {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let p = &r.p[self.pts];
        match self.freq {
            None => {
                for (v, q) in o.iter_mut().zip(p) {
                    *v = self.field.sample64(*q);
                }
            }
            Some(f) => {
                let f = &r.s[f];
                for (i, v) in o.iter_mut().enumerate() {
                    *v = self.field.sample64(p[i] * f64::from(f[i]));
                }
            }
        }
        r.s[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let mut go = r.take_sg(self.out);
        let (p, j) = (&r.p[self.pts], &r.pj[self.pts]);
        for i in 0..o.len() {
            let (s, ds) = match self.freq {
                None => (1.0, Vec2::ZERO),
                Some(f) => (f64::from(r.s[f][i]), r.sg[f][i]),
            };
            let g = self.field.sample_grad64(p[i] * s);
            o[i] = g.value;
            go[i] = chain(g.grad.as_dvec3(), s, p[i], &j[i], ds);
        }
        r.s[self.out] = o;
        r.sg[self.out] = go;
    }
    fn analytic(&self) -> bool {
        self.field.has_analytic_gradient()
    }
}

impl Op for SampleColor3 {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        let p = &r.p[self.pts];
        match self.freq {
            None => {
                for (v, q) in o.iter_mut().zip(p) {
                    *v = self.field.color(*q);
                }
            }
            Some(f) => {
                let f = &r.s[f];
                for (i, v) in o.iter_mut().enumerate() {
                    *v = self.field.color(p[i] * f64::from(f[i]));
                }
            }
        }
        r.c[self.out] = o;
    }
}

impl Op for SampleColor2 {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        let p = &r.p[self.pts];
        match self.freq {
            None => {
                for (v, q) in o.iter_mut().zip(p) {
                    *v = self.field.color(q.truncate());
                }
            }
            Some(f) => {
                let f = &r.s[f];
                for (i, v) in o.iter_mut().enumerate() {
                    *v = self.field.color(p[i].truncate() * f64::from(f[i]));
                }
            }
        }
        r.c[self.out] = o;
    }
}

/// Pushes a [`Sample2`] of `field` at the node's `domain` (no frequency).
///
/// # Errors
/// When the node has no `domain`.
pub fn sample2(b: &mut Builder, a: &Args, field: Box<dyn Field2>) -> Result<usize, String> {
    let pts = a.slot("domain")?;
    let out = b.scalar();
    b.push(Sample2 {
        field,
        pts,
        freq: None,
        out,
    });
    Ok(out)
}

/// Pushes a [`Sample3`] at the node's `domain`.
///
/// # Errors
/// When the node has no `domain`.
pub fn sample3(b: &mut Builder, a: &Args, field: Box<dyn Field3>) -> Result<usize, String> {
    let pts = a.slot("domain")?;
    let out = b.scalar();
    b.push(Sample3 {
        field,
        pts,
        freq: None,
        out,
    });
    Ok(out)
}

/// Pushes a [`SampleColor3`] at the node's `domain`.
///
/// # Errors
/// When the node has no `domain`.
pub fn sample_color3(
    b: &mut Builder,
    a: &Args,
    field: Box<dyn ColorField3>,
) -> Result<usize, String> {
    let pts = a.slot("domain")?;
    let out = b.color();
    b.push(SampleColor3 {
        field,
        pts,
        freq: None,
        out,
    });
    Ok(out)
}

/// Pushes a [`SampleColor2`] at the node's `domain`.
///
/// # Errors
/// When the node has no `domain`.
pub fn sample_color2(
    b: &mut Builder,
    a: &Args,
    field: Box<dyn ColorField2>,
) -> Result<usize, String> {
    let pts = a.slot("domain")?;
    let out = b.color();
    b.push(SampleColor2 {
        field,
        pts,
        freq: None,
        out,
    });
    Ok(out)
}
