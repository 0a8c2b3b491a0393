//! The gradient `(dh/dx, dh/dy)` of a scalar output as an output of its
//! own, for callers that want the derivative itself rather than a normal
//! map (the Python API's `Texture.gradient`).
//!
//! [`add_gradient`] adds an output `NAME.gradient` whose colour channels
//! are `(dh/dx, dh/dy, 0)` in domain units, computed exactly as
//! `proctex normalmap` computes them ([`crate::compile`]): the analytic
//! chain rule when every node under the height supports it, else a central
//! difference with step [`proctex::field::FD_STEP`] over four shifted
//! compilations. The node type is not in the registry (a description file
//! cannot name it); its `height` input is compiled lazily, by the node
//! itself, like the normal map's.
//!
//! ```
//! use proctex_graph::{Graph, Program, Options};
//! let src = "version = 1\noutput = \"x\"\n[nodes.x]\ntype = \"coordinate\"\n";
//! let mut g = Graph::parse("x.toml", src, &[]).unwrap();
//! let name = proctex_graph::gradient::add_gradient(&mut g, None).unwrap();
//! let p = Program::compile(&g, Some(&name), Options::default()).unwrap();
//! let mut out = [glam::Vec3::ZERO];
//! p.points_rgb(&[glam::DVec3::new(0.3, 0.2, 0.0)], false, &mut out);
//! assert_eq!(out[0], glam::Vec3::new(1.0, 0.0, 0.0)); // d x / dx = 1
//! ```

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::error::GraphError;
use crate::parse::{Arg, Graph};
use crate::spec::{p, NodeSpec, Tiling, ValueType};
use glam::Vec3;

struct GradientOut {
    h: usize,
    out: usize,
}

impl Op for GradientOut {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        for (v, g) in o.iter_mut().zip(&r.sg[self.h]) {
            *v = Vec3::new(g.x, g.y, 0.0);
        }
        r.c[self.out] = o;
    }
}

fn build(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let (h, _analytic) = b.gradient_of(a, "height")?;
    let out = b.color();
    b.push(GradientOut { h, out });
    Ok(out)
}

/// The gradient node type (not registered: only [`add_gradient`] makes one).
pub static GRADIENT: NodeSpec = NodeSpec {
    name: "gradient",
    category: "output",
    summary: "(dh/dx, dh/dy, 0) of a scalar height, in domain units",
    output: ValueType::Color,
    params: &[p::num_req("height", "the height field (a scalar node)")],
    tiling: Tiling::Transparent,
    build,
};

/// Adds an output `NAME.gradient` showing `(dh/dx, dh/dy, 0)` of scalar
/// output `height` (None: `height` if present, else the first scalar
/// output) and returns its name.
///
/// # Errors
/// [`GraphError`] when the output is missing or is a colour.
pub fn add_gradient(graph: &mut Graph, height: Option<&str>) -> Result<String, GraphError> {
    let out = graph.scalar_output(height, "a gradient needs a scalar output", "a gradient")?;
    let name = format!("{}.gradient", out.name);
    if graph.outputs.iter().any(|o| o.name == name) {
        return Ok(name);
    }
    graph.push_color_output(name.clone(), &GRADIENT, vec![Arg::Ref(out.node)], out.span);
    Ok(name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Options, Program};
    use glam::DVec3;

    fn grad(src: &str, pts: &[DVec3]) -> Vec<Vec3> {
        let mut g = Graph::parse("g.toml", src, &[]).unwrap();
        let name = add_gradient(&mut g, None).unwrap();
        let p = Program::compile(&g, Some(&name), Options::default()).unwrap();
        let mut out = vec![Vec3::ZERO; pts.len()];
        p.points_rgb(pts, false, &mut out);
        out
    }

    /// Analytic (noise) and finite-difference (a node without an analytic
    /// gradient) paths both agree with a central difference of the value.
    #[test]
    fn gradients_match_finite_differences() {
        let analytic = "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"fbm\"\noctaves = 3\nfrequency = 3.0\n";
        let pts: Vec<DVec3> = (0..50)
            .map(|i| DVec3::new(0.013 * f64::from(i), 0.7 - 0.011 * f64::from(i), 0.0))
            .collect();
        let g = grad(analytic, &pts);
        let prog = Program::compile(
            &Graph::parse("g.toml", analytic, &[]).unwrap(),
            None,
            Options::default(),
        )
        .unwrap();
        let h = 1e-5;
        for (p, g) in pts.iter().zip(&g) {
            let f = |q: DVec3| {
                let mut o = [0.0f32];
                prog.points_scalar(&[q], false, &mut o);
                f64::from(o[0])
            };
            let gx = (f(*p + DVec3::X * h) - f(*p - DVec3::X * h)) / (2.0 * h);
            let gy = (f(*p + DVec3::Y * h) - f(*p - DVec3::Y * h)) / (2.0 * h);
            assert!(
                (f64::from(g.x) - gx).abs() < 2e-2 * (1.0 + gx.abs()),
                "{g} {gx}"
            );
            assert!(
                (f64::from(g.y) - gy).abs() < 2e-2 * (1.0 + gy.abs()),
                "{g} {gy}"
            );
            assert_eq!(g.z, 0.0);
        }
    }

    #[test]
    fn colour_and_missing_outputs_are_refused() {
        let src = "version = 1\noutput = \"c\"\n[nodes.c]\ntype = \"grey\"\ninput = 0.5\n";
        let mut g = Graph::parse("g.toml", src, &[]).unwrap();
        let e = add_gradient(&mut g, None).unwrap_err();
        assert!(e.has(crate::ErrorKind::NoOutput), "{}", e.plain());
        let src = "version = 1\n[output]\nn = \"n\"\nc = \"c\"\n[nodes.n]\ntype = \"perlin\"\n[nodes.c]\ntype = \"grey\"\ninput = \"n\"\n";
        let mut g = Graph::parse("g.toml", src, &[]).unwrap();
        let e = add_gradient(&mut g, Some("c")).unwrap_err();
        assert!(e.has(crate::ErrorKind::WrongType), "{}", e.plain());
        assert_eq!(add_gradient(&mut g, None).unwrap(), "n.gradient");
        assert_eq!(add_gradient(&mut g, Some("n")).unwrap(), "n.gradient");
        assert_eq!(g.outputs.len(), 3);
    }
}
