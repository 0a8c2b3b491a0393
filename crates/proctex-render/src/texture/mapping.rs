//! Inverse mapping functions `[x, y, z] -> [s, t]` (lecture 2) with their
//! derivatives, as the renderer uses them: the core's
//! [`proctex::mapping`] projections, placed on objects in the renderer's
//! frame.
//!
//! Every mapping first moves the object-space point into texture space with
//! its own `texture_from_object` transform (position, scale and orient the
//! texture on the object), then projects. Image convention: `t` grows
//! *downward* in an image (row 0 on top), so each projection is oriented to
//! show an image upright and unmirrored when seen from outside, with
//! objects standing on the `y = 0` floor (y up, the camera in front on +z):
//!
//! | mapping | `s` | `t` | seam / singularity |
//! |---|---|---|---|
//! | `uv` | `u` | `1 - v` | the shape's own |
//! | `planar` (`z` = 0 plane) | `x` | `-y` | none |
//! | `cylindrical` (axis `y`) | `atan2(x, z) / 2 pi + 1/2` | `-y` | `s` jumps 1 -> 0 at `-z` |
//! | `spherical` (poles on `y`) | as cylindrical | `acos(y / r) / pi` | seam at `-z`, poles |
//! | `box` | per face by the dominant normal axis, planar, `+ 1/2` | | face edges |
//!
//! # Frame convention
//! The core's mappings put the pole of the cylinder and sphere on texture
//! z (z up) and the front face of the box on -y. The renderer is y-up with
//! the camera on +z, so each [`Mapping`] composes its `texture_from_object`
//! with a fixed *core-from-renderer* frame `F` (`q = F p`) and calls the
//! core mapping at `q`:
//!
//! | mapping | core mapping | `F` (`q` from renderer texture point `p`) |
//! |---|---|---|
//! | `planar` | [`Planar`] with `s = +x`, `t = -y` | identity |
//! | `cylindrical` | [`Cylindrical`] (unit cylinder, `v = (1 - z) / 2`) | `q = (-p.z, -p.x, 2 p.y + 1)` |
//! | `spherical` | [`Spherical`] | `q = (-p.z, -p.x, p.y)` (a rotation) |
//! | `box` | [`BoxMapping`] (cube `[-1, 1]^3`) | `q = 2 (p.x, -p.z, p.y)` |
//!
//! These reproduce the table above exactly (the `F` rotations put the
//! core's `u = 0` seam on the renderer's `-z` and the core's -y box face on
//! the renderer's front; the factors 2 keep the renderer's units: a unit
//! box face and a unit of height per texture repeat). Derivatives come from
//! the core's analytic gradients `du/dp`, `dv/dp`, not by differencing
//! `s`, so footprints stay small and continuous across the cylindrical and
//! spherical seams.

use super::{TexCoord2, TexCtx};
use glam::{DAffine3, DMat3, DVec2, DVec3};
use proctex::mapping::{BoxMapping, Cylindrical, Mapping as _, Planar, Spherical};
use std::sync::Arc;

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

    /// The fixed core-from-renderer frame `F` of this projection (see the
    /// module docs); identity for `uv` and `planar`.
    #[must_use]
    pub fn core_frame(self) -> DAffine3 {
        match self {
            MappingKind::Uv | MappingKind::Planar => DAffine3::IDENTITY,
            MappingKind::Cylindrical => DAffine3::from_mat3_translation(
                DMat3::from_cols(DVec3::NEG_Y, DVec3::new(0.0, 0.0, 2.0), DVec3::NEG_X),
                DVec3::Z,
            ),
            MappingKind::Spherical => {
                DAffine3::from_mat3(DMat3::from_cols(DVec3::NEG_Y, DVec3::Z, DVec3::NEG_X))
            }
            MappingKind::Box => DAffine3::from_mat3(DMat3::from_cols(
                DVec3::new(2.0, 0.0, 0.0),
                DVec3::new(0.0, 0.0, 2.0),
                DVec3::new(0.0, -2.0, 0.0),
            )),
        }
    }
}

/// The core mapping a [`Mapping`] evaluates, with its transform (the frame
/// times the placement) and derived matrices computed once.
#[derive(Clone, Debug, PartialEq)]
enum Core {
    Uv,
    Planar(Planar),
    Cylindrical(Cylindrical),
    Spherical(Spherical),
    Box(BoxMapping),
}

impl Core {
    fn new(kind: MappingKind, texture_from_object: DAffine3) -> Core {
        let m = kind.core_frame() * texture_from_object;
        match kind {
            MappingKind::Uv => Core::Uv,
            MappingKind::Planar => {
                Core::Planar(Planar::new(DVec3::X, DVec3::NEG_Y).with_transform(m))
            }
            MappingKind::Cylindrical => Core::Cylindrical(Cylindrical::with_transform(m)),
            MappingKind::Spherical => Core::Spherical(Spherical::with_transform(m)),
            MappingKind::Box => Core::Box(BoxMapping::with_transform(m)),
        }
    }
}

/// How surface points find their texture coordinates: a projection, the
/// placement of texture space on the object, and a final scale and offset
/// of `st` (`st = projection(texture_from_object * p) * scale + offset`).
#[derive(Clone, Debug, PartialEq)]
pub struct Mapping {
    kind: MappingKind,
    /// Multiplies `st` (repeats of the texture).
    pub scale: DVec2,
    /// Added to `st` after scaling.
    pub offset: DVec2,
    /// `None` for `uv`; shared, as it is large (matrices and inverses).
    core: Option<Arc<(DAffine3, Core)>>,
}

impl Mapping {
    /// The `uv` mapping with unit scale.
    pub const UV: Mapping = Mapping {
        kind: MappingKind::Uv,
        scale: DVec2::ONE,
        offset: DVec2::ZERO,
        core: None,
    };

    /// A mapping of `kind` with identity placement, unit scale, no offset.
    #[must_use]
    pub fn new(kind: MappingKind) -> Self {
        Mapping {
            kind,
            ..Mapping::UV
        }
        .with_transform(DAffine3::IDENTITY)
    }

    /// This mapping with another `st` scale and offset.
    #[must_use]
    pub fn with_st(mut self, scale: DVec2, offset: DVec2) -> Self {
        self.scale = scale;
        self.offset = offset;
        self
    }

    /// This mapping with another placement (object space to texture
    /// space; ignored by [`MappingKind::Uv`]).
    #[must_use]
    pub fn with_transform(mut self, texture_from_object: DAffine3) -> Self {
        self.core = (self.kind != MappingKind::Uv).then(|| {
            Arc::new((
                texture_from_object,
                Core::new(self.kind, texture_from_object),
            ))
        });
        self
    }

    /// The projection.
    #[must_use]
    pub fn kind(&self) -> MappingKind {
        self.kind
    }

    /// Object space to texture space (before the core frame).
    #[must_use]
    pub fn texture_from_object(&self) -> DAffine3 {
        self.core.as_ref().map_or(DAffine3::IDENTITY, |c| c.0)
    }

    /// The mapping's name as used in scene files.
    #[must_use]
    pub fn name(&self) -> &'static str {
        self.kind.name()
    }

    /// Texture coordinates of a shading point with their derivatives.
    /// Non-finite components of the point count as 0 (as in
    /// [`proctex::mapping`]); a non-finite `uv` gives a non-finite `st`
    /// (callers' textures define what NaN coordinates sample to).
    #[must_use]
    pub fn map(&self, ctx: &TexCtx) -> TexCoord2 {
        let k = self.scale;
        let core = self.core.as_ref().map_or(&Core::Uv, |c| &c.1);
        let tc = match core {
            Core::Uv => {
                let st = DVec2::new(ctx.uv.x, 1.0 - ctx.uv.y);
                let dstdu = DVec2::new(1.0, 0.0);
                let dstdv = DVec2::new(0.0, -1.0);
                let tc = TexCoord2 {
                    st,
                    dstdx: dstdu * ctx.duvdx.x + dstdv * ctx.duvdx.y,
                    dstdy: dstdu * ctx.duvdy.x + dstdv * ctx.duvdy.y,
                    dstdu,
                    dstdv,
                };
                return TexCoord2 {
                    st: tc.st * k + self.offset,
                    dstdx: tc.dstdx * k,
                    dstdy: tc.dstdy * k,
                    dstdu: tc.dstdu * k,
                    dstdv: tc.dstdv * k,
                };
            }
            Core::Planar(m) => m.map(ctx.p, ctx.n),
            Core::Cylindrical(m) => m.map(ctx.p, ctx.n),
            Core::Spherical(m) => m.map(ctx.p, ctx.n),
            Core::Box(m) => m.map(ctx.p, ctx.n),
        };
        // d(st)/dw for an object-space vector w, by the core's chain rule.
        let d = |w: DVec3| tc.along(w) * k;
        TexCoord2 {
            st: tc.uv * k + self.offset,
            dstdx: d(ctx.dpdx),
            dstdy: d(ctx.dpdy),
            dstdu: d(ctx.dpdu),
            dstdv: d(ctx.dpdv),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::EulerRot;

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

    /// The renderer's documented projections, written out directly.
    fn reference(kind: MappingKind, p: DVec3, n: DVec3) -> DVec2 {
        let lon = p.x.atan2(p.z) / std::f64::consts::TAU + 0.5;
        match kind {
            MappingKind::Uv => unreachable!(),
            MappingKind::Planar => DVec2::new(p.x, -p.y),
            MappingKind::Cylindrical => DVec2::new(lon, -p.y),
            MappingKind::Spherical => {
                DVec2::new(lon, (p.y / p.length()).acos() / std::f64::consts::PI)
            }
            MappingKind::Box => {
                let a = n.abs();
                let (s, t) = if a.x >= a.y && a.x >= a.z {
                    (-p.z * n.x.signum(), -p.y)
                } else if a.y >= a.z {
                    (p.x, p.z * n.y.signum())
                } else {
                    (p.x * n.z.signum(), -p.y)
                };
                DVec2::new(s + 0.5, t + 0.5)
            }
        }
    }

    #[test]
    fn core_frames_reproduce_the_documented_projections() {
        let place = DAffine3::from_scale_rotation_translation(
            DVec3::new(1.3, 0.7, 1.1),
            glam::DQuat::from_euler(EulerRot::XYZ, 0.4, -0.2, 0.9),
            DVec3::new(0.1, -0.3, 0.2),
        );
        for kind in &MappingKind::ALL[1..] {
            let m = Mapping::new(*kind).with_transform(place);
            for i in 0..50 {
                let f = |a: f64| ((i as f64 + 1.0) * a).fract() * 2.0 - 1.0;
                let p = DVec3::new(f(0.618_034), f(0.754_877_7), f(0.569_840_3));
                let n = DVec3::new(f(0.31), f(0.47), f(0.83) + 0.1).normalize();
                let got = m.map(&ctx_at(p, n)).st;
                let q = place.transform_point3(p);
                let qn = place.matrix3.inverse().transpose() * n;
                let want = reference(*kind, q, qn);
                // s is defined modulo 1 at the seam.
                let mut ds = (got.x - want.x).abs();
                ds = ds.min((ds - 1.0).abs());
                assert!(
                    ds < 1e-9 && (got.y - want.y).abs() < 1e-9,
                    "{} at {p}: {got} vs {want}",
                    kind.name()
                );
            }
        }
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
