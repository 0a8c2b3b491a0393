//! Native-depth tables (8/16-bit samples read through lookup tables) give
//! the same bits as the `f32` tables of the same files, through every
//! reader: texels, every filter and wrap per point and in batches, grids,
//! gradients, mipmaps, resampling and saving.

use super::load::decode_with;
use super::*;
use crate::input::MemoryBudget;
use glam::{DVec2, Vec4};
use std::path::Path;

fn rng(seed: u64) -> impl FnMut() -> u64 {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        s
    }
}

/// Random integer samples of `w x h x ch`, `bits` wide.
fn random_samples(n: usize, bits: u32, seed: u64) -> Vec<u16> {
    let mut next = rng(seed);
    (0..n)
        .map(|i| match i % 7 {
            // The extremes appear too.
            0 => 0,
            1 => ((1u32 << bits) - 1) as u16,
            _ => (next() >> 20) as u16 & ((1u32 << bits) - 1) as u16,
        })
        .collect()
}

fn png(w: u32, h: u32, ch: usize, bits: u32, seed: u64, srgb_chunk: bool) -> Vec<u8> {
    let n = w as usize * h as usize * ch;
    let s = random_samples(n, bits, seed);
    let mut out = Vec::new();
    {
        let mut e = png::Encoder::new(&mut out, w, h);
        e.set_color(match ch {
            1 => png::ColorType::Grayscale,
            2 => png::ColorType::GrayscaleAlpha,
            3 => png::ColorType::Rgb,
            _ => png::ColorType::Rgba,
        });
        e.set_depth(if bits == 16 {
            png::BitDepth::Sixteen
        } else {
            png::BitDepth::Eight
        });
        if srgb_chunk {
            e.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        }
        let mut wr = e.write_header().unwrap();
        let bytes: Vec<u8> = if bits == 16 {
            s.iter().flat_map(|v| v.to_be_bytes()).collect()
        } else {
            s.iter().map(|&v| v as u8).collect()
        };
        wr.write_image_data(&bytes).unwrap();
    }
    out
}

fn npy(w: usize, h: usize, ch: usize, bits: u32, seed: u64) -> Vec<u8> {
    let s = random_samples(w * h * ch, bits, seed);
    let descr = if bits == 16 { "<u2" } else { "|u1" };
    let mut header =
        format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': ({h}, {w}, {ch}), }}");
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend((header.len() as u16).to_le_bytes());
    b.extend(header.as_bytes());
    if bits == 16 {
        b.extend(s.iter().flat_map(|v| v.to_le_bytes()));
    } else {
        b.extend(s.iter().map(|&v| v as u8));
    }
    b
}

fn jpeg(w: u32, h: u32, grey: bool, seed: u64) -> Vec<u8> {
    use image::ImageEncoder;
    let ch = if grey { 1 } else { 3 };
    let s: Vec<u8> = random_samples(w as usize * h as usize * ch, 8, seed)
        .iter()
        .map(|&v| v as u8)
        .collect();
    let mut out = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut out, 90)
        .write_image(
            &s,
            w,
            h,
            if grey {
                image::ExtendedColorType::L8
            } else {
                image::ExtendedColorType::Rgb8
            },
        )
        .unwrap();
    out
}

/// The file decoded with the default budget (an `f32` table) and with a
/// budget small enough that the table keeps its native depth.
fn both(
    bytes: &[u8],
    format: ImageFormat,
    space: Option<ColorSpace>,
) -> (LoadedImage, LoadedImage) {
    let p = Path::new("t.img");
    let f = decode_with(bytes, format, space, p, MemoryBudget::DEFAULT).unwrap();
    assert_eq!(f.texture.depth(), BitDepth::F32);
    let t = &f.texture;
    let n = (t.width() * t.height() * t.channels()) as u64;
    // Native when the f32 form passes a quarter of the budget (< 16 n);
    // the check needs the file plus two bytes a sample (four for 16-bit).
    let budget = MemoryBudget {
        bytes: bytes.len() as u64 + 10 * n,
    };
    assert!(budget.bytes < 16 * n, "test image too compressible");
    let nat = decode_with(bytes, format, space, p, budget).unwrap();
    assert_eq!(nat.texture.depth(), f.depth, "kept at the file's depth");
    assert_eq!((nat.depth, nat.space), (f.depth, f.space));
    let per = if f.depth == BitDepth::U16 { 2 } else { 1 };
    let lut = t.channels() * if per == 2 { 65536 } else { 256 } * 4;
    assert_eq!(nat.texture.bytes(), n as usize * per + lut);
    assert_eq!(f.texture.bytes(), n as usize * 4);
    (f, nat)
}

fn bits(v: Vec4) -> [u32; 4] {
    v.to_array().map(f32::to_bits)
}

/// Every reader of the two tables agrees bit for bit.
fn assert_same(f: &Texture, nat: &Texture, what: &str) {
    let (w, h, ch) = (f.width(), f.height(), f.channels());
    assert_eq!((nat.width(), nat.height(), nat.channels()), (w, h, ch));
    assert!(nat.data().is_none());
    let fd = f.data().unwrap();
    for (i, v) in fd.iter().enumerate() {
        assert_eq!(nat.sample(i).to_bits(), v.to_bits(), "{what}: sample {i}");
    }
    assert_eq!(f, nat, "{what}");
    assert_eq!(nat.clone().to_f32().data().unwrap(), fd, "{what}");
    let mut row = vec![0.0; w * ch];
    nat.samples_into(ch * w, &mut row);
    assert_eq!(&row[..], &fd[ch * w..2 * ch * w], "{what}");

    let mut next = rng(7);
    let mut pts: Vec<DVec2> = (0..400)
        .map(|_| {
            let r = |n: usize, k: u64| (k % 4096) as f64 / 4096.0 * 3.0 * n as f64 - n as f64;
            DVec2::new(r(w, next()), r(h, next()))
        })
        .collect();
    // Texel centres and edges, far points and non-finite ones.
    pts.extend((0..w).map(|x| DVec2::new(x as f64 + 0.5, 1.0)));
    pts.extend([
        DVec2::new(0.0, 0.0),
        DVec2::new(-0.0, h as f64),
        DVec2::new(1e12, -3e9),
        DVec2::new(f64::NAN, 0.5),
        DVec2::new(f64::INFINITY, 0.5),
    ]);
    for filter in Filter::ALL {
        for wrap in Wrap::ALL {
            let mode = WrapMode::uniform(wrap).with_border(Vec4::new(0.25, 0.5, 0.75, 1.0));
            let a = TableTexture::new(f.clone(), filter, mode);
            let b = TableTexture::new(nat.clone(), filter, mode);
            let at = format!("{what} {filter:?} {wrap:?}");
            for p in &pts {
                assert_eq!(
                    bits(a.interpolate(p.x, p.y)),
                    bits(b.interpolate(p.x, p.y)),
                    "{at} {p}"
                );
                let (ga, gb) = (a.interpolate_grad(p.x, p.y), b.interpolate_grad(p.x, p.y));
                assert_eq!(
                    [bits(ga.value), bits(ga.dx), bits(ga.dy)],
                    [bits(gb.value), bits(gb.dx), bits(gb.dy)],
                    "{at} grad {p}"
                );
            }
            let mut oa = vec![Vec4::ZERO; pts.len()];
            let mut ob = vec![Vec4::ONE; pts.len()];
            a.interpolate_many(&pts, &mut oa);
            b.interpolate_many(&pts, &mut ob);
            for (i, (x, y)) in oa.iter().zip(&ob).enumerate() {
                assert_eq!(bits(*x), bits(*y), "{at} batch {}", pts[i]);
            }
            for (gw, gh) in [(w * 2 + 1, h / 2 + 1), (w / 3 + 1, h * 3)] {
                let (sx, sy) = (w as f64 / gw as f64, h as f64 / gh as f64);
                let ga = a.interpolate_grid(gw, gh, sx, sy);
                let gb = b.interpolate_grid(gw, gh, sx, sy);
                assert!(
                    ga.iter().zip(&gb).all(|(x, y)| x.to_bits() == y.to_bits()),
                    "{at} grid {gw}x{gh}"
                );
            }
            let (ra, rb) = (
                resample(f, w * 2 - 1, h + 3, filter, mode).unwrap(),
                resample(nat, w * 2 - 1, h + 3, filter, mode).unwrap(),
            );
            assert_eq!(ra, rb, "{at} resample");
        }
    }
    let (ma, mb) = (
        MipMap::new(f.clone(), Filter::Bilinear, WrapMode::default()),
        MipMap::new(nat.clone(), Filter::Bilinear, WrapMode::default()),
    );
    for (i, p) in pts.iter().take(100).enumerate() {
        let uv = *p / DVec2::new(w as f64, h as f64);
        let d = (i as f64 * 0.37).exp2() / 64.0;
        assert_eq!(
            bits(ma.sample(uv, d, 0.0, 0.0, d)),
            bits(mb.sample(uv, d, 0.0, 0.0, d)),
            "{what} mipmap {uv} {d}"
        );
    }
    for depth in [BitDepth::U8, BitDepth::U16] {
        for space in [ColorSpace::Linear, ColorSpace::Srgb] {
            let o = SaveOptions {
                format: ImageFormat::Png,
                depth,
                space,
            };
            let p = Path::new("o.png");
            assert_eq!(
                encode(f, o, p).unwrap(),
                encode(nat, o, p).unwrap(),
                "{what} save"
            );
        }
    }
    assert_eq!(load::npy_bytes(f), load::npy_bytes(nat), "{what} npy");
}

#[test]
fn png_tables_at_native_depth_read_as_their_f32_tables() {
    for bits_ in [8, 16] {
        for ch in 1..=4 {
            for (space, chunk) in [
                (None, false),
                (None, true),
                (Some(ColorSpace::Srgb), false),
                (Some(ColorSpace::Linear), true),
            ] {
                let bytes = png(23, 17, ch, bits_, (bits_ * 10 + ch as u32) as u64, chunk);
                let (f, nat) = both(&bytes, ImageFormat::Png, space);
                let what = format!("png{bits_} ch{ch} {space:?} chunk {chunk} -> {:?}", f.space);
                assert_same(&f.texture, &nat.texture, &what);
            }
        }
    }
}

#[test]
fn npy_and_jpeg_tables_at_native_depth_read_as_their_f32_tables() {
    for bits_ in [8, 16] {
        for ch in [1, 2, 4] {
            let bytes = npy(19, 13, ch, bits_, 5);
            for space in [None, Some(ColorSpace::Srgb)] {
                let (f, nat) = both(&bytes, ImageFormat::Npy, space);
                assert_same(
                    &f.texture,
                    &nat.texture,
                    &format!("npy{bits_} ch{ch} {space:?}"),
                );
            }
        }
    }
    for grey in [true, false] {
        // Noise compresses badly in JPEG too: the file stays large
        // against the budget rule (checked in `both`).
        let bytes = jpeg(32, 24, grey, 9);
        let (f, nat) = both(&bytes, ImageFormat::Jpeg, None);
        assert_same(&f.texture, &nat.texture, &format!("jpeg grey {grey}"));
    }
}

/// An image whose `f32` table would not fit the budget loads at its
/// native depth instead of being refused; one that does not fit even so
/// is still refused before anything is allocated.
#[test]
fn native_depth_lets_a_large_image_fit_the_budget() {
    let bytes = png(256, 256, 4, 8, 3, false);
    let n = 256 * 256 * 4u64;
    let p = Path::new("big.png");
    // f32 would need the file plus 5 bytes a sample.
    let tight = MemoryBudget {
        bytes: bytes.len() as u64 + 3 * n,
    };
    let img = decode_with(&bytes, ImageFormat::Png, None, p, tight).unwrap();
    assert_eq!(img.texture.depth(), BitDepth::U8);
    assert_eq!(img.texture.bytes(), n as usize + 4 * 256 * 4);
    // Native 8-bit needs exactly the file plus 1 byte a sample: the
    // decoder's buffer becomes the table.
    let exact = MemoryBudget {
        bytes: bytes.len() as u64 + n,
    };
    let img = decode_with(&bytes, ImageFormat::Png, None, p, exact).unwrap();
    assert_eq!(img.texture.depth(), BitDepth::U8);
    let too_tight = MemoryBudget {
        bytes: bytes.len() as u64 + n - 1,
    };
    let e = decode_with(&bytes, ImageFormat::Png, None, p, too_tight).unwrap_err();
    assert!(matches!(e, TableError::OverBudget { .. }), "{e}");
    // The default budget keeps a table this small at f32 (the fast path).
    let img = decode_with(&bytes, ImageFormat::Png, None, p, MemoryBudget::DEFAULT).unwrap();
    assert_eq!(img.texture.depth(), BitDepth::F32);
}
