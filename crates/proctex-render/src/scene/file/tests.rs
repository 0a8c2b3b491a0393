use super::schema::with_suggestion;
use super::{load, parse, parse_with};
use crate::scene::Scene;
use crate::RenderError;
use glam::{DVec2, DVec3, Vec3};
use std::path::Path;

const GOOD: &str = r#"
[camera]
position = [0, 1, 5]
look_at = [0, 0.5, 0]
fov = 40

[render]
size = [64, 48]
spp = 2
ambient = 0.1

[[light]]
type = "point"
position = [2, 4, 3]
intensity = [30, 30, 30]

[[object]]
name = "floor"
shape = { type = "plane" }
material = { color = { texture = "checker", mapping = "planar", axis = "y" }, kd = 0.9 }

[[object]]
name = "ball"
shape = { type = "sphere", radius = 0.5 }
transform = { translate = [0, 0.5, 0] }
material = { color = { texture = "uv-grid", mapping = "uv", scale = [2, 1] }, ks = { texture = "checker", range = [0.1, 0.9] }, bump = { texture = "checker", strength = 0.01 } }
"#;

fn parse_str(s: &str) -> Result<Scene, RenderError> {
    parse(s, "test.toml", Path::new("."))
}

fn message(s: &str) -> String {
    match parse_str(s) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_good_scene_parses() {
    let s = parse_str(GOOD).unwrap();
    assert_eq!(s.objects.len(), 2);
    assert_eq!(s.size, (64, 48));
    assert_eq!(s.spp, 2);
    assert_eq!(s.objects[1].name, "ball");
}

#[test]
fn locations_and_suggestions() {
    let m = message(&GOOD.replace("radius = 0.5", "radus = 0.5"));
    assert!(m.starts_with("test.toml:24:"), "{m}");
    assert!(m.contains("did you mean `radius`?"), "{m}");
    let m = message(&GOOD.replace("\"uv-grid\"", "\"uv-gird\""));
    assert!(
        m.contains("did you mean 'uv-grid'?") && m.starts_with("test.toml:26:"),
        "{m}"
    );
    let m = message(&GOOD.replace("type = \"sphere\"", "type = \"sphear\""));
    assert!(m.contains("did you mean 'sphere'?"), "{m}");
    let m = message(&GOOD.replace("mapping = \"planar\"", "mapping = \"plnar\""));
    assert!(m.contains("did you mean 'planar'?"), "{m}");
    let m = message(&GOOD.replace("[camera]", "[camra]"));
    assert!(
        m.contains("did you mean `camera`?") || m.contains("missing field"),
        "{m}"
    );
}

#[test]
fn invalid_values_are_errors_at_their_place() {
    let m = message(&GOOD.replace("radius = 0.5", "radius = 0"));
    assert!(
        m.contains("sphere.radius") && m.starts_with("test.toml:24:"),
        "{m}"
    );
    let m = message(&GOOD.replace("look_at = [0, 0.5, 0]", "look_at = [0, 1, 5]"));
    assert!(m.contains("degenerate"), "{m}");
    let m = message(&GOOD.replace("translate = [0, 0.5, 0]", "translate = [0, nan, 0]"));
    assert!(m.contains("NaN"), "{m}");
    let m = message(&GOOD.replace(
        "type = \"plane\"",
        "type = \"mesh\", file = \"missing.obj\"",
    ));
    assert!(
        m.contains("cannot load mesh") && m.contains("missing.obj"),
        "{m}"
    );
    let m = message(&GOOD.replace("type = \"plane\"", "type = \"plane\", radius = 2"));
    assert!(m.contains("does not apply to a plane"), "{m}");
    let m = message(&GOOD.replace("scale = [2, 1] }", "scale = [2, 1], rotate = [0, 0, 0] }"));
    assert!(m.contains("unknown key `rotate`"), "{m}");
    let m = message(&GOOD.replace("position = [2, 4, 3]", "position = [2, 4]"));
    assert!(m.starts_with("test.toml:"), "{m}");
}

/// A scene whose ball uses an embedded description (`[texture.ramp]`)
/// as colour and as solid kD.
const EMBEDDED: &str = r#"
[camera]
position = [0, 1, 5]
look_at = [0, 0.5, 0]
fov = 40

[[object]]
name = "ball"
shape = { type = "sphere", radius = 0.5 }
material = { color = { texture = "ramp" }, kd = { solid = "ramp", output = "height" } }

[texture.ramp]
version = 1
[texture.ramp.output]
color = "grey"
height = "x"
[texture.ramp.nodes.x]
type = "coordinate"
axis = "x"
[texture.ramp.nodes.grey]
type = "grey"
input = "x"
"#;

fn ctx_uv(u: f64, v: f64, p: DVec3) -> crate::texture::TexCtx {
    crate::texture::TexCtx::point(p, DVec3::Z, DVec2::new(u, v), DVec3::X, DVec3::Y)
}

#[test]
fn embedded_descriptions_are_textures_and_solids() {
    let s = parse_str(EMBEDDED).unwrap();
    let m = &s.objects[0].material;
    // uv mapping: st = (u, 1 - v); the graph's x coordinate shown as grey.
    let c = m.color.eval(&ctx_uv(0.25, 0.5, DVec3::ZERO));
    assert!((c - Vec3::splat(0.25)).abs().max_element() < 1e-6, "{c}");
    // As a solid, the `height` output at the object-space point, in the
    // default kD range [0, 1].
    let kd = m.kd.eval(&ctx_uv(0.0, 0.0, DVec3::new(0.375, 0.1, 0.2)));
    assert!((kd - 0.375).abs() < 1e-6, "{kd}");
}

#[test]
fn embedded_description_errors_point_into_the_scene() {
    let bad = EMBEDDED.replace("axis = \"x\"", "axsi = \"x\"");
    let e = parse_str(&bad).err().unwrap();
    let m = e.to_string();
    // `axsi` is on line 19, column 1 of the scene.
    assert!(
        m.contains("test.toml:19:1") && m.contains("did you mean `axis`?"),
        "{m}"
    );
    assert!(matches!(e, RenderError::TextureGraph { .. }), "{m}");
    // An `output` the description does not have.
    let m = message(&EMBEDDED.replace("output = \"height\"", "output = \"heigth\""));
    assert!(
        m.contains("heigth") && m.starts_with("test.toml:10:"),
        "{m}"
    );
    // `output` on a preset reads its description file: an output it does
    // not have is reported with the preset's name.
    let m = message(&EMBEDDED.replace("solid = \"ramp\"", "solid = \"wood\""));
    assert!(m.contains("wood") && m.contains("height"), "{m}");
    // `output` on a renderer texture that is no preset stays unknown.
    let m = message(&EMBEDDED.replace("solid = \"ramp\"", "texture = \"uv-grid\""));
    assert!(m.contains("unknown key `output`"), "{m}");
}

/// A material set from a preset by name: colour, roughness, ao and the
/// normal map each read their own output of `mat-stone`, so the ball's
/// kd/ks follow the roughness map and ao lies in [0, 1] and varies.
#[test]
fn material_sets_read_named_outputs_of_presets() {
    let tex = |out: &str| {
        format!("{{ texture = \"mat-stone\", output = \"{out}\", mapping = \"spherical\", scale = [2, 1] }}")
    };
    let scene = GOOD.replace(
        "material = { color = { texture = \"uv-grid\", mapping = \"uv\", scale = [2, 1] }, ks = { texture = \"checker\", range = [0.1, 0.9] }, bump = { texture = \"checker\", strength = 0.01 } }",
        &format!(
            "material = {{ color = {}, roughness = {}, ao = {}, normal_map = {} }}",
            tex("albedo"),
            tex("roughness"),
            tex("ao"),
            tex("normal")
        ),
    );
    assert_ne!(scene, GOOD);
    let s = parse_str(&scene).unwrap();
    let m = &s.objects[1].material;
    assert!(m.roughness.is_some() && m.normal_map.is_some());
    let (mut ks, mut ao) = (Vec::new(), Vec::new());
    for i in 0..64 {
        let a = f64::from(i) * 0.7;
        let p = DVec3::new(a.cos(), (a * 0.31).sin(), a.sin()) * 0.5;
        let n = p.normalize();
        let ctx = crate::texture::TexCtx::point(p, n, DVec2::ZERO, DVec3::X, DVec3::Y);
        let e = m.eval(&ctx, n);
        assert!((e.kd + e.ks - 1.0).abs() < 1e-6 && (0.0..=1.0).contains(&e.ao));
        ks.push(e.ks);
        ao.push(e.ao);
    }
    let spread = |v: &[f32]| {
        v.iter().copied().fold(f32::NEG_INFINITY, f32::max)
            - v.iter().copied().fold(f32::INFINITY, f32::min)
    };
    assert!(spread(&ks) > 0.01 && spread(&ao) > 0.01, "{ks:?} {ao:?}");
    // `roughness` decides ks: both at once is refused, naming the key.
    let both = scene.replace("roughness = {", "ks = 0.3, roughness = {");
    let m = message(&both);
    assert!(m.contains("`ks` cannot be given with `roughness`"), "{m}");
}

#[test]
fn description_files_relative_to_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let tex = "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"perlin\"\nfrequency = 4\n";
    std::fs::create_dir(dir.path().join("tex")).unwrap();
    std::fs::write(dir.path().join("tex/noise.toml"), tex).unwrap();
    let scene = GOOD.replace("texture = \"uv-grid\"", "texture = \"tex/noise.toml\"");
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, &scene).unwrap();
    assert!(load(&path).is_ok());
    // Also as a solid.
    std::fs::write(
        &path,
        GOOD.replace(
            "texture = \"uv-grid\", mapping = \"uv\", scale = [2, 1]",
            "solid = \"tex/noise.toml\"",
        ),
    )
    .unwrap();
    assert!(load(&path).is_ok());
    // A missing file names the path and the scene key, at the reference.
    std::fs::write(&path, scene.replace("noise.toml", "nosie.toml")).unwrap();
    let m = load(&path).err().unwrap().to_string();
    assert!(
        m.contains("scene.toml:26:")
            && m.contains("material.color.texture")
            && m.contains("nosie.toml"),
        "{m}"
    );
    // A broken description keeps its own file, line, column and
    // suggestion.
    std::fs::write(
        dir.path().join("tex/noise.toml"),
        tex.replace("frequency", "frequncy"),
    )
    .unwrap();
    std::fs::write(&path, &scene).unwrap();
    let m = load(&path).err().unwrap().to_string();
    assert!(
        m.contains("scene.toml:26:")
            && m.contains("noise.toml:5:1")
            && m.contains("did you mean `frequency`?"),
        "{m}"
    );
}

/// Locations count characters, not bytes: non-ASCII text before a problem
/// (comments, names, strings) does not shift or break its column.
#[test]
fn locations_after_non_ascii_text() {
    let src = GOOD
        .replace(
            "[camera]",
            "# Szene für die Vorlesung: Kugel über dem Boden, ☀ von oben\n[camera]",
        )
        .replace("name = \"ball\"", "name = \"Kugel ⚽\"")
        .replace("radius = 0.5", "radus = 0.5 ");
    let m = message(&src);
    // Line 25 (one comment line more than GOOD), column of `radus` in
    // characters: `shape = { type = "sphere", ` is 27 characters.
    assert!(m.starts_with("test.toml:25:28:"), "{m}");
    assert!(m.contains("did you mean `radius`?"), "{m}");
    // A problem inside a non-ASCII value.
    let m = message(&GOOD.replace("type = \"sphere\"", "type = \"sphère\""));
    assert!(
        m.starts_with("test.toml:24:18:") && m.contains("'sphère'"),
        "{m}"
    );
    // A lexer error right after a multi-byte character.
    let m = message(&GOOD.replace("fov = 40", "fov = 40 # ☀☀\nfoo = ü"));
    assert!(m.starts_with("test.toml:6:7:"), "{m}");
}

#[test]
fn suggestions_from_toml_messages() {
    assert_eq!(
        with_suggestion("unknown field `radus`, expected one of `type`, `radius`, `min`"),
        "unknown field `radus`, expected one of `type`, `radius`, `min` (did you mean `radius`?)"
    );
    assert_eq!(with_suggestion("invalid type"), "invalid type");
}

fn parse_set(src: &str, sets: &[&str]) -> Result<Scene, RenderError> {
    let sets: Vec<String> = sets.iter().map(|s| (*s).to_owned()).collect();
    parse_with(src, "test.toml", Path::new("."), &sets)
}

fn set_message(src: &str, sets: &[&str]) -> String {
    match parse_set(src, sets) {
        Ok(_) => panic!("expected an error for {sets:?}"),
        Err(e) => e.to_string(),
    }
}

/// A 12x8, 1 spp rendering (for comparing scenes).
fn pixels(s: &Scene) -> Vec<Vec3> {
    let opts = crate::RenderOptions {
        width: 12,
        height: 8,
        spp: 1,
        seed: 0,
    };
    crate::render(s, &opts, None).unwrap().pixels
}

/// Scene keys set with `--set` give the scene the edited file gives,
/// entries picked by index or by name alike.
#[test]
fn set_scene_keys_equal_the_edited_file() {
    let edited = GOOD
        .replace("fov = 40", "fov = 30")
        .replace("kd = 0.9", "kd = 0.4");
    let want = pixels(&parse_str(&edited).unwrap());
    assert_ne!(want, pixels(&parse_str(GOOD).unwrap()));
    for sets in [
        ["camera.fov=30", "object.floor.material.kd=0.4"],
        ["camera.fov = 30", "object.0.material.kd=0.4"],
    ] {
        assert!(pixels(&parse_set(GOOD, &sets).unwrap()) == want, "{sets:?}");
    }
    // A later override wins; a missing table is created.
    let s = parse_set(GOOD, &["render.spp=3", "render.spp=5"]).unwrap();
    assert_eq!(s.spp, 5);
    let s = parse_set(EMBEDDED, &["render.size=[8, 4]"]).unwrap();
    assert_eq!(s.size, (8, 4));
}

/// `texture.NAME.NODE.KEY` changes an embedded description as editing
/// it does; the full TOML path (with `nodes.`) is the same override.
#[test]
fn set_texture_parameters() {
    let edited = EMBEDDED.replace("axis = \"x\"", "axis = \"y\"");
    let want = pixels(&parse_str(&edited).unwrap());
    assert_ne!(want, pixels(&parse_str(EMBEDDED).unwrap()));
    for set in ["texture.ramp.x.axis=y", "texture.ramp.nodes.x.axis=\"y\""] {
        assert!(
            pixels(&parse_set(EMBEDDED, &[set]).unwrap()) == want,
            "{set}"
        );
    }
    // A bad value: the description's own message, at the override.
    let e = parse_set(EMBEDDED, &["camera.fov=41", "texture.ramp.x.axis=w"]).unwrap_err();
    let RenderError::TextureGraph { source, key, .. } = &e else {
        panic!("{e}");
    };
    assert_eq!(key, "texture.ramp");
    let p = &source.problems[0];
    assert_eq!(p.kind, proctex_graph::ErrorKind::OutOfRange, "{e}");
    // Both overrides are listed after the 22 lines of the file and the
    // section's header: the second is on line 25.
    assert_eq!(p.line, 25, "{e}");
    let m = set_message(EMBEDDED, &["texture.ramp.x.axsi=y"]);
    assert!(
        m.contains("unknown key `axsi`") && m.contains("did you mean `axis`?"),
        "{m}"
    );
    let m = set_message(EMBEDDED, &["texture.rmap.x.axis=y"]);
    assert!(
        m.contains("no texture description `rmap`") && m.contains("did you mean `texture.ramp`?"),
        "{m}"
    );
}

#[test]
fn bad_set_overrides_name_the_key() {
    // Values are checked as in the file, the message naming the key.
    let m = set_message(GOOD, &["camera.fov=500"]);
    assert!(
        m.contains("--set `camera.fov`") && m.contains("(0, 179]"),
        "{m}"
    );
    // The location is the override's line (past the file's 26 lines).
    assert!(m.starts_with("test.toml:28:"), "{m}");
    let m = set_message(GOOD, &["camera.fvo=30"]);
    assert!(
        m.contains("unknown field `fvo`") && m.contains("did you mean `fov`?"),
        "{m}"
    );
    let m = set_message(GOOD, &["object.2.material.kd=1"]);
    assert!(
        m.contains("no entry `2`") && m.contains("0..=1") && m.contains("floor, ball"),
        "{m}"
    );
    let m = set_message(GOOD, &["light.0.direction=[0, -1, 0]"]);
    assert!(
        m.contains("--set `light.0.direction`: a point light takes `position`"),
        "{m}"
    );
    let m = set_message(GOOD, &["camera=5"]);
    assert!(
        m.ends_with("invalid type: integer `5`, expected a table"),
        "{m}"
    );
    let m = set_message(GOOD, &["camera.fov.x=1"]);
    assert!(
        m.contains("`camera.fov` is a value (integer), not a table"),
        "{m}"
    );
    for bad in [
        "camera.fov",
        "=1",
        "camera..fov=1",
        "camera.fov=a b",
        "texture.ramp",
    ] {
        let m = set_message(GOOD, &[bad]);
        assert!(m.contains("--set"), "{bad}: {m}");
    }
}

/// Library errors behind a scene diagnostic stay reachable as typed
/// sources (`std::error::Error::source`), not only as text.
#[test]
fn causes_are_typed_sources() {
    use std::error::Error;
    let e = parse_str(&GOOD.replace(
        "type = \"plane\"",
        "type = \"mesh\", file = \"missing.obj\"",
    ))
    .unwrap_err();
    let cause = e.source().and_then(|c| c.downcast_ref::<RenderError>());
    let Some(RenderError::Mesh { path, source }) = cause else {
        panic!("{e}: {cause:?}");
    };
    assert!(path.ends_with("missing.obj"), "{path:?}");
    assert!(
        matches!(source, crate::shape::MeshError::Read(_)),
        "{source}"
    );
    // An invalid value keeps the library's own error.
    let e = parse_str(&GOOD.replace("radius = 0.5", "radius = 0")).unwrap_err();
    let cause = e.source().and_then(|c| c.downcast_ref::<RenderError>());
    assert!(matches!(cause, Some(RenderError::Invalid { .. })), "{e}");
    // A description file that cannot be read: the I/O error.
    let e = parse_str(&GOOD.replace("\"uv-grid\"", "\"no-such-file.toml\"")).unwrap_err();
    let io = e.source().and_then(|c| c.downcast_ref::<std::io::Error>());
    assert_eq!(
        io.map(std::io::Error::kind),
        Some(std::io::ErrorKind::NotFound),
        "{e}"
    );
}
