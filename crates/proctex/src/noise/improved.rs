//! Improved Perlin noise (Perlin 2002). (Being written.)
