//! Node types, one file per category. Each file exports `SPECS`, its node
//! descriptions with their build functions, and the ops they compile to.

pub mod color;
pub mod domain;
pub mod field;
pub mod math;
pub mod normal;

use crate::spec::NodeSpec;

/// Every category's specs, in reference order.
pub(crate) const GROUPS: &[&[NodeSpec]] =
    &[domain::SPECS, math::SPECS, color::SPECS, normal::SPECS];
