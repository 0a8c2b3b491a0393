//! Round trip of every node type: parse a small description, evaluate it,
//! and compare with the library (or the formula) called directly at the
//! same points. A final check makes sure no node type is left out.
#![allow(clippy::result_large_err)] // GraphError: see the crate root

use glam::Vec4;
use glam::{DMat3, DVec2, DVec3, Vec3};
use proctex::color::ramp::{Interpolation, Ramp};
use proctex::fractal::escape::{EscapeColor, Julia, Mandelbrot};
use proctex::fractal::{Fractal, FractalParams};
use proctex::interp::Interp;
use proctex::mapping::{BoxMapping, Cylindrical, Mapping, Planar, Spherical};
use proctex::noise::gabor::{GaborNoise2, GaborOrientation, GaborParams};
use proctex::noise::improved::{ImprovedParams, ImprovedPerlin};
use proctex::noise::perlin::{Perlin, PerlinParams};
use proctex::noise::sparse::{RadialKernel, SparseNoise2, SparseNoise3, SparseParams};
use proctex::noise::value::{ValueNoise, ValueParams};
use proctex::noise::white::{TableWhiteNoise, WhiteNoise, WhiteParams};
use proctex::pattern::{Bricks, Checker, Stripes};
use proctex::raster::Frame;
use proctex::reaction::{GrayScott, Turing};
use proctex::solid::clouds::Clouds;
use proctex::solid::marble::Marble;
use proctex::solid::wood::Wood;
use proctex::solid::{AxisDistance, PlaneDistance};
use proctex::spectral::fourier::{FourierParams, FourierTexture2, SpectrumShape, TableFilter};
use proctex::table::{
    BitDepth, ColorSpace, Filter, ImageFormat, SaveOptions, TableTexture, Wrap, WrapMode,
};
use proctex::{ColorField, Field, Seed};
use proctex_graph::bake::Bake;
use proctex_graph::{Graph, Options, Program};
use std::collections::BTreeSet;

const N: u32 = 8;
const SCALE: f64 = 3.0;
const Z: f64 = 0.3;

type Reference = Box<dyn Fn(DVec3) -> Vec3>;

/// Evaluates `body` (the nodes; output node `out`) on an N x N grid and
/// compares it with `reference` at the pixel centres.
fn check(what: &str, body: &str, reference: Reference, tol: f32) {
    let src = format!("version = 1\nscale = {SCALE}\nz = {Z}\noutput = \"out\"\n{body}\n");
    let g = Graph::parse(what, &src, &[]).unwrap_or_else(|e| panic!("{what}: {}", e.plain()));
    let p = Program::compile(
        &g,
        None,
        Options {
            seed: Seed(0),
            tile: None,
        },
    )
    .unwrap_or_else(|e| panic!("{what}: {}", e.plain()));
    let fr = Frame::of_image(SCALE, N, N);
    let img = Bake::new(&p, N, N, fr).image_rgb();
    for j in 0..N as usize {
        for i in 0..N as usize {
            let c = fr.pixel_center(i, j, N as usize, N as usize);
            let want = reference(c.extend(Z));
            let got = img[j * N as usize + i];
            let err = (got - want).abs().max_element();
            assert!(
                err <= tol * (1.0 + want.abs().max_element()),
                "{what} at {c:?}: graph {got:?} vs direct {want:?}"
            );
        }
    }
}

fn s(v: f32) -> Vec3 {
    Vec3::splat(v)
}

fn xy(p: DVec3) -> DVec2 {
    p.truncate()
}

fn cases() -> Vec<(&'static str, String, Reference, f32)> {
    let seed = Seed(5);
    let mut v: Vec<(&'static str, String, Reference, f32)> = Vec::new();
    // Noises in 2D and 3D, frequency 3, node seed 5.
    let wp2 = WhiteParams::<2> {
        seed,
        frequency: 3.0,
        ..Default::default()
    };
    let wp3 = WhiteParams::<3> {
        seed,
        frequency: 3.0,
        ..Default::default()
    };
    let w2 = WhiteNoise::new(wp2).unwrap();
    let w3 = WhiteNoise::new(wp3).unwrap();
    v.push((
        "white",
        "[nodes.out]\ntype = \"grey\"\ninput = { type = \"white\", frequency = 3, seed = 5 }"
            .into(),
        Box::new(move |p| s(w2.sample64(xy(p)))),
        0.0,
    ));
    v.push(("white", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"white\", frequency = 3, seed = 5, dims = 3 }".into(), Box::new(move |p| s(w3.sample64(p))), 0.0));
    let t2 = TableWhiteNoise::new(wp2).unwrap();
    v.push((
        "white_table",
        "[nodes.out]\ntype = \"grey\"\ninput = { type = \"white_table\", frequency = 3, seed = 5 }"
            .into(),
        Box::new(move |p| s(t2.sample64(xy(p)))),
        0.0,
    ));
    let vn = ValueNoise::new(ValueParams::<3> {
        seed,
        frequency: 3.0,
        interp: Interp::CatmullRom,
        ..Default::default()
    })
    .unwrap();
    v.push(("value", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"value\", frequency = 3, seed = 5, dims = 3, interp = \"catmull_rom\" }".into(), Box::new(move |p| s(vn.sample64(p))), 0.0));
    let pn = Perlin::new(PerlinParams::<2> {
        seed,
        frequency: 3.0,
        value_amplitude: 0.5,
        ..Default::default()
    })
    .unwrap();
    v.push(("perlin", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"perlin\", frequency = 3, seed = 5, value_amplitude = 0.5 }".into(), Box::new(move |p| s(pn.sample64(xy(p)))), 0.0));
    let im = ImprovedPerlin::new(ImprovedParams::<3> {
        seed,
        frequency: 3.0,
        ..Default::default()
    })
    .unwrap();
    v.push(("improved", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"improved\", frequency = 3, seed = 5, dims = 3 }".into(), Box::new(move |p| s(im.sample64(p))), 0.0));
    // FastNoise2-style nodes of issue 15: warps against the library warps,
    // shaping nodes against their functions, basic generators against
    // their formulas, seed_offset against the re-seeded noise.
    {
        use proctex::fractal::FractalKind;
        use proctex::warp::{
            gradient_basis, FractalWarp, NestedParams, NestedWarp, WarpMode, WarpParams,
            WarpedField,
        };
        use proctex_graph::nodes::shaping::{modulus, smooth_min, terrace};
        let perlin3 = || {
            Perlin::<2>::new(PerlinParams {
                frequency: 3.0,
                ..Default::default()
            })
            .unwrap()
        };
        let wn = WarpedField {
            field: perlin3(),
            warp: FractalWarp::<_, 2>::new(
                gradient_basis::<2>(proctex::Period::NONE),
                Seed(0),
                WarpParams::single(0.3, 2.0),
            )
            .unwrap(),
        };
        v.push(("warp_noise", "[nodes.w]\ntype = \"warp_noise\"\nfrequency = 2\namplitude = 0.3\n[nodes.n]\ntype = \"perlin\"\nfrequency = 3\ndomain = \"w\"\n[nodes.out]\ntype = \"grey\"\ninput = \"n\"".into(), Box::new(move |p| s(wn.sample64(xy(p)))), 0.0));
        let wf = WarpedField {
            field: perlin3(),
            warp: FractalWarp::<_, 2>::new(
                gradient_basis::<2>(proctex::Period::NONE),
                Seed(0),
                WarpParams {
                    mode: WarpMode::Independent,
                    amplitude: 0.4,
                    frequency: 1.5,
                    ..WarpParams::fractal(WarpMode::Independent, 3)
                },
            )
            .unwrap(),
        };
        v.push(("warp_fractal", "[nodes.w]\ntype = \"warp_fractal\"\nmode = \"independent\"\nfrequency = 1.5\namplitude = 0.4\noctaves = 3\n[nodes.n]\ntype = \"perlin\"\nfrequency = 3\ndomain = \"w\"\n[nodes.out]\ntype = \"grey\"\ninput = \"n\"".into(), Box::new(move |p| s(wf.sample64(xy(p)))), 0.0));
        let wq = WarpedField {
            field: perlin3(),
            warp: NestedWarp::<_, 2>::new(
                gradient_basis::<2>(proctex::Period::NONE),
                Seed(0),
                NestedParams {
                    a: 0.5,
                    b: 0.7,
                    frequency: 1.0,
                    ..NestedParams::DEFAULT
                },
            )
            .unwrap(),
        };
        v.push(("warp_nested", "[nodes.w]\ntype = \"warp_nested\"\nfrequency = 1\na = 0.5\nb = 0.7\n[nodes.n]\ntype = \"perlin\"\nfrequency = 3\ndomain = \"w\"\n[nodes.out]\ntype = \"grey\"\ninput = \"n\"".into(), Box::new(move |p| s(wq.sample64(xy(p)))), 0.0));
        let pp = Fractal::new(
            Perlin::<2>::new(PerlinParams::default()).unwrap(),
            seed,
            FractalParams::new(FractalKind::PingPong, 4).with_frequency(2.0),
        )
        .unwrap();
        v.push(("ping_pong", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"ping_pong\", frequency = 2, seed = 5, octaves = 4 }".into(), Box::new(move |p| s(pp.sample64(xy(p)))), 0.0));
        let pn = |seed| {
            Perlin::<2>::new(PerlinParams {
                seed,
                frequency: 3.0,
                ..Default::default()
            })
            .unwrap()
        };
        let n7 = pn(Seed(7));
        v.push(("seed_offset", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"seed_offset\", offset = 2, input = { type = \"perlin\", frequency = 3, seed = 5 } }".into(), Box::new(move |p| s(n7.sample64(xy(p)))), 0.0));
        let a5 = pn(seed);
        v.push(("terrace", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"terrace\", steps = 3, smoothness = 0.4, input = { type = \"perlin\", frequency = 3, seed = 5 } }".into(), Box::new(move |p| s(terrace(a5.sample64(xy(p)), 3.0, 0.4).0)), 0.0));
        let (b5, b7) = (pn(seed), pn(Seed(7)));
        v.push(("smooth_min", "[nodes.a]\ntype = \"perlin\"\nfrequency = 3\nseed = 5\n[nodes.b]\ntype = \"perlin\"\nfrequency = 3\nseed = 7\n[nodes.out]\ntype = \"grey\"\ninput = { type = \"smooth_min\", a = \"a\", b = \"b\", k = 0.3 }".into(), Box::new(move |p| s(smooth_min(b5.sample64(xy(p)), b7.sample64(xy(p)), 0.3).0)), 1e-6));
        // smooth_max(a, b) = -smooth_min(-a, -b).
        v.push(("smooth_max", "[nodes.a]\ntype = \"perlin\"\nfrequency = 3\nseed = 5\n[nodes.b]\ntype = \"perlin\"\nfrequency = 3\nseed = 7\n[nodes.out]\ntype = \"grey\"\ninput = { type = \"smooth_max\", a = \"a\", b = \"b\", k = 0.3 }".into(), {
            let (c5, c7) = (pn(seed), pn(Seed(7)));
            Box::new(move |p| s(-smooth_min(-c5.sample64(xy(p)), -c7.sample64(xy(p)), 0.3).0))
        }, 1e-6));
        v.push(("modulus", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"modulus\", a = { type = \"perlin\", frequency = 3, seed = 7 }, b = 0.3 }".into(), {
            let d7 = pn(Seed(7));
            Box::new(move |p| s(modulus(d7.sample64(xy(p)), 0.3).0))
        }, 0.0));
        v.push(("sine_wave", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"sine_wave\", frequency = 0.7, dims = 3 }".into(), Box::new(|p: DVec3| {
            let w = |t: f64| (std::f64::consts::TAU * t * 0.7).sin();
            s((w(p.x) * w(p.y) * w(p.z)) as f32)
        }), 1e-6));
        v.push(("distance_to_point", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"distance_to_point\", point = [1, 2, 0.5], metric = \"manhattan\", dims = 3 }".into(), Box::new(|p: DVec3| {
            let d = p - DVec3::new(1.0, 2.0, 0.5);
            s((d.x.abs() + d.y.abs() + d.z.abs()) as f32)
        }), 1e-6));
    }
    // 4D: `w` (a constant here) is the fourth coordinate of the 4D noises;
    // the bake's time is 0 outside an animation.
    {
        use glam::DVec4;
        use proctex::noise::cellular::{Cellular, CellularParams};
        use proctex::noise::{Simplex, SimplexParams};
        let p4 = Perlin::<4>::new(PerlinParams {
            seed,
            frequency: 3.0,
            ..Default::default()
        })
        .unwrap();
        v.push(("perlin", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"perlin\", frequency = 3, seed = 5, w = 0.37 }".into(), Box::new(move |p| s(p4.sample64(p.extend(0.37)))), 0.0));
        let s4 = Simplex::<4>::new(SimplexParams {
            seed,
            frequency: 3.0,
            ..Default::default()
        })
        .unwrap();
        v.push(("simplex", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"simplex\", frequency = 3, seed = 5, dims = 4, w = -1.5 }".into(), Box::new(move |p| s(s4.sample64(p.extend(-1.5)))), 0.0));
        let c4 = Cellular::<4>::new(CellularParams {
            seed,
            frequency: 3.0,
            ..Default::default()
        })
        .unwrap();
        v.push(("cellular", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"cellular\", frequency = 3, seed = 5, w = 2.25 }".into(), Box::new(move |p: DVec3| s(c4.sample64(DVec4::new(p.x, p.y, p.z, 2.25)))), 0.0));
        v.push(("time", "[nodes.t]\ntype = \"time\"\n[nodes.out]\ntype = \"grey\"\ninput = { type = \"add\", a = \"t\", b = 0.25 }".into(), Box::new(|_| s(0.25)), 0.0));
    }
    // Cellular noise: 2D F1 (the defaults), a periodic 3D F2 - F1 under
    // another metric and jitter, and the cell value.
    {
        use proctex::noise::cellular::{Cellular, CellularParams, CellularReturn, Metric};
        let c2 = Cellular::<2>::new(CellularParams {
            seed,
            frequency: 3.0,
            ..Default::default()
        })
        .unwrap();
        v.push((
            "cellular",
            "[nodes.out]\ntype = \"grey\"\ninput = { type = \"cellular\", frequency = 3, seed = 5 }"
                .into(),
            Box::new(move |p| s(c2.sample64(xy(p)))),
            0.0,
        ));
        let c3 = Cellular::<3>::new(CellularParams {
            seed,
            frequency: 3.0,
            period: proctex::Period::splat(6),
            jitter: 0.5,
            metric: Metric::Manhattan,
            output: CellularReturn::F2MinusF1,
        })
        .unwrap();
        v.push(("cellular", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"cellular\", frequency = 3, seed = 5, dims = 3, period = 6, jitter = 0.5, metric = \"manhattan\", return = \"f2_minus_f1\" }".into(), Box::new(move |p| s(c3.sample64(p))), 0.0));
        let cv = Cellular::<2>::new(CellularParams {
            seed,
            frequency: 3.0,
            metric: Metric::Minkowski(3.0),
            output: CellularReturn::Value,
            ..Default::default()
        })
        .unwrap();
        v.push(("cellular", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"cellular\", frequency = 3, seed = 5, metric = \"minkowski\", minkowski_p = 3, return = \"value\" }".into(), Box::new(move |p| s(cv.sample64(xy(p)))), 0.0));
    }
    // Simplex-lattice noises (2D, 3D, a periodic 3D one, and as a fractal basis).
    {
        use proctex::noise::{OpenSimplex2, OpenSimplex2S, Simplex, SimplexParams};
        let sp = |period| SimplexParams::<3> {
            seed,
            frequency: 3.0,
            period,
        };
        let s2 = Simplex::<2>::new(SimplexParams {
            seed,
            frequency: 3.0,
            ..Default::default()
        })
        .unwrap();
        v.push((
            "simplex",
            "[nodes.out]\ntype = \"grey\"\ninput = { type = \"simplex\", frequency = 3, seed = 5 }"
                .into(),
            Box::new(move |p| s(s2.sample64(xy(p)))),
            0.0,
        ));
        let f3 = OpenSimplex2::<3>::new(sp(proctex::Period::NONE)).unwrap();
        v.push(("opensimplex2", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"opensimplex2\", frequency = 3, seed = 5, dims = 3 }".into(), Box::new(move |p| s(f3.sample64(p))), 0.0));
        let m3 = OpenSimplex2S::<3>::new(sp(proctex::Period::splat(6))).unwrap();
        v.push(("opensimplex2s", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"opensimplex2s\", frequency = 3, seed = 5, dims = 3, period = 6 }".into(), Box::new(move |p| s(m3.sample64(p))), 0.0));
        let fb = Fractal::new(
            Simplex::<2>::new(SimplexParams::default()).unwrap(),
            seed,
            FractalParams::fbm(4).with_frequency(2.0),
        )
        .unwrap();
        v.push(("fbm", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"fbm\", basis = \"simplex\", frequency = 2, seed = 5, octaves = 4 }".into(), Box::new(move |p| s(fb.sample64(xy(p)))), 0.0));
    }
    // Fractal sums.
    // The ridged node's default basis has node values 0.5 (straight
    // lattice creases otherwise: tests/creases.rs).
    for (name, kind, value_amplitude) in [
        ("fbm", FractalParams::fbm(4), 0.0),
        ("turbulence", FractalParams::turbulence(4), 0.0),
        ("ridged", FractalParams::ridged(4), 0.5),
    ] {
        let f = Fractal::new(
            Perlin::<2>::new(PerlinParams {
                value_amplitude,
                ..Default::default()
            })
            .unwrap(),
            seed,
            kind.with_frequency(2.0),
        )
        .unwrap();
        v.push((name, format!("[nodes.out]\ntype = \"grey\"\ninput = {{ type = \"{name}\", frequency = 2, seed = 5, octaves = 4 }}"), Box::new(move |p| s(f.sample64(xy(p)))), 0.0));
    }
    // Spectral noises.
    let sp2 = SparseNoise2::new(SparseParams::<2> {
        seed,
        radius: 0.5,
        kernel: RadialKernel::Gaussian,
        ..Default::default()
    })
    .unwrap();
    v.push(("sparse", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"sparse\", seed = 5, radius = 0.5, kernel = \"gaussian\" }".into(), Box::new(move |p| s(sp2.sample64(xy(p)))), 0.0));
    let sp3 = SparseNoise3::new(SparseParams::<3> {
        seed,
        density: 20.0,
        period: proctex::Period::splat(4),
        ..Default::default()
    })
    .unwrap();
    v.push(("sparse", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"sparse\", seed = 5, dims = 3, density = 20, period = 4 }".into(), Box::new(move |p| s(sp3.sample64(p))), 0.0));
    let gb = GaborNoise2::new(GaborParams {
        seed,
        frequency: 3.0,
        bandwidth: 1.5,
        orientation: GaborOrientation::Fixed(0.5),
        density: 12.0,
        ..Default::default()
    })
    .unwrap();
    v.push(("gabor", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"gabor\", seed = 5, frequency = 3, bandwidth = 1.5, orientation = \"fixed\", angle = 0.5, density = 12 }".into(), Box::new(move |p| s(gb.sample64(xy(p)))), 0.0));
    let ft = FourierTexture2::new(FourierParams {
        seed,
        size: 64,
        period: 2.0,
        shape: SpectrumShape::Annulus {
            f_lo: 3.0,
            f_hi: 9.0,
        },
        filter: TableFilter::BSpline,
    })
    .unwrap();
    v.push(("fourier", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"fourier\", seed = 5, size = 64, tile = 2, shape = \"annulus\", f_lo = 3, f_hi = 9, filter = \"bspline\" }".into(), Box::new(move |p| s(ft.sample64(xy(p)))), 0.0));
    // Patterns.
    let c = Checker::new(0.5, 0.1).unwrap();
    v.push(("checker", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"checker\", size = 0.5, edge = 0.1, dims = 3 }".into(), Box::new(move |p| s(Field::<DVec3>::sample64(&c, p))), 0.0));
    let st = Stripes::new(DVec3::new(1.0, 0.5, 0.0), 0.7, 0.3, 0.1)
        .unwrap()
        .with_phase(0.2);
    v.push(("stripes", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"stripes\", direction = [1, 0.5, 0], period = 0.7, duty = 0.3, edge = 0.1, phase = 0.2 }".into(), Box::new(move |p| s(Field::<DVec2>::sample64(&st, xy(p)))), 0.0));
    let b = Bricks::new(DVec2::new(0.8, 0.3), 0.05, 0.5, 0.01).unwrap();
    v.push(("bricks", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"bricks\", width = 0.8, height = 0.3, mortar = 0.05, edge = 0.01 }".into(), Box::new(move |p| s(b.sample64(xy(p)))), 0.0));
    // Solid building blocks and solids.
    let ad = AxisDistance::new(DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 1.0)).unwrap();
    v.push(("axis_distance", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"axis_distance\", point = [1, 0, 0], direction = [0, 1, 1] }".into(), Box::new(move |p| s(ad.sample64(p))), 0.0));
    let pd = PlaneDistance::new(DVec3::ZERO, DVec3::new(1.0, 2.0, 0.0)).unwrap();
    v.push((
        "plane_distance",
        "[nodes.out]\ntype = \"grey\"\ninput = { type = \"plane_distance\", normal = [1, 2, 0] }"
            .into(),
        Box::new(move |p| s(pd.sample64(p))),
        0.0,
    ));
    let wood = Wood::classic(Seed(0));
    v.push((
        "wood",
        "[nodes.out]\ntype = \"wood\"".into(),
        Box::new(move |p| wood.color(p)),
        0.0,
    ));
    let marble = Marble::classic(Seed(0));
    v.push((
        "marble",
        "[nodes.out]\ntype = \"marble\"".into(),
        Box::new(move |p| marble.color(p)),
        0.0,
    ));
    let clouds = Clouds::classic(Seed(0));
    v.push((
        "clouds",
        "[nodes.out]\ntype = \"clouds\"".into(),
        Box::new(move |p| ColorField::<DVec2>::color(&clouds, xy(p))),
        0.0,
    ));
    let m = EscapeColor::<Mandelbrot>::mandelbrot_classic();
    v.push((
        "mandelbrot",
        "[nodes.out]\ntype = \"mandelbrot\"".into(),
        Box::new(move |p| m.color(xy(p))),
        0.0,
    ));
    let jl = EscapeColor::<Julia>::julia_classic();
    v.push((
        "julia",
        "[nodes.out]\ntype = \"julia\"".into(),
        Box::new(move |p| jl.color(xy(p))),
        0.0,
    ));
    let ramp = Ramp::new(
        [
            (0.0, Vec3::new(1.0, 0.0, 0.0)),
            (3.0, Vec3::new(0.0, 0.0, 1.0)),
        ],
        Interpolation::Smooth,
    )
    .unwrap();
    v.push(("ramp", "[nodes.out]\ntype = \"ramp\"\ninput = { type = \"coordinate\" }\ninterpolation = \"smooth\"\nstops = [[0, 1, 0, 0], [3, 0, 0, 1]]".into(), Box::new(move |p| ramp.eval(p.x as f32)), 0.0));
    // Domain nodes, read back through coordinates.
    let coords = |dom: &str| {
        format!("[nodes.out]\ntype = \"rgb\"\nr = {{ type = \"coordinate\", axis = \"x\", domain = \"d\" }}\ng = {{ type = \"coordinate\", axis = \"y\", domain = \"d\" }}\nb = {{ type = \"coordinate\", axis = \"z\", domain = \"d\" }}\n[nodes.d]\n{dom}")
    };
    let f = |q: DVec3| q.as_vec3();
    v.push((
        "coordinate",
        coords("type = \"translate\""),
        Box::new(f),
        0.0,
    ));
    v.push((
        "translate",
        coords("type = \"translate\"\noffset = [1, -2, 0.5]"),
        Box::new(move |p| f(p + DVec3::new(1.0, -2.0, 0.5))),
        1e-6,
    ));
    v.push((
        "scale",
        coords("type = \"scale\"\nfactor = 2\naxes = [1, 3, 1]"),
        Box::new(move |p| f(p * DVec3::new(2.0, 6.0, 2.0))),
        1e-6,
    ));
    let rot = DMat3::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 30f64.to_radians());
    v.push((
        "rotate",
        coords("type = \"rotate\"\ndegrees = 30\naxis = [1, 1, 0]"),
        Box::new(move |p| f(rot * p)),
        1e-6,
    ));
    let m3 = DMat3::from_cols_array(&[1.0, 2.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 1.0]).transpose();
    v.push((
        "matrix",
        coords("type = \"matrix\"\nrows = [1, 2, 0, 0.5, 1, 0, 0, 0, 1]\noffset = [0, 0, 1]"),
        Box::new(move |p| f(m3 * p + DVec3::Z)),
        1e-6,
    ));
    v.push((
        "warp",
        coords("type = \"warp\"\nx = { type = \"coordinate\", axis = \"y\" }\ny = 0.5\namount = 2"),
        Box::new(move |p| f(p + 2.0 * DVec3::new(p.y as f32 as f64, 0.5, 0.0))),
        1e-6,
    ));
    // Math on x and y.
    let x = |p: DVec3| p.x as f32;
    let y = |p: DVec3| p.y as f32;
    let bin = |t: &str| {
        format!("[nodes.out]\ntype = \"rgb\"\nr = {{ type = \"{t}\", a = \"x\", b = \"y\" }}\n[nodes.x]\ntype = \"coordinate\"\n[nodes.y]\ntype = \"coordinate\"\naxis = \"y\"")
    };
    let r = |v: f32| Vec3::new(v, 0.0, 0.0);
    v.push(("add", bin("add"), Box::new(move |p| r(x(p) + y(p))), 0.0));
    v.push(("sub", bin("sub"), Box::new(move |p| r(x(p) - y(p))), 0.0));
    v.push(("mul", bin("mul"), Box::new(move |p| r(x(p) * y(p))), 0.0));
    v.push(("div", bin("div"), Box::new(move |p| r(x(p) / y(p))), 0.0));
    v.push(("min", bin("min"), Box::new(move |p| r(x(p).min(y(p)))), 0.0));
    v.push(("max", bin("max"), Box::new(move |p| r(x(p).max(y(p)))), 0.0));
    v.push((
        "pow",
        bin("pow"),
        Box::new(move |p| r(x(p).powf(y(p)))),
        1e-6,
    ));
    let un = |t: &str, extra: &str| {
        format!("[nodes.out]\ntype = \"rgb\"\nr = {{ type = \"{t}\", input = {{ type = \"coordinate\" }} {extra} }}")
    };
    v.push(("abs", "[nodes.out]\ntype = \"rgb\"\nr = { type = \"abs\", input = { type = \"sub\", a = { type = \"coordinate\" }, b = 1.5 } }".into(), Box::new(move |p| r((x(p) - 1.5).abs())), 1e-6));
    v.push(("sin", un("sin", ""), Box::new(move |p| r(x(p).sin())), 0.0));
    v.push(("neg", un("neg", ""), Box::new(move |p| r(-x(p))), 0.0));
    v.push((
        "clamp",
        un("clamp", ", min = 0.5, max = 2"),
        Box::new(move |p| r(x(p).clamp(0.5, 2.0))),
        0.0,
    ));
    v.push((
        "remap",
        un(
            "remap",
            ", from_min = 0, from_max = 3, to_min = 1, to_max = -1",
        ),
        Box::new(move |p| r(1.0 - 2.0 * x(p) / 3.0)),
        1e-6,
    ));
    // levels: x in [0, 3] (SCALE) onto [0, 1] with gamma 2, clamped from 0.5.
    v.push((
        "levels",
        un("levels", ", in_min = 0.5, in_max = 3, gamma = 2"),
        Box::new(move |p| r(((x(p) - 0.5) / 2.5).clamp(0.0, 1.0).sqrt())),
        1e-6,
    ));
    v.push((
        "select",
        un(
            "select",
            ", threshold = 1.5, edge = 0.5, below = 2, above = 4",
        ),
        Box::new(move |p| {
            let u = ((x(p) - 1.0) / 1.0).clamp(0.0, 1.0);
            r(2.0 + 2.0 * u * u * (3.0 - 2.0 * u))
        }),
        1e-6,
    ));
    v.push(("mix", "[nodes.out]\ntype = \"rgb\"\nr = { type = \"mix\", a = 1, b = 3, t = { type = \"coordinate\" } }".into(), Box::new(move |p| r(1.0 + 2.0 * x(p))), 1e-6));
    v.push((
        "constant",
        "[nodes.out]\ntype = \"rgb\"\nr = { type = \"constant\", value = 0.25 }\ng = 0.5".into(),
        Box::new(|_| Vec3::new(0.25, 0.5, 0.0)),
        0.0,
    ));
    // Colour nodes.
    let col = "[nodes.c]\ntype = \"rgb\"\nr = { type = \"coordinate\" }\ng = 0.5\nb = { type = \"coordinate\", axis = \"y\" }";
    let cref = |p: DVec3| Vec3::new(p.x as f32, 0.5, p.y as f32);
    v.push((
        "rgb",
        format!("[nodes.out]\ntype = \"color_mix\"\na = \"c\"\nb = [0, 0, 0]\nt = 0\n{col}"),
        Box::new(cref),
        0.0,
    ));
    v.push((
        "color_mix",
        format!("[nodes.out]\ntype = \"color_mix\"\na = \"c\"\nb = [1, 1, 1]\nt = 0.25\n{col}"),
        Box::new(move |p| cref(p) + (Vec3::ONE - cref(p)) * 0.25),
        1e-6,
    ));
    v.push(("channel", format!("[nodes.out]\ntype = \"grey\"\ninput = {{ type = \"channel\", input = \"c\", channel = \"b\" }}\n{col}"), Box::new(move |p| s(p.y as f32)), 0.0));
    v.push(("luminance", format!("[nodes.out]\ntype = \"grey\"\ninput = {{ type = \"luminance\", input = \"c\" }}\n{col}"), Box::new(move |p| {
        let c = cref(p);
        s(proctex::color::luminance(c))
    }), 1e-6));
    v.push(("grey", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"coordinate\" }\nscale = 0.25\noffset = 0.1\nspace = \"srgb\"".into(), Box::new(move |p| s(proctex::color::srgb_to_linear(x(p) * 0.25 + 0.1))), 0.0));
    // Normal map of Perlin noise, from the analytic gradient.
    let pn = Perlin::new(PerlinParams::<2> {
        seed,
        frequency: 2.0,
        ..Default::default()
    })
    .unwrap();
    v.push(("normal_map", "[nodes.out]\ntype = \"normal_map\"\nheight = { type = \"perlin\", frequency = 2, seed = 5 }\nstrength = 0.5\nconvention = \"directx\"".into(), Box::new(move |p| {
        let g = pn.sample_grad64(xy(p));
        let n = Vec3::new(-0.5 * g.grad.x, -0.5 * g.grad.y, 1.0).normalize();
        n * 0.5 + Vec3::splat(0.5)
    }), 1e-5));
    table_cases(&mut v);
    derived_cases(&mut v);
    v
}

/// The derived maps, against sums of the library's Perlin noise at the
/// documented offsets.
fn derived_cases(v: &mut Vec<(&'static str, String, Reference, f32)>) {
    let perlin = || {
        Perlin::new(PerlinParams::<2> {
            seed: Seed(5),
            frequency: 2.0,
            ..Default::default()
        })
        .unwrap()
    };
    let h = "{ type = \"perlin\", frequency = 2, seed = 5 }";
    let pn = perlin();
    v.push((
        "slope",
        format!("[nodes.out]\ntype = \"slope\"\nheight = {h}\nscale = 0.5\nmode = \"degrees\""),
        Box::new(move |p| {
            let g = pn.sample_grad64(xy(p)).grad;
            s((0.5 * g.length()).atan().to_degrees())
        }),
        1e-5,
    ));
    let pn = perlin();
    v.push((
        "curvature",
        format!("[nodes.out]\ntype = \"curvature\"\nheight = {h}\nradius = 0.1\nstrength = 2"),
        Box::new(move |p| {
            let q = xy(p);
            let ring: f64 = (0..8)
                .map(|k| {
                    let t = std::f64::consts::TAU * f64::from(k) / 8.0;
                    f64::from(pn.sample64(q + 0.1 * DVec2::new(t.cos(), t.sin())))
                })
                .sum::<f64>()
                / 8.0;
            s((2.0 * (f64::from(pn.sample64(q)) - ring)).clamp(-1.0, 1.0) as f32)
        }),
        1e-5,
    ));
    let pn = perlin();
    v.push(("ambient_occlusion", format!("[nodes.out]\ntype = \"ambient_occlusion\"\nheight = {h}\nradius = 0.2\ndirections = 4\nsteps = 5\nscale = 0.5\nstrength = 1.5"), Box::new(move |p| {
        let q = xy(p);
        let h0 = f64::from(pn.sample64(q));
        let occ: f64 = (0..4)
            .map(|j| {
                let t = std::f64::consts::TAU * (f64::from(j) + 0.5) / 4.0;
                let m = (1..=5)
                    .map(|k| {
                        let d = 0.2 * f64::from(k) / 5.0;
                        let hk = f64::from(pn.sample64(q + d * DVec2::new(t.cos(), t.sin())));
                        0.5 * (hk - h0) / d
                    })
                    .fold(0.0, f64::max);
                m / (1.0 + m * m).sqrt()
            })
            .sum::<f64>()
            / 4.0;
        s((1.0 - 1.5 * occ).clamp(0.0, 1.0) as f32)
    }), 1e-5));
    // Erosion: the library run on the Perlin grid over [0, 3)^2, bicubic, clamped.
    let pn = perlin();
    let n = 16usize;
    let mut grid: Vec<f32> = (0..n * n)
        .map(|i| {
            pn.sample64(DVec2::new(
                (0.5 + (i % n) as f64) * 3.0 / n as f64,
                (0.5 + (i / n) as f64) * 3.0 / n as f64,
            ))
        })
        .collect();
    let e = proctex::erosion::Erosion {
        droplets: 300,
        thermal_iterations: 3,
        talus: 40f64.to_radians().tan() * (3.0 / 16.0) / 0.5,
        ..Default::default()
    };
    e.run(&mut grid, n, false, Seed(9), &|_| {}).unwrap();
    let et = TableTexture::new(
        proctex::table::Texture::from_grey(n, n, grid).unwrap(),
        Filter::Bicubic,
        WrapMode::uniform(Wrap::Clamp),
    );
    v.push(("erosion", format!("[nodes.out]\ntype = \"erosion\"\nheight = {h}\nsize = 16\nextent = 3\nscale = 0.5\ntalus_angle = 40\nthermal_iterations = 3\ndroplets = 300\nseed = 9"), Box::new(move |p| s(Field::<DVec2>::sample64(&et, xy(p) / 3.0))), 1e-6));
    let pn = perlin();
    v.push((
        "blur",
        format!("[nodes.out]\ntype = \"blur\"\ninput = {h}\nradius = 0.05\ntaps = 3"),
        Box::new(move |p| {
            let w: Vec<f64> = (-3..=3).map(|i| (-0.5 * f64::from(i * i)).exp()).collect();
            let sum: f64 = w.iter().sum();
            let mut acc = 0.0;
            for (j, wj) in w.iter().enumerate() {
                for (i, wi) in w.iter().enumerate() {
                    let d = DVec2::new(i as f64 - 3.0, j as f64 - 3.0) * 0.05;
                    acc += wi * wj / (sum * sum) * f64::from(pn.sample64(xy(p) + d));
                }
            }
            s(acc as f32)
        }),
        1e-5,
    ));
}

/// Table nodes (image, random_table, reaction-diffusion) and the inverse
/// mappings that put 2D textures on solids.
fn table_cases(v: &mut Vec<(&'static str, String, Reference, f32)>) {
    let seed = Seed(5);
    let rt = TableTexture::new(
        proctex_graph::nodes::table::random_table(seed, 7).unwrap(),
        Filter::Bicubic,
        WrapMode::uniform(Wrap::Mirror),
    );
    v.push(("random_table", "[nodes.out]\ntype = \"random_table\"\nseed = 5\nsize = 7\nfilter = \"bicubic\"\nwrap = \"mirror\"".into(), Box::new(move |p| rt.color(xy(p))), 0.0));
    // An image written to a temporary file, read back as the graph reads it.
    let path = std::env::temp_dir().join(format!("proctex-graph-nodes-{}.png", std::process::id()));
    let tex = proctex_graph::nodes::table::random_table(Seed(3), 5).unwrap();
    let opts = SaveOptions {
        format: ImageFormat::Png,
        depth: BitDepth::U16,
        space: ColorSpace::Linear,
    };
    proctex::table::save(&tex, opts, &path).unwrap();
    let loaded = proctex::table::load(&path, Some(ColorSpace::Linear))
        .unwrap()
        .texture;
    let border = Vec4::new(0.25, 0.5, 1.0, 1.0);
    let im = TableTexture::new(
        loaded,
        Filter::BSplineApprox,
        WrapMode::uniform(Wrap::Border).with_border(border),
    );
    v.push(("image", format!("[nodes.out]\ntype = \"image\"\npath = {:?}\nfilter = \"bspline-approx\"\nwrap = \"border\"\nborder = [0.25, 0.5, 1.0]\nspace = \"linear\"", path.display().to_string()), Box::new(move |p| im.color(xy(p))), 0.0));
    let gs = GrayScott {
        feed: 0.03,
        kill: 0.062,
        steps: 40,
        width: 12,
        height: 10,
        seeds: 3,
        ..GrayScott::default()
    };
    let gst = TableTexture::new(
        gs.table(Seed(2), &|_| {}).unwrap(),
        Filter::Bilinear,
        WrapMode::default(),
    );
    v.push(("gray_scott", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"gray_scott\", seed = 2, feed = 0.03, kill = 0.062, steps = 40, width = 12, height = 10, seeds = 3, filter = \"bilinear\" }".into(), Box::new(move |p| s(Field::<DVec2>::sample64(&gst, xy(p)))), 0.0));
    let tu = Turing {
        s: 0.0125,
        steps: 30,
        width: 9,
        height: 11,
        ..Turing::default()
    };
    let tut = TableTexture::new(
        tu.table(Seed(0), &|_| {}).unwrap(),
        Filter::BSpline,
        WrapMode::uniform(Wrap::Clamp),
    );
    v.push(("turing", "[nodes.out]\ntype = \"grey\"\ninput = { type = \"turing\", s = 0.0125, steps = 30, width = 9, height = 11, wrap = \"clamp\" }".into(), Box::new(move |p| s(Field::<DVec2>::sample64(&tut, xy(p)))), 0.0));
    // Mappings feed a 2D table: the texture on the solid.
    let table = || {
        TableTexture::new(
            proctex_graph::nodes::table::random_table(Seed(0), 8).unwrap(),
            Filter::Bilinear,
            WrapMode::default(),
        )
    };
    let maps: [(&'static str, &'static str, Box<dyn Mapping>); 4] = [
        (
            "planar_map",
            ", s = [0.5, 0, 0.25], t = [0, 1, -1], offset = [0.1, 0.2, 0]",
            Box::new(
                Planar::new(DVec3::new(0.5, 0.0, 0.25), DVec3::new(0.0, 1.0, -1.0))
                    .with_offset(DVec2::new(0.1, 0.2)),
            ),
        ),
        ("cylindrical_map", "", Box::new(Cylindrical::new())),
        ("spherical_map", "", Box::new(Spherical::new())),
        ("box_map", "", Box::new(BoxMapping::new())),
    ];
    for (name, extra, m) in maps {
        let t = table();
        // The points are shifted so the image straddles the axes and faces.
        v.push((name, format!("[nodes.out]\ntype = \"random_table\"\nsize = 8\ndomain = {{ type = \"{name}\", input = {{ type = \"translate\", offset = [-1.5, -1.5, 0] }}{extra} }}"), Box::new(move |p| {
            let uv = m.map(p - DVec3::new(1.5, 1.5, 0.0), DVec3::ZERO).uv;
            t.color(uv)
        }), 0.0));
    }
}

#[test]
fn every_node_type_matches_the_library() {
    let mut covered = BTreeSet::new();
    for (name, body, reference, tol) in cases() {
        check(name, &body, reference, tol);
        covered.insert(name);
    }
    let missing: Vec<&str> = proctex_graph::registry::all()
        .iter()
        .map(|s| s.name)
        .filter(|n| !covered.contains(n))
        .collect();
    assert!(
        missing.is_empty(),
        "node types without a round-trip case: {missing:?}"
    );
}

/// `interior` colours the points that never escape (it was declared as a
/// vector and read as a colour, so it was silently ignored).
#[test]
fn escape_interiors_take_the_given_colour() {
    for ty in ["mandelbrot", "julia"] {
        let src = format!(
            "version = 1\noutput = \"out\"\n[nodes.out]\ntype = \"{ty}\"\ninterior = [1.0, 0.25, 0.0]\nc = [0.0, 0.0, 0.0]\n"
        );
        let src = if ty == "mandelbrot" {
            src.replace("c = [0.0, 0.0, 0.0]\n", "")
        } else {
            src
        };
        let g = proctex_graph::Graph::parse("t.toml", &src, &[]).unwrap();
        let p =
            proctex_graph::Program::compile(&g, None, proctex_graph::Options::default()).unwrap();
        // The domain's centre is the complex origin: inside both sets
        // (the Julia set of c = 0 is the unit disc).
        let v = ColorField::<DVec2>::color(&p, DVec2::new(0.5, 0.5));
        assert_eq!(v, Vec3::new(1.0, 0.25, 0.0), "{ty}");
    }
}

/// Ramp stops in a space that cannot hold them are an error naming the node
/// and key (0-255 colours read as linear 0..1 made every stop white).
#[test]
fn ramp_stops_must_fit_their_space() {
    let src = |space: &str, top: u32| {
        format!(
            "version = 1\noutput = \"out\"\n[nodes.out]\ntype = \"ramp\"\ninput = 0.5\n{space}stops = [[0, 0, 0, 0], [1, {top}, {top}, {top}]]\n"
        )
    };
    let compile = |s: &str| {
        let g = Graph::parse("r.toml", s, &[]).unwrap();
        Program::compile(&g, None, Options::default()).map(|_| ())
    };
    for (space, top) in [
        ("", 255),
        ("space = \"srgb\"\n", 200),
        ("space = \"srgb8\"\n", 300),
    ] {
        let e = compile(&src(space, top)).unwrap_err().plain();
        assert!(
            e.contains("out") && e.contains("stops") && e.contains("srgb8"),
            "{space:?}: {e}"
        );
    }
    // Declared spaces that hold their values compile: 0-255 in srgb8, HDR
    // linear values above 1 when `linear` is written out, 0..1 undeclared.
    for (space, top) in [
        ("space = \"srgb8\"\n", 255),
        ("space = \"linear\"\n", 4),
        ("", 1),
    ] {
        compile(&src(space, top)).unwrap_or_else(|e| panic!("{space:?}: {}", e.plain()));
    }
}
