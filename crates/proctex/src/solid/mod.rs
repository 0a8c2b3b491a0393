//! Solid (3D) textures (lecture 3, 9, 10): wood, marble, clouds and their
//! building blocks.

pub mod clouds;
pub mod distance;
pub mod marble;
pub mod wood;
