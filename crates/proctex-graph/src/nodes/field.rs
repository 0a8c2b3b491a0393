//! Adapters that sample library fields ([`Field`] and [`ColorField`] over
//! 2D or 3D points) at a node's domain points times its frequency. Every
//! library texture node compiles to one of these.

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use glam::{DVec2, DVec3, Vec2, Vec3};
use proctex::field::{Line, Point};
use proctex::{ColorField, Field, ValueGrad, ValueGrad3};

/// Samples a library field (a scalar or colour [`Field`] of 2D or 3D
/// points, through [`Library`]) at the domain points times the frequency:
/// `(p.x, p.y) * f` for the planar fields, `p * f` for the solid ones.
///
/// A row whose points are exactly a [`Line`] bit for bit ([`exact_line`])
/// goes to the field's line batch (the SIMD row kernels); any other row
/// (warped, rotated, non-finite, or scaled by a frequency slot varying per
/// sample) goes to its point batch. Both give the per-point results bit for
/// bit.
pub struct Sample<F: ?Sized> {
    /// The field.
    pub field: Box<F>,
    /// Domain points.
    pub pts: usize,
    /// Frequency slot (None: the field applies its own frequency, or no
    /// scaling for colour fields).
    pub freq: Option<usize>,
    /// Output slot (scalar for scalar fields, colour for colour fields).
    pub out: usize,
}

/// Samples a 2D field at `(p.x, p.y) * frequency`.
pub type Sample2 = Sample<dyn Field<DVec2>>;
/// Samples a 3D field at `p * frequency`.
pub type Sample3 = Sample<dyn Field<DVec3>>;
/// Samples a planar colour field at `(p.x, p.y) * frequency`.
pub type SampleColor2 = Sample<dyn ColorField<DVec2>>;
/// Samples a solid colour field at `p * frequency`.
pub type SampleColor3 = Sample<dyn ColorField<DVec3>>;

/// A point type a node's 3D domain points are read as: planar fields read
/// `(x, y)`, solid ones the whole point.
pub trait Domain: Point {
    /// The field's point for a domain point.
    fn from_domain(p: DVec3) -> Self;
    /// A gradient as a 3D vector (`z` 0 for planar fields).
    fn grad3(g: Self::G) -> Vec3;
}

impl Domain for DVec2 {
    fn from_domain(p: DVec3) -> Self {
        p.truncate()
    }
    fn grad3(g: Vec2) -> Vec3 {
        g.extend(0.0)
    }
}

impl Domain for DVec3 {
    fn from_domain(p: DVec3) -> Self {
        p
    }
    fn grad3(g: Vec3) -> Vec3 {
        g
    }
}

/// What [`Sample`] needs from a library field: the value type (which slot
/// pool it writes) and its batch entries at domain points.
pub trait Library: Send + Sync {
    /// `f32` for scalar fields, linear RGB for colour fields.
    type V: Copy;
    /// Whether the field has a gradient at all (scalar fields): colour
    /// fields have none, and their `run_grad` is `run`.
    const HAS_GRAD: bool = false;
    /// The slot pool the values go to.
    fn pool(r: &mut Rows) -> &mut Vec<Vec<Self::V>>;
    /// Values at the domain points `p` (a row with base step `dx`).
    fn values(&self, p: &[DVec3], dx: f64, out: &mut [Self::V]);
    /// Values and gradients (planar fields: `z` component 0) at `p`; only
    /// called when [`Library::HAS_GRAD`].
    fn grads(&self, p: &[DVec3], dx: f64, out: &mut [ValueGrad3]) {
        let _ = (p, dx, out);
    }
    /// Whether the field's gradient is analytic (colour fields: never).
    fn analytic(&self) -> bool {
        false
    }
}

/// The field's points for domain points.
fn points<P: Domain>(p: &[DVec3]) -> Vec<P> {
    p.iter().map(|&q| P::from_domain(q)).collect()
}

impl<P: Domain> Library for dyn Field<P> {
    type V = f32;
    const HAS_GRAD: bool = true;
    fn pool(r: &mut Rows) -> &mut Vec<Vec<f32>> {
        &mut r.s
    }
    fn values(&self, p: &[DVec3], dx: f64, out: &mut [f32]) {
        match exact_line::<P>(p, dx) {
            Some(line) => self.sample_line(&line, out),
            None => self.sample_points(&points::<P>(p), out),
        }
    }
    fn grads(&self, p: &[DVec3], dx: f64, out: &mut [ValueGrad3]) {
        let mut g = vec![ValueGrad::<P::G>::default(); out.len()];
        match exact_line::<P>(p, dx) {
            Some(line) => self.sample_line_grad(&line, &mut g),
            None => self.sample_points_grad(&points::<P>(p), &mut g),
        }
        for (o, g) in out.iter_mut().zip(g) {
            *o = ValueGrad3::new(g.value, P::grad3(g.grad));
        }
    }
    fn analytic(&self) -> bool {
        self.has_analytic_gradient()
    }
}

impl<P: Domain> Library for dyn ColorField<P> {
    type V = Vec3;
    fn pool(r: &mut Rows) -> &mut Vec<Vec<Vec3>> {
        &mut r.c
    }
    fn values(&self, p: &[DVec3], dx: f64, out: &mut [Vec3]) {
        match exact_line::<P>(p, dx) {
            Some(line) => self.color_line(&line, out),
            None => self.color_points(&points::<P>(p), out),
        }
    }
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

/// The [`Line`] whose points are the row's domain points read as `P`,
/// **bit for bit**, trying the base row's step `(dx, 0, 0)` and the
/// difference of the first two points; `None` after warps, non-dyadic
/// transforms or non-finite points (the row then goes to the point batch,
/// which gives the same values: this only picks the faster path).
pub(crate) fn exact_line<P: Domain>(p: &[DVec3], dx: f64) -> Option<Line<P>> {
    let o = P::from_domain(*p.first()?);
    let diff = if p.len() > 1 {
        P::from_domain(p[1]) - o
    } else {
        P::default()
    };
    let same = |a: P, b: P| {
        (0..P::DIM).all(|k| a.axis(k).is_finite() && a.axis(k).to_bits() == b.axis(k).to_bits())
    };
    [P::from_domain(DVec3::new(dx, 0.0, 0.0)), diff]
        .into_iter()
        .map(|d| Line::new(o, d))
        .find(|l| {
            p.iter()
                .enumerate()
                .all(|(i, q)| same(P::from_domain(*q), l.point(i)))
        })
}

impl<F: Library + ?Sized> Op for Sample<F> {
    fn run(&self, r: &mut Rows) {
        let mut o = std::mem::take(&mut F::pool(r)[self.out]);
        let p = &r.p[self.pts];
        match self.freq {
            None => self.field.values(p, r.dx, &mut o),
            Some(f) => {
                let f = &r.s[f];
                let q: Vec<DVec3> = p.iter().zip(f).map(|(p, &f)| *p * f64::from(f)).collect();
                // Scaled points are no row the kernels know: `dx` 0 makes
                // only a bit-exact difference step count as a line.
                self.field.values(&q, 0.0, &mut o);
            }
        }
        F::pool(r)[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        if !F::HAS_GRAD {
            return self.run(r);
        }
        let mut o = r.take_s(self.out);
        let mut go = r.take_sg(self.out);
        let (p, j) = (&r.p[self.pts], &r.pj[self.pts]);
        let mut g = vec![ValueGrad3::default(); o.len()];
        match self.freq {
            // Without a frequency slot the field sees `p * 1.0 == p`.
            None => self.field.grads(p, r.dx, &mut g),
            Some(f) => {
                let f = &r.s[f];
                let q: Vec<DVec3> = p.iter().zip(f).map(|(p, &f)| *p * f64::from(f)).collect();
                self.field.grads(&q, 0.0, &mut g);
            }
        }
        for i in 0..o.len() {
            let (s, ds) = match self.freq {
                None => (1.0, Vec2::ZERO),
                Some(f) => (f64::from(r.s[f][i]), r.sg[f][i]),
            };
            o[i] = g[i].value;
            go[i] = chain(g[i].grad.as_dvec3(), s, p[i], &j[i], ds);
        }
        r.s[self.out] = o;
        r.sg[self.out] = go;
    }
    fn analytic(&self) -> bool {
        self.field.analytic()
    }
}

/// Pushes a [`Sample`] of `field` at the node's `domain` (no frequency slot)
/// writing to the new slot `out`.
fn push<'g, F: Library + ?Sized + 'static>(
    b: &mut Builder<'g>,
    a: &Args,
    field: Box<F>,
    out: impl FnOnce(&mut Builder<'g>) -> usize,
) -> Result<usize, BuildError> {
    let pts = a.slot("domain")?;
    let out = out(b);
    b.push(Sample {
        field,
        pts,
        freq: None,
        out,
    });
    Ok(out)
}

/// Pushes a [`Sample`] of the scalar `field` at the node's `domain` (no
/// frequency): a [`Sample2`] or [`Sample3`] by the point type `P`.
///
/// # Errors
/// When the node has no `domain`.
pub fn sample<P: Domain>(
    b: &mut Builder,
    a: &Args,
    field: Box<dyn Field<P>>,
) -> Result<usize, BuildError> {
    push(b, a, field, Builder::scalar)
}

/// Pushes a [`SampleColor2`] or [`SampleColor3`] of the colour `field` at
/// the node's `domain`, as [`sample`].
///
/// # Errors
/// When the node has no `domain`.
pub fn sample_color<P: Domain>(
    b: &mut Builder,
    a: &Args,
    field: Box<dyn ColorField<P>>,
) -> Result<usize, BuildError> {
    push(b, a, field, Builder::color)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proctex::noise::perlin::{Perlin2, Perlin3, PerlinParams};
    use proctex::ValueGrad2;

    fn row(x0: f64, dx: f64, y: f64, n: usize) -> Vec<DVec3> {
        (0..n)
            .map(|i| DVec3::new(x0 + i as f64 * dx, y, 0.25))
            .collect()
    }

    #[test]
    fn exact_lines_are_recognised_bit_for_bit() {
        // Base rows (any dx, dyadic or not) match with the base step.
        for (x0, dx) in [
            (0.5 / 4096.0, 1.0 / 4096.0),
            (0.1, 1.0 / 3.0),
            (-7.3, 0.013),
        ] {
            let p = row(x0, dx, 0.7, 37);
            let l = exact_line::<DVec2>(&p, dx).unwrap();
            assert_eq!(
                (l.origin, l.step),
                (DVec2::new(x0, 0.7), DVec2::new(dx, 0.0))
            );
            let l = exact_line::<DVec3>(&p, dx).unwrap();
            assert_eq!((l.origin, l.step), (p[0], DVec3::new(dx, 0.0, 0.0)));
        }
        // A rotated row is a line along its difference step when that step
        // reproduces every point bit for bit (here: dyadic).
        let rot: Vec<DVec3> = (0..16)
            .map(|i| DVec3::new(0.25 * i as f64, 0.5 * i as f64, 0.0))
            .collect();
        assert_eq!(
            exact_line::<DVec2>(&rot, 0.1).map(|l| l.step),
            Some(DVec2::new(0.25, 0.5))
        );
        assert_eq!(
            exact_line::<DVec3>(&rot, 0.1).map(|l| l.step),
            Some(DVec3::new(0.25, 0.5, 0.0))
        );
        // A warped row and NaN are refused (they take the point batch).
        let mut warped = row(0.0, 0.5, 1.0, 8);
        warped[5].x += 1e-9;
        assert!(exact_line::<DVec2>(&warped, 0.5).is_none());
        assert!(exact_line::<DVec3>(&warped, 0.5).is_none());
        let mut nan = row(0.0, 0.5, 1.0, 8);
        nan[3].y = f64::NAN;
        assert!(exact_line::<DVec2>(&nan, 0.5).is_none());
        // Axes with step 0 keep the origin's sign, so a `-0.0` row is a
        // line; a moving axis starting at `-0.0` is not (`-0.0 + 0 * dx`
        // is `+0.0`).
        let zero = vec![DVec3::new(0.0, -0.0, 0.0), DVec3::new(0.5, -0.0, 0.0)];
        assert!(exact_line::<DVec2>(&zero, 0.5).is_some());
        let moving = vec![DVec3::new(-0.0, 0.0, 0.0), DVec3::new(0.5, 0.0, 0.0)];
        assert!(exact_line::<DVec2>(&moving, 0.5).is_none());
        assert!(exact_line::<DVec2>(&[], 0.5).is_none());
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
            s: vec![vec![0.0; n], vec![0.0; n]],
            sg: vec![vec![], vec![]],
            pj: vec![vec![]],
            ..Rows::at_points(p, dx)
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

    /// Rows of domain points: base rows (exact, any dx), rotated rows (2D
    /// per point; 3D batch only when the difference step is exact), warped
    /// rows, huge, non-finite and `-0.0` coordinates.
    fn rows() -> Vec<(Vec<DVec3>, f64)> {
        let mut v = Vec::new();
        let u = |k: u32| f64::from(k.wrapping_mul(2654435761) >> 8) / f64::from(1u32 << 24);
        for k in 0..60u32 {
            let mag = [1.0, 8.0, 1e4, 2e9][(k % 4) as usize];
            let (x0, y, z) = (
                (u(3 * k) - 0.5) * mag,
                (u(3 * k + 1) - 0.5) * mag,
                (u(3 * k + 2) - 0.5) * mag,
            );
            let dx = [1.0 / 512.0, 4.0 / 4096.0, 0.37, 1.0 / 3.0][(k / 4 % 4) as usize];
            let n = 1 + (k as usize * 7) % 90;
            let base: Vec<DVec3> = (0..n)
                .map(|i| DVec3::new(x0 + i as f64 * dx, y, z))
                .collect();
            v.push((base.clone(), dx));
            if k % 3 == 0 {
                let (c, s) = (0.8f64, 0.6f64);
                let rot = base
                    .iter()
                    .map(|p| DVec3::new(c * p.x - s * p.y, s * p.x + c * p.y, p.z))
                    .collect();
                v.push((rot, dx));
                let warped = base
                    .iter()
                    .map(|p| *p + DVec3::new((p.y * 3.0).sin(), (p.x * 2.0).cos(), 0.0) * 0.1)
                    .collect();
                v.push((warped, dx));
            }
        }
        let mut nan = row(0.1, 0.01, 0.3, 20);
        nan[4].x = f64::NAN;
        let mut inf = row(0.1, 0.01, 0.3, 20);
        inf[0].z = f64::INFINITY;
        v.extend([
            (nan, 0.01),
            (inf, 0.01),
            (row(-0.0, 0.01, -0.0, 17), 0.01),
            (row(0.5, 0.01, 0.25, 1), 0.01),
        ]);
        v
    }

    fn rows_for(p: Vec<DVec3>, dx: f64) -> Rows {
        let n = p.len();
        Rows {
            s: vec![vec![0.0; n]],
            c: vec![vec![Vec3::ZERO; n]],
            sg: vec![vec![Vec2::ZERO; n]],
            pj: vec![vec![[DVec3::X, DVec3::Y]; n]],
            ..Rows::at_points(p, dx)
        }
    }

    fn cbits(c: &[Vec3]) -> Vec<[u32; 3]> {
        c.iter()
            .map(|c| [c.x.to_bits(), c.y.to_bits(), c.z.to_bits()])
            .collect()
    }

    /// The solid and planar colour ops (the `marble`, `wood`, `clouds`
    /// presets' fields) give the per-point colours bit for bit, taking the
    /// batch path on exact rows and the per-point path elsewhere.
    #[test]
    fn colour_ops_equal_per_point_colours() {
        use proctex::solid::{clouds::Clouds, marble::Marble, wood::Wood};
        use proctex::Seed;
        type Make = fn() -> Box<dyn ColorField<DVec3>>;
        let solids: [(&str, Make); 2] = [
            ("marble", || Box::new(Marble::classic(Seed(3)))),
            ("wood", || Box::new(Wood::classic(Seed(4)))),
        ];
        for (p, dx) in rows() {
            for (name, make) in solids {
                let want: Vec<Vec3> = p.iter().map(|q| make().color(*q)).collect();
                let mut r = rows_for(p.clone(), dx);
                let op: SampleColor3 = Sample {
                    field: make(),
                    pts: 0,
                    freq: None,
                    out: 0,
                };
                op.run(&mut r);
                assert_eq!(cbits(&r.c[0]), cbits(&want), "{name} {:?}", &p[..1]);
            }
            let clouds = Clouds::classic(Seed(5));
            let want: Vec<Vec3> = p.iter().map(|q| clouds.color(q.truncate())).collect();
            let mut r = rows_for(p.clone(), dx);
            let op: SampleColor2 = Sample {
                field: Box::new(clouds),
                pts: 0,
                freq: None,
                out: 0,
            };
            op.run(&mut r);
            assert_eq!(cbits(&r.c[0]), cbits(&want), "clouds {:?}", &p[..1]);
        }
    }

    /// Gradient ops (normal maps, bump): the batch `fill_row_grad` on exact
    /// rows gives the per-point values and chain-rule gradients bit for bit.
    #[test]
    fn gradient_ops_equal_per_point_gradients() {
        for (p, dx) in rows() {
            let f2 = Perlin2::new(PerlinParams {
                frequency: 2.5,
                value_amplitude: 0.5,
                ..Default::default()
            })
            .unwrap();
            let f3 = Perlin3::new(PerlinParams {
                frequency: 2.5,
                ..Default::default()
            })
            .unwrap();
            let want2: Vec<ValueGrad2> = p.iter().map(|q| f2.sample_grad64(q.truncate())).collect();
            let want3: Vec<ValueGrad3> = p.iter().map(|q| f3.sample_grad64(*q)).collect();
            let mut r = rows_for(p.clone(), dx);
            let op: Sample2 = Sample {
                field: Box::new(f2),
                pts: 0,
                freq: None,
                out: 0,
            };
            assert!(op.analytic());
            op.run_grad(&mut r);
            // The per-point reference: the field's gradient, then the same
            // chain rule with the identity Jacobian.
            let vbits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let gbits = |g: &[Vec2]| {
                g.iter()
                    .map(|g| [g.x.to_bits(), g.y.to_bits()])
                    .collect::<Vec<_>>()
            };
            let id = [DVec3::X, DVec3::Y];
            assert_eq!(
                vbits(&r.s[0]),
                vbits(&want2.iter().map(|g| g.value).collect::<Vec<_>>())
            );
            let w: Vec<Vec2> = want2
                .iter()
                .zip(&p)
                .map(|(g, q)| chain(g.grad.as_dvec2().extend(0.0), 1.0, *q, &id, Vec2::ZERO))
                .collect();
            assert_eq!(gbits(&r.sg[0]), gbits(&w), "{:?}", &p[..1]);
            let op: Sample3 = Sample {
                field: Box::new(f3),
                pts: 0,
                freq: None,
                out: 0,
            };
            op.run_grad(&mut r);
            assert_eq!(
                vbits(&r.s[0]),
                vbits(&want3.iter().map(|g| g.value).collect::<Vec<_>>())
            );
            let w: Vec<Vec2> = want3
                .iter()
                .zip(&p)
                .map(|(g, q)| chain(g.grad.as_dvec3(), 1.0, *q, &id, Vec2::ZERO))
                .collect();
            assert_eq!(gbits(&r.sg[0]), gbits(&w), "{:?}", &p[..1]);
        }
    }

    #[test]
    fn batch_path_equals_per_point_sampling() {
        for (p, dx) in rows() {
            check_ops(p, dx);
        }
        check_ops(row(0.3, 1.0 / 3.0, 0.7, 301), 1.0 / 3.0);
        check_ops(row(-1e6, 0.001, 12.5, 64), 0.001);
        let warped: Vec<DVec3> = (0..100)
            .map(|i| DVec3::new(0.01 * i as f64 + (i as f64).sin() * 0.1, 0.3, 0.2))
            .collect();
        check_ops(warped, 0.01);
    }
}
