//! Domain-warp nodes over [`proctex::warp`]: points displaced by vector
//! noise. `warp_noise` is one octave (FastNoise2's DomainWarpGradient with
//! `basis = "gradient"`), `warp_fractal` several (progressive or
//! independent), `warp_nested` Quilez's `p + a fbm(p + b fbm(p))`. Each
//! outputs a domain; sample any node at it (`domain = "my_warp"`).
//!
//! `dims = 2` displaces `(x, y)` (z passes through), `dims = 3` all three
//! axes with a 3D basis. Under `--tileable` the basis gets the period
//! `frequency x extent` (a whole number, as for noise nodes; fractal and
//! nested warps also need a whole lacunarity) and the output domain keeps
//! the input's tile extent, so the nodes sampling it stay periodic.
//! Jacobians are analytic (the chain rule through the octaves), so normal
//! maps of warped textures need no finite differences.

use super::noise::{basis, Basis, INTERP, VALUE_AMPLITUDE};
use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use glam::{DMat3, DVec2, DVec3};
use proctex::warp::{
    gradient_basis, DomainWarp, FractalWarp, NestedParams, NestedWarp, WarpMode, WarpParams,
};
use proctex::{Period, Range, Seed};

/// The bases a warp displaces by: `gradient` (FastNoise2's
/// DomainWarpGradient: a random vector per lattice node,
/// Hermite-interpolated) and the lattice noises of [`basis`].
///
/// **Simplex warp** (FastNoise2's DomainWarpSimplex): once
/// `nodes::noise::basis` builds a `"simplex"` basis, add `"simplex"` to this
/// list; that one line is the whole change (the warps are generic over the
/// basis).
pub const WARP_BASES: &[&str] = &["gradient", "perlin", "improved", "value"];

/// The warp's basis noise, built at frequency 1 with `period`.
fn warp_basis<const D: usize>(
    a: &Args,
    seed: Seed,
    period: Period<D>,
) -> Result<Basis<D>, BuildError> {
    match a.text("basis") {
        "gradient" => Ok(Basis::Value(gradient_basis(period))),
        other => basis::<D>(other, a, seed, 1.0, period),
    }
}

/// A warp of the graph's 3D points: planar warps move `(x, y)`, solid
/// ones the whole point.
trait PointWarp: Send + Sync {
    /// `out[i] = W(p[i])`.
    fn warp(&self, p: &[DVec3], out: &mut [DVec3]);
    /// `W(p[i])` and its 3x3 Jacobian (columns `dW / dp_j`).
    fn warp_jacobian(&self, p: &[DVec3], out: &mut [DVec3], jac: &mut [DMat3]);
    /// Whether the Jacobian is analytic.
    fn analytic(&self) -> bool;
}

struct Planar<W>(W);
struct Solid<W>(W);

impl<W: DomainWarp<2>> PointWarp for Planar<W> {
    fn warp(&self, p: &[DVec3], out: &mut [DVec3]) {
        let xy: Vec<DVec2> = p.iter().map(|q| q.truncate()).collect();
        let mut w = vec![DVec2::ZERO; xy.len()];
        self.0.warp_points(&xy, &mut w);
        for ((o, q), w) in out.iter_mut().zip(p).zip(w) {
            *o = w.extend(q.z);
        }
    }
    fn warp_jacobian(&self, p: &[DVec3], out: &mut [DVec3], jac: &mut [DMat3]) {
        let xy: Vec<DVec2> = p.iter().map(|q| q.truncate()).collect();
        let mut w = vec![DVec2::ZERO; xy.len()];
        let mut j = vec![[[0.0; 2]; 2]; xy.len()];
        self.0.warp_points_jacobian(&xy, &mut w, &mut j);
        for (((o, m), q), (w, j)) in out.iter_mut().zip(jac).zip(p).zip(w.into_iter().zip(j)) {
            *o = w.extend(q.z);
            *m = DMat3::from_cols(
                DVec3::new(j[0][0], j[1][0], 0.0),
                DVec3::new(j[0][1], j[1][1], 0.0),
                DVec3::Z,
            );
        }
    }
    fn analytic(&self) -> bool {
        self.0.has_analytic_jacobian()
    }
}

impl<W: DomainWarp<3>> PointWarp for Solid<W> {
    fn warp(&self, p: &[DVec3], out: &mut [DVec3]) {
        self.0.warp_points(p, out);
    }
    fn warp_jacobian(&self, p: &[DVec3], out: &mut [DVec3], jac: &mut [DMat3]) {
        let mut j = vec![[[0.0; 3]; 3]; p.len()];
        self.0.warp_points_jacobian(p, out, &mut j);
        for (m, j) in jac.iter_mut().zip(j) {
            *m = DMat3::from_cols_array_2d(&j).transpose();
        }
    }
    fn analytic(&self) -> bool {
        self.0.has_analytic_jacobian()
    }
}

/// Warps a point slot; the output Jacobian is `J_W J_in`.
struct WarpOp {
    warp: Box<dyn PointWarp>,
    input: usize,
    out: usize,
}

impl Op for WarpOp {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_p(self.out);
        self.warp.warp(&r.p[self.input], &mut o);
        r.p[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        let mut o = r.take_p(self.out);
        let mut jo = r.take_pj(self.out);
        let mut m = vec![DMat3::ZERO; o.len()];
        self.warp.warp_jacobian(&r.p[self.input], &mut o, &mut m);
        for ((j, ji), m) in jo.iter_mut().zip(&r.pj[self.input]).zip(&m) {
            *j = [*m * ji[0], *m * ji[1]];
        }
        r.p[self.out] = o;
        r.pj[self.out] = jo;
    }
    fn analytic(&self) -> bool {
        self.warp.analytic()
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Noise,
    Fractal,
    Nested,
}

enum Params {
    Fractal(WarpParams),
    Nested(NestedParams),
}

fn params(kind: Kind, a: &Args) -> Result<Params, BuildError> {
    let frequency = a.num("frequency")?;
    Ok(match kind {
        Kind::Noise => Params::Fractal(WarpParams::single(a.num("amplitude")?, frequency)),
        Kind::Fractal => Params::Fractal(WarpParams {
            mode: if a.text("mode") == "independent" {
                WarpMode::Independent
            } else {
                WarpMode::Progressive
            },
            amplitude: a.num("amplitude")?,
            frequency,
            octaves: a.int("octaves") as u32,
            lacunarity: a.num("lacunarity")?,
            gain: a.num("gain")?,
        }),
        Kind::Nested => Params::Nested(NestedParams {
            a: a.num("a")?,
            b: a.num("b")?,
            frequency,
            octaves: a.int("octaves") as u32,
            lacunarity: a.num("lacunarity")?,
            gain: a.num("gain")?,
        }),
    })
}

fn build(kind: Kind, b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let input = a.slot("input")?;
    if kind != Kind::Noise && b.tiling() {
        let lac = a.num("lacunarity")?;
        if lac.fract() != 0.0 {
            return Err(BuildError::NotTileable(format!(
                "lacunarity {lac} is not a whole number, so the octaves cannot share a period"
            )));
        }
    }
    let seed = a.seed();
    let params = params(kind, a)?;
    let warp: Box<dyn PointWarp> = if a.int("dims") == 3 {
        let basis = warp_basis::<3>(a, seed, b.period3(a, input)?)?;
        match params {
            Params::Fractal(p) => Box::new(Solid(FractalWarp::new(basis, seed, p)?)),
            Params::Nested(p) => Box::new(Solid(NestedWarp::new(basis, seed, p)?)),
        }
    } else {
        let basis = warp_basis::<2>(a, seed, b.period2(a, input)?)?;
        match params {
            Params::Fractal(p) => Box::new(Planar(FractalWarp::new(basis, seed, p)?)),
            Params::Nested(p) => Box::new(Planar(NestedWarp::new(basis, seed, p)?)),
        }
    };
    let out = b.points(b.extent(input));
    b.push(WarpOp { warp, input, out });
    Ok(out)
}

const IN: ParamSpec = ParamSpec {
    name: "input",
    kind: ParamKind::Input(ValueType::Points),
    default: DefaultValue::Coordinates,
    doc: "the points to warp; default: the image coordinates",
};
const BASIS: ParamSpec = p::choice(
    "basis",
    WARP_BASES,
    "gradient",
    "the displacement noise: gradient (FastNoise2's: random vectors, Hermite-interpolated) or a lattice noise",
);
const FREQUENCY: ParamSpec = p::cnum(
    "frequency",
    Range::closed(1e-6, 1e6),
    WarpParams::DEFAULT.frequency,
    "cells of the displacement noise per domain unit (octave 0)",
);
const DIMS: ParamSpec = p::int(
    "dims",
    2,
    3,
    2,
    "2 displaces (x, y); 3 displaces (x, y, z) with a 3D basis",
);
const AMPLITUDE: ParamSpec = p::cnum(
    "amplitude",
    WarpParams::AMPLITUDE,
    WarpParams::DEFAULT.amplitude,
    "largest displacement per axis in domain units (about 1 / frequency: strong swirls)",
);
const OCTAVES: ParamSpec = p::int_in(
    "octaves",
    WarpParams::OCTAVES,
    WarpParams::FRACTAL.octaves as i64,
    "number of octaves",
);
const LACUNARITY: ParamSpec = p::cnum(
    "lacunarity",
    WarpParams::LACUNARITY,
    WarpParams::FRACTAL.lacunarity,
    "frequency ratio between octaves (whole numbers keep --tileable possible)",
);
const GAIN: ParamSpec = p::cnum(
    "gain",
    WarpParams::GAIN,
    WarpParams::FRACTAL.gain,
    "amplitude ratio between octaves (the amplitudes are normalised to sum to the amplitude)",
);

/// The domain-warp node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "warp_noise",
        category: "warp",
        summary: "domain warp by a vector noise: p + amplitude * V(frequency * p), each axis moving at most `amplitude` (FastNoise2's DomainWarpGradient)",
        output: ValueType::Points,
        params: &[IN, BASIS, FREQUENCY, AMPLITUDE, p::SEED, DIMS, VALUE_AMPLITUDE, INTERP],
        tiling: Tiling::Variant,
        build: |b, a| build(Kind::Noise, b, a),
    },
    NodeSpec {
        name: "warp_fractal",
        category: "warp",
        summary: "fractal domain warp: octaves of vector noise, progressive (each warps the warped point) or independent (each warps the original point)",
        output: ValueType::Points,
        params: &[
            IN,
            BASIS,
            p::choice(
                "mode",
                &["progressive", "independent"],
                "progressive",
                "progressive: octave i displaces the point octaves < i moved; independent: all octaves displace the input point",
            ),
            FREQUENCY,
            AMPLITUDE,
            OCTAVES,
            LACUNARITY,
            GAIN,
            p::SEED,
            DIMS,
            VALUE_AMPLITUDE,
            INTERP,
        ],
        tiling: Tiling::Variant,
        build: |b, a| build(Kind::Fractal, b, a),
    },
    NodeSpec {
        name: "warp_nested",
        category: "warp",
        summary: "Quilez's nested warp p + a * fbm(p + b * fbm(p)) (vector fBms); sample f at it for f(p + a fbm(p + b fbm(p)))",
        output: ValueType::Points,
        params: &[
            IN,
            BASIS,
            FREQUENCY,
            p::cnum("a", WarpParams::AMPLITUDE, NestedParams::DEFAULT.a, "outer displacement scale (domain units)"),
            p::cnum("b", WarpParams::AMPLITUDE, NestedParams::DEFAULT.b, "inner displacement scale (domain units)"),
            p::int_in("octaves", WarpParams::OCTAVES, NestedParams::DEFAULT.octaves as i64, "octaves of both fBms"),
            LACUNARITY,
            GAIN,
            p::SEED,
            DIMS,
            VALUE_AMPLITUDE,
            INTERP,
        ],
        tiling: Tiling::Variant,
        build: |b, a| build(Kind::Nested, b, a),
    },
];

#[cfg(test)]
mod tests {
    use crate::{ErrorKind, Graph, Options, Program};
    use glam::{DVec2, DVec3};
    use proctex::field::Field;
    use proctex::noise::perlin::{Perlin2, PerlinParams};
    use proctex::warp::{gradient_basis, FractalWarp, WarpParams, WarpedField};
    use proctex::{Period, Seed};

    fn program(src: &str, opts: Options) -> Program {
        let g = Graph::parse("w.toml", src, &[]).unwrap();
        Program::compile(&g, None, opts).unwrap_or_else(|e| panic!("{}", e.plain()))
    }

    fn values(p: &Program, pts: &[DVec3]) -> Vec<f32> {
        let mut out = vec![0.0; pts.len()];
        p.points_scalar(pts, false, &mut out);
        out
    }

    fn pts() -> Vec<DVec3> {
        (0..300)
            .map(|i| {
                let t = f64::from(i);
                DVec3::new(0.0137 * t - 1.0, 0.71 - 0.0093 * t, 0.0)
            })
            .collect()
    }

    fn src(warp: &str) -> String {
        format!("version = 1\noutput = \"n\"\n[nodes.w]\n{warp}\n[nodes.n]\ntype = \"perlin\"\nfrequency = 3\ndomain = \"w\"\n")
    }

    /// The node samples exactly the library's warp (seed = the bake seed).
    #[test]
    fn warp_noise_is_the_library_warp() {
        let prog = program(
            &src("type = \"warp_noise\"\nfrequency = 2\namplitude = 0.3"),
            Options::default(),
        );
        let lib = WarpedField {
            field: Perlin2::new(PerlinParams {
                frequency: 3.0,
                ..Default::default()
            })
            .unwrap(),
            warp: FractalWarp::<_, 2>::new(
                gradient_basis::<2>(Period::NONE),
                Seed(0),
                WarpParams::single(0.3, 2.0),
            )
            .unwrap(),
        };
        let p = pts();
        for (q, v) in p.iter().zip(values(&prog, &p)) {
            assert_eq!(v.to_bits(), lib.sample64(q.truncate()).to_bits(), "{q}");
        }
        // Amplitude 0: the unwarped noise.
        let still = program(
            &src("type = \"warp_fractal\"\namplitude = 0\noctaves = 5"),
            Options::default(),
        );
        let plain = program(
            "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\nfrequency = 3\n",
            Options::default(),
        );
        assert_eq!(values(&still, &p), values(&plain, &p));
    }

    /// Normal-map gradients through every warp node are analytic and agree
    /// with central differences of the values.
    #[test]
    fn gradients_through_warps_match_finite_differences() {
        for warp in [
            "type = \"warp_noise\"\nfrequency = 2\namplitude = 0.3",
            "type = \"warp_fractal\"\nfrequency = 1.5\namplitude = 0.4\nmode = \"independent\"",
            "type = \"warp_fractal\"\nfrequency = 1.5\namplitude = 0.4\nbasis = \"perlin\"",
            "type = \"warp_nested\"\nfrequency = 1\na = 0.5\nb = 0.7\nbasis = \"improved\"",
            "type = \"warp_nested\"\nfrequency = 1\na = 0.5\nb = 0.7\ndims = 3",
        ] {
            let s = src(warp);
            let mut g = Graph::parse("w.toml", &s, &[]).unwrap();
            let name = crate::gradient::add_gradient(&mut g, None).unwrap();
            let gp = Program::compile(&g, Some(&name), Options::default()).unwrap();
            let vp = program(&s, Options::default());
            let p: Vec<DVec3> = pts().into_iter().step_by(3).collect();
            let mut gr = vec![glam::Vec3::ZERO; p.len()];
            gp.points_rgb(&p, false, &mut gr);
            // The graph evaluates in f32: with h = 1e-5 the rounding of the
            // warped coordinates (ulp 1.2e-7 near 1, times gradients up to 7)
            // alone moves a difference quotient by 0.04.
            let h = 1e-3;
            let f = |q: DVec3| f64::from(values(&vp, &[q])[0]);
            let mut bad = 0;
            for (q, g) in p.iter().zip(&gr) {
                let gx = (f(*q + DVec3::X * h) - f(*q - DVec3::X * h)) / (2.0 * h);
                let gy = (f(*q + DVec3::Y * h) - f(*q - DVec3::Y * h)) / (2.0 * h);
                if (f64::from(g.x) - gx).abs() > 2e-2 * (1.0 + gx.abs())
                    || (f64::from(g.y) - gy).abs() > 2e-2 * (1.0 + gy.abs())
                {
                    bad += 1;
                }
            }
            assert!(bad == 0, "{warp}: {bad} gradients disagree");
        }
    }

    /// Under --tileable every warp node keeps the texture exactly periodic
    /// over the tile extent.
    #[test]
    fn tileable_warps_are_exactly_periodic() {
        let ext = DVec2::new(2.0, 2.0);
        let opts = Options {
            seed: Seed(3),
            tile: Some(ext),
        };
        for warp in [
            "type = \"warp_noise\"\nfrequency = 2\namplitude = 0.3",
            "type = \"warp_fractal\"\nfrequency = 1\namplitude = 0.4\nlacunarity = 3",
            "type = \"warp_nested\"\nfrequency = 1.5\na = 0.5\nb = 0.7",
        ] {
            let prog = program(&src(warp), opts);
            let p: Vec<DVec3> = (0..32 * 32)
                .map(|k| {
                    DVec3::new(
                        (f64::from(k % 32) + 0.5) / 16.0,
                        (f64::from(k / 32) + 0.5) / 16.0,
                        0.0,
                    )
                })
                .collect();
            let base = values(&prog, &p);
            for s in [DVec3::new(2.0, 0.0, 0.0), DVec3::new(-4.0, 2.0, 0.0)] {
                let shifted: Vec<DVec3> = p.iter().map(|q| *q + s).collect();
                let v = values(&prog, &shifted);
                assert!(
                    base.iter().zip(&v).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{warp} not periodic"
                );
            }
        }
    }

    #[test]
    fn bad_parameters_name_node_and_key() {
        let e = |warp: &str, opts: Options| {
            let g = Graph::parse("w.toml", &src(warp), &[]);
            match g {
                Err(e) => e,
                Ok(g) => Program::compile(&g, None, opts).err().expect("an error"),
            }
        };
        let err = e("type = \"warp_noise\"\namplitude = -1", Options::default());
        assert!(err.has(ErrorKind::OutOfRange), "{}", err.plain());
        assert!(err.plain().contains("amplitude"), "{}", err.plain());
        let err = e(
            "type = \"warp_fractal\"\nbasis = \"white\"",
            Options::default(),
        );
        assert!(err.plain().contains("basis"), "{}", err.plain());
        let tile = Options {
            seed: Seed(0),
            tile: Some(DVec2::new(2.0, 2.0)),
        };
        let err = e("type = \"warp_fractal\"\nlacunarity = 2.5", tile);
        assert!(err.has(ErrorKind::NotTileable), "{}", err.plain());
        assert!(
            err.plain().contains("`w` (warp_fractal)") && err.plain().contains("lacunarity"),
            "{}",
            err.plain()
        );
        let err = e("type = \"warp_nested\"\nfrequency = 1.3", tile);
        assert!(err.has(ErrorKind::NotTileable), "{}", err.plain());
        assert!(err.plain().contains("`w` (warp_nested)"), "{}", err.plain());
    }
}
