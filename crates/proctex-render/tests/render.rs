//! End-to-end renders: determinism across thread counts and golden hashes
//! of tiny renders of the built-in scenes.
//!
//! Golden hashes: SHA-256 of the 8-bit sRGB bytes. On a mismatch the image
//! is written to `<target tmp>/golden-render/<name>.ppm`; set
//! `PROCTEX_BLESS=1` to print the new hashes (then update the table
//! deliberately).

use proctex_render::scene::presets;
use proctex_render::{render, Image, RenderOptions};
use sha2::{Digest, Sha256};

fn render_in(threads: usize, name: &str, w: u32, h: u32, spp: u32) -> Image {
    let scene = presets::find(name)
        .unwrap()
        .build(proctex::Seed(0))
        .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        render(
            &scene,
            &RenderOptions {
                width: w,
                height: h,
                spp,
                seed: 0,
            },
            None,
        )
        .unwrap()
    })
}

fn hash(img: &Image) -> String {
    let d = Sha256::digest(img.to_srgb8());
    d.iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn same_image_for_any_thread_count() {
    for name in ["basic", "lecture"] {
        let a = render_in(1, name, 40, 24, 2);
        let b = render_in(3, name, 40, 24, 2);
        let bits = |i: &Image| {
            i.pixels
                .iter()
                .flat_map(|p| p.to_array().map(f32::to_bits))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b), "{name}");
    }
}

#[test]
fn renders_are_plausible() {
    // Not black, not blown out, no NaN: mean brightness in a sane range.
    for name in ["basic", "lecture", "mappings", "aliasing"] {
        let img = render_in(2, name, 48, 32, 1);
        let mean: f32 = img.pixels.iter().map(|p| p.x + p.y + p.z).sum::<f32>()
            / (3.0 * img.pixels.len() as f32);
        assert!(img.pixels.iter().all(|p| p.is_finite()), "{name}");
        assert!(mean > 0.03 && mean < 0.95, "{name}: mean {mean}");
    }
}

#[test]
fn golden_hashes_of_tiny_renders() {
    let golden = [
        (
            "basic",
            "eed620adc87e299d56415d7208caf3807dab1071a1666d81ab965df1fa12dd96",
        ),
        (
            "aliasing",
            "d2d9a4eea5c61f2ec640a859ac7476afb0442153a21589990b784253fcd17cff",
        ),
        (
            "mappings",
            "4f51144526424b927c06c072f3424114736e8a125d8bab0eedfed099d5483011",
        ),
    ];
    let update = std::env::var_os("PROCTEX_BLESS").is_some();
    let mut bad = Vec::new();
    for (name, want) in golden {
        let img = render_in(2, name, 48, 32, 2);
        let got = hash(&img);
        if got != want {
            let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("golden-render");
            std::fs::create_dir_all(&dir).unwrap();
            let mut ppm = format!("P6\n{} {}\n255\n", img.width, img.height).into_bytes();
            ppm.extend(img.to_srgb8());
            let path = dir.join(format!("{name}.ppm"));
            std::fs::write(&path, ppm).unwrap();
            bad.push(format!("{name}: got {got} (image at {})", path.display()));
        }
    }
    if update {
        eprintln!("{}", bad.join("\n"));
        return;
    }
    assert!(bad.is_empty(), "golden hash mismatch:\n{}", bad.join("\n"));
}

/// The example scenes in docs/examples load (their descriptions included)
/// and render.
#[test]
fn docs_example_scenes_load_and_render() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/examples");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        let src = std::fs::read_to_string(&path).unwrap();
        if !src.lines().any(|l| l.trim() == "[camera]") {
            continue;
        }
        let scene = proctex_render::scene::file::load(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let opts = RenderOptions {
            width: 16,
            height: 10,
            spp: 1,
            seed: 0,
        };
        let img = render(&scene, &opts, None).unwrap();
        assert!(img.pixels.iter().all(|p| p.is_finite()));
        n += 1;
    }
    assert!(n >= 1);
}
