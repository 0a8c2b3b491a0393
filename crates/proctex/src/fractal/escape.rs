//! Mandelbrot and Julia sets with smooth colouring. (Being written.)
