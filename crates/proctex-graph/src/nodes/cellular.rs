//! The `cellular` node: Worley noise ([`proctex::noise::cellular`]) with
//! every return type and metric, and `return = "lookup"`, which samples
//! another node at each cell's feature point (one value per cell: a
//! colour per stone, a height per tile).
//!
//! Distances are in cell units (F1 of jitter-1 Euclidean 2D noise lies in
//! `[0, 1.415]`); `proctex nodes cellular` and docs/nodes.md list the
//! ranges. The point plumbing (domain, frequency, dims, period,
//! `--tileable`) is that of the lattice noise nodes.
//!
//! **Lookup.** The `lookup` input is compiled as a program of its own and
//! evaluated at the feature point of the nearest cell, as if that point
//! were the image coordinates `(x, y)` (and `z` for `dims = 3`). Under
//! `--tileable` the feature point is that of the cell wrapped into the
//! first tile, so the looked-up value repeats exactly whatever the lookup
//! node is (it is compiled without `--tileable`). The output is piecewise
//! constant: its gradient is 0.

use super::field::Domain;
use super::noise::sampled;
use crate::compile::{Args, Builder, Op, Program, Rows};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use glam::{DVec3, Vec2};
use proctex::field::{Dim, Dims, Point, PointOf};
use proctex::noise::cellular::{Cellular, CellularParams, CellularReturn, Metric};
use proctex::{Period, Seed};

/// The `return` names: the library's return types plus `lookup`.
pub const RETURNS: &[&str] = &{
    const N: usize = CellularReturn::NAMES.len();
    let mut all = ["lookup"; N + 1];
    let mut i = 0;
    while i < N {
        all[i] = CellularReturn::NAMES[i];
        i += 1;
    }
    all
};

fn metric(a: &Args) -> Metric {
    match a.text("metric") {
        "euclidean_sq" => Metric::EuclideanSquared,
        "manhattan" => Metric::Manhattan,
        "chebyshev" => Metric::Chebyshev,
        "minkowski" => Metric::Minkowski(a.constant("minkowski_p").unwrap_or(1.5) as f32),
        "hybrid" => Metric::Hybrid,
        _ => Metric::Euclidean,
    }
}

fn make<const D: usize>(
    a: &Args,
    seed: Seed,
    frequency: f64,
    period: Period<D>,
    output: CellularReturn,
) -> Result<Cellular<D>, BuildError> {
    let params = CellularParams {
        seed,
        frequency,
        period,
        jitter: a.constant("jitter").unwrap_or(1.0) as f32,
        metric: metric(a),
        output,
    };
    Cellular::new(params).map_err(|e| {
        let key = if output == CellularReturn::Edge {
            "metric"
        } else {
            "jitter"
        };
        BuildError::Library(Box::new(e)).at(key)
    })
}

/// Samples `lookup` (a compiled program) at each sample's nearest feature
/// point.
struct Lookup<const D: usize> {
    field: Cellular<D>,
    pts: usize,
    prog: Program,
    out: usize,
}

impl<const D: usize> Op for Lookup<D>
where
    Dim<D>: Dims,
    PointOf<D>: Domain,
{
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let at: Vec<DVec3> = r.p[self.pts]
            .iter()
            .map(|&q| {
                let f = self
                    .field
                    .nearest64(<PointOf<D> as Domain>::from_domain(q))
                    .point;
                DVec3::new(f.axis(0), f.axis(1), if D == 3 { f.axis(2) } else { 0.0 })
            })
            .collect();
        self.prog.points_scalar(&at, D == 3, &mut o);
        r.s[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
        r.sg[self.out].fill(Vec2::ZERO);
    }
    fn analytic(&self) -> bool {
        true
    }
}

fn build(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let seed = a.seed();
    let ret = a.text("return");
    if ret != "lookup" {
        if !a.is_absent("lookup") {
            return Err(BuildError::Invalid(format!(
                "`lookup` is only sampled when return = \"lookup\" (return is \"{ret}\")"
            ))
            .at("lookup"));
        }
        let output = CellularReturn::from_name(ret).unwrap_or(CellularReturn::F1);
        return sampled(
            b,
            a,
            &|f, per| Ok(Box::new(make::<2>(a, seed, f, per, output)?)),
            &|f, per| Ok(Box::new(make::<3>(a, seed, f, per, output)?)),
            Some(&|f, per| Ok(Box::new(make::<4>(a, seed, f, per, output)?))),
        );
    }
    if a.int("dims") == 4 || !a.is_absent("w") {
        let key = if a.is_absent("w") { "dims" } else { "w" };
        return Err(BuildError::Invalid(
            "return = \"lookup\" has no 4D form (the looked-up node is sampled at 3D feature points); use dims = 2 or 3".into(),
        )
        .at(key));
    }
    let Some(prog) = b.input_program(a, "lookup")? else {
        return Err(BuildError::Invalid(
            "return = \"lookup\" samples the `lookup` input at each cell's feature point; name a node there (e.g. lookup = \"stone_colour\")".into(),
        )
        .at("return"));
    };
    let Some(freq) = a.constant("frequency") else {
        return Err(BuildError::Invalid(
            "return = \"lookup\" needs a constant frequency (the feature points are in the noise's own domain)".into(),
        )
        .at("frequency"));
    };
    let pts = a.slot("domain")?;
    let fixed = u32::try_from(a.int("period")).unwrap_or(0);
    if fixed != 0 && b.tiling() {
        return Err(BuildError::NotTileable("this node has a fixed `period`; remove it (--tileable chooses the period) or bake without --tileable".into()));
    }
    let out = b.scalar();
    if a.int("dims") == 3 {
        let per = if fixed != 0 {
            Period::splat(fixed)
        } else {
            b.period3(a, pts)?
        };
        let field = make::<3>(a, seed, freq, per, CellularReturn::F1)?;
        b.push(Lookup {
            field,
            pts,
            prog,
            out,
        });
    } else {
        let per = if fixed != 0 {
            Period::splat(fixed)
        } else {
            b.period2(a, pts)?
        };
        let field = make::<2>(a, seed, freq, per, CellularReturn::F1)?;
        b.push(Lookup {
            field,
            pts,
            prog,
            out,
        });
    }
    Ok(out)
}

const LOOKUP: ParamSpec = ParamSpec {
    name: "lookup",
    kind: ParamKind::Input(ValueType::Scalar),
    default: DefaultValue::Absent,
    doc: "return = \"lookup\": the scalar node sampled at each cell's feature point (one value per cell; colour it afterwards, e.g. with a ramp)",
};

/// The cellular node type.
pub const SPECS: &[NodeSpec] = &[NodeSpec {
    name: "cellular",
    category: "noise",
    summary: "cellular (Worley) noise: distances to the nearest jittered feature points (F1, F2 and their combinations), the cell's value, the distance to the cell edge, or another node looked up per cell",
    output: ValueType::Scalar,
    params: &[
        p::DOMAIN,
        p::FREQUENCY,
        p::SEED,
        super::noise::DIMS,
        super::noise::W,
        p::int(
            "period",
            0,
            1 << 30,
            0,
            "lattice period in cells on every axis (0: none); the field repeats every period / frequency domain units",
        ),
        p::cnum(
            "jitter",
            CellularParams::<2>::JITTER,
            1.0,
            "how far feature points move from the cell centres: 0 is a regular grid, 1 anywhere in the cell",
        ),
        p::choice(
            "metric",
            &Metric::NAMES,
            "euclidean",
            "distance metric: euclidean, euclidean_sq (squared), manhattan (L1), chebyshev (max), minkowski (minkowski_p), hybrid (FastNoise2: d^2 + |d| per axis)",
        ),
        p::cnum(
            "minkowski_p",
            CellularParams::<2>::MINKOWSKI_P,
            CellularParams::<2>::DEFAULT_MINKOWSKI_P,
            "metric = \"minkowski\": the exponent p of (sum |d|^p)^(1/p); 1 is manhattan, 2 euclidean, large p approaches chebyshev (below 1 is no metric: refused)",
        ),
        p::choice(
            "return",
            RETURNS,
            "f1",
            "f1, f2 (nearest, second nearest distance, cell units), f2_minus_f1 (0 on edges), f1_plus_f2, f1_times_f2, f1_div_f2 (in [0, 1]), f2_div_f1, value (the cell's random value in [-1, 1]), edge (Euclidean distance to the cell edge; euclidean metrics), lookup (the `lookup` node at the feature point)",
        ),
        LOOKUP,
    ],
    tiling: Tiling::Variant,
    build,
}];

#[cfg(test)]
mod tests {
    use crate::compile::{Options, Program};
    use crate::parse::Graph;
    use glam::{DVec2, DVec3};
    use proctex::noise::cellular::{Cellular2, CellularParams, CellularReturn, Metric};
    use proctex::{Field, Period, Seed};

    fn graph(body: &str) -> Result<Graph, crate::GraphError> {
        let src = format!("version = 1\nscale = 4.0\n[output]\nv = \"n\"\n{body}");
        Graph::parse("t.toml", &src, &[])
    }

    fn compile(body: &str, tile: bool) -> Result<Program, crate::GraphError> {
        let g = graph(body)?;
        let opts = Options {
            tile: tile.then_some(DVec2::splat(4.0)),
            ..Options::default()
        };
        Program::compile(&g, None, opts)
    }

    fn row(p: &Program, y: f64, n: usize, dx: f64) -> Vec<f32> {
        let mut r = p.scratch(n);
        let mut out = vec![0.0; n];
        p.row_scalar(&mut r, 0.5 * dx, dx, y, &mut out);
        out
    }

    #[test]
    fn node_equals_the_library() {
        for (ret, out, metric, m) in [
            ("f1", CellularReturn::F1, "euclidean", Metric::Euclidean),
            (
                "f2_minus_f1",
                CellularReturn::F2MinusF1,
                "manhattan",
                Metric::Manhattan,
            ),
            ("value", CellularReturn::Value, "hybrid", Metric::Hybrid),
            (
                "edge",
                CellularReturn::Edge,
                "euclidean_sq",
                Metric::EuclideanSquared,
            ),
            (
                "f1_div_f2",
                CellularReturn::F1DivF2,
                "minkowski",
                Metric::Minkowski(2.5),
            ),
        ] {
            let p = compile(
                &format!("[nodes.n]\ntype = \"cellular\"\nfrequency = 3.0\nseed = 4\njitter = 0.8\nmetric = \"{metric}\"\nminkowski_p = 2.5\nreturn = \"{ret}\"\n"),
                false,
            )
            .unwrap();
            let lib = Cellular2::new(CellularParams {
                seed: Seed(4),
                frequency: 3.0,
                jitter: 0.8,
                metric: m,
                output: out,
                ..Default::default()
            })
            .unwrap();
            let dx = 4.0 / 64.0;
            for j in 0..8 {
                let y = 0.3 + j as f64 * 0.41;
                let got = row(&p, y, 64, dx);
                for (i, v) in got.iter().enumerate() {
                    let want = lib.sample64(DVec2::new(0.5 * dx + i as f64 * dx, y));
                    assert_eq!(v.to_bits(), want.to_bits(), "{ret} {i}");
                }
            }
        }
    }

    #[test]
    fn tileable_cellular_tiles_and_lookup_is_per_cell() {
        let body = "[nodes.n]\ntype = \"cellular\"\nfrequency = 2.0\nreturn = \"lookup\"\nlookup = \"f\"\n[nodes.f]\ntype = \"fbm\"\nfrequency = 0.7\n";
        let p = compile(body, true).unwrap();
        let n = 256;
        let dx = 8.0 / n as f64;
        // Domain [0, 8): two tiles of 4 on x, bit for bit.
        for j in 0..16 {
            let y = 0.1 + j as f64 * 0.5;
            let mut r = p.scratch(n);
            let mut out = vec![0.0; n];
            p.row_scalar(&mut r, 0.5 * dx, dx, y, &mut out);
            assert_eq!(out[..n / 2], out[n / 2..]);
        }
        // The lookup equals the fbm at the library's nearest feature point.
        let lib = Cellular2::new(CellularParams {
            frequency: 2.0,
            period: Period([8, 8]),
            ..Default::default()
        })
        .unwrap();
        let f = compile("[nodes.n]\ntype = \"fbm\"\nfrequency = 0.7\n", false).unwrap();
        let got = row(&p, 1.3, 64, 4.0 / 64.0);
        for (i, v) in got.iter().enumerate() {
            let q = lib
                .nearest64(DVec2::new((0.5 + i as f64) * 4.0 / 64.0, 1.3))
                .point;
            let mut want = [0.0];
            f.points_scalar(&[DVec3::new(q.x, q.y, 0.0)], false, &mut want);
            assert_eq!(v.to_bits(), want[0].to_bits(), "{i}");
        }
        // Few distinct values: one per cell (about 2 x 2 cells per unit).
        let mut d: Vec<u32> = got.iter().map(|v| v.to_bits()).collect();
        d.sort_unstable();
        d.dedup();
        assert!(d.len() < 16, "{}", d.len());
    }

    fn problem(body: &str) -> String {
        let e = match compile(body, false) {
            Ok(_) => panic!("accepted: {body}"),
            Err(e) => e,
        };
        e.problems
            .iter()
            .map(|p| format!("{} [{}]", p.message, p.help.clone().unwrap_or_default()))
            .collect::<Vec<_>>()
            .join("\n")
    }

    #[test]
    fn bad_parameters_name_node_and_key() {
        let e = problem("[nodes.n]\ntype = \"cellular\"\njitter = 1.5\n");
        assert!(
            e.contains("node `n` (cellular)") && e.contains("jitter") && e.contains("[0, 1]"),
            "{e}"
        );
        let e = problem("[nodes.n]\ntype = \"cellular\"\njitter = -0.25\n");
        assert!(e.contains("jitter"), "{e}");
        let e =
            problem("[nodes.n]\ntype = \"cellular\"\nmetric = \"minkowski\"\nminkowski_p = 0.0\n");
        assert!(e.contains("minkowski_p") && e.contains("[1, 16]"), "{e}");
        let e = problem("[nodes.n]\ntype = \"cellular\"\nminkowski_p = -2.0\n");
        assert!(e.contains("minkowski_p"), "{e}");
        let e = problem("[nodes.n]\ntype = \"cellular\"\nreturn = \"f2_minus_f\"\n");
        assert!(
            e.contains("return") && e.contains("did you mean \"f2_minus_f1\"?"),
            "{e}"
        );
        let e = problem("[nodes.n]\ntype = \"cellular\"\nreturn = \"distance\"\n");
        assert!(e.contains("not one of"), "{e}");
        let e = problem("[nodes.n]\ntype = \"cellular\"\nmetric = \"euclidian\"\n");
        assert!(e.contains("did you mean \"euclidean\"?"), "{e}");
        let e =
            problem("[nodes.n]\ntype = \"cellular\"\nmetric = \"manhattan\"\nreturn = \"edge\"\n");
        assert!(
            e.contains("node `n` (cellular)") && e.contains("metric") && e.contains("Euclidean"),
            "{e}"
        );
        let e = problem("[nodes.n]\ntype = \"cellular\"\nreturn = \"lookup\"\n");
        assert!(e.contains("return") && e.contains("lookup"), "{e}");
        let e = problem(
            "[nodes.n]\ntype = \"cellular\"\nlookup = \"m\"\n[nodes.m]\ntype = \"perlin\"\n",
        );
        assert!(e.contains("only sampled when return"), "{e}");
        // A build error inside the lookup's own program is reported at its node.
        let e = problem("[nodes.n]\ntype = \"cellular\"\nreturn = \"lookup\"\nlookup = \"m\"\n[nodes.m]\ntype = \"cellular\"\nmetric = \"chebyshev\"\nreturn = \"edge\"\n");
        assert!(
            e.contains("node `m` (cellular)") && e.contains("chebyshev"),
            "{e}"
        );
    }
}
