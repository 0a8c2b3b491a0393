//! Images the built-in scenes need, generated in code so every scene
//! renders with no files from the user: a uv test grid, a can label, a tiny
//! colour table for the magnification comparison, a checker table and a
//! tangent-space normal map.

use crate::texture::UvGrid;
use glam::{DVec2, Vec4};
use proctex::field::ColorField;
use proctex::table::Texture;

/// The [`UvGrid`] pattern as a `size x size` RGB table (texel centres
/// sampled).
///
/// # Panics
/// Never for `size` in `1..=4096`.
#[must_use]
pub fn uv_grid(size: usize) -> Texture {
    Texture::from_fn(size, size, 3, |x, y| {
        let p = DVec2::new(
            (x as f64 + 0.5) / size as f64,
            (y as f64 + 0.5) / size as f64,
        );
        UvGrid.color(p).extend(1.0)
    })
    .expect("valid size")
}

/// 5 x 7 bitmaps, one row a byte (bit 4 = leftmost column).
fn glyph(c: char) -> [u8; 7] {
    match c {
        'P' => [0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10],
        'R' => [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11],
        'O' => [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'C' => [0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E],
        'T' => [0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        'E' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F],
        'X' => [0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11],
        _ => [0; 7],
    }
}

/// A can label, 256 x 96 RGB (linear): cream paper, red bands at the top
/// and bottom, "PROCTEX" in dark blue. Meant for [`proctex::table::Wrap::Border`]
/// so the can shows its metal outside the label.
///
/// # Panics
/// Never.
#[must_use]
pub fn label() -> Texture {
    let (w, h) = (256usize, 96usize);
    let text = "PROCTEX";
    let scale = 5usize;
    let text_w = text.len() * 6 * scale - scale;
    let (x0, y0) = ((w - text_w) / 2, (h - 7 * scale) / 2);
    Texture::from_fn(w, h, 3, |x, y| {
        let cream = Vec4::new(0.9, 0.82, 0.62, 1.0);
        let red = Vec4::new(0.6, 0.05, 0.04, 1.0);
        let blue = Vec4::new(0.02, 0.04, 0.2, 1.0);
        if y < 14 || y >= h - 14 {
            return red;
        }
        if y == 16 || y == h - 17 {
            return blue;
        }
        if x >= x0 && y >= y0 && y < y0 + 7 * scale && x < x0 + text_w {
            let (gx, gy) = ((x - x0) / scale, (y - y0) / scale);
            let (ci, col) = (gx / 6, gx % 6);
            if col < 5 {
                let c = text.chars().nth(ci).unwrap_or(' ');
                if glyph(c)[gy] & (0x10 >> col) != 0 {
                    return blue;
                }
            }
        }
        cream
    })
    .expect("valid size")
}

/// A tiny 8 x 8 RGB table: a smooth diagonal colour gradient with a few
/// bright and dark texels, so magnifying it shows how each interpolation
/// treats edges and smooth parts (lecture 5).
///
/// # Panics
/// Never.
#[must_use]
pub fn tiny_table() -> Texture {
    Texture::from_fn(8, 8, 3, |x, y| {
        let (fx, fy) = (x as f32 / 7.0, y as f32 / 7.0);
        let mut c = Vec4::new(
            0.15 + 0.7 * fx,
            0.2 + 0.5 * (1.0 - fy),
            0.6 - 0.4 * fx * fy,
            1.0,
        );
        // A ring of dark texels and two bright dots.
        let (dx, dy) = (x as f32 - 3.5, y as f32 - 3.5);
        let r = (dx * dx + dy * dy).sqrt();
        if (2.0..3.0).contains(&r) {
            c = Vec4::new(0.03, 0.03, 0.05, 1.0);
        }
        if (x, y) == (1, 1) || (x, y) == (6, 5) {
            c = Vec4::new(1.0, 0.95, 0.4, 1.0);
        }
        c
    })
    .expect("valid size")
}

/// A 2 x 2 grey checker table (texels 0.8 and 0.05): one texture repeat is
/// two checker squares along each axis.
///
/// # Panics
/// Never.
#[must_use]
pub fn checker_table() -> Texture {
    Texture::from_fn(2, 2, 1, |x, y| {
        Vec4::splat(if (x + y) % 2 == 0 { 0.8 } else { 0.05 })
    })
    .expect("valid size")
}

/// A tangent-space normal map, `size x size` RGB (data, not sRGB), of a
/// grid of rounded studs: height `h = max(0, 1 - (r / 0.35)^2)` per cell,
/// normal `normalize(-dh/dx, dh/dy, 1/k)` with `k` the slope scale, encoded
/// `n * 0.5 + 0.5`. (`+dh/dy` because image rows run downward while the
/// tangent frame's `y` points up the image.)
///
/// # Panics
/// Never for `size` in `1..=4096`.
#[must_use]
pub fn stud_normal_map(size: usize, cells: usize) -> Texture {
    let k = 0.6f64;
    Texture::from_fn(size, size, 3, |x, y| {
        let c = cells as f64;
        let p = DVec2::new(
            (x as f64 + 0.5) / size as f64,
            (y as f64 + 0.5) / size as f64,
        ) * c;
        let f = p - p.floor() - DVec2::splat(0.5);
        let r2 = f.length_squared() / (0.35 * 0.35);
        // dh/d(cell units) for h = 1 - r^2 inside the stud.
        let (gx, gy) = if r2 < 1.0 {
            (-2.0 * f.x / (0.35 * 0.35), -2.0 * f.y / (0.35 * 0.35))
        } else {
            (0.0, 0.0)
        };
        let n = glam::DVec3::new(-gx * k * 0.1, gy * k * 0.1, 1.0).normalize();
        Vec4::new(
            (n.x * 0.5 + 0.5) as f32,
            (n.y * 0.5 + 0.5) as f32,
            (n.z * 0.5 + 0.5) as f32,
            1.0,
        )
    })
    .expect("valid size")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assets_have_their_sizes_and_content() {
        let l = label();
        assert_eq!((l.width(), l.height(), l.channels()), (256, 96, 3));
        // Some text texels are dark blue in the middle rows.
        let dark = (0..256).filter(|&x| l.texel(x, 48).x < 0.1).count();
        assert!(dark > 20, "{dark}");
        assert_eq!(uv_grid(64).width(), 64);
        let t = tiny_table();
        assert_eq!((t.width(), t.height()), (8, 8));
        let n = stud_normal_map(32, 4);
        // Away from studs the map is flat: (0.5, 0.5, 1).
        let flat = n.texel(0, 0);
        assert!((flat.x - 0.5).abs() < 1e-6 && (flat.z - 1.0).abs() < 1e-6);
        assert_eq!(checker_table().texel(1, 0).x, 0.05);
    }
}
