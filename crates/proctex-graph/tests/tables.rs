//! Table nodes in graphs: reaction-diffusion and image tables under
//! `--tileable`, image load errors pointing at the `path` value, relative
//! paths against the description's folder, and analytic gradients through
//! mappings and tables.
#![allow(clippy::result_large_err)] // GraphError: see the crate root

use glam::{DVec2, Vec3};
use proctex::raster::Frame;
use proctex::table::{BitDepth, ColorSpace, ImageFormat, SaveOptions};
use proctex::Seed;
use proctex_graph::bake::Bake;
use proctex_graph::{ErrorKind, Graph, GraphError, Options, Program};

fn compile_graph(g: &Graph, out: Option<&str>, tile: Option<DVec2>) -> Result<Program, GraphError> {
    Program::compile(
        g,
        out,
        Options {
            seed: Seed(1),
            tile,
        },
    )
}

fn compile(src: &str, tile: Option<DVec2>) -> Result<Program, GraphError> {
    compile_graph(&Graph::parse("t.toml", src, &[])?, None, tile)
}

const REACTION: &str = r#"
version = 1
scale = 2.0
output = "h"
[nodes.h]
type = "gray_scott"
feed = 0.03
kill = 0.062
steps = 300
width = 24
height = 24
seeds = 4
"#;

/// A tileable bake of a whole number of repeat-wrapped tiles is exactly
/// periodic (the frame shifted by the extent gives the same bits), and its
/// wrap-around difference looks like neighbouring interior pixels.
#[test]
fn reaction_tables_tile_over_whole_tiles() {
    let n = 48u32;
    let fr = Frame::of_image(2.0, n, n);
    let p = compile(REACTION, Some(fr.size)).unwrap();
    let img = Bake::new(&p, n, n, fr).image_scalar();
    let shifted = Frame {
        origin: DVec2::new(-2.0, 4.0),
        size: fr.size,
    };
    let again = Bake::new(&p, n, n, shifted).image_scalar();
    assert!(img
        .iter()
        .zip(&again)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    let n = n as usize;
    let (mut seam, mut inner) = (0.0f64, 0.0f64);
    for j in 0..n {
        seam += f64::from((img[j * n + n - 1] - img[j * n]).abs());
        inner += (0..n - 1)
            .map(|i| f64::from((img[j * n + i + 1] - img[j * n + i]).abs()))
            .sum::<f64>()
            / (n - 1) as f64;
    }
    assert!(
        inner > 0.0 && seam < 1.6 * inner && seam > 0.4 * inner,
        "seam {seam} interior {inner}"
    );
}

#[test]
fn tileable_table_errors_name_the_node_and_the_reason() {
    // Not whole tiles.
    let e = compile(REACTION, Some(DVec2::splat(2.5)))
        .err()
        .expect("must fail");
    assert!(e.has(ErrorKind::NotTileable));
    let m = &e.problems[0].message;
    assert!(
        m.contains("`h` (gray_scott)") && m.contains("whole number"),
        "{m}"
    );
    // A wrap that does not repeat.
    let src = REACTION.replace("seeds = 4", "seeds = 4\nwrap = \"clamp\"");
    let e = compile(&src, Some(DVec2::splat(2.0)))
        .err()
        .expect("must fail");
    let m = &e.problems[0].message;
    assert!(
        m.contains("`h` (gray_scott)") && m.contains("wrap = \"clamp\""),
        "{m}"
    );
    // The same graph without --tileable is fine.
    assert!(compile(&src, None).is_ok());
    let src =
        "version = 1\noutput = \"t\"\n[nodes.t]\ntype = \"random_table\"\nwrap = \"mirror\"\n";
    let e = compile(src, Some(DVec2::splat(1.0)))
        .err()
        .expect("must fail");
    assert!(
        e.problems[0].message.contains("`t` (random_table)"),
        "{}",
        e.plain()
    );
    // A mapping is not periodic.
    let src = "version = 1\noutput = \"t\"\n[nodes.t]\ntype = \"random_table\"\ndomain = { type = \"spherical_map\" }\n";
    let e = compile(src, Some(DVec2::splat(1.0)))
        .err()
        .expect("must fail");
    assert!(
        e.problems[0].message.contains("(spherical_map)"),
        "{}",
        e.plain()
    );
}

#[test]
fn reaction_parameter_errors_name_the_bound() {
    let src = REACTION.replace("seeds = 4", "seeds = 4\ndu = 0.5");
    let e = compile(&src, None).err().expect("must fail");
    let p = &e.problems[0];
    assert_eq!(p.kind, ErrorKind::Build);
    assert!(
        p.message.contains("`h` (gray_scott)") && p.message.contains("dt * max(du, dv)"),
        "{}",
        e.plain()
    );
    assert!(p.location.starts_with("t.toml:"), "{}", p.location);
    // Out-of-range values are caught by the parser, naming the key and line.
    let src = REACTION.replace("width = 24", "width = 2");
    let e = Graph::parse("t.toml", &src, &[]).expect_err("must fail");
    let p = &e.problems[0];
    assert_eq!(p.kind, ErrorKind::OutOfRange);
    assert!(p.message.contains("`width`"), "{}", p.message);
    assert_eq!(p.line, 10);
}

fn write_png(path: &std::path::Path) {
    let tex = proctex_graph::nodes::table::random_table(Seed(9), 4).unwrap();
    let opts = SaveOptions {
        format: ImageFormat::Png,
        depth: BitDepth::U8,
        space: ColorSpace::Srgb,
    };
    proctex::table::save(&tex, opts, path).unwrap();
}

#[test]
fn image_load_errors_point_at_the_path_value() {
    let dir = std::env::temp_dir().join(format!("proctex-graph-tables-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.png");
    let src = format!(
        "version = 1\noutput = \"img\"\n\n[nodes.img]\ntype = \"image\"\npath = {:?}\n",
        missing.display().to_string()
    );
    let e = compile(&src, None).err().expect("must fail");
    assert_eq!(e.problems.len(), 1, "{}", e.plain());
    let p = &e.problems[0];
    assert_eq!(p.kind, ErrorKind::Build);
    assert_eq!((p.line, p.column), (6, 8), "{}", e.plain());
    assert!(p.location.starts_with("t.toml:6:8"));
    assert!(
        p.message.contains("`img` (image)") && p.message.contains("missing.png"),
        "{}",
        p.message
    );
    // The OS error is part of the message.
    let os = std::io::Error::from(std::io::ErrorKind::NotFound).to_string();
    let enoent = std::io::Error::from_raw_os_error(2).to_string();
    assert!(
        p.message.contains(&enoent) || p.message.contains(&os),
        "{}",
        p.message
    );
    assert_eq!(p.label, "this `path`");
    // A file that is not an image: the decoder's error.
    let junk = dir.join("junk.png");
    std::fs::write(&junk, b"not a png").unwrap();
    let src = src.replace("missing.png", "junk.png");
    let e = compile(&src, None).err().expect("must fail");
    let p = &e.problems[0];
    assert!(
        p.message.contains("cannot decode") && p.message.contains("junk.png"),
        "{}",
        p.message
    );
    assert_eq!((p.line, p.column), (6, 8));
    // An unknown extension.
    let src = src.replace("junk.png", "x.tiff");
    let e = compile(&src, None).err().expect("must fail");
    assert!(
        e.problems[0].message.contains("unsupported image format"),
        "{}",
        e.plain()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn relative_image_paths_resolve_against_the_description_folder() {
    let dir = std::env::temp_dir().join(format!("proctex-graph-rel-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("tex")).unwrap();
    write_png(&dir.join("tex/a.png"));
    let desc = dir.join("desc.toml");
    std::fs::write(
        &desc,
        "version = 1\noutput = \"img\"\n[nodes.img]\ntype = \"image\"\npath = \"tex/a.png\"\nfilter = \"nearest\"\n",
    )
    .unwrap();
    let g = Graph::parse_file(&desc, &[]).unwrap();
    assert_eq!(g.base_dir.as_deref(), Some(dir.as_path()));
    let p = compile_graph(&g, None, None).unwrap();
    let img = Bake::new(&p, 4, 4, Frame::of_image(1.0, 4, 4)).image_rgb();
    let want = proctex::table::load(&dir.join("tex/a.png"), None)
        .unwrap()
        .texture;
    for (i, c) in img.iter().enumerate() {
        assert_eq!(*c, want.texel(i % 4, i / 4).truncate(), "texel {i}");
    }
    // Under --tileable a repeat-wrapped image over whole tiles is accepted.
    assert!(compile_graph(&g, None, Some(DVec2::splat(1.0))).is_ok());
    // The same text without a folder (a string, an embedded preset).
    let src = std::fs::read_to_string(&desc).unwrap();
    let e = compile(&src, None).err().expect("must fail");
    let p = &e.problems[0];
    assert!(
        p.message.contains("relative image path 'tex/a.png'"),
        "{}",
        p.message
    );
    assert_eq!((p.line, p.column), (5, 8));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 2D table on a solid through a mapping: analytic gradients (table
/// derivatives times the mapping's du/dp) agree with central differences.
#[test]
fn gradients_flow_through_mappings_and_tables() {
    let src = r#"
version = 1
scale = 1.0
z = 0.2
[output]
analytic = "na"
fd = "nf"
[nodes.h]
type = "turing"
steps = 200
width = 16
height = 16
filter = "bspline"
domain = { type = "planar_map", s = [0.7, 0.2, 0.5], t = [-0.2, 0.9, 0.3] }
[nodes.na]
type = "normal_map"
height = "h"
strength = 0.05
[nodes.nf]
type = "normal_map"
height = { type = "channel", input = { type = "rgb", r = "h" } }
strength = 0.05
"#;
    let g = Graph::parse("g.toml", src, &[]).unwrap();
    let n = 24;
    let fr = Frame::of_image(1.0, n, n);
    let a = Bake::new(
        &compile_graph(&g, Some("analytic"), None).unwrap(),
        n,
        n,
        fr,
    )
    .image_rgb();
    let f = Bake::new(&compile_graph(&g, Some("fd"), None).unwrap(), n, n, fr).image_rgb();
    let grad = |c: Vec3| {
        let v = c * 2.0 - Vec3::ONE;
        (v.x / v.z, v.y / v.z)
    };
    let (mut worst, mut largest) = (0.0f32, 0.0f32);
    for (x, y) in a.iter().zip(&f) {
        let (ga, gf) = (grad(*x), grad(*y));
        largest = largest.max(ga.0.abs().max(ga.1.abs()));
        worst = worst
            .max((ga.0 - gf.0).abs().max((ga.1 - gf.1).abs()) / (1.0 + ga.0.abs().max(ga.1.abs())));
    }
    assert!(largest > 0.05, "slope {largest}");
    assert!(worst < 2e-2, "analytic vs central difference: {worst}");
}
