//! Fractal sums of noise: fBm, turbulence and ridged multifractal (lecture 8.6).
//!
//! The lecture combines several copies of a noise at growing frequencies
//! `f_i` with shrinking amplitudes `a_i`, each shifted by its own vector:
//!
//! ```text
//! sum_i a_i * Noise_i(f_i * p + offset_i),   f_i = f_0 * F^i,   a_i = A^-i = gain^i
//! ```
//!
//! [`Fractal`] implements that sum over any scalar noise `N` ([`Field<DVec2>`] or
//! [`Field<DVec3>`]) with three shapes ([`FractalKind`]):
//! - **fBm**: the signed sum above, divided by `sum_i a_i`. If the base noise
//!   is in `[-1, 1]`, the result is in `[-1, 1]`.
//! - **turbulence** (Perlin's): the sum of `a_i * |Noise_i|`, divided by
//!   `sum_i a_i`: in `[0, 1]` for a base noise in `[-1, 1]`.
//! - **ridged multifractal** (Musgrave, *Texturing and Modeling*, 3rd ed.,
//!   ch. 16): with `s_i = w_i * max(o - |Noise_i|, 0)^2`, `w_0 = 1`,
//!   `w_i = clamp(g * s_{i-1}, 0, 1)` (`o` = [`FractalParams::ridge_offset`],
//!   `g` = [`FractalParams::ridge_weight`]), the value is
//!   `sum_i a_i s_i / (o^2 * sum_i a_i)`: sharp ridges where the noise
//!   crosses zero, with detail concentrated on the ridges. In `[0, 1]` for
//!   any base noise. (Musgrave does not clamp `o - |n|`; the clamp only
//!   matters where `|n| > o` and keeps valleys flat instead of growing
//!   secondary ridges there, so offsets below 1 can be used to sharpen
//!   ridges of a low-amplitude noise.)
//!
//! Every octave gets its own seed (`seed.derive(i)`, through [`Reseed`]), so
//! octaves are decorrelated even with zero offsets. Octave coordinates
//! `f_i * p + offset_i` are computed in `f64` and handed to the noise's `f64`
//! path, so large coordinates keep full detail.
//!
//! # Gradients
//! The analytic gradient propagates through the sum: `grad = sum_i a_i f_i
//! grad Noise_i` for fBm, `sign(Noise_i)` times that for turbulence (the kink
//! at `Noise_i = 0` gets gradient 0), and the chain rule through the weights
//! for ridged. It is analytic when the base noise's is.
//!
//! # Periodicity
//! If the base noise is periodic with integer period `P` on an axis, the base
//! frequency is an integer and the lacunarity is an integer, the sum is
//! periodic with period `P` too: octave `i` sees `f_i (x + P) + o_i =
//! (f_i x + o_i) + f_i P`, an integer multiple of the noise's period. With
//! zero offsets or [`Offsets::Random`] (multiples of 1/256) the octave
//! coordinates are exact in `f64` on lattice-aligned grids, so the identity
//! holds bit for bit.
//!
//! # Antialiasing
//! [`Fractal::sample_filtered`] and [`Fractal::sample_grad_filtered`] take a filter width (the domain
//! distance between neighbouring samples) and drop the octaves whose frequency
//! exceeds the Nyquist limit `1 / (2 width)`, fading the last one in, as pbrt's
//! `FBm`/`Turbulence` do; dropped octaves are replaced by their mean
//! contribution so the average brightness does not change with distance.
//!
//! # Non-finite input
//! A NaN or infinite coordinate gives 0 with a zero gradient.

use super::params::{FractalKind, FractalParams, Offsets};
use super::FractalError;
use crate::field::{Field, GradVec, Line, Point, Reseed, ValueGrad};
use crate::hash::lowbias32 as hash32;
use crate::seed::Seed;
use glam::DVec4;
use std::sync::OnceLock;

#[derive(Clone, Debug)]
pub(super) struct Octave<N> {
    pub noise: N,
    pub freq: f64,
    pub amp: f32,
    /// Added to the octave coordinates (the first `DIM` components).
    pub offset: DVec4,
}

/// A fractal sum of a noise (fBm, turbulence or ridged multifractal).
///
/// Implements [`Field<P>`] whenever the base noise `N` does, for any
/// dimension. Output range: see [`FractalKind`] (assuming the base noise is
/// in `[-1, 1]`; in general fBm is bounded by the base noise's bound `B`,
/// turbulence by `[0, B]`).
///
/// ```
/// use proctex::fractal::{Fractal, FractalParams};
/// use proctex::field::{Field, Reseed};
/// use proctex::Seed;
/// # #[derive(Clone)] struct Sine(f64);
/// # impl Reseed for Sine { fn reseed(&self, s: Seed) -> Self { Sine((s.0 % 7) as f64) } }
/// # impl Field<glam::DVec2> for Sine { fn sample(&self, p: glam::Vec2) -> f32 { (p.x as f64 + self.0).sin() as f32 } }
/// let fbm = Fractal::new(Sine(0.0), Seed(1), FractalParams::fbm(5)).unwrap();
/// let v = fbm.sample(glam::Vec2::new(0.3, 0.7));
/// assert!((-1.0..=1.0).contains(&v));
/// ```
#[derive(Clone, Debug)]
pub struct Fractal<N> {
    pub(super) octaves: Vec<Octave<N>>,
    pub(super) params: FractalParams,
    seed: Seed,
    /// `1 / sum a_i` (times `1 / o^2` for ridged).
    pub(super) norm: f32,
    /// Mean of the per-octave term (`|n|` or `(o - |n|)^2`) of the base noise,
    /// used for octaves dropped by the filtered path; estimated on first use.
    mean_term: OnceLock<f32>,
}

/// The [`Offsets::Random`] shift of octave `i`: per axis a multiple of
/// 1/256 in `[0, 256)` hashed from the seed. Octave 0 is shifted too: with
/// it unshifted every seed shared the base lattice, whose zeros (gradient
/// noise vanishes at lattice nodes) correlated turbulence and ridged sums
/// of different seeds at 0.06-0.08.
fn random_offset(seed: Seed, i: u32) -> DVec4 {
    let s = seed.derive(1000 + u64::from(i)).hash32();
    let c = |k: u32| f64::from(hash32(s ^ k.wrapping_mul(0x9E37_79B9)) >> 16) / 256.0;
    DVec4::new(c(1), c(2), c(3), c(4))
}

/// FastNoise2's ping-pong fold of `x`: a triangle wave of period 2 in
/// `[0, 1]`, with its slope (`1` rising, `-1` falling).
#[inline]
pub(super) fn ping_pong(x: f32) -> (f32, f32) {
    let t = x - 2.0 * (x * 0.5).floor();
    if t < 1.0 {
        (t, 1.0)
    } else {
        (2.0 - t, -1.0)
    }
}

#[inline]
fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl<N: Reseed> Fractal<N> {
    /// A fractal sum of `noise`; octave `i` uses `noise.reseed(seed.derive(i))`.
    ///
    /// # Errors
    /// A [`FractalError`] naming the first parameter out of range.
    pub fn new(noise: N, seed: Seed, params: FractalParams) -> Result<Self, FractalError> {
        params.validate()?;
        let mut octaves = Vec::with_capacity(params.octaves as usize);
        let mut freq = params.frequency;
        let mut amp = 1.0f32;
        let mut amp_sum = 0.0f32;
        for i in 0..params.octaves {
            let offset = match &params.offsets {
                Offsets::Zero => DVec4::ZERO,
                Offsets::Random => random_offset(seed, i),
                Offsets::Custom(v) => v[i as usize].extend(0.0),
            };
            octaves.push(Octave {
                noise: noise.reseed(seed.derive(u64::from(i))),
                freq,
                amp,
                offset,
            });
            amp_sum += amp;
            freq *= params.lacunarity;
            amp *= params.gain;
        }
        let mut norm = 1.0 / amp_sum;
        if params.kind == FractalKind::Ridged {
            norm /= params.ridge_offset * params.ridge_offset;
        }
        Ok(Fractal {
            octaves,
            params,
            seed,
            norm,
            mean_term: OnceLock::new(),
        })
    }
}

impl<N> Fractal<N> {
    /// The parameters this sum was built with.
    #[must_use]
    pub fn params(&self) -> &FractalParams {
        &self.params
    }

    /// The seed this sum was built with.
    #[must_use]
    pub fn seed(&self) -> Seed {
        self.seed
    }

    /// The base noise of octave `i` (`None` past the last octave).
    #[must_use]
    pub fn octave_noise(&self, i: usize) -> Option<&N> {
        self.octaves.get(i).map(|o| &o.noise)
    }

    /// How many octaves (fractional: the last one partly) a filter of
    /// `width` domain units keeps: octaves with frequency below the Nyquist
    /// limit `1 / (2 width)`. `width <= 0` (or NaN) keeps all octaves.
    #[must_use]
    pub fn octaves_for_width(&self, width: f64) -> f64 {
        let all = f64::from(self.params.octaves);
        if width.is_nan() || width <= 0.0 {
            return all;
        }
        // f_0 F^n = 1 / (2 width)  =>  n = log_F(1 / (2 width f_0)); octave i
        // counts fully when i + 1 <= n.
        let n = (1.0 / (2.0 * width * self.params.frequency)).ln() / self.params.lacunarity.ln();
        n.clamp(0.0, all)
    }

    /// The octave coordinates of `p`: `p * f_i + offset_i`.
    #[inline]
    pub(super) fn octave_point<P: Point>(o: &Octave<N>, p: P) -> P {
        p * o.freq + P::from_dvec4(o.offset)
    }

    /// The core of every per-point evaluation: combines per-octave values
    /// and gradients. `keep` is the (fractional) number of octaves to
    /// evaluate; `octave(i)` returns octave `i`'s noise value and its
    /// gradient with respect to `p` (already multiplied by `f_i`).
    #[inline]
    fn combine<G: GradVec>(
        &self,
        keep: f64,
        mean_term: f32,
        mut octave: impl FnMut(&Octave<N>) -> (f32, G),
    ) -> (f32, G) {
        let full = keep.floor() as usize;
        let fade = smoothstep(0.3, 0.7, (keep - keep.floor()) as f32);
        let mut acc = Acc::default();
        for (i, oct) in self.octaves.iter().enumerate() {
            // Weight of the real noise in this octave: 1, the fade, or 0
            // (replaced by its mean).
            let w_real = if i < full {
                1.0
            } else if i == full {
                fade
            } else {
                0.0
            };
            let (n, dn) = if w_real > 0.0 {
                octave(oct)
            } else {
                (0.0, G::default())
            };
            self.add_octave(i, oct, w_real, mean_term, n, dn, &mut acc);
        }
        (acc.sum * self.norm, acc.grad * self.norm)
    }
    /// Adds octave `i` (noise value `n`, gradient `dn` already times `f_i`,
    /// real-noise weight `w_real`, mean term for the rest) to one sample's
    /// running state: the single formula of every gradient path, per point
    /// ([`Fractal::combine`]) and per row (`rows.rs`).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn add_octave<G: GradVec>(
        &self,
        i: usize,
        oct: &Octave<N>,
        w_real: f32,
        mean_term: f32,
        n: f32,
        dn: G,
        acc: &mut Acc<G>,
    ) {
        let o = self.params.ridge_offset;
        let g = self.params.ridge_weight;
        match self.params.kind {
            FractalKind::Fbm => {
                acc.sum += oct.amp * w_real * n;
                acc.grad = acc.grad + dn * (oct.amp * w_real);
            }
            FractalKind::Turbulence => {
                let sgn = if n > 0.0 {
                    1.0
                } else if n < 0.0 {
                    -1.0
                } else {
                    0.0
                };
                let t = w_real * n.abs() + (1.0 - w_real) * mean_term;
                acc.sum += oct.amp * t;
                acc.grad = acc.grad + dn * (oct.amp * w_real * sgn);
            }
            FractalKind::Ridged => {
                let sgn = if n > 0.0 {
                    1.0
                } else if n < 0.0 {
                    -1.0
                } else {
                    0.0
                };
                // Clamped at 0: valleys stay flat instead of growing
                // secondary ridges where |n| > o.
                let r = (o - n.abs()).max(0.0);
                let term = w_real * r * r + (1.0 - w_real) * mean_term;
                let dterm = dn * (-2.0 * r * sgn * w_real);
                let (w, dw) = if i == 0 {
                    (1.0, G::default())
                } else {
                    let x = g * acc.prev_s;
                    if x <= 0.0 {
                        (0.0, G::default())
                    } else if x >= 1.0 {
                        (1.0, G::default())
                    } else {
                        (x, acc.prev_ds * g)
                    }
                };
                let s = w * term;
                let ds = dterm * w + dw * term;
                acc.sum += oct.amp * s;
                acc.grad = acc.grad + ds * oct.amp;
                acc.prev_s = s;
                acc.prev_ds = ds;
            }
            FractalKind::PingPong => {
                let st = self.params.ping_pong_strength;
                let (t, dt) = ping_pong((n + 1.0) * st);
                let term = w_real * ((t - 0.5) * 2.0) + (1.0 - w_real) * mean_term;
                acc.sum += oct.amp * term;
                acc.grad = acc.grad + dn * (oct.amp * w_real * 2.0 * st * dt);
            }
        }
    }
}

/// One sample's running state in the octave loop: the sum and its gradient,
/// and (ridged) the previous octave's signal and its gradient. Starts at 0.
#[derive(Clone, Copy, Default)]
pub(super) struct Acc<G> {
    pub sum: f32,
    pub grad: G,
    pub prev_s: f32,
    pub prev_ds: G,
}

impl<N: Reseed> Reseed for Fractal<N> {
    fn reseed(&self, seed: Seed) -> Self {
        Fractal::new(
            self.octaves[0].noise.reseed(seed),
            seed,
            self.params.clone(),
        )
        .expect("parameters were validated when self was built")
    }
}

/// Fixed, irrational-ish sample positions for estimating the mean octave term.
fn mean_probe(k: u32) -> DVec4 {
    let h =
        |s: u32| f64::from(hash32(k.wrapping_mul(3).wrapping_add(s)) >> 8) / f64::from(1u32 << 24);
    DVec4::new(h(0), h(1), h(2), h(3)) * 64.0
}

const MEAN_PROBES: u32 = 512;

impl<N> Fractal<N> {
    fn estimate_mean(&self, sample: impl Fn(&N, DVec4) -> f32) -> f32 {
        let o = self.params.ridge_offset;
        let noise = &self.octaves[0].noise;
        let mut acc = 0.0f64;
        for k in 0..MEAN_PROBES {
            let n = sample(noise, mean_probe(k));
            let n = if n.is_finite() { n } else { 0.0 };
            acc += f64::from(match self.params.kind {
                FractalKind::Ridged => (o - n.abs()).max(0.0).powi(2),
                FractalKind::PingPong => {
                    (ping_pong((n + 1.0) * self.params.ping_pong_strength).0 - 0.5) * 2.0
                }
                _ => n.abs(),
            });
        }
        (acc / f64::from(MEAN_PROBES)) as f32
    }

    /// Value (and gradient when `want_grad`) at `p` with `keep` octaves.
    fn eval<P: Point>(&self, p: P, keep: f64, want_grad: bool) -> ValueGrad<P::G>
    where
        N: Field<P>,
    {
        if !p.is_finite() {
            return ValueGrad::constant(0.0);
        }
        let mean = if keep < f64::from(self.params.octaves) {
            *self
                .mean_term
                .get_or_init(|| self.estimate_mean(|n, q| n.sample64(P::from_dvec4(q))))
        } else {
            0.0
        };
        let (v, g) = self.combine(keep, mean, |o| {
            let q = Self::octave_point(o, p);
            if want_grad {
                let r = o.noise.sample_grad64(q);
                (r.value, r.grad * o.freq as f32)
            } else {
                (o.noise.sample64(q), P::G::default())
            }
        });
        ValueGrad::new(v, g)
    }

    /// The value at `p`, keeping only the octaves a filter of `width` domain
    /// units can represent (see [`Fractal::octaves_for_width`]); same range as
    /// [`Field::sample64`].
    #[must_use]
    pub fn sample_filtered<P: Point>(&self, p: P, width: f64) -> f32
    where
        N: Field<P>,
    {
        self.eval(p, self.octaves_for_width(width), false).value
    }

    /// Value and gradient at `p` with the octave limit of
    /// [`Fractal::sample_filtered`].
    #[must_use]
    pub fn sample_grad_filtered<P: Point>(&self, p: P, width: f64) -> ValueGrad<P::G>
    where
        N: Field<P>,
    {
        self.eval(p, self.octaves_for_width(width), true)
    }
}

impl<P: Point, N: Field<P> + Reseed> Field<P> for Fractal<N> {
    fn sample(&self, p: P::F32) -> f32 {
        self.sample64(P::from_f32(p))
    }
    fn sample64(&self, p: P) -> f32 {
        self.eval(p, f64::from(self.params.octaves), false).value
    }
    fn sample_grad(&self, p: P::F32) -> ValueGrad<P::G> {
        self.sample_grad64(P::from_f32(p))
    }
    fn sample_grad64(&self, p: P) -> ValueGrad<P::G> {
        self.eval(p, f64::from(self.params.octaves), true)
    }
    fn has_analytic_gradient(&self) -> bool {
        self.octaves[0].noise.has_analytic_gradient()
    }
    /// Each octave's row from the base noise's own line (its SIMD kernel)
    /// at `point(i) * f_i + offset_i` when that composes exactly
    /// ([`Line::then_affine`]), else from its point batch; summed with the
    /// per-point path's operations in its order (bit-identical).
    fn sample_line(&self, line: &Line<P>, out: &mut [f32]) {
        self.sum_line(
            line,
            out,
            |n, l, row| n.sample_line(l, row),
            |n, q, row| n.sample_points(q, row),
        );
    }
    fn sample_line_grad(&self, line: &Line<P>, out: &mut [ValueGrad<P::G>]) {
        self.sum_line_grad(
            line,
            out,
            |n, l, row| n.sample_line_grad(l, row),
            |n, q, row| n.sample_points_grad(q, row),
        );
    }
    fn sample_points(&self, points: &[P], out: &mut [f32]) {
        self.sum_points(points, out, |n, q, row| n.sample_points(q, row));
    }
    fn sample_points_grad(&self, points: &[P], out: &mut [ValueGrad<P::G>]) {
        self.sum_points_grad(points, out, |n, q, row| n.sample_points_grad(q, row));
    }
}

#[cfg(test)]
pub(crate) mod test_field {
    //! A smooth, seedable, optionally periodic test noise in `[-1, 1]`:
    //! a mean of sines of the lattice-wrapped coordinate.
    use super::*;
    use crate::field::{Field, Reseed, ValueGrad2, ValueGrad3};
    use crate::lattice::Cell;
    use glam::{DVec2, DVec3, Vec2, Vec3};
    use std::f64::consts::TAU;

    /// `(sin(kx X + a) + sin(ky Y + b) + sin(kx Y + kz X + c)) / 3` with
    /// `X = wrap(cell) + frac` (period `P` when `period > 0`).
    #[derive(Clone, Debug)]
    pub struct Sines {
        pub seed: Seed,
        pub period: u32,
    }

    impl Sines {
        fn params(&self) -> ([f64; 3], [f64; 3]) {
            let h = |k: u64| (self.seed.derive(k).0 >> 11) as f64 / (1u64 << 53) as f64;
            // With a period, wave numbers are multiples of TAU / P.
            let base = if self.period > 0 {
                TAU / f64::from(self.period)
            } else {
                1.7
            };
            let k = [
                base * (1.0 + (h(1) * 2.0).floor()),
                base * (1.0 + (h(2) * 2.0).floor()),
                base * (1.0 + (h(3) * 2.0).floor()),
            ];
            (k, [h(4) * TAU, h(5) * TAU, h(6) * TAU])
        }
        fn wrap(&self, c: i32, f: f32) -> f64 {
            let c = if self.period > 0 {
                (i64::from(c)).rem_euclid(i64::from(self.period))
            } else {
                i64::from(c)
            };
            c as f64 + f64::from(f)
        }
        pub fn eval(&self, x: f64, y: f64, z: f64) -> (f32, DVec3) {
            let (k, ph) = self.params();
            let a = k[0] * x + ph[0];
            let b = k[1] * y + ph[1];
            let c = k[0] * y + k[1] * x + k[2] * z + ph[2];
            let v = (a.sin() + b.sin() + c.sin()) / 3.0;
            let g = DVec3::new(
                k[0] * a.cos() + k[1] * c.cos(),
                k[1] * b.cos() + k[0] * c.cos(),
                k[2] * c.cos(),
            ) / 3.0;
            (v as f32, g)
        }
    }

    impl Reseed for Sines {
        fn reseed(&self, seed: Seed) -> Self {
            Sines {
                seed,
                period: self.period,
            }
        }
    }

    impl Field<DVec2> for Sines {
        fn sample(&self, p: Vec2) -> f32 {
            Field::<DVec2>::sample64(self, p.as_dvec2())
        }
        fn sample64(&self, p: DVec2) -> f32 {
            Field::<DVec2>::sample_grad64(self, p).value
        }
        fn sample_grad64(&self, p: DVec2) -> ValueGrad2 {
            let c = Cell::from_f64(p.to_array());
            let (v, g) = self.eval(
                self.wrap(c.cell[0], c.frac[0]),
                self.wrap(c.cell[1], c.frac[1]),
                0.0,
            );
            ValueGrad2::new(v, g.truncate().as_vec2())
        }
        fn has_analytic_gradient(&self) -> bool {
            true
        }
    }

    impl Field<DVec3> for Sines {
        fn sample(&self, p: Vec3) -> f32 {
            Field::<DVec3>::sample64(self, p.as_dvec3())
        }
        fn sample64(&self, p: DVec3) -> f32 {
            Field::<DVec3>::sample_grad64(self, p).value
        }
        fn sample_grad64(&self, p: DVec3) -> ValueGrad3 {
            let c = Cell::from_f64(p.to_array());
            let (v, g) = self.eval(
                self.wrap(c.cell[0], c.frac[0]),
                self.wrap(c.cell[1], c.frac[1]),
                self.wrap(c.cell[2], c.frac[2]),
            );
            ValueGrad3::new(v, g.as_vec3())
        }
        fn has_analytic_gradient(&self) -> bool {
            true
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_field::Sines;
    use super::*;
    use crate::field::ValueGrad2;
    use glam::{DVec2, DVec3, Vec2, Vec3};

    fn sines(period: u32) -> Sines {
        Sines {
            seed: Seed(0),
            period,
        }
    }

    fn points2(n: usize, scale: f64) -> impl Iterator<Item = DVec2> {
        (0..n).map(move |k| {
            let h = |s: u32| f64::from(hash32(k as u32 * 2 + s)) / f64::from(u32::MAX);
            DVec2::new(h(0) - 0.5, h(1) - 0.5) * scale
        })
    }

    fn points3(n: usize, scale: f64) -> impl Iterator<Item = DVec3> {
        (0..n).map(move |k| {
            let h = |s: u32| f64::from(hash32(k as u32 * 3 + s)) / f64::from(u32::MAX);
            DVec3::new(h(0) - 0.5, h(1) - 0.5, h(2) - 0.5) * scale
        })
    }

    const KINDS: [FractalKind; 4] = [
        FractalKind::Fbm,
        FractalKind::Turbulence,
        FractalKind::Ridged,
        FractalKind::PingPong,
    ];

    #[test]
    fn bad_params_are_named() {
        let e = |p: FractalParams| Fractal::new(sines(0), Seed(0), p).unwrap_err();
        let range = |e: FractalError| match e {
            FractalError::Range(r) => r.name,
            other => panic!("{other:?}"),
        };
        assert_eq!(range(e(FractalParams::fbm(0))), "octaves");
        assert_eq!(range(e(FractalParams::fbm(17))), "octaves");
        assert_eq!(
            range(e(FractalParams::fbm(3).with_lacunarity(1.0))),
            "lacunarity"
        );
        assert_eq!(
            range(e(FractalParams::fbm(3).with_lacunarity(f64::NAN))),
            "lacunarity"
        );
        assert_eq!(range(e(FractalParams::fbm(3).with_gain(0.0))), "gain");
        assert_eq!(range(e(FractalParams::fbm(3).with_gain(f32::NAN))), "gain");
        assert_eq!(
            range(e(FractalParams::fbm(3).with_frequency(-1.0))),
            "frequency"
        );
        assert_eq!(
            e(FractalParams::fbm(3).with_offsets(Offsets::Custom(vec![DVec3::ZERO; 2]))),
            FractalError::TooFewOffsets {
                given: 2,
                octaves: 3
            }
        );
        assert_eq!(
            e(FractalParams::fbm(2).with_offsets(Offsets::Custom(vec![DVec3::ZERO, DVec3::NAN]))),
            FractalError::NonFiniteOffset(1)
        );
        let msg = e(FractalParams::fbm(3).with_gain(2.0)).to_string();
        assert!(msg.contains("gain") && msg.contains("(0, 1]"), "{msg}");
    }

    #[test]
    fn one_octave_fbm_is_the_base_noise() {
        let f = Fractal::new(sines(0), Seed(5), FractalParams::fbm(1)).unwrap();
        let base = sines(0).reseed(Seed(5).derive(0));
        // Octave 0 is shifted too (by a seed-derived multiple of 1/256).
        let o = f.octaves[0].offset.truncate().truncate();
        assert_ne!(o, DVec2::ZERO);
        assert_eq!(o * 256.0, (o * 256.0).round());
        for p in points2(200, 20.0) {
            assert_eq!(
                Field::<DVec2>::sample64(&f, p),
                Field::<DVec2>::sample64(&base, p + o)
            );
        }
        let z = Fractal::new(
            sines(0),
            Seed(5),
            FractalParams::fbm(1).with_offsets(Offsets::Zero),
        )
        .unwrap();
        for p in points2(50, 20.0) {
            assert_eq!(
                Field::<DVec2>::sample64(&z, p),
                Field::<DVec2>::sample64(&base, p)
            );
        }
    }

    #[test]
    fn fbm_is_the_documented_sum() {
        let params = FractalParams::fbm(4).with_lacunarity(2.5).with_gain(0.6);
        let f = Fractal::new(sines(0), Seed(9), params.clone()).unwrap();
        for p in points3(100, 10.0) {
            let mut want = 0.0f64;
            let mut amp_sum = 0.0f64;
            for i in 0..4 {
                let oct = &f.octaves[i];
                let n = sines(0).reseed(Seed(9).derive(i as u64));
                let a = 0.6f64.powi(i as i32);
                assert!((f64::from(oct.amp) - a).abs() < 1e-6);
                want += a * f64::from(Field::<DVec3>::sample64(
                    &n,
                    p * 2.5f64.powi(i as i32) + oct.offset.truncate(),
                ));
                amp_sum += a;
            }
            let got = Field::<DVec3>::sample64(&f, p);
            assert!(
                (f64::from(got) - want / amp_sum).abs() < 1e-5,
                "{got} vs {}",
                want / amp_sum
            );
        }
    }

    #[test]
    fn ranges_hold_and_are_tight() {
        for kind in KINDS {
            let f = Fractal::new(
                sines(0),
                Seed(3),
                FractalParams::new(kind, 5).with_gain(0.7),
            )
            .unwrap();
            let (mut lo, mut hi) = (f32::MAX, f32::MIN);
            for p in points2(20_000, 200.0) {
                let v = Field::<DVec2>::sample64(&f, p);
                lo = lo.min(v);
                hi = hi.max(v);
            }
            match kind {
                FractalKind::Fbm | FractalKind::PingPong => assert!(
                    lo >= -1.0 && hi <= 1.0 && hi > 0.5 && lo < -0.5,
                    "{kind:?} {lo} {hi}"
                ),
                _ => assert!(lo >= 0.0 && hi <= 1.0 && hi > 0.6, "{kind:?} {lo} {hi}"),
            }
        }
    }

    fn check_grad2<F: Field<DVec2>>(f: &F, tol: f32) {
        let h = 1e-4;
        for p in points2(300, 8.0) {
            let g = f.sample_grad64(p);
            let fx =
                (f.sample64(p + DVec2::X * h) - f.sample64(p - DVec2::X * h)) as f64 / (2.0 * h);
            let fy =
                (f.sample64(p + DVec2::Y * h) - f.sample64(p - DVec2::Y * h)) as f64 / (2.0 * h);
            let fd = Vec2::new(fx as f32, fy as f32);
            // Skip the rare points at a turbulence/ridge kink.
            if (fd - g.grad).length() > tol * (1.0 + fd.length()) {
                let gp = f.sample_grad64(p + DVec2::splat(2.0 * h)).grad;
                assert!(
                    (gp - g.grad).length() > tol,
                    "at {p}: analytic {} vs fd {fd}",
                    g.grad
                );
            }
            assert_eq!(g.value, f.sample64(p));
        }
    }

    #[test]
    fn gradients_match_finite_differences_2d() {
        for kind in KINDS {
            let f = Fractal::new(sines(0), Seed(4), FractalParams::new(kind, 4)).unwrap();
            assert!(Field::<DVec2>::has_analytic_gradient(&f));
            check_grad2(&f, 2e-2);
        }
    }

    #[test]
    fn gradients_match_finite_differences_3d() {
        let h = 1e-4;
        for kind in KINDS {
            let f = Fractal::new(sines(0), Seed(4), FractalParams::new(kind, 4)).unwrap();
            let mut bad = 0;
            for p in points3(300, 8.0) {
                let g = Field::<DVec3>::sample_grad64(&f, p);
                let d = |e: DVec3| {
                    ((Field::<DVec3>::sample64(&f, p + e * h)
                        - Field::<DVec3>::sample64(&f, p - e * h)) as f64
                        / (2.0 * h)) as f32
                };
                let fd = Vec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z));
                if (fd - g.grad).length() > 2e-2 * (1.0 + fd.length()) {
                    bad += 1;
                }
            }
            // Kinks of |n| and of the ridged weight clamp are measure zero;
            // a handful of samples may straddle one.
            assert!(bad <= 3, "{kind:?}: {bad} of 300 gradients disagree");
        }
    }

    #[test]
    fn periodic_base_gives_bit_exact_periodic_sum() {
        for kind in KINDS {
            for offsets in [Offsets::Zero, Offsets::Random] {
                let params = FractalParams::new(kind, 6).with_offsets(offsets.clone());
                let f = Fractal::new(sines(4), Seed(11), params).unwrap();
                for j in 0..16 {
                    for i in 0..16 {
                        // Pixel centres of a 16x16 image of one period.
                        let p = DVec2::new((i as f64 + 0.5) / 4.0, (j as f64 + 0.5) / 4.0);
                        for shift in [
                            DVec2::new(4.0, 0.0),
                            DVec2::new(0.0, -8.0),
                            DVec2::new(12.0, 4.0),
                        ] {
                            let a = Field::<DVec2>::sample_grad64(&f, p);
                            let b = Field::<DVec2>::sample_grad64(&f, p + shift);
                            assert_eq!(
                                a.value.to_bits(),
                                b.value.to_bits(),
                                "{kind:?} {offsets:?} {p}"
                            );
                            assert_eq!(a.grad, b.grad);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn determinism_and_seed_sensitivity() {
        let a = Fractal::new(sines(0), Seed(1), FractalParams::fbm(5)).unwrap();
        let b = Fractal::new(sines(0), Seed(1), FractalParams::fbm(5)).unwrap();
        let c = Fractal::new(sines(0), Seed(2), FractalParams::fbm(5)).unwrap();
        let mut differ = 0;
        for p in points2(100, 50.0) {
            assert_eq!(
                Field::<DVec2>::sample64(&a, p).to_bits(),
                Field::<DVec2>::sample64(&b, p).to_bits()
            );
            if Field::<DVec2>::sample64(&a, p) != Field::<DVec2>::sample64(&c, p) {
                differ += 1;
            }
        }
        assert!(differ > 95);
        // Reseed gives the same field as building with that seed.
        let r = a.reseed(Seed(2));
        for p in points2(50, 50.0) {
            assert_eq!(
                Field::<DVec2>::sample64(&r, p),
                Field::<DVec2>::sample64(&c, p)
            );
        }
    }

    #[test]
    fn non_finite_input_gives_zero() {
        for kind in KINDS {
            let f = Fractal::new(sines(0), Seed(1), FractalParams::new(kind, 3)).unwrap();
            for p in [
                DVec2::NAN,
                DVec2::new(f64::INFINITY, 0.0),
                DVec2::new(0.0, f64::NEG_INFINITY),
            ] {
                assert_eq!(Field::<DVec2>::sample64(&f, p), 0.0);
                assert_eq!(
                    Field::<DVec2>::sample_grad64(&f, p),
                    ValueGrad2::constant(0.0)
                );
                assert_eq!(f.sample_filtered(p, 0.1), 0.0);
            }
            assert_eq!(Field::<DVec3>::sample64(&f, DVec3::NAN), 0.0);
        }
    }

    #[test]
    fn large_coordinates_stay_finite_and_in_range() {
        let f = Fractal::new(sines(0), Seed(1), FractalParams::fbm(8)).unwrap();
        for k in 0..100 {
            let v = Field::<DVec2>::sample64(&f, DVec2::new(1e9 + k as f64 * 0.013, -3e8));
            assert!(v.is_finite() && v.abs() <= 1.0);
        }
    }

    #[test]
    fn footprint_limits_octaves() {
        let f = Fractal::new(sines(0), Seed(1), FractalParams::fbm(8)).unwrap();
        // Width 0 keeps everything; frequency 2^i passes Nyquist while
        // 2^i < 1 / (2 w): w = 1/64 keeps 5 octaves (1..16 < 32).
        assert_eq!(f.octaves_for_width(0.0), 8.0);
        assert_eq!(f.octaves_for_width(f64::NAN), 8.0);
        assert!((f.octaves_for_width(1.0 / 64.0) - 5.0).abs() < 1e-12);
        assert_eq!(f.octaves_for_width(10.0), 0.0);
        for p in points2(100, 10.0) {
            // A tiny footprint is the unfiltered sum; a huge one is the mean (0 for fBm).
            assert_eq!(f.sample_filtered(p, 1e-9), Field::<DVec2>::sample64(&f, p));
            assert_eq!(f.sample_filtered(p, 1e3), 0.0);
            // Exactly 5 octaves = the sum of octaves 0..5 (fade of octave 5 is 0).
            let want: f32 = (0..5)
                .map(|i| {
                    let o = &f.octaves[i];
                    o.amp
                        * Field::<DVec2>::sample64(
                            &o.noise,
                            p * o.freq + DVec2::new(o.offset.x, o.offset.y),
                        )
                })
                .sum::<f32>()
                * f.norm;
            assert!((f.sample_filtered(p, 1.0 / 64.0) - want).abs() < 1e-6);
        }
    }

    #[test]
    fn footprint_keeps_turbulence_mean() {
        let f = Fractal::new(sines(0), Seed(1), FractalParams::turbulence(8)).unwrap();
        let n = 4000;
        let mean = |w: f64| {
            points2(n, 100.0)
                .map(|p| f64::from(f.sample_filtered(p, w)))
                .sum::<f64>()
                / n as f64
        };
        let (m_all, m_blur, m_flat) = (mean(0.0), mean(0.05), mean(100.0));
        assert!((m_all - m_blur).abs() < 0.03, "{m_all} {m_blur}");
        assert!((m_all - m_flat).abs() < 0.03, "{m_all} {m_flat}");
        // The fully filtered value is constant (the mean term).
        let p = DVec2::new(0.3, 0.4);
        assert!((f.sample_filtered(p, 100.0) - f.mean_term.get().unwrap()).abs() < 1e-6);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        #[test]
        fn ranges_hold_for_any_parameters(
            octaves in 1u32..=10,
            lacunarity in 1.2f64..4.0,
            gain in 0.05f32..=1.0,
            ridge_offset in 0.1f32..=2.0,
            ridge_weight in 0.0f32..=8.0,
            x in -1e4f64..1e4,
            y in -1e4f64..1e4,
            width in 0.0f64..2.0,
        ) {
            for kind in KINDS {
                let params = FractalParams { kind, octaves, lacunarity, gain, ridge_offset, ridge_weight, ..Default::default() };
                let f = Fractal::new(sines(0), Seed(7), params).unwrap();
                let p = DVec2::new(x, y);
                for v in [Field::<DVec2>::sample64(&f, p), f.sample_filtered(p, width)] {
                    match kind {
                        FractalKind::Fbm | FractalKind::PingPong => proptest::prop_assert!((-1.0..=1.0).contains(&v), "{kind:?} {v}"),
                        _ => proptest::prop_assert!((0.0..=1.0 + 1e-6).contains(&v), "{kind:?} {v}"),
                    }
                }
            }
        }
    }

    // The same properties on the real lattice noise (lecture Perlin).
    mod with_perlin {
        use super::*;
        use crate::fractal::presets;

        #[test]
        fn perlin_sums_have_fd_gradients() {
            for kind in KINDS {
                let f = presets::perlin2(Seed(8), FractalParams::new(kind, 4)).unwrap();
                let f3 = presets::perlin3(Seed(8), FractalParams::new(kind, 4)).unwrap();
                assert!(Field::<DVec2>::has_analytic_gradient(&f));
                let h = 1e-5;
                let mut bad = 0;
                for (p2, p3) in points2(300, 6.0).zip(points3(300, 6.0)) {
                    let g = Field::<DVec2>::sample_grad64(&f, p2).grad;
                    let d2 = |e: DVec2| {
                        ((Field::<DVec2>::sample64(&f, p2 + e * h)
                            - Field::<DVec2>::sample64(&f, p2 - e * h))
                            as f64
                            / (2.0 * h)) as f32
                    };
                    let fd = Vec2::new(d2(DVec2::X), d2(DVec2::Y));
                    let g3 = Field::<DVec3>::sample_grad64(&f3, p3).grad;
                    let d3 = |e: DVec3| {
                        ((Field::<DVec3>::sample64(&f3, p3 + e * h)
                            - Field::<DVec3>::sample64(&f3, p3 - e * h))
                            as f64
                            / (2.0 * h)) as f32
                    };
                    let fd3 = Vec3::new(d3(DVec3::X), d3(DVec3::Y), d3(DVec3::Z));
                    if (fd - g).length() > 2e-2 * (1.0 + fd.length()) {
                        bad += 1;
                    }
                    if (fd3 - g3).length() > 2e-2 * (1.0 + fd3.length()) {
                        bad += 1;
                    }
                }
                // Kinks of |n|, of the ridge clamp and of the weight clamp
                // are measure zero; allow a few straddling samples.
                assert!(bad <= 4, "{kind:?}: {bad} of 600 gradients disagree");
            }
        }

        #[test]
        fn perlin_sum_ranges() {
            for kind in KINDS {
                let f = presets::perlin2(Seed(2), FractalParams::new(kind, 5)).unwrap();
                let (mut lo, mut hi) = (f32::MAX, f32::MIN);
                for p in points2(20_000, 300.0) {
                    let v = Field::<DVec2>::sample64(&f, p);
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
                match kind {
                    FractalKind::Fbm | FractalKind::PingPong => {
                        assert!(lo >= -1.0 && hi <= 1.0 && hi - lo > 0.8, "{lo} {hi}")
                    }
                    _ => assert!(lo >= 0.0 && hi <= 1.0 && hi > 0.5, "{kind:?} {lo} {hi}"),
                }
            }
        }

        #[test]
        fn tileable_perlin_fbm_is_bit_exact_periodic() {
            let f = presets::fbm2_tileable(Seed(5), 4);
            for j in 0..32 {
                for i in 0..32 {
                    let p = DVec2::new((f64::from(i) + 0.5) / 8.0, (f64::from(j) + 0.5) / 8.0);
                    let a = Field::<DVec2>::sample_grad64(&f, p);
                    for shift in [DVec2::new(4.0, 0.0), DVec2::new(-8.0, 4.0)] {
                        let b = Field::<DVec2>::sample_grad64(&f, p + shift);
                        assert_eq!(a.value.to_bits(), b.value.to_bits(), "{p}");
                        assert_eq!(a.grad, b.grad);
                    }
                }
            }
        }

        /// Seeds 1..8 give pairwise uncorrelated fBm (|r| < 0.05, the
        /// README's promise), and seeds 1 and 2 every sum. With octave 0
        /// unshifted every seed shared the base lattice, where gradient
        /// noise vanishes, so turbulence and ridged of *every* pair of seeds
        /// correlated at 0.06-0.08.
        ///
        /// What remains for the folded sums is structural: `|n|` of a
        /// lattice gradient noise has a lattice-periodic variance (0 at
        /// every node), so two seeds whose octave-0 shifts are close modulo
        /// one cell share that pattern. Over seeds 1..8 the worst pairs are
        /// 0.085 (ridged) and 0.079 (turbulence, seeds 3 and 6; 0.076 with
        /// a 16x larger sample, so it is not sampling noise); the bound
        /// asserted is 0.1. Removing it needs a per-octave domain rotation,
        /// which would take the sums off the axis-aligned row kernels.
        #[test]
        fn seeds_1_to_8_are_pairwise_uncorrelated() {
            use crate::noise::testutil::{grid2, pearson};
            for kind in [
                FractalKind::Fbm,
                FractalKind::Turbulence,
                FractalKind::Ridged,
                FractalKind::PingPong,
            ] {
                let mut params = FractalParams::new(kind, 6);
                params.ridge_offset = 0.7;
                let grids: Vec<Vec<f32>> = (1..=8)
                    .map(|s| {
                        grid2(
                            &presets::perlin2(Seed(s), params.clone()).unwrap(),
                            256,
                            0.37,
                        )
                    })
                    .collect();
                let bound = if kind == FractalKind::Fbm { 0.05 } else { 0.1 };
                let mut worst = 0.0f64;
                for a in 0..8 {
                    for b in a + 1..8 {
                        let r = pearson(&grids[a], &grids[b]);
                        assert!(
                            r.abs() < bound,
                            "{kind:?} seeds {} and {}: r = {r}",
                            a + 1,
                            b + 1
                        );
                        worst = worst.max(r.abs());
                    }
                }
                let r12 = pearson(&grids[0], &grids[1]);
                assert!(r12.abs() < 0.05, "{kind:?} seeds 1 and 2: r = {r12}");
                eprintln!(
                    "{kind:?}: worst pairwise seed correlation {worst:.4}, seeds 1/2 {r12:.4}"
                );
            }
        }

        /// Ping-pong is FastNoise2's sum: `(fold((n + 1) s) - 1/2) 2`
        /// per octave, weighted by the amplitudes and normalised.
        #[test]
        fn ping_pong_is_the_documented_sum() {
            assert_eq!(ping_pong(0.25), (0.25, 1.0));
            assert_eq!(ping_pong(1.5), (0.5, -1.0));
            assert_eq!(ping_pong(2.0), (0.0, 1.0));
            assert_eq!(ping_pong(3.75), (0.25, -1.0));
            let mut params = FractalParams::new(FractalKind::PingPong, 4).with_gain(0.6);
            params.ping_pong_strength = 1.7;
            let f = presets::perlin2(Seed(4), params).unwrap();
            for p in points2(200, 30.0) {
                let (mut want, mut amps) = (0.0f64, 0.0f64);
                for o in &f.octaves {
                    let n = Field::<DVec2>::sample64(
                        &o.noise,
                        p * o.freq + o.offset.truncate().truncate(),
                    );
                    let t = ping_pong((n + 1.0) * 1.7).0;
                    want += f64::from(o.amp) * f64::from((t - 0.5) * 2.0);
                    amps += f64::from(o.amp);
                }
                let got = Field::<DVec2>::sample64(&f, p);
                assert!(
                    (f64::from(got) - want / amps).abs() < 1e-5,
                    "{got} {}",
                    want / amps
                );
            }
        }

        #[test]
        fn perlin_sums_are_deterministic_and_seeded() {
            let a = presets::fbm2(Seed(1));
            let b = presets::fbm2(Seed(1));
            let c = presets::fbm2(Seed(2));
            let (mut sa, mut sc, mut sac, mut sc2, mut sa2) = (0.0, 0.0, 0.0, 0.0, 0.0);
            let n = 64 * 64;
            for k in 0..n {
                let p = DVec2::new(f64::from(k % 64) * 0.37, f64::from(k / 64) * 0.37);
                let (va, vb, vc) = (
                    Field::<DVec2>::sample64(&a, p),
                    Field::<DVec2>::sample64(&b, p),
                    Field::<DVec2>::sample64(&c, p),
                );
                assert_eq!(va.to_bits(), vb.to_bits());
                let (va, vc) = (f64::from(va), f64::from(vc));
                sa += va;
                sc += vc;
                sac += va * vc;
                sa2 += va * va;
                sc2 += vc * vc;
            }
            let n = f64::from(n);
            let cov = sac / n - sa / n * sc / n;
            let r =
                cov / ((sa2 / n - (sa / n).powi(2)).sqrt() * (sc2 / n - (sc / n).powi(2)).sqrt());
            assert!(r.abs() < 0.1, "seed correlation {r}");
        }
    }

    /// The batch gradient rows (`fill_row_grad`) against the per-point
    /// `sample_grad64`, bit for bit, at every SIMD level.
    mod grad_rows {
        use super::*;
        use crate::field::Line;
        use crate::interp::Interp;
        use crate::lattice::Period;
        use crate::noise::improved::{ImprovedParams, ImprovedPerlin};
        use crate::noise::perlin::{Perlin, PerlinParams};
        use crate::noise::value::{ValueNoise, ValueParams};
        use crate::simd::lattice::line_grad_at;
        use proptest::prelude::*;

        /// The value's and the gradient's bits.
        fn bits<G: GradVec>(g: &ValueGrad<G>) -> Vec<u32> {
            std::iter::once(g.value.to_bits())
                .chain((0..G::DIM).map(|k| g.grad.axis(k).to_bits()))
                .collect()
        }

        /// Lattice noises whose kernel description the level-forced rows
        /// take.
        trait Kern<const D: usize> {
            fn kern(&self) -> &crate::kernel::Lattice<D>;
        }
        impl<const D: usize> Kern<D> for Perlin<D> {
            fn kern(&self) -> &crate::kernel::Lattice<D> {
                self.kernel()
            }
        }
        impl<const D: usize> Kern<D> for ImprovedPerlin<D> {
            fn kern(&self) -> &crate::kernel::Lattice<D> {
                self.kernel()
            }
        }
        impl<const D: usize> Kern<D> for ValueNoise<D> {
            fn kern(&self) -> &crate::kernel::Lattice<D> {
                self.kernel()
            }
        }

        /// `line` at every level (octave rows forced to that level) and
        /// through the public `sample_line_grad` equals `sample_grad64` per
        /// point.
        fn check<const D: usize, P: Point, N: Kern<D> + Field<P> + Reseed>(
            f: &Fractal<N>,
            line: Line<P>,
            n: usize,
        ) {
            let nan = ValueGrad::new(f32::NAN, P::G::from_fn(|_| f32::NAN));
            let want: Vec<_> = (0..n)
                .map(|i| bits(&f.sample_grad64(line.point(i))))
                .collect();
            let mut out = vec![nan; n];
            f.sample_line_grad(&line, &mut out);
            let got: Vec<_> = out.iter().map(bits).collect();
            assert_eq!(got, want, "sample_line_grad along {line:?}");
            for level in crate::simd::tested_levels() {
                out.fill(nan);
                f.sum_line_grad(
                    &line,
                    &mut out,
                    |nz, l, row| line_grad_at(nz.kern(), level, &l.to_d(), row),
                    |nz, q, row| nz.sample_points_grad(q, row),
                );
                let got: Vec<_> = out.iter().map(bits).collect();
                assert_eq!(got, want, "{level:?} along {line:?}");
            }
        }

        /// [`check`] for 2D lines along x.
        fn check2<N: Kern<2> + Field<DVec2> + Reseed>(
            f: &Fractal<N>,
            origin: DVec2,
            dx: f64,
            n: usize,
        ) {
            check(f, Line::along_x(origin, dx), n);
        }

        /// [`check`] for 3D lines along `step`.
        fn check3<N: Kern<3> + Field<DVec3> + Reseed>(
            f: &Fractal<N>,
            origin: DVec3,
            step: DVec3,
            n: usize,
        ) {
            check(f, Line::new(origin, step), n);
        }

        /// Ordinary, negative, huge (~1e9), beyond-f32 and non-finite
        /// coordinates, and both zeros.
        fn coord() -> impl Strategy<Value = f64> {
            prop_oneof![
                6 => -50.0f64..50.0,
                2 => -3e9f64..3e9,
                1 => prop_oneof![1e39f64..1e40, -1e40f64..-1e39],
                1 => prop_oneof![
                    Just(0.0f64),
                    Just(-0.0f64),
                    Just(f64::NAN),
                    Just(f64::INFINITY),
                    Just(f64::NEG_INFINITY),
                    Just(1e308),
                ],
            ]
        }

        fn step() -> impl Strategy<Value = f64> {
            prop_oneof![
                4 => -0.3f64..0.3,
                2 => 0.001f64..0.02,
                2 => -2.0f64..2.0,
                1 => prop_oneof![Just(0.0f64), Just(-0.0f64), 1e8f64..1e10, Just(f64::NAN)],
            ]
        }

        /// Every kind, octave count, lacunarity, gain, offsets mode (custom
        /// offsets with negative zeros) and ridge setting.
        fn params() -> impl Strategy<Value = FractalParams> {
            (
                0usize..4,
                1u32..7,
                prop_oneof![Just(1.0f64), Just(0.37), 0.01f64..4.0],
                prop_oneof![Just(2.0f64), 1.5f64..3.0],
                prop_oneof![Just(0.5f32), 0.3f32..1.0],
                0usize..3,
                proptest::collection::vec(
                    prop_oneof![3 => -300.0f64..300.0, 1 => Just(-0.0f64), 1 => Just(0.0f64)],
                    18,
                ),
                0.5f32..1.2,
                prop_oneof![Just(2.0f32), 0.0f32..8.0],
                prop_oneof![Just(2.0f32), 0.1f32..8.0],
            )
                .prop_map(|(k, oct, f, lac, gain, om, c, ro, rw, pp)| {
                    let offsets = match om {
                        0 => Offsets::Zero,
                        1 => Offsets::Random,
                        _ => Offsets::Custom(
                            c.chunks(3).map(|v| DVec3::new(v[0], v[1], v[2])).collect(),
                        ),
                    };
                    FractalParams {
                        ridge_offset: ro,
                        ridge_weight: rw,
                        ping_pong_strength: pp,
                        ..FractalParams::new(KINDS[k], oct)
                            .with_frequency(f)
                            .with_lacunarity(lac)
                            .with_gain(gain)
                            .with_offsets(offsets)
                    }
                })
        }

        fn perlin<const D: usize>(amp: f32, freq: f64, period: u32) -> Perlin<D> {
            Perlin::new(PerlinParams {
                frequency: freq,
                period: Period::splat(period),
                value_amplitude: amp,
                ..Default::default()
            })
            .unwrap()
        }

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(96))]
            #[test]
            fn grad_rows_2d_equal_per_point_bit_for_bit(
                seed in 0u64..1000, params in params(), x0 in coord(), y in coord(),
                dx in step(), n in 0usize..48, base in 0usize..4,
                amp in prop_oneof![Just(0.0f32), 0.0f32..1.0], period in prop_oneof![Just(0u32), 1u32..9],
                k in 0usize..6,
            ) {
                let o = DVec2::new(x0, y);
                match base {
                    0 | 1 => check2(&Fractal::new(perlin::<2>(amp, 1.0, period), Seed(seed), params).unwrap(), o, dx, n),
                    2 => check2(&Fractal::new(ImprovedPerlin::<2>::new(ImprovedParams { period: Period::splat(period), ..Default::default() }).unwrap(), Seed(seed), params).unwrap(), o, dx, n),
                    _ => check2(&Fractal::new(ValueNoise::<2>::new(ValueParams { interp: Interp::ALL[k], ..Default::default() }).unwrap(), Seed(seed), params).unwrap(), o, dx, n),
                }
            }

            #[test]
            fn grad_rows_3d_equal_per_point_bit_for_bit(
                seed in 0u64..1000, params in params(), x0 in coord(), y in coord(),
                z in coord(), dx in step(), sy in prop_oneof![3 => Just(0.0f64), 1 => Just(-0.0f64), 1 => -0.5f64..0.5],
                sz in prop_oneof![3 => Just(0.0f64), 1 => Just(-0.0f64), 1 => -0.5f64..0.5],
                n in 0usize..40, base in 0usize..3,
                amp in prop_oneof![Just(0.0f32), 0.0f32..1.0], period in prop_oneof![Just(0u32), 1u32..9],
                k in 0usize..6,
            ) {
                let (o, st) = (DVec3::new(x0, y, z), DVec3::new(dx, sy, sz));
                match base {
                    0 => check3(&Fractal::new(perlin::<3>(amp, 1.0, period), Seed(seed), params).unwrap(), o, st, n),
                    1 => check3(&Fractal::new(ImprovedPerlin::<3>::new(ImprovedParams { period: Period::splat(period), ..Default::default() }).unwrap(), Seed(seed), params).unwrap(), o, st, n),
                    _ => check3(&Fractal::new(ValueNoise::<3>::new(ValueParams { interp: Interp::ALL[k], ..Default::default() }).unwrap(), Seed(seed), params).unwrap(), o, st, n),
                }
            }
        }

        /// Rows over a tileable sum (lattice-aligned, across the period
        /// seam), a long row (many kernel chunks), and rows through zeros
        /// of the octave noises (integer points with zero offsets, where
        /// turbulence's and ridged's sign is 0).
        #[test]
        fn tileable_long_and_zero_rows() {
            use crate::fractal::presets;
            let t = presets::fbm2_tileable(Seed(5), 4);
            for y in [0.0, -0.0, 0.125, 3.9375, 4.0] {
                check2(&t, DVec2::new(-4.0, y), 1.0 / 64.0, 600);
            }
            for kind in KINDS {
                let z = FractalParams::new(kind, 5).with_offsets(Offsets::Zero);
                let f = Fractal::new(perlin::<2>(0.0, 1.0, 0), Seed(3), z.clone()).unwrap();
                check2(&f, DVec2::new(-3.0, 2.0), 0.5, 64);
                check2(&f, DVec2::new(-0.0, -0.0), -0.0, 8);
                let f = Fractal::new(perlin::<3>(0.0, 1.0, 0), Seed(3), z).unwrap();
                check3(
                    &f,
                    DVec3::new(-3.0, 2.0, -0.0),
                    DVec3::new(0.5, 0.0, -0.0),
                    64,
                );
                let f = presets::perlin2(Seed(9), FractalParams::new(kind, 6)).unwrap();
                check2(&f, DVec2::new(-123.4, 56.7), 0.013, 2048);
            }
        }

        /// The row gradients are the analytic gradient: they agree with a
        /// central finite difference of the row values (away from the
        /// measure-zero kinks of turbulence and ridged).
        #[test]
        fn row_gradients_match_finite_differences() {
            use crate::fractal::presets;
            let h = 1e-5;
            for kind in KINDS {
                let f = presets::perlin2(Seed(8), FractalParams::new(kind, 4)).unwrap();
                let (o, dx, n) = (DVec2::new(-2.3, 1.7), 0.021, 300);
                let mut g = vec![ValueGrad2::default(); n];
                let step = DVec2::new(dx, 0.0);
                f.sample_line_grad(&Line::new(o, step), &mut g);
                let (mut lo, mut hi) = (vec![0.0; n], vec![0.0; n]);
                f.fill_row(o - DVec2::X * h, step, &mut lo);
                f.fill_row(o + DVec2::X * h, step, &mut hi);
                let mut bad = 0;
                for i in 0..n {
                    let p = DVec2::new(o.x + i as f64 * dx, o.y);
                    let fy = (Field::<DVec2>::sample64(&f, p + DVec2::Y * h)
                        - Field::<DVec2>::sample64(&f, p - DVec2::Y * h))
                        as f64
                        / (2.0 * h);
                    let fx = (hi[i] - lo[i]) as f64 / (2.0 * h);
                    let fd = Vec2::new(fx as f32, fy as f32);
                    if (fd - g[i].grad).length() > 2e-2 * (1.0 + fd.length()) {
                        bad += 1;
                    }
                }
                assert!(bad <= 3, "{kind:?}: {bad} of {n} row gradients disagree");
            }
        }
    }
}
