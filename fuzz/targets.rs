//! The bodies of the fuzz targets, shared by `fuzz_targets/*.rs` (libFuzzer,
//! `cargo +nightly fuzz run NAME`) and the stable replay of the corpora in
//! `crates/proctex-cli/tests/fuzz_corpora.rs` (`cargo test`), so both run the
//! same checks. Each must return normally for any input: a panic is a
//! finding.

#![allow(dead_code)]

use std::path::Path;

/// The description parser, checker and compiler: any input parses or fails
/// with located problems; a compiled program evaluates a small image.
pub fn parse(data: &[u8]) {
    use proctex::raster::Frame;
    use proctex_graph::bake::Bake;
    use proctex_graph::{Graph, Options, Program};
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    match Graph::parse("fuzz.toml", src, &[]) {
        Ok(g) => {
            // Stay inside a small work budget: reaction-diffusion and huge
            // escape-time iteration counts are valid but slow; their
            // parsing and checking is what is fuzzed.
            let cheap =
                proctex_graph::cost::estimate(&g, None, 6.0).is_none_or(|c| c.total(6.0) < 1e7);
            if !cheap {
                return;
            }
            for o in &g.outputs {
                if let Ok(p) = Program::compile(&g, Some(&o.name), Options::default()) {
                    let _ = Bake::new(&p, 3, 2, Frame::of_image(g.scale, 3, 2)).image_rgb();
                }
            }
        }
        Err(e) => {
            assert!(!e.problems.is_empty());
            let _ = e.report(false);
        }
    }
}

/// `--set` overrides: each line of the input is one override of a fixed
/// description; they apply or fail with located problems.
pub fn set(data: &[u8]) {
    use proctex_graph::Graph;
    const BASE: &str = r#"version = 1
output = "g"
[nodes.n]
type = "fbm"
octaves = 4
[nodes.w]
type = "warp"
input = "n"
[nodes.g]
type = "grey"
input = { type = "clamp", input = "n", min = 0, max = 1 }
"#;
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let sets: Vec<String> = text.lines().take(64).map(str::to_owned).collect();
    match Graph::parse("fuzz.toml", BASE, &sets) {
        Ok(g) => assert!(!g.outputs.is_empty()),
        Err(e) => {
            assert!(!e.problems.is_empty());
            let _ = e.report(false);
        }
    }
}

/// The scene format: any text loads or fails with an error; a loaded scene
/// renders a 4 x 3 picture. Files it names resolve in a folder that does
/// not exist, so nothing outside the input is read.
pub fn scene(data: &[u8]) {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let base = Path::new("/nonexistent-proctex-fuzz-base");
    if let Ok(scene) = proctex_render::scene::file::parse(src, "fuzz.toml", base) {
        let opts = proctex_render::RenderOptions {
            width: 4,
            height: 3,
            spp: 1,
            seed: 0,
        };
        let _ = proctex_render::render(&scene, &opts, None);
    }
}

/// The image decoders through the table loader: any bytes, read as PNG,
/// JPEG and OpenEXR, decode or fail with an error naming the file, within
/// a 64 MiB budget (a bomb is an error, never an abort).
pub fn image(data: &[u8]) {
    use proctex::input::MemoryBudget;
    use proctex::table::load::{decode_with, ImageFormat};
    let budget = MemoryBudget { bytes: 64 << 20 };
    for format in [ImageFormat::Png, ImageFormat::Jpeg, ImageFormat::Exr] {
        if let Err(e) = decode_with(data, format, None, Path::new("fuzz.img"), budget) {
            assert!(e.to_string().contains("fuzz.img"), "{e}");
        }
    }
}

/// The OBJ loader: any bytes give a mesh with triangles or an error.
pub fn obj(data: &[u8]) {
    if let Ok(m) = proctex_render::shape::Mesh::from_obj_bytes(data) {
        assert!(m.triangle_count() > 0);
    }
}
