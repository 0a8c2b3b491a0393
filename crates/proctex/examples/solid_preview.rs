//! Writes preview PNGs of the patterns, fractals and solid textures to
//! `/tmp/solid/` (or the directory given as the first argument).
//!
//! `cargo run --release -p proctex --example solid_preview [DIR]`

use glam::DVec2;
use proctex::color::linear_rgb_to_srgb8;
use proctex::field::{ColorField, Grey, Slice};
use proctex::fractal::escape::EscapeColor;
use proctex::pattern::{Bricks, Checker, Stripes};
use proctex::raster::{render_color, Frame};
use std::path::Path;

fn save(dir: &Path, name: &str, field: &dyn ColorField<DVec2>, scale: f64, size: usize) {
    let px = render_color(field, size, size, Frame::unit(scale));
    let buf = linear_rgb_to_srgb8(&px);
    let path = dir.join(format!("{name}.png"));
    image::save_buffer(
        &path,
        &buf,
        size as u32,
        size as u32,
        image::ColorType::Rgb8,
    )
    .unwrap();
    println!("{}", path.display());
}

fn grey<F>(field: F) -> Grey<F> {
    Grey {
        field,
        scale: 1.0,
        offset: 0.0,
    }
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "/tmp/solid".into());
    let dir = Path::new(&dir);
    std::fs::create_dir_all(dir).unwrap();
    let n = 256;
    save(dir, "checker", &grey(Checker::classic()), 8.0, n);
    save(
        dir,
        "checker-soft",
        &grey(Checker::new(1.0, 0.2).unwrap()),
        8.0,
        n,
    );
    save(
        dir,
        "stripes",
        &grey(Stripes::new(glam::DVec3::new(1.0, 0.4, 0.0), 1.0, 0.3, 0.1).unwrap()),
        8.0,
        n,
    );
    save(dir, "bricks", &grey(Bricks::classic()), 4.0, n);
    save(
        dir,
        "mandelbrot",
        &EscapeColor::mandelbrot_classic(),
        1.0,
        n,
    );
    save(dir, "julia", &EscapeColor::julia_classic(), 1.0, n);
    solid(dir, n);
    if std::env::var_os("SWEEP").is_some() {
        sweep(dir);
        sweep2(dir);
    }
}

fn solid(dir: &Path, n: usize) {
    use proctex::fractal::presets as fp;
    use proctex::Seed;
    let s = Seed(0);
    let signed = |f| Grey {
        field: f,
        scale: 0.5,
        offset: 0.5,
    };
    save(dir, "fbm", &signed(fp::fbm2(s)), 4.0, n);
    save(dir, "turbulence", &grey(fp::turbulence2(s)), 4.0, n);
    save(dir, "ridged", &grey(fp::ridged2(s)), 4.0, n);
    save(
        dir,
        "fbm-tileable",
        &signed(fp::fbm2_tileable(s, 4)),
        8.0,
        n,
    );
    stats("fbm", &fp::fbm2(s));
    stats("turbulence", &fp::turbulence2(s));
    stats("ridged", &fp::ridged2(s));
    use proctex::solid::{clouds::Clouds, marble::Marble, wood::Wood};
    save(dir, "clouds", &Clouds::classic(s), 4.0, n);
    save(
        dir,
        "wood",
        &Slice {
            field: Wood::classic(s),
            at: 0.0,
        },
        1.0,
        n,
    );
    save(
        dir,
        "wood2",
        &Slice {
            field: Wood::classic(s),
            at: 0.0,
        },
        2.0,
        n,
    );
    save(
        dir,
        "marble",
        &Slice {
            field: Marble::classic(s),
            at: 0.0,
        },
        4.0,
        n,
    );
}

fn stats(name: &str, f: &dyn proctex::Field<DVec2>) {
    let (mut lo, mut hi, mut sum, mut sum2) = (f32::MAX, f32::MIN, 0.0f64, 0.0f64);
    let m = 200;
    for j in 0..m {
        for i in 0..m {
            let v = f.sample64(glam::DVec2::new(i as f64 * 0.173, j as f64 * 0.191));
            lo = lo.min(v);
            hi = hi.max(v);
            sum += v as f64;
            sum2 += (v as f64).powi(2);
        }
    }
    let k = (m * m) as f64;
    let mean = sum / k;
    println!(
        "{name}: min {lo:.3} max {hi:.3} mean {mean:.3} sd {:.3}",
        (sum2 / k - mean * mean).sqrt()
    );
}

#[allow(dead_code)]
pub fn sweep(dir: &Path) {
    use proctex::fractal::{presets as fp, FractalParams};
    for o in [0.5f32, 0.6, 0.7, 0.8] {
        let mut p = FractalParams::ridged(6);
        p.ridge_offset = o;
        let f = fp::perlin2(proctex::Seed(0), p).unwrap();
        save(dir, &format!("ridged-o{o}"), &grey(f), 4.0, 256);
    }
}

#[allow(dead_code)]
pub fn sweep2(dir: &Path) {
    use proctex::fractal::presets as fp;
    use proctex::solid::marble::{vein_ramp, Marble, MarbleParams};
    use proctex::solid::wood::{ring_ramp, Wood, WoodParams};
    use proctex::Seed;
    let s = Seed(0);
    for (i, (k, f, v)) in [
        (1.0f32, 0.8, 1.2),
        (1.8, 0.8, 1.2),
        (2.5, 0.6, 1.0),
        (1.5, 1.2, 0.8),
    ]
    .into_iter()
    .enumerate()
    {
        let p = MarbleParams {
            k,
            frequency: f,
            veins: v,
            ..Default::default()
        };
        let m = Marble::new(p, fp::turbulence3(s, 6), vein_ramp()).unwrap();
        save(
            dir,
            &format!("marble{i}"),
            &Slice { field: m, at: 0.0 },
            4.0,
            256,
        );
    }
    use glam::DVec3;
    use proctex::solid::AxisDistance;
    let geos = [
        (DVec3::new(0.5, 0.0, -0.35), DVec3::new(0.0, 1.0, 0.25)),
        (DVec3::new(0.3, 0.0, -0.6), DVec3::new(0.1, 1.0, 0.4)),
        (DVec3::new(-0.2, -0.3, 0.0), DVec3::new(0.05, 0.1, 1.0)),
        (DVec3::new(0.5, 0.0, -0.25), DVec3::new(0.0, 1.0, 0.12)),
    ];
    for (i, (pt, ad)) in geos.into_iter().enumerate() {
        let p = WoodParams {
            axis: AxisDistance::new(pt, ad).unwrap(),
            rings: 12.0,
            k1: 0.2,
            k2: 0.15,
            f1: 1.0,
            f2: 3.0,
            ..Default::default()
        };
        let fbm = |salt: u64, o: u32| fp::fbm3(s.derive(salt), o);
        let w = Wood::new(p, fbm(1, 3), fbm(2, 3), fbm(3, 2), ring_ramp()).unwrap();
        save(
            dir,
            &format!("wood{i}"),
            &Slice { field: w, at: 0.0 },
            1.0,
            256,
        );
    }
}
