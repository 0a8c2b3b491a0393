//! Checkerboard in 2D and 3D. (Being written.)
