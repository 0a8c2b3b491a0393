//! Box (cube) mapping: a planar projection per face of the texture-space
//! cube `[-1, 1]^3`, the face picked by the dominant axis of the normal.
//!
//! Each face shows the whole image (`[-1, 1]^2 -> [0, 1]^2`), oriented as
//! seen from outside the cube (never mirrored), with +z up on the four
//! side faces:
//!
//! | face | u | v |
//! |---|---|---|
//! | +x | `(1 + y) / 2` | `(1 - z) / 2` |
//! | -x | `(1 - y) / 2` | `(1 - z) / 2` |
//! | +y | `(1 - x) / 2` | `(1 - z) / 2` |
//! | -y | `(1 + x) / 2` | `(1 - z) / 2` |
//! | +z | `(1 + x) / 2` | `(1 - y) / 2` |
//! | -z | `(1 + x) / 2` | `(1 + y) / 2` |
//!
//! Going round the four side faces `u` runs 0 -> 1 on each, so with a
//! `repeat` wrap the side seams are continuous; top and bottom meet the
//! sides at seams (unavoidable for a cube). The normal is taken to texture
//! space with the inverse transpose; ties pick x over y over z; a zero or
//! non-finite normal falls back to the dominant axis of the point itself
//! (right for a cube centred at the origin).

use super::{finite, Mapping, TexCoord, Transform};
use glam::{DAffine3, DVec2, DVec3};

/// A face of the cube.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Face {
    /// +x.
    PosX,
    /// -x.
    NegX,
    /// +y.
    PosY,
    /// -y.
    NegY,
    /// +z (the top in a z-up texture space).
    PosZ,
    /// -z.
    NegZ,
}

impl Face {
    /// The face a texture-space direction points at (see the module docs
    /// for ties); `None` for a zero or non-finite direction.
    #[must_use]
    pub fn of(d: DVec3) -> Option<Face> {
        if !d.is_finite() || d == DVec3::ZERO {
            return None;
        }
        let a = d.abs();
        Some(if a.x >= a.y && a.x >= a.z {
            if d.x >= 0.0 {
                Face::PosX
            } else {
                Face::NegX
            }
        } else if a.y >= a.z {
            if d.y >= 0.0 {
                Face::PosY
            } else {
                Face::NegY
            }
        } else if d.z >= 0.0 {
            Face::PosZ
        } else {
            Face::NegZ
        })
    }

    /// `(u, v)` and their texture-space gradients for the point `q` on this
    /// face (see the table in the module docs).
    #[must_use]
    pub fn project(self, q: DVec3) -> (DVec2, DVec3, DVec3) {
        // u = (1 + a . q) / 2, v = (1 + b . q) / 2.
        let (a, b) = match self {
            Face::PosX => (DVec3::Y, -DVec3::Z),
            Face::NegX => (-DVec3::Y, -DVec3::Z),
            Face::PosY => (-DVec3::X, -DVec3::Z),
            Face::NegY => (DVec3::X, -DVec3::Z),
            Face::PosZ => (DVec3::X, -DVec3::Y),
            Face::NegZ => (DVec3::X, DVec3::Y),
        };
        (
            DVec2::new(0.5 * (1.0 + a.dot(q)), 0.5 * (1.0 + b.dot(q))),
            a * 0.5,
            b * 0.5,
        )
    }
}

/// Box mapping.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BoxMapping {
    /// World -> texture space (the cube is `[-1, 1]^3` there).
    pub transform: Transform,
}

impl BoxMapping {
    /// The cube `[-1, 1]^3` of world space.
    #[must_use]
    pub fn new() -> Self {
        BoxMapping::default()
    }

    /// With `texture_from_world`.
    #[must_use]
    pub fn with_transform(texture_from_world: DAffine3) -> Self {
        BoxMapping {
            transform: Transform::new(texture_from_world),
        }
    }

    /// The face used for world point `p` with world normal `n`.
    #[must_use]
    pub fn face(&self, p: DVec3, n: DVec3) -> Face {
        Face::of(self.transform.normal(n))
            .or_else(|| Face::of(finite(self.transform.point(p))))
            .unwrap_or(Face::PosZ)
    }
}

impl Mapping for BoxMapping {
    fn map(&self, p: DVec3, n: DVec3) -> TexCoord {
        let q = finite(self.transform.point(p));
        let (uv, du, dv) = self.face(p, n).project(q);
        TexCoord {
            uv,
            du_dp: self.transform.gradient(du),
            dv_dp: self.transform.gradient(dv),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::test_util::*;

    /// The outward normals of the six faces.
    fn face_normals() -> [DVec3; 6] {
        [
            DVec3::X,
            -DVec3::X,
            DVec3::Y,
            -DVec3::Y,
            DVec3::Z,
            -DVec3::Z,
        ]
    }

    #[test]
    fn faces_and_corners() {
        let m = BoxMapping::new();
        let uv = |p: DVec3, n: DVec3| m.map(p, n).uv;
        // Face centres map to the image centre.
        for n in face_normals() {
            assert_eq!(uv(n, n), DVec2::splat(0.5));
        }
        // +x face: top-left corner of the image at (1, -1, 1).
        assert_eq!(uv(DVec3::new(1.0, -1.0, 1.0), DVec3::X), DVec2::ZERO);
        assert_eq!(uv(DVec3::new(1.0, 1.0, -1.0), DVec3::X), DVec2::ONE);
        assert_eq!(m.face(DVec3::ZERO, DVec3::new(0.5, -0.9, 0.2)), Face::NegY);
        assert_eq!(m.face(DVec3::new(0.1, 0.2, -3.0), DVec3::ZERO), Face::NegZ);
        assert_eq!(m.face(DVec3::ZERO, DVec3::splat(f64::NAN)), Face::PosZ);
    }

    #[test]
    fn faces_are_not_mirrored() {
        // Seen from outside, +u x +v (as 3D tangents) points into the face:
        // du_dp x dv_dp is anti-parallel to the outward normal.
        let m = BoxMapping::new();
        for n in face_normals() {
            let t = m.map(n, n);
            assert!(t.du_dp.cross(t.dv_dp).dot(n) < 0.0, "{n}");
        }
    }

    #[test]
    fn side_seams_are_continuous() {
        let m = BoxMapping::new();
        // Walk round the four side faces at height z = 0.3.
        for (a, b, na, nb) in [
            (
                DVec3::new(1.0, 1.0, 0.3),
                DVec3::new(1.0, 1.0, 0.3),
                DVec3::X,
                DVec3::Y,
            ),
            (
                DVec3::new(-1.0, 1.0, 0.3),
                DVec3::new(-1.0, 1.0, 0.3),
                DVec3::Y,
                -DVec3::X,
            ),
            (
                DVec3::new(-1.0, -1.0, 0.3),
                DVec3::new(-1.0, -1.0, 0.3),
                -DVec3::X,
                -DVec3::Y,
            ),
            (
                DVec3::new(1.0, -1.0, 0.3),
                DVec3::new(1.0, -1.0, 0.3),
                -DVec3::Y,
                DVec3::X,
            ),
        ] {
            let (ua, ub) = (m.map(a, na).uv, m.map(b, nb).uv);
            assert_eq!(ua.y, ub.y);
            assert_eq!((ua.x - ub.x).rem_euclid(1.0), 0.0, "{ua} {ub}");
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let m = BoxMapping::with_transform(transform());
        for (i, p) in points(30).into_iter().enumerate() {
            let n = [DVec3::X, -DVec3::Y, DVec3::Z][i % 3];
            check_gradients(&m, p, n, 1e-6);
        }
    }
}
