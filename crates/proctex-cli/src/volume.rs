//! Volume bakes (`proctex bake NAME --slices D -o vol.npy`): `D` slices of
//! a description at `z = z_file + (k + 0.5) * step` (`step` the pixel
//! step, so voxels are cubes), written as one NumPy array of shape `(D, H,
//! W)` (`(D, H, W, 3)` for colour) or one OpenEXR image `D * H` rows high
//! (the slices stacked top to bottom, slice 0 first). With `--tileable`
//! the volume tiles in z as well ([`proctex_graph::Program::compile_volume`]).

use crate::stream::BandSource;
use glam::Vec3;
use proctex::encode::Layout;
use proctex_graph::bake::Bake;

/// The most slices one volume bake evaluates.
pub const MAX_SLICES: u32 = 65_536;

/// A volume as a band source of `slices * height` rows, slice-major.
pub struct Volume<'p> {
    /// One slice's bake (its z is replaced per slice).
    pub bake: Bake<'p>,
    /// Number of slices.
    pub slices: usize,
    /// z of slice 0's centre.
    pub z0: f64,
    /// z step between slices.
    pub dz: f64,
}

impl Volume<'_> {
    /// The z of slice `k`'s centre plane.
    #[must_use]
    pub fn z(&self, k: usize) -> f64 {
        self.z0 + (k as f64 + 0.5) * self.dz
    }

    /// Runs `f(slice bake, row in slice, part of out)` for the rows
    /// `y0..` that `out` (rows of `stride` elements) covers.
    fn split<T>(
        &self,
        y0: usize,
        out: &mut [T],
        stride: usize,
        f: impl Fn(&Bake, usize, &mut [T]),
    ) {
        let h = self.bake.height();
        let mut y = y0;
        let mut rest = out;
        while !rest.is_empty() {
            let (k, r) = (y / h, y % h);
            let n = (h - r).min(rest.len() / stride.max(1));
            if n == 0 {
                break;
            }
            let (part, tail) = rest.split_at_mut(n * stride);
            f(&self.bake.at_depth(self.z(k)), r, part);
            rest = tail;
            y += n;
        }
    }
}

impl BandSource for Volume<'_> {
    fn width(&self) -> usize {
        self.bake.width()
    }
    fn height(&self) -> usize {
        self.bake.height() * self.slices
    }
    fn slices(&self) -> usize {
        self.slices
    }
    fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        self.split(y0, out, self.width(), |b, r, o| b.band_rgb(r, o));
    }
    fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        self.split(y0, out, self.width(), |b, r, o| b.band_scalar(r, o));
    }
    fn band_bytes(&self, y0: usize, layout: Layout, out: &mut [u8]) {
        let stride = self.width() * layout.bytes_per_pixel();
        self.split(y0, out, stride, |b, r, o| b.band_bytes(r, layout, o));
    }
}
