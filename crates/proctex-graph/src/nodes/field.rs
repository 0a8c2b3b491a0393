//! Adapters that sample library fields ([`Field2`], [`Field3`],
//! [`ColorField3`]) at a node's domain points times its frequency. Every
//! library texture node compiles to one of these.

use crate::compile::{Args, Builder, Op, Rows};
use glam::{DVec2, DVec3, Vec2};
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

/// Bitwise equality of two f64 that are also finite (so `-0.0 != 0.0` and
/// NaN never matches: such rows take the per-point path).
#[inline]
fn same(a: f64, b: f64) -> bool {
    a.is_finite() && a.to_bits() == b.to_bits()
}

/// Candidate steps of a row of points: the base row's step `(dx, 0, 0)` and
/// the difference of the first two points.
fn steps(p: &[DVec3], dx: f64) -> [DVec3; 2] {
    let d = if p.len() > 1 {
        p[1] - p[0]
    } else {
        DVec3::ZERO
    };
    [DVec3::new(dx, 0.0, 0.0), d]
}

/// `Some((origin, step))` when `p[i] == origin + step * i` holds **bit for
/// bit** for every `i` (the formula of [`Field3::fill_row`]), so the batch
/// path (SIMD row kernels) gives exactly the per-point results; `None` after
/// warps or non-dyadic transforms, which then sample point by point.
pub(crate) fn affine3(p: &[DVec3], dx: f64) -> Option<(DVec3, DVec3)> {
    let o = *p.first()?;
    steps(p, dx).into_iter().find_map(|d| {
        p.iter()
            .enumerate()
            .all(|(i, q)| {
                let e = o + d * i as f64;
                same(q.x, e.x) && same(q.y, e.y) && same(q.z, e.z)
            })
            .then_some((o, d))
    })
}

/// 2D form of [`affine3`]: the step must be along x (the formula of
/// [`Field2::fill_row`]: `(origin.x + i * dx, origin.y)`).
pub(crate) fn affine2(p: &[DVec3], dx: f64) -> Option<(DVec2, f64)> {
    let o = *p.first()?;
    steps(p, dx).into_iter().find_map(|d| {
        (d.y == 0.0
            && p.iter()
                .enumerate()
                .all(|(i, q)| same(q.x, o.x + i as f64 * d.x) && same(q.y, o.y)))
        .then_some((o.truncate(), d.x))
    })
}

impl Op for Sample2 {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let p = &r.p[self.pts];
        match self.freq {
            None => {
                if let Some((origin, dx)) = affine2(p, r.dx) {
                    self.field.fill_row(origin, dx, &mut o);
                } else {
                    for (v, q) in o.iter_mut().zip(p) {
                        *v = self.field.sample64(q.truncate());
                    }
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
                if let Some((origin, step)) = affine3(p, r.dx) {
                    self.field.fill_row(origin, step, &mut o);
                } else {
                    for (v, q) in o.iter_mut().zip(p) {
                        *v = self.field.sample64(*q);
                    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use proctex::noise::perlin::{Perlin2, Perlin3, PerlinParams};

    fn row(x0: f64, dx: f64, y: f64, n: usize) -> Vec<DVec3> {
        (0..n)
            .map(|i| DVec3::new(x0 + i as f64 * dx, y, 0.25))
            .collect()
    }

    #[test]
    fn affine_rows_are_recognised_exactly() {
        // Base rows (any dx, dyadic or not) match with the base step.
        for (x0, dx) in [
            (0.5 / 4096.0, 1.0 / 4096.0),
            (0.1, 1.0 / 3.0),
            (-7.3, 0.013),
        ] {
            let p = row(x0, dx, 0.7, 37);
            assert_eq!(affine2(&p, dx), Some((DVec2::new(x0, 0.7), dx)));
            let (o, d) = affine3(&p, dx).unwrap();
            assert_eq!((o, d), (p[0], DVec3::new(dx, 0.0, 0.0)));
        }
        // A rotated row: y varies, so 2D has no batch form; 3D finds the
        // difference step only if it reproduces every point bit for bit.
        let rot: Vec<DVec3> = (0..16)
            .map(|i| DVec3::new(0.25 * i as f64, 0.5 * i as f64, 0.0))
            .collect();
        assert_eq!(affine2(&rot, 0.1), None);
        assert_eq!(
            affine3(&rot, 0.1),
            Some((DVec3::ZERO, DVec3::new(0.25, 0.5, 0.0)))
        );
        // A warped row, NaN, and a -0.0 where +0.0 is expected are refused.
        let mut warped = row(0.0, 0.5, 1.0, 8);
        warped[5].x += 1e-9;
        assert_eq!(affine2(&warped, 0.5), None);
        assert_eq!(affine3(&warped, 0.5), None);
        let mut nan = row(0.0, 0.5, 1.0, 8);
        nan[3].y = f64::NAN;
        assert_eq!(affine2(&nan, 0.5), None);
        // `-0.0 + 0 * dx` is `+0.0`: the batch formula would not reproduce
        // the first point's sign bit, so the row is sampled per point.
        let zero = vec![DVec3::new(-0.0, 0.0, 0.0), DVec3::new(0.5, 0.0, 0.0)];
        assert_eq!(affine2(&zero, 0.5), None);
        let negz = vec![DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.5, -0.0, 0.0)];
        assert_eq!(affine2(&negz, 0.5), None);
        assert_eq!(affine2(&[], 0.5), None);
    }

    /// The batch path taken for affine rows equals per-point sampling bit
    /// for bit, and non-affine rows still give the per-point values.
    fn check_ops(p: Vec<DVec3>, dx: f64) {
        let n = p.len();
        let f2 = Perlin2::new(PerlinParams {
            frequency: 3.0,
            ..Default::default()
        })
        .unwrap();
        let f3 = Perlin3::new(PerlinParams {
            frequency: 3.0,
            ..Default::default()
        })
        .unwrap();
        let want2: Vec<f32> = p.iter().map(|q| f2.sample64(q.truncate())).collect();
        let want3: Vec<f32> = p.iter().map(|q| f3.sample64(*q)).collect();
        let mut r = Rows {
            len: n,
            s: vec![vec![0.0; n], vec![0.0; n]],
            c: vec![],
            p: vec![p],
            sg: vec![vec![], vec![]],
            pj: vec![vec![]],
            x0: 0.0,
            dx,
            y: 0.0,
            z: None,
        };
        Sample2 {
            field: Box::new(f2),
            pts: 0,
            freq: None,
            out: 0,
        }
        .run(&mut r);
        Sample3 {
            field: Box::new(f3),
            pts: 0,
            freq: None,
            out: 1,
        }
        .run(&mut r);
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&r.s[0]), bits(&want2));
        assert_eq!(bits(&r.s[1]), bits(&want3));
    }

    #[test]
    fn batch_path_equals_per_point_sampling() {
        check_ops(row(0.3, 1.0 / 3.0, 0.7, 301), 1.0 / 3.0);
        check_ops(row(-1e6, 0.001, 12.5, 64), 0.001);
        let warped: Vec<DVec3> = (0..100)
            .map(|i| DVec3::new(0.01 * i as f64 + (i as f64).sin() * 0.1, 0.3, 0.2))
            .collect();
        check_ops(warped, 0.01);
    }
}
