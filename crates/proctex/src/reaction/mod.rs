//! Reaction-diffusion tables (lecture 4, 6). (Being written.)
