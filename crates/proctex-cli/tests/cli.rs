//! End-to-end tests of the real `proctex` binary, bad inputs included.

mod common;

use common::{only_files, proctex};
use predicates::prelude::*;
use std::path::Path;

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

#[test]
fn version_and_help() {
    proctex()
        .arg("--version")
        .assert()
        .success()
        .stdout(predicate::str::contains(env!("CARGO_PKG_VERSION")));
    for sub in ["list", "bake", "gallery"] {
        proctex()
            .args([sub, "--help"])
            .assert()
            .success()
            .stdout(predicate::str::contains("Usage"));
    }
}

#[test]
fn list_prints_every_required_preset() {
    let out = proctex()
        .arg("list")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    for name in [
        "checker",
        "stripes",
        "white-noise",
        "white-noise-table",
        "value-noise",
        "value-noise-bspline",
        "perlin",
        "perlin-value",
        "improved-perlin",
        "perlin-3d",
        "improved-perlin-3d",
        "fbm",
        "turbulence",
        "ridged",
        "clouds",
        "wood",
        "marble",
        "mandelbrot",
        "julia",
        "fbm-tileable",
    ] {
        assert!(
            text.lines()
                .any(|l| l.split_whitespace().next() == Some(name) && l.len() > name.len() + 4),
            "missing or undescribed preset {name}"
        );
    }
}

#[test]
fn bake_writes_a_png_of_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.png");
    proctex()
        .args(["bake", "checker", "-o"])
        .arg(&out)
        .args(["--size", "40x24"])
        .assert()
        .success();
    assert_eq!(png_size(&out), (40, 24));
    only_files(dir.path(), &["c.png"]);
}

#[test]
fn bake_is_identical_for_any_thread_count_and_run() {
    let dir = tempfile::tempdir().unwrap();
    let mut outs = Vec::new();
    for (i, threads) in ["1", "2", "3", "1"].iter().enumerate() {
        let out = dir.path().join(format!("m{i}.png"));
        proctex()
            .args([
                "bake",
                "marble",
                "--size",
                "64x48",
                "--seed",
                "7",
                "--threads",
                threads,
                "-o",
            ])
            .arg(&out)
            .assert()
            .success();
        outs.push(std::fs::read(&out).unwrap());
    }
    assert!(outs.windows(2).all(|w| w[0] == w[1]));
}

#[test]
fn seeds_change_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    let b = dir.path().join("b.png");
    proctex()
        .args(["bake", "perlin", "--size", "32", "--seed", "1", "-o"])
        .arg(&a)
        .assert()
        .success();
    proctex()
        .args(["bake", "perlin", "--size", "32", "--seed", "2", "-o"])
        .arg(&b)
        .assert()
        .success();
    assert_ne!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

#[test]
fn unknown_preset_is_exit_2_with_suggestion_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    proctex()
        .args(["bake", "marbel", "-o"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("unknown preset 'marbel'")
                .and(predicate::str::contains("marble")),
        );
    only_files(dir.path(), &[]);
}

#[test]
fn bad_sizes_are_exit_2_and_name_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    for size in [
        "0x10",
        "10x0",
        "abc",
        "12xq",
        "-5x5",
        "100000x2",
        "65537x10",
        "70000x70000",
        "",
    ] {
        proctex()
            .args(["bake", "checker", "--size", size, "-o"])
            .arg(&out)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--size"));
    }
    only_files(dir.path(), &[]);
}

#[test]
fn unwritable_output_is_exit_2_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/dir/x.png");
    proctex()
        .args(["bake", "checker", "--size", "8", "-o"])
        .arg(&missing)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("cannot write"));
    only_files(dir.path(), &[]);
    // An output that is a directory.
    proctex()
        .args(["bake", "checker", "--size", "8", "-o"])
        .arg(dir.path())
        .assert()
        .code(2);
    only_files(dir.path(), &[]);
}

#[test]
fn unsupported_extension_is_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    proctex()
        .args(["bake", "checker", "--size", "8", "-o"])
        .arg(dir.path().join("x.bmp"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("allowed"));
    only_files(dir.path(), &[]);
}

#[test]
fn bad_scale_is_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    for s in ["0", "-1", "nan", "inf"] {
        proctex()
            .args(["bake", "checker", "--size", "8", "--scale", s, "-o"])
            .arg(dir.path().join("x.png"))
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--scale"));
    }
    only_files(dir.path(), &[]);
}

#[test]
fn gallery_writes_every_preset_and_an_index() {
    let dir = tempfile::tempdir().unwrap();
    proctex()
        .args(["gallery", "--size", "16", "-o"])
        .arg(dir.path())
        .assert()
        .success();
    let index = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    let names = proctex()
        .args(["list", "--names"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    for name in String::from_utf8(names).unwrap().lines() {
        let png = dir.path().join(format!("{name}.png"));
        assert_eq!(png_size(&png), (16, 16), "{name}");
        assert!(
            index.contains(&format!("proctex bake {name} ")),
            "{name} missing from index.html"
        );
        if !name.starts_with("mat-") {
            continue;
        }
        // A material: its 2x2 albedo tile is one half-size bake repeated
        // (the four quadrants are equal), its sphere picture and the scene
        // it was rendered from are there.
        let tile = image::open(dir.path().join(format!("{name}-tile.png")))
            .unwrap()
            .to_rgb8();
        assert_eq!(tile.dimensions(), (16, 16), "{name}");
        for (x, y) in (0..8).flat_map(|y| (0..8).map(move |x| (x, y))) {
            let p = tile.get_pixel(x, y);
            for (dx, dy) in [(8, 0), (0, 8), (8, 8)] {
                assert_eq!(p, tile.get_pixel(x + dx, y + dy), "{name} tile at {x},{y}");
            }
        }
        assert_eq!(
            png_size(&dir.path().join(format!("{name}-sphere.png"))),
            (16, 16),
            "{name}"
        );
        let scene =
            std::fs::read_to_string(dir.path().join(format!("{name}-sphere.toml"))).unwrap();
        for map in ["albedo", "roughness", "ao", "normal"] {
            assert!(
                scene.contains(&format!("output = \"{map}\"")),
                "{name}: {map} not in the sphere scene"
            );
        }
        assert!(index.contains(&format!("{name}-sphere.png")), "{name}");
    }
}
