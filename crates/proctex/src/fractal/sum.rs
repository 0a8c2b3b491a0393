//! Fractal sums of noise: fBm, turbulence, ridged (lecture 8.6). (Being written.)
