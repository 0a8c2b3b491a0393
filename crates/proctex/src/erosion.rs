//! Terrain erosion on a height grid: hydraulic droplet erosion followed by
//! thermal erosion, deterministic for any thread count, like the
//! reaction-diffusion runs ([`crate::reaction`]) a simulation computed once
//! and then sampled as a table.
//!
//! **Hydraulic** (Beyer 2015, "Implementation of a method for hydraulic
//! erosion", as popularised by Lague): `droplets` water drops start at
//! positions drawn from the seed with the integer hash and run one after
//! another (so the result does not depend on threads). Each step a drop
//! moves one texel along `dir = inertia dir_old - (1 - inertia) grad h`
//! (bilinear gradient), its capacity is `max(-dh, min_slope) speed water
//! capacity`; below capacity it erodes `erosion x` the deficit (never more
//! than the height drop) from a disc of `radius` texels, above it deposits
//! `deposition x` the excess bilinearly at its cell; then `speed =
//! sqrt(max(speed^2 + dh gravity, 0))` and `water *= 1 - evaporation`. A
//! drop dies after `lifetime` steps, when it stops, or when it leaves a
//! non-periodic grid.
//!
//! **Thermal** (Musgrave, Kolb and Mace 1989): `thermal_iterations` sweeps
//! over the 8-neighbourhood; between neighbours `i, j` at distance `L` (1
//! or sqrt 2 texels) material `k max(0, h_i - h_j - talus L)` flows from `i`
//! to `j` (`k = 1/9`: a lone spike never overshoots). Each sweep reads only
//! the previous grid and every pair's flux is the same expression seen from
//! both cells, so sweeps run in parallel bit-identically and conserve the
//! total up to rounding. Slopes above `talus` (height per texel) relax
//! toward it.
//!
//! The grid is periodic (`periodic = true`: neighbours and drops wrap, the
//! result tiles) or bounded (neighbours outside are absent, drops stop at
//! the edge). Heights are in the input's units; a non-finite input height
//! counts as 0.

use crate::hash::{hash2, to_unit};
use crate::param::{Range, RangeError};
use crate::Seed;
use rayon::prelude::*;

/// The erosion parameters. [`Erosion::DEFAULT`] is a moderate terrain pass
/// on a 256 x 256 grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Erosion {
    /// Number of water drops (0 skips hydraulic erosion); range
    /// [`Erosion::DROPLETS`].
    pub droplets: u32,
    /// Maximum steps of a drop's life (texels travelled).
    pub lifetime: u32,
    /// How much a drop keeps its direction, in `[0, 1]` (0: follows the
    /// slope; 0.05 is typical).
    pub inertia: f64,
    /// Sediment capacity factor (4: typical).
    pub capacity: f64,
    /// Fraction of the excess sediment deposited per step, `[0, 1]`.
    pub deposition: f64,
    /// Fraction of the free capacity eroded per step, `[0, 1]`.
    pub erosion: f64,
    /// Fraction of water evaporated per step, `[0, 1]`.
    pub evaporation: f64,
    /// Erosion brush radius in texels (1: the drop's cell only).
    pub radius: u32,
    /// Heights per texel that count as a drop (`gravity` in the speed
    /// update, 4: typical).
    pub gravity: f64,
    /// Thermal sweeps (0 skips thermal erosion).
    pub thermal_iterations: u32,
    /// The stable height difference between adjacent texels (the talus
    /// slope in height units per texel), `>= 0`.
    pub talus: f64,
}

impl Erosion {
    /// Defaults: 20 000 drops of 30 steps, inertia 0.05, capacity 4,
    /// deposition and erosion 0.3, evaporation 0.01, brush radius 3,
    /// gravity 4; 20 thermal sweeps at talus 0.004 height per texel.
    pub const DEFAULT: Erosion = Erosion {
        droplets: 20_000,
        lifetime: 30,
        inertia: 0.05,
        capacity: 4.0,
        deposition: 0.3,
        erosion: 0.3,
        evaporation: 0.01,
        radius: 3,
        gravity: 4.0,
        thermal_iterations: 20,
        talus: 0.004,
    };
    /// The range of [`Erosion::droplets`].
    pub const DROPLETS: Range = Range::closed(0.0, 1e7);
    /// The range of [`Erosion::lifetime`].
    pub const LIFETIME: Range = Range::closed(1.0, 1000.0);
    /// The range of the unit fractions (inertia, deposition, erosion,
    /// evaporation).
    pub const FRACTION: Range = Range::closed(0.0, 1.0);
    /// The range of [`Erosion::capacity`] and [`Erosion::gravity`].
    pub const FACTOR: Range = Range::closed(0.0, 1e3);
    /// The range of [`Erosion::radius`].
    pub const RADIUS: Range = Range::closed(1.0, 8.0);
    /// The range of [`Erosion::thermal_iterations`].
    pub const THERMAL_ITERATIONS: Range = Range::closed(0.0, 1e5);
    /// The range of [`Erosion::talus`].
    pub const TALUS: Range = Range::closed(0.0, 1e9);
    /// The range of a grid side.
    pub const SIDE: Range = Range::closed(4.0, 4096.0);

    /// Checks every parameter against its range.
    ///
    /// # Errors
    /// [`RangeError`] naming the parameter.
    pub fn validate(&self) -> Result<(), RangeError> {
        Self::DROPLETS.check("droplets", f64::from(self.droplets))?;
        Self::LIFETIME.check("lifetime", f64::from(self.lifetime))?;
        Self::FRACTION.check("inertia", self.inertia)?;
        Self::FACTOR.check("capacity", self.capacity)?;
        Self::FRACTION.check("deposition", self.deposition)?;
        Self::FRACTION.check("erosion", self.erosion)?;
        Self::FRACTION.check("evaporation", self.evaporation)?;
        Self::RADIUS.check("radius", f64::from(self.radius))?;
        Self::FACTOR.check("gravity", self.gravity)?;
        Self::THERMAL_ITERATIONS.check("thermal_iterations", f64::from(self.thermal_iterations))?;
        Self::TALUS.check("talus", self.talus)
    }

    /// Erodes the `side x side` grid `h` (row-major, row 0 first) in
    /// place: hydraulic, then thermal. `progress` is called with the work
    /// done so far out of [`Erosion::work`].
    ///
    /// # Errors
    /// [`RangeError`] for a parameter or the side out of range.
    ///
    /// # Panics
    /// When `h.len() != side * side`.
    pub fn run(
        &self,
        h: &mut [f32],
        side: usize,
        periodic: bool,
        seed: Seed,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(), RangeError> {
        self.validate()?;
        Self::SIDE.check("size", side as f64)?;
        assert_eq!(h.len(), side * side, "the grid must have side^2 heights");
        for v in h.iter_mut() {
            if !v.is_finite() {
                *v = 0.0;
            }
        }
        let g = Grid { side, periodic };
        let mut done = 0u64;
        let chunk = 1000;
        let brush = self.brush();
        for start in (0..self.droplets).step_by(chunk) {
            for d in start..(start + chunk as u32).min(self.droplets) {
                self.droplet(&g, h, &brush, seed, d);
            }
            done += u64::from((start + chunk as u32).min(self.droplets) - start);
            progress(done);
        }
        let mut next = vec![0.0f32; h.len()];
        for _ in 0..self.thermal_iterations {
            self.thermal_sweep(&g, h, &mut next);
            h.copy_from_slice(&next);
            done += 1;
            progress(done);
        }
        Ok(())
    }

    /// The units of [`Erosion::run`]'s progress: one per drop and one per
    /// thermal sweep.
    #[must_use]
    pub fn work(&self) -> u64 {
        u64::from(self.droplets) + u64::from(self.thermal_iterations)
    }

    /// Offsets and normalised weights `max(0, r - |d|)` of the brush.
    fn brush(&self) -> Vec<(i64, i64, f32)> {
        let r = i64::from(self.radius);
        let mut b = Vec::new();
        for dy in -r + 1..r {
            for dx in -r + 1..r {
                let w = (r as f64 - ((dx * dx + dy * dy) as f64).sqrt()).max(0.0);
                if w > 0.0 {
                    b.push((dx, dy, w));
                }
            }
        }
        let sum: f64 = b.iter().map(|t| t.2).sum();
        b.into_iter()
            .map(|(x, y, w)| (x, y, (w / sum) as f32))
            .collect()
    }

    /// One drop's life.
    fn droplet(&self, g: &Grid, h: &mut [f32], brush: &[(i64, i64, f32)], seed: Seed, d: u32) {
        let n = g.side as f32;
        let s = seed.hash32();
        let mut pos = [
            to_unit(hash2(s, d as i32, 0)) * n,
            to_unit(hash2(s, d as i32, 1)) * n,
        ];
        let mut dir = [0.0f32; 2];
        let (mut speed, mut water, mut sediment) = (1.0f32, 1.0f32, 0.0f32);
        let inertia = self.inertia as f32;
        for _ in 0..self.lifetime {
            let (h0, grad) = g.height_grad(h, pos);
            dir = [
                dir[0] * inertia - grad[0] * (1.0 - inertia),
                dir[1] * inertia - grad[1] * (1.0 - inertia),
            ];
            let len = dir[0].hypot(dir[1]);
            if !len.is_finite() || len <= 1e-12 {
                break;
            }
            dir = [dir[0] / len, dir[1] / len];
            let cell = pos;
            let mut next = [pos[0] + dir[0], pos[1] + dir[1]];
            if g.periodic {
                next = [next[0].rem_euclid(n), next[1].rem_euclid(n)];
            } else if !(0.0..n - 1.0).contains(&next[0]) || !(0.0..n - 1.0).contains(&next[1]) {
                break;
            }
            let (h1, _) = g.height_grad(h, next);
            let dh = h1 - h0;
            let cap = (-dh).max(0.01) * speed * water * self.capacity as f32;
            if sediment > cap || dh > 0.0 {
                // Uphill: fill the pit behind (at most dh); else drop the excess.
                let amount = if dh > 0.0 {
                    dh.min(sediment)
                } else {
                    (sediment - cap) * self.deposition as f32
                };
                sediment -= amount;
                g.deposit(h, cell, amount);
            } else {
                let amount = ((cap - sediment) * self.erosion as f32).min(-dh);
                let (cx, cy) = (cell[0].floor() as i64, cell[1].floor() as i64);
                for &(bx, by, w) in brush {
                    if let Some(i) = g.index(cx + bx, cy + by) {
                        h[i] -= amount * w;
                        sediment += amount * w;
                    }
                }
            }
            speed = (speed * speed + dh * self.gravity as f32).max(0.0).sqrt();
            water *= 1.0 - self.evaporation as f32;
            pos = next;
            if water < 1e-4 {
                break;
            }
        }
    }

    /// One thermal sweep from `h` into `out`, rows in parallel.
    fn thermal_sweep(&self, g: &Grid, h: &[f32], out: &mut [f32]) {
        const K: f32 = 1.0 / 9.0;
        let talus = self.talus as f32;
        let diag = talus * std::f32::consts::SQRT_2;
        let side = g.side;
        out.par_chunks_mut(side).enumerate().for_each(|(y, row)| {
            for (x, o) in row.iter_mut().enumerate() {
                let hi = h[y * side + x];
                let mut flux = 0.0f32;
                for (dx, dy) in NEIGHBOURS {
                    let Some(j) = g.index(x as i64 + dx, y as i64 + dy) else {
                        continue;
                    };
                    let t = if dx != 0 && dy != 0 { diag } else { talus };
                    let hj = h[j];
                    // Out of i minus into i: the same two terms at j, swapped.
                    flux += K * (hi - hj - t).max(0.0) - K * (hj - hi - t).max(0.0);
                }
                *o = hi - flux;
            }
        });
    }
}

impl Default for Erosion {
    fn default() -> Self {
        Erosion::DEFAULT
    }
}

const NEIGHBOURS: [(i64, i64); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// A square grid's addressing.
struct Grid {
    side: usize,
    periodic: bool,
}

impl Grid {
    /// The index of texel `(x, y)`, wrapped or None outside.
    fn index(&self, x: i64, y: i64) -> Option<usize> {
        let n = self.side as i64;
        if self.periodic {
            Some((y.rem_euclid(n) * n + x.rem_euclid(n)) as usize)
        } else if (0..n).contains(&x) && (0..n).contains(&y) {
            Some((y * n + x) as usize)
        } else {
            None
        }
    }

    /// The four texels around `p` (texel `i` at integer `i`) and the
    /// bilinear weights.
    fn corners(&self, p: [f32; 2]) -> ([usize; 4], f32, f32) {
        let (x, y) = (p[0].floor(), p[1].floor());
        let (u, v) = (p[0] - x, p[1] - y);
        let (x, y) = (x as i64, y as i64);
        let c = |dx: i64, dy: i64| {
            let n = self.side as i64;
            self.index(x + dx, y + dy).unwrap_or_else(|| {
                ((y + dy).clamp(0, n - 1) * n + (x + dx).clamp(0, n - 1)) as usize
            })
        };
        ([c(0, 0), c(1, 0), c(0, 1), c(1, 1)], u, v)
    }

    /// Bilinear height and gradient at `p`.
    fn height_grad(&self, h: &[f32], p: [f32; 2]) -> (f32, [f32; 2]) {
        let ([a, b, c, d], u, v) = self.corners(p);
        let (a, b, c, d) = (h[a], h[b], h[c], h[d]);
        let gx = (b - a) * (1.0 - v) + (d - c) * v;
        let gy = (c - a) * (1.0 - u) + (d - b) * u;
        let hv = a * (1.0 - u) * (1.0 - v) + b * u * (1.0 - v) + c * (1.0 - u) * v + d * u * v;
        (hv, [gx, gy])
    }

    /// Adds `amount` bilinearly around `p`.
    fn deposit(&self, h: &mut [f32], p: [f32; 2], amount: f32) {
        let ([a, b, c, d], u, v) = self.corners(p);
        h[a] += amount * (1.0 - u) * (1.0 - v);
        h[b] += amount * u * (1.0 - v);
        h[c] += amount * (1.0 - u) * v;
        h[d] += amount * u * v;
    }
}

#[cfg(test)]
mod tests;
