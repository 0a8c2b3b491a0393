//! Parameter ranges: one [`Range`] per numeric parameter, declared next to
//! the parameter's `Params` field, checked by the library's constructors
//! and read by the description format (ranges in diagnostics, `proctex
//! nodes`, the node reference), so the two can never disagree. Every core
//! error enum reports a value outside its range as the same
//! [`RangeError`].

use std::fmt;

/// Whether an end of a [`Range`] belongs to it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// The end value is allowed (`[` / `]`).
    Closed,
    /// The end value is not allowed (`(` / `)`).
    Open,
}

/// The allowed values of a numeric parameter: `min ..= max` with each end
/// closed or open. Always finite: NaN and infinities are outside every
/// range. `Range::closed(0.0, 1.0)` displays as `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
    /// Whether `min` itself is allowed.
    pub min_end: End,
    /// Whether `max` itself is allowed.
    pub max_end: End,
}

impl Range {
    /// `[min, max]`.
    #[must_use]
    pub const fn closed(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_end: End::Closed,
            max_end: End::Closed,
        }
    }

    /// `(min, max]`.
    #[must_use]
    pub const fn open_closed(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_end: End::Open,
            max_end: End::Closed,
        }
    }

    /// `(min, max)`.
    #[must_use]
    pub const fn open(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_end: End::Open,
            max_end: End::Open,
        }
    }

    /// Positive and finite: `(0, f64::MAX]`.
    #[must_use]
    pub const fn positive() -> Self {
        Range::open_closed(0.0, f64::MAX)
    }

    /// Finite: `[-f64::MAX, f64::MAX]`.
    #[must_use]
    pub const fn finite() -> Self {
        Range::closed(-f64::MAX, f64::MAX)
    }

    /// Whether `v` lies in the range (false for NaN and infinities).
    #[must_use]
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && match self.min_end {
                End::Closed => v >= self.min,
                End::Open => v > self.min,
            }
            && match self.max_end {
                End::Closed => v <= self.max,
                End::Open => v < self.max,
            }
    }

    /// `Ok` when `value` lies in the range, else the [`RangeError`] naming
    /// the parameter `name`.
    ///
    /// # Errors
    /// [`RangeError`] when `value` is outside the range (or not finite).
    pub fn check(&self, name: &'static str, value: f64) -> Result<(), RangeError> {
        if self.contains(value) {
            Ok(())
        } else {
            Err(RangeError {
                name,
                value,
                range: *self,
            })
        }
    }

    /// The nearest value in the range (NaN gives `min`; open ends give the
    /// end itself).
    #[must_use]
    pub fn clamp(&self, v: f64) -> f64 {
        if v.is_nan() {
            self.min
        } else {
            v.clamp(self.min, self.max)
        }
    }
}

/// A number as the diagnostics print it: short (`1e300`, not 301 digits;
/// `3.4e38` for `f32::MAX`), exact for the small integers and simple
/// decimals users type.
#[must_use]
pub fn fmt_num(v: f64) -> String {
    if v == f64::MAX {
        return "1.8e308".into();
    }
    if v == f64::from(f32::MAX) {
        return "3.4e38".into();
    }
    if v == f64::from(f32::MIN_POSITIVE) {
        return "1.2e-38".into();
    }
    let a = v.abs();
    if v == 0.0 || (1e-4..1e9).contains(&a) {
        let s = format!("{v}");
        // Shortest round-trip form, unless it is long (e.g. 0.1 + 0.2).
        if s.len() <= 12 {
            return s;
        }
        return format!("{v:.6}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_owned();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:e}");
    // At most 6 significant digits in the mantissa.
    match s.split_once('e') {
        Some((m, e)) if m.len() > 8 => {
            let m: f64 = m.parse().unwrap_or(0.0);
            format!(
                "{}e{e}",
                format!("{m:.5}")
                    .trim_end_matches('0')
                    .trim_end_matches('.')
            )
        }
        _ => s,
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (l, r) = (
            if self.min_end == End::Closed {
                '['
            } else {
                '('
            },
            if self.max_end == End::Closed {
                ']'
            } else {
                ')'
            },
        );
        write!(f, "{l}{}, {}{r}", fmt_num(self.min), fmt_num(self.max))
    }
}

/// A parameter outside its allowed range: the one shape every core error
/// enum uses for it.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("`{name}` = {} is out of range: allowed {range}", fmt_num(*value))]
pub struct RangeError {
    /// The parameter (its `Params` field, and the description-format key).
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The allowed range.
    pub range: Range,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_contain_check_and_display() {
        let r = Range::open_closed(0.0, 1.0);
        assert!(!r.contains(0.0) && r.contains(1e-300) && r.contains(1.0) && !r.contains(1.0001));
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(!Range::finite().contains(v));
        }
        assert_eq!(r.to_string(), "(0, 1]");
        assert_eq!(Range::closed(-2.5, 16.0).to_string(), "[-2.5, 16]");
        assert_eq!(Range::open(1.0, 1e6).to_string(), "(1, 1000000)");
        let e = Range::closed(0.1, 2.0)
            .check("ridge_offset", 1e300)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "`ridge_offset` = 1e300 is out of range: allowed [0.1, 2]"
        );
        assert_eq!(r.clamp(f64::NAN), 0.0);
        assert_eq!(r.clamp(7.0), 1.0);
    }

    #[test]
    fn numbers_print_short() {
        assert_eq!(fmt_num(1e300), "1e300");
        assert_eq!(fmt_num(f64::from(f32::MAX)), "3.4e38");
        assert_eq!(fmt_num(0.5), "0.5");
        assert_eq!(fmt_num(-3.0), "-3");
        assert_eq!(fmt_num(0.1 + 0.2), "0.3");
        assert_eq!(fmt_num(1.0 / 3.0e12), "3.33333e-13");
        assert_eq!(fmt_num(f64::NAN), "NaN");
    }
}
