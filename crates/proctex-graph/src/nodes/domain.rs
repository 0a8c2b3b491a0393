//! Domain nodes: the points other nodes sample (pbrt's "mapping" stage).
//! `translate`, `scale`, `rotate` and `matrix` transform points; `warp`
//! displaces them by scalar fields (domain warping); `coordinate` reads one
//! axis as a scalar. Destination-from-source: each node's output point is
//! `transform(input point)`.

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use glam::{DMat3, DVec2, DVec3, Vec2};
use proctex::Range;

/// `p' = m p + t` over a point slot, with Jacobian `m J`.
pub struct Affine {
    /// Input points.
    pub input: usize,
    /// Output points.
    pub out: usize,
    /// Linear part.
    pub m: DMat3,
    /// Translation.
    pub t: DVec3,
}

impl Op for Affine {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_p(self.out);
        for (q, p) in o.iter_mut().zip(&r.p[self.input]) {
            *q = self.m * *p + self.t;
        }
        r.p[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
        let mut o = r.take_pj(self.out);
        for (q, j) in o.iter_mut().zip(&r.pj[self.input]) {
            *q = [self.m * j[0], self.m * j[1]];
        }
        r.pj[self.out] = o;
    }
    fn analytic(&self) -> bool {
        true
    }
}

/// `p' = p + amount * (x, y, z)` with `x, y, z` scalar slots.
pub struct Warp {
    /// Input points.
    pub input: usize,
    /// Output points.
    pub out: usize,
    /// Displacement slots.
    pub d: [usize; 3],
    /// Displacement scale.
    pub amount: f64,
}

impl Op for Warp {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_p(self.out);
        let [a, b, c] = self.d.map(|k| &r.s[k]);
        for (i, (q, p)) in o.iter_mut().zip(&r.p[self.input]).enumerate() {
            *q = *p + self.amount * DVec3::new(f64::from(a[i]), f64::from(b[i]), f64::from(c[i]));
        }
        r.p[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
        let mut o = r.take_pj(self.out);
        let [a, b, c] = self.d.map(|k| &r.sg[k]);
        for (i, (q, j)) in o.iter_mut().zip(&r.pj[self.input]).enumerate() {
            let dx = DVec3::new(f64::from(a[i].x), f64::from(b[i].x), f64::from(c[i].x));
            let dy = DVec3::new(f64::from(a[i].y), f64::from(b[i].y), f64::from(c[i].y));
            *q = [j[0] + self.amount * dx, j[1] + self.amount * dy];
        }
        r.pj[self.out] = o;
    }
    fn analytic(&self) -> bool {
        true
    }
}

/// One coordinate of a point slot as a scalar.
pub struct Coordinate {
    /// Input points.
    pub input: usize,
    /// Output scalar.
    pub out: usize,
    /// Axis 0, 1, 2.
    pub axis: usize,
}

impl Op for Coordinate {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        for (v, p) in o.iter_mut().zip(&r.p[self.input]) {
            *v = p[self.axis] as f32;
        }
        r.s[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
        let mut o = r.take_sg(self.out);
        for (g, j) in o.iter_mut().zip(&r.pj[self.input]) {
            *g = Vec2::new(j[0][self.axis] as f32, j[1][self.axis] as f32);
        }
        r.sg[self.out] = o;
    }
    fn analytic(&self) -> bool {
        true
    }
}

const IN: ParamSpec = ParamSpec {
    name: "input",
    kind: ParamKind::Input(ValueType::Points),
    default: DefaultValue::Coordinates,
    doc: "the points to transform; default: the image coordinates",
};

fn affine(
    b: &mut Builder,
    a: &Args,
    m: DMat3,
    t: DVec3,
    extent: Option<DVec2>,
) -> Result<usize, BuildError> {
    let input = a.slot("input")?;
    let out = b.points(extent);
    b.push(Affine { input, out, m, t });
    Ok(out)
}

fn build_translate(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let e = b.extent(a.slot("input")?);
    affine(b, a, DMat3::IDENTITY, a.vec3("offset"), e)
}

fn build_scale(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let s = a.vec3("axes") * a.num("factor")?;
    let e = b.extent(a.slot("input")?).map(|e| e * s.truncate().abs());
    if b.tiling() && (s.x == 0.0 || s.y == 0.0) {
        return Err(BuildError::NotTileable(
            "a zero scale on x or y cannot tile".into(),
        ));
    }
    affine(b, a, DMat3::from_diagonal(s), DVec3::ZERO, e)
}

fn build_rotate(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let deg = a.num("degrees")?;
    let axis = a.vec3("axis");
    if axis.length_squared() < 1e-24 {
        return Err(BuildError::Invalid(
            "`axis` must not be the zero vector".into(),
        ));
    }
    let axis = axis.normalize();
    let m = DMat3::from_axis_angle(axis, deg.to_radians());
    let input = a.slot("input")?;
    // Quarter turns about z keep a periodic domain periodic (axes swap).
    let quarter =
        (deg / 90.0 - (deg / 90.0).round()).abs() < 1e-9 && (axis - DVec3::Z).length() < 1e-12;
    let extent = match b.extent(input) {
        Some(e) if quarter => Some(if (deg / 90.0).round() as i64 % 2 == 0 {
            e
        } else {
            DVec2::new(e.y, e.x)
        }),
        _ => {
            if b.tiling() {
                return Err(BuildError::NotTileable(
                    "only quarter turns about z keep a periodic domain periodic".into(),
                ));
            }
            None
        }
    };
    // Snap quarter-turn matrices to exact integers so periodicity is exact.
    let m = if quarter {
        DMat3::from_cols(m.x_axis.round(), m.y_axis.round(), m.z_axis.round())
    } else {
        m
    };
    affine(b, a, m, DVec3::ZERO, extent)
}

fn build_matrix(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("a general matrix does not keep the domain periodic")?;
    let m = a.mat3("rows");
    let m = DMat3::from_cols_array(&m).transpose();
    affine(b, a, m, a.vec3("offset"), None)
}

fn build_warp(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let input = a.slot("input")?;
    let d = [a.slot("x")?, a.slot("y")?, a.slot("z")?];
    let e = b.extent(input);
    let out = b.points(e);
    b.push(Warp {
        input,
        out,
        d,
        amount: a.num("amount")?,
    });
    Ok(out)
}

fn build_coordinate(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("a coordinate ramp is not periodic")?;
    let input = a.slot("domain")?;
    let axis = match a.text("axis") {
        "x" => 0,
        "y" => 1,
        _ => 2,
    };
    let out = b.scalar();
    b.push(Coordinate { input, out, axis });
    Ok(out)
}

/// The domain node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "translate",
        category: "domain",
        summary: "points moved by a constant offset: p + offset",
        output: ValueType::Points,
        params: &[IN, p::vec3("offset", [0.0; 3], "the displacement [x, y, z] in domain units")],
        tiling: Tiling::Transparent,
        build: build_translate,
    },
    NodeSpec {
        name: "scale",
        category: "domain",
        summary: "points multiplied per axis: p * factor * axes (a larger factor shows more detail)",
        output: ValueType::Points,
        params: &[
            IN,
            p::cnum("factor", Range::closed(-1e9, 1e9), 1.0, "uniform factor"),
            p::vec3("axes", [1.0; 3], "per-axis factors [x, y, z], multiplied by `factor`"),
        ],
        tiling: Tiling::Transparent,
        build: build_scale,
    },
    NodeSpec {
        name: "rotate",
        category: "domain",
        summary: "points rotated by `degrees` about `axis` (right-handed); only quarter turns about z can tile",
        output: ValueType::Points,
        params: &[
            IN,
            p::cnum("degrees", Range::closed(-1e6, 1e6), 0.0, "rotation angle in degrees"),
            p::vec3("axis", [0.0, 0.0, 1.0], "rotation axis (normalised; z rotates the image plane)"),
        ],
        tiling: Tiling::Never,
        build: build_rotate,
    },
    NodeSpec {
        name: "matrix",
        category: "domain",
        summary: "points transformed by a 3x3 matrix and an offset: M p + offset",
        output: ValueType::Points,
        params: &[
            IN,
            ParamSpec { name: "rows", kind: ParamKind::Mat3, default: DefaultValue::Required, doc: "the matrix, 9 numbers row by row" },
            p::vec3("offset", [0.0; 3], "translation added after the matrix"),
        ],
        tiling: Tiling::Never,
        build: build_matrix,
    },
    NodeSpec {
        name: "warp",
        category: "domain",
        summary: "domain warp: points displaced by scalar fields, p + amount * (x, y, z)",
        output: ValueType::Points,
        params: &[
            IN,
            p::num("x", Range::closed(-1e9, 1e9), 0.0, "x displacement (usually a noise node)"),
            p::num("y", Range::closed(-1e9, 1e9), 0.0, "y displacement (use another seed than x)"),
            p::num("z", Range::closed(-1e9, 1e9), 0.0, "z displacement"),
            p::cnum("amount", Range::closed(-1e9, 1e9), 1.0, "displacement scale in domain units"),
        ],
        tiling: Tiling::Transparent,
        build: build_warp,
    },
    NodeSpec {
        name: "coordinate",
        category: "domain",
        summary: "one coordinate of the points as a scalar (a linear ramp across the image)",
        output: ValueType::Scalar,
        params: &[p::DOMAIN, p::choice("axis", &["x", "y", "z"], "x", "which coordinate")],
        tiling: Tiling::Never,
        build: build_coordinate,
    },
];
