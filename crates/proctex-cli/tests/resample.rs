//! End-to-end tests of `proctex resample` on the real binary, bad input
//! included: every failure exits 2 with a message naming the file or
//! option, and leaves no output file.

mod common;

use common::{only_files, proctex};
use image::ImageEncoder;
use predicates::prelude::*;
use std::path::{Path, PathBuf};

/// Runs `proctex resample INP -o OUT ARGS...` and expects success.
fn resample(inp: &Path, out: &Path, args: &[&str]) {
    proctex()
        .arg("resample")
        .arg(inp)
        .arg("-o")
        .arg(out)
        .args(args)
        .assert()
        .success();
}

fn write_png(path: &Path, w: u32, h: u32, color: image::ExtendedColorType, data: &[u8]) {
    let mut buf = Vec::new();
    image::codecs::png::PngEncoder::new(&mut buf)
        .write_image(data, w, h, color)
        .unwrap();
    std::fs::write(path, buf).unwrap();
}

fn grey16(dir: &Path) -> PathBuf {
    let p = dir.join("height16.png");
    let px: Vec<u8> = (0..16u16)
        .flat_map(|i| (i * 4000 + 123).to_ne_bytes())
        .collect();
    write_png(&p, 4, 4, image::ExtendedColorType::L16, &px);
    p
}

#[test]
fn magnifies_16_bit_grey_and_keeps_depth_and_channels() {
    let d = tempfile::tempdir().unwrap();
    let inp = grey16(d.path());
    let out = d.path().join("big.png");
    for filter in [
        "nearest",
        "bilinear",
        "bicubic",
        "bspline",
        "bspline-approx",
    ] {
        resample(
            &inp,
            &out,
            &["--size", "12x8", "--filter", filter, "--linear"],
        );
        let img = image::open(&out).unwrap();
        assert_eq!(img.color(), image::ColorType::L16, "{filter}");
        assert_eq!((img.width(), img.height()), (12, 8));
    }
    // Nearest at 3x2: output (3i+1, 2j) reads texel (i, j) exactly.
    resample(
        &inp,
        &out,
        &["--size", "12x8", "--filter", "nearest", "--linear"],
    );
    let img = image::open(&out).unwrap().into_luma16();
    assert_eq!(
        img.get_pixel(3 * 2 + 1, 2 * 3).0[0],
        (3 * 4 + 2) * 4000 + 123
    );
}

#[test]
fn minifies_rgb_and_writes_exr_and_jpeg() {
    let d = tempfile::tempdir().unwrap();
    let inp = d.path().join("rgb.png");
    let px: Vec<u8> = (0..8 * 8 * 3).map(|i| (i * 7 % 256) as u8).collect();
    write_png(&inp, 8, 8, image::ExtendedColorType::Rgb8, &px);
    for (name, size) in [
        ("small.png", "3x2"),
        ("small.jpg", "4x4"),
        ("small.exr", "2x2"),
    ] {
        let out = d.path().join(name);
        resample(&inp, &out, &["--size", size]);
        assert!(out.exists(), "{name}");
    }
    let img = image::open(d.path().join("small.png")).unwrap();
    assert_eq!(img.color(), image::ColorType::Rgb8);
}

#[test]
fn bad_input_exits_2_names_the_culprit_and_leaves_no_output() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let good = dir.join("good.png");
    write_png(&good, 4, 4, image::ExtendedColorType::Rgb8, &[100; 48]);
    let bytes = std::fs::read(&good).unwrap();
    std::fs::write(dir.join("truncated.png"), &bytes[..bytes.len() / 2]).unwrap();
    std::fs::write(
        dir.join("random.png"),
        [0x5a, 0x13, 0xc7, 0x00, 0xff, 0x42, 0x17, 0x99, 1, 2, 3],
    )
    .unwrap();
    std::fs::write(dir.join("empty.png"), []).unwrap();
    std::fs::write(dir.join("picture.bmp"), &bytes).unwrap();
    // A PNG whose header claims a 0 x 4 image (CRC correct).
    let mut zero = bytes.clone();
    zero[16..20].copy_from_slice(&0u32.to_be_bytes());
    let crc = crc32(&zero[12..29]);
    zero[29..33].copy_from_slice(&crc.to_be_bytes());
    std::fs::write(dir.join("zero.png"), &zero).unwrap();
    // A PNG whose header claims 100000 x 100000.
    let mut huge = bytes.clone();
    huge[16..20].copy_from_slice(&100_000u32.to_be_bytes());
    huge[20..24].copy_from_slice(&100_000u32.to_be_bytes());
    let crc = crc32(&huge[12..29]);
    huge[29..33].copy_from_slice(&crc.to_be_bytes());
    std::fs::write(dir.join("huge.png"), &huge).unwrap();

    let out = dir.join("out.png");
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (vec!["missing.png".into()], vec!["missing.png"]),
        (vec!["truncated.png".into()], vec!["truncated.png", "PNG"]),
        (vec!["random.png".into()], vec!["random.png", "PNG"]),
        (vec!["empty.png".into()], vec!["empty.png"]),
        (
            vec!["picture.bmp".into()],
            vec!["picture.bmp", ".png, .jpg"],
        ),
        (vec!["zero.png".into()], vec!["zero.png"]),
        (vec!["huge.png".into()], vec!["huge.png"]),
        (
            vec!["good.png".into(), "--filter".into(), "cubic".into()],
            vec![
                "--filter",
                "'cubic'",
                "nearest, bilinear, bicubic, bspline, bspline-approx",
            ],
        ),
        (
            vec!["good.png".into(), "--wrap".into(), "tile".into()],
            vec!["--wrap", "'tile'", "repeat, clamp, mirror, border"],
        ),
        (
            vec!["good.png".into(), "--size".into(), "100000x100000".into()],
            vec!["--size", "too large"],
        ),
        (
            vec!["good.png".into(), "--size".into(), "0x4".into()],
            vec!["--size"],
        ),
        (
            vec!["good.png".into(), "--depth".into(), "12".into()],
            vec!["--depth", "8, 16"],
        ),
    ];
    for (args, needles) in cases {
        let mut cmd = proctex();
        cmd.current_dir(dir).arg("resample");
        cmd.arg(&args[0]).args(["-o", out.to_str().unwrap()]);
        if !args.iter().any(|a| a == "--size") {
            cmd.args(["--size", "8x8"]);
        }
        cmd.args(&args[1..]);
        let mut a = cmd
            .assert()
            .code(2)
            .stderr(predicate::str::contains("error:"));
        for n in &needles {
            a = a.stderr(predicate::str::contains(*n));
        }
        a.stderr(predicate::str::contains("panicked").not());
        assert!(!out.exists(), "{args:?} left an output file");
    }
    // Unsupported output format.
    proctex()
        .current_dir(dir)
        .args(["resample", "good.png", "-o", "out.tiff", "--size", "8x8"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("out.tiff").and(predicate::str::contains(".exr")));
    only_files(
        dir,
        &[
            "good.png",
            "truncated.png",
            "random.png",
            "empty.png",
            "picture.bmp",
            "zero.png",
            "huge.png",
        ],
    );
}

/// CRC-32 (PNG chunk checksum).
fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}
