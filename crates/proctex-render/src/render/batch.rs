//! A pixel group's materials at once: the camera hits of the group's
//! samples grouped by object, each object's material evaluated over its
//! hits as one batch ([`crate::material::Material::eval_batch`]: texture
//! lookups through the fields' point kernels), scattered back in sample
//! order. Every batch path equals its per-point path bit for bit, so the
//! image is the one per-sample shading gives.
use crate::geom::RayDiff;
use crate::integrator::{prepare, Prepared};
use crate::material::Evaluated;
use crate::scene::{Scene, SceneHit};

/// The prepared geometry and evaluated material of each sample's hit
/// (`None` for a miss), in the order of `samples` (camera ray, hit, fog
/// jitter).
pub(super) fn materials(
    scene: &Scene,
    samples: &[(RayDiff, Option<SceneHit>, f64)],
) -> Vec<Option<(Prepared, Evaluated)>> {
    let mut by_object: Vec<Vec<usize>> = vec![Vec::new(); scene.objects.len()];
    for (i, (_, hit, _)) in samples.iter().enumerate() {
        if let Some(h) = hit {
            by_object[h.object].push(i);
        }
    }
    let mut out: Vec<Option<(Prepared, Evaluated)>> = vec![None; samples.len()];
    for (obj, idx) in by_object.iter().enumerate() {
        if idx.is_empty() {
            continue;
        }
        let hit = |i: usize| samples[i].1.as_ref().expect("grouped hits are hits");
        let prep: Vec<Prepared> = idx
            .iter()
            .map(|&i| prepare(scene, &samples[i].0, hit(i)))
            .collect();
        let ctxs: Vec<_> = prep.iter().map(|p| p.ctx).collect();
        let ns: Vec<_> = idx.iter().map(|&i| hit(i).local.ns).collect();
        let m = scene.objects[obj].material.eval_batch(&ctxs, &ns);
        for ((&i, p), m) in idx.iter().zip(prep).zip(m) {
            out[i] = Some((p, m));
        }
    }
    out
}
