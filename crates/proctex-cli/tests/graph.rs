//! End-to-end tests of the description format through the real binary.

mod common;

use common::proctex;
use predicates::prelude::*;
use std::path::Path;

const GOOD: &str = "version = 1\nscale = 2.0\n[output]\ncolor = \"c\"\nheight = \"h\"\n[nodes.h]\ntype = \"fbm\"\nfrequency = 2\noctaves = 3\n[nodes.c]\ntype = \"grey\"\ninput = \"h\"\nscale = 0.5\noffset = 0.5\n";

#[test]
fn bakes_a_file_to_png_exr_npy() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("t.toml");
    std::fs::write(&f, GOOD).unwrap();
    for (out, extra) in [
        ("c.png", vec![]),
        ("h.png", vec!["--output-name", "height"]),
        ("c16.png", vec!["--depth", "16"]),
        ("h.exr", vec!["--output-name", "height"]),
        ("c.npy", vec![]),
    ] {
        let o = dir.path().join(out);
        proctex()
            .arg("bake")
            .arg(&f)
            .arg("-o")
            .arg(&o)
            .args(["--size", "24x16"])
            .args(&extra)
            .assert()
            .success();
        assert!(o.exists(), "{out}");
    }
    let png = image::open(dir.path().join("h.png")).unwrap();
    assert_eq!((png.width(), png.height()), (24, 16));
    assert!(
        matches!(png, image::DynamicImage::ImageLuma16(_)),
        "height defaults to 16-bit grey"
    );
    assert!(matches!(
        image::open(dir.path().join("c16.png")).unwrap(),
        image::DynamicImage::ImageRgb16(_)
    ));
    let npy = std::fs::read(dir.path().join("c.npy")).unwrap();
    let header = String::from_utf8_lossy(&npy[10..128]);
    assert!(
        header.contains("'shape': (16, 24, 3)") && header.contains("<f4"),
        "{header}"
    );
    assert_eq!(npy.len(), 128 + 16 * 24 * 3 * 4);
}

#[test]
fn description_errors_exit_2_with_location_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bad.toml");
    std::fs::write(&f, "version = 1\noutput = \"c\"\n[nodes.c]\ntype = \"grey\"\ninput = { type = \"perlni\" }\nscael = 2\n").unwrap();
    let o = dir.path().join("x.png");
    proctex()
        .arg("bake")
        .arg(&f)
        .arg("-o")
        .arg(&o)
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("bad.toml:5:18")
                .and(predicate::str::contains("did you mean `perlin`?"))
                .and(predicate::str::contains("bad.toml:6:1")),
        );
    assert!(!o.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary left behind"
    );
}

#[test]
fn set_overrides_are_validated() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("t.toml");
    std::fs::write(&f, GOOD).unwrap();
    let o = dir.path().join("x.png");
    proctex()
        .arg("bake")
        .arg(&f)
        .arg("-o")
        .arg(&o)
        .args(["--size", "8", "--set", "h.octaves=5"])
        .assert()
        .success();
    proctex()
        .arg("bake")
        .arg(&f)
        .arg("-o")
        .arg(&o)
        .args(["--size", "8", "--set", "h.octaves=99"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("octaves"));
}

#[test]
fn tileable_failure_names_the_node() {
    proctex()
        .args(["bake", "wood", "-o"])
        .arg(tempfile::tempdir().unwrap().path().join("w.png"))
        .arg("--tileable")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("node `wood` (wood)"));
}

/// `proctex show NAME` prints a file that bakes exactly the preset's pixels.
#[test]
fn show_then_bake_gives_the_preset() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["marble", "fbm", "checker", "perlin-3d"] {
        let out = proctex()
            .args(["show", name])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let f = dir.path().join(format!("{name}.toml"));
        std::fs::write(&f, &out).unwrap();
        let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
        proctex()
            .args(["bake", name, "--size", "32", "--seed", "3", "-o"])
            .arg(&a)
            .assert()
            .success();
        proctex()
            .arg("bake")
            .arg(&f)
            .args(["--size", "32", "--seed", "3", "-o"])
            .arg(&b)
            .assert()
            .success();
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(&b).unwrap(),
            "{name}"
        );
    }
}

#[test]
fn nodes_lists_the_registry() {
    proctex().arg("nodes").assert().success().stdout(
        predicate::str::contains("perlin (noise").and(predicate::str::contains("normal_map")),
    );
    proctex()
        .args(["nodes", "fbm"])
        .assert()
        .success()
        .stdout(predicate::str::contains("octaves"));
    proctex()
        .args(["nodes", "fmb"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("did you mean 'fbm'"));
}

#[test]
fn normal_map_of_a_preset() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("n.png");
    proctex()
        .args(["normalmap", "fbm", "--size", "16", "--tileable", "-o"])
        .arg(&o)
        .assert()
        .success();
    let img = image::open(&o).unwrap().to_rgb16();
    // Mostly facing up: blue near 1.
    let mean_b: f64 = img.pixels().map(|p| f64::from(p[2]) / 65535.0).sum::<f64>() / 256.0;
    assert!(mean_b > 0.7, "{mean_b}");
}

#[test]
fn oversized_exr_is_refused_with_the_memory_it_needs() {
    let dir = tempfile::tempdir().unwrap();
    proctex()
        .args(["bake", "fbm", "--size", "70000x70000", "-o"])
        .arg(dir.path().join("x.exr"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("GiB").and(predicate::str::contains("65536")));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// EXR streams in bands of whole 64-pixel tile rows: an image of two bands
/// with partial tiles on both axes holds exactly the values the NPY bake of
/// the same graph holds (both linear f32), scalar and RGB.
#[test]
fn streamed_exr_matches_npy_across_bands_and_partial_tiles() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("t.toml");
    std::fs::write(
        &f,
        "version = 1\nscale = 3.0\n[output]\ncolor = \"c\"\nheight = \"h\"\n[nodes.h]\ntype = \"add\"\na = { type = \"coordinate\", axis = \"x\" }\nb = { type = \"mul\", a = 0.001, b = { type = \"coordinate\", axis = \"y\" } }\n[nodes.c]\ntype = \"rgb\"\nr = \"h\"\ng = { type = \"coordinate\", axis = \"y\" }\nb = 0.25\n",
    )
    .unwrap();
    // 1100 x 1000: bands of 960 rows (2^20 / 1100 rounded up to tiles).
    let (w, h) = (1100usize, 1000usize);
    for (out, chans) in [("height", 1usize), ("color", 3)] {
        let exr = dir.path().join(format!("{out}.exr"));
        let npy = dir.path().join(format!("{out}.npy"));
        for o in [&exr, &npy] {
            proctex()
                .arg("bake")
                .arg(&f)
                .args(["--size", "1100x1000", "--output-name", out, "-o"])
                .arg(o)
                .assert()
                .success();
        }
        let bytes = std::fs::read(&npy).unwrap();
        let hl = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let want: Vec<f32> = bytes[10 + hl..]
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        assert_eq!(want.len(), w * h * chans);
        let img = exr::prelude::read_first_flat_layer_from_file(&exr).unwrap();
        assert_eq!(img.layer_data.size, exr::prelude::Vec2(w, h));
        let ch = &img.layer_data.channel_data.list;
        let names: Vec<String> = ch.iter().map(|c| c.name.to_string()).collect();
        let order: Vec<&str> = if chans == 1 {
            vec!["Y"]
        } else {
            vec!["R", "G", "B"]
        };
        for (k, name) in order.iter().enumerate() {
            let c = &ch[names.iter().position(|n| n == name).expect(name)];
            for i in 0..w * h {
                let v = c.sample_data.value_by_flat_index(i).to_f32();
                assert_eq!(
                    v.to_bits(),
                    want[i * chans + k].to_bits(),
                    "{out} {name} pixel {i}"
                );
            }
        }
    }
}

/// An `image` node's relative path is relative to the description file, not
/// to the working directory; a bad path is reported at the `path` value and
/// leaves no output file.
#[test]
fn image_paths_are_relative_to_the_description_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("desc/tex")).unwrap();
    let img = image::RgbImage::from_fn(4, 4, |x, y| {
        image::Rgb([(x * 60) as u8, (y * 60) as u8, 128])
    });
    img.save(dir.path().join("desc/tex/a.png")).unwrap();
    let f = dir.path().join("desc/t.toml");
    std::fs::write(
        &f,
        "version = 1\noutput = \"i\"\n[nodes.i]\ntype = \"image\"\npath = \"tex/a.png\"\nfilter = \"nearest\"\n",
    )
    .unwrap();
    // Baked from the folder above the description, as a relative path.
    let bake = |out: &Path| {
        proctex()
            .current_dir(dir.path())
            .args(["bake", "desc/t.toml", "--size", "4", "-o"])
            .arg(out)
            .assert()
    };
    let out = dir.path().join("o.png");
    bake(&out).success();
    let baked = image::open(&out).unwrap().to_rgb8();
    assert_eq!(baked, img, "nearest at texel centres reproduces the image");
    std::fs::write(
        &f,
        "version = 1\noutput = \"i\"\n[nodes.i]\ntype = \"image\"\npath = \"tex/nope.png\"\n",
    )
    .unwrap();
    let out2 = dir.path().join("o2.png");
    bake(&out2).code(2).stderr(
        predicate::str::contains("desc/t.toml:5:8").and(predicate::str::contains("nope.png")),
    );
    assert!(!out2.exists());
}
