//! End-to-end tests of `proctex render` on the real binary: presets render
//! to valid PNGs, the bytes do not depend on the thread count, and bad
//! scenes exit with code 2, a message naming the file, line and key, and no
//! output file.

mod common;

use common::{files, proctex};
use std::path::Path;

/// The PNG's size, after checking the signature and the IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

fn render_bytes(dir: &Path, scene: &str, threads: &str) -> Vec<u8> {
    let out = dir.join(format!("{scene}-{threads}.png"));
    proctex()
        .args(["render", scene, "-o"])
        .arg(&out)
        .args([
            "--size",
            "24x16",
            "--spp",
            "1",
            "--quiet",
            "--threads",
            threads,
        ])
        .assert()
        .success();
    std::fs::read(out).unwrap()
}

#[test]
fn a_preset_renders_to_a_valid_png() {
    let dir = tempfile::tempdir().unwrap();
    let png = render_bytes(dir.path(), "basic", "1");
    assert_eq!(png_size(&png), (24, 16));
    // The image decodes and is not blank.
    let img = image::load_from_memory(&png).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (24, 16));
    let first = img.get_pixel(0, 0);
    assert!(img.pixels().any(|p| p != first));
}

#[test]
fn same_bytes_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    for scene in ["lecture", "mappings"] {
        let a = render_bytes(dir.path(), scene, "1");
        let b = render_bytes(dir.path(), scene, "2");
        assert!(a == b, "{scene}: output depends on the thread count");
    }
}

/// A small valid scene; each bad case edits one line of it.
const BASE: &str = r#"[camera]
position = [0, 1, 4]
look_at = [0, 0.5, 0]
up = [0, 1, 0]
fov = 40

[render]
size = [16, 12]
spp = 1

[[light]]
type = "point"
position = [2, 4, 3]
intensity = 30

[[object]]
name = "ball"
shape = { type = "sphere", radius = 0.5 }
transform = { translate = [0, 0.5, 0], rotate = [0, 10, 0], scale = 1 }
material = { color = { texture = "uv-grid", mapping = "spherical" } }
"#;

/// Renders `scene.toml` in `dir` into `out.png` with the `extra`
/// arguments, checks exit code 2 and that the problem is reported once
/// (one `error:` line, which names the scene file's line and column; a
/// texture description's problems follow it as a report), and returns the
/// whole report (`what` names the case in a failure).
fn failing_render(dir: &Path, extra: &[&str], what: &str) -> String {
    let out = proctex()
        .current_dir(dir)
        .args(["render", "scene.toml", "-o", "out.png", "--quiet"])
        .args(extra)
        .assert()
        .code(2)
        .get_output()
        .clone();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(lines.len(), 1, "{what}: expected one error line in {err}");
    let message = lines[0].trim_start_matches("error:").trim();
    assert_eq!(
        err.matches(message).count(),
        1,
        "{what}: the message is printed more than once: {err}"
    );
    err
}

/// Renders `BASE` with `from` replaced by `to` and checks: exit code 2, the
/// message starts at `scene.toml:LINE:`, contains every `want`, and no
/// output (or temporary) file is left.
fn bad(from: &str, to: &str, line: usize, want: &[&str]) {
    assert!(BASE.contains(from), "{from}");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), BASE.replace(from, to)).unwrap();
    std::fs::write(
        dir.path().join("broken.toml"),
        "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\nfrequncy = 2\n",
    )
    .unwrap();
    let last = failing_render(dir.path(), &[], to);
    let at = format!("error: scene.toml:{line}:");
    assert!(last.contains(&at), "{to}: expected {at} in {last}");
    for w in want {
        assert!(last.contains(w), "{to}: expected `{w}` in {last}");
    }
    assert_eq!(files(dir.path()), ["broken.toml", "scene.toml"], "{to}");
}

#[test]
fn missing_mesh_file() {
    bad(
        "type = \"sphere\", radius = 0.5",
        "type = \"mesh\", file = \"nope.obj\"",
        18,
        &["shape.file", "cannot load mesh", "nope.obj"],
    );
}

#[test]
fn degenerate_cameras() {
    bad(
        "look_at = [0, 0.5, 0]",
        "look_at = [0, 1, 4]",
        3,
        &["position and look_at are the same point"],
    );
    bad(
        "up = [0, 1, 0]",
        "up = [0, -0.5, -4]",
        4,
        &["camera.up", "parallel"],
    );
    bad("up = [0, 1, 0]", "up = [0, 0, 0]", 4, &["camera.up"]);
    for fov in ["0", "180", "-10", "nan"] {
        bad(
            "fov = 40",
            &format!("fov = {fov}"),
            5,
            &["camera.fov", "(0, 179]"],
        );
    }
    bad(
        "position = [0, 1, 4]",
        "position = [0, inf, 4]",
        2,
        &["camera.position", "NaN or infinite"],
    );
}

#[test]
fn bad_sphere_radius() {
    for r in ["0", "-1", "nan", "inf"] {
        bad(
            "radius = 0.5",
            &format!("radius = {r}"),
            18,
            &["sphere.radius", "> 0"],
        );
    }
}

#[test]
fn non_finite_transforms() {
    bad(
        "translate = [0, 0.5, 0]",
        "translate = [0, nan, 0]",
        19,
        &["transform.translate", "NaN"],
    );
    bad(
        "rotate = [0, 10, 0]",
        "rotate = [0, inf, 0]",
        19,
        &["transform.rotate", "NaN or infinite"],
    );
    bad(
        "scale = 1 }",
        "scale = -inf }",
        19,
        &["transform.scale", "NaN or infinite"],
    );
    bad("scale = 1 }", "scale = 0 }", 19, &["singular"]);
}

#[test]
fn textures_that_fail_to_load() {
    bad(
        "texture = \"uv-grid\"",
        "texture = \"nope.png\"",
        20,
        &["material.color.texture", "nope.png", "fails to load"],
    );
    bad(
        "texture = \"uv-grid\"",
        "texture = \"nope.toml\"",
        20,
        &[
            "material.color.texture",
            "nope.toml",
            "cannot read texture file",
        ],
    );
    // A broken description: the scene's place and key, and the
    // description's own file, line, column and suggestion.
    bad(
        "texture = \"uv-grid\"",
        "texture = \"broken.toml\"",
        20,
        &[
            "material.color.texture",
            "broken.toml:5:1",
            "did you mean `frequency`?",
        ],
    );
    bad(
        "texture = \"uv-grid\"",
        "texture = \"uv-gird\"",
        20,
        &["unknown texture 'uv-gird'", "did you mean 'uv-grid'?"],
    );
}

#[test]
fn unknown_keys_suggest_the_closest() {
    bad(
        "radius = 0.5",
        "radiuss = 0.5",
        18,
        &["radiuss", "did you mean `radius`?"],
    );
    bad(
        "intensity = 30",
        "intensty = 30",
        14,
        &["intensty", "did you mean `intensity`?"],
    );
    bad(
        "fov = 40",
        "fov = 40\nfvo = 3",
        6,
        &["fvo", "did you mean `fov`?"],
    );
}

/// `BASE` with the ball coloured by an embedded description `t`.
fn textured() -> String {
    BASE.replace("texture = \"uv-grid\"", "texture = \"t\"")
        + r#"
[texture.t]
version = 1
output = "c"
[texture.t.nodes.n]
type = "fbm"
frequency = 4
octaves = 3
[texture.t.nodes.c]
type = "grey"
input = "n"
"#
}

/// Renders `scene` (written to `dir/NAME.toml`) with `sets`; the PNG bytes.
fn render_set(dir: &Path, name: &str, scene: &str, sets: &[&str]) -> Vec<u8> {
    let file = dir.join(format!("{name}.toml"));
    let out = dir.join(format!("{name}.png"));
    std::fs::write(&file, scene).unwrap();
    let mut cmd = proctex();
    cmd.arg("render").arg(&file).arg("-o").arg(&out);
    cmd.args(["--size", "24x16", "--spp", "1", "--quiet"]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    cmd.assert().success();
    std::fs::read(out).unwrap()
}

/// `--set` changes the picture exactly as editing the file by hand does:
/// a parameter of an embedded description, and scene keys.
#[test]
fn set_changes_the_output_like_an_edit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = textured();
    let plain = render_set(d, "plain", &scene, &[]);
    let cases: [(&[&str], String); 3] = [
        (
            &["texture.t.n.frequency=9"],
            scene.replace("frequency = 4", "frequency = 9"),
        ),
        (
            // The full TOML path is the same override.
            &["texture.t.nodes.n.octaves=1"],
            scene.replace("octaves = 3", "octaves = 1"),
        ),
        (
            &["camera.fov=30", "object.ball.material.ks=0.9"],
            scene.replace("fov = 40", "fov = 30").replace(
                "mapping = \"spherical\" }",
                "mapping = \"spherical\" }, ks = 0.9",
            ),
        ),
    ];
    for (i, (sets, edited)) in cases.iter().enumerate() {
        assert_ne!(&scene, edited, "{sets:?}: the edit changed nothing");
        let set = render_set(d, &format!("set{i}"), &scene, sets);
        let by_hand = render_set(d, &format!("edit{i}"), edited, &[]);
        assert!(set != plain, "{sets:?}: the override changed nothing");
        assert!(set == by_hand, "{sets:?}: differs from the edited file");
    }
}

/// Renders `scene.toml` with `set` and checks: exit 2, the report
/// contains every `want`, and only the scene file is left in the folder.
fn bad_set(scene: &str, set: &str, want: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let last = failing_render(dir.path(), &["--set", set], set);
    for w in want {
        assert!(last.contains(w), "{set}: expected `{w}` in {last}");
    }
    assert_eq!(files(dir.path()), ["scene.toml"], "{set}");
}

#[test]
fn set_unknown_keys_are_errors() {
    let scene = textured();
    // The description's own check, at the override's line (after the
    // file and the `# --set overrides` line), with its suggestion.
    let at = format!("scene.toml:{}:", scene.lines().count() + 2);
    bad_set(
        &scene,
        "texture.t.n.frequncy=9",
        &[
            "`texture.t`",
            &at,
            "unknown key `frequncy`",
            "did you mean `frequency`?",
        ],
    );
    bad_set(
        &scene,
        "texture.t.m.frequency=9",
        &["no node `m`", "did you mean `n`?"],
    );
    bad_set(
        &scene,
        "texture.tt.n.frequency=9",
        &["no texture description `tt`", "did you mean `texture.t`?"],
    );
    bad_set(
        &scene,
        "camera.fvo=30",
        &[
            "--set `camera.fvo`",
            "expected one of `position`, `look_at`, `up`, `fov`",
            "did you mean `fov`?",
        ],
    );
    bad_set(
        &scene,
        "object.bal.material.ks=0.9",
        &["no entry `bal`", "entries: 0..=0, or by name: ball"],
    );
    bad_set(&scene, "camera", &["--set expects KEY=VALUE"]);
}

#[test]
fn set_bad_values_are_errors() {
    let scene = textured();
    bad_set(
        &scene,
        "texture.t.n.octaves=99",
        &["node `n` (fbm)", "`octaves` = 99", "integers in [1, 16]"],
    );
    bad_set(
        &scene,
        "texture.t.n.frequency=0",
        &["node `n`", "`frequency` = 0", "[1e-6, 1000000]"],
    );
    // A bare word is a node name (as for bake): a missing node.
    bad_set(
        &scene,
        "texture.t.n.frequency=fast",
        &["node `n`", "missing node `fast`"],
    );
    let at = format!("scene.toml:{}:", scene.lines().count() + 2);
    bad_set(
        &scene,
        "camera.fov=500",
        &[&at, "--set `camera.fov`", "(0, 179]"],
    );
    bad_set(
        &scene,
        "object.0.shape.radius=-1",
        &["--set `object.0.shape.radius`", "> 0"],
    );
}

#[test]
fn set_on_a_built_in_scene_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    proctex()
        .current_dir(dir.path())
        .args(["render", "basic", "-o", "out.png", "--set", "camera.fov=30"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("built-in scene"));
    assert!(files(dir.path()).is_empty());
}

/// A description file the scene refers to is addressed by its reference,
/// quoted; the file itself is not changed.
#[test]
fn set_changes_a_description_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let tex = "version = 1\noutput = \"c\"\n[nodes.n]\ntype = \"fbm\"\nfrequency = 4\n[nodes.c]\ntype = \"grey\"\ninput = \"n\"\n";
    let scene = BASE.replace("texture = \"uv-grid\"", "texture = \"t.toml\"");
    std::fs::write(d.join("t.toml"), tex).unwrap();
    let plain = render_set(d, "plain", &scene, &[]);
    let set = render_set(d, "set", &scene, &["texture.\"t.toml\".n.frequency=9"]);
    assert_eq!(std::fs::read_to_string(d.join("t.toml")).unwrap(), tex);
    std::fs::write(
        d.join("t.toml"),
        tex.replace("frequency = 4", "frequency = 9"),
    )
    .unwrap();
    let by_hand = render_set(d, "edit", &scene, &[]);
    assert!(set != plain && set == by_hand);
}
