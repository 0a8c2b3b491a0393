//! Triangle meshes (from OBJ files via `tobj`, or generated), with optional
//! per-vertex normals and uv, intersected through a [`Bvh`].
//!
//! Per triangle, `(u, v)` is interpolated from the vertex uv (without uv:
//! `(0,0), (1,0), (1,1)` per triangle) and `dP/du`, `dP/dv` solve
//! `P - P2 = dP/du (u - u2) + dP/dv (v - v2)` exactly (pbrt's method); where
//! the uv triangle is degenerate any frame around the normal is used. The
//! geometric normal is `(P1 - P0) x (P2 - P0)` (counter-clockwise front, the
//! OBJ convention), turned to agree with the shading normal when the mesh
//! has normals.

use super::{Bvh, LocalHit};
use crate::geom::{Aabb, Ray};
use glam::{DVec2, DVec3};
use std::f64::consts::{PI, TAU};
use std::path::Path;

/// Why a mesh could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The OBJ file could not be parsed.
    #[error(transparent)]
    Load(#[from] tobj::LoadError),
    /// The OBJ file could not be read: missing, not a regular file, or
    /// larger than [`proctex::input::MESH_CAP`] (the OS cause is kept).
    #[error(transparent)]
    Read(std::io::Error),
    /// The mesh data is inconsistent.
    #[error("{0}")]
    Invalid(String),
}

/// A triangle mesh in object space.
#[derive(Clone, Debug)]
pub struct Mesh {
    positions: Vec<DVec3>,
    normals: Option<Vec<DVec3>>,
    uvs: Option<Vec<DVec2>>,
    /// Triangles in BVH leaf order.
    tris: Vec<[u32; 3]>,
    bvh: Bvh,
}

impl Mesh {
    /// A mesh from vertex arrays and triangles (indices into every array).
    ///
    /// # Errors
    /// [`MeshError::Invalid`] for no triangles, an index out of range, a
    /// normal or uv array of the wrong length, or a non-finite coordinate.
    pub fn try_new(
        positions: Vec<DVec3>,
        normals: Option<Vec<DVec3>>,
        uvs: Option<Vec<DVec2>>,
        tris: Vec<[u32; 3]>,
    ) -> Result<Self, MeshError> {
        let n = positions.len();
        if tris.is_empty() {
            return Err(MeshError::Invalid("mesh has no triangles".into()));
        }
        if let Some(bad) = tris.iter().flatten().find(|&&i| i as usize >= n) {
            return Err(MeshError::Invalid(format!(
                "vertex index {bad} out of range (mesh has {n} vertices)"
            )));
        }
        if normals.as_ref().is_some_and(|v| v.len() != n)
            || uvs.as_ref().is_some_and(|v| v.len() != n)
        {
            return Err(MeshError::Invalid(
                "normal/uv arrays must have one entry per vertex".into(),
            ));
        }
        if !positions.iter().all(|p| p.is_finite())
            || !normals.iter().flatten().all(|p| p.is_finite())
            || !uvs.iter().flatten().all(|p| p.is_finite())
        {
            return Err(MeshError::Invalid(
                "mesh has a NaN or infinite coordinate".into(),
            ));
        }
        let boxes: Vec<Aabb> = tris
            .iter()
            .map(|t| {
                t.iter()
                    .fold(Aabb::EMPTY, |b, &i| b.with_point(positions[i as usize]))
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        let tris = bvh.leaf_order().iter().map(|&i| tris[i as usize]).collect();
        Ok(Mesh {
            positions,
            normals,
            uvs,
            tris,
            bvh,
        })
    }

    /// Loads every model of an OBJ file into one mesh (faces triangulated,
    /// attributes re-indexed per vertex). Normals and uv are used when
    /// present for every vertex. The file is read through
    /// [`proctex::input::read_capped`] (a regular file of at most
    /// [`proctex::input::MESH_CAP`] bytes); `mtllib` files are not read
    /// (materials come from the scene file), so an OBJ naming
    /// `mtllib /dev/zero` costs nothing.
    ///
    /// # Errors
    /// [`MeshError::Read`] if the file cannot be read, [`MeshError::Load`]
    /// if it cannot be parsed; [`MeshError::Invalid`] as in
    /// [`Mesh::try_new`].
    pub fn load_obj(path: &Path) -> Result<Self, MeshError> {
        let bytes = proctex::input::read_capped(path, proctex::input::MESH_CAP, "mesh files")
            .map_err(MeshError::Read)?;
        Mesh::from_obj_bytes(&bytes)
    }

    /// [`Mesh::load_obj`] of an OBJ file's bytes (`mtllib` is not read).
    ///
    /// # Errors
    /// [`MeshError::Load`] if the text cannot be parsed;
    /// [`MeshError::Invalid`] as in [`Mesh::try_new`].
    pub fn from_obj_bytes(bytes: &[u8]) -> Result<Self, MeshError> {
        let opts = tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ignore_points: true,
            ignore_lines: true,
        };
        let no_materials = |_: &Path| -> tobj::MTLLoadResult { Ok(Default::default()) };
        let (models, _materials) = tobj::load_obj_buf(&mut &bytes[..], &opts, no_materials)?;
        let mut positions = Vec::new();
        let mut normals = Vec::new();
        let mut uvs = Vec::new();
        let mut tris = Vec::new();
        let mut all_normals = true;
        let mut all_uvs = true;
        for m in &models {
            let mesh = &m.mesh;
            let base = positions.len() as u32;
            let nv = mesh.positions.len() / 3;
            positions.extend(
                mesh.positions
                    .chunks_exact(3)
                    .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)),
            );
            if mesh.normals.len() == nv * 3 {
                normals.extend(
                    mesh.normals
                        .chunks_exact(3)
                        .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)),
                );
            } else {
                all_normals = false;
            }
            if mesh.texcoords.len() == nv * 2 {
                uvs.extend(
                    mesh.texcoords
                        .chunks_exact(2)
                        .map(|c| DVec2::new(c[0] as f64, c[1] as f64)),
                );
            } else {
                all_uvs = false;
            }
            tris.extend(
                mesh.indices
                    .chunks_exact(3)
                    .map(|c| [base + c[0], base + c[1], base + c[2]]),
            );
        }
        Mesh::try_new(
            positions,
            all_normals.then_some(normals),
            all_uvs.then_some(uvs),
            tris,
        )
    }

    /// A UV sphere of radius 1 with `segments` around and `rings` from pole
    /// to pole (`2 * segments * (rings - 1)` triangles), with normals and the
    /// same uv layout as the analytic [`super::Sphere`]. Used for tests and
    /// the 100k-triangle benchmark.
    ///
    /// # Errors
    /// [`MeshError::Invalid`] if `segments < 3` or `rings < 2`.
    pub fn uv_sphere(segments: u32, rings: u32) -> Result<Self, MeshError> {
        if segments < 3 || rings < 2 {
            return Err(MeshError::Invalid(
                "uv sphere needs segments >= 3 and rings >= 2".into(),
            ));
        }
        let mut positions = Vec::new();
        let mut uvs = Vec::new();
        for j in 0..=rings {
            for i in 0..=segments {
                let uv = DVec2::new(i as f64 / segments as f64, j as f64 / rings as f64);
                let (ph, th) = (TAU * (uv.x - 0.5), PI * uv.y);
                positions.push(DVec3::new(
                    th.sin() * ph.sin(),
                    -th.cos(),
                    th.sin() * ph.cos(),
                ));
                uvs.push(uv);
            }
        }
        let row = segments + 1;
        let mut tris = Vec::new();
        for j in 0..rings {
            for i in 0..segments {
                let a = j * row + i;
                let (b, c, d) = (a + 1, a + row, a + row + 1);
                if j > 0 {
                    tris.push([a, b, d]);
                }
                if j + 1 < rings {
                    tris.push([a, d, c]);
                }
            }
        }
        let normals = positions.clone();
        Mesh::try_new(positions, Some(normals), Some(uvs), tris)
    }

    /// The unit square `[-1/2, 1/2]^2` in the `z = 0` plane facing `+z`, two
    /// triangles, uv `(0, 0)` at the bottom left to `(1, 1)` at the top
    /// right (a finite piece of plane for texture previews).
    ///
    /// # Panics
    /// Never.
    #[must_use]
    pub fn quad() -> Self {
        let positions = vec![
            DVec3::new(-0.5, -0.5, 0.0),
            DVec3::new(0.5, -0.5, 0.0),
            DVec3::new(0.5, 0.5, 0.0),
            DVec3::new(-0.5, 0.5, 0.0),
        ];
        let uvs = vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        Mesh::try_new(
            positions,
            Some(vec![DVec3::Z; 4]),
            Some(uvs),
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .expect("valid quad")
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Object-space bounds.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.bvh.bounds()
    }

    /// Nearest hit in `(t_min, t_max)`.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let mut bary = (0.0, 0.0);
        let (t, slot) = self.bvh.traverse(ray, t_max, |slot, _, t_max| {
            let (t, b1, b2) = self.hit_triangle(slot, ray)?;
            if t > t_min && t < t_max {
                bary = (b1, b2);
                Some(t)
            } else {
                None
            }
        })?;
        // `bary` belongs to the last accepted triangle, which is the nearest.
        Some(self.local_hit(slot, t, bary.0, bary.1))
    }

    /// Möller-Trumbore: `(t, b1, b2)` for a hit anywhere on the ray's line.
    fn hit_triangle(&self, slot: usize, ray: &Ray) -> Option<(f64, f64, f64)> {
        let [i0, i1, i2] = self.tris[slot];
        let p0 = self.positions[i0 as usize];
        let e1 = self.positions[i1 as usize] - p0;
        let e2 = self.positions[i2 as usize] - p0;
        let pv = ray.dir.cross(e2);
        let det = e1.dot(pv);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv = 1.0 / det;
        let tv = ray.origin - p0;
        let b1 = tv.dot(pv) * inv;
        if !(0.0..=1.0).contains(&b1) {
            return None;
        }
        let qv = tv.cross(e1);
        let b2 = ray.dir.dot(qv) * inv;
        if b2 < 0.0 || b1 + b2 > 1.0 {
            return None;
        }
        Some((e2.dot(qv) * inv, b1, b2))
    }

    fn local_hit(&self, slot: usize, t: f64, b1: f64, b2: f64) -> LocalHit {
        let [i0, i1, i2] = self.tris[slot].map(|i| i as usize);
        let b0 = 1.0 - b1 - b2;
        let (p0, p1, p2) = (self.positions[i0], self.positions[i1], self.positions[i2]);
        let p = p0 * b0 + p1 * b1 + p2 * b2;
        let (uv0, uv1, uv2) = match &self.uvs {
            Some(uv) => (uv[i0], uv[i1], uv[i2]),
            None => (DVec2::ZERO, DVec2::X, DVec2::ONE),
        };
        let uv = uv0 * b0 + uv1 * b1 + uv2 * b2;
        let mut ng = (p1 - p0).cross(p2 - p0).normalize_or_zero();
        let ns = match &self.normals {
            Some(n) => {
                let s = (n[i0] * b0 + n[i1] * b1 + n[i2] * b2).normalize_or_zero();
                if s == DVec3::ZERO {
                    ng
                } else {
                    if s.dot(ng) < 0.0 {
                        ng = -ng;
                    }
                    s
                }
            }
            None => ng,
        };
        let (d02, d12) = (uv0 - uv2, uv1 - uv2);
        let (dp02, dp12) = (p0 - p2, p1 - p2);
        let det = d02.x * d12.y - d02.y * d12.x;
        let (dpdu, dpdv) = if det.abs() > 1e-14 {
            let inv = 1.0 / det;
            (
                (dp02 * d12.y - dp12 * d02.y) * inv,
                (dp12 * d02.x - dp02 * d12.x) * inv,
            )
        } else {
            let a = ng.any_orthonormal_vector();
            (a, ng.cross(a))
        };
        LocalHit {
            t,
            p,
            ng,
            ns,
            uv,
            dpdu,
            dpdv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::super::Shape;
    use super::*;
    use std::sync::Arc;

    fn tri() -> Mesh {
        Mesh::try_new(
            vec![
                DVec3::ZERO,
                DVec3::new(2.0, 0.0, 0.0),
                DVec3::new(0.0, 3.0, 0.0),
            ],
            None,
            Some(vec![DVec2::ZERO, DVec2::X, DVec2::Y]),
            vec![[0, 1, 2]],
        )
        .unwrap()
    }

    #[test]
    fn triangle_known_answers() {
        let s = Shape::Mesh(Arc::new(tri()));
        let h = hit_towards(&s, DVec3::new(0.5, 0.5, 4.0), DVec3::new(0.5, 0.5, 0.0)).unwrap();
        assert!((h.t - 1.0).abs() < 1e-12);
        assert!((h.uv - DVec2::new(0.25, 1.0 / 6.0)).length() < 1e-12);
        assert_eq!(h.dpdu, DVec3::new(2.0, 0.0, 0.0));
        assert_eq!(h.dpdv, DVec3::new(0.0, 3.0, 0.0));
        assert_eq!(h.ng, DVec3::Z);
        // Outside the triangle, and a ray in the triangle's plane.
        assert!(hit_towards(&s, DVec3::new(1.9, 2.9, 4.0), DVec3::new(1.9, 2.9, 0.0)).is_none());
        assert!(hit_towards(&s, DVec3::new(-1.0, 0.5, 0.0), DVec3::new(5.0, 0.5, 0.0)).is_none());
        // From behind it is still hit (the normal stays the winding's).
        let b = hit_towards(&s, DVec3::new(0.5, 0.5, -4.0), DVec3::new(0.5, 0.5, 0.0)).unwrap();
        assert_eq!(b.ng, DVec3::Z);
        check_tangents(&h, |uv| DVec3::new(uv.x * 2.0, uv.y * 3.0, 0.0));
    }

    #[test]
    fn tessellated_sphere_tangents_approach_the_analytic_sphere() {
        let m = Mesh::uv_sphere(64, 32).unwrap();
        assert_eq!(m.triangle_count(), 2 * 64 * 31);
        let sphere = super::super::Sphere::try_new(1.0).unwrap();
        let s = Shape::Mesh(Arc::new(m));
        let a = Shape::Sphere(sphere);
        for target in [
            DVec3::new(0.1, 0.2, 0.0),
            DVec3::new(-0.4, -0.3, 0.0),
            DVec3::new(0.6, 0.5, 0.0),
        ] {
            let o = DVec3::new(0.0, 0.0, 5.0);
            let hm = hit_towards(&s, o, target).unwrap();
            let ha = hit_towards(&a, o, target).unwrap();
            // Facets sit inside the sphere by up to 1 - cos(pi / 64) ~ 1.2e-3,
            // more along an oblique ray.
            assert!((hm.p - ha.p).length() < 5e-3, "{} vs {}", hm.p, ha.p);
            assert!((hm.uv - ha.uv).length() < 5e-3);
            assert!((hm.ns - ha.ns).length() < 5e-3);
            // Piecewise-linear tangents: within a facet's angle (pi / 32).
            assert!((hm.dpdu.normalize() - ha.dpdu.normalize()).length() < 0.1);
            assert!((hm.dpdv.normalize() - ha.dpdv.normalize()).length() < 0.1);
            assert!((hm.dpdu.length() / ha.dpdu.length() - 1.0).abs() < 0.05);
        }
    }

    #[test]
    fn obj_loading_and_errors() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("quad.obj");
        std::fs::write(
            &path,
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n",
        )
        .unwrap();
        let m = Mesh::load_obj(&path).unwrap();
        assert_eq!(m.triangle_count(), 2);
        let s = Shape::Mesh(Arc::new(m));
        let h = hit_towards(&s, DVec3::new(0.7, 0.2, 1.0), DVec3::new(0.7, 0.2, 0.0)).unwrap();
        assert!((h.uv - DVec2::new(0.7, 0.2)).length() < 1e-6);
        assert!((h.dpdu - DVec3::X).length() < 1e-6);
        // The OS cause is kept.
        match Mesh::load_obj(&dir.path().join("missing.obj")) {
            Err(MeshError::Read(e)) => assert_eq!(e.kind(), std::io::ErrorKind::NotFound),
            other => panic!("{:?}", other.err()),
        }
        // `mtllib` is not followed: a device there costs nothing.
        let mtl = dir.path().join("mtl.obj");
        std::fs::write(
            &mtl,
            "mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        assert_eq!(Mesh::load_obj(&mtl).unwrap().triangle_count(), 1);
        // A device or folder as the OBJ itself is refused without reading.
        #[cfg(unix)]
        for bad in [Path::new("/dev/zero"), dir.path()] {
            match Mesh::load_obj(bad) {
                Err(MeshError::Read(e)) => {
                    assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput, "{e}")
                }
                other => panic!("{}: {:?}", bad.display(), other.err()),
            }
        }
        std::fs::write(dir.path().join("bad.obj"), "v 0 0 0\nf 1 2 3\n").unwrap();
        assert!(Mesh::load_obj(&dir.path().join("bad.obj")).is_err());
        assert!(Mesh::try_new(vec![DVec3::ZERO], None, None, vec![]).is_err());
        assert!(
            Mesh::try_new(vec![DVec3::splat(f64::NAN); 3], None, None, vec![[0, 1, 2]]).is_err()
        );
    }
}
