//! Table-texture sampling and magnification against the `image` crate
//! (and `fast_image_resize` for resizing), on the same RGBA f32 data.
//!
//! - Random-point sampling: 2^20 random points over a 256 x 256 RGBA f32
//!   table (1 MiB, cache-resident), single thread, our
//!   `TableTexture::interpolate` (bilinear, bicubic; clamp wrap) against
//!   `image::imageops::interpolate_bilinear` on an `Rgba32FImage` holding
//!   the same texels, at the same points (image's pixel centres are at
//!   integers, ours at `i + 0.5`: image is given `x - 0.5`). image 0.25 has
//!   no point bicubic sampler, so our bicubic is listed against its
//!   bilinear (a lower bar for image: 4 texels instead of 16).
//! - Magnification: 512 x 512 -> 2048 x 2048 RGBA f32, our
//!   `table::resample` (1 and 2 threads) against
//!   `image::imageops::resize` (Triangle = bilinear, CatmullRom = our
//!   bicubic; single-threaded) and `fast_image_resize` (convolution with
//!   the same filters, F32x4 pixels, single-threaded).
//!
//! Run: `cargo bench -p proctex-bench --bench sampling`

mod util;

use criterion::{criterion_group, criterion_main, Criterion};
use fast_image_resize as fr;
use image::{imageops, Rgba, Rgba32FImage};
use proctex::glam::Vec4;
use proctex::table::{resample, Filter, TableTexture, Texture, Wrap, WrapMode};
use std::hint::black_box;

const SIDE: usize = 256;
const POINTS: usize = 1 << 20;
const SRC: usize = 512;
const DST: usize = 2048;

fn xorshift(seed: u32) -> impl FnMut() -> f32 {
    let mut s = seed | 1;
    move || {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        (s >> 8) as f32 / (1 << 24) as f32
    }
}

fn table(side: usize, seed: u32) -> (Texture, Rgba32FImage) {
    let mut r = xorshift(seed);
    let t = Texture::from_fn(side, side, 4, |_, _| Vec4::new(r(), r(), r(), r())).unwrap();
    let img = Rgba32FImage::from_raw(side as u32, side as u32, t.data().to_vec()).unwrap();
    (t, img)
}

fn benches(c: &mut Criterion) {
    let (tex, img) = table(SIDE, 7);
    // Points where both conventions are inside the table (image returns
    // None beyond its outer pixel centres).
    let mut r = xorshift(99);
    let lim = (SIDE - 1) as f32;
    let pts: Vec<(f32, f32)> = (0..POINTS)
        .map(|_| (0.5 + r() * lim, 0.5 + r() * lim))
        .collect();
    let bilinear = TableTexture::new(
        tex.clone(),
        Filter::Bilinear,
        WrapMode::uniform(Wrap::Clamp),
    );
    let bicubic = TableTexture::new(tex.clone(), Filter::Bicubic, WrapMode::uniform(Wrap::Clamp));
    // Same data, same points, same answers (up to rounding).
    let mut worst = 0.0f32;
    for &(x, y) in pts.iter().take(10_000) {
        let a = bilinear.interpolate(x as f64, y as f64);
        let b = imageops::interpolate_bilinear(&img, x - 0.5, y - 0.5)
            .unwrap()
            .0;
        worst = worst.max((a - Vec4::from_array(b)).abs().max_element());
    }
    assert!(worst < 1e-4, "bilinear disagrees with image: {worst}");

    let pool1 = util::pool(1);
    util::run(c, "sample", "proctex-bilinear", 3, || {
        let mut acc = Vec4::ZERO;
        for &(x, y) in &pts {
            acc += bilinear.interpolate(x as f64, y as f64);
        }
        black_box(acc);
    });
    util::run(c, "sample", "proctex-bicubic", 3, || {
        let mut acc = Vec4::ZERO;
        for &(x, y) in &pts {
            acc += bicubic.interpolate(x as f64, y as f64);
        }
        black_box(acc);
    });
    util::run(c, "sample", "image-bilinear", 3, || {
        let mut acc = Vec4::ZERO;
        for &(x, y) in &pts {
            let p: Rgba<f32> = imageops::interpolate_bilinear(&img, x - 0.5, y - 0.5).unwrap();
            acc += Vec4::from_array(p.0);
        }
        black_box(acc);
    });

    // Magnification.
    let (src, src_img) = table(SRC, 11);
    let clamp = WrapMode::uniform(Wrap::Clamp);
    let fr_src = fr::images::Image::from_vec_u8(
        SRC as u32,
        SRC as u32,
        src.data().iter().flat_map(|v| v.to_le_bytes()).collect(),
        fr::PixelType::F32x4,
    )
    .unwrap();
    let mut diffs = Vec::new();
    for (filter, ifilter, ffilter, tag) in [
        (
            Filter::Bilinear,
            imageops::FilterType::Triangle,
            fr::FilterType::Bilinear,
            "bilinear",
        ),
        (
            Filter::Bicubic,
            imageops::FilterType::CatmullRom,
            fr::FilterType::CatmullRom,
            "bicubic",
        ),
    ] {
        for t in [1, 2] {
            let pool = util::pool(t);
            util::run(
                c,
                &format!("magnify-{tag}"),
                &format!("proctex-{t}t"),
                4,
                || {
                    black_box(pool.install(|| resample(&src, DST, DST, filter, clamp).unwrap()));
                },
            );
        }
        util::run(c, &format!("magnify-{tag}"), "image-1t", 4, || {
            black_box(imageops::resize(&src_img, DST as u32, DST as u32, ifilter));
        });
        let mut dst = fr::images::Image::new(DST as u32, DST as u32, fr::PixelType::F32x4);
        let mut resizer = fr::Resizer::new();
        let opts = fr::ResizeOptions::new().resize_alg(fr::ResizeAlg::Convolution(ffilter));
        util::run(
            c,
            &format!("magnify-{tag}"),
            "fast_image_resize-1t",
            4,
            || {
                pool1.install(|| resizer.resize(&fr_src, &mut dst, &opts).unwrap());
                black_box(dst.buffer());
            },
        );
        // How far apart the three results are (same filter, same data).
        let ours = resample(&src, DST, DST, filter, clamp).unwrap();
        let theirs = imageops::resize(&src_img, DST as u32, DST as u32, ifilter);
        let d_img = ours
            .data()
            .iter()
            .zip(theirs.as_raw())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        let d_fr = ours
            .data()
            .iter()
            .zip(dst.buffer().chunks_exact(4))
            .map(|(a, b)| (a - f32::from_le_bytes(b.try_into().unwrap())).abs())
            .fold(0.0f32, f32::max);
        diffs.push((tag, d_img, d_fr));
    }

    util::header("sampling");
    let ns = |g: &str, n: &str| util::best(g, n) * 1e9 / POINTS as f64;
    let (pb, pc, ib) = (
        ns("sample", "proctex-bilinear"),
        ns("sample", "proctex-bicubic"),
        ns("sample", "image-bilinear"),
    );
    println!("random points, 256x256 RGBA f32, 1 thread (ns per sample):");
    println!(
        "  proctex bilinear {pb:.2} ns, image interpolate_bilinear {ib:.2} ns: {:.2}x",
        ib / pb
    );
    println!(
        "  proctex bicubic  {pc:.2} ns ({:.2}x image's *bilinear*; image has no point bicubic)",
        ib / pc
    );
    println!("magnify 512x512 -> 2048x2048 RGBA f32 (ms):");
    for (tag, d_img, d_fr) in diffs {
        let g = format!("magnify-{tag}");
        let (p1, p2) = (util::best(&g, "proctex-1t"), util::best(&g, "proctex-2t"));
        let (im, f) = (
            util::best(&g, "image-1t"),
            util::best(&g, "fast_image_resize-1t"),
        );
        println!(
            "  {tag:<8} proctex 1t {:.1} ms, 2t {:.1} ms | image {:.1} ms ({:.2}x vs 1t, {:.2}x vs 2t) | fast_image_resize {:.1} ms ({:.2}x vs 1t)",
            p1 * 1e3,
            p2 * 1e3,
            im * 1e3,
            im / p1,
            im / p2,
            f * 1e3,
            f / p1
        );
        println!(
            "           max |ours - image| {d_img:.2e}, max |ours - fast_image_resize| {d_fr:.2e}"
        );
    }
}

criterion_group!(sampling_benches, benches);
criterion_main!(sampling_benches);
