//! Derived maps: scalar maps computed from a height field, the companions of
//! `normal_map` in a material set (slope, curvature, ambient occlusion,
//! blur).
//!
//! **A function of position.** Every node here is a function of the domain
//! point in domain units, never of the bake's pixel grid: the neighbourhood
//! nodes evaluate their height input at offset points `p + d` (`radius` in
//! domain units, a fixed set of offsets), so a map is the same at any
//! resolution, at arbitrary points (renderer, Python) and in a `--window`
//! tile. The input is compiled as a program of its own
//! ([`Builder::input_field`]) and evaluated at the offset points with the
//! row's `z` (from the domain point) and time; a row and the same points
//! one at a time give the same bits. When the domain is the image's own
//! row, each offset is one shifted row of the input
//! ([`Program::rows_scalar_shifted`], the SIMD row kernels, the same bits
//! as its points); any other domain (warped, a finite-difference copy,
//! arbitrary points) goes through the point batch.
//!
//! **Tileable when the input is.** The input program keeps `--tileable`,
//! so the offset samples come from the periodic input and the map repeats
//! with it; the node's own `domain` must be periodic (as for every sampling
//! node).
//!
//! **Non-finite heights.** A NaN or infinite height sample counts as 0
//! (the convention of the lattice noises for non-finite points); slope
//! treats a non-finite gradient component as 0.
//!
//! **Gradients.** None of these ops has an analytic gradient: a downstream
//! `normal_map` gets central differences of the map (the compiler's
//! fallback), which works because the offset points follow the shifted
//! domain of each finite-difference copy.
//!
//! | node | taps per pixel | output range |
//! |---|---|---|
//! | `slope` | 1 gradient (analytic when the input supports it, else 5) | `magnitude` `[0, inf)`, `degrees` `[0, 90]`, `normalized` `[0, 1]` |
//! | `curvature` | 9 (centre + ring of 8) | `signed` `[-1, 1]`, `convex`/`concave` `[0, 1]` |
//! | `ambient_occlusion` | `1 + directions x steps` | `[0, 1]`, 1 = open |
//! | `blur` | `(2 taps + 1)^2` | within the input's range over the taps |

use crate::compile::{Args, Builder, Op, Program, Rows};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, ParamSpec, Tiling, ValueType};
use glam::{DVec2, DVec3, Vec3};
use proctex::Range;
use std::f64::consts::TAU;
use std::sync::Arc;

/// Samples of the domain row evaluated per call of the input program.
const BLOCK: usize = 64;

/// Combines the height samples at a node's offsets (`h[0]` at the point
/// itself, then one per offset) into the node's value.
trait Combine: Send + Sync + 'static {
    fn combine(&self, h: &[f32]) -> f32;
}

/// Evaluates `prog` at `p + offsets[k]` for every domain point `p` of the
/// row and combines each point's samples.
struct Neighbourhood<C> {
    prog: Arc<Program>,
    pts: usize,
    out: usize,
    /// `offsets[0]` is zero (the point itself).
    offsets: Vec<DVec2>,
    c: C,
}

/// Whether domain points `p` are the plain row `((x0 + i dx) + 0.0, y +
/// 0.0, p[0].z)` of `r` (the image coordinates, no base points), so that
/// shifted rows of the input give the same bits as its points.
fn plain_row(r: &Rows, p: &[DVec3]) -> bool {
    let y = (r.y + 0.0).to_bits();
    r.base.is_empty()
        && r.shift == DVec2::ZERO
        && p.iter().enumerate().all(|(i, q)| {
            q.x.to_bits() == ((r.x0 + i as f64 * r.dx) + 0.0).to_bits()
                && q.y.to_bits() == y
                && q.z.to_bits() == p[0].z.to_bits()
        })
}

impl<C: Combine> Neighbourhood<C> {
    /// The input as one shifted row per offset (the row kernels); the
    /// same bits as [`Neighbourhood::run_points`].
    fn run_rows(&self, r: &Rows, o: &mut [f32]) {
        let n = o.len();
        let k = self.offsets.len();
        let z = r.p[self.pts].first().map_or(0.0, |q| q.z);
        let mut rows = vec![0.0f32; n * k];
        self.prog
            .rows_scalar_shifted((r.x0, r.dx, r.y), z, r.time, &self.offsets, &mut rows);
        let mut h = vec![0.0f32; k];
        for (i, o) in o.iter_mut().enumerate() {
            for (t, v) in h.iter_mut().enumerate() {
                let x = rows[t * n + i];
                *v = if x.is_finite() { x } else { 0.0 };
            }
            *o = self.c.combine(&h);
        }
    }
}

impl<C: Combine> Op for Neighbourhood<C> {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        if plain_row(r, &r.p[self.pts]) {
            self.run_rows(r, &mut o);
            r.s[self.out] = o;
            return;
        }
        let n = self.offsets.len();
        let mut at = Vec::with_capacity(BLOCK * n);
        let mut h = vec![0.0f32; BLOCK * n];
        for (ps, os) in r.p[self.pts].chunks(BLOCK).zip(o.chunks_mut(BLOCK)) {
            at.clear();
            for q in ps {
                at.extend(
                    self.offsets
                        .iter()
                        .map(|d| DVec3::new(q.x + d.x, q.y + d.y, q.z)),
                );
            }
            let h = &mut h[..at.len()];
            self.prog.points_scalar_at(&at, r.time, h);
            for v in h.iter_mut() {
                if !v.is_finite() {
                    *v = 0.0;
                }
            }
            for (o, hk) in os.iter_mut().zip(h.chunks(n)) {
                *o = self.c.combine(hk);
            }
        }
        r.s[self.out] = o;
    }
}

/// The node's domain slot, which must be periodic under `--tileable`.
fn domain(b: &Builder, a: &Args) -> Result<usize, BuildError> {
    let pts = a.slot("domain")?;
    if b.tiling() {
        b.periodic_extent(pts)?;
    }
    Ok(pts)
}

/// The input program of `name` (a required input, so always present).
fn field(
    b: &mut Builder,
    a: &Args,
    name: &'static str,
    gradient: bool,
) -> Result<Arc<Program>, BuildError> {
    b.input_field(a, name, gradient)?
        .ok_or_else(|| BuildError::Invalid(format!("`{name}` must name a scalar node")).at(name))
}

fn push<C: Combine>(
    b: &mut Builder,
    a: &Args,
    input: &'static str,
    offsets: Vec<DVec2>,
    c: C,
) -> Result<usize, BuildError> {
    let pts = domain(b, a)?;
    let prog = field(b, a, input, false)?;
    let out = b.scalar();
    b.push(Neighbourhood {
        prog,
        pts,
        out,
        offsets,
        c,
    });
    Ok(out)
}

// ---------------------------------------------------------------- slope

/// What `slope` outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
enum SlopeMode {
    Magnitude,
    Degrees,
    Normalized,
}

/// `scale |grad h|` at each domain point, from the input's gradient
/// program, as a magnitude or an angle.
struct Slope {
    grad: Arc<Program>,
    pts: usize,
    out: usize,
    scale: f32,
    mode: SlopeMode,
}

impl Slope {
    fn value(&self, g: Vec3) -> f32 {
        let f = |v: f32| if v.is_finite() { v } else { 0.0 };
        let m = self.scale * f(g.x).hypot(f(g.y));
        match self.mode {
            SlopeMode::Magnitude => m,
            SlopeMode::Degrees => m.atan().to_degrees().min(90.0),
            SlopeMode::Normalized => (m.atan() / std::f32::consts::FRAC_PI_2).min(1.0),
        }
    }
}

impl Op for Slope {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let mut g = vec![Vec3::ZERO; o.len()];
        if plain_row(r, &r.p[self.pts]) {
            let z = r.p[self.pts].first().map_or(0.0, |q| q.z);
            self.grad.row_rgb_at((r.x0, r.dx, r.y), z, r.time, &mut g);
        } else {
            let at = r.p[self.pts].clone();
            self.grad.points_rgb_at(&at, r.time, &mut g);
        }
        for (o, g) in o.iter_mut().zip(&g) {
            *o = self.value(*g);
        }
        r.s[self.out] = o;
    }
}

fn build_slope(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let pts = domain(b, a)?;
    let grad = field(b, a, "height", true)?;
    let mode = match a.text("mode") {
        "degrees" => SlopeMode::Degrees,
        "normalized" => SlopeMode::Normalized,
        _ => SlopeMode::Magnitude,
    };
    let out = b.scalar();
    b.push(Slope {
        grad,
        pts,
        out,
        scale: a.num("scale")? as f32,
        mode,
    });
    Ok(out)
}

// ------------------------------------------------------------ curvature

/// Directions of the curvature ring.
const RING: usize = 8;

/// `strength x (h(p) - mean of the ring)`, clamped, by mode.
struct Curvature {
    strength: f32,
    mode: u8,
}

impl Combine for Curvature {
    fn combine(&self, h: &[f32]) -> f32 {
        let mean = h[1..].iter().map(|&v| f64::from(v)).sum::<f64>() / RING as f64;
        let s = (self.strength * (f64::from(h[0]) - mean) as f32).clamp(-1.0, 1.0);
        match self.mode {
            0 => s,
            1 => s.max(0.0),
            _ => (-s).max(0.0),
        }
    }
}

/// The point and `n` points on the circle of radius `r`, at angles
/// `2 pi k / n`.
fn ring(r: f64, n: usize) -> Vec<DVec2> {
    std::iter::once(DVec2::ZERO)
        .chain((0..n).map(|k| {
            let (s, c) = (TAU * k as f64 / n as f64).sin_cos();
            DVec2::new(r * c, r * s)
        }))
        .collect()
}

fn build_curvature(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let mode = match a.text("mode") {
        "convex" => 1,
        "concave" => 2,
        _ => 0,
    };
    let c = Curvature {
        strength: a.num("strength")? as f32,
        mode,
    };
    push(b, a, "height", ring(a.num("radius")?, RING), c)
}

// ----------------------------------------------------- ambient occlusion

/// Horizon-based occlusion: per direction, the highest elevation
/// `atan(scale (h_k - h_0) / t_k)` over the steps; `1 - strength x mean
/// sin(elevation)`, clamped to `[0, 1]`.
struct Occlusion {
    dirs: usize,
    steps: usize,
    /// `scale / t_k` per step.
    rise: Vec<f32>,
    strength: f32,
}

impl Combine for Occlusion {
    fn combine(&self, h: &[f32]) -> f32 {
        let h0 = h[0];
        let mut occ = 0.0f32;
        for d in h[1..].chunks(self.steps) {
            let m = d
                .iter()
                .zip(&self.rise)
                .map(|(&hk, &k)| (hk - h0) * k)
                .fold(0.0f32, f32::max);
            // sin(atan(m)) without the trigonometry.
            occ += m / (1.0 + m * m).sqrt();
        }
        (1.0 - self.strength * occ / self.dirs as f32).clamp(0.0, 1.0)
    }
}

fn build_ao(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let radius = a.num("radius")?;
    let dirs = usize::try_from(a.int("directions")).unwrap_or(1).max(1);
    let steps = usize::try_from(a.int("steps")).unwrap_or(1).max(1);
    let scale = a.num("scale")?;
    let t = |k: usize| radius * (k + 1) as f64 / steps as f64;
    let mut offsets = vec![DVec2::ZERO];
    for j in 0..dirs {
        // Half a step off the axes, so 4 directions are the diagonals.
        let (s, c) = (TAU * (j as f64 + 0.5) / dirs as f64).sin_cos();
        offsets.extend((0..steps).map(|k| DVec2::new(c, s) * t(k)));
    }
    let c = Occlusion {
        dirs,
        steps,
        rise: (0..steps).map(|k| (scale / t(k)) as f32).collect(),
        strength: a.num("strength")? as f32,
    };
    push(b, a, "height", offsets, c)
}

// ----------------------------------------------------------------- blur

/// `h_0 + sum w_ij (h_ij - h_0)` with normalised Gaussian weights: a
/// constant input stays exactly constant.
struct Blur {
    w: Vec<f64>,
}

impl Combine for Blur {
    fn combine(&self, h: &[f32]) -> f32 {
        let h0 = f64::from(h[0]);
        let s: f64 = h[1..]
            .iter()
            .zip(&self.w)
            .map(|(&v, &w)| w * (f64::from(v) - h0))
            .sum();
        (h0 + s) as f32
    }
}

/// The 1D weights of `2k + 1` taps at `i * 3 sigma / k`, summing to 1.
fn gauss(k: usize) -> Vec<f64> {
    let w: Vec<f64> = (-(k as i64)..=k as i64)
        .map(|i| {
            let x = 3.0 * i as f64 / k as f64;
            (-0.5 * x * x).exp()
        })
        .collect();
    let sum: f64 = w.iter().sum();
    w.iter().map(|v| v / sum).collect()
}

fn build_blur(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let sigma = a.num("radius")?;
    let k = usize::try_from(a.int("taps")).unwrap_or(1).max(1);
    let w1 = gauss(k);
    let step = 3.0 * sigma / k as f64;
    let mut offsets = vec![DVec2::ZERO];
    let mut w = Vec::new();
    for (j, wj) in w1.iter().enumerate() {
        for (i, wi) in w1.iter().enumerate() {
            let o = DVec2::new(i as f64 - k as f64, j as f64 - k as f64) * step;
            offsets.push(o);
            w.push(wi * wj);
        }
    }
    push(b, a, "input", offsets, Blur { w })
}

// ---------------------------------------------------------------- specs

const HEIGHT: ParamSpec = p::input(
    "height",
    ValueType::Scalar,
    "the height field (a scalar node), evaluated at offset points",
);

const DOMAIN: ParamSpec = ParamSpec {
    doc: "the points where the map is evaluated (the height is read around them); default: the image coordinates",
    ..p::DOMAIN
};

/// `radius` and similar lengths: positive domain units.
const LENGTH: Range = Range::open_closed(0.0, 1e6);

const SCALE: ParamSpec = p::cnum(
    "scale",
    Range::closed(0.0, 1e9),
    0.1,
    "domain units per unit of height: the rise of h = 1 (0.1: a height range of 1 is a tenth of a domain unit tall)",
);

/// The derived-map node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "slope",
        category: "derived",
        summary: "steepness of a height field, scale |grad h|, as a magnitude or an angle (analytic gradient where the height supports it)",
        output: ValueType::Scalar,
        params: &[
            HEIGHT,
            DOMAIN,
            SCALE,
            p::choice(
                "mode",
                &["magnitude", "degrees", "normalized"],
                "normalized",
                "magnitude: scale |grad h| (rise over run, >= 0); degrees: its angle atan(...) in [0, 90]; normalized: the angle / 90 degrees, in [0, 1]",
            ),
        ],
        tiling: Tiling::Transparent,
        build: build_slope,
    },
    NodeSpec {
        name: "curvature",
        category: "derived",
        summary: "convexity of a height field: strength x (h - mean of h on a ring of radius r), i.e. -r^2/4 x its Laplacian at radius r",
        output: ValueType::Scalar,
        params: &[
            HEIGHT,
            DOMAIN,
            p::cnum("radius", LENGTH, 0.01, "ring radius in domain units: the feature size that is measured (a few pixels, e.g. 0.01 for 512 px over 1 unit)"),
            p::cnum("strength", Range::closed(0.0, 1e9), 10.0, "multiplies the height difference before clamping (10: a bump 0.1 above its ring is 1)"),
            p::choice(
                "mode",
                &["signed", "convex", "concave"],
                "signed",
                "signed: in [-1, 1], > 0 on ridges and peaks, < 0 in creases and pits; convex: max(signed, 0); concave: max(-signed, 0), both in [0, 1]",
            ),
        ],
        tiling: Tiling::Transparent,
        build: build_curvature,
    },
    NodeSpec {
        name: "ambient_occlusion",
        category: "derived",
        summary: "horizon-based ambient occlusion of a height field, in [0, 1] (1: open, 0: occluded)",
        output: ValueType::Scalar,
        params: &[
            HEIGHT,
            DOMAIN,
            p::cnum("radius", LENGTH, 0.05, "how far the horizon is searched, in domain units"),
            p::int("directions", 1, 64, 8, "directions searched (evenly spaced, half a step off the axes)"),
            p::int("steps", 1, 64, 8, "samples per direction, evenly spaced up to `radius`"),
            SCALE,
            p::cnum("strength", Range::closed(0.0, 1e6), 1.0, "multiplies the occlusion (1 - strength x mean sin(horizon angle)), clamped to [0, 1]"),
        ],
        tiling: Tiling::Transparent,
        build: build_ao,
    },
    NodeSpec {
        name: "blur",
        category: "derived",
        summary: "Gaussian blur of a scalar: std-dev `radius` in domain units over a (2 taps + 1)^2 grid out to 3 std-devs; wraps under --tileable",
        output: ValueType::Scalar,
        params: &[
            p::input("input", ValueType::Scalar, "the scalar node to blur"),
            DOMAIN,
            p::cnum("radius", LENGTH, 0.01, "the Gaussian's standard deviation in domain units"),
            p::int("taps", 1, 16, 4, "grid taps on each side of the centre ((2 taps + 1)^2 samples; 4: spacing 0.75 std-dev)"),
        ],
        tiling: Tiling::Transparent,
        build: build_blur,
    },
];

/// Samples a derived node evaluates its input at per pixel, for the cost
/// estimate ([`crate::cost`]); `get` reads an integer parameter.
pub(crate) fn taps(name: &str, get: impl Fn(&str) -> f64) -> Option<f64> {
    Some(match name {
        // An analytic gradient costs about two values.
        "slope" => 2.0,
        "curvature" => 1.0 + RING as f64,
        "ambient_occlusion" => 1.0 + get("directions") * get("steps"),
        "blur" => {
            let n = 2.0 * get("taps") + 1.0;
            n * n
        }
        _ => return None,
    })
}

#[cfg(test)]
mod tests;
