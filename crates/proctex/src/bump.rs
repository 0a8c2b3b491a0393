//! Bump mapping: Blinn's normal perturbation and tangent-space normal maps
//! (lecture 7, "normal modulation").
//!
//! A bump texture `B(u, v)` is a local displacement of the surface along its
//! unit normal (`+` out of the body, `-` into it):
//!
//! ```text
//! P'(u, v) = P(u, v) + B(u, v) N / |N|,   U = dP/du, V = dP/dv, N = U x V
//! ```
//!
//! Blinn (1978) approximates the displaced surface's normal without moving
//! any geometry, dropping the terms with `B` itself (which are small when the
//! displacement is small against the curvature radius):
//!
//! ```text
//! N' ~= N + (Bu (N x V) - Bv (N x U)) / |N|,   Bu = dB/du, Bv = dB/dv
//! ```
//!
//! The result is *not* normalised: its length is `|N|` scaled, and its
//! direction is what shading needs. On the plane `P = (u, v, 0)` with
//! `B = u` it gives exactly `(-1, 0, 1)`.
//!
//! A *normal map* stores the perturbed unit normal directly, in the tangent
//! frame (tangent along `dP/du`, bitangent completing a frame with the
//! normal, normal = `z`), usually encoded as RGB `n * 0.5 + 0.5`.
//! [`apply_normal_map`] turns such a value into a world-space normal.
//!
//! All vectors are `f64` ([`DVec3`]) since the geometry that feeds them is.

use glam::{DVec3, Vec2, Vec3};

/// Blinn's perturbed normal from the surface tangents and the height
/// derivatives: `N' = N + (bu (N x V) - bv (N x U)) / |N|` with `N = U x V`.
///
/// `dpdu`, `dpdv` are the tangents `U = dP/du`, `V = dP/dv` (any length, in
/// the same space as the result); `bu`, `bv` are `dB/du`, `dB/dv` in length
/// units of that space per unit of `u`, `v`. The result is unnormalised and
/// points to the side of `U x V`.
///
/// Degenerate tangents (`|U x V| = 0`, NaN) return `U x V` unchanged (zero
/// or NaN), so callers should check the shape's tangents first.
///
/// See also [`blinn_normal_with`] for a shading normal that differs from
/// `U x V` (smooth-shaded meshes).
#[must_use]
pub fn blinn_normal(dpdu: DVec3, dpdv: DVec3, bu: f64, bv: f64) -> DVec3 {
    blinn_normal_with(dpdu.cross(dpdv), dpdu, dpdv, bu, bv)
}

/// Blinn's formula with an explicit unperturbed normal `n` (for instance an
/// interpolated shading normal, or the geometric normal turned to face the
/// viewer): `N' = n + s (bu (n x V) - bv (n x U)) / |n|`, where
/// `s = sign(n . (U x V))`.
///
/// The height `B` displaces along `n`, whichever side of `U x V` it is on;
/// the sign `s` keeps bumps raised (not inverted) when `n` points against
/// `U x V`. With `n = U x V` this is [`blinn_normal`]. A zero or non-finite
/// `n` is returned as is.
#[must_use]
pub fn blinn_normal_with(n: DVec3, dpdu: DVec3, dpdv: DVec3, bu: f64, bv: f64) -> DVec3 {
    let len = n.length();
    if len == 0.0 || !len.is_finite() {
        return n;
    }
    let s = if n.dot(dpdu.cross(dpdv)) < 0.0 {
        -1.0
    } else {
        1.0
    };
    n + (n.cross(dpdv) * bu - n.cross(dpdu) * bv) * (s / len)
}

/// The exact normal of the displaced surface `P + B n` (unit `n`) given the
/// derivatives of the unit normal `dn/du`, `dn/dv` as well: the cross product
/// `(U + Bu n + B dn/du) x (V + Bv n + B dn/dv)`.
///
/// Blinn's formula is this with the `B dn/d*` terms dropped; the difference
/// is of order `|B| / curvature radius`. Used as the reference in tests and
/// available for large displacements on curved shapes.
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn displaced_normal(
    dpdu: DVec3,
    dpdv: DVec3,
    dndu: DVec3,
    dndv: DVec3,
    b: f64,
    bu: f64,
    bv: f64,
) -> DVec3 {
    let n = dpdu.cross(dpdv).normalize_or_zero();
    (dpdu + n * bu + dndu * b).cross(dpdv + n * bv + dndv * b)
}

/// Applies a tangent-space normal `t = (x, y, z)` (z along the normal) to a
/// surface with unit shading normal `n` and tangent `dpdu`; `dpdv` only gives
/// the handedness (the bitangent points to the side of `dpdv`).
///
/// The tangent is `dpdu` made orthogonal to `n` (Gram-Schmidt); if `dpdu` is
/// parallel to `n` or zero, any tangent orthogonal to `n` is used. Returns a
/// unit vector; a zero or non-finite `t` returns `n`.
///
/// See also [`decode_normal_rgb`] for the usual RGB encoding.
#[must_use]
pub fn apply_normal_map(n: DVec3, dpdu: DVec3, dpdv: DVec3, t: DVec3) -> DVec3 {
    let n = n.normalize_or_zero();
    if n == DVec3::ZERO {
        return n;
    }
    let t_len = t.length();
    if t_len == 0.0 || !t_len.is_finite() {
        return n;
    }
    let mut tan = (dpdu - n * n.dot(dpdu)).normalize_or_zero();
    if tan == DVec3::ZERO {
        tan = n.any_orthonormal_vector();
    }
    let mut bit = n.cross(tan);
    if bit.dot(dpdv) < 0.0 {
        bit = -bit;
    }
    (tan * t.x + bit * t.y + n * t.z).normalize()
}

/// Decodes a normal-map texel `rgb` in `[0, 1]^3` (linear, i.e. read as data,
/// not sRGB) to a tangent-space unit vector: `normalize(rgb * 2 - 1)`.
/// The flat texel `(0.5, 0.5, 1)` decodes to `(0, 0, 1)`; a zero result
/// (texel `(0.5, 0.5, 0.5)`) decodes to `(0, 0, 1)` as well.
#[must_use]
pub fn decode_normal_rgb(rgb: DVec3) -> DVec3 {
    let v = rgb * 2.0 - DVec3::ONE;
    let v = v.normalize_or_zero();
    if v == DVec3::ZERO {
        DVec3::Z
    } else {
        v
    }
}

/// Encodes the tangent-space normal of a height field with image-plane
/// gradient `grad = (dh/dx, dh/dy)` (x right, y down the image, domain
/// units) as a normal-map texel: `n = normalize(-strength dh/dx, s_y
/// strength dh/dy, 1)`, stored as `0.5 n + 0.5` (linear data, the inverse
/// of [`decode_normal_rgb`]). `green_up` selects OpenGL's `+Y` (`s_y = 1`)
/// over DirectX's `-Y` (`s_y = -1`). A non-finite normal encodes as flat
/// `(0.5, 0.5, 1)`.
#[must_use]
#[inline]
pub fn encode_normal_rgb(grad: Vec2, strength: f32, green_up: bool) -> Vec3 {
    let sy = if green_up { 1.0 } else { -1.0 };
    let n = Vec3::new(-strength * grad.x, sy * strength * grad.y, 1.0);
    let n = if n.is_finite() {
        n.normalize_or(Vec3::Z)
    } else {
        Vec3::Z
    };
    n * 0.5 + Vec3::splat(0.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn normal_encoding_is_the_inverse_of_decoding() {
        assert_eq!(
            encode_normal_rgb(Vec2::ZERO, 1.0, true),
            Vec3::new(0.5, 0.5, 1.0)
        );
        assert_eq!(
            encode_normal_rgb(Vec2::splat(f32::NAN), 1.0, true),
            Vec3::new(0.5, 0.5, 1.0)
        );
        for (g, s) in [(Vec2::new(0.3, -0.7), 1.0), (Vec2::new(-2.0, 0.5), 3.0)] {
            let gl = encode_normal_rgb(g, s, true);
            let dx = encode_normal_rgb(g, s, false);
            // DirectX flips green only.
            assert_eq!((gl.x, gl.z), (dx.x, dx.z));
            assert!((gl.y - 0.5 + (dx.y - 0.5)).abs() < 1e-7);
            let n = decode_normal_rgb(gl.as_dvec3());
            let want = DVec3::new(-f64::from(s * g.x), f64::from(s * g.y), 1.0).normalize();
            assert!((n - want).length() < 1e-6, "{n} vs {want}");
        }
    }

    #[test]
    fn plane_with_b_equal_u_gives_minus_one_zero_one() {
        // P = (u, v, 0): U = (1,0,0), V = (0,1,0); B = u: Bu = 1, Bv = 0.
        let n = blinn_normal(DVec3::X, DVec3::Y, 1.0, 0.0);
        assert_eq!(n, DVec3::new(-1.0, 0.0, 1.0));
        // And B = v tilts towards -y.
        let n = blinn_normal(DVec3::X, DVec3::Y, 0.0, 1.0);
        assert_eq!(n, DVec3::new(0.0, -1.0, 1.0));
    }

    #[test]
    fn plane_is_exact_for_any_height_slope() {
        // On a plane Blinn's formula is exact: the displaced surface
        // (u, v, B(u, v)) has normal (-Bu, -Bv, 1).
        for (bu, bv) in [(0.3, -2.0), (5.0, 0.25), (-1.0, -1.0)] {
            let n = blinn_normal(DVec3::X, DVec3::Y, bu, bv);
            assert!((n - DVec3::new(-bu, -bv, 1.0)).length() < 1e-15);
        }
    }

    /// Sphere of radius r: P(u, v) = r (sin th cos ph, sin th sin ph, cos th)
    /// with ph = 2 pi u, th = pi (1 - v), so that U x V points outward.
    fn sphere(u: f64, v: f64, r: f64) -> DVec3 {
        let (ph, th) = (2.0 * PI * u, PI * (1.0 - v));
        DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()) * r
    }

    #[test]
    fn sphere_matches_finite_differenced_displaced_geometry() {
        let r = 0.2;
        let amp = 1e-4;
        let k = 100.0;
        // A bump with large slope (amp * k * 2 pi) but tiny height.
        let b = |u: f64, v: f64| amp * ((k * u * 2.0 * PI).sin() + (k * v * PI).cos());
        let bu = |u: f64, _v: f64| amp * k * 2.0 * PI * (k * u * 2.0 * PI).cos();
        let bv = |_u: f64, v: f64| -amp * k * PI * (k * v * PI).sin();
        let displaced = |u: f64, v: f64| {
            let p = sphere(u, v, r);
            p + p.normalize() * b(u, v)
        };
        let h = 1e-6;
        for &(u, v) in &[(0.1, 0.3), (0.37, 0.5), (0.8, 0.71), (0.55, 0.2)] {
            let dpdu = (sphere(u + h, v, r) - sphere(u - h, v, r)) / (2.0 * h);
            let dpdv = (sphere(u, v + h, r) - sphere(u, v - h, r)) / (2.0 * h);
            let blinn = blinn_normal(dpdu, dpdv, bu(u, v), bv(u, v)).normalize();
            let fu = (displaced(u + h, v) - displaced(u - h, v)) / (2.0 * h);
            let fv = (displaced(u, v + h) - displaced(u, v - h)) / (2.0 * h);
            let reference = fu.cross(fv).normalize();
            // The dropped terms are O(|B| / r) relative to |N|.
            let err = (blinn - reference).length();
            assert!(
                err < 4.0 * amp / r,
                "({u}, {v}): blinn {blinn} vs fd {reference} ({err})"
            );
            // And the bump really tilts the normal (the test can fail).
            let plain = dpdu.cross(dpdv).normalize();
            assert!((blinn - plain).length() > 0.03, "bump too weak to test");
            // The exact formula with dn/du agrees much more closely.
            let n = |u, v| sphere(u, v, r).normalize();
            let dndu = (n(u + h, v) - n(u - h, v)) / (2.0 * h);
            let dndv = (n(u, v + h) - n(u, v - h)) / (2.0 * h);
            let exact =
                displaced_normal(dpdu, dpdv, dndu, dndv, b(u, v), bu(u, v), bv(u, v)).normalize();
            assert!(
                (exact - reference).length() < 1e-6,
                "{exact} vs {reference}"
            );
        }
    }

    #[test]
    fn blinn_points_outward_for_positive_heights() {
        // A bump rising in +u tilts the normal towards -u (away from the
        // rising side), as on the plane.
        let n = blinn_normal(DVec3::X * 2.0, DVec3::Y * 3.0, 0.5, 0.0);
        assert!(n.x < 0.0 && n.z > 0.0);
    }

    #[test]
    fn flipped_normal_keeps_the_bump_raised() {
        // Seen from below (n = -z), a height rising in +u must still tilt
        // the normal towards -u: the flipped surface's own formula.
        let up = blinn_normal_with(DVec3::Z, DVec3::X, DVec3::Y, 1.0, 0.0);
        let down = blinn_normal_with(DVec3::NEG_Z, DVec3::X, DVec3::Y, 1.0, 0.0);
        assert_eq!(up, DVec3::new(-1.0, 0.0, 1.0));
        assert_eq!(down, DVec3::new(-1.0, 0.0, -1.0));
    }

    #[test]
    fn degenerate_tangents_are_returned_unchanged() {
        assert_eq!(blinn_normal(DVec3::ZERO, DVec3::Y, 1.0, 1.0), DVec3::ZERO);
    }

    #[test]
    fn normal_map_flat_texel_keeps_the_normal() {
        let n = DVec3::new(0.0, 1.0, 0.0);
        let t = decode_normal_rgb(DVec3::new(0.5, 0.5, 1.0));
        assert!((t - DVec3::Z).length() < 1e-12);
        let out = apply_normal_map(n, DVec3::X, DVec3::NEG_Z, t);
        assert!((out - n).length() < 1e-12);
    }

    #[test]
    fn normal_map_tilts_along_the_tangent_frame() {
        // Plane z = 0 with U = x, V = y: tangent-space (1, 0, 1)/sqrt2 tilts
        // towards +x, (0, 1, 1)/sqrt2 towards +y (the side of dP/dv).
        let s = 0.5f64.sqrt();
        let a = apply_normal_map(DVec3::Z, DVec3::X, DVec3::Y, DVec3::new(s, 0.0, s));
        assert!((a - DVec3::new(s, 0.0, s)).length() < 1e-12, "{a}");
        let b = apply_normal_map(DVec3::Z, DVec3::X, DVec3::Y, DVec3::new(0.0, s, s));
        assert!((b - DVec3::new(0.0, s, s)).length() < 1e-12, "{b}");
        // Handedness follows dP/dv.
        let c = apply_normal_map(DVec3::Z, DVec3::X, DVec3::NEG_Y, DVec3::new(0.0, s, s));
        assert!((c - DVec3::new(0.0, -s, s)).length() < 1e-12, "{c}");
        // A normal map agrees with Blinn on the plane: B = u has normal
        // (-1, 0, 1)/sqrt2.
        let m = apply_normal_map(DVec3::Z, DVec3::X, DVec3::Y, DVec3::new(-s, 0.0, s));
        let bl = blinn_normal(DVec3::X, DVec3::Y, 1.0, 0.0).normalize();
        assert!((m - bl).length() < 1e-12);
    }

    #[test]
    fn normal_map_survives_degenerate_inputs() {
        let n = apply_normal_map(DVec3::Y, DVec3::Y, DVec3::X, DVec3::new(0.3, 0.2, 0.9));
        assert!((n.length() - 1.0).abs() < 1e-12);
        assert_eq!(
            apply_normal_map(DVec3::Y, DVec3::X, DVec3::Z, DVec3::splat(f64::NAN)),
            DVec3::Y
        );
    }
}
