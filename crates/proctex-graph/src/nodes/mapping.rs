//! Inverse-mapping nodes (lecture 2): turn 3D points into texture
//! coordinates `(u, v, 0)` with [`proctex::mapping`], so a 2D texture
//! (an `image`, a table, any 2D noise) sampled at the result becomes a 3D
//! field that can be used on solids.
//!
//! Each node reads its `input` points in texture space (put `translate`,
//! `scale`, `rotate` or `matrix` nodes before it for a `texture_from_world`
//! transform) and outputs `(u, v, 0)`: `planar_map` projects on a plane,
//! `cylindrical_map` takes the angle around and the height along the z axis,
//! `spherical_map` longitude and latitude around the origin, `box_map` one planar
//! projection per face of the cube `[-1, 1]^3` (the face of the point's
//! dominant axis: there is no surface normal in a field). Gradients flow
//! analytically (the mappings' `du/dp`, `dv/dp`), except across the seams
//! where `u` jumps. Not periodic: `--tileable` fails on these nodes.

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use glam::{DVec2, DVec3};
use proctex::mapping::{BoxMapping, Cylindrical, Mapping, Planar, Spherical};

/// `(u, v, 0)` of a mapping over a point slot.
struct MapOp {
    map: Box<dyn Mapping>,
    input: usize,
    out: usize,
}

impl Op for MapOp {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_p(self.out);
        for (q, p) in o.iter_mut().zip(&r.p[self.input]) {
            *q = self.map.map(*p, DVec3::ZERO).uv.extend(0.0);
        }
        r.p[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        let mut o = r.take_p(self.out);
        let mut oj = r.take_pj(self.out);
        for (i, (q, p)) in o.iter_mut().zip(&r.p[self.input]).enumerate() {
            let tc = self.map.map(*p, DVec3::ZERO);
            *q = tc.uv.extend(0.0);
            let j = r.pj[self.input][i];
            let d = |jk: DVec3| DVec3::new(tc.du_dp.dot(jk), tc.dv_dp.dot(jk), 0.0);
            oj[i] = [d(j[0]), d(j[1])];
        }
        r.p[self.out] = o;
        r.pj[self.out] = oj;
    }
    fn analytic(&self) -> bool {
        true
    }
}

const IN: ParamSpec = ParamSpec {
    name: "input",
    kind: ParamKind::Input(ValueType::Points),
    default: DefaultValue::Coordinates,
    doc: "the 3D points to map (texture space); default: the image coordinates (x, y, z)",
};

fn push(b: &mut Builder, a: &Args, map: Box<dyn Mapping>) -> Result<usize, BuildError> {
    b.not_tileable("an inverse mapping is not periodic in the image")?;
    let input = a.slot("input")?;
    let out = b.points(None);
    b.push(MapOp { map, input, out });
    Ok(out)
}

fn build_planar(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let o = a.vec3("offset");
    let m = Planar::new(a.vec3("s"), a.vec3("t")).with_offset(DVec2::new(o.x, o.y));
    push(b, a, Box::new(m))
}

fn build_cylindrical(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    push(b, a, Box::new(Cylindrical::new()))
}

fn build_spherical(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    push(b, a, Box::new(Spherical::new()))
}

fn build_box(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    push(b, a, Box::new(BoxMapping::new()))
}

/// The mapping node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "planar_map",
        category: "mapping",
        summary: "planar inverse mapping: (u, v, 0) = (s . p + offset.x, t . p + offset.y, 0)",
        output: ValueType::Points,
        params: &[
            IN,
            p::vec3("s", [1.0, 0.0, 0.0], "u direction: u grows by |s| per unit along s"),
            p::vec3("t", [0.0, 1.0, 0.0], "v direction"),
            p::vec3("offset", [0.0; 3], "added to (u, v) (the z component is ignored)"),
        ],
        tiling: Tiling::Never,
        build: build_planar,
    },
    NodeSpec {
        name: "cylindrical_map",
        category: "mapping",
        summary: "cylindrical inverse mapping around the z axis: u = angle / 2 pi in [0, 1), v = (1 - z) / 2 (v = 0 at the top z = 1 of the unit cylinder)",
        output: ValueType::Points,
        params: &[IN],
        tiling: Tiling::Never,
        build: build_cylindrical,
    },
    NodeSpec {
        name: "spherical_map",
        category: "mapping",
        summary: "spherical inverse mapping around the origin: u = longitude / 2 pi in [0, 1), v = colatitude / pi in [0, 1] (v = 0 at the +z pole)",
        output: ValueType::Points,
        params: &[IN],
        tiling: Tiling::Never,
        build: build_spherical,
    },
    NodeSpec {
        name: "box_map",
        category: "mapping",
        summary: "box (cube) inverse mapping: the cube [-1, 1]^3, one planar projection per face (the point's dominant axis), each face showing [0, 1]^2",
        output: ValueType::Points,
        params: &[IN],
        tiling: Tiling::Never,
        build: build_box,
    },
];
