//! Pictures for docs/tables.md: the filter comparison, the mapping
//! functions on a test pattern, and mipmapped vs. point-sampled minification.
//!
//! `cargo run --release -p proctex --example table_gallery -- docs/img`

use glam::{DAffine3, DVec2, DVec3, Vec3, Vec4};
use proctex::color::srgb::srgb_to_linear;
use proctex::field::ColorField;
use proctex::mapping::{BoxMapping, Cylindrical, Mapping, Planar, Spherical, Triplanar};
use proctex::table::{
    encode, BitDepth, ColorSpace, Filter, ImageFormat, MipMap, SaveOptions, TableTexture, Texture,
    Wrap, WrapMode,
};
use std::path::{Path, PathBuf};

/// A row of panels (each `size x size`, linear RGB) with 4-pixel grey gaps.
fn strip(panels: &[Vec<Vec3>], size: usize) -> Texture {
    let gap = 4;
    let w = panels.len() * size + (panels.len() - 1) * gap;
    Texture::from_fn(w, size, 3, |x, y| {
        let (p, px) = (x / (size + gap), x % (size + gap));
        if px >= size {
            Vec4::splat(0.18)
        } else {
            panels[p][y * size + px].extend(1.0)
        }
    })
    .unwrap()
}

fn write(dir: &Path, name: &str, t: &Texture) {
    let path = dir.join(name);
    let opts = SaveOptions {
        format: ImageFormat::Png,
        depth: BitDepth::U8,
        space: ColorSpace::Srgb,
    };
    std::fs::write(&path, encode(t, opts, &path).unwrap()).unwrap();
    println!("wrote {} ({}x{})", path.display(), t.width(), t.height());
}

fn srgb(c: [f32; 3]) -> Vec4 {
    Vec4::new(
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        1.0,
    )
}

/// 16 x 16 test image: a gradient, a red disc, a white diagonal line and a
/// small checkerboard.
fn test_image() -> Texture {
    Texture::from_fn(16, 16, 3, |x, y| {
        let (fx, fy) = (x as f32, y as f32);
        if x >= 11 && y >= 11 {
            return if (x + y) % 2 == 0 {
                srgb([0.05; 3])
            } else {
                srgb([0.95; 3])
            };
        }
        if x == 15 - y {
            return srgb([1.0, 1.0, 1.0]);
        }
        if (fx - 4.5).powi(2) + (fy - 4.5).powi(2) < 10.0 {
            return srgb([0.85, 0.12, 0.1]);
        }
        let t = fx / 15.0;
        srgb([0.15 + 0.75 * t, 0.3 + 0.5 * t, 0.7 - 0.5 * t])
    })
    .unwrap()
}

fn filters(dir: &Path) {
    let img = test_image();
    let size = 256;
    let panels: Vec<Vec<Vec3>> = Filter::ALL
        .iter()
        .map(|&f| {
            let tt = TableTexture::new(img.clone(), f, WrapMode::uniform(Wrap::Clamp));
            (0..size * size)
                .map(|i| {
                    let uv = DVec2::new(
                        ((i % size) as f64 + 0.5) / size as f64,
                        ((i / size) as f64 + 0.5) / size as f64,
                    );
                    tt.color(uv)
                })
                .collect()
        })
        .collect();
    write(dir, "filters.png", &strip(&panels, size));
}

/// A uv test grid: 8 x 8 coloured cells with dark lines, u = 0 edge marked.
fn uv_grid() -> TableTexture {
    let n = 256;
    let t = Texture::from_fn(n, n, 3, |x, y| {
        let (cx, cy) = (x * 8 / n, y * 8 / n);
        let line = x % (n / 8) < 3 || y % (n / 8) < 3;
        if line {
            return srgb([0.08; 3]);
        }
        let u = cx as f32 / 7.0;
        let v = cy as f32 / 7.0;
        let base = [0.25 + 0.7 * u, 0.3 + 0.6 * v, 0.9 - 0.6 * u];
        if (cx + cy) % 2 == 0 {
            srgb(base)
        } else {
            srgb([base[0] * 0.6, base[1] * 0.6, base[2] * 0.6])
        }
    })
    .unwrap();
    TableTexture::new(t, Filter::Bilinear, WrapMode::default())
}

/// Orthographic view of a shape: hit point and normal per pixel.
fn render(
    size: usize,
    hit: impl Fn(DVec3, DVec3) -> Option<(DVec3, DVec3)>,
    shade: impl Fn(DVec3, DVec3) -> Vec3,
) -> Vec<Vec3> {
    let dir = DVec3::new(-1.0, -0.8, -0.55).normalize();
    let right = DVec3::Z.cross(-dir).normalize();
    let up = (-dir).cross(right).normalize();
    let light = DVec3::new(0.6, 0.3, 1.0).normalize();
    (0..size * size)
        .map(|i| {
            let sx = ((i % size) as f64 + 0.5) / size as f64 * 4.0 - 2.0;
            let sy = 2.0 - ((i / size) as f64 + 0.5) / size as f64 * 4.0;
            let o = right * sx + up * sy - dir * 5.0;
            match hit(o, dir) {
                Some((p, n)) => shade(p, n) * (0.25 + 0.75 * n.dot(light).max(0.0)) as f32,
                None => Vec3::splat(0.9),
            }
        })
        .collect()
}

fn sphere(o: DVec3, d: DVec3) -> Option<(DVec3, DVec3)> {
    let b = o.dot(d);
    let c = o.length_squared() - 1.5 * 1.5;
    let disc = b * b - c;
    (disc >= 0.0).then(|| {
        let p = o + d * (-b - disc.sqrt());
        (p, p.normalize())
    })
}

fn cylinder(o: DVec3, d: DVec3) -> Option<(DVec3, DVec3)> {
    let r = 1.1;
    let (a, b, c) = (
        d.x * d.x + d.y * d.y,
        o.x * d.x + o.y * d.y,
        o.x * o.x + o.y * o.y - r * r,
    );
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / a;
    let p = o + d * t;
    (p.z.abs() <= 1.3).then(|| (p, DVec3::new(p.x, p.y, 0.0).normalize()))
}

fn cube(o: DVec3, d: DVec3) -> Option<(DVec3, DVec3)> {
    let s = 1.05;
    let (mut t0, mut t1, mut n) = (f64::MIN, f64::MAX, DVec3::ZERO);
    for k in 0..3 {
        let (ta, tb) = ((-s - o[k]) / d[k], (s - o[k]) / d[k]);
        let (lo, hi) = (ta.min(tb), ta.max(tb));
        if lo > t0 {
            t0 = lo;
            n = DVec3::ZERO;
            n[k] = -d[k].signum();
        }
        t1 = t1.min(hi);
    }
    (t0 <= t1).then(|| (o + d * t0, n))
}

fn mappings(dir: &Path) {
    let tex = uv_grid();
    let size = 192;
    let flat: Vec<Vec3> = (0..size * size)
        .map(|i| {
            tex.color(DVec2::new(
                ((i % size) as f64 + 0.5) / size as f64,
                ((i / size) as f64 + 0.5) / size as f64,
            ))
        })
        .collect();
    let sph = Spherical::with_transform(DAffine3::from_scale(DVec3::splat(1.0 / 1.5)));
    let cyl = Cylindrical::with_transform(DAffine3::from_scale(DVec3::new(1.0, 1.0, 1.0 / 1.3)));
    let bx = BoxMapping::with_transform(DAffine3::from_scale(DVec3::splat(1.0 / 1.05)));
    let tri = Triplanar::new(DAffine3::from_scale(DVec3::splat(1.0 / 1.05)), 4.0);
    let panels = vec![
        flat,
        render(size, sphere, |p, n| tex.color(sph.map(p, n).uv)),
        render(size, cylinder, |p, n| tex.color(cyl.map(p, n).uv)),
        render(size, cube, |p, n| tex.color(bx.map(p, n).uv)),
        render(size, sphere, |p, n| tri.color(&tex, p, n)),
    ];
    write(dir, "mapping.png", &strip(&panels, size));
}

/// A checkerboard plane seen at a grazing angle: level-0 bilinear (aliases)
/// vs. the mipmap with the pbrt footprint from ray differentials.
fn minification(dir: &Path) {
    let n = 256;
    let checker = Texture::from_fn(n, n, 3, |x, y| {
        if (x / 8 + y / 8) % 2 == 0 {
            Vec4::splat(0.9)
        } else {
            Vec4::splat(0.03)
        }
    })
    .unwrap();
    let plain = TableTexture::new(checker.clone(), Filter::Bilinear, WrapMode::default());
    let mip = MipMap::new(checker, Filter::Bilinear, WrapMode::default());
    let map = Planar::new(DVec3::X * 0.125, DVec3::Y * 0.125);
    let (w, h) = (320, 160);
    let eye = DVec3::new(0.0, 0.0, 1.0);
    let ray = |px: f64, py: f64| -> Option<DVec3> {
        let d = DVec3::new(
            (px / w as f64 - 0.5) * 2.0,
            1.0,
            -0.05 - (py / h as f64) * 0.6,
        )
        .normalize();
        (d.z < 0.0).then(|| eye + d * (-eye.z / d.z))
    };
    let render = |use_mip: bool| -> Vec<Vec3> {
        (0..w * h)
            .map(|i| {
                let (px, py) = ((i % w) as f64 + 0.5, (i / w) as f64 + 0.5);
                let (Some(p), Some(px1), Some(py1)) =
                    (ray(px, py), ray(px + 1.0, py), ray(px, py + 1.0))
                else {
                    return Vec3::new(0.55, 0.7, 0.9);
                };
                let tc = map.map(p, DVec3::Z);
                if use_mip {
                    let [a, b, c, d] = tc.footprint(px1 - p, py1 - p);
                    mip.sample(tc.uv, a, b, c, d).truncate()
                } else {
                    plain.sample(tc.uv).truncate()
                }
            })
            .collect()
    };
    let (a, b) = (render(false), render(true));
    let t = Texture::from_fn(2 * w + 4, h, 3, |x, y| {
        if x < w {
            a[y * w + x].extend(1.0)
        } else if x < w + 4 {
            Vec4::splat(0.18)
        } else {
            b[y * w + x - w - 4].extend(1.0)
        }
    })
    .unwrap();
    write(dir, "minification.png", &t);
}

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "docs/img".into()));
    std::fs::create_dir_all(&dir).unwrap();
    filters(&dir);
    mappings(&dir);
    minification(&dir);
}
