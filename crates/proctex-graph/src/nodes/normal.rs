//! Normal maps: a height field turned into a tangent-space normal map
//! (lecture 7: the bump map's modified normal, for a flat surface).
//!
//! `n = normalize(-strength * dh/dx, s_y * strength * dh/dy, 1)` encoded as
//! `0.5 * n + 0.5` ([`proctex::bump::encode_normal_rgb`], beside its
//! decoder), where x runs right and y runs down the image in domain
//! units. OpenGL maps (+Y up) have `s_y = +1`; DirectX maps (-Y) have
//! `s_y = -1`. The gradient is analytic when every node under the height
//! supports it, else a central difference with step
//! [`proctex::field::FD_STEP`]. The output is data: written linearly, not as
//! sRGB.

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, Tiling, ValueType};
use proctex::bump::encode_normal_rgb;
use proctex::Range;

struct NormalMap {
    h: usize,
    out: usize,
    strength: f32,
    green_up: bool,
}

impl Op for NormalMap {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        for (v, g) in o.iter_mut().zip(&r.sg[self.h]) {
            *v = encode_normal_rgb(*g, self.strength, self.green_up);
        }
        r.c[self.out] = o;
    }
}

fn build(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let (h, _analytic) = b.gradient_of(a, "height")?;
    let strength = a.num("strength")? as f32;
    let green_up = a.text("convention") == "opengl";
    let out = b.color();
    b.push(NormalMap {
        h,
        out,
        strength,
        green_up,
    });
    Ok(out)
}

/// The normal-map node type.
pub const SPECS: &[NodeSpec] = &[NodeSpec {
    name: "normal_map",
    category: "output",
    summary: "tangent-space normal map of a height field (linear data, not sRGB)",
    output: ValueType::Color,
    params: &[
        p::num_req("height", "the height field (a scalar node)"),
        p::cnum(
            "strength",
            Range::closed(0.0, 1e6),
            1.0,
            "bump strength: multiplies the slope dh/dx in domain units",
        ),
        p::choice(
            "convention",
            &["opengl", "directx"],
            "opengl",
            "green channel up (+Y, OpenGL) or down (-Y, DirectX)",
        ),
    ],
    tiling: Tiling::Transparent,
    build,
}];
