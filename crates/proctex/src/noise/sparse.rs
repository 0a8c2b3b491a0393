//! Sparse convolution noise (Lewis 1989, lecture 8.5). (Being written.)
