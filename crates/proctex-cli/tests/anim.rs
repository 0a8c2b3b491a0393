//! End-to-end tests of animation and volume bakes on the real binary:
//! frame sequences, animated PNG, seamless loops, volumes, and their bad
//! inputs (exit 2, no file, no partial set).

mod common;

use common::{files, proctex};
use predicates::prelude::*;
use std::path::Path;

fn bake(dir: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    proctex().current_dir(dir).arg("bake").args(args).assert()
}

/// A 4D description reading the time (and a 3D one for volumes).
const TIMED: &str = r#"
version = 1
scale = 2.0
output = "g"
[nodes.n]
type = "fbm"
basis = "improved"
octaves = 3
frequency = 2
w = "time"
[nodes.g]
type = "grey"
input = "n"
scale = 0.5
offset = 0.5
"#;

/// The f32 data and shape of an `.npy` written by `proctex bake`.
fn npy(path: &Path) -> (String, Vec<f32>) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
    let n = u16::from_le_bytes([b[8], b[9]]) as usize;
    let header = String::from_utf8(b[10..10 + n].to_vec()).unwrap();
    let shape = header
        .split("'shape': ")
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap()
        .to_owned()
        + ")";
    let data = b[10 + n..]
        .chunks(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    (shape, data)
}

#[test]
fn frame_sequences_equal_single_time_bakes_for_any_thread_count() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("t.toml"), TIMED).unwrap();
    for threads in ["1", "3"] {
        bake(
            d.path(),
            &[
                "t.toml",
                "--frames",
                "4",
                "--time",
                "0..2",
                "--size",
                "24x16",
                "--threads",
                threads,
                "-o",
                "f_{:03}.png",
            ],
        )
        .success();
        let frames: Vec<Vec<u8>> = (0..4)
            .map(|i| std::fs::read(d.path().join(format!("f_{i:03}.png"))).unwrap())
            .collect();
        for (i, t) in ["0", "0.5", "1", "1.5"].iter().enumerate() {
            bake(
                d.path(),
                &["t.toml", "--time", t, "--size", "24x16", "-o", "one.png"],
            )
            .success();
            assert_eq!(std::fs::read(d.path().join("one.png")).unwrap(), frames[i]);
        }
        assert_ne!(frames[0], frames[1]);
    }
    // `{}` is the bare number.
    bake(
        d.path(),
        &["t.toml", "--frames", "2", "--size", "8", "-o", "g{}.npy"],
    )
    .success();
    assert!(d.path().join("g0.npy").is_file() && d.path().join("g1.npy").is_file());
}

/// Loop frames sit on a circle by phase: 4 frames over a period are every
/// other frame of 8 over the same period, bit for bit, and they differ
/// from the linear-time frames.
#[test]
fn loops_are_parametrised_by_phase() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("t.toml"), TIMED).unwrap();
    let run = |n: &str, tmpl: &str, extra: &[&str]| {
        let mut a = vec!["t.toml", "--frames", n, "--time", "1..3", "--size", "16"];
        a.extend_from_slice(extra);
        a.extend_from_slice(&["-o", tmpl]);
        bake(d.path(), &a).success();
    };
    run("4", "a{}.npy", &["--loop"]);
    run("8", "b{}.npy", &["--loop"]);
    run("4", "c{}.npy", &[]);
    for i in 0..4 {
        let a = npy(&d.path().join(format!("a{i}.npy"))).1;
        let b = npy(&d.path().join(format!("b{}.npy", 2 * i))).1;
        let c = npy(&d.path().join(format!("c{i}.npy"))).1;
        assert_eq!(a, b, "frame {i}");
        assert_ne!(a, c);
    }
}

/// `-o anim.png` with several frames is an animated PNG: the frame count,
/// the delay from --fps, and each frame's pixels equal the frame files.
#[test]
fn animated_png_holds_every_frame() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("t.toml"), TIMED).unwrap();
    let args = [
        "t.toml", "--frames", "3", "--time", "0..1.5", "--size", "20x12",
    ];
    let mut a = args.to_vec();
    a.extend_from_slice(&["--fps", "12", "-o", "anim.png"]);
    bake(d.path(), &a).success();
    let mut a = args.to_vec();
    a.extend_from_slice(&["-o", "f{}.png"]);
    bake(d.path(), &a).success();
    let decode = |p: &Path| {
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(p).unwrap()));
        dec.read_info().unwrap()
    };
    let mut r = decode(&d.path().join("anim.png"));
    let ac = r.info().animation_control.unwrap();
    assert_eq!((ac.num_frames, ac.num_plays), (3, 0));
    for i in 0..3 {
        let mut buf = vec![0u8; r.output_buffer_size().unwrap()];
        let info = r.next_frame(&mut buf).unwrap();
        let fc = r.info().frame_control.unwrap();
        assert_eq!((fc.delay_num, fc.delay_den), (1, 12));
        let mut f = decode(&d.path().join(format!("f{i}.png")));
        let mut want = vec![0u8; f.output_buffer_size().unwrap()];
        f.next_frame(&mut want).unwrap();
        assert_eq!(buf[..info.buffer_size()], want[..], "frame {i}");
    }
    assert_eq!(
        files(d.path()),
        ["anim.png", "f0.png", "f1.png", "f2.png", "t.toml"]
    );
}

#[test]
fn bad_animation_input_is_exit_2_with_no_file() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("t.toml"), TIMED).unwrap();
    // A description whose time is a plain scalar (it cannot loop).
    std::fs::write(
        d.path().join("s.toml"),
        "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = \"time\"\n",
    )
    .unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["t.toml", "--frames", "0", "-o", "f{}.png"], "--frames"),
        (
            &["t.toml", "--frames", "2", "--time", "2..1", "-o", "f{}.png"],
            "inverted",
        ),
        (
            &["t.toml", "--frames", "2", "--time", "1..1", "-o", "f{}.png"],
            "empty",
        ),
        (
            &[
                "t.toml", "--frames", "2", "--time", "nan..1", "-o", "f{}.png",
            ],
            "--time",
        ),
        (
            &[
                "t.toml", "--frames", "2", "--time", "0..inf", "-o", "f{}.png",
            ],
            "finite",
        ),
        (
            &["t.toml", "--frames", "2", "--time", "0.5", "-o", "f{}.png"],
            "range",
        ),
        (&["t.toml", "--frames", "3", "-o", "v.exr"], "template"),
        (&["t.toml", "--frames", "3", "-o", "f{x}.png"], "-o"),
        (&["t.toml", "--frames", "3", "-o", "f{}{}.png"], "-o"),
        (
            &["t.toml", "--frames", "3", "--fps", "10", "-o", "f{}.png"],
            "--fps",
        ),
        (
            &["t.toml", "--frames", "3", "--fps", "0", "-o", "a.png"],
            "--fps",
        ),
        (
            &["t.toml", "--loop", "--time", "1", "-o", "a.png"],
            "--loop",
        ),
        (&["fbm", "--frames", "3", "-o", "f{}.png"], "no time input"),
        (&["fbm", "--loop", "-o", "a.png"], "no time input"),
        (
            &["s.toml", "--loop", "--frames", "2", "-o", "f{}.png"],
            "`g` reads the time at `input`",
        ),
        // One --depth check serves still and animated bakes.
        (
            &["t.toml", "--depth", "16", "-o", "a.exr"],
            "only PNG output has a bit depth",
        ),
        (
            &["t.toml", "--frames", "2", "--depth", "8", "-o", "f{}.exr"],
            "only PNG output has a bit depth",
        ),
    ];
    for (args, msg) in cases {
        bake(d.path(), args)
            .code(2)
            .stderr(predicate::str::contains(*msg));
        assert_eq!(files(d.path()), ["s.toml", "t.toml"], "{args:?}");
    }
    // A frame whose target cannot be written: nothing of the set appears.
    std::fs::create_dir(d.path().join("f_2.png")).unwrap();
    bake(
        d.path(),
        &["t.toml", "--frames", "4", "--size", "8", "-o", "f_{}.png"],
    )
    .code(2)
    .stderr(predicate::str::contains("f_2.png"));
    assert_eq!(files(d.path()), ["f_2.png", "s.toml", "t.toml"]);
}

/// 4D on a node without a 4D form, or `w` with dims 2/3, is a description
/// error naming the node and key.
#[test]
fn four_d_requests_without_a_4d_form_name_node_and_key() {
    let d = tempfile::tempdir().unwrap();
    for (src, node, key) in [
        (
            "[nodes.n]\ntype = \"white_table\"\nw = 0.5\n",
            "white_table",
            "`w`",
        ),
        (
            "[nodes.n]\ntype = \"white_table\"\ndims = 4\n",
            "white_table",
            "`dims`",
        ),
        (
            "[nodes.n]\ntype = \"perlin\"\ndims = 3\nw = \"time\"\n",
            "dims = 3",
            "`w`",
        ),
        (
            "[nodes.n]\ntype = \"fbm\"\nbasis = \"white_table\"\nw = 1\n",
            "4D form",
            "`basis`",
        ),
    ] {
        let text = format!("version = 1\noutput = \"n\"\n{src}");
        std::fs::write(d.path().join("x.toml"), text).unwrap();
        bake(d.path(), &["x.toml", "--size", "8", "-o", "x.png"])
            .code(2)
            .stderr(predicate::str::contains(node))
            .stderr(predicate::str::contains(key))
            .stderr(predicate::str::contains("x.toml:"));
        assert!(!d.path().join("x.png").exists());
    }
}

const SOLID: &str = r#"
version = 1
scale = 4.0
z = 0.0
output = "n"
[nodes.n]
type = "improved"
dims = 3
frequency = 1
"#;

/// A volume's slice k is the image bake at z = z0 + (k + 0.5) * step; the
/// NPY shape is (D, H, W); under --tileable the volume repeats in z with
/// its depth (a volume one depth further is the same), and not without.
#[test]
fn volumes_stack_slices_and_tile_in_z() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("v.toml"), SOLID).unwrap();
    bake(
        d.path(),
        &["v.toml", "--slices", "4", "--size", "12x8", "-o", "v.npy"],
    )
    .success();
    let (shape, vol) = npy(&d.path().join("v.npy"));
    assert_eq!(shape, "(4, 8, 12)");
    for k in 0..4 {
        let z = 0.25 + 0.5 * k as f64;
        std::fs::write(
            d.path().join("s.toml"),
            SOLID.replace("z = 0.0", &format!("z = {z}")),
        )
        .unwrap();
        bake(d.path(), &["s.toml", "--size", "12x8", "-o", "s.npy"]).success();
        let (shape, slice) = npy(&d.path().join("s.npy"));
        assert_eq!(shape, "(8, 12)");
        assert_eq!(vol[k * 96..(k + 1) * 96], slice[..], "slice {k}");
    }
    // Tileable: depth 8 slices x step 0.5 = 4 = frequency 1 x 4 cells.
    std::fs::write(d.path().join("w.toml"), SOLID.replace("z = 0.0", "z = 4.0")).unwrap();
    let vol_of = |file: &str, tile: bool| {
        let mut a = vec![file, "--slices", "8", "--size", "8", "-o", "t.npy"];
        if tile {
            a.push("--tileable");
        }
        bake(d.path(), &a).success();
        npy(&d.path().join("t.npy")).1
    };
    assert_eq!(vol_of("v.toml", true), vol_of("w.toml", true));
    assert_ne!(vol_of("v.toml", false), vol_of("w.toml", false));
    // EXR volumes are D x H rows high; PNG volumes and bad counts fail.
    bake(
        d.path(),
        &["v.toml", "--slices", "3", "--size", "8", "-o", "v.exr"],
    )
    .success();
    for (args, msg) in [
        (&["v.toml", "--slices", "3", "-o", "bad.png"][..], ".npy"),
        (
            &["v.toml", "--slices", "0", "-o", "bad.npy"][..],
            "--slices",
        ),
        (
            &["v.toml", "--slices", "2", "--loop", "-o", "bad.npy"][..],
            "--slices",
        ),
    ] {
        bake(d.path(), args)
            .code(2)
            .stderr(predicate::str::contains(msg));
        assert!(!d.path().join("bad.png").exists() && !d.path().join("bad.npy").exists());
    }
}

/// A signed 4D noise (about [-0.5, 0.5]): half its pixels clip in a PNG.
const SIGNED: &str = r#"
version = 1
scale = 2.0
output = "n"
[nodes.n]
type = "fbm"
basis = "improved"
octaves = 3
frequency = 2
w = "time"
"#;

/// Animation bakes count clipped pixels over all their PNG frames like a
/// still map: a warning naming the output and the file (or template),
/// and under `--strict` exit 2 with no frame written, for sequences,
/// animated PNGs and single timed frames; float formats never clip, and a
/// description in [0, 1] stays silent.
#[test]
fn clipping_animations_warn_and_strict_refuses() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("signed.toml"), SIGNED).unwrap();
    std::fs::write(dir.path().join("timed.toml"), TIMED).unwrap();
    let d = dir.path();
    bake(
        d,
        &[
            "signed.toml",
            "-q",
            "--size",
            "24",
            "--frames",
            "3",
            "-o",
            "s_{:02}.png",
        ],
    )
    .success()
    .stderr(
        predicate::str::contains("warning: output `color` ('s_{:02}.png')")
            .and(predicate::str::contains("outside [0, 1] (range -0."))
            .and(predicate::str::contains("--strict makes this an error")),
    );
    assert_eq!(
        files(d),
        [
            "s_00.png",
            "s_01.png",
            "s_02.png",
            "signed.toml",
            "timed.toml"
        ]
    );
    for f in ["s_00.png", "s_01.png", "s_02.png"] {
        std::fs::remove_file(d.join(f)).unwrap();
    }
    for (what, extra) in [
        ("sequence", &["--frames", "3", "-o", "s_{:02}.png"][..]),
        ("animated PNG", &["--frames", "3", "-o", "s.png"][..]),
        ("one timed frame", &["--time", "0.25", "-o", "s.png"][..]),
    ] {
        let args = [
            &["signed.toml", "-q", "--size", "24", "--strict"][..],
            extra,
        ]
        .concat();
        bake(d, &args).code(2).stderr(
            predicate::str::contains("output `color`")
                .and(predicate::str::contains("outside [0, 1]")),
        );
        assert_eq!(
            files(d),
            ["signed.toml", "timed.toml"],
            "{what} left a file"
        );
    }
    // EXR frames hold the values as they are: nothing clips, no warning.
    bake(
        d,
        &[
            "signed.toml",
            "-q",
            "--size",
            "24",
            "--frames",
            "2",
            "--strict",
            "-o",
            "s_{}.exr",
        ],
    )
    .success()
    .stderr(predicate::str::contains("outside").not());
    // A description in [0, 1] is silent under --strict.
    bake(
        d,
        &[
            "timed.toml",
            "-q",
            "--size",
            "24",
            "--frames",
            "2",
            "--strict",
            "-o",
            "t_{}.png",
        ],
    )
    .success()
    .stderr(predicate::str::is_empty());
}

/// A file named like a preset shadows it in animation and volume bakes
/// too, and says so (the still bake always did).
#[test]
fn animation_and_volume_bakes_announce_a_shadowed_preset() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("marble"), TIMED).unwrap();
    let note = "note: using the file 'marble', not the built-in preset `marble`";
    bake(
        d,
        &["marble", "--size", "8", "--frames", "2", "-o", "f_{}.png"],
    )
    .success()
    .stderr(predicate::str::contains(note));
    bake(
        d,
        &["marble", "--size", "8", "--slices", "2", "-o", "v.npy"],
    )
    .success()
    .stderr(predicate::str::contains(note));
    bake(
        d,
        &[
            "marble", "-q", "--size", "8", "--frames", "2", "-o", "g_{}.png",
        ],
    )
    .success()
    .stderr(predicate::str::contains(note).not());
}
