//! Inverse mapping functions `[x, y, z] -> [s, t]` (lecture 2) with their
//! derivatives, as the renderer uses them.
//!
//! Every mapping first moves the object-space point into texture space with
//! its own `texture_from_object` transform (position, scale and orient the
//! texture on the object), then projects. Image convention: `t` grows
//! *downward* in an image (row 0 on top), so each projection is oriented to
//! show an image upright and unmirrored when seen from outside:
//!
//! | mapping | `s` | `t` | seam / singularity |
//! |---|---|---|---|
//! | `uv` | `u` | `1 - v` | the shape's own |
//! | `planar` (`z` = 0 plane) | `x` | `-y` | none |
//! | `cylindrical` (axis `y`) | `atan2(x, z) / 2 pi + 1/2` | `-y` | `s` jumps 1 -> 0 at `-z` |
//! | `spherical` (poles on `y`) | as cylindrical | `acos(y / r) / pi` | seam at `-z`, poles |
//! | `box` | per face by the dominant normal axis, planar, `+ 1/2` | | face edges |
//!
//! Derivatives come from the projection's gradient, not by differencing
//! `s`, so footprints stay small and continuous across the cylindrical and
//! spherical seams.

use super::{TexCoord2, TexCtx};
use glam::{DAffine3, DMat3, DVec2, DVec3};
use std::f64::consts::{PI, TAU};

/// The projection a [`Mapping`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MappingKind {
    /// The shape's own `(u, v)`: `st = (u, 1 - v)`.
    Uv,
    /// Projection onto texture space's `z = 0` plane: `st = (x, -y)`.
    Planar,
    /// Around texture space's `y` axis.
    Cylindrical,
    /// Longitude/latitude around texture space's origin, poles on `y`.
    Spherical,
    /// Planar per face of a cube: the face is chosen by the largest
    /// component of the (texture-space) normal.
    Box,
}

impl MappingKind {
    /// Every kind, in the order of the scene-file names.
    pub const ALL: [MappingKind; 5] = [
        MappingKind::Uv,
        MappingKind::Planar,
        MappingKind::Cylindrical,
        MappingKind::Spherical,
        MappingKind::Box,
    ];

    /// The name used in scene files (`uv`, `planar`, ...).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            MappingKind::Uv => "uv",
            MappingKind::Planar => "planar",
            MappingKind::Cylindrical => "cylindrical",
            MappingKind::Spherical => "spherical",
            MappingKind::Box => "box",
        }
    }
}

/// How surface points find their texture coordinates: a projection, the
/// placement of texture space on the object, and a final scale and offset
/// of `st` (`st = projection(texture_from_object * p) * scale + offset`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mapping {
    /// The projection.
    pub kind: MappingKind,
    /// Object space to texture space (ignored by [`MappingKind::Uv`]).
    pub texture_from_object: DAffine3,
    /// Multiplies `st` (repeats of the texture).
    pub scale: DVec2,
    /// Added to `st` after scaling.
    pub offset: DVec2,
}

impl Mapping {
    /// The `uv` mapping with unit scale.
    pub const UV: Mapping = Mapping::new(MappingKind::Uv);

    /// A mapping of `kind` with identity placement, unit scale, no offset.
    #[must_use]
    pub const fn new(kind: MappingKind) -> Self {
        Mapping {
            kind,
            texture_from_object: DAffine3::IDENTITY,
            scale: DVec2::ONE,
            offset: DVec2::ZERO,
        }
    }

    /// This mapping with another `st` scale and offset.
    #[must_use]
    pub const fn with_st(mut self, scale: DVec2, offset: DVec2) -> Self {
        self.scale = scale;
        self.offset = offset;
        self
    }

    /// This mapping with another placement.
    #[must_use]
    pub const fn with_transform(mut self, texture_from_object: DAffine3) -> Self {
        self.texture_from_object = texture_from_object;
        self
    }

    /// The mapping's name as used in scene files.
    #[must_use]
    pub fn name(&self) -> &'static str {
        self.kind.name()
    }

    /// Texture coordinates of a shading point with their derivatives.
    /// Non-finite input gives non-finite output (callers' textures define
    /// what NaN coordinates sample to).
    #[must_use]
    pub fn map(&self, ctx: &TexCtx) -> TexCoord2 {
        let k = self.scale;
        let tc = if self.kind == MappingKind::Uv {
            let st = DVec2::new(ctx.uv.x, 1.0 - ctx.uv.y);
            let dstdu = DVec2::new(1.0, 0.0);
            let dstdv = DVec2::new(0.0, -1.0);
            TexCoord2 {
                st,
                dstdx: dstdu * ctx.duvdx.x + dstdv * ctx.duvdx.y,
                dstdy: dstdu * ctx.duvdy.x + dstdv * ctx.duvdy.y,
                dstdu,
                dstdv,
            }
        } else {
            let m = &self.texture_from_object;
            let p = m.transform_point3(ctx.p);
            let (st, gs, gt) = self.project(p, m, ctx.n);
            // Chain rule: d(st)/dw = (gs . L w, gt . L w) for a vector w.
            let l = m.matrix3;
            let d = |w: DVec3| {
                let lw = l * w;
                DVec2::new(gs.dot(lw), gt.dot(lw))
            };
            TexCoord2 {
                st,
                dstdx: d(ctx.dpdx),
                dstdy: d(ctx.dpdy),
                dstdu: d(ctx.dpdu),
                dstdv: d(ctx.dpdv),
            }
        };
        TexCoord2 {
            st: tc.st * k + self.offset,
            dstdx: tc.dstdx * k,
            dstdy: tc.dstdy * k,
            dstdu: tc.dstdu * k,
            dstdv: tc.dstdv * k,
        }
    }

    /// `st` and the gradients of `s` and `t` at texture-space point `p`.
    fn project(&self, p: DVec3, m: &DAffine3, n_obj: DVec3) -> (DVec2, DVec3, DVec3) {
        match self.kind {
            MappingKind::Uv => unreachable!("uv is handled in map"),
            MappingKind::Planar => (DVec2::new(p.x, -p.y), DVec3::X, DVec3::NEG_Y),
            MappingKind::Cylindrical => {
                let (s, gs) = longitude(p);
                (DVec2::new(s, -p.y), gs, DVec3::NEG_Y)
            }
            MappingKind::Spherical => {
                let (s, gs) = longitude(p);
                let r2 = p.length_squared();
                let r = r2.sqrt();
                let rho = (p.x * p.x + p.z * p.z).sqrt();
                let t = (p.y / r).clamp(-1.0, 1.0).acos() / PI;
                // d acos(y/r) = -(e_y - y p / r^2) / rho.
                let gt = if rho > 0.0 {
                    -(DVec3::Y - p * (p.y / r2)) / (rho * PI)
                } else {
                    DVec3::ZERO
                };
                (DVec2::new(s, t), gs, gt)
            }
            MappingKind::Box => {
                let n = (inverse_transpose(m) * n_obj).normalize_or_zero();
                let a = n.abs();
                let (s_axis, t_axis) = if a.x >= a.y && a.x >= a.z {
                    if n.x >= 0.0 {
                        (DVec3::NEG_Z, DVec3::NEG_Y)
                    } else {
                        (DVec3::Z, DVec3::NEG_Y)
                    }
                } else if a.y >= a.z {
                    if n.y >= 0.0 {
                        (DVec3::X, DVec3::Z)
                    } else {
                        (DVec3::X, DVec3::NEG_Z)
                    }
                } else if n.z >= 0.0 {
                    (DVec3::X, DVec3::NEG_Y)
                } else {
                    (DVec3::NEG_X, DVec3::NEG_Y)
                };
                (
                    DVec2::new(p.dot(s_axis) + 0.5, p.dot(t_axis) + 0.5),
                    s_axis,
                    t_axis,
                )
            }
        }
    }
}

fn inverse_transpose(m: &DAffine3) -> DMat3 {
    m.matrix3.inverse().transpose()
}

/// `s = atan2(x, z) / 2 pi + 1/2` and its gradient.
fn longitude(p: DVec3) -> (f64, DVec3) {
    let rho2 = p.x * p.x + p.z * p.z;
    let s = p.x.atan2(p.z) / TAU + 0.5;
    let g = if rho2 > 0.0 {
        DVec3::new(p.z, 0.0, -p.x) / (rho2 * TAU)
    } else {
        DVec3::ZERO
    };
    (s, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx_at(p: DVec3, n: DVec3) -> TexCtx {
        let a = n.any_orthonormal_vector();
        let mut c = TexCtx::point(p, n, DVec2::ZERO, a, n.cross(a));
        c.dpdx = DVec3::new(0.01, 0.002, -0.003);
        c.dpdy = DVec3::new(-0.002, 0.01, 0.004);
        c
    }

    /// The analytic derivatives of `st` match finite differences of `map`
    /// along dpdx, dpdy, dpdu, dpdv (away from seams).
    fn check_derivatives(m: Mapping, p: DVec3, n: DVec3) {
        let c = ctx_at(p, n);
        let tc = m.map(&c);
        let h = 1e-6;
        for (w, d) in [
            (c.dpdx, tc.dstdx),
            (c.dpdy, tc.dstdy),
            (c.dpdu, tc.dstdu),
            (c.dpdv, tc.dstdv),
        ] {
            let mut a = c;
            a.p += w * h;
            let mut b = c;
            b.p -= w * h;
            let fd = (m.map(&a).st - m.map(&b).st) / (2.0 * h);
            assert!(
                (fd - d).length() < 1e-6 * (1.0 + fd.length()),
                "{} at {p}: {d} vs fd {fd}",
                m.name()
            );
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let m = DAffine3::from_scale(DVec3::new(2.0, 3.0, 1.5));
        let ps = [
            DVec3::new(0.3, 0.4, 0.5),
            DVec3::new(-0.7, 0.1, 0.2),
            DVec3::new(0.2, -0.6, -0.3),
        ];
        for p in ps {
            let n = p.normalize();
            check_derivatives(
                Mapping::new(MappingKind::Planar)
                    .with_transform(m)
                    .with_st(DVec2::new(2.0, 0.5), DVec2::ONE),
                p,
                n,
            );
            check_derivatives(
                Mapping::new(MappingKind::Cylindrical).with_transform(m),
                p,
                n,
            );
            check_derivatives(Mapping::new(MappingKind::Spherical).with_transform(m), p, n);
            check_derivatives(Mapping::new(MappingKind::Box).with_transform(m), p, n);
        }
    }

    #[test]
    fn known_answers() {
        let c = ctx_at(DVec3::new(0.0, 0.0, 1.0), DVec3::Z);
        // Cylindrical/spherical: the front (+z) is s = 1/2; the equator t = 1/2.
        let cyl = Mapping::new(MappingKind::Cylindrical).map(&c);
        assert!((cyl.st - DVec2::new(0.5, 0.0)).length() < 1e-12);
        let sph = Mapping::new(MappingKind::Spherical).map(&c);
        assert!((sph.st - DVec2::new(0.5, 0.5)).length() < 1e-12);
        // North pole: t = 0 (image top), no NaN in the derivatives.
        let pole = Mapping::new(MappingKind::Spherical).map(&ctx_at(DVec3::Y, DVec3::Y));
        assert!(pole.st.y.abs() < 1e-12 && pole.dstdx.is_finite());
        // +x is a quarter turn to the right of +z: s = 3/4.
        let east = Mapping::new(MappingKind::Cylindrical).map(&ctx_at(DVec3::X, DVec3::X));
        assert!((east.st.x - 0.75).abs() < 1e-12);
        // Box: the +z face of a unit cube maps [-1/2, 1/2]^2 to [0, 1]^2 with
        // t downward.
        let b = Mapping::new(MappingKind::Box);
        let top_left = b.map(&ctx_at(DVec3::new(-0.5, 0.5, 0.5), DVec3::Z)).st;
        assert!((top_left - DVec2::ZERO).length() < 1e-12, "{top_left}");
        let top_face = b.map(&ctx_at(DVec3::new(0.5, 0.5, 0.5), DVec3::Y)).st;
        assert!(
            (top_face - DVec2::new(1.0, 1.0)).length() < 1e-12,
            "{top_face}"
        );
        // uv: v flips to t.
        let mut u = c;
        u.uv = DVec2::new(0.25, 0.75);
        let uv = Mapping::UV
            .with_st(DVec2::new(2.0, 4.0), DVec2::ZERO)
            .map(&u);
        assert_eq!(uv.st, DVec2::new(0.5, 1.0));
        assert_eq!(uv.dstdv, DVec2::new(0.0, -4.0));
    }

    #[test]
    fn cylindrical_footprint_is_continuous_across_the_seam() {
        let m = Mapping::new(MappingKind::Cylindrical);
        let a = m.map(&ctx_at(DVec3::new(1e-9, 0.0, -1.0), DVec3::NEG_Z));
        let b = m.map(&ctx_at(DVec3::new(-1e-9, 0.0, -1.0), DVec3::NEG_Z));
        // s jumps from ~1 to ~0, but the derivatives agree.
        assert!((a.st.x - b.st.x).abs() > 0.99);
        assert!((a.dstdx - b.dstdx).length() < 1e-6);
    }
}
