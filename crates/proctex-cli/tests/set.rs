//! `proctex bake -o 'DIR/NAME_{output}.EXT'`: map sets on the real binary.
//! A set baked in one pass equals each map baked alone byte for byte (PNG,
//! EXR and NPY), `--map` picks a map's format, `--normalize` remaps scalar
//! maps onto [0, 1], clipping PNG maps warn (or fail under `--strict`), and
//! every bad set is refused with exit code 2 and no file at all.

mod common;

use assert_cmd::assert::Assert;
use common::{files, proctex};
use predicates::prelude::*;
use std::ffi::OsStr;
use std::path::Path;

/// Runs `proctex bake SRC ARGS... -o OUT` and returns its outcome to check.
fn bake(src: impl AsRef<OsStr>, args: &[&str], out: impl AsRef<OsStr>) -> Assert {
    proctex()
        .arg("bake")
        .arg(src)
        .args(args)
        .arg("-o")
        .arg(out)
        .assert()
}

/// A material: one fbm height shared by a colour, a normal map and a
/// roughness remap; the height itself spans about [-0.6, 0.6]. The graph
/// crate's set tests read the same file.
const MATERIAL: &str = include_str!("../../proctex-graph/tests/material.toml");

fn material(dir: &Path) -> String {
    let p = dir.join("stone.toml");
    std::fs::write(&p, MATERIAL).unwrap();
    p.to_str().unwrap().to_owned()
}

#[test]
fn a_set_equals_its_maps_baked_one_by_one() {
    let dir = tempfile::tempdir().unwrap();
    let src = material(dir.path());
    let out = dir.path().join("set");
    std::fs::create_dir(&out).unwrap();
    let template = out.join("stone_{output}.png");
    let args = ["-q", "--size", "97x61", "--seed", "5"];
    let maps = ["--map", "roughness=npy", "--map", "height=exr"];
    bake(&src, &[&args[..], &maps].concat(), &template)
        .success()
        .stderr(predicate::str::is_empty());
    assert_eq!(
        files(&out),
        [
            "stone_albedo.png",
            "stone_height.exr",
            "stone_normal.png",
            "stone_roughness.npy"
        ]
    );
    for (name, file) in [
        ("albedo", "stone_albedo.png"),
        ("height", "stone_height.exr"),
        ("normal", "stone_normal.png"),
        ("roughness", "stone_roughness.npy"),
    ] {
        let one = dir.path().join(file);
        bake(&src, &[&args[..], &["--output-name", name]].concat(), &one).success();
        assert!(
            std::fs::read(&one).unwrap() == std::fs::read(out.join(file)).unwrap(),
            "{file} differs from the single bake"
        );
    }
    // Depths: colour 8-bit sRGB, normal map 16-bit (data).
    let albedo = image::open(out.join("stone_albedo.png")).unwrap();
    assert_eq!(albedo.color(), image::ColorType::Rgb8);
    let normal = image::open(out.join("stone_normal.png")).unwrap();
    assert_eq!(normal.color(), image::ColorType::Rgb16);
}

#[test]
fn outputs_and_all_outputs_choose_the_maps() {
    let dir = tempfile::tempdir().unwrap();
    let src = material(dir.path());
    let t = dir.path().join("m_{output}.png");
    bake(
        &src,
        &["-q", "--size", "16", "--outputs", "height,albedo"],
        &t,
    )
    .success();
    assert_eq!(
        files(dir.path()),
        ["m_albedo.png", "m_height.png", "stone.toml"]
    );
    let d2 = dir.path().join("all");
    std::fs::create_dir(&d2).unwrap();
    bake(
        &src,
        &["-q", "--size", "16", "--all-outputs", "--depth", "8"],
        d2.join("{output}.png"),
    )
    .success();
    assert_eq!(
        files(&d2),
        ["albedo.png", "height.png", "normal.png", "roughness.png"]
    );
    let h = image::open(d2.join("height.png")).unwrap();
    assert_eq!(h.color(), image::ColorType::L8);
}

/// 16-bit grey samples of a PNG.
fn grey16(path: &Path) -> Vec<u16> {
    image::open(path).unwrap().into_luma16().into_raw()
}

#[test]
fn clipping_warns_names_the_map_and_strict_refuses() {
    let dir = tempfile::tempdir().unwrap();
    let src = material(dir.path());
    let h = dir.path().join("h.png");
    // The signed height clips about half its pixels to 0.
    bake(&src, &["--size", "64", "--output-name", "height"], &h)
        .success()
        .stderr(
            predicate::str::contains("warning: output `height'")
                .not()
                .and(predicate::str::contains("output `height`"))
                .and(predicate::str::contains("outside [0, 1]"))
                .and(predicate::str::contains("range -0."))
                .and(predicate::str::contains("--strict")),
        );
    std::fs::remove_file(&h).unwrap();
    bake(
        &src,
        &["--size", "64", "--output-name", "height", "--strict"],
        &h,
    )
    .code(2)
    .stderr(predicate::str::contains("outside [0, 1]"));
    assert!(!h.exists(), "--strict left a file");
    // A set under --strict: no map is written when one clips.
    bake(
        &src,
        &["--size", "64", "--strict"],
        dir.path().join("s_{output}.png"),
    )
    .code(2);
    assert_eq!(files(dir.path()), ["stone.toml"]);
    // EXR keeps the values: nothing to warn about.
    bake(
        &src,
        &["--size", "64", "--output-name", "height", "--strict"],
        dir.path().join("h.exr"),
    )
    .success()
    .stderr(predicate::str::is_empty());
    // Levels in range do not warn.
    bake(
        &src,
        &["--size", "64", "--output-name", "roughness", "--strict"],
        dir.path().join("r.png"),
    )
    .success()
    .stderr(predicate::str::is_empty());
}

#[test]
fn normalize_maps_scalar_outputs_onto_the_unit_range() {
    let dir = tempfile::tempdir().unwrap();
    let src = material(dir.path());
    let h = dir.path().join("h.png");
    bake(
        &src,
        &[
            "--size",
            "64",
            "--output-name",
            "height",
            "--normalize",
            "--strict",
        ],
        &h,
    )
    .success()
    .stderr(
        predicate::str::contains("normalised from -0.").and(predicate::str::contains("onto 0..1")),
    );
    let v = grey16(&h);
    assert_eq!(*v.iter().min().unwrap(), 0);
    assert_eq!(*v.iter().max().unwrap(), 65535);
    // A fixed range: the NPY values are (v - lo) / (hi - lo) of the raw ones.
    let raw = dir.path().join("raw.npy");
    let fixed = dir.path().join("fixed.npy");
    bake(
        &src,
        &["-q", "--size", "32", "--output-name", "height"],
        &raw,
    )
    .success();
    bake(
        &src,
        &[
            "-q",
            "--size",
            "32",
            "--output-name",
            "height",
            "--normalize=-2..2",
        ],
        &fixed,
    )
    .success();
    let f32s = |p: &Path| -> Vec<f32> {
        let b = std::fs::read(p).unwrap();
        b[128..]
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect()
    };
    let (a, b) = (f32s(&raw), f32s(&fixed));
    assert_eq!(a.len(), 32 * 32);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(*y, (*x - -2.0) * (1.0 / 4.0));
    }
    // Colours and normal maps are left alone by --normalize.
    let c1 = dir.path().join("c1.png");
    let c2 = dir.path().join("c2.png");
    bake(&src, &["-q", "--size", "32", "--outputs", "albedo"], &c1).success();
    bake(
        &src,
        &[
            "-q",
            "--size",
            "32",
            "--outputs",
            "albedo,height",
            "--normalize",
        ],
        dir.path().join("c_{output}.png"),
    )
    .success();
    std::fs::rename(dir.path().join("c_albedo.png"), &c2).unwrap();
    assert!(std::fs::read(&c1).unwrap() == std::fs::read(&c2).unwrap());
}

#[test]
fn bad_sets_are_refused_with_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let src = material(dir.path());
    let t = dir.path().join("m_{output}.png");
    let t = t.to_str().unwrap();
    let one = dir.path().join("m.png");
    let one = one.to_str().unwrap();
    let missing = dir.path().join("no/such/dir/m_{output}.png");
    let missing = missing.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["--outputs", "albedo,heigth", "-o", t],
            "did you mean 'height'?",
        ),
        (&["--outputs", "albedo,albedo", "-o", t], "named twice"),
        (&["--all-outputs", "-o", one], "{output}"),
        (
            &["--outputs", "albedo,height", "-o", one],
            "put {output} in the name",
        ),
        (&["--map", "height", "-o", t], "NAME=FORMAT"),
        (
            &["--map", "height=tiff", "-o", t],
            "allowed: png8, png16, png, exr, npy",
        ),
        (&["--map", "hieght=exr", "-o", t], "is not baked here"),
        (
            &["--map", "height=exr", "--map", "height=npy", "-o", t],
            "conflicts",
        ),
        (
            &[
                "--map",
                "albedo=exr",
                "--map",
                "height=exr",
                "--map",
                "normal=npy",
                "--map",
                "roughness=exr",
                "--depth",
                "16",
                "-o",
                t,
            ],
            "bit depth",
        ),
        (
            &["--outputs", "albedo,normal", "--normalize", "-o", t],
            "scalar outputs",
        ),
        (&["--normalize=1..1", "-o", t], "MIN..MAX"),
        (&["--normalize=a..b", "-o", t], "MIN..MAX"),
        (
            &[
                "--normalize",
                "--window",
                "0,0,8,8",
                "--virtual-size",
                "16x16",
                "-o",
                t,
            ],
            "its own range",
        ),
        (
            &["--outputs", "albedo", "--output-name", "height", "-o", t],
            "cannot be used with",
        ),
        (
            &["--all-outputs", "--frames", "2", "-o", "f{}.png"],
            "cannot be used with",
        ),
        (&["-o", missing], "no/such/dir"),
    ];
    for (args, want) in cases {
        let size: &[&str] = if args.contains(&"--window") {
            &[]
        } else {
            &["--size", "16"]
        };
        proctex()
            .args(["bake", &src])
            .args(size)
            .args(*args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(*want));
        assert_eq!(files(dir.path()), ["stone.toml"], "{args:?} left a file");
    }
}

/// One map failing (a NaN in an NPY map) leaves none of the set's files,
/// though the others were complete.
#[test]
fn a_failing_map_leaves_no_file_of_the_set() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("nan.toml");
    std::fs::write(
        &src,
        r#"
version = 1
[output]
color = "c"
bad = "s"
[nodes.c]
type = "grey"
input = { type = "perlin" }
[nodes.s]
type = "mul"
a = 1e6
b = { type = "mul", a = 1e6, b = { type = "mul", a = 1e6, b = { type = "mul", a = 1e6, b = { type = "mul", a = 1e6, b = { type = "mul", a = 1e6, b = 1e6 } } } } }
"#,
    )
    .unwrap();
    let maps = ["--size", "16", "--map", "bad=npy"];
    bake(&src, &maps, dir.path().join("x_{output}.png"))
        .code(2)
        .stderr(predicate::str::contains("x_bad.npy").and(predicate::str::contains("inf")));
    assert_eq!(files(dir.path()), ["nan.toml"]);
}

/// `--engine unreal`: the normal map's green channel is flipped (DirectX)
/// and ao/roughness/metallic are packed into one `orm` PNG; `--engine
/// unity` packs an RGBA mask map with smoothness = 1 - roughness.
#[test]
fn engines_flip_normals_and_pack_maps() {
    let dir = tempfile::tempdir().unwrap();
    let src = material(dir.path());
    let bake_set = |sub: &str, extra: &[&str]| {
        let d = dir.path().join(sub);
        std::fs::create_dir(&d).unwrap();
        let args = ["-q", "--size", "32", "--map", "normal=png8"];
        bake(&src, &[&args[..], extra].concat(), d.join("{output}.png")).success();
        d
    };
    let plain = bake_set("plain", &[]);
    let unreal = bake_set("unreal", &["--engine", "unreal"]);
    let unity = bake_set("unity", &["--engine", "unity"]);
    let blender = bake_set("blender", &["--engine", "blender"]);
    assert_eq!(
        files(&unreal),
        ["albedo.png", "height.png", "normal.png", "orm.png"]
    );
    assert_eq!(
        files(&unity),
        ["albedo.png", "height.png", "mask.png", "normal.png"]
    );
    assert_eq!(
        files(&blender),
        ["albedo.png", "height.png", "normal.png", "roughness.png"]
    );
    let rgb = |p: &Path| image::open(p).unwrap().into_rgb8().into_raw();
    // The description's normal map is OpenGL by default: unreal flips G.
    let (a, b) = (
        rgb(&plain.join("normal.png")),
        rgb(&unreal.join("normal.png")),
    );
    for (pa, pb) in a.chunks(3).zip(b.chunks(3)) {
        assert_eq!((pa[0], pa[2]), (pb[0], pb[2]));
        assert!(
            (i32::from(pa[1]) + i32::from(pb[1]) - 255).abs() <= 1,
            "{pa:?} {pb:?}"
        );
    }
    assert!(rgb(&plain.join("normal.png")) == rgb(&blender.join("normal.png")));
    // ORM: R = 1 (no ao output), G = roughness, B = 0 (no metallic).
    let rough = image::open(plain.join("roughness.png"))
        .unwrap()
        .into_luma16()
        .into_raw();
    let orm = image::open(unreal.join("orm.png")).unwrap();
    assert_eq!(orm.color(), image::ColorType::Rgb8);
    for (px, r) in orm.into_rgb8().into_raw().chunks(3).zip(&rough) {
        assert_eq!(px[0], 255);
        assert_eq!(
            i32::from(px[1]),
            (f64::from(*r) / 65535.0 * 255.0).round() as i32
        );
        assert_eq!(px[2], 0);
    }
    let mask = image::open(unity.join("mask.png")).unwrap();
    assert_eq!(mask.color(), image::ColorType::Rgba8);
    for (px, r) in mask.into_rgba8().into_raw().chunks(4).zip(&rough) {
        assert_eq!((px[0], px[1], px[2]), (0, 255, 255));
        let smooth = 1.0 - f64::from(*r) / 65535.0;
        assert!((f64::from(px[3]) - smooth * 255.0).abs() <= 1.0);
    }
    // A packed map is PNG only.
    bake(
        &src,
        &["--size", "8", "--engine", "unreal", "--map", "orm=exr"],
        dir.path().join("x_{output}.png"),
    )
    .code(2)
    .stderr(predicate::str::contains("packed map `orm`"));
    bake(
        &src,
        &[
            "--size",
            "8",
            "--engine",
            "unreal",
            "--map",
            "roughness=exr",
        ],
        dir.path().join("x_{output}.png"),
    )
    .code(2)
    .stderr(predicate::str::contains("packed into the engine's map"));
}

/// `proctex normalmap --engine`: the engine's green channel (unreal is
/// DirectX, the others OpenGL), byte for byte what `--convention` gives;
/// a `--convention` that contradicts the engine is refused.
#[test]
fn normalmap_takes_the_engines_convention() {
    let dir = tempfile::tempdir().unwrap();
    let src = material(dir.path());
    let normalmap = |name: &str, extra: &[&str]| {
        let p = dir.path().join(name);
        proctex()
            .args([
                "normalmap",
                &src,
                "-q",
                "--size",
                "32",
                "--output-name",
                "height",
            ])
            .args(extra)
            .arg("-o")
            .arg(&p)
            .assert()
            .success();
        std::fs::read(p).unwrap()
    };
    let gl = normalmap("gl.png", &[]);
    let dx = normalmap("dx.png", &["--convention", "directx"]);
    assert_ne!(gl, dx);
    assert_eq!(normalmap("unreal.png", &["--engine", "unreal"]), dx);
    assert_eq!(normalmap("unity.png", &["--engine", "unity"]), gl);
    assert_eq!(
        normalmap(
            "both.png",
            &["--engine", "unreal", "--convention", "directx"]
        ),
        dx
    );
    let bad = dir.path().join("bad.png");
    proctex()
        .args(["normalmap", &src, "--size", "32", "--output-name", "height"])
        .args(["--engine", "godot", "--convention", "directx", "-o"])
        .arg(&bad)
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("--convention").and(predicate::str::contains(
                "directx contradicts --engine godot (whose normal maps are opengl)",
            )),
        );
    assert!(!bad.exists());
}
