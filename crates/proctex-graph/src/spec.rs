//! Node descriptions: one [`NodeSpec`] per node type drives parsing,
//! validation, `proctex nodes` and the generated node reference
//! (`docs/nodes.md`); nothing is listed twice by hand.

use crate::compile::{Args, Builder};
use crate::error::BuildError;
use proctex::Range;
use std::fmt;

/// The kind of value a node produces or an input expects.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ValueType {
    /// One `f32` per point (noise value, height, mask).
    Scalar,
    /// Linear RGB (`Vec3`) per point.
    Color,
    /// A 3D point per sample (a domain: the coordinates other nodes read).
    Points,
}

impl fmt::Display for ValueType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ValueType::Scalar => "scalar",
            ValueType::Color => "color",
            ValueType::Points => "domain",
        })
    }
}

/// What a parameter accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    /// A number in `[min, max]`; when `varying`, also a scalar node
    /// (by name or inline), so the parameter can vary in space.
    Number {
        /// The allowed constants (the library's own range for a library
        /// parameter).
        range: Range,
        /// Whether a node may drive it.
        varying: bool,
    },
    /// An integer constant in `[min, max]`.
    Int {
        /// Smallest allowed value.
        min: i64,
        /// Largest allowed value.
        max: i64,
    },
    /// `true` / `false`.
    Bool,
    /// One of the listed names.
    Choice(&'static [&'static str]),
    /// A string (a file path).
    Text,
    /// A constant colour `[r, g, b]` (linear, each finite) or a colour node.
    Color,
    /// A constant 3-vector `[x, y, z]`.
    Vec3,
    /// A 3x3 matrix as 9 numbers, row-major.
    Mat3,
    /// Colour-ramp stops: an array of `[position, r, g, b]`.
    Stops,
    /// A reference to a node (by name, or an inline table) of this type.
    Input(ValueType),
}

/// A parameter's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DefaultValue {
    /// The parameter must be given.
    Required,
    /// A number.
    Num(f64),
    /// An integer.
    Int(i64),
    /// A boolean.
    Bool(bool),
    /// A choice or text.
    Text(&'static str),
    /// A colour.
    Color([f32; 3]),
    /// A vector.
    Vec3([f64; 3]),
    /// For `domain` inputs: the image's own coordinates `(x, y, z)`.
    Coordinates,
    /// Absent means "not used" (documented per parameter).
    Absent,
}

/// One parameter of a node type.
#[derive(Clone, Copy, Debug)]
pub struct ParamSpec {
    /// Key in the TOML table.
    pub name: &'static str,
    /// What it accepts.
    pub kind: ParamKind,
    /// Its default.
    pub default: DefaultValue,
    /// What it means, with a sensible value.
    pub doc: &'static str,
}

/// How a node behaves under `--tileable`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tiling {
    /// Periodic whenever its inputs are (math, colour, constant nodes).
    Transparent,
    /// Has a periodic variant (lattice noises, fractal sums over them).
    Variant,
    /// Cannot be made periodic (rotations, escape-time fractals, ...).
    Never,
}

/// Builds a node's evaluator ops; see [`crate::compile`].
pub type BuildFn = fn(&mut Builder, &Args) -> Result<usize, BuildError>;

/// The description of one node type.
#[derive(Clone, Copy)]
pub struct NodeSpec {
    /// The `type = "..."` name.
    pub name: &'static str,
    /// Group in the reference (noise, fractal, pattern, math, ...).
    pub category: &'static str,
    /// One-line summary.
    pub summary: &'static str,
    /// The value it produces.
    pub output: ValueType,
    /// Its parameters, in documentation order.
    pub params: &'static [ParamSpec],
    /// Its `--tileable` behaviour.
    pub tiling: Tiling,
    /// Builds the ops.
    pub build: BuildFn,
}

impl fmt::Debug for NodeSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("NodeSpec")
            .field("name", &self.name)
            .finish()
    }
}

impl NodeSpec {
    /// The parameter called `name`.
    #[must_use]
    pub fn param(&self, name: &str) -> Option<(usize, &ParamSpec)> {
        self.params.iter().enumerate().find(|(_, p)| p.name == name)
    }
}

/// Shorthand constructors used by the node files.
#[allow(dead_code)]
pub(crate) mod p {
    use super::{DefaultValue, ParamKind, ParamSpec, ValueType};
    use proctex::Range;

    /// A varying number.
    pub const fn num(
        name: &'static str,
        range: Range,
        default: f64,
        doc: &'static str,
    ) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Number {
                range,
                varying: true,
            },
            default: DefaultValue::Num(default),
            doc,
        }
    }
    /// A constant number.
    pub const fn cnum(
        name: &'static str,
        range: Range,
        default: f64,
        doc: &'static str,
    ) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Number {
                range,
                varying: false,
            },
            default: DefaultValue::Num(default),
            doc,
        }
    }
    /// A required varying number.
    pub const fn num_req(name: &'static str, doc: &'static str) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Number {
                range: Range::finite(),
                varying: true,
            },
            default: DefaultValue::Required,
            doc,
        }
    }
    /// An integer.
    pub const fn int(
        name: &'static str,
        min: i64,
        max: i64,
        default: i64,
        doc: &'static str,
    ) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Int { min, max },
            default: DefaultValue::Int(default),
            doc,
        }
    }
    /// An integer whose range is a library parameter's [`Range`] (closed
    /// ends: integers from `min` to `max`).
    pub const fn int_in(
        name: &'static str,
        range: Range,
        default: i64,
        doc: &'static str,
    ) -> ParamSpec {
        int(name, range.min as i64, range.max as i64, default, doc)
    }
    /// A boolean.
    pub const fn flag(name: &'static str, default: bool, doc: &'static str) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Bool,
            default: DefaultValue::Bool(default),
            doc,
        }
    }
    /// A choice.
    pub const fn choice(
        name: &'static str,
        options: &'static [&'static str],
        default: &'static str,
        doc: &'static str,
    ) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Choice(options),
            default: DefaultValue::Text(default),
            doc,
        }
    }
    /// A required input.
    pub const fn input(name: &'static str, t: ValueType, doc: &'static str) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Input(t),
            default: DefaultValue::Required,
            doc,
        }
    }
    /// The `domain` input every sampling node has.
    pub const DOMAIN: ParamSpec = ParamSpec {
        name: "domain",
        kind: ParamKind::Input(ValueType::Points),
        default: DefaultValue::Coordinates,
        doc: "the points to sample (a domain node); default: the image coordinates",
    };
    /// The `seed` every random node has.
    pub const SEED: ParamSpec = ParamSpec {
        name: "seed",
        kind: ParamKind::Int {
            min: 0,
            max: u32::MAX as i64,
        },
        default: DefaultValue::Int(0),
        doc: "per-node seed, added to the bake's --seed (0: the bake seed itself)",
    };
    /// The `frequency` every sampling node has. Narrower than the library's
    /// [`proctex::noise::FREQUENCY`] (any positive finite f32): a description
    /// past 1e6 cells per unit samples nothing but f32 rounding, and below
    /// 1e-6 a whole image falls in one cell; the playground's sliders use it.
    pub const FREQUENCY: ParamSpec = ParamSpec {
        name: "frequency",
        kind: ParamKind::Number {
            range: Range::closed(1e-6, 1e6),
            varying: true,
        },
        default: DefaultValue::Num(1.0),
        doc: "lattice cells per domain unit (the point is multiplied by it); may vary in space",
    };
    /// A colour.
    pub const fn color(name: &'static str, default: [f32; 3], doc: &'static str) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Color,
            default: DefaultValue::Color(default),
            doc,
        }
    }
    /// A 3-vector.
    pub const fn vec3(name: &'static str, default: [f64; 3], doc: &'static str) -> ParamSpec {
        ParamSpec {
            name,
            kind: ParamKind::Vec3,
            default: DefaultValue::Vec3(default),
            doc,
        }
    }
}
