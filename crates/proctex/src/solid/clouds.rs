//! Clouds. (Being written.)
