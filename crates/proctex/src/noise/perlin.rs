//! Perlin gradient noise, the lecture's form (lecture 8.4). (Being written.)
