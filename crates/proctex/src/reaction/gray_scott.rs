//! The Gray-Scott model (Pearson 1993, "Complex patterns in a simple
//! system"):
//!
//! ```text
//!   du/dt = Du L u - u v^2 + feed (1 - u)
//!   dv/dt = Dv L v + u v^2 - (feed + kill) v
//! ```
//!
//! on a periodic grid of unit spacing (L the 9-point Laplacian of
//! [`super::grid`]). The grid starts at `u = 1, v = 0` with `seeds` small
//! squares (side `2r + 1`, `r = clamp(min(w, h) / 16, 3, 10)`) of
//! `u = 1/2, v = 1/4` (plus 1% noise on `v`) at positions drawn from
//! the seed. Feed and kill select the pattern: spots (~0.035, 0.065),
//! stripes/worms (~0.06, 0.062), labyrinths (~0.029, 0.057).
//!
//! # Stability
//! Diffusion: `dt * max(du, dv) <= 3/8` ([`super`]). Reaction: on the
//! physical range `u, v` in `[0, 1]` the reaction Jacobian has entries at
//! most `feed + 1` and `feed + kill + 2`, whose linear decay part alone
//! needs `dt * (feed + kill) <= 2`; the bound enforced,
//! `dt * (feed + kill + 1) <= 2`, keeps one unit of margin for the
//! autocatalytic `u v^2` term.
//!
//! The output table holds `v` (the pattern species, 1 channel), normalised
//! to `[0, 1]` by [`normalised`] (robust percentiles).

use super::grid::{check_size, State, DIFFUSION_LIMIT};
use super::{check_bound, ReactionError};
use crate::hash::{hash2, to_signed_unit, CellRng};
use crate::param::Range;
use crate::seed::Seed;
use crate::table::Texture;

/// Gray-Scott parameters (defaults: Pearson's units, spots).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrayScott {
    /// Feed rate `F` of `u` (0 ..= 0.2; default 0.035).
    pub feed: f64,
    /// Kill rate `k` of `v` (0 ..= 0.2; default 0.065).
    pub kill: f64,
    /// Diffusion rate of `u` in texels^2 per unit time (default 0.2).
    pub du: f64,
    /// Diffusion rate of `v` (default 0.1).
    pub dv: f64,
    /// Time step (default 1).
    pub dt: f64,
    /// Number of steps (default 6000).
    pub steps: u32,
    /// Grid width = table width in texels (3 ..= 4096; default 128).
    pub width: usize,
    /// Grid height (default 128).
    pub height: usize,
    /// Number of initial squares (1 ..= 100000; default 24).
    pub seeds: u32,
}

impl GrayScott {
    /// The defaults ([`Default::default`] returns them), a constant so that
    /// the description format's node specs read them.
    pub const DEFAULT: Self = Self {
        feed: 0.035,
        kill: 0.065,
        du: 0.2,
        dv: 0.1,
        dt: 1.0,
        steps: 6000,
        width: 128,
        height: 128,
        seeds: 24,
    };
}

impl Default for GrayScott {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl GrayScott {
    /// The range of [`GrayScott::feed`].
    pub const FEED: Range = Range::closed(0.0, 0.2);
    /// The range of [`GrayScott::kill`].
    pub const KILL: Range = Range::closed(0.0, 0.2);
    /// The range of [`GrayScott::du`].
    pub const DU: Range = Range::closed(0.0, 10.0);
    /// The range of [`GrayScott::dv`].
    pub const DV: Range = Range::closed(0.0, 10.0);
    /// The range of [`GrayScott::dt`].
    pub const DT: Range = Range::closed(1e-6, 10.0);
    /// The range of [`GrayScott::steps`].
    pub const STEPS: Range = Range::closed(0.0, 1e7);
    /// The range of [`GrayScott::seeds`].
    pub const SEEDS: Range = Range::closed(1.0, 1e5);

    /// Checks ranges and the stability bounds.
    ///
    /// # Errors
    /// [`ReactionError::Range`] or [`ReactionError::Unstable`] naming
    /// the parameter or bound.
    pub fn validate(&self) -> Result<(), ReactionError> {
        Self::FEED.check("feed", self.feed)?;
        Self::KILL.check("kill", self.kill)?;
        Self::DU.check("du", self.du)?;
        Self::DV.check("dv", self.dv)?;
        Self::DT.check("dt", self.dt)?;
        Self::STEPS.check("steps", self.steps as f64)?;
        Self::SEEDS.check("seeds", self.seeds as f64)?;
        check_size(self.width, self.height)?;
        check_bound(
            "dt * max(du, dv)",
            self.dt * self.du.max(self.dv),
            DIFFUSION_LIMIT,
            "explicit Euler with the 9-point Laplacian: dt * D * 16/3 <= 2",
        )?;
        check_bound(
            "dt * (feed + kill + 1)",
            self.dt * (self.feed + self.kill + 1.0),
            2.0,
            "explicit Euler on the reaction terms, whose rates are at most feed + kill + 1",
        )
    }

    /// The initial `(u, v)` for `seed`.
    #[must_use]
    pub fn initial(&self, seed: Seed) -> State {
        let (w, h) = (self.width, self.height);
        let mut u = vec![1.0f32; w * h];
        let mut v = vec![0.0f32; w * h];
        let mut rng = CellRng::new(seed.hash32());
        let r = (w.min(h) / 16).clamp(3, 10) as i64;
        for _ in 0..self.seeds {
            let cx = (rng.next_unit() * w as f32) as i64;
            let cy = (rng.next_unit() * h as f32) as i64;
            for dy in -r..=r {
                for dx in -r..=r {
                    let x = (cx + dx).rem_euclid(w as i64) as usize;
                    let y = (cy + dy).rem_euclid(h as i64) as usize;
                    u[y * w + x] = 0.5;
                    v[y * w + x] = 0.25;
                }
            }
        }
        let s = seed.derive(1).hash32();
        for y in 0..h {
            for x in 0..w {
                let n = 0.01 * to_signed_unit(hash2(s, x as i32, y as i32));
                v[y * w + x] = (v[y * w + x] + n * v[y * w + x]).max(0.0);
            }
        }
        State {
            width: w,
            height: h,
            a: u,
            b: v,
        }
    }

    /// Runs the simulation and returns the raw final state.
    ///
    /// # Errors
    /// As [`GrayScott::validate`], and [`ReactionError::Diverged`].
    pub fn simulate(
        &self,
        seed: Seed,
        progress: &(dyn Fn(u32) + Sync),
    ) -> Result<State, ReactionError> {
        self.validate()?;
        let mut s = self.initial(seed);
        let (f, k) = (self.feed as f32, self.kill as f32);
        let (du, dv, dt) = (self.du as f32, self.dv as f32, self.dt as f32);
        s.run(
            self.steps,
            |u, v, lu, lv, _, _| {
                let uvv = u * v * v;
                (
                    u + dt * (du * lu - uvv + f * (1.0 - u)),
                    v + dt * (dv * lv + uvv - (f + k) * v),
                )
            },
            progress,
        )?;
        Ok(s)
    }

    /// Runs the simulation and returns `v` normalised to `[0, 1]` as a
    /// 1-channel table (it tiles: the grid is periodic).
    ///
    /// # Errors
    /// As [`GrayScott::simulate`].
    pub fn table(
        &self,
        seed: Seed,
        progress: &(dyn Fn(u32) + Sync),
    ) -> Result<Texture, ReactionError> {
        let s = self.simulate(seed, progress)?;
        Ok(normalised(s.width, s.height, &s.b))
    }
}

/// A 1-channel table of `values` mapped linearly so the 0.5th percentile
/// goes to 0 and the 99.5th to 1, clamped to `[0, 1]` (robust against a few
/// outliers; all 0 when flat). NaN counts as the low end.
#[must_use]
pub fn normalised(width: usize, height: usize, values: &[f32]) -> Texture {
    let mut sorted: Vec<f32> = values
        .iter()
        .map(|v| if v.is_nan() { f32::MIN } else { *v })
        .collect();
    sorted.sort_unstable_by(f32::total_cmp);
    let at = |q: f64| sorted[((sorted.len() - 1) as f64 * q).round() as usize];
    let (lo, hi) = (at(0.005), at(0.995));
    let span = hi - lo;
    let data = values
        .iter()
        .map(|&v| {
            if span > 1e-12 && !v.is_nan() {
                ((v - lo) / span).clamp(0.0, 1.0)
            } else {
                0.0
            }
        })
        .collect();
    Texture::from_grey(width, height, data).expect("grid size is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> GrayScott {
        GrayScott {
            width: 48,
            height: 40,
            steps: 1500,
            seeds: 6,
            ..GrayScott::default()
        }
    }

    #[test]
    fn unstable_and_bad_parameters_are_rejected_naming_the_bound() {
        let e = GrayScott { du: 0.5, ..small() }
            .validate()
            .unwrap_err()
            .to_string();
        assert!(e.contains("dt * max(du, dv)") && e.contains("0.375"), "{e}");
        let e = GrayScott {
            dt: 1.9,
            du: 0.1,
            dv: 0.05,
            ..small()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("dt * (feed + kill + 1)"), "{e}");
        let e = GrayScott {
            feed: f64::NAN,
            ..small()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("`feed`") && e.contains("[0, 0.2]"), "{e}");
        assert!(GrayScott {
            width: 2,
            ..small()
        }
        .validate()
        .is_err());
        assert!(GrayScott {
            width: 100_000,
            ..small()
        }
        .validate()
        .is_err());
        assert!(GrayScott::default().validate().is_ok());
    }

    #[test]
    fn deterministic_for_any_thread_count_and_seed_dependent() {
        let p = small();
        let run = |threads: usize, seed: u64| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| p.table(Seed(seed), &|_| {}).unwrap())
        };
        let a = run(1, 3);
        let b = run(3, 3);
        assert_eq!(
            a.data()
                .unwrap()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>(),
            b.data()
                .unwrap()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        );
        assert!(a != run(2, 4), "different seeds gave the same table");
    }

    #[test]
    fn pattern_forms_and_stays_in_range() {
        let s = small().simulate(Seed(1), &|_| {}).unwrap();
        assert!(s
            .a
            .iter()
            .chain(&s.b)
            .all(|v| v.is_finite() && (-0.01..=1.01).contains(v)));
        // Spots grew from the seeds: a real fraction of the grid has v > 0.1.
        let frac = s.b.iter().filter(|&&v| v > 0.1).count() as f64 / s.b.len() as f64;
        assert!(frac > 0.05 && frac < 0.9, "{frac}");
        let t = normalised(s.width, s.height, &s.b);
        let (lo, hi) = t
            .data()
            .unwrap()
            .iter()
            .fold((1.0f32, 0.0f32), |(a, b), &v| (a.min(v), b.max(v)));
        assert_eq!((lo, hi), (0.0, 1.0));
    }

    #[test]
    fn progress_is_reported() {
        let count = std::sync::atomic::AtomicU32::new(0);
        let last = std::sync::atomic::AtomicU32::new(0);
        GrayScott {
            steps: 600,
            ..small()
        }
        .simulate(Seed(0), &|d| {
            count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            last.store(d, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(count.into_inner(), 3);
        assert_eq!(last.into_inner(), 600);
    }
}
