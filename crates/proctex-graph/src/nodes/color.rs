//! Colour nodes: combine/split channels, luminance, grey, colour mix.
//! Colours are linear RGB; PNG output converts to sRGB.

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use glam::Vec3;
use proctex::color::srgb_to_linear;
use proctex::Range;

pub use proctex::color::luminance;

struct Rgb {
    ch: [usize; 3],
    out: usize,
}

impl Op for Rgb {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        let [a, b, c] = self.ch.map(|k| &r.s[k]);
        for (i, v) in o.iter_mut().enumerate() {
            *v = Vec3::new(a[i], b[i], c[i]);
        }
        r.c[self.out] = o;
    }
}

struct Grey {
    input: usize,
    scale: usize,
    offset: usize,
    out: usize,
    srgb: bool,
}

impl Op for Grey {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        let (x, s, f) = (&r.s[self.input], &r.s[self.scale], &r.s[self.offset]);
        for (i, v) in o.iter_mut().enumerate() {
            let level = x[i] * s[i] + f[i];
            *v = Vec3::splat(if self.srgb {
                srgb_to_linear(level)
            } else {
                level
            });
        }
        r.c[self.out] = o;
    }
}

struct Channel {
    input: usize,
    out: usize,
    /// 0..=2 for r, g, b; 3 for luminance.
    which: usize,
}

impl Op for Channel {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        for (v, c) in o.iter_mut().zip(&r.c[self.input]) {
            *v = if self.which < 3 {
                c[self.which]
            } else {
                luminance(*c)
            };
        }
        r.s[self.out] = o;
    }
}

struct ColorMix {
    a: usize,
    b: usize,
    t: usize,
    out: usize,
}

impl Op for ColorMix {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        let (a, b, t) = (&r.c[self.a], &r.c[self.b], &r.s[self.t]);
        for (i, v) in o.iter_mut().enumerate() {
            *v = a[i] + (b[i] - a[i]) * t[i];
        }
        r.c[self.out] = o;
    }
}

const COLOR_IN: ParamSpec = ParamSpec {
    name: "input",
    kind: ParamKind::Input(ValueType::Color),
    default: DefaultValue::Required,
    doc: "the colour node",
};

fn build_rgb(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let ch = [a.slot("r")?, a.slot("g")?, a.slot("b")?];
    let out = b.color();
    b.push(Rgb { ch, out });
    Ok(out)
}

fn build_grey(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let (input, scale, offset) = (a.slot("input")?, a.slot("scale")?, a.slot("offset")?);
    let out = b.color();
    let srgb = a.text("space") == "srgb";
    b.push(Grey {
        input,
        scale,
        offset,
        out,
        srgb,
    });
    Ok(out)
}

fn build_channel(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let which = match a.text("channel") {
        "r" => 0,
        "g" => 1,
        _ => 2,
    };
    let input = a.slot("input")?;
    let out = b.scalar();
    b.push(Channel { input, out, which });
    Ok(out)
}

fn build_luminance(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let input = a.slot("input")?;
    let out = b.scalar();
    b.push(Channel {
        input,
        out,
        which: 3,
    });
    Ok(out)
}

fn build_color_mix(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let (x, y, t) = (a.slot("a")?, a.slot("b")?, a.slot("t")?);
    let out = b.color();
    b.push(ColorMix { a: x, b: y, t, out });
    Ok(out)
}

/// The colour node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "rgb",
        category: "color",
        summary: "a colour from three scalars (linear r, g, b); constants give a flat colour",
        output: ValueType::Color,
        params: &[
            p::num("r", Range::closed(-1e6, 1e6), 0.0, "red (linear, nominally [0, 1])"),
            p::num("g", Range::closed(-1e6, 1e6), 0.0, "green"),
            p::num("b", Range::closed(-1e6, 1e6), 0.0, "blue"),
        ],
        tiling: Tiling::Transparent,
        build: build_rgb,
    },
    NodeSpec {
        name: "grey",
        category: "color",
        summary:
            "a scalar shown as grey: rgb = input * scale + offset (0.5, 0.5 maps [-1, 1] to [0, 1])",
        output: ValueType::Color,
        params: &[
            p::num_req("input", "the scalar"),
            p::num("scale", Range::closed(-1e6, 1e6), 1.0, "multiplier"),
            p::num("offset", Range::closed(-1e6, 1e6), 0.0, "added after scaling"),
            p::choice(
                "space",
                &["linear", "srgb"],
                "linear",
                "linear: the level is linear light; srgb: the level is the displayed (sRGB-encoded) grey, clamped to [0, 1]",
            ),
        ],
        tiling: Tiling::Transparent,
        build: build_grey,
    },
    NodeSpec {
        name: "channel",
        category: "color",
        summary: "one channel of a colour as a scalar",
        output: ValueType::Scalar,
        params: &[
            COLOR_IN,
            p::choice("channel", &["r", "g", "b"], "r", "which channel"),
        ],
        tiling: Tiling::Transparent,
        build: build_channel,
    },
    NodeSpec {
        name: "luminance",
        category: "color",
        summary: "Rec. 709 luminance of a linear colour, 0.2126 r + 0.7152 g + 0.0722 b",
        output: ValueType::Scalar,
        params: &[COLOR_IN],
        tiling: Tiling::Transparent,
        build: build_luminance,
    },
    NodeSpec {
        name: "color_mix",
        category: "color",
        summary: "a + (b - a) * t between two colours",
        output: ValueType::Color,
        params: &[
            p::color("a", [0.0; 3], "first colour ([r, g, b] or a colour node)"),
            p::color("b", [1.0; 3], "second colour"),
            p::num("t", Range::closed(-1e6, 1e6), 0.5, "blend factor (0 gives a, 1 gives b)"),
        ],
        tiling: Tiling::Transparent,
        build: build_color_mix,
    },
];
