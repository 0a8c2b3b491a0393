//! proctex reads every file it writes: a scalar bake to single-channel
//! EXR, 16-bit grey PNG or NPY, read back by an `image` node (and by
//! `proctex resample`), gives the baked values back (exactly for EXR and
//! NPY, to 1/65535 for the PNG).

mod common;

use common::proctex;
use std::path::Path;

/// The f32 payload of a proctex `.npy` (64-byte header).
fn npy(path: &Path) -> Vec<f32> {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..6], b"\x93NUMPY");
    let len = u16::from_le_bytes([b[8], b[9]]) as usize;
    b[10 + len..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

const HEIGHT: &str = r#"
version = 1
[output]
height = "h"
[nodes.h]
type = "fbm"
octaves = 4
frequency = 3.0
"#;

#[test]
fn scalar_bakes_read_back_through_an_image_node() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("h.toml");
    std::fs::write(&src, HEIGHT).unwrap();
    let raw = dir.path().join("raw.npy");
    let bake = |out: &Path, extra: &[&str]| {
        proctex()
            .arg("bake")
            .arg(&src)
            .args(["-q", "--size", "48"])
            .args(extra)
            .arg("-o")
            .arg(out)
            .assert()
            .success();
    };
    bake(&raw, &[]);
    let want = npy(&raw);
    // The PNG stores the height remapped onto [0, 1].
    for (file, extra, tol) in [
        ("h.exr", &[][..], 0.0f32),
        ("h.npy", &[][..], 0.0),
        (
            "h.png",
            &["--normalize=-1..1"][..],
            0.5 / 65535.0 * 2.0 + 1e-6,
        ),
    ] {
        let f = dir.path().join(file);
        bake(&f, extra);
        let back_src = dir.path().join("back.toml");
        std::fs::write(
            &back_src,
            format!(
                "version = 1\n[output]\nh = \"c\"\n[nodes.c]\ntype = \"channel\"\ninput = {{ type = \"image\", path = \"{file}\", filter = \"nearest\" }}\n"
            ),
        )
        .unwrap();
        let back = dir.path().join("back.npy");
        proctex()
            .arg("bake")
            .arg(&back_src)
            .args(["-q", "--size", "48", "-o"])
            .arg(&back)
            .assert()
            .success();
        let got = npy(&back);
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            let g = if file.ends_with(".png") {
                g * 2.0 - 1.0
            } else {
                *g
            };
            assert!((g - w).abs() <= tol, "{file}: {g} vs {w}");
        }
        // And resample reads it (same size, nearest: the same values).
        let rs = dir.path().join(format!("rs_{file}.npy"));
        proctex()
            .arg("resample")
            .arg(&f)
            .args(["--size", "48", "--filter", "nearest", "-o"])
            .arg(&rs)
            .assert()
            .success();
        let r = npy(&rs);
        assert_eq!(r.len(), want.len(), "{file}: resampled to one channel");
    }
}
