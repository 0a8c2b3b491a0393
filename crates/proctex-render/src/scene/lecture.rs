//! The preset scenes that illustrate the lecture: `lecture` (one object per
//! idea), `mappings` (one image through every mapping onto every shape) and
//! `aliasing` (a checkerboard to the horizon with and without filtering).

use super::presets::{mapped, plain, srt, v3};
use super::{Background, Fog, Object, Scene};
use crate::assets;
use crate::camera::Camera;
use crate::error::RenderError;
use crate::geom::{Aabb, Transform};
use crate::light::Light;
use crate::material::Material;
use crate::shape::{Cuboid, Cylinder, Mesh, Plane, Shape, Sphere};
use crate::texture::library::{lookup_2d, lookup_3d, Tex3};
use crate::texture::{
    Bump, ColorParam, FilteredChecker, ImageTexture, Mapping, MappingKind, NormalMap, ScalarParam,
};
use glam::{DAffine3, DMat3, DVec2, DVec3, Vec3, Vec4};
use proctex::field::Field;
use proctex::table::{Filter, Texture, Wrap, WrapMode};
use proctex::Seed;
use std::sync::Arc;

fn solid(name: &str, seed: Seed) -> Result<Tex3, RenderError> {
    lookup_3d(name, seed).map_err(|e| RenderError::Texture {
        name: name.to_owned(),
        source: e,
    })
}

fn table(tex: Texture, filter: Filter, wrap: WrapMode, mipmapped: bool) -> Arc<ImageTexture> {
    Arc::new(ImageTexture::new(tex, filter, wrap, mipmapped))
}

/// Planar mapping of the floor (`st = (x, z)` in object units).
fn floor_planar() -> Mapping {
    Mapping::new(MappingKind::Planar).with_transform(DAffine3::from_mat3(DMat3::from_cols(
        DVec3::X,
        DVec3::Z,
        DVec3::NEG_Y,
    )))
}

/// Fog density: 3D turbulence (`scale` per world unit), thresholded, fading
/// out towards the top of the fog bank and over one unit from its left edge
/// `x0`, so the bank has no hard box faces there.
struct FogDensity {
    turb: Arc<dyn crate::texture::ScalarTex3>,
    scale: f64,
    top: f64,
    x0: f64,
}

impl Field<DVec3> for FogDensity {
    fn sample(&self, p: glam::Vec3) -> f32 {
        self.sample64(p.as_dvec3())
    }
    fn sample64(&self, p: DVec3) -> f32 {
        let t = self.turb.value(&crate::texture::TexCoord3 {
            p: p * self.scale,
            ..Default::default()
        });
        let d = (t * 2.5 - 0.3).max(0.0);
        let h = (1.0 - p.y / self.top).clamp(0.0, 1.0);
        let e = ((p.x - self.x0).clamp(0.0, 1.0)) as f32;
        d * (h * h) as f32 * e * e * (3.0 - 2.0 * e)
    }
}

/// The lecture scene: back row wood, marble, orange peel, glossy/matte
/// (textured kD/kS), a labelled can, a reaction-diffusion skin; front row a
/// 2D-mapped brick box, a normal-mapped block and a mirror ball; three floor
/// tiles magnifying one 8x8 table with nearest, bilinear and B-spline
/// interpolation; clouds behind; turbulent fog over the right.
pub(crate) fn lecture(seed: Seed) -> Result<Scene, RenderError> {
    let camera = Camera::try_new(v3(0.0, 3.2, 9.0), v3(0.0, 0.55, -0.2), DVec3::Y, 34.0)?;
    let mut objects = Vec::new();

    // Floor and the cloud backdrop (a vertical plane, self-lit).
    objects.push(Object::new(
        "floor",
        Shape::Plane(Plane),
        Transform::IDENTITY,
        plain(Vec3::new(0.42, 0.4, 0.37), 0.05, 10.0),
    ));
    let clouds = solid("clouds", seed)?;
    objects.push(Object::new(
        "clouds",
        Shape::Plane(Plane),
        srt(1.0, v3(90.0, 0.0, 0.0), v3(0.0, 0.0, -4.5)),
        Material {
            color: ColorParam::Solid {
                texture_from_object: DAffine3::from_scale(DVec3::splat(0.3)),
                tex: clouds.color,
            },
            kd: ScalarParam::Const(0.0),
            ks: ScalarParam::Const(0.0),
            emission: 1.0,
            ..Material::default()
        },
    ));

    // Back row.
    let z = -1.4;
    let wood = solid("wood", seed)?;
    objects.push(Object::new(
        "wood",
        Shape::Cuboid(Cuboid::try_new(v3(-0.55, 0.0, -0.45), v3(0.55, 1.1, 0.45))?),
        srt(1.0, v3(0.0, 25.0, 0.0), v3(-4.0, 0.0, z)),
        Material {
            // The trunk axis of the classic wood passes through the block.
            color: ColorParam::Solid {
                texture_from_object: DAffine3::from_translation(v3(0.5, 0.0, -0.35)),
                tex: wood.color,
            },
            ks: ScalarParam::Const(0.15),
            shininess: ScalarParam::Const(30.0),
            ..Material::default()
        },
    ));
    let marble = solid("marble", seed)?;
    objects.push(Object::new(
        "marble",
        Shape::Sphere(Sphere::try_new(0.65)?),
        Transform::translate(v3(-2.45, 0.65, z)),
        Material {
            color: ColorParam::Solid {
                texture_from_object: DAffine3::from_scale(DVec3::splat(1.3)),
                tex: marble.color,
            },
            ks: ScalarParam::Const(0.5),
            shininess: ScalarParam::Const(90.0),
            ..Material::default()
        },
    ));
    let fbm = solid("fbm", seed.derive(7))?;
    objects.push(Object::new(
        "orange peel",
        Shape::Sphere(Sphere::try_new(0.65)?),
        Transform::translate(v3(-0.85, 0.65, z)),
        Material {
            bump: Some(Bump {
                height: ScalarParam::Solid {
                    texture_from_object: DAffine3::from_scale(DVec3::splat(12.0)),
                    tex: fbm.scalar,
                    range: (0.0, 1.0),
                },
                strength: 0.02,
            }),
            ..plain(Vec3::new(0.85, 0.3, 0.02), 0.35, 35.0)
        },
    ));
    let check = Arc::new(FilteredChecker::new(Vec3::ONE, Vec3::ZERO, true));
    let uv84 = Mapping::UV.with_st(DVec2::new(8.0, 4.0), DVec2::ZERO);
    objects.push(Object::new(
        "glossy and matte",
        Shape::Sphere(Sphere::try_new(0.65)?),
        Transform::translate(v3(0.75, 0.65, z)),
        Material {
            kd: ScalarParam::Mapped {
                mapping: uv84.clone(),
                tex: check.clone(),
                range: (0.9, 0.35),
            },
            ks: ScalarParam::Mapped {
                mapping: uv84,
                tex: check,
                range: (0.0, 0.9),
            },
            ..plain(Vec3::new(0.12, 0.2, 0.6), 0.0, 90.0)
        },
    ));
    // The can: a label (border wrap) on the front half of a cylinder.
    let silver = Vec4::new(0.55, 0.56, 0.6, 1.0);
    let label = table(
        assets::label(),
        Filter::Bilinear,
        WrapMode::uniform(Wrap::Border).with_border(silver),
        true,
    );
    objects.push(Object::new(
        "label",
        Shape::Cylinder(Cylinder::try_new(0.5, 0.0, 1.3, true)?),
        srt(1.0, v3(0.0, -10.0, 0.0), v3(2.3, 0.0, z)),
        Material {
            // s in [0.3, 0.7] (the front 144 degrees, turned towards the
            // camera by the -10 degree rotation, so the whole text is in
            // view) -> [0, 1]; y in [1.1, 0.2] -> t in [0, 1].
            color: ColorParam::Mapped {
                mapping: Mapping::new(MappingKind::Cylindrical)
                    .with_st(DVec2::new(2.5, 1.0 / 0.9), DVec2::new(-0.75, 1.1 / 0.9)),
                tex: label,
            },
            ..plain(Vec3::ONE, 0.5, 60.0)
        },
    ));
    // Reaction-diffusion skin on a mesh (the table helper's presets).
    let rd = lookup_2d("reaction-spots", seed)
        .or_else(|_| lookup_2d("reaction-stripes", seed))
        .map_err(|e| RenderError::Texture {
            name: "reaction-spots".into(),
            source: e,
        });
    let skin = match rd {
        Ok(t) => ColorParam::Mapped {
            mapping: Mapping::UV.with_st(DVec2::new(2.0, 1.0), DVec2::ZERO),
            tex: t.color,
        },
        Err(_) => mapped(
            "perlin",
            Mapping::UV.with_st(DVec2::new(8.0, 4.0), DVec2::ZERO),
            seed,
        )?,
    };
    let mesh =
        Arc::new(Mesh::uv_sphere(96, 48).map_err(|e| RenderError::invalid("mesh", e.to_string()))?);
    objects.push(Object::new(
        "reaction-diffusion",
        Shape::Mesh(mesh),
        srt(0.65, v3(0.0, 0.0, 0.0), v3(3.95, 0.65, z)),
        Material {
            color: skin,
            ..plain(Vec3::ONE, 0.2, 30.0)
        },
    ));

    // Front row.
    let zf = 1.0;
    objects.push(Object::new(
        "bricks",
        Shape::Cuboid(Cuboid::try_new(v3(-0.5, 0.0, -0.5), v3(0.5, 1.0, 0.5))?),
        srt(1.0, v3(0.0, 30.0, 0.0), v3(-3.25, 0.0, zf)),
        Material {
            color: mapped(
                "bricks",
                Mapping::new(MappingKind::Box).with_st(DVec2::splat(2.0), DVec2::ZERO),
                seed,
            )?,
            ..plain(Vec3::ONE, 0.05, 10.0)
        },
    ));
    let studs = table(
        assets::stud_normal_map(256, 4),
        Filter::Bilinear,
        WrapMode::default(),
        true,
    );
    objects.push(Object::new(
        "normal map",
        Shape::Cuboid(Cuboid::try_new(
            v3(-0.55, 0.0, -0.55),
            v3(0.55, 0.45, 0.55),
        )?),
        srt(1.0, v3(0.0, -20.0, 0.0), v3(-1.6, 0.0, zf)),
        Material {
            normal_map: Some(NormalMap {
                mapping: Mapping::new(MappingKind::Box),
                tex: studs,
                strength: 1.0,
            }),
            ..plain(Vec3::new(0.25, 0.5, 0.3), 0.45, 50.0)
        },
    ));
    objects.push(Object::new(
        "mirror",
        Shape::Sphere(Sphere::try_new(0.5)?),
        Transform::translate(v3(3.2, 0.5, zf + 0.2)),
        Material {
            mirror: ScalarParam::Const(0.85),
            kd: ScalarParam::Const(0.05),
            ..plain(Vec3::ONE, 0.6, 200.0)
        },
    ));

    // Floor tiles: one 8x8 table, magnified three ways.
    for (i, filter) in [Filter::Nearest, Filter::Bilinear, Filter::BSpline]
        .into_iter()
        .enumerate()
    {
        let tiles = table(
            assets::tiny_table(),
            filter,
            WrapMode::uniform(Wrap::Clamp),
            false,
        );
        objects.push(Object::new(
            format!("tile {filter}"),
            Shape::Cuboid(Cuboid::try_new(
                v3(-0.75, 0.0, -0.75),
                v3(0.75, 0.02, 0.75),
            )?),
            Transform::translate(v3(-1.8 + 1.8 * i as f64, 0.0, 2.45)),
            Material {
                color: ColorParam::Mapped {
                    mapping: floor_planar().with_st(DVec2::splat(1.0 / 1.5), DVec2::splat(0.5)),
                    tex: tiles,
                },
                ..plain(Vec3::ONE, 0.05, 10.0)
            },
        ));
    }

    let turb = solid("turbulence", seed.derive(3))?;
    Ok(Scene {
        camera,
        lights: vec![
            Light::try_point(v3(-5.0, 8.0, 7.0), Vec3::splat(120.0))?,
            Light::try_directional(v3(-0.5, -1.0, -0.6), Vec3::splat(0.3))?,
        ],
        objects,
        ambient: Vec3::splat(0.12),
        background: Background {
            top: Vec3::new(0.3, 0.45, 0.8),
            bottom: Vec3::new(0.7, 0.75, 0.85),
        },
        fog: Some(Fog {
            region: Aabb {
                min: v3(2.9, 0.0, -3.5),
                max: v3(7.0, 1.2, 3.8),
            },
            density: Arc::new(FogDensity {
                turb: turb.scalar,
                scale: 1.3,
                top: 1.2,
                x0: 2.9,
            }),
            texture_from_world: DAffine3::IDENTITY,
            sigma: 1.6,
            color: Vec3::new(0.72, 0.75, 0.82),
            steps: 24,
        }),
        size: (1200, 560),
        spp: 4,
    })
}

/// The uv grid through each mapping (rows, top to bottom: uv, planar,
/// cylindrical, spherical, box) onto each shape (columns: quad, cylinder,
/// sphere, box).
pub(crate) fn mappings(_seed: Seed) -> Result<Scene, RenderError> {
    let camera = Camera::try_new(v3(0.0, 3.0, 16.0), v3(0.0, 3.0, 0.0), DVec3::Y, 31.0)?;
    let grid = table(
        assets::uv_grid(256),
        Filter::Bilinear,
        WrapMode::default(),
        true,
    );
    let quad = Arc::new(Mesh::quad());
    let shapes = [
        Shape::Mesh(quad),
        Shape::Cylinder(Cylinder::try_new(0.5, -0.55, 0.55, true)?),
        Shape::Sphere(Sphere::try_new(0.6)?),
        Shape::Cuboid(Cuboid::try_new(DVec3::splat(-0.5), DVec3::splat(0.5))?),
    ];
    let mappings = [
        Mapping::UV,
        // One image over [-1/2, 1/2]^2 of the object's xy.
        Mapping::new(MappingKind::Planar).with_st(DVec2::ONE, DVec2::splat(0.5)),
        // Once around; t from the top (y = 1/2) down.
        Mapping::new(MappingKind::Cylindrical).with_st(DVec2::ONE, DVec2::new(0.0, 0.5)),
        Mapping::new(MappingKind::Spherical),
        Mapping::new(MappingKind::Box),
    ];
    let mut objects = Vec::new();
    for (row, m) in mappings.iter().enumerate() {
        for (col, s) in shapes.iter().enumerate() {
            let scale = if col == 0 { 1.15 } else { 1.0 };
            objects.push(Object::new(
                format!("{} on {col}", m.name()),
                s.clone(),
                srt(
                    scale,
                    v3(15.0, -30.0, 0.0),
                    v3(-2.7 + 1.8 * col as f64, 6.0 - 1.5 * row as f64, 0.0),
                ),
                Material {
                    color: ColorParam::Mapped {
                        mapping: m.clone(),
                        tex: grid.clone(),
                    },
                    ..plain(Vec3::ONE, 0.1, 20.0)
                },
            ));
        }
    }
    Ok(Scene {
        camera,
        lights: vec![
            Light::try_point(v3(-4.0, 8.0, 12.0), Vec3::splat(160.0))?,
            Light::try_directional(v3(0.3, -0.2, -1.0), Vec3::splat(0.35))?,
        ],
        objects,
        ambient: Vec3::splat(0.2),
        background: Background {
            top: Vec3::splat(0.12),
            bottom: Vec3::splat(0.18),
        },
        fog: None,
        size: (640, 720),
        spp: 4,
    })
}

/// A 2x2 checker table (1 world unit a square) on the floor to the horizon:
/// left half point-sampled (no mipmaps), right half mipmapped with the
/// footprint from the ray differentials. Meant for 1 sample per pixel.
pub(crate) fn aliasing(_seed: Seed) -> Result<Scene, RenderError> {
    let camera = Camera::try_new(v3(0.0, 1.2, 8.0), v3(0.0, 0.4, -20.0), DVec3::Y, 45.0)?;
    let mut objects = Vec::new();
    for (i, mipmapped) in [false, true].into_iter().enumerate() {
        let tex = table(
            assets::checker_table(),
            Filter::Nearest,
            WrapMode::default(),
            mipmapped,
        );
        let (x0, x1) = if i == 0 {
            (-2000.0, 0.0)
        } else {
            (0.0, 2000.0)
        };
        objects.push(Object::new(
            if mipmapped {
                "mipmapped"
            } else {
                "point-sampled"
            },
            Shape::Cuboid(Cuboid::try_new(v3(x0, -1.0, -4000.0), v3(x1, 0.0, 20.0))?),
            Transform::IDENTITY,
            Material {
                color: ColorParam::Mapped {
                    mapping: floor_planar().with_st(DVec2::splat(0.5), DVec2::ZERO),
                    tex,
                },
                ..plain(Vec3::ONE, 0.0, 10.0)
            },
        ));
    }
    Ok(Scene {
        camera,
        lights: vec![Light::try_directional(
            v3(0.2, -1.0, -0.4),
            Vec3::splat(1.0),
        )?],
        objects,
        ambient: Vec3::splat(0.15),
        background: Background {
            top: Vec3::new(0.3, 0.45, 0.8),
            bottom: Vec3::new(0.75, 0.8, 0.88),
        },
        fog: None,
        size: (800, 400),
        spp: 1,
    })
}
