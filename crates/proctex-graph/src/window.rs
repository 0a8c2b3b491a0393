//! Tile-exact windows: the pixels `(x0..x0 + w, y0..y0 + h)` of a
//! *virtual* `W x H` bake, bit-identical to the same pixels of the full
//! [`Bake`](crate::bake::Bake) of `W x H`.
//!
//! A full bake evaluates row `j` at the points `x0 + i * dx` (`x0` the
//! centre of the row's first pixel, `dx` the pixel step of the virtual
//! frame). A window evaluates exactly those points, with the *global*
//! index `i`, through the program's explicit base points
//! ([`Rows::base`](crate::compile::Rows)); since every pixel of a program
//! is a pure function of its point (the batch paths equal the per-point
//! ones bit for bit), the window's pixels are the full bake's pixels. A
//! window as wide as the image takes the plain row path.
//!
//! Everything that depends on the image size is taken from the virtual
//! image, never from the window: the frame (the domain extent is
//! `scale * W / H` by `scale`) and, under `--tileable`, the tile extent
//! passed to [`Program::compile`] (use [`virtual_frame`] for both).
//!
//! Speed: the library batch paths recognise a window row as a line (and
//! take the SIMD row kernels) when `first + k * dx` reproduces every point
//! bit for bit, which holds whenever the pixel step and the centres are
//! exact binary fractions (power-of-two sizes with a power-of-two scale, as
//! in the examples); other rows go through the point batch: the same bits,
//! more time.
//!
//! ```
//! use proctex_graph::{Graph, Program, Options};
//! use proctex_graph::bake::Bake;
//! use proctex_graph::window::{virtual_frame, Window};
//! let src = "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"fbm\"\noctaves = 3\n";
//! let graph = Graph::parse("n.toml", src, &[]).unwrap();
//! let program = Program::compile(&graph, None, Options::default()).unwrap();
//! let frame = virtual_frame(graph.scale, 64, 48);
//! let full = Bake::new(&program, 64, 48, frame).image_scalar();
//! let win = Window { x0: 10, y0: 7, width: 20, height: 5 };
//! let tile = Bake::window(&program, 64, 48, frame, win).unwrap().image_scalar();
//! for (k, v) in tile.iter().enumerate() {
//!     let (i, j) = (10 + k % 20, 7 + k / 20);
//!     assert_eq!(v.to_bits(), full[j * 64 + i].to_bits());
//! }
//! ```

use proctex::raster::Frame;

/// A rectangle of pixels of a virtual image: columns `x0..x0 + width`,
/// rows `y0..y0 + height` (row 0 at the top).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Window {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

/// Why a window does not fit its virtual image.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum WindowError {
    /// The window is empty or reaches past the virtual image.
    #[error(
        "window {x0},{y0},{width},{height} does not fit a {virtual_width}x{virtual_height} image \
         (it needs width, height >= 1, x0 + width <= {virtual_width}, y0 + height <= {virtual_height})"
    )]
    OutOfBounds {
        /// First column.
        x0: u32,
        /// First row.
        y0: u32,
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
        /// Virtual image width.
        virtual_width: u32,
        /// Virtual image height.
        virtual_height: u32,
    },
}

impl Window {
    /// The whole `width x height` image.
    #[must_use]
    pub fn full(width: u32, height: u32) -> Self {
        Window {
            x0: 0,
            y0: 0,
            width,
            height,
        }
    }

    /// Checks that the window is not empty and lies inside a
    /// `virtual_width x virtual_height` image.
    ///
    /// # Errors
    /// [`WindowError::OutOfBounds`].
    pub fn check(&self, virtual_width: u32, virtual_height: u32) -> Result<(), WindowError> {
        let fits =
            |o: u32, n: u32, total: u32| n >= 1 && u64::from(o) + u64::from(n) <= u64::from(total);
        if fits(self.x0, self.width, virtual_width) && fits(self.y0, self.height, virtual_height) {
            Ok(())
        } else {
            Err(WindowError::OutOfBounds {
                x0: self.x0,
                y0: self.y0,
                width: self.width,
                height: self.height,
                virtual_width,
                virtual_height,
            })
        }
    }
}

/// The frame of a virtual `width x height` image at `scale` (height spans
/// `scale`, width `scale * width / height`): the same as
/// [`proctex::raster::Frame::of_image`], named here because a window must use the frame
/// of the *virtual* image, and so must `--tileable`'s tile extent
/// (`frame.size`).
#[must_use]
pub fn virtual_frame(scale: f64, width: u32, height: u32) -> Frame {
    proctex::raster::Frame::of_image(scale, width, height)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::Bake;
    use crate::Program;
    use crate::{Graph, Options};
    use proctex::encode::Layout;

    fn compile(src: &str, tile: Option<glam::DVec2>) -> (Graph, Program) {
        let g = Graph::parse("w.toml", src, &[]).unwrap();
        let p = Program::compile(
            &g,
            None,
            Options {
                seed: proctex::Seed(3),
                tile,
            },
        )
        .unwrap();
        (g, p)
    }

    /// Every window of a grid of windows equals the full bake, on a dyadic
    /// and a non-dyadic size (the latter takes the point batch), scalar and
    /// colour, tileable and not.
    #[test]
    fn windows_equal_the_full_bake() {
        let src = "version = 1\nscale = 3.0\n[output]\ncolor = \"c\"\nheight = \"n\"\n\
                   [nodes.n]\ntype = \"fbm\"\noctaves = 4\nfrequency = 2.0\n\
                   [nodes.c]\ntype = \"ramp\"\ninput = \"n\"\nstops = [[0.0, 0.1, 0.2, 0.3], [1.0, 0.9, 0.8, 0.1]]\n";
        for (vw, vh) in [(64u32, 32u32), (75, 41)] {
            for tileable in [false, true] {
                let g = Graph::parse("w.toml", src, &[]).unwrap();
                let frame = virtual_frame(g.scale, vw, vh);
                let tile = tileable.then_some(frame.size);
                // 3 * 75 / 41 is not a whole number of cells: skip that one.
                let Ok(p) = Program::compile(
                    &g,
                    None,
                    Options {
                        seed: proctex::Seed(3),
                        tile,
                    },
                ) else {
                    continue;
                };
                let full = Bake::new(&p, vw, vh, frame);
                let (rgb, grey) = (full.image_rgb(), full.image_scalar());
                for (x0, y0, w, h) in [
                    (0, 0, vw, vh),
                    (5, 3, 17, 9),
                    (vw - 1, vh - 1, 1, 1),
                    (0, 7, vw, 2),
                    (13, 0, vw - 13, vh),
                ] {
                    let win = Window {
                        x0,
                        y0,
                        width: w,
                        height: h,
                    };
                    let b = Bake::window(&p, vw, vh, frame, win).unwrap();
                    let (wr, wg) = (b.image_rgb(), b.image_scalar());
                    for k in 0..(w * h) as usize {
                        let (i, j) = (x0 as usize + k % w as usize, y0 as usize + k / w as usize);
                        let f = j * vw as usize + i;
                        assert_eq!(
                            wg[k].to_bits(),
                            grey[f].to_bits(),
                            "{vw}x{vh} {win:?} ({i},{j})"
                        );
                        assert_eq!(
                            wr[k].to_array().map(f32::to_bits),
                            rgb[f].to_array().map(f32::to_bits)
                        );
                    }
                    // Bytes as the encoder stores them.
                    let layout = Layout {
                        channels: 3,
                        depth: 8,
                        srgb: true,
                    };
                    let mut wb = vec![0u8; (w * h) as usize * 3];
                    b.band_bytes(0, layout, &mut wb);
                    let mut fb = vec![0u8; (vw * vh) as usize * 3];
                    full.band_bytes(0, layout, &mut fb);
                    for k in 0..(w * h) as usize {
                        let (i, j) = (x0 as usize + k % w as usize, y0 as usize + k / w as usize);
                        let f = j * vw as usize + i;
                        assert_eq!(wb[3 * k..3 * k + 3], fb[3 * f..3 * f + 3]);
                    }
                }
            }
        }
    }

    #[test]
    fn windows_outside_the_image_are_refused() {
        let (_, p) = compile(
            "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\n",
            None,
        );
        let f = virtual_frame(1.0, 10, 10);
        for w in [
            Window {
                x0: 0,
                y0: 0,
                width: 0,
                height: 1,
            },
            Window {
                x0: 5,
                y0: 0,
                width: 6,
                height: 1,
            },
            Window {
                x0: 0,
                y0: 10,
                width: 1,
                height: 1,
            },
            Window {
                x0: u32::MAX,
                y0: 0,
                width: 2,
                height: 1,
            },
        ] {
            let e = Bake::window(&p, 10, 10, f, w).err().unwrap();
            assert!(e.to_string().contains("does not fit a 10x10 image"), "{e}");
        }
        assert!(Bake::window(&p, 10, 10, f, Window::full(10, 10)).is_ok());
    }

    /// Huge virtual images: a window far from the origin of a 2^31-wide
    /// image is the per-point value at its centres.
    #[test]
    fn windows_of_huge_images_sample_their_centres() {
        use proctex::Field;
        let (_, p) = compile(
            "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\nfrequency = 1e-3\n",
            None,
        );
        let (vw, vh) = (1u32 << 31, 1u32 << 30);
        let frame = virtual_frame(1e6, vw, vh);
        let win = Window {
            x0: vw - 40,
            y0: vh - 3,
            width: 40,
            height: 3,
        };
        let got = Bake::window(&p, vw, vh, frame, win).unwrap().image_scalar();
        let step = frame.step(vw as usize, vh as usize);
        for (k, v) in got.iter().enumerate() {
            let (i, j) = (win.x0 as usize + k % 40, win.y0 as usize + k / 40);
            let o = frame.pixel_center(0, j, vw as usize, vh as usize);
            let q = glam::DVec2::new(o.x + i as f64 * step.x, o.y);
            assert_eq!(v.to_bits(), Field::<glam::DVec2>::sample64(&p, q).to_bits());
        }
    }
}
