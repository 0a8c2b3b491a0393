//! End-to-end tests of the description format through the real binary.

use assert_cmd::Command;
use predicates::prelude::*;

fn proctex() -> Command {
    Command::cargo_bin("proctex").unwrap()
}

const GOOD: &str = "version = 1\nscale = 2.0\n[output]\ncolor = \"c\"\nheight = \"h\"\n[nodes.h]\ntype = \"fbm\"\nfrequency = 2\noctaves = 3\n[nodes.c]\ntype = \"grey\"\ninput = \"h\"\nscale = 0.5\noffset = 0.5\n";

#[test]
fn bakes_a_file_to_png_exr_npy() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("t.toml");
    std::fs::write(&f, GOOD).unwrap();
    for (out, extra) in [
        ("c.png", vec![]),
        ("h.png", vec!["--output", "height"]),
        ("c16.png", vec!["--depth", "16"]),
        ("h.exr", vec!["--output", "height"]),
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
    proctex()
        .args(["bake", "fbm", "--size", "40000x40000", "-o"])
        .arg(tempfile::tempdir().unwrap().path().join("x.exr"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("GiB"));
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
    let out = dir.path().join("o.png");
    proctex()
        .current_dir(dir.path())
        .args(["bake", "desc/t.toml", "--size", "4", "-o"])
        .arg(&out)
        .assert()
        .success();
    let baked = image::open(&out).unwrap().to_rgb8();
    assert_eq!(baked, img, "nearest at texel centres reproduces the image");
    std::fs::write(
        &f,
        "version = 1\noutput = \"i\"\n[nodes.i]\ntype = \"image\"\npath = \"tex/nope.png\"\n",
    )
    .unwrap();
    let out2 = dir.path().join("o2.png");
    proctex()
        .current_dir(dir.path())
        .args(["bake", "desc/t.toml", "--size", "4", "-o"])
        .arg(&out2)
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("desc/t.toml:5:8").and(predicate::str::contains("nope.png")),
        );
    assert!(!out2.exists());
}
