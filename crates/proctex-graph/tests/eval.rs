//! Evaluation properties: analytic gradients against central differences,
//! `--tileable` seams, thread-count independence, and a mutation fuzz of
//! the parser (no panics on any input).
#![allow(clippy::result_large_err)] // GraphError: see the crate root

use glam::{DVec2, Vec3};
use proctex::raster::Frame;
use proctex::Seed;
use proctex_graph::bake::Bake;
use proctex_graph::{ErrorKind, Graph, Options, Program};
use proptest::prelude::*;

fn compile(
    src: &str,
    out: Option<&str>,
    tile: Option<DVec2>,
) -> Result<Program, proctex_graph::GraphError> {
    let g = Graph::parse("t.toml", src, &[])?;
    Program::compile(
        &g,
        out,
        Options {
            seed: Seed(3),
            tile,
        },
    )
}

/// A height built from nodes that all have analytic gradients: a warped,
/// frequency-modulated Perlin noise through math nodes.
const HEIGHT: &str = r#"
version = 1
scale = 2.0
z = 0.3
[output]
analytic = "n_analytic"
fd = "n_fd"
[nodes.w]
type = "warp"
x = { type = "perlin", seed = 1, frequency = 1.5 }
y = { type = "perlin", seed = 2, frequency = 1.5 }
amount = 0.3
[nodes.h]
type = "remap"
input = { type = "mul", a = { type = "fbm", dims = 3, domain = "w", frequency = { type = "add", a = 2, b = { type = "coordinate", axis = "y" } }, octaves = 3 }, b = { type = "pow", a = { type = "improved", seed = 4 }, b = 2 } }
from_min = -1
from_max = 1
[nodes.n_analytic]
type = "normal_map"
height = "h"
strength = 1
[nodes.n_fd]
type = "normal_map"
height = { type = "channel", input = { type = "rgb", r = "h" } }
strength = 1
"#;

#[test]
fn analytic_gradients_match_central_differences() {
    let n = 32;
    let fr = Frame::of_image(2.0, n, n);
    let a = Bake::new(&compile(HEIGHT, Some("analytic"), None).unwrap(), n, n, fr).image_rgb();
    let f = Bake::new(&compile(HEIGHT, Some("fd"), None).unwrap(), n, n, fr).image_rgb();
    let grad = |c: Vec3| {
        let v = c * 2.0 - Vec3::ONE;
        (-v.x / v.z, v.y / v.z)
    };
    let mut worst = 0.0f32;
    let mut largest = 0.0f32;
    for (x, y) in a.iter().zip(&f) {
        let (ga, gf) = (grad(*x), grad(*y));
        let e = (ga.0 - gf.0).abs().max((ga.1 - gf.1).abs());
        largest = largest.max(ga.0.abs().max(ga.1.abs()));
        worst = worst.max(e / (1.0 + ga.0.abs().max(ga.1.abs())));
    }
    // The field has real slope, and both paths agree to FD accuracy.
    assert!(largest > 0.5, "slope {largest}");
    assert!(
        worst < 2e-2,
        "analytic vs central difference: relative error {worst}"
    );
}

fn seam_stats(img: &[f32], n: usize) -> (f64, f64) {
    let (mut seam, mut inner, mut k) = (0.0, 0.0, 0usize);
    for j in 0..n {
        let row = &img[j * n..(j + 1) * n];
        seam += f64::from((row[n - 1] - row[0]).abs());
        seam += f64::from((img[(n - 1) * n + j] - img[j]).abs());
        for i in 0..n - 1 {
            inner += f64::from((row[i + 1] - row[i]).abs());
            k += 1;
        }
    }
    (seam / (2 * n) as f64, inner / k as f64)
}

const TILE: &str = r#"
version = 1
scale = 3.0
output = "h"
[nodes.h]
type = "add"
a = { type = "fbm", frequency = 2, octaves = 5 }
b = { type = "mul", a = 0.3, b = { type = "value", frequency = 4, domain = { type = "warp", x = { type = "perlin", frequency = 1 }, amount = 0.2 } } }
"#;

#[test]
fn tileable_bakes_have_no_seam() {
    let n = 96;
    let fr = Frame::of_image(3.0, n as u32, n as u32);
    let tiled = Bake::new(
        &compile(TILE, None, Some(fr.size)).unwrap(),
        n as u32,
        n as u32,
        fr,
    )
    .image_scalar();
    let plain =
        Bake::new(&compile(TILE, None, None).unwrap(), n as u32, n as u32, fr).image_scalar();
    let (seam_t, inner_t) = seam_stats(&tiled, n);
    let (seam_p, inner_p) = seam_stats(&plain, n);
    // Wrap-around differences look like neighbouring interior pixels...
    assert!(
        seam_t < 1.6 * inner_t && seam_t > 0.6 * inner_t,
        "tileable seam {seam_t} vs interior {inner_t}"
    );
    // ...while the same graph without --tileable has a visible seam.
    assert!(
        seam_p > 3.0 * inner_p,
        "plain seam {seam_p} vs interior {inner_p}"
    );
    // Exact periodicity: the frame shifted by one extent is bit-identical.
    let shifted = Frame {
        origin: DVec2::new(3.0, -3.0),
        size: fr.size,
    };
    let again = Bake::new(
        &compile(TILE, None, Some(fr.size)).unwrap(),
        n as u32,
        n as u32,
        shifted,
    )
    .image_scalar();
    assert!(tiled
        .iter()
        .zip(&again)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
}

#[test]
fn tileable_fails_naming_the_node() {
    let src = "version = 1\noutput = \"h\"\n[nodes.h]\ntype = \"perlin\"\ndomain = \"r\"\n[nodes.r]\ntype = \"rotate\"\ndegrees = 30\n";
    let e = compile(src, None, Some(DVec2::splat(1.0)))
        .err()
        .expect("must fail");
    assert!(e.has(ErrorKind::NotTileable));
    assert!(
        e.problems[0].message.contains("`r` (rotate)"),
        "{}",
        e.plain()
    );
    let src = "version = 1\noutput = \"h\"\n[nodes.h]\ntype = \"perlin\"\nfrequency = 2.5\n";
    let e = compile(src, None, Some(DVec2::splat(1.0)))
        .err()
        .expect("must fail");
    assert!(
        e.problems[0].message.contains("`h` (perlin)")
            && e.problems[0].message.contains("whole number"),
        "{}",
        e.plain()
    );
}

#[test]
fn same_pixels_for_any_thread_count() {
    let p = compile(TILE, None, None).unwrap();
    let fr = Frame::of_image(3.0, 37, 23);
    let run = |t| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| Bake::new(&p, 37, 23, fr).image_scalar())
    };
    let (a, b) = (run(1), run(3));
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
}

const SEEDS: &[&str] = &[TILE, HEIGHT, "version = 1\noutput = \"c\"\n[nodes.c]\ntype = \"ramp\"\ninput = { type = \"select\", input = \"x\", threshold = 0.5 }\nstops = [[0, 1, 0, 0], [1, 0, 1, 0]]\n[nodes.x]\ntype = \"coordinate\"\n"];
const ALPHABET: &[u8] = b" \n=[]{}\",.#0123456789abcdefxyz_-+";

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]
    /// Random edits of valid files never panic: they parse and evaluate, or
    /// fail with located problems.
    #[test]
    fn mutated_descriptions_never_panic(which in 0..SEEDS.len(), edits in prop::collection::vec((0usize..4096, 0usize..3, 0usize..ALPHABET.len()), 1..8)) {
        let mut s: Vec<u8> = SEEDS[which].as_bytes().to_vec();
        for (pos, op, ch) in edits {
            let pos = pos % (s.len() + 1);
            match op {
                0 => s.insert(pos, ALPHABET[ch]),
                1 if pos < s.len() => { s.remove(pos); }
                _ if pos < s.len() => s[pos] = ALPHABET[ch],
                _ => {}
            }
        }
        let src = String::from_utf8_lossy(&s).into_owned();
        match Graph::parse("m.toml", &src, &[]) {
            Ok(g) => {
                let _ = g.outputs.len();
                if let Ok(p) = Program::compile(&g, None, Options::default()) {
                    let _ = Bake::new(&p, 4, 3, Frame::of_image(g.scale, 4, 3)).image_rgb();
                }
            }
            Err(e) => {
                prop_assert!(!e.problems.is_empty());
                let _ = e.report(false);
            }
        }
    }
}

/// The tutorial's example files parse and compile (the docs stay honest).
#[test]
fn docs_examples_compile() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/examples");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        let src = std::fs::read_to_string(&path).unwrap();
        // Scene files (`proctex render`, with a [camera]) sit beside the
        // descriptions they use; proctex-render tests them.
        if src.lines().any(|l| l.trim() == "[camera]") {
            continue;
        }
        let g = Graph::parse(&path.display().to_string(), &src, &[])
            .unwrap_or_else(|e| panic!("{}", e.plain()));
        for o in &g.outputs {
            Program::compile(&g, Some(&o.name), Options::default())
                .unwrap_or_else(|e| panic!("{}", e.plain()));
        }
        n += 1;
    }
    assert!(n >= 2);
}

/// Compiled programs' point batches equal their one-point entries bit for
/// bit, as planar fields (`(x, y)`) and as solids (3D points): values,
/// colours, and gradients (central differences over the batch, the
/// default `sample_grad64` point by point). On every preset's description,
/// the docs examples and `HEIGHT`, every output, at 37 points (not a
/// multiple of the 16-lane point kernels) including negative and large
/// coordinates.
#[test]
fn point_batches_equal_one_point_calls() {
    use glam::DVec3;
    use proctex::{ColorField, Field, ValueGrad2, ValueGrad3};
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut sources = vec![("HEIGHT".to_owned(), HEIGHT.to_owned())];
    for dir in ["crates/proctex-presets/presets", "docs/examples"] {
        let mut paths: Vec<_> = std::fs::read_dir(format!("{root}/{dir}"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        paths.sort();
        for path in paths {
            let src = std::fs::read_to_string(&path).unwrap();
            if !src.lines().any(|l| l.trim() == "[camera]") {
                sources.push((path.display().to_string(), src));
            }
        }
    }
    assert!(sources.len() > 20, "{}", sources.len());
    let p3: Vec<DVec3> = (0..37)
        .map(|i| {
            let t = f64::from(i);
            DVec3::new(t * 0.173 - 3.1, (t * 0.61).sin() * 2.5, t * -0.047 + 0.4)
                * if i % 9 == 4 { 4093.5 } else { 1.0 }
        })
        .collect();
    let p2: Vec<DVec2> = p3.iter().map(|p| p.truncate()).collect();
    let b2 = |g: &ValueGrad2| [g.value, g.grad.x, g.grad.y].map(f32::to_bits);
    let b3 = |g: &ValueGrad3| [g.value, g.grad.x, g.grad.y, g.grad.z].map(f32::to_bits);
    let bc = |c: &Vec3| [c.x, c.y, c.z].map(f32::to_bits);
    for (file, src) in &sources {
        let g = Graph::parse(file, src, &[]).unwrap_or_else(|e| panic!("{}", e.plain()));
        for o in &g.outputs {
            let what = format!("{file} output {}", o.name);
            let opts = Options {
                seed: Seed(5),
                tile: None,
            };
            let prog = Program::compile(&g, Some(&o.name), opts).unwrap();
            let mut v = vec![0.0f32; p2.len()];
            Field::<DVec2>::sample_points(&prog, &p2, &mut v);
            let mut gr = vec![ValueGrad2::default(); p2.len()];
            Field::<DVec2>::sample_points_grad(&prog, &p2, &mut gr);
            let mut c = vec![Vec3::ZERO; p2.len()];
            ColorField::<DVec2>::color_points(&prog, &p2, &mut c);
            for (i, &p) in p2.iter().enumerate() {
                let one = Field::<DVec2>::sample64(&prog, p);
                assert_eq!(v[i].to_bits(), one.to_bits(), "{what}: value at {p}");
                let want = Field::<DVec2>::sample_grad64(&prog, p);
                assert_eq!(b2(&gr[i]), b2(&want), "{what}: gradient at {p}");
                let want = ColorField::<DVec2>::color(&prog, p);
                assert_eq!(bc(&c[i]), bc(&want), "{what}: colour at {p}");
            }
            let solid = proctex_graph::Solid(prog);
            let mut v = vec![0.0f32; p3.len()];
            solid.sample_points(&p3, &mut v);
            let mut gr = vec![ValueGrad3::default(); p3.len()];
            solid.sample_points_grad(&p3, &mut gr);
            let mut c = vec![Vec3::ZERO; p3.len()];
            solid.color_points(&p3, &mut c);
            for (i, &p) in p3.iter().enumerate() {
                let one = solid.sample64(p);
                assert_eq!(v[i].to_bits(), one.to_bits(), "{what}: solid value at {p}");
                let want = solid.sample_grad64(p);
                assert_eq!(b3(&gr[i]), b3(&want), "{what}: solid gradient at {p}");
                assert_eq!(
                    bc(&c[i]),
                    bc(&solid.color(p)),
                    "{what}: solid colour at {p}"
                );
            }
        }
    }
}
