//! Turing's two-morphogen reaction-diffusion system in the form Turk (1991,
//! "Generating textures on arbitrary surfaces using reaction-diffusion")
//! used for animal skins:
//!
//! ```text
//!   da/dt = s (16 - a b)      + Da L a
//!   db/dt = s (a b - b - beta) + Db L b,     b clamped at >= 0
//! ```
//!
//! with `a = b = 4` initially and a per-texel `beta = 12 +- jitter` drawn
//! from the seed (the irregularity that breaks the symmetry). The reaction
//! rate `s` sets the spot size (smaller `s`, larger spots). The output
//! table holds `b` normalised to `[0, 1]`; the spots are where `b` is low.
//!
//! # Stability
//! Diffusion: `dt * max(Da, Db) <= 3/8` ([`super`]). Reaction: at the
//! equilibrium `a = b = 4` the reaction Jacobian is
//! `s [[-4, -4], [4, 3]]` (spectral radius < 8 s), so explicit Euler needs
//! `dt * s * 8 <= 1`.

use super::gray_scott::normalised;
use super::grid::{check_size, State, DIFFUSION_LIMIT};
use super::{check_bound, ReactionError};
use crate::hash::{hash2, to_signed_unit};
use crate::param::Range;
use crate::seed::Seed;
use crate::table::Texture;

/// Turk's Turing-model parameters (defaults: medium spots).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turing {
    /// Reaction rate `s` (0 < s <= 1; default 0.05; smaller, larger spots).
    pub s: f64,
    /// Diffusion rate of `a` (default 0.25).
    pub da: f64,
    /// Diffusion rate of `b` (default 0.0625).
    pub db: f64,
    /// Mean of `beta` (default 12).
    pub beta: f64,
    /// Half-width of the uniform `beta` jitter (default 0.1).
    pub jitter: f64,
    /// Time step (default 1).
    pub dt: f64,
    /// Number of steps (default 8000).
    pub steps: u32,
    /// Grid width (3 ..= 4096; default 128).
    pub width: usize,
    /// Grid height (default 128).
    pub height: usize,
}

impl Turing {
    /// The defaults ([`Default::default`] returns them), a constant so that
    /// the description format's node specs read them.
    pub const DEFAULT: Self = Self {
        s: 0.05,
        da: 0.25,
        db: 0.0625,
        beta: 12.0,
        jitter: 0.1,
        dt: 1.0,
        steps: 8000,
        width: 128,
        height: 128,
    };
}

impl Default for Turing {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Turing {
    /// The range of [`Turing::s`].
    pub const S: Range = Range::closed(1e-6, 1.0);
    /// The range of [`Turing::da`].
    pub const DA: Range = Range::closed(0.0, 10.0);
    /// The range of [`Turing::db`].
    pub const DB: Range = Range::closed(0.0, 10.0);
    /// The range of [`Turing::beta`].
    pub const BETA: Range = Range::closed(0.0, 100.0);
    /// The range of [`Turing::jitter`].
    pub const JITTER: Range = Range::closed(0.0, 10.0);
    /// The range of [`Turing::dt`].
    pub const DT: Range = Range::closed(1e-6, 10.0);
    /// The range of [`Turing::steps`].
    pub const STEPS: Range = Range::closed(0.0, 1e7);

    /// Checks ranges and the stability bounds.
    ///
    /// # Errors
    /// [`ReactionError::Range`] or [`ReactionError::Unstable`].
    pub fn validate(&self) -> Result<(), ReactionError> {
        Self::S.check("s", self.s)?;
        Self::DA.check("da", self.da)?;
        Self::DB.check("db", self.db)?;
        Self::BETA.check("beta", self.beta)?;
        Self::JITTER.check("jitter", self.jitter)?;
        Self::DT.check("dt", self.dt)?;
        Self::STEPS.check("steps", self.steps as f64)?;
        check_size(self.width, self.height)?;
        check_bound(
            "dt * max(da, db)",
            self.dt * self.da.max(self.db),
            DIFFUSION_LIMIT,
            "explicit Euler with the 9-point Laplacian: dt * D * 16/3 <= 2",
        )?;
        check_bound(
            "dt * s * 8",
            self.dt * self.s * 8.0,
            1.0,
            "explicit Euler on the reaction, whose Jacobian at a = b = 4 has spectral radius < 8 s",
        )
    }

    /// Runs the simulation; returns the raw state (`a`, `b`).
    ///
    /// # Errors
    /// As [`Turing::validate`], and [`ReactionError::Diverged`].
    pub fn simulate(
        &self,
        seed: Seed,
        progress: &(dyn Fn(u32) + Sync),
    ) -> Result<State, ReactionError> {
        self.validate()?;
        let (w, h) = (self.width, self.height);
        let hs = seed.hash32();
        let beta: Vec<f32> = (0..w * h)
            .map(|i| {
                let r = to_signed_unit(hash2(hs, (i % w) as i32, (i / w) as i32));
                (self.beta + self.jitter * r as f64) as f32
            })
            .collect();
        let mut st = State {
            width: w,
            height: h,
            a: vec![4.0; w * h],
            b: vec![4.0; w * h],
        };
        let (s, da, db, dt) = (
            self.s as f32,
            self.da as f32,
            self.db as f32,
            self.dt as f32,
        );
        st.run(
            self.steps,
            |a, b, la, lb, x, y| {
                let na = a + dt * (s * (16.0 - a * b) + da * la);
                let nb = b + dt * (s * (a * b - b - beta[y * w + x]) + db * lb);
                (na, nb.max(0.0))
            },
            progress,
        )?;
        Ok(st)
    }

    /// Runs the simulation and returns `b` normalised to `[0, 1]` (a tiling
    /// 1-channel table).
    ///
    /// # Errors
    /// As [`Turing::simulate`].
    pub fn table(
        &self,
        seed: Seed,
        progress: &(dyn Fn(u32) + Sync),
    ) -> Result<Texture, ReactionError> {
        let st = self.simulate(seed, progress)?;
        Ok(normalised(st.width, st.height, &st.b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_enforced() {
        let e = Turing {
            da: 0.4,
            ..Turing::default()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("dt * max(da, db)") && e.contains("0.375"), "{e}");
        let e = Turing {
            s: 0.2,
            ..Turing::default()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("dt * s * 8"), "{e}");
        assert!(Turing {
            steps: 10,
            jitter: f64::INFINITY,
            ..Turing::default()
        }
        .validate()
        .is_err());
        assert!(Turing::default().validate().is_ok());
    }

    #[test]
    fn spots_form_deterministically() {
        let p = Turing {
            width: 40,
            height: 40,
            steps: 2500,
            ..Turing::default()
        };
        let a = p.simulate(Seed(5), &|_| {}).unwrap();
        assert!(a.a.iter().chain(&a.b).all(|v| v.is_finite() && *v >= 0.0));
        // The uniform state has broken up: b varies strongly.
        let (lo, hi) =
            a.b.iter()
                .fold((f32::MAX, f32::MIN), |(l, h), &v| (l.min(v), h.max(v)));
        assert!(hi - lo > 1.0, "{lo}..{hi}");
        let b = p.simulate(Seed(5), &|_| {}).unwrap();
        assert_eq!(a, b);
    }
}
