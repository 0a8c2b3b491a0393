//! `proctex bake --window X0,Y0,W,H --virtual-size WxH` on the real
//! binary: tiles equal the same pixels of the full bake byte for byte (NPY
//! floats and PNG rows), tileable and colour outputs included; bad windows
//! are refused with exit code 2 and no output file.

mod common;

use common::proctex;
use predicates::prelude::*;
use std::path::Path;

/// The shape and the raw little-endian f32 payload of an `.npy` file.
fn npy(path: &Path) -> (Vec<usize>, Vec<u8>) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..6], b"\x93NUMPY");
    let len = u16::from_le_bytes([b[8], b[9]]) as usize;
    let header = std::str::from_utf8(&b[10..10 + len]).unwrap();
    let shape = header.split("'shape': (").nth(1).unwrap();
    let shape = shape.split(')').next().unwrap();
    let dims = shape
        .split(',')
        .filter(|t| !t.trim().is_empty())
        .map(|t| t.trim().parse().unwrap())
        .collect();
    (dims, b[10 + len..].to_vec())
}

fn bake(args: &[&str]) {
    proctex()
        .arg("bake")
        .args(args)
        .arg("-q")
        .assert()
        .success();
}

/// Cuts a 2 x 2 grid (uneven tiles) from a full bake and compares.
fn check(name: &str, extra: &[&str], vw: usize, vh: usize) {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full.npy");
    let size = format!("{vw}x{vh}");
    let mut a = vec![name, "-o", full.to_str().unwrap(), "--size", &size];
    a.extend_from_slice(extra);
    bake(&a);
    let (fshape, fdata) = npy(&full);
    let ch = fshape.get(2).copied().unwrap_or(1);
    let px = 4 * ch;
    for (x0, y0, w, h) in [
        (0, 0, vw / 3, vh / 2),
        (vw / 3, 0, vw - vw / 3, vh / 2),
        (0, vh / 2, vw / 3, vh - vh / 2),
        (vw / 3, vh / 2, vw - vw / 3, vh - vh / 2),
    ] {
        let tile = dir.path().join("tile.npy");
        let win = format!("{x0},{y0},{w},{h}");
        let mut a = vec![
            name,
            "-o",
            tile.to_str().unwrap(),
            "--window",
            &win,
            "--virtual-size",
            &size,
        ];
        a.extend_from_slice(extra);
        bake(&a);
        let (tshape, tdata) = npy(&tile);
        assert_eq!(tshape[..2], [h, w]);
        for j in 0..h {
            let f = ((y0 + j) * vw + x0) * px;
            assert_eq!(
                tdata[j * w * px..(j + 1) * w * px],
                fdata[f..f + w * px],
                "{name} {extra:?} window {win} row {j}"
            );
        }
    }
}

#[test]
fn npy_windows_equal_the_full_bake() {
    check("fbm", &["--output-name", "height", "--seed", "5"], 96, 64);
    check("marble", &[], 75, 41);
    check("fbm", &["--tileable", "--output-name", "height"], 64, 32);
    check("fbm-tileable", &[], 50, 30);
    check("reaction-spots", &["--tileable", "--scale", "1"], 48, 48);
}

/// Decoded PNG: width, height, bytes per pixel and the pixel bytes.
fn png_pixels(path: &Path) -> (usize, usize, usize, Vec<u8>) {
    let f = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut r = png::Decoder::new(f).read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let bpp = info.line_size / info.width as usize;
    (info.width as usize, info.height as usize, bpp, buf)
}

#[test]
fn png_windows_equal_the_full_bake() {
    let dir = tempfile::tempdir().unwrap();
    let (full, tile) = (dir.path().join("full.png"), dir.path().join("tile.png"));
    for extra in [&[][..], &["--depth", "16"][..]] {
        let mut a = vec!["marble", "-o", full.to_str().unwrap(), "--size", "75x41"];
        a.extend_from_slice(extra);
        bake(&a);
        let mut a = vec![
            "marble",
            "-o",
            tile.to_str().unwrap(),
            "--window",
            "10,5,33,20",
            "--virtual-size",
            "75x41",
        ];
        a.extend_from_slice(extra);
        bake(&a);
        let (fw, _, bpp, f) = png_pixels(&full);
        let (w, h, tbpp, t) = png_pixels(&tile);
        assert_eq!((w, h, tbpp), (33, 20, bpp));
        for j in 0..h {
            let o = ((5 + j) * fw + 10) * bpp;
            assert_eq!(
                t[j * w * bpp..(j + 1) * w * bpp],
                f[o..o + w * bpp],
                "row {j}"
            );
        }
    }
}

#[test]
fn bad_windows_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.npy");
    let o = out.to_str().unwrap();
    for (args, msg) in [
        (
            vec!["--window", "0,0,10,10", "--virtual-size", "8x8"],
            "does not fit a 8x8 image",
        ),
        (
            vec!["--window", "0,0,0,1", "--virtual-size", "8x8"],
            "does not fit",
        ),
        (
            vec!["--window", "0,0,4", "--virtual-size", "8x8"],
            "X0,Y0,W,H",
        ),
        (
            vec!["--window", "a,0,4,4", "--virtual-size", "8x8"],
            "non-negative integers",
        ),
        (
            vec!["--window", "0,0,4,4", "--virtual-size", "0x8"],
            "--virtual-size",
        ),
        (
            vec!["--window", "0,0,70000,1", "--virtual-size", "100000x8"],
            "too large",
        ),
        (vec!["--window", "0,0,4,4"], "--virtual-size"),
        (vec!["--virtual-size", "8x8"], "--window"),
        (
            vec![
                "--window",
                "0,0,4,4",
                "--virtual-size",
                "8x8",
                "--size",
                "4",
            ],
            "cannot be used with",
        ),
    ] {
        proctex()
            .args(["bake", "fbm", "-o", o])
            .args(&args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(msg));
        assert!(!out.exists(), "{args:?} left an output");
    }
}
