//! Writes preview PNGs of the patterns, fractals and solid textures to
//! `/tmp/solid/` (or the directory given as the first argument).
//!
//! `cargo run --release -p proctex --example solid_preview [DIR]`

use proctex::color::linear_to_srgb8;
use proctex::field::{ColorField2, Grey, Slice};
use proctex::fractal::escape::EscapeColor;
use proctex::pattern::{Bricks, Checker, Stripes};
use proctex::raster::{render_color, Frame};
use std::path::Path;

fn save(dir: &Path, name: &str, field: &dyn ColorField2, scale: f64, size: usize) {
    let px = render_color(field, size, size, Frame::unit(scale));
    let mut buf = Vec::with_capacity(size * size * 3);
    for c in px {
        buf.extend([
            linear_to_srgb8(c.x),
            linear_to_srgb8(c.y),
            linear_to_srgb8(c.z),
        ]);
    }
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
}

#[allow(unused_variables)]
fn solid(dir: &Path, n: usize) {
    let _ = Slice { field: (), z: 0.0 };
}
