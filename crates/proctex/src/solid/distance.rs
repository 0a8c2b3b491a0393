//! Distance to a trunk axis / a layer plane. (Being written.)
