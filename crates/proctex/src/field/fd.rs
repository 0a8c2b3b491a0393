//! Central differences over a point batch: the default gradient of
//! [`Field::sample_grad64`] for a whole slice of points at once.

use super::{Field, GradVec, Point, ValueGrad, FD_STEP};

/// `out[i] = field.sample_grad64(points[i])` for a field that uses the
/// default central-difference gradient, computed from `2 * DIM + 1` calls of
/// [`Field::sample_points`] (the value, then `p + h e_k` and `p - h e_k` per
/// axis, `h =` [`FD_STEP`]) instead of `2 * DIM + 1` one-point calls per
/// point. Same points, same formula, so the same bits whenever the field's
/// point batch equals its `sample64` (the rule every batch override keeps).
/// Writes `min(points.len(), out.len())` entries.
///
/// See also [`Field::sample_points_grad`], which fields without an analytic
/// gradient may implement with this.
pub fn central_difference_points<P: Point, F: Field<P> + ?Sized>(
    field: &F,
    points: &[P],
    out: &mut [ValueGrad<P::G>],
) {
    let n = points.len().min(out.len());
    let points = &points[..n];
    let mut value = vec![0.0f32; n];
    field.sample_points(points, &mut value);
    let h = FD_STEP;
    let mut axes = vec![[0.0f32; 4]; n];
    let (mut plus, mut minus) = (vec![0.0f32; n], vec![0.0f32; n]);
    let mut shifted = Vec::with_capacity(n);
    for k in 0..P::DIM {
        let e = P::unit(k) * h;
        shifted.clear();
        shifted.extend(points.iter().map(|&p| p + e));
        field.sample_points(&shifted, &mut plus);
        shifted.clear();
        shifted.extend(points.iter().map(|&p| p - e));
        field.sample_points(&shifted, &mut minus);
        for ((a, &u), &d) in axes.iter_mut().zip(&plus).zip(&minus) {
            a[k] = ((u - d) as f64 / (2.0 * h)) as f32;
        }
    }
    for ((o, &v), a) in out.iter_mut().zip(&value).zip(&axes) {
        *o = ValueGrad::new(v, P::G::from_fn(|k| a[k]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::FnField;
    use glam::{DVec2, DVec3};

    #[test]
    fn equals_the_default_gradient_bit_for_bit() {
        let f2 = FnField(|p: DVec2| (p.x * p.x * 3.0 - p.y.sin()) as f32);
        let f3 = FnField(|p: DVec3| (p.x * p.y + p.z.cos() * 7.0) as f32);
        let p2: Vec<DVec2> = (0..37)
            .map(|i| DVec2::new(i as f64 * 0.37 - 5.0, -0.0 + i as f64 * 1e3))
            .collect();
        let p3: Vec<DVec3> = p2.iter().map(|p| p.extend(-p.x)).collect();
        let mut g2 = vec![ValueGrad::default(); p2.len()];
        central_difference_points(&f2, &p2, &mut g2);
        for (g, p) in g2.iter().zip(&p2) {
            assert_eq!(*g, f2.sample_grad64(*p));
            assert_eq!(g.value.to_bits(), f2.sample64(*p).to_bits());
        }
        let mut g3 = vec![ValueGrad::default(); p3.len()];
        central_difference_points(&f3, &p3, &mut g3);
        for (g, p) in g3.iter().zip(&p3) {
            let want = f3.sample_grad64(*p);
            assert_eq!(g.value.to_bits(), want.value.to_bits());
            for k in 0..3 {
                assert_eq!(g.grad[k].to_bits(), want.grad[k].to_bits(), "{p} axis {k}");
            }
        }
    }
}
