//! FastNoise2's basic generators that proctex lacked: `sine_wave` (a
//! product of sines over the axes) and `distance_to_point`. Both are
//! analytic functions of the domain point, with exact gradients through
//! the domain's Jacobian.

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, Tiling, ValueType};
use glam::{DVec3, Vec2};
use proctex::Range;
use std::f64::consts::TAU;

/// A scalar function of a domain point with its gradient by the point.
trait PointFn: Send + Sync + 'static {
    /// The value and `d value / d p` at `p`.
    fn eval(&self, p: DVec3) -> (f64, DVec3);
}

/// Applies a [`PointFn`] to a point slot; the gradient by the image
/// coordinates is `grad . J` (chain rule through the domain).
struct PointOp<F> {
    f: F,
    pts: usize,
    out: usize,
}

impl<F: PointFn> Op for PointOp<F> {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        for (v, p) in o.iter_mut().zip(&r.p[self.pts]) {
            *v = self.f.eval(*p).0 as f32;
        }
        r.s[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let mut g = r.take_sg(self.out);
        for ((v, gv), (p, j)) in o
            .iter_mut()
            .zip(g.iter_mut())
            .zip(r.p[self.pts].iter().zip(&r.pj[self.pts]))
        {
            let (f, d) = self.f.eval(*p);
            *v = f as f32;
            *gv = Vec2::new(d.dot(j[0]) as f32, d.dot(j[1]) as f32);
        }
        r.s[self.out] = o;
        r.sg[self.out] = g;
    }
    fn analytic(&self) -> bool {
        true
    }
}

/// `prod_k sin(2 pi frac(f p_k))` over the first `dims` axes.
pub struct SineWave {
    /// Cycles per domain unit.
    pub frequency: f64,
    /// 2 or 3 axes.
    pub dims: usize,
}

impl SineWave {
    /// The value and gradient at `p`. The phase `f p_k` is reduced to
    /// `[0, 1)` exactly before the sine, so the wave keeps full precision
    /// far from the origin and repeats bit for bit every `1 / f` on
    /// dyadic grids; non-finite coordinates give 0.
    #[must_use]
    pub fn eval(&self, p: DVec3) -> (f64, DVec3) {
        if !p.is_finite() {
            return (0.0, DVec3::ZERO);
        }
        let n = self.dims;
        let (mut s, mut c) = ([0.0; 3], [0.0; 3]);
        for k in 0..n {
            let t = p[k] * self.frequency;
            let u = t - t.floor();
            (s[k], c[k]) = (TAU * u).sin_cos();
        }
        let v: f64 = s[..n].iter().product();
        let mut g = DVec3::ZERO;
        for k in 0..n {
            let others: f64 = (0..n).filter(|&j| j != k).map(|j| s[j]).product();
            g[k] = TAU * self.frequency * c[k] * others;
        }
        (v, g)
    }
}

impl PointFn for SineWave {
    fn eval(&self, p: DVec3) -> (f64, DVec3) {
        SineWave::eval(self, p)
    }
}

/// The distance metrics of `distance_to_point`.
pub const METRICS: &[&str] = &["euclidean", "euclidean_squared", "manhattan", "chebyshev"];

/// Distance from the first `dims` axes of a point to `centre`.
pub struct DistanceToPoint {
    /// The point distances are measured from.
    pub centre: DVec3,
    /// Index into [`METRICS`].
    pub metric: usize,
    /// 2 or 3 axes.
    pub dims: usize,
}

impl DistanceToPoint {
    /// The distance and its gradient at `p` (at the centre itself, and on
    /// the kinks of Manhattan and Chebyshev, the gradient is that of one
    /// side; 0 at the centre). Non-finite coordinates give a non-finite
    /// distance, as the metric says.
    #[must_use]
    pub fn eval(&self, p: DVec3) -> (f64, DVec3) {
        let mut d = p - self.centre;
        if self.dims == 2 {
            d.z = 0.0;
        }
        match self.metric {
            0 => {
                let l = d.length();
                (l, if l > 0.0 { d / l } else { DVec3::ZERO })
            }
            1 => (d.length_squared(), 2.0 * d),
            2 => (
                d.abs().element_sum(),
                DVec3::select(d.abs().cmpgt(DVec3::ZERO), d.signum(), DVec3::ZERO),
            ),
            _ => {
                let a = d.abs();
                let m = if a.x >= a.y && a.x >= a.z {
                    0
                } else if a.y >= a.z {
                    1
                } else {
                    2
                };
                let mut g = DVec3::ZERO;
                if a[m] > 0.0 {
                    g[m] = d[m].signum();
                }
                (a[m], g)
            }
        }
    }
}

impl PointFn for DistanceToPoint {
    fn eval(&self, p: DVec3) -> (f64, DVec3) {
        DistanceToPoint::eval(self, p)
    }
}

fn build_sine(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let pts = a.slot("domain")?;
    let frequency = a.num("frequency")?;
    if b.tiling() {
        let ext = b.periodic_extent(pts)?;
        for e in [ext.x, ext.y] {
            let cycles = frequency * e;
            if (cycles - cycles.round()).abs() > 1e-9 * cycles.max(1.0) {
                return Err(BuildError::NotTileable(format!(
                    "frequency {frequency} x domain extent {e} = {cycles} cycles is not a whole number; choose a frequency that makes it one"
                )));
            }
        }
    }
    let out = b.scalar();
    b.push(PointOp {
        f: SineWave {
            frequency,
            dims: a.int("dims") as usize,
        },
        pts,
        out,
    });
    Ok(out)
}

fn build_distance(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("a distance to a point is not periodic")?;
    let pts = a.slot("domain")?;
    let metric = METRICS
        .iter()
        .position(|m| *m == a.text("metric"))
        .unwrap_or(0);
    let out = b.scalar();
    b.push(PointOp {
        f: DistanceToPoint {
            centre: a.vec3("point"),
            metric,
            dims: a.int("dims") as usize,
        },
        pts,
        out,
    });
    Ok(out)
}

/// The basic generator node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "sine_wave",
        category: "pattern",
        summary: "product of sin(2 pi frequency p_k) over the axes (x, y; z with dims = 3), in [-1, 1] (FastNoise2's SineWave)",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::cnum("frequency", Range::closed(1e-6, 1e6), 1.0, "cycles per domain unit; --tileable needs whole cycles across the tile"),
            p::int("dims", 2, 3, 2, "2: sin(x) sin(y); 3: times sin(z)"),
        ],
        tiling: Tiling::Variant,
        build: build_sine,
    },
    NodeSpec {
        name: "distance_to_point",
        category: "pattern",
        summary: "distance from the domain point to `point` (domain units) in the chosen metric (FastNoise2's DistanceToPoint)",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::vec3("point", [0.0; 3], "the point distances are measured from"),
            p::choice("metric", METRICS, "euclidean", "euclidean, euclidean_squared, manhattan (|dx| + |dy|) or chebyshev (max |d|)"),
            p::int("dims", 2, 3, 2, "2 measures in (x, y); 3 includes z"),
        ],
        tiling: Tiling::Never,
        build: build_distance,
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ErrorKind, Graph, Options, Program};

    fn fd(f: &dyn PointFn, p: DVec3) {
        let (_, g) = f.eval(p);
        let h = 1e-6;
        for k in 0..3 {
            let e = DVec3::from_array(std::array::from_fn(|j| if j == k { h } else { 0.0 }));
            let n = (f.eval(p + e).0 - f.eval(p - e).0) / (2.0 * h);
            assert!(
                (n - g[k]).abs() < 1e-5 * (1.0 + n.abs()),
                "{p} axis {k}: {} vs {n}",
                g[k]
            );
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let pts = [
            DVec3::new(0.3, -0.7, 0.2),
            DVec3::new(-1.4, 2.1, -0.9),
            DVec3::new(5.05, 0.01, 1.7),
        ];
        for p in pts {
            for dims in [2, 3] {
                fd(
                    &SineWave {
                        frequency: 1.3,
                        dims,
                    },
                    p,
                );
                for metric in 0..METRICS.len() {
                    fd(
                        &DistanceToPoint {
                            centre: DVec3::new(0.5, 0.25, -0.5),
                            metric,
                            dims,
                        },
                        p,
                    );
                }
            }
        }
    }

    #[test]
    fn known_values() {
        let s = SineWave {
            frequency: 1.0,
            dims: 2,
        };
        assert!((s.eval(DVec3::new(0.25, 0.25, 9.0)).0 - 1.0).abs() < 1e-15);
        assert!((s.eval(DVec3::new(0.75, 0.25, 9.0)).0 + 1.0).abs() < 1e-15);
        assert_eq!(s.eval(DVec3::new(0.0, 0.3, 0.0)).0, 0.0);
        assert_eq!(s.eval(DVec3::new(f64::NAN, 0.3, 0.0)), (0.0, DVec3::ZERO));
        // Exact repetition, also far out.
        for x in [0.125, 1e9 + 0.125] {
            let a = s.eval(DVec3::new(x, 0.375, 0.0)).0;
            assert_eq!(
                a.to_bits(),
                s.eval(DVec3::new(x + 3.0, 0.375 - 2.0, 0.0)).0.to_bits()
            );
        }
        let d = |metric, dims| {
            DistanceToPoint {
                centre: DVec3::new(1.0, 1.0, 1.0),
                metric,
                dims,
            }
            .eval(DVec3::new(4.0, 5.0, -1.0))
            .0
        };
        assert_eq!(d(0, 2), 5.0);
        assert_eq!(d(1, 2), 25.0);
        assert_eq!(d(2, 2), 7.0);
        assert_eq!(d(3, 2), 4.0);
        assert_eq!(d(2, 3), 9.0);
        assert_eq!(d(0, 3), 29f64.sqrt());
        assert_eq!(
            DistanceToPoint {
                centre: DVec3::ZERO,
                metric: 0,
                dims: 3
            }
            .eval(DVec3::ZERO),
            (0.0, DVec3::ZERO)
        );
    }

    #[test]
    fn tiling_rules() {
        let src = |body: &str| format!("version = 1\noutput = \"n\"\n[nodes.n]\n{body}\n");
        let tile = Options {
            seed: proctex::Seed(0),
            tile: Some(glam::DVec2::new(2.0, 2.0)),
        };
        let compile =
            |s: &str| Program::compile(&Graph::parse("b.toml", s, &[]).unwrap(), None, tile);
        let e = compile(&src("type = \"distance_to_point\"")).err().unwrap();
        assert!(
            e.has(ErrorKind::NotTileable) && e.plain().contains("distance_to_point"),
            "{}",
            e.plain()
        );
        let e = compile(&src("type = \"sine_wave\"\nfrequency = 1.25"))
            .err()
            .unwrap();
        assert!(
            e.has(ErrorKind::NotTileable) && e.plain().contains("frequency"),
            "{}",
            e.plain()
        );
        let p = compile(&src("type = \"sine_wave\"\nfrequency = 1.5")).unwrap();
        let q: Vec<DVec3> = (0..64)
            .map(|i| DVec3::new(f64::from(i) / 32.0 + 1.0 / 64.0, 0.3125, 0.0))
            .collect();
        let sh: Vec<DVec3> = q.iter().map(|v| *v + DVec3::new(2.0, -2.0, 0.0)).collect();
        let (mut a, mut b) = (vec![0.0; 64], vec![0.0; 64]);
        p.points_scalar(&q, false, &mut a);
        p.points_scalar(&sh, false, &mut b);
        assert_eq!(a, b);
    }
}
