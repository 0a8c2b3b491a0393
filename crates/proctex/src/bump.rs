//! Bump mapping: Blinn's normal perturbation (lecture 7). (Being written.)
