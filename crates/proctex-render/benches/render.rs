//! Benchmarks: the `lecture` scene at a fixed size and spp, and a
//! 100k-triangle generated mesh (BVH build and render).
//!
//! `cargo bench -p proctex-render` (10 samples, ~3 s each; the whole file
//! well under a minute on an idle 2-core machine).

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{DVec3, Vec3};
use proctex_render::camera::Camera;
use proctex_render::geom::Transform;
use proctex_render::light::Light;
use proctex_render::material::Material;
use proctex_render::scene::{presets, Background, Object, Scene};
use proctex_render::shape::{Mesh, Shape};
use proctex_render::{render, RenderOptions};
use std::sync::Arc;

fn lecture(c: &mut Criterion) {
    let scene = presets::find("lecture")
        .unwrap()
        .build(proctex::Seed(0))
        .unwrap();
    let opts = RenderOptions {
        width: 240,
        height: 112,
        spp: 1,
        seed: 0,
    };
    c.bench_function("lecture 240x112 spp1", |b| {
        b.iter(|| render(&scene, &opts, None).unwrap())
    });
}

fn mesh_100k(c: &mut Criterion) {
    // 2 * 224 * 223 = 99,904 triangles.
    c.bench_function("bvh build 100k triangles", |b| {
        b.iter(|| Mesh::uv_sphere(224, 224).unwrap())
    });
    let mesh = Arc::new(Mesh::uv_sphere(224, 224).unwrap());
    let scene = Scene {
        camera: Camera::try_new(DVec3::new(0.0, 0.5, 3.0), DVec3::ZERO, DVec3::Y, 40.0).unwrap(),
        lights: vec![Light::try_point(DVec3::new(2.0, 3.0, 4.0), Vec3::splat(20.0)).unwrap()],
        objects: vec![Object::new(
            "mesh",
            Shape::Mesh(mesh),
            Transform::IDENTITY,
            Material::default(),
        )],
        ambient: Vec3::splat(0.1),
        background: Background {
            top: Vec3::ZERO,
            bottom: Vec3::ZERO,
        },
        fog: None,
        size: (256, 256),
        spp: 1,
    };
    let opts = RenderOptions {
        width: 256,
        height: 256,
        spp: 1,
        seed: 0,
    };
    c.bench_function("100k-triangle mesh 256x256 spp1", |b| {
        b.iter(|| render(&scene, &opts, None).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = lecture, mesh_100k
}
criterion_main!(benches);
