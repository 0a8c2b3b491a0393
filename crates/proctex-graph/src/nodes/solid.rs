//! Solid textures and their building blocks (lecture 9, 10), clouds,
//! colour ramps, and escape-time fractals (lecture 1).
//!
//! `ramp` is the colour ramp `B(r)`; `axis_distance` / `plane_distance`
//! give `D(x, y, z)`; `wood`, `marble` and `clouds` are the library's
//! ready-made solids with every parameter exposed (their `stops` default to
//! the library's own ramps).

use super::field::{sample, sample_color};
use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use glam::{DVec2, DVec3, Vec3};
use proctex::color::ramp::{Interpolation, Ramp};
use proctex::color::{srgb8_to_linear, srgb_to_linear};
use proctex::fractal::escape::classic_palette;
use proctex::fractal::presets as fp;
use proctex::fractal::FractalParams;
use proctex::solid::clouds::{sky_ramp, CloudParams, Clouds};
use proctex::solid::marble::{vein_ramp, Marble, MarbleParams};
use proctex::solid::wood::{ring_ramp, Wood, WoodParams};
use proctex::solid::{AxisDistance, PlaneDistance};
use proctex::Range;

pub(super) const STOPS: ParamSpec = ParamSpec {
    name: "stops",
    kind: ParamKind::Stops,
    default: DefaultValue::Absent,
    doc: "ramp stops [[position, r, g, b], ...]; absent: the library's classic ramp",
};
pub(super) const SPACE: ParamSpec = ParamSpec {
    name: "space",
    kind: ParamKind::Choice(&["linear", "srgb", "srgb8"]),
    default: DefaultValue::Absent,
    doc: "how stop colours are written: linear [0, 1] (above 1: HDR), sRGB-encoded [0, 1], or sRGB 0-255; absent: linear, but a stop above 1 is then an error (declare the space)",
};
pub(super) const INTERPOLATION: ParamSpec = p::choice(
    "interpolation",
    &["linear", "smooth", "catmull_rom", "constant"],
    "linear",
    "blend between stops",
);

/// The ramp described by `stops`/`space`/`interpolation`/`periodic`, or
/// `classic` when `stops` is absent.
pub(super) fn ramp(a: &Args, classic: fn() -> Ramp) -> Result<Ramp, BuildError> {
    if a.is_absent("stops") {
        return Ok(classic());
    }
    let space = if a.is_absent("space") {
        None
    } else {
        Some(a.text("space").to_owned())
    };
    let raw = a.stops("stops");
    check_space(space.as_deref(), &raw)?;
    let conv = |c: f32| match space.as_deref() {
        Some("srgb") => srgb_to_linear(c),
        Some("srgb8") if c.fract() == 0.0 && (0.0..=255.0).contains(&c) => srgb8_to_linear(c as u8),
        Some("srgb8") => srgb_to_linear(c / 255.0),
        _ => c,
    };
    let stops: Vec<(f32, Vec3)> = raw
        .iter()
        .map(|s| (s[0], Vec3::new(conv(s[1]), conv(s[2]), conv(s[3]))))
        .collect();
    let interp = match a.text("interpolation") {
        "smooth" => Interpolation::Smooth,
        "catmull_rom" => Interpolation::CatmullRom,
        "constant" => Interpolation::Constant,
        _ => Interpolation::Linear,
    };
    let r = if a.flag("periodic") {
        Ramp::periodic(stops, interp)
    } else {
        Ramp::new(stops, interp)
    };
    Ok(r?)
}

/// Stop colours that cannot be meant in the declared (or undeclared)
/// space: 0-255 values with no `space`, or in sRGB's 0..1, would turn
/// every stop white; above 255 in `srgb8` is no 8-bit value.
fn check_space(space: Option<&str>, stops: &[[f32; 4]]) -> Result<(), BuildError> {
    let max = stops
        .iter()
        .flat_map(|s| s[1..].iter().copied())
        .fold(f32::NEG_INFINITY, f32::max);
    let problem = match space {
        None if max > 1.0 => format!(
            "`stops` colours go up to {max} but `space` is not given: write space = \"srgb8\" \
             for 0-255 colours, or space = \"linear\" if these are HDR linear values above 1"
        ),
        Some("srgb") if max > 1.0 => format!(
            "`stops` colours go up to {max}, but space = \"srgb\" means sRGB-encoded 0..1: \
             write space = \"srgb8\" for 0-255 colours"
        ),
        Some("srgb8") if max > 255.0 => {
            format!("`stops` colours go up to {max}, but space = \"srgb8\" means 0-255")
        }
        _ => return Ok(()),
    };
    Err(BuildError::Invalid(problem).at("stops"))
}

struct RampOp {
    ramp: Ramp,
    input: usize,
    out: usize,
}

impl Op for RampOp {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        for (c, v) in o.iter_mut().zip(&r.s[self.input]) {
            *c = self.ramp.eval(*v);
        }
        r.c[self.out] = o;
    }
}

fn no_classic() -> Ramp {
    Ramp::new([(0.0, Vec3::ZERO), (1.0, Vec3::ONE)], Interpolation::Linear)
        .unwrap_or_else(|_| classic_palette())
}

fn build_ramp(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    if a.is_absent("stops") {
        return Err(BuildError::Invalid(
            "`stops` is required, e.g. stops = [[0, 0, 0, 0], [1, 1, 1, 1]]".into(),
        ));
    }
    let ramp = ramp(a, no_classic)?;
    let input = a.slot("input")?;
    let out = b.color();
    b.push(RampOp { ramp, input, out });
    Ok(out)
}

fn build_axis(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("a distance grows without bound")?;
    let d = AxisDistance::new(a.vec3("point"), a.vec3("direction"))?;
    sample::<DVec3>(b, a, Box::new(d))
}

fn build_plane(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("a distance grows without bound")?;
    let d = PlaneDistance::new(a.vec3("point"), a.vec3("normal"))?;
    sample::<DVec3>(b, a, Box::new(d))
}

fn octaves(a: &Args, key: &str) -> u32 {
    a.int(key).clamp(1, 16) as u32
}

fn build_wood(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("the rings grow with the distance to the trunk")?;
    let seed = a.seed();
    let params = WoodParams {
        axis: AxisDistance::new(a.vec3("axis_point"), a.vec3("axis_direction"))?,
        rings: a.num("rings")?,
        k1: a.num("k1")? as f32,
        f1: a.num("f1")?,
        k2: a.num("k2")? as f32,
        f2: a.num("f2")?,
        grain: a.num("grain")? as f32,
        grain_frequency: a.num("grain_frequency")?,
        grain_stretch: a.num("grain_stretch")?,
    };
    let fbm = |salt: u64, o: u32| fp::fbm3(seed.derive(salt), o);
    let w = Wood::new(
        params,
        fbm(1, octaves(a, "octaves1")),
        fbm(2, octaves(a, "octaves2")),
        fbm(3, octaves(a, "grain_octaves")),
        ramp(a, ring_ramp)?,
    )?;
    sample_color::<DVec3>(b, a, Box::new(w))
}

fn build_marble(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("the layers grow with the distance to the plane")?;
    let params = MarbleParams {
        plane: PlaneDistance::new(a.vec3("plane_point"), a.vec3("plane_normal"))?,
        veins: a.num("veins")?,
        k: a.num("k")? as f32,
        frequency: a.num("frequency")?,
    };
    let m = Marble::new(
        params,
        fp::turbulence3(a.seed(), octaves(a, "octaves")),
        ramp(a, vein_ramp)?,
    )?;
    sample_color::<DVec3>(b, a, Box::new(m))
}

fn build_clouds(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let params = CloudParams {
        threshold: a.num("threshold")? as f32,
        softness: a.num("softness")? as f32,
        frequency: a.num("frequency")?,
    };
    let mut fpar = FractalParams::fbm(octaves(a, "octaves"));
    fpar.lacunarity = a.num("lacunarity")?;
    fpar.gain = a.num("gain")? as f32;
    let pts = a.slot("domain")?;
    if b.tiling() {
        // Periodic base noise: the fractal sum at frequency f over extent e.
        return Err(BuildError::NotTileable(format!(
            "clouds have no periodic variant here; build them from a tileable `fbm` and a `ramp` instead (domain slot {pts})"
        )));
    }
    let fbm = fp::perlin2(a.seed(), fpar)?;
    let c = Clouds::new(params, fbm, ramp(a, sky_ramp)?)?;
    sample_color::<DVec2>(b, a, Box::new(c))
}

const PERIODIC: ParamSpec = p::flag(
    "periodic",
    false,
    "repeat the ramp with period 1 (positions must lie in [0, 1])",
);
/// The solid and ramp node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "ramp",
        category: "solid",
        summary: "colour ramp B(r): a scalar mapped through colour stops",
        output: ValueType::Color,
        params: &[p::num_req("input", "the ramp position r"), STOPS, SPACE, INTERPOLATION, PERIODIC],
        tiling: Tiling::Transparent,
        build: build_ramp,
    },
    NodeSpec {
        name: "axis_distance",
        category: "solid",
        summary: "distance D from a line (a trunk axis), in domain units",
        output: ValueType::Scalar,
        params: &[p::DOMAIN, p::vec3("point", [0.0; 3], "a point on the axis"), p::vec3("direction", [0.0, 1.0, 0.0], "the axis direction")],
        tiling: Tiling::Never,
        build: build_axis,
    },
    NodeSpec {
        name: "plane_distance",
        category: "solid",
        summary: "signed distance D from a plane (a geological layer), in domain units",
        output: ValueType::Scalar,
        params: &[p::DOMAIN, p::vec3("point", [0.0; 3], "a point on the plane"), p::vec3("normal", [1.0, 0.0, 0.0], "the plane normal")],
        tiling: Tiling::Never,
        build: build_plane,
    },
    NodeSpec {
        name: "wood",
        category: "solid",
        summary: "wood: ring ramp B(rings D (1 + k1 Noise1(f1 p)) + k2 Noise2(f2 p)) with grain; Noise1/2 and grain are 3D Perlin fBm",
        output: ValueType::Color,
        params: &[
            p::DOMAIN,
            p::SEED,
            p::vec3("axis_point", [0.5, 0.0, -0.35], "a point on the trunk axis"),
            p::vec3("axis_direction", [0.0, 1.0, 0.25], "the trunk direction"),
            p::cnum("rings", WoodParams::RINGS, 12.0, "rings per domain unit"),
            p::cnum("k1", WoodParams::K1, 0.3, "relative distortion of the distance by Noise1"),
            p::cnum("f1", WoodParams::FREQUENCY, 1.0, "frequency of Noise1"),
            p::cnum("k2", WoodParams::K2, 0.15, "additive distortion by Noise2 (in rings)"),
            p::cnum("f2", WoodParams::FREQUENCY, 3.0, "frequency of Noise2"),
            p::cnum("grain", WoodParams::GRAIN, 0.25, "darkening by the fibre grain (0: none)"),
            p::cnum("grain_frequency", WoodParams::FREQUENCY, 40.0, "grain frequency"),
            p::cnum("grain_stretch", WoodParams::GRAIN_STRETCH, 25.0, "grain elongation along the axis"),
            p::int_in("octaves1", FractalParams::OCTAVES, 3, "octaves of Noise1"),
            p::int_in("octaves2", FractalParams::OCTAVES, 3, "octaves of Noise2"),
            p::int_in("grain_octaves", FractalParams::OCTAVES, 2, "octaves of the grain noise"),
            STOPS,
            SPACE,
            INTERPOLATION,
            p::flag("periodic", true, "repeat the ramp (rings)"),
        ],
        tiling: Tiling::Never,
        build: build_wood,
    },
    NodeSpec {
        name: "marble",
        category: "solid",
        summary: "marble: vein ramp B(|sin(pi (veins D + k Turb(frequency p)))|) across a layer plane; Turb is 3D Perlin turbulence",
        output: ValueType::Color,
        params: &[
            p::DOMAIN,
            p::SEED,
            p::vec3("plane_point", [0.0; 3], "a point on the layer plane"),
            p::vec3("plane_normal", [1.0, 0.6, 0.3], "the layer plane normal"),
            p::cnum("veins", MarbleParams::VEINS, 1.1, "layers per domain unit"),
            p::cnum("k", MarbleParams::K, 2.0, "turbulence strength"),
            p::cnum("frequency", MarbleParams::FREQUENCY, 0.7, "turbulence frequency"),
            p::int_in("octaves", FractalParams::OCTAVES, 6, "turbulence octaves"),
            STOPS,
            SPACE,
            INTERPOLATION,
            PERIODIC,
        ],
        tiling: Tiling::Never,
        build: build_marble,
    },
    NodeSpec {
        name: "clouds",
        category: "solid",
        summary: "clouds: 2D Perlin fBm through a soft coverage threshold and a sky ramp",
        output: ValueType::Color,
        params: &[
            p::DOMAIN,
            p::SEED,
            p::cnum("threshold", Range::finite(), -0.05, "noise value where clouds begin"),
            p::cnum("softness", CloudParams::SOFTNESS, 0.45, "width of the soft edge"),
            p::cnum("frequency", CloudParams::FREQUENCY, CloudParams::DEFAULT.frequency, "noise frequency"),
            p::int_in("octaves", FractalParams::OCTAVES, 7, "fBm octaves"),
            p::cnum("lacunarity", FractalParams::LACUNARITY, 2.0, "fBm lacunarity"),
            p::cnum("gain", FractalParams::GAIN, 0.5, "fBm gain"),
            STOPS,
            SPACE,
            INTERPOLATION,
            PERIODIC,
        ],
        tiling: Tiling::Never,
        build: build_clouds,
    },
];
