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
//!   bilinear (a lower bar for image: 4 texels instead of 16). The peer
//!   for bicubic is `imageproc`'s Catmull-Rom (`Interpolation::Bicubic`,
//!   `Border::Replicate` = clamp): its point sampler is private, so it runs
//!   through `warp_into_with` with a mapping that returns the same points
//!   (it also writes each result to a 1024 x 1024 output image). Batch
//!   contenders: `TableTexture::interpolate_many` over chunks of 1024
//!   points into a reused buffer, summed (the per-point contenders sum
//!   their results too).
//! - Magnification: 512 x 512 -> 2048 x 2048 RGBA f32, clamp wrap, our
//!   `table::resample` (fresh output) and `table::resample_into` (reused
//!   output, as fast_image_resize's bench uses it), 1 and 2 threads,
//!   against `image::imageops::resize` (Triangle = bilinear, CatmullRom =
//!   our bicubic; single-threaded) and `fast_image_resize` (convolution
//!   with the same filters, no alpha premultiplication, F32x4 pixels,
//!   single-threaded, reused output; plus its U8x4 path on the same texels
//!   quantised, for reference: proctex resamples in f32 only). The bench
//!   asserts that all three agree to 1e-5 away from the edges (where the
//!   edge handling differs) and prints the differences.
//!
//! Run: `cargo bench -p proctex-bench --bench sampling`

mod util;

use criterion::{criterion_group, criterion_main, Criterion};
use fast_image_resize as fr;
use image::{imageops, Rgba, Rgba32FImage};
use imageproc::geometric_transformations::{warp_into_with, Border, Interpolation};
use proctex::glam::{DVec2, Vec4};
use proctex::table::{resample, resample_into, Filter, TableTexture, Texture, Wrap, WrapMode};
use std::hint::black_box;

const SIDE: usize = 256;
const POINTS: usize = 1 << 20;
/// Points per `interpolate_many` call in the batch contenders.
const CHUNK: usize = 1024;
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
    let img = Rgba32FImage::from_raw(side as u32, side as u32, t.data().unwrap().to_vec()).unwrap();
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

    // Batch contenders: the same points as f64 pairs (converted once).
    let dpts: Vec<DVec2> = pts
        .iter()
        .map(|&(x, y)| DVec2::new(x as f64, y as f64))
        .collect();
    for (tt, name) in [
        (&bilinear, "proctex-bilinear-batch"),
        (&bicubic, "proctex-bicubic-batch"),
    ] {
        let mut buf = vec![Vec4::ZERO; CHUNK];
        util::run(c, "sample", name, 3, || {
            let mut acc = Vec4::ZERO;
            for p in dpts.chunks(CHUNK) {
                let o = &mut buf[..p.len()];
                tt.interpolate_many(p, o);
                for v in o.iter() {
                    acc += *v;
                }
            }
            black_box(acc);
        });
        // Bit for bit the per-point results.
        let mut o = vec![Vec4::ZERO; 4096];
        tt.interpolate_many(&dpts[..4096], &mut o);
        for (p, v) in dpts.iter().zip(&o) {
            assert_eq!(*v, tt.interpolate(p.x, p.y), "batch differs at {p}");
        }
    }
    // imageproc's Catmull-Rom through a warp whose mapping returns the
    // points (output pixel (i, j) <- point j * 1024 + i).
    let side = 1 << (POINTS.trailing_zeros() / 2);
    let mut warped = Rgba32FImage::new(side as u32, side as u32);
    let mapping = |i: f32, j: f32| {
        let (x, y) = pts[j as usize * side + i as usize];
        (x - 0.5, y - 0.5)
    };
    let warp = |out: &mut Rgba32FImage| {
        warp_into_with(
            &img,
            mapping,
            Interpolation::Bicubic,
            Border::Replicate,
            out,
        );
    };
    warp(&mut warped);
    let worst_bc = pts
        .iter()
        .zip(warped.pixels())
        .take(10_000)
        .map(|(&(x, y), p)| {
            let a = bicubic.interpolate(x as f64, y as f64);
            (a - Vec4::from_array(p.0)).abs().max_element()
        })
        .fold(0.0f32, f32::max);
    assert!(
        worst_bc < 1e-4,
        "bicubic disagrees with imageproc: {worst_bc}"
    );
    util::run(c, "sample", "imageproc-bicubic", 3, || {
        warp(&mut warped);
        black_box(warped.as_raw());
    });

    // Magnification. Texels in [0.4, 0.6): image clamps each of its two
    // passes to [0, 1], and Catmull-Rom overshoots (by at most 1/8 of the
    // range per pass), so on full-range data its bicubic would differ from
    // the filter for reasons other than arithmetic.
    let (src, _) = table(SRC, 11);
    let src = Texture::new(
        SRC,
        SRC,
        4,
        src.data().unwrap().iter().map(|v| 0.4 + 0.2 * v).collect(),
    )
    .unwrap();
    let src_img =
        Rgba32FImage::from_raw(SRC as u32, SRC as u32, src.data().unwrap().to_vec()).unwrap();
    let clamp = WrapMode::uniform(Wrap::Clamp);
    let fr_src = fr::images::Image::from_vec_u8(
        SRC as u32,
        SRC as u32,
        src.data()
            .unwrap()
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect(),
        fr::PixelType::F32x4,
    )
    .unwrap();
    // The same texels quantised to RGBA8, for fast_image_resize's u8 path.
    let fr_src8 = fr::images::Image::from_vec_u8(
        SRC as u32,
        SRC as u32,
        src.data()
            .unwrap()
            .iter()
            .map(|v| (v * 255.0).round() as u8)
            .collect(),
        fr::PixelType::U8x4,
    )
    .unwrap();
    let mut diffs = Vec::new();
    let mut reused = Texture::new(DST, DST, 4, vec![0.0; DST * DST * 4]).unwrap();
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
        let group = format!("magnify-{tag}");
        for t in [1, 2] {
            let pool = util::pool(t);
            util::run(c, &group, &format!("proctex-{t}t"), 4, || {
                black_box(pool.install(|| resample(&src, DST, DST, filter, clamp).unwrap()));
            });
            util::run(c, &group, &format!("proctex-into-{t}t"), 4, || {
                pool.install(|| resample_into(&src, filter, clamp, &mut reused).unwrap());
                black_box(reused.data().unwrap());
            });
        }
        util::run(c, &group, "image-1t", 4, || {
            black_box(imageops::resize(&src_img, DST as u32, DST as u32, ifilter));
        });
        // Plain convolution: no alpha premultiplication (its default would
        // divide by the filtered alpha, which is not the same filter).
        let opts = fr::ResizeOptions::new()
            .resize_alg(fr::ResizeAlg::Convolution(ffilter))
            .use_alpha(false);
        let mut dst = fr::images::Image::new(DST as u32, DST as u32, fr::PixelType::F32x4);
        let mut dst8 = fr::images::Image::new(DST as u32, DST as u32, fr::PixelType::U8x4);
        let mut resizer = fr::Resizer::new();
        util::run(c, &group, "fast_image_resize-1t", 4, || {
            pool1.install(|| resizer.resize(&fr_src, &mut dst, &opts).unwrap());
            black_box(dst.buffer());
        });
        util::run(c, &group, "fast_image_resize-u8-1t", 4, || {
            pool1.install(|| resizer.resize(&fr_src8, &mut dst8, &opts).unwrap());
            black_box(dst8.buffer());
        });
        // How far apart the results are (same filter, same data), over the
        // interior (every tap inside the source on both axes: output texels
        // 8..DST-8) and over the whole image. At the edges the filters
        // differ: we clamp (repeat the edge texel), image and
        // fast_image_resize cut the kernel off and renormalise it.
        // Computed again here, untimed, so the checks hold when a filter
        // argument skipped the timed runs.
        resample_into(&src, filter, clamp, &mut reused).unwrap();
        resizer.resize(&fr_src, &mut dst, &opts).unwrap();
        let ours = resample(&src, DST, DST, filter, clamp).unwrap();
        assert!(ours == reused, "resample_into differs from resample");
        let theirs_img = imageops::resize(&src_img, DST as u32, DST as u32, ifilter);
        let theirs_fr: Vec<f32> = dst
            .buffer()
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
            .collect();
        let worst = |other: &[f32], margin: usize| {
            let mut m = 0.0f32;
            for y in margin..DST - margin {
                for x in margin..DST - margin {
                    for ch in 0..4 {
                        let e = (y * DST + x) * 4 + ch;
                        m = m.max((ours.data().unwrap()[e] - other[e]).abs());
                    }
                }
            }
            m
        };
        let d = [
            worst(theirs_img.as_raw(), 8),
            worst(theirs_img.as_raw(), 0),
            worst(&theirs_fr, 8),
            worst(&theirs_fr, 0),
        ];
        // Interior agreement: the same filter up to f32 rounding of the
        // weights and sums (image computes its weights in f32,
        // fast_image_resize in f64).
        assert!(
            d[0] < 1e-5,
            "{tag}: interior differs from image by {}",
            d[0]
        );
        assert!(
            d[2] < 1e-5,
            "{tag}: interior differs from fast_image_resize by {}",
            d[2]
        );
        diffs.push((tag, d));
    }

    util::header("sampling");
    let ns = |g: &str, n: &str| util::best(g, n) * 1e9 / POINTS as f64;
    let (pb, pc, ib) = (
        ns("sample", "proctex-bilinear"),
        ns("sample", "proctex-bicubic"),
        ns("sample", "image-bilinear"),
    );
    let (pbb, pcb, ipc) = (
        ns("sample", "proctex-bilinear-batch"),
        ns("sample", "proctex-bicubic-batch"),
        ns("sample", "imageproc-bicubic"),
    );
    println!("random points, 256x256 RGBA f32, 1 thread (ns per sample):");
    println!("  image interpolate_bilinear {ib:.2} ns, imageproc bicubic (warp) {ipc:.2} ns");
    println!(
        "  proctex bilinear per point {pb:.2} ns ({:.2}x image), batch {pbb:.2} ns ({:.2}x image)",
        ib / pb,
        ib / pbb
    );
    println!(
        "  proctex bicubic  per point {pc:.2} ns ({:.2}x imageproc bicubic, {:.2}x image bilinear), batch {pcb:.2} ns ({:.2}x imageproc bicubic, {:.2}x image bilinear)",
        ipc / pc,
        ib / pc,
        ipc / pcb,
        ib / pcb
    );
    println!(
        "  bilinear agrees with image to {worst:.1e}, bicubic with imageproc to {worst_bc:.1e}"
    );
    println!("magnify 512x512 -> 2048x2048 RGBA f32 (ms; `into`: output buffer reused):");
    for (tag, d) in diffs {
        let g = format!("magnify-{tag}");
        let ms = |n: &str| util::best(&g, n) * 1e3;
        let (p1, p2, i1, i2) = (
            ms("proctex-1t"),
            ms("proctex-2t"),
            ms("proctex-into-1t"),
            ms("proctex-into-2t"),
        );
        let (im, f, f8) = (
            ms("image-1t"),
            ms("fast_image_resize-1t"),
            ms("fast_image_resize-u8-1t"),
        );
        println!(
            "  {tag:<8} proctex resample 1t {p1:.1} ms, 2t {p2:.1} ms | resample_into 1t {i1:.1} ms, 2t {i2:.1} ms"
        );
        println!(
            "           image {im:.1} ms: {:.2}x (1t), {:.2}x (2t); into {:.2}x (1t), {:.2}x (2t)",
            im / p1,
            im / p2,
            im / i1,
            im / i2
        );
        println!(
            "           fast_image_resize f32 {f:.1} ms: {:.2}x (resample 1t), {:.2}x (into 1t), {:.2}x (into 2t); its u8 path {f8:.1} ms",
            f / p1,
            f / i1,
            f / i2
        );
        println!(
            "           max |ours - image| interior {:.1e} (all {:.2e}); max |ours - fast_image_resize| interior {:.1e} (all {:.2e})",
            d[0], d[1], d[2], d[3]
        );
    }
}

criterion_group!(sampling_benches, benches);
criterion_main!(sampling_benches);
