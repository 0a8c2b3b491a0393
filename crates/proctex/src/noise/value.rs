//! Lattice value noise (lecture 8.3). (Being written.)
