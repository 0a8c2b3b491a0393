//! 1D interpolation kernels and their derivatives (lecture 5, 8.3). (Being written.)
