//! Gabor noise (Lagae et al. 2009). (Being written.)
