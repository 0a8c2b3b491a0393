//! Whitted-style shading: direct light from every light with a hard shadow
//! ray, Blinn-Phong reflection (see [`crate::material`]), one optional level
//! of mirror reflection, and fog ray-marched along every camera and mirror
//! ray.
//!
//! Shadow and reflection rays start a small distance off the surface along
//! the geometric normal, on the side they leave towards (`1e-6` relative to
//! the point's magnitude): no self-intersection "acne", no light leaking.

use crate::geom::{Ray, RayDiff};
use crate::material::Evaluated;
use crate::scene::{Fog, Scene, SceneHit};
use crate::texture::TexCtx;
use glam::{DVec2, DVec3, Vec3};

/// Mirror reflection depth limit (one level, as the renderer promises).
const MAX_DEPTH: u32 = 1;

/// Radiance along a camera or mirror ray. `jitter` in `[0, 1)` offsets the
/// fog's ray-marching steps (per sample, deterministic).
pub(crate) fn radiance(scene: &Scene, rd: &RayDiff, depth: u32, jitter: f64) -> Vec3 {
    let hit = scene.intersect(&rd.ray, 0.0, f64::INFINITY);
    let (l, t_hit) = match hit {
        Some(h) => (shade(scene, rd, &h, depth, jitter), h.local.t),
        None => (scene.background.eval(rd.ray.dir.normalize()), f64::INFINITY),
    };
    match &scene.fog {
        Some(f) => apply_fog(f, &rd.ray, t_hit, l, jitter),
        None => l,
    }
}

fn offset_eps(p: DVec3) -> f64 {
    1e-6 * (1.0 + p.abs().max_element())
}

/// Where the differential ray meets the tangent plane at `p` (normal `n`),
/// relative to `p`; zero when parallel.
fn differential(r: &Ray, p: DVec3, n: DVec3) -> DVec3 {
    let denom = n.dot(r.dir);
    if denom.abs() < 1e-12 {
        return DVec3::ZERO;
    }
    let t = n.dot(p - r.origin) / denom;
    if !(t.is_finite() && t > 0.0) {
        return DVec3::ZERO;
    }
    r.at(t) - p
}

/// Least-squares `(du, dv)` with `dpdu du + dpdv dv = dp`.
fn solve_uv(dpdu: DVec3, dpdv: DVec3, dp: DVec3) -> DVec2 {
    let (a, b, c) = (dpdu.dot(dpdu), dpdu.dot(dpdv), dpdv.dot(dpdv));
    let det = a * c - b * b;
    if !(det.abs() > 1e-300) {
        return DVec2::ZERO;
    }
    let (r1, r2) = (dpdu.dot(dp), dpdv.dot(dp));
    let d = DVec2::new((c * r1 - b * r2) / det, (a * r2 - b * r1) / det);
    if d.is_finite() {
        d
    } else {
        DVec2::ZERO
    }
}

fn reflect(d: DVec3, n: DVec3) -> DVec3 {
    d - n * (2.0 * d.dot(n))
}

/// The geometry of a hit that shading needs besides its material: the world
/// point and geometric normal, the footprint's world offsets, and what the
/// textures see.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prepared {
    p: DVec3,
    ng: DVec3,
    dpdx_w: DVec3,
    dpdy_w: DVec3,
    /// The texture context of the hit (object space).
    pub ctx: TexCtx,
}

/// The [`Prepared`] geometry of `hit` on the ray `rd`.
pub(crate) fn prepare(scene: &Scene, rd: &RayDiff, hit: &SceneHit) -> Prepared {
    let obj = &scene.objects[hit.object];
    let tr = &obj.transform;
    let lh = &hit.local;
    let p = tr.point_to_world(lh.p);
    let ng = tr.normal_to_world(lh.ng);
    // Footprint on the tangent plane, then in object space and in (u, v).
    let dpdx_w = differential(&rd.rx, p, ng);
    let dpdy_w = differential(&rd.ry, p, ng);
    let dpdx = tr.vector_to_object(dpdx_w);
    let dpdy = tr.vector_to_object(dpdy_w);
    let ctx = TexCtx {
        p: lh.p,
        n: lh.ng,
        uv: lh.uv,
        dpdu: lh.dpdu,
        dpdv: lh.dpdv,
        dpdx,
        dpdy,
        duvdx: solve_uv(lh.dpdu, lh.dpdv, dpdx),
        duvdy: solve_uv(lh.dpdu, lh.dpdv, dpdy),
    };
    Prepared {
        p,
        ng,
        dpdx_w,
        dpdy_w,
        ctx,
    }
}

fn shade(scene: &Scene, rd: &RayDiff, hit: &SceneHit, depth: u32, jitter: f64) -> Vec3 {
    let prep = prepare(scene, rd, hit);
    let m = scene.objects[hit.object]
        .material
        .eval(&prep.ctx, hit.local.ns);
    shade_with(scene, rd, hit, &prep, &m, depth, jitter)
}

/// Radiance of a camera sample from its hit (or miss) and, for a hit, its
/// prepared geometry and evaluated material: [`radiance`] with the
/// material evaluated elsewhere (the image loop batches a row's hits).
pub(crate) fn radiance_with(
    scene: &Scene,
    rd: &RayDiff,
    hit: Option<(&SceneHit, &Prepared, &Evaluated)>,
    jitter: f64,
) -> Vec3 {
    let (l, t_hit) = match hit {
        Some((h, prep, m)) => (shade_with(scene, rd, h, prep, m, 0, jitter), h.local.t),
        None => (scene.background.eval(rd.ray.dir.normalize()), f64::INFINITY),
    };
    match &scene.fog {
        Some(f) => apply_fog(f, &rd.ray, t_hit, l, jitter),
        None => l,
    }
}

/// Direct light, shadows and the mirror bounce at a prepared hit with its
/// evaluated material `m`.
fn shade_with(
    scene: &Scene,
    rd: &RayDiff,
    hit: &SceneHit,
    prep: &Prepared,
    m: &Evaluated,
    depth: u32,
    jitter: f64,
) -> Vec3 {
    let obj = &scene.objects[hit.object];
    let tr = &obj.transform;
    let Prepared {
        p,
        mut ng,
        dpdx_w,
        dpdy_w,
        ..
    } = *prep;
    let mut n = tr.normal_to_world(m.normal);
    let dir = rd.ray.dir.normalize();
    let wo = -dir;
    // Two-sided: shade the side the ray came from.
    if ng.dot(wo) < 0.0 {
        ng = -ng;
        n = -n;
    }
    // A strongly bumped normal may tip away from the viewer: pull it back
    // just over the horizon instead of shading black.
    let nv = n.dot(wo);
    if nv < 1e-3 {
        n = (n + wo * (1e-3 - nv)).normalize();
    }
    let eps = offset_eps(p);
    let origin = p + ng * eps;
    let c = m.color;
    let mut l =
        scene.ambient * c * (m.kd * obj.material.ambient * m.ao) + c * obj.material.emission;
    for light in &scene.lights {
        let inc = light.incident(p);
        if ng.dot(inc.wi) <= 0.0 {
            continue;
        }
        let ndl = n.dot(inc.wi);
        if ndl <= 0.0 {
            continue;
        }
        let t_max = if inc.distance.is_finite() {
            (inc.distance - eps).max(0.0)
        } else {
            f64::INFINITY
        };
        if scene.occluded(&Ray::new(origin, inc.wi), t_max) {
            continue;
        }
        let h = (inc.wi + wo).normalize_or_zero();
        let spec = if m.ks > 0.0 {
            m.ks * (n.dot(h).max(0.0) as f32).powf(m.shininess)
        } else {
            0.0
        };
        l += inc.irradiance * (c * (m.kd * ndl as f32) + Vec3::splat(spec));
    }
    if m.mirror > 0.0 && depth < MAX_DEPTH {
        let mut r = reflect(dir, n);
        if r.dot(ng) <= 0.0 {
            r = reflect(dir, ng);
        }
        let refl = RayDiff {
            ray: Ray::new(origin, r),
            rx: Ray::new(origin + dpdx_w, reflect(rd.rx.dir.normalize(), n)),
            ry: Ray::new(origin + dpdy_w, reflect(rd.ry.dir.normalize(), n)),
        };
        l += radiance(scene, &refl, depth + 1, jitter) * m.mirror;
    }
    l
}

/// Attenuates `l` (the radiance arriving from distance `t_hit`) through the
/// fog and adds the light the fog scatters towards the eye: `steps` equal
/// segments of the ray's part inside the region, each sampled once at a
/// jittered position (emission-absorption model).
pub(crate) fn apply_fog(f: &Fog, ray: &Ray, t_hit: f64, l: Vec3, jitter: f64) -> Vec3 {
    let len = ray.dir.length();
    let Some((t0, t1)) = f.region.hit(ray.origin, ray.dir.recip(), t_hit) else {
        return l;
    };
    if !(t1 > t0) || f.steps == 0 {
        return l;
    }
    let steps = f.steps.min(1024);
    let dt = (t1 - t0) / steps as f64;
    let mut transmittance = 1.0f32;
    let mut scattered = Vec3::ZERO;
    for i in 0..steps {
        let t = t0 + (i as f64 + jitter) * dt;
        let q = f.texture_from_world.transform_point3(ray.at(t));
        let d = f.density.sample64(q);
        let d = if d.is_finite() { d.max(0.0) } else { 0.0 };
        let a = (-(f.sigma * d) * (dt * len) as f32).exp();
        scattered += f.color * (transmittance * (1.0 - a));
        transmittance *= a;
        if transmittance < 1e-4 {
            break;
        }
    }
    scattered + l * transmittance
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uv_solve_recovers_known_steps() {
        let dpdu = DVec3::new(2.0, 0.0, 0.0);
        let dpdv = DVec3::new(0.5, 3.0, 0.0);
        let d = solve_uv(dpdu, dpdv, dpdu * 0.25 + dpdv * -0.5);
        assert!((d - DVec2::new(0.25, -0.5)).length() < 1e-12);
        assert_eq!(solve_uv(DVec3::X, DVec3::X, DVec3::Y), DVec2::ZERO);
    }

    #[test]
    fn differential_meets_the_tangent_plane() {
        let r = Ray::new(DVec3::new(0.0, 1.0, 0.0), DVec3::new(1.0, -1.0, 0.0));
        let d = differential(&r, DVec3::ZERO, DVec3::Y);
        assert!((d - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-12);
        let parallel = Ray::new(DVec3::Y, DVec3::X);
        assert_eq!(differential(&parallel, DVec3::ZERO, DVec3::Y), DVec3::ZERO);
    }
}
