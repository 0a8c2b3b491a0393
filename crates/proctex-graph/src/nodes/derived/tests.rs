use super::*;
use crate::bake::Bake;
use crate::{ErrorKind, Graph, GraphError, Options, Program};
use glam::DVec2;
use proctex::raster::Frame;

fn graph(body: &str) -> Result<Graph, GraphError> {
    Graph::parse(
        "d.toml",
        &format!("version = 1\noutput = \"o\"\n{body}"),
        &[],
    )
}

/// Compiles `body` (output node `o`), tileable over `[0, tile]^2` if given.
fn compile(body: &str, tile: Option<f64>) -> Result<Program, GraphError> {
    let opts = Options {
        tile: tile.map(DVec2::splat),
        ..Options::default()
    };
    Program::compile(&graph(body)?, None, opts)
}

fn ok(body: &str) -> Program {
    compile(body, None).unwrap_or_else(|e| panic!("{}", e.plain()))
}

fn at(p: &Program, pts: &[DVec2]) -> Vec<f32> {
    let q: Vec<DVec3> = pts.iter().map(|p| p.extend(0.0)).collect();
    let mut out = vec![0.0; q.len()];
    p.points_scalar(&q, false, &mut out);
    out
}

fn one(p: &Program, x: f64, y: f64) -> f32 {
    at(p, &[DVec2::new(x, y)])[0]
}

fn grid(n: usize, lo: f64, hi: f64) -> Vec<DVec2> {
    let s = (hi - lo) / n as f64;
    (0..n * n)
        .map(|k| {
            DVec2::new(
                lo + (0.5 + (k % n) as f64) * s,
                lo + (0.5 + (k / n) as f64) * s,
            )
        })
        .collect()
}

/// `a x + b y` as nodes.
const RAMP: &str = "[nodes.h]\ntype = \"add\"\na = { type = \"mul\", a = { type = \"coordinate\", axis = \"x\" }, b = 0.3 }\nb = { type = \"mul\", a = { type = \"coordinate\", axis = \"y\" }, b = 0.4 }\n";
/// `k (x^2 + y^2)` with k = 2 (pit at the origin).
const BOWL: &str = "[nodes.x]\ntype = \"coordinate\"\naxis = \"x\"\n[nodes.y]\ntype = \"coordinate\"\naxis = \"y\"\n[nodes.h]\ntype = \"mul\"\nb = 2.0\na = { type = \"add\", a = { type = \"mul\", a = \"x\", b = \"x\" }, b = { type = \"mul\", a = \"y\", b = \"y\" } }\n";
/// `sin(5 x)`.
const SINE: &str = "[nodes.h]\ntype = \"sin\"\ninput = { type = \"mul\", a = { type = \"coordinate\", axis = \"x\" }, b = 5.0 }\n";
/// A periodic-capable fBm height.
const FBM: &str = "[nodes.h]\ntype = \"fbm\"\nfrequency = 4.0\noctaves = 4\nseed = 3\n";

#[test]
fn slope_of_a_ramp_is_known() {
    // |grad| = 0.5; scale 2 gives rise over run 1: 45 degrees.
    for (mode, want) in [("magnitude", 1.0), ("degrees", 45.0), ("normalized", 0.5)] {
        let p = ok(&format!(
            "{RAMP}[nodes.o]\ntype = \"slope\"\nheight = \"h\"\nscale = 2.0\nmode = \"{mode}\"\n"
        ));
        for v in at(&p, &grid(5, -2.0, 3.0)) {
            assert!((v - want).abs() < 2e-6 * want, "{mode}: {v} vs {want}");
        }
    }
    // The bowl: |grad| = 4 r, analytic through the mul/add chain.
    let p = ok(&format!(
        "{BOWL}[nodes.o]\ntype = \"slope\"\nheight = \"h\"\nmode = \"magnitude\"\n"
    ));
    for q in grid(4, -1.0, 1.0) {
        let v = one(&p, q.x, q.y);
        let want = 4.0 * q.length();
        assert!((f64::from(v) - want).abs() < 1e-5, "{q}: {v} vs {want}");
    }
}

/// An input without an analytic gradient (a blur) gets central
/// differences: the slope of a blurred ramp is still the ramp's.
#[test]
fn slope_falls_back_to_central_differences() {
    let p = ok(&format!("{RAMP}[nodes.b]\ntype = \"blur\"\ninput = \"h\"\nradius = 0.05\n[nodes.o]\ntype = \"slope\"\nheight = \"b\"\nmode = \"magnitude\"\n"));
    for v in at(&p, &grid(4, 0.0, 1.0)) {
        assert!((v - 0.5).abs() < 1e-3, "{v}");
    }
}

#[test]
fn curvature_of_a_paraboloid_and_a_sine_is_exact() {
    // h - ring mean = -k r^2 for k |p|^2: -2 * 0.01, times strength 10.
    for (mode, want) in [("signed", -0.2f32), ("convex", 0.0), ("concave", 0.2)] {
        let p = ok(&format!("{BOWL}[nodes.o]\ntype = \"curvature\"\nheight = \"h\"\nradius = 0.1\nstrength = 10.0\nmode = \"{mode}\"\n"));
        for v in at(&p, &grid(5, -1.0, 1.0)) {
            assert!((v - want).abs() < 2e-5, "{mode}: {v} vs {want}");
        }
    }
    // sin(5x) - mean_j sin(5 (x + r cos t_j)) = sin(5x) (1 - mean_j cos(5 r cos t_j)).
    let r = 0.05;
    let p = ok(&format!(
        "{SINE}[nodes.o]\ntype = \"curvature\"\nheight = \"h\"\nradius = {r}\nstrength = 10.0\n"
    ));
    let m: f64 = (0..8)
        .map(|j| (5.0 * r * (TAU * f64::from(j) / 8.0).cos()).cos())
        .sum::<f64>()
        / 8.0;
    for q in grid(6, -1.0, 1.0) {
        let want = 10.0 * (5.0 * q.x).sin() * (1.0 - m);
        let v = one(&p, q.x, q.y);
        assert!((f64::from(v) - want).abs() < 1e-5, "{q}: {v} vs {want}");
    }
    // A peak (crest of the sine) is convex, a trough concave.
    let crest = std::f64::consts::FRAC_PI_2 / 5.0;
    assert!(one(&p, crest, 0.3) > 0.0 && one(&p, -crest, 0.3) < 0.0);
}

#[test]
fn ambient_occlusion_is_one_when_flat_and_darker_in_pits() {
    let flat = ok("[nodes.h]\ntype = \"constant\"\nvalue = 0.37\n[nodes.o]\ntype = \"ambient_occlusion\"\nheight = \"h\"\nstrength = 3.0\n");
    assert!(at(&flat, &grid(6, -1.0, 2.0)).iter().all(|&v| v == 1.0));
    let ao = |h: &str| {
        ok(&format!("{BOWL}{h}[nodes.o]\ntype = \"ambient_occlusion\"\nheight = \"g\"\nradius = 0.2\nscale = 1.0\n"))
    };
    let pit = ao("[nodes.g]\ntype = \"constant\"\nvalue = \"h\"\n");
    let peak = ao("[nodes.g]\ntype = \"neg\"\ninput = \"h\"\n");
    let (vp, vk) = (one(&pit, 0.0, 0.0), one(&peak, 0.0, 0.0));
    assert_eq!(vk, 1.0);
    assert!(vp < 0.8, "{vp}");
    // Every direction of a ramp a x sees elevation atan(scale a cos t_j).
    let p = ok(&format!("{RAMP}[nodes.o]\ntype = \"ambient_occlusion\"\nheight = \"h\"\nscale = 2.0\ndirections = 6\nsteps = 3\n"));
    let g = DVec2::new(0.3, 0.4) * 2.0;
    let occ: f64 = (0..6)
        .map(|j| {
            let t = TAU * (f64::from(j) + 0.5) / 6.0;
            let m = g.dot(DVec2::new(t.cos(), t.sin())).max(0.0);
            m / (1.0 + m * m).sqrt()
        })
        .sum::<f64>()
        / 6.0;
    for v in at(&p, &grid(4, -1.0, 1.0)) {
        assert!(
            (f64::from(v) - (1.0 - occ)).abs() < 1e-5,
            "{v} vs {}",
            1.0 - occ
        );
    }
    // [0, 1] on a rough height at a strong setting.
    let p = ok(&format!("{FBM}[nodes.o]\ntype = \"ambient_occlusion\"\nheight = \"h\"\nscale = 1.0\nstrength = 4.0\n"));
    let v = at(&p, &grid(40, 0.0, 1.0));
    assert!(v.iter().all(|v| (0.0..=1.0).contains(v)));
    assert!(v.contains(&0.0) && v.iter().any(|&v| v > 0.9));
}

#[test]
fn blur_keeps_constants_exact_and_damps_a_sine_as_its_weights_say() {
    for c in [0.3712f32, -1234.5, 1e-30] {
        let p = ok(&format!("[nodes.h]\ntype = \"constant\"\nvalue = {c:e}\n[nodes.o]\ntype = \"blur\"\ninput = \"h\"\nradius = 0.3\ntaps = 5\n"));
        assert!(at(&p, &grid(5, -3.0, 3.0)).iter().all(|&v| v == c), "{c}");
    }
    let (sigma, k) = (0.08, 4usize);
    let p = ok(&format!(
        "{SINE}[nodes.o]\ntype = \"blur\"\ninput = \"h\"\nradius = {sigma}\ntaps = {k}\n"
    ));
    let w = gauss(k);
    let damp: f64 = w
        .iter()
        .enumerate()
        .map(|(i, w)| w * (5.0 * (i as f64 - k as f64) * 3.0 * sigma / k as f64).cos())
        .sum();
    // The continuous Gaussian would give exp(-(5 sigma)^2 / 2) = 0.923.
    assert!((damp - (-0.5f64 * 0.16).exp()).abs() < 1e-2, "{damp}");
    for q in grid(6, -1.0, 1.0) {
        let want = (5.0 * q.x).sin() * damp;
        let v = one(&p, q.x, q.y);
        assert!((f64::from(v) - want).abs() < 2e-6, "{q}: {v} vs {want}");
    }
    // Weights are normalised, symmetric, and peak at the centre.
    let w = gauss(3);
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    assert_eq!(w[0], w[6]);
    assert!(w[3] > w[2] && w[2] > w[1]);
}

/// A height of 1e38 x, squared, overflows to inf: every sample counts as
/// 0, so the maps are those of a flat 0.
#[test]
fn non_finite_samples_count_as_zero() {
    let inf = "[nodes.x]\ntype = \"mul\"\na = 1e38\nb = { type = \"coordinate\", axis = \"x\" }\n[nodes.h]\ntype = \"mul\"\na = \"x\"\nb = \"x\"\n";
    let pts = grid(3, 2.0, 3.0);
    assert!(at(
        &ok(&format!(
            "{inf}[nodes.o]\ntype = \"constant\"\nvalue = \"h\"\n"
        )),
        &pts
    )
    .iter()
    .all(|v| *v == f32::INFINITY));
    for (body, want) in ALL.iter().zip([0.0, 0.0, 1.0, 0.0]) {
        let v = at(&ok(&format!("{inf}{body}")), &pts);
        assert!(v.iter().all(|&v| v == want), "{body}: {v:?}");
    }
}

const ALL: [&str; 4] = [
    "[nodes.o]\ntype = \"slope\"\nheight = \"h\"\nscale = 0.2\n",
    "[nodes.o]\ntype = \"curvature\"\nheight = \"h\"\nradius = 0.02\n",
    "[nodes.o]\ntype = \"ambient_occlusion\"\nheight = \"h\"\nradius = 0.05\ndirections = 5\nsteps = 3\n",
    "[nodes.o]\ntype = \"blur\"\ninput = \"h\"\nradius = 0.02\ntaps = 2\n",
];

/// A row of the bake equals the same points one at a time, bit for bit,
/// also on a warped domain and inside a nested derived map.
#[test]
fn rows_equal_points_bit_for_bit() {
    let nested = "[nodes.o]\ntype = \"curvature\"\nheight = { type = \"blur\", input = \"h\", radius = 0.01, taps = 1 }\ndomain = { type = \"warp_noise\", amplitude = 0.1 }\n";
    for body in ALL.iter().copied().chain([nested]) {
        let p = ok(&format!("{FBM}{body}"));
        let n = 37;
        let (x0, dx, y) = (-0.3, 0.031, 0.61);
        let mut r = p.scratch(n);
        let mut row = vec![0.0; n];
        p.row_scalar(&mut r, x0, dx, y, &mut row);
        for (i, v) in row.iter().enumerate() {
            let q = one(&p, x0 + i as f64 * dx, y);
            assert_eq!(v.to_bits(), q.to_bits(), "{body} {i}");
        }
        assert!(row.iter().any(|&v| v != row[0]), "{body}: constant row");
    }
}

/// Under --tileable each map repeats with the tile, and a tileable bake's
/// left column continues its right one; without --tileable it does not.
#[test]
fn tileable_maps_tile() {
    for body in ALL {
        let src = format!("{FBM}{body}");
        let p = compile(&src, Some(1.0)).unwrap_or_else(|e| panic!("{}", e.plain()));
        let pts = grid(12, 0.0, 1.0);
        let base = at(&p, &pts);
        for shift in [DVec2::X, DVec2::Y, DVec2::new(-2.0, 1.0)] {
            let moved: Vec<DVec2> = pts.iter().map(|q| *q + shift).collect();
            for (a, b) in base.iter().zip(at(&p, &moved)) {
                assert!((a - b).abs() < 1e-4, "{body}: {a} vs {b}");
            }
        }
        let plain = ok(&src);
        let moved: Vec<DVec2> = pts.iter().map(|q| *q + DVec2::X).collect();
        let d = at(&plain, &pts)
            .iter()
            .zip(at(&plain, &moved))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max);
        assert!(d > 1e-3, "{body}: the plain input repeats too ({d})");
        // The bake: the wrap step is no larger than the steps inside.
        let n = 48;
        let img = Bake::new(&p, n, n, Frame::of_image(1.0, n, n)).image_rgb();
        let n = n as usize;
        let (mut wrap, mut inside) = (0.0f32, 0.0f32);
        for j in 0..n {
            let row = &img[j * n..(j + 1) * n];
            wrap = wrap.max((row[0].x - row[n - 1].x).abs());
            for i in 1..n {
                inside = inside.max((row[i].x - row[i - 1].x).abs());
            }
        }
        assert!(
            wrap <= inside * 1.01 + 1e-6,
            "{body}: wrap {wrap} vs {inside}"
        );
    }
}

/// A normal map of a derived map gets central differences of it (the
/// derived ops have no analytic gradient), through shifted copies whose
/// offset points follow the shift.
#[test]
fn normal_maps_of_derived_maps_use_central_differences() {
    for body in ALL {
        let src = format!(
            "{FBM}{}[nodes.n]\ntype = \"normal_map\"\nheight = \"o\"\n",
            body
        );
        let g = Graph::parse(
            "d.toml",
            &format!("version = 1\n[output]\nn = \"n\"\no = \"o\"\n{src}"),
            &[],
        )
        .unwrap();
        let nm = Program::compile(&g, Some("n"), Options::default()).unwrap();
        let h = Program::compile(&g, Some("o"), Options::default()).unwrap();
        let e = proctex::field::FD_STEP;
        let mut tilted = 0;
        for q in grid(6, 0.1, 0.9) {
            let f = |dx: f64, dy: f64| one(&h, q.x + dx, q.y + dy);
            let inv = (0.5 / e) as f32;
            let g = glam::Vec2::new(
                (f(e, 0.0) - f(-e, 0.0)) * inv,
                (f(0.0, e) - f(0.0, -e)) * inv,
            );
            let want = Vec3::new(-g.x, g.y, 1.0).normalize() * 0.5 + Vec3::splat(0.5);
            let mut got = [Vec3::ZERO];
            nm.points_rgb(&[q.extend(0.0)], false, &mut got);
            assert!(
                (got[0] - want).abs().max_element() < 1e-6,
                "{body}: {got:?} vs {want}"
            );
            tilted += usize::from(g.length() > 1e-3);
        }
        assert!(tilted > 20, "{body}: flat normals ({tilted})");
    }
}

fn problem(body: &str, tile: Option<f64>) -> String {
    match compile(body, tile) {
        Ok(_) => panic!("accepted: {body}"),
        Err(e) => e.plain(),
    }
}

#[test]
fn bad_parameters_name_node_key_and_range() {
    let e = problem(
        &format!("{FBM}[nodes.o]\ntype = \"blur\"\ninput = \"h\"\nradius = 0.0\n"),
        None,
    );
    assert!(e.contains("radius") && e.contains("(0, 1000000]"), "{e}");
    let e = problem(
        &format!("{FBM}[nodes.o]\ntype = \"ambient_occlusion\"\nheight = \"h\"\nsteps = 0\n"),
        None,
    );
    assert!(e.contains("steps") && e.contains("64"), "{e}");
    let e = problem("[nodes.o]\ntype = \"curvature\"\n", None);
    assert!(e.contains("height"), "{e}");
    let e = problem(
        &format!("{FBM}[nodes.o]\ntype = \"slope\"\nheight = \"h\"\nmode = \"degree\"\n"),
        None,
    );
    assert!(e.contains("did you mean \"degrees\"?"), "{e}");
    let e = problem(
        "[nodes.c]\ntype = \"grey\"\ninput = 0.5\n[nodes.o]\ntype = \"blur\"\ninput = \"c\"\n",
        None,
    );
    assert!(e.contains("blur") || e.contains("input"), "{e}");
    // --tileable: a non-periodic input or domain is reported at its own
    // node.
    let e = problem(
        &format!("{RAMP}[nodes.o]\ntype = \"blur\"\ninput = \"h\"\n"),
        Some(1.0),
    );
    assert!(e.contains("coordinate"), "{e}");
    let g = graph(&format!("{FBM}[nodes.o]\ntype = \"blur\"\ninput = \"h\"\ndomain = {{ type = \"rotate\", degrees = 30.0 }}\n")).unwrap();
    let e = Program::compile(
        &g,
        None,
        Options {
            tile: Some(DVec2::ONE),
            ..Options::default()
        },
    )
    .err()
    .unwrap();
    assert!(
        e.has(ErrorKind::NotTileable) && e.plain().contains("(rotate)"),
        "{}",
        e.plain()
    );
}

#[test]
fn costs_multiply_the_input() {
    let g = graph(&format!(
        "{FBM}[nodes.o]\ntype = \"ambient_occlusion\"\nheight = \"h\"\n"
    ))
    .unwrap();
    let c = crate::cost::estimate(&g, None, 1.0).unwrap();
    assert_eq!(c.per_pixel, 65.0 * 4.0 + 1.0);
    let g = graph(&format!("{FBM}[nodes.b]\ntype = \"blur\"\ninput = \"h\"\ntaps = 2\n[nodes.o]\ntype = \"curvature\"\nheight = \"b\"\n")).unwrap();
    let c = crate::cost::estimate(&g, None, 1.0).unwrap();
    assert_eq!(c.per_pixel, 9.0 * (25.0 * 4.0 + 1.0) + 1.0);
    // A table under a derived map counts once.
    let g = graph("[nodes.t]\ntype = \"gray_scott\"\nsteps = 10\nwidth = 16\nheight = 16\n[nodes.o]\ntype = \"blur\"\ninput = \"t\"\ntaps = 1\n").unwrap();
    let c = crate::cost::estimate(&g, None, 1.0).unwrap();
    assert_eq!((c.per_pixel, c.once), (9.0 + 1.0, 2560.0));
    // Erosion: its input once per texel, the sweeps and drops once.
    let g = graph(&format!("{FBM}[nodes.o]\ntype = \"erosion\"\nheight = \"h\"\nsize = 32\ndroplets = 100\nlifetime = 10\nradius = 3\nthermal_iterations = 2\n")).unwrap();
    let c = crate::cost::estimate(&g, None, 1.0).unwrap();
    assert_eq!(
        (c.per_pixel, c.once),
        (1.0, 9.0 * 1024.0 * 2.0 + 100.0 * 10.0 * 29.0 + 4.0 * 1024.0)
    );
}
