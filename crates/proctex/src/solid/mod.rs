//! Solid (3D) textures (lecture 3, 9, 10): wood, marble, clouds and their
//! building blocks.
//!
//! A solid texture maps a point of space straight to a colour; no inverse
//! mapping is needed. Wood and marble follow the lecture: a simple distance
//! `D` (from a trunk axis, from a layer plane, [`distance`]) is perturbed by
//! noise or turbulence and sent through a colour ramp `B`
//! ([`crate::color::ramp`]).

pub mod clouds;
pub mod distance;
pub mod marble;
pub mod wood;

pub use distance::{AxisDistance, PlaneDistance};

/// A solid-texture parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolidError {
    /// A direction or normal must be finite and non-zero.
    #[error("{0} must be finite and non-zero")]
    Direction(&'static str),
    /// A point must be finite.
    #[error("{0} must be finite")]
    Point(&'static str),
    /// A numeric parameter is outside its range.
    #[error(transparent)]
    Range(#[from] crate::param::RangeError),
}

/// Rows for the batch-equals-per-point tests of the solid textures.
#[cfg(test)]
pub(crate) mod test_rows {
    use crate::hash::lowbias32 as hash32;
    use glam::{DVec3, Vec3};

    /// `(origin, step, len)`: random rows along x (most), oblique and
    /// zero-step rows, huge and non-finite coordinates, `-0.0` components,
    /// lengths 0..90 (kernel tails).
    pub(crate) fn rows3() -> Vec<(DVec3, DVec3, usize)> {
        let u = |k: u32| f64::from(hash32(k)) / f64::from(u32::MAX);
        let mut v = Vec::new();
        for k in 0..160u32 {
            let r = |j: u32| u(k * 16 + j);
            let mag = [1.0, 4.0, 100.0, 3e6][(k % 4) as usize];
            let o = DVec3::new(r(0) - 0.5, r(1) - 0.5, r(2) - 0.5) * 2.0 * mag;
            let dx = [1.0 / 256.0, 4.0 / 4096.0, 0.3, -0.01][(k / 4 % 4) as usize] * (0.5 + r(3));
            let step = match k % 10 {
                0 => DVec3::new(dx, dx * 0.5, -dx * 0.25), // rotated: per point
                1 => DVec3::ZERO,
                _ => DVec3::new(dx, 0.0, 0.0),
            };
            v.push((o, step, (hash32(k ^ 0xABCD) % 90) as usize));
        }
        let x = DVec3::new(0.01, 0.0, 0.0);
        v.extend([
            (DVec3::new(f64::NAN, 0.5, 0.0), x, 20),
            (DVec3::new(0.5, f64::INFINITY, 0.0), x, 20),
            (
                DVec3::new(-0.3, 0.5, 0.0),
                DVec3::new(f64::INFINITY, 0.0, 0.0),
                5,
            ),
            (DVec3::new(1e300, 0.5, 0.0), DVec3::new(1e300, 0.0, 0.0), 20),
            (DVec3::new(-0.0, -0.0, -0.0), x, 33),
            (DVec3::new(-0.05, 0.25, -0.0), x, 33),
        ]);
        v
    }

    /// Asserts that each field's batch row equals its per-point colours bit
    /// for bit on every row of [`rows3`].
    pub(crate) fn assert_rows_equal_points(fields: &[&dyn crate::field::ColorField<DVec3>]) {
        for f in fields {
            for (o, step, n) in rows3() {
                let mut row = vec![Vec3::NAN; n];
                f.fill_row_rgb(o, step, &mut row);
                let want: Vec<Vec3> = (0..n).map(|i| f.color(o + step * i as f64)).collect();
                assert_eq!(bits(&row), bits(&want), "{o} {step} {n}");
            }
        }
    }

    /// The colours' bits, for exact comparison (NaN-safe).
    pub(crate) fn bits(c: &[Vec3]) -> Vec<[u32; 3]> {
        c.iter()
            .map(|c| [c.x.to_bits(), c.y.to_bits(), c.z.to_bits()])
            .collect()
    }
}
