//! Small adapters between fields: closures, slices of a higher-dimensional
//! field, scalar fields shown as grey.

use super::{ColorField, Field, Line, Point, ValueGrad};
use glam::{DVec2, DVec3, DVec4, Vec2, Vec3, Vec4};

/// A scalar field from a closure of an `f64` point (handy in tests and
/// examples); a closure of a [`DVec2`], [`DVec3`] or [`DVec4`] gives a field
/// of that dimension.
///
/// ```
/// use proctex::field::{Field, FnField};
/// let f = FnField(|p: glam::DVec2| (p.x * p.y) as f32);
/// assert_eq!(f.sample(glam::Vec2::new(2.0, 3.0)), 6.0);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct FnField<F>(pub F);

macro_rules! fn_field {
    ($($p:ident),*) => {$(
        impl<F: Fn($p) -> f32 + Send + Sync> Field<$p> for FnField<F> {
            fn sample(&self, p: <$p as Point>::F32) -> f32 {
                (self.0)(<$p>::from_f32(p))
            }
            fn sample64(&self, p: $p) -> f32 {
                (self.0)(p)
            }
        }
    )*};
}
fn_field!(DVec2, DVec3, DVec4);

/// A slice of a field through its last axis: a 2D view of a 3D field at
/// `z = at` (how `-3d` presets and solid textures are shown as images), or
/// a 3D view of a 4D field at `w = at` (one frame of an animation).
#[derive(Clone, Debug)]
pub struct Slice<F> {
    /// The higher-dimensional field.
    pub field: F,
    /// The fixed coordinate of the last axis.
    pub at: f64,
}

/// A point type with one more axis: [`DVec2`] -> [`DVec3`], [`DVec3`] ->
/// [`DVec4`] (what [`Slice`] adds).
pub trait Extend: Point {
    /// The point with one more axis.
    type Hi: Point;
    /// `self` with last coordinate `at`.
    fn extend_by(self, at: f64) -> Self::Hi;
    /// The gradient without its last component.
    fn truncate_grad(g: <Self::Hi as Point>::G) -> Self::G;
}

impl Extend for DVec2 {
    type Hi = DVec3;
    fn extend_by(self, at: f64) -> DVec3 {
        self.extend(at)
    }
    fn truncate_grad(g: Vec3) -> Vec2 {
        g.truncate()
    }
}

impl Extend for DVec3 {
    type Hi = DVec4;
    fn extend_by(self, at: f64) -> DVec4 {
        self.extend(at)
    }
    fn truncate_grad(g: Vec4) -> Vec3 {
        g.truncate()
    }
}

impl<F> Slice<F> {
    /// The line in the higher dimension when it gives the slice's points
    /// bit for bit: `pre = scale = 1`, so the fixed axis stays `at * 1 * 1
    /// + (-0.0) == at`.
    fn lift<L: Extend>(&self, line: &Line<L>) -> Option<Line<L::Hi>> {
        (line.pre == 1.0 && line.scale == 1.0).then(|| Line {
            origin: line.origin.extend_by(self.at),
            step: line.step.extend_by(0.0),
            pre: 1.0,
            scale: 1.0,
            offset: line.offset.extend_by(-0.0),
        })
    }

    fn lift_points<L: Extend>(&self, points: impl Iterator<Item = L>) -> Vec<L::Hi> {
        points.map(|p| p.extend_by(self.at)).collect()
    }
}

/// The batch forms hand the line to the field's own when the slice
/// coordinate stays exact on it, and the extended points to its point batch
/// otherwise.
impl<L: Extend, F: Field<L::Hi>> Field<L> for Slice<F> {
    fn sample(&self, p: L::F32) -> f32 {
        self.field.sample64(L::from_f32(p).extend_by(self.at))
    }
    fn sample64(&self, p: L) -> f32 {
        self.field.sample64(p.extend_by(self.at))
    }
    fn sample_grad64(&self, p: L) -> ValueGrad<L::G> {
        let g = self.field.sample_grad64(p.extend_by(self.at));
        ValueGrad::new(g.value, L::truncate_grad(g.grad))
    }
    fn has_analytic_gradient(&self) -> bool {
        self.field.has_analytic_gradient()
    }
    fn sample_line(&self, line: &Line<L>, out: &mut [f32]) {
        if let Some(l) = self.lift(line) {
            self.field.sample_line(&l, out);
        } else {
            let pts = self.lift_points((0..out.len()).map(|i| line.point(i)));
            self.field.sample_points(&pts, out);
        }
    }
    fn sample_line_grad(&self, line: &Line<L>, out: &mut [ValueGrad<L::G>]) {
        let mut g = vec![ValueGrad::<<L::Hi as Point>::G>::default(); out.len()];
        if let Some(l) = self.lift(line) {
            self.field.sample_line_grad(&l, &mut g);
        } else {
            let pts = self.lift_points((0..out.len()).map(|i| line.point(i)));
            self.field.sample_points_grad(&pts, &mut g);
        }
        for (o, g) in out.iter_mut().zip(g) {
            *o = ValueGrad::new(g.value, L::truncate_grad(g.grad));
        }
    }
    fn sample_points(&self, points: &[L], out: &mut [f32]) {
        let pts = self.lift_points(points.iter().copied());
        self.field.sample_points(&pts, out);
    }
    fn sample_points_grad(&self, points: &[L], out: &mut [ValueGrad<L::G>]) {
        let pts = self.lift_points(points.iter().copied());
        let mut g = vec![ValueGrad::<<L::Hi as Point>::G>::default(); out.len().min(pts.len())];
        self.field.sample_points_grad(&pts, &mut g);
        for (o, g) in out.iter_mut().zip(g) {
            *o = ValueGrad::new(g.value, L::truncate_grad(g.grad));
        }
    }
}

impl<L: Extend, F: ColorField<L::Hi>> ColorField<L> for Slice<F> {
    fn color(&self, p: L) -> Vec3 {
        self.field.color(p.extend_by(self.at))
    }
    fn color_line(&self, line: &Line<L>, out: &mut [Vec3]) {
        if let Some(l) = self.lift(line) {
            self.field.color_line(&l, out);
        } else {
            let pts = self.lift_points((0..out.len()).map(|i| line.point(i)));
            self.field.color_points(&pts, out);
        }
    }
    fn color_points(&self, points: &[L], out: &mut [Vec3]) {
        let pts = self.lift_points(points.iter().copied());
        self.field.color_points(&pts, out);
    }
}

/// A scalar field shown as grey: `rgb = (v, v, v)` after the affine remap
/// `v = value * scale + offset` (e.g. `scale = 0.5, offset = 0.5` maps a
/// signed noise in `[-1, 1]` to `[0, 1]`).
#[derive(Clone, Debug)]
pub struct Grey<F> {
    /// The scalar field.
    pub field: F,
    /// Multiplier applied to the value.
    pub scale: f32,
    /// Offset added after scaling.
    pub offset: f32,
}

impl<P: Point, F: Field<P>> ColorField<P> for Grey<F> {
    fn color(&self, p: P) -> Vec3 {
        Vec3::splat(self.field.sample64(p) * self.scale + self.offset)
    }
    fn color_line(&self, line: &Line<P>, out: &mut [Vec3]) {
        let mut v = vec![0.0; out.len()];
        self.field.sample_line(line, &mut v);
        for (o, v) in out.iter_mut().zip(v) {
            *o = Vec3::splat(v * self.scale + self.offset);
        }
    }
    fn color_points(&self, points: &[P], out: &mut [Vec3]) {
        let mut v = vec![0.0; out.len()];
        self.field.sample_points(points, &mut v);
        for (o, v) in out.iter_mut().zip(v) {
            *o = Vec3::splat(v * self.scale + self.offset);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slices_read_the_plane_and_forward_rows_exactly() {
        let f = FnField(|p: DVec3| (p.z * 100.0 + p.x) as f32);
        let s = Slice { field: f, at: 0.25 };
        assert_eq!(Field::<DVec2>::sample(&s, Vec2::new(5.0, 7.0)), 30.0);
        for line in [
            Line::along_x(DVec2::new(1.0, -0.0), 0.5),
            Line::along_x(DVec2::new(1.0, 2.0), 0.5)
                .then_affine(3.0, DVec2::new(0.5, 0.5))
                .unwrap(),
        ] {
            let mut out = [0.0; 5];
            s.sample_line(&line, &mut out);
            for (i, v) in out.iter().enumerate() {
                assert_eq!(v.to_bits(), s.sample64(line.point(i)).to_bits());
            }
        }
        let f4 = FnField(|p: DVec4| p.w as f32);
        let s4 = Slice {
            field: f4,
            at: -3.0,
        };
        assert_eq!(Field::<DVec3>::sample64(&s4, DVec3::ONE), -3.0);
    }

    #[test]
    fn grey_remaps() {
        let g = Grey {
            field: FnField(|p: DVec2| p.x as f32),
            scale: 0.5,
            offset: 0.5,
        };
        let mut out = [Vec3::ZERO; 3];
        g.color_line(&Line::along_x(DVec2::new(-1.0, 0.0), 1.0), &mut out);
        assert_eq!(out, [Vec3::ZERO, Vec3::splat(0.5), Vec3::ONE]);
    }
}
