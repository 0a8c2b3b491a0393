//! Colour ramps B(r). (Being written.)
