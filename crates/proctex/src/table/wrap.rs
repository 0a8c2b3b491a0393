//! Wrap modes: what a texel index outside `[0, n)` reads.
//!
//! Per axis one of
//! - [`Wrap::Repeat`]: `i mod n` (the texture tiles);
//! - [`Wrap::Clamp`]: clamp to the edge texel;
//! - [`Wrap::Mirror`]: reflect with the edge texel repeated (period `2n`:
//!   `..., 1, 0, | 0, 1, ..., n-1, | n-1, n-2, ...`; OpenGL's
//!   `MIRRORED_REPEAT`, SciPy's `reflect`/`grid-mirror`);
//! - [`Wrap::Border`]: every texel outside reads the constant border colour
//!   of [`WrapMode::border`].
//!
//! The mode acts on integer texel indices, after the filter has chosen its
//! taps, so it applies the same way to every filter (see
//! [`super::filter`]).

use super::error::TableError;
use glam::Vec4;
use std::fmt;
use std::str::FromStr;

/// How one axis treats texel indices outside the table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// Tile: index `i` reads texel `i mod n`.
    #[default]
    Repeat,
    /// Clamp to the edge texel.
    Clamp,
    /// Mirror with the edge texel repeated (period `2n`).
    Mirror,
    /// Outside reads the constant border colour.
    Border,
}

/// The names [`Wrap::from_str`] accepts.
pub const WRAP_NAMES: &str = "repeat, clamp, mirror, border";

impl Wrap {
    /// Every mode, in the order of [`WRAP_NAMES`].
    pub const ALL: [Wrap; 4] = [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror, Wrap::Border];

    /// The lowercase name (`repeat`, `clamp`, `mirror`, `border`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Wrap::Repeat => "repeat",
            Wrap::Clamp => "clamp",
            Wrap::Mirror => "mirror",
            Wrap::Border => "border",
        }
    }

    /// The in-range texel index that index `i` reads on an axis of `n`
    /// texels, or `None` for the border colour ([`Wrap::Border`] only).
    /// `n` must be at least 1 (tables are never empty).
    #[inline]
    #[must_use]
    pub fn index(self, i: i64, n: usize) -> Option<usize> {
        let n = n as i64;
        match self {
            Wrap::Repeat => Some(i.rem_euclid(n) as usize),
            Wrap::Clamp => Some(i.clamp(0, n - 1) as usize),
            Wrap::Mirror => {
                let m = i.rem_euclid(2 * n);
                Some(if m >= n { 2 * n - 1 - m } else { m } as usize)
            }
            Wrap::Border => (0..n).contains(&i).then_some(i as usize),
        }
    }
}

impl fmt::Display for Wrap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Wrap {
    type Err = TableError;

    /// Parses `repeat`, `clamp`, `mirror` or `border` (case-insensitive).
    fn from_str(s: &str) -> Result<Self, TableError> {
        Wrap::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| TableError::UnknownName {
                what: "wrap mode",
                name: s.to_owned(),
                allowed: WRAP_NAMES,
            })
    }
}

/// The wrap mode of both axes and the border colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrapMode {
    /// Mode along `u` / `x` (columns).
    pub u: Wrap,
    /// Mode along `v` / `y` (rows).
    pub v: Wrap,
    /// What [`Wrap::Border`] reads, per channel (linear; default transparent
    /// black).
    pub border: Vec4,
}

impl Default for WrapMode {
    fn default() -> Self {
        WrapMode::uniform(Wrap::Repeat)
    }
}

impl WrapMode {
    /// The same mode on both axes, border colour zero.
    #[must_use]
    pub const fn uniform(w: Wrap) -> Self {
        WrapMode {
            u: w,
            v: w,
            border: Vec4::ZERO,
        }
    }

    /// This mode with another border colour.
    #[must_use]
    pub const fn with_border(mut self, border: Vec4) -> Self {
        self.border = border;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Known answers in the style of pbrt's Wrap2D test: for a 4-texel axis,
    /// the texel each index from -6 to 9 reads (-1 = border).
    #[test]
    fn known_answer_table() {
        let idx: Vec<i64> = (-6..10).collect();
        let expect: [(Wrap, [i64; 16]); 4] = [
            (
                Wrap::Repeat,
                [2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1],
            ),
            (
                Wrap::Clamp,
                [0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3, 3],
            ),
            (
                Wrap::Mirror,
                [2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1],
            ),
            (
                Wrap::Border,
                [-1, -1, -1, -1, -1, -1, 0, 1, 2, 3, -1, -1, -1, -1, -1, -1],
            ),
        ];
        for (w, e) in expect {
            let got: Vec<i64> = idx
                .iter()
                .map(|&i| w.index(i, 4).map_or(-1, |j| j as i64))
                .collect();
            assert_eq!(got, e, "{w}");
        }
    }

    #[test]
    fn one_texel_axis_and_extreme_indices() {
        for w in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
            for i in [i64::MIN, -3, 0, 5, i64::MAX] {
                assert_eq!(w.index(i, 1), Some(0), "{w} {i}");
                assert!(w.index(i, 7).unwrap() < 7);
            }
        }
        assert_eq!(Wrap::Border.index(i64::MIN, 7), None);
    }

    #[test]
    fn names_round_trip_and_unknown_lists_allowed() {
        for w in Wrap::ALL {
            assert_eq!(w.name().parse::<Wrap>().unwrap(), w);
        }
        assert_eq!("Clamp".parse::<Wrap>().unwrap(), Wrap::Clamp);
        let e = "wrapp".parse::<Wrap>().unwrap_err().to_string();
        assert!(e.contains("'wrapp'") && e.contains(WRAP_NAMES), "{e}");
    }
}
