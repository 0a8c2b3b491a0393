//! Per-sample cost of the fractal sums and solid textures (one 64x64 tile
//! per iteration; divide by 4096 for a single sample).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use glam::{DVec2, DVec3};
use proctex::field::{ColorField, Field};
use proctex::fractal::escape::EscapeColor;
use proctex::fractal::presets;
use proctex::solid::{clouds::Clouds, marble::Marble, wood::Wood};
use proctex::Seed;

fn tile2(c: &mut Criterion, name: &str, f: impl Fn(DVec2) -> f32) {
    c.bench_function(name, |b| {
        b.iter(|| {
            let mut acc = 0.0f32;
            for j in 0..64 {
                for i in 0..64 {
                    acc += f(DVec2::new(f64::from(i) / 16.0, f64::from(j) / 16.0));
                }
            }
            black_box(acc)
        })
    });
}

fn benches(c: &mut Criterion) {
    let one = presets::perlin2(Seed(1), proctex::fractal::FractalParams::fbm(1)).unwrap();
    tile2(c, "fbm2_1oct_4096", |p| one.sample64(p));
    let base = one.octave_noise(0).unwrap().clone();
    tile2(c, "perlin2_4096", |p| base.sample64(p));
    let fbm = presets::fbm2(Seed(1));
    tile2(c, "fbm2_6oct_4096", |p| fbm.sample64(p));
    tile2(c, "fbm2_6oct_grad_4096", |p| fbm.sample_grad64(p).value);
    let ridged = presets::ridged2(Seed(1));
    tile2(c, "ridged2_6oct_4096", |p| ridged.sample64(p));
    let wood = Wood::classic(Seed(1));
    tile2(c, "wood_4096", |p| wood.color(DVec3::new(p.x, p.y, 0.0)).x);
    let marble = Marble::classic(Seed(1));
    tile2(c, "marble_4096", |p| {
        marble.color(DVec3::new(p.x, p.y, 0.0)).x
    });
    let clouds = Clouds::classic(Seed(1));
    tile2(c, "clouds_4096", |p| {
        ColorField::<DVec2>::color(&clouds, p).x
    });
    let m = EscapeColor::mandelbrot_classic();
    tile2(c, "mandelbrot_4096", |p| m.color(p / 4.0).x);
}

criterion_group!(group, benches);
criterion_main!(group);
