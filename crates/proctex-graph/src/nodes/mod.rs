//! Node types, one file per category. Each file exports `SPECS`, its node
//! descriptions with their build functions, and the ops they compile to.

pub mod basic;
pub mod cellular;
pub mod color;
pub mod derived;
pub mod domain;
pub mod erosion;
pub mod field;
pub mod fractal;
pub mod levels;
pub mod mapping;
pub mod math;
pub mod noise;
pub mod normal;
pub mod pattern;
pub mod reaction;
pub mod sample4;
pub mod seed;
pub mod shaping;
pub mod simplex;
pub mod solid;
pub mod sparse;
pub mod spectral;
pub mod table;
pub mod time;
pub mod warp;

use crate::spec::NodeSpec;

/// Every category's specs, in reference order.
pub(crate) const GROUPS: &[&[NodeSpec]] = &[
    noise::SPECS,
    simplex::SPECS,
    cellular::SPECS,
    fractal::SPECS,
    sparse::SPECS,
    spectral::SPECS,
    table::SPECS,
    reaction::SPECS,
    erosion::SPECS,
    pattern::SPECS,
    basic::SPECS,
    solid::SPECS,
    fractal::ESCAPE_SPECS,
    domain::SPECS,
    warp::SPECS,
    mapping::SPECS,
    math::SPECS,
    levels::SPECS,
    shaping::SPECS,
    seed::SPECS,
    color::SPECS,
    normal::SPECS,
    derived::SPECS,
    time::SPECS,
];
