//! Rendering a [`Program`] into pixel rows, in bands, in parallel.
//!
//! The image of `width x height` pixels shows the domain rectangle
//! `[0, scale * width / height] x [0, scale]` (square pixels, y down),
//! sampled at pixel centres, exactly as [`proctex::raster`] does. A band of
//! rows is split into contiguous chunks (a few per worker thread, so work
//! stealing evens out rows of unequal cost and a worker busy compressing),
//! each with its own scratch; every pixel is a pure function of its
//! position, so the output is bit-identical for any thread count.

use crate::compile::{Program, Rows};
use crate::time::Time;
use crate::window::{Window, WindowError};
use glam::{DVec3, Vec3};
use proctex::encode::Layout;
use proctex::raster::Frame;

/// One output's rows in a band of a multi-output bake
/// ([`Bake::band_set`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Plane {
    /// A colour output: linear RGB.
    Rgb(Vec<Vec3>),
    /// A scalar output.
    Scalar(Vec<f32>),
}

impl Plane {
    /// An empty plane for output `o` (RGB for a colour, else a scalar).
    #[must_use]
    pub fn for_output(o: &crate::compile::ProgramOutput) -> Plane {
        if o.is_color() {
            Plane::Rgb(Vec::new())
        } else {
            Plane::Scalar(Vec::new())
        }
    }

    /// Values per pixel: 3 or 1.
    #[must_use]
    pub fn channels(&self) -> usize {
        match self {
            Plane::Rgb(_) => 3,
            Plane::Scalar(_) => 1,
        }
    }
}

/// One worker's buffers.
struct Scratch {
    rows: Rows,
    rgb: Vec<Vec3>,
    grey: Vec<f32>,
}

/// A program bound to an image size, or to a window of a virtual image
/// (see [`crate::window`]), at a time ([`Bake::at_time`]).
#[derive(Clone, Copy)]
pub struct Bake<'p> {
    program: &'p Program,
    virtual_width: u32,
    virtual_height: u32,
    frame: Frame,
    window: Window,
    time: Time,
    z: Option<f64>,
}

impl<'p> Bake<'p> {
    /// Bakes the whole `width x height` image of `program` over `frame`.
    #[must_use]
    pub fn new(program: &'p Program, width: u32, height: u32, frame: Frame) -> Self {
        Bake {
            program,
            virtual_width: width,
            virtual_height: height,
            frame,
            window: Window::full(width, height),
            time: Time::ZERO,
            z: None,
        }
    }

    /// The same bake at `time` (what `time` nodes and `w = "time"` read;
    /// [`Time::ZERO`] by default).
    #[must_use]
    pub fn at_time(mut self, time: Time) -> Self {
        self.time = time;
        self
    }

    /// The same bake on the plane `z` instead of the description's `z`
    /// (one slice of a volume).
    #[must_use]
    pub fn at_depth(mut self, z: f64) -> Self {
        self.z = Some(z);
        self
    }

    /// Bakes `window` of the `virtual_width x virtual_height` image of
    /// `program` over `frame` (the frame of the *virtual* image, see
    /// [`crate::window::virtual_frame`]).
    ///
    /// # Errors
    /// [`WindowError`] when the window does not fit.
    pub fn window(
        program: &'p Program,
        virtual_width: u32,
        virtual_height: u32,
        frame: Frame,
        window: Window,
    ) -> Result<Self, WindowError> {
        window.check(virtual_width, virtual_height)?;
        Ok(Bake {
            program,
            virtual_width,
            virtual_height,
            frame,
            window,
            time: Time::ZERO,
            z: None,
        })
    }

    /// Window width in pixels.
    #[must_use]
    pub fn width(&self) -> usize {
        self.window.width as usize
    }

    /// Window height in pixels.
    #[must_use]
    pub fn height(&self) -> usize {
        self.window.height as usize
    }

    /// The window of the virtual image this bake covers (the whole image
    /// for [`Bake::new`]).
    #[must_use]
    pub fn rect(&self) -> Window {
        self.window
    }

    /// Runs `row(scratch, y, line)` for window rows `y0..` of `out` (rows
    /// `stride` elements long), in parallel chunks of whole rows, with the
    /// scratch set up for the row's points (`y` is the row's domain y).
    fn rows<T: Send>(
        &self,
        y0: usize,
        out: &mut [T],
        stride: usize,
        row: impl Fn(&mut Scratch, f64, f64, f64, &mut [T]) + Sync,
    ) {
        let w = self.width();
        let (vw, vh) = (self.virtual_width as usize, self.virtual_height as usize);
        let whole_rows = self.window.x0 == 0 && self.window.width == self.virtual_width;
        let x0 = self.window.x0 as usize;
        // The full bake's rows: first centre and step of virtual row j.
        proctex::raster::par_rows(
            self.frame,
            (vw, vh),
            self.window.y0 as usize + y0,
            out,
            stride,
            || {
                let mut rows = self.program.scratch(w);
                rows.time = self.time;
                rows.z = self.z;
                Scratch {
                    rows,
                    rgb: Vec::new(),
                    grey: Vec::new(),
                }
            },
            |s, o, dx, line| {
                if whole_rows {
                    row(s, o.x, dx, o.y, line);
                } else {
                    // The full bake's points `o.x + i * dx` at the global
                    // column i (not `first + k * dx`, which rounds
                    // differently).
                    s.rows.base.clear();
                    s.rows.base.extend(
                        (x0..x0 + w)
                            .map(|i| DVec3::new(o.x + i as f64 * dx, o.y, self.z.unwrap_or(0.0))),
                    );
                    row(s, 0.0, dx, o.y, line);
                    s.rows.base.clear();
                }
            },
        );
    }

    /// Fills `out` (a multiple of the window width long) with linear RGB of
    /// window rows `y0..` (relative to the window), scalars as grey.
    pub fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        let p = self.program;
        self.rows(y0, out, self.width(), |s, x, dx, y, line| {
            p.row_rgb(&mut s.rows, x, dx, y, line);
        });
    }

    /// Fills `out` with the scalar output of window rows `y0..` (colours
    /// give their luminance).
    pub fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        let p = self.program;
        self.rows(y0, out, self.width(), |s, x, dx, y, line| {
            p.row_scalar(&mut s.rows, x, dx, y, line);
        });
    }

    /// Fills `out` with the stored bytes of window rows `y0..` in `layout`
    /// (`width * layout.bytes_per_pixel()` bytes a row):     /// an RGB layout
    /// stores the colour output (scalars as grey), a one-channel layout the
    /// scalar output (colours give their luminance). Evaluation and
    /// conversion run together, row by row, on every worker.
    pub fn band_bytes(&self, y0: usize, layout: Layout, out: &mut [u8]) {
        let p = self.program;
        let w = self.width();
        let stride = w * layout.bytes_per_pixel();
        if layout.channels == 1 {
            self.rows(y0, out, stride, |s, x, dx, y, line| {
                s.grey.resize(w, 0.0);
                p.row_scalar(&mut s.rows, x, dx, y, &mut s.grey);
                layout.encode_scalar(&s.grey, line);
            });
        } else {
            self.rows(y0, out, stride, |s, x, dx, y, line| {
                s.rgb.resize(w, Vec3::ZERO);
                p.row_rgb(&mut s.rows, x, dx, y, &mut s.rgb);
                layout.encode_rgb(&s.rgb, line);
            });
        }
    }

    /// Fills `planes[k]` with output `k` of the program
    /// ([`Program::outputs`]) for window rows `y0..y0 + rows`, evaluating
    /// the program once per pixel for all of them: a node several outputs
    /// share is computed once. A colour output is read as RGB, a scalar as
    /// one channel ([`Plane::for_output`] makes planes of the right kind);
    /// each plane is resized to `rows * width`. Every plane equals the
    /// single-output bake of its output bit for bit.
    pub fn band_set(&self, y0: usize, rows: usize, planes: &mut [Plane]) {
        use rayon::prelude::*;
        let p = self.program;
        let w = self.width();
        let channels: Vec<usize> = planes.iter().map(Plane::channels).collect();
        let stride = w * channels.iter().sum::<usize>();
        let mut inter = vec![0f32; rows * stride];
        self.rows(y0, &mut inter, stride, |s, x, dx, y, line| {
            p.run_row(&mut s.rows, x, dx, y);
            let mut off = 0;
            for (k, &c) in channels.iter().enumerate() {
                if c == 3 {
                    s.rgb.resize(w, Vec3::ZERO);
                    p.row_rgb_of(k, &s.rows, &mut s.rgb);
                    for (o, v) in line[off..off + 3 * w].chunks_exact_mut(3).zip(&s.rgb) {
                        o.copy_from_slice(&v.to_array());
                    }
                } else {
                    p.row_scalar_of(k, &s.rows, &mut line[off..off + w]);
                }
                off += c * w;
            }
        });
        let mut off = 0;
        for (plane, &c) in planes.iter_mut().zip(&channels) {
            let at = off;
            match plane {
                Plane::Rgb(v) => {
                    v.resize(rows * w, Vec3::ZERO);
                    v.par_chunks_mut(w.max(1))
                        .zip(inter.par_chunks(stride.max(1)))
                        .for_each(|(o, line)| {
                            for (o, c) in o.iter_mut().zip(line[at..at + 3 * w].chunks_exact(3)) {
                                *o = Vec3::new(c[0], c[1], c[2]);
                            }
                        });
                }
                Plane::Scalar(v) => {
                    v.resize(rows * w, 0.0);
                    v.par_chunks_mut(w.max(1))
                        .zip(inter.par_chunks(stride.max(1)))
                        .for_each(|(o, line)| o.copy_from_slice(&line[at..at + w]));
                }
            }
            off += c * w;
        }
    }

    /// The whole window as linear RGB, row-major.
    #[must_use]
    pub fn image_rgb(&self) -> Vec<Vec3> {
        let mut v = vec![Vec3::ZERO; self.width() * self.height()];
        self.band_rgb(0, &mut v);
        v
    }

    /// The whole window as scalars, row-major.
    #[must_use]
    pub fn image_scalar(&self) -> Vec<f32> {
        let mut v = vec![0.0; self.width() * self.height()];
        self.band_scalar(0, &mut v);
        v
    }
}
