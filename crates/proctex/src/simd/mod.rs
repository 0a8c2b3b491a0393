//! SIMD kernels with runtime dispatch (the speed issue; lecture 8's noises
//! evaluated a row at a time).
//!
//! # Levels
//! [`Level`] names the instruction sets a kernel can run with: the scalar
//! reference code, SSE4.1 (4 lanes), AVX2 (8 lanes; chosen only when FMA is
//! present too, though the kernels do not use it) and AVX-512F (16 lanes).
//! [`active`] picks the best level the CPU supports, once per process, unless
//! the environment variable `PROCTEX_SIMD` (`scalar`, `sse`, `avx2`,
//! `avx512`) asks for a lower one. A request above what the CPU supports (or
//! an unknown word) falls back to the best supported level; nothing panics.
//! A plain `cargo build` gets the fast path: kernels are compiled for each
//! level with `#[target_feature]` and selected at run time.
//!
//! # Bit-identical results
//! Every kernel performs, lane by lane, exactly the IEEE-754 operations of the
//! scalar reference code in the same order, with no fused multiply-add (the
//! reference has none either), so every level returns the same bits as the
//! scalar path, values and gradients, for every input. The tests check this
//! at every level the machine supports, on random inputs. Where a kernel's
//! fast path does not apply (coordinates beyond `2^51` cells, non-finite
//! input, rows stepping more than one lattice cell per sample) it runs the
//! scalar reference code for those samples.
//!
//! # Row tables
//! A row of a regular grid (fixed `y`, and `z` in 3D) touches few lattice
//! nodes: at frequency 0.01 a 2048-sample row crosses 21 cells. The lattice
//! kernels therefore compute the random data of those nodes once per row
//! (gradient and value, by the same scalar code the reference uses) into
//! small tables, and the per-sample loop only splits the coordinate, looks up
//! its nodes with in-register permutes and blends. See the SIMD section of ARCHITECTURE.md.

pub(crate) mod backend;
#[cfg(target_arch = "x86_64")]
pub(crate) mod bilinear;
pub(crate) mod blocks;
pub(crate) mod cellular_points;
pub(crate) mod cellular_rows;
pub(crate) mod gradient_rows;
pub(crate) mod lattice;
pub(crate) mod lecture_nodes;
pub(crate) mod mem;
#[cfg(target_arch = "x86_64")]
pub(crate) mod one_avx2;
pub(crate) mod plan;
pub(crate) mod points;
#[cfg(target_arch = "x86_64")]
pub(crate) mod points_avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) mod simplex_avx2;
pub(crate) mod simplex_rows;
pub(crate) mod taps;
pub(crate) mod texels;
pub(crate) mod value_rows;

use std::sync::OnceLock;

/// A SIMD instruction-set level, in increasing order of width.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[non_exhaustive]
pub enum Level {
    /// The scalar reference code, one sample at a time.
    Scalar,
    /// SSE4.1, 4 lanes.
    Sse41,
    /// AVX2 with FMA available, 8 lanes (FMA is not used: see the module docs).
    Avx2,
    /// AVX-512F, 16 lanes.
    Avx512,
}

impl Level {
    /// Every level, lowest first.
    pub const ALL: [Level; 4] = [Level::Scalar, Level::Sse41, Level::Avx2, Level::Avx512];

    /// The name `PROCTEX_SIMD` accepts for this level.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Level::Scalar => "scalar",
            Level::Sse41 => "sse",
            Level::Avx2 => "avx2",
            Level::Avx512 => "avx512",
        }
    }

    /// Parses a `PROCTEX_SIMD` value (case-insensitive; `sse4.1` and `sse41`
    /// are accepted for `sse`). `None` for anything else.
    #[must_use]
    pub fn parse(s: &str) -> Option<Level> {
        match s.trim().to_ascii_lowercase().as_str() {
            "scalar" | "none" => Some(Level::Scalar),
            "sse" | "sse41" | "sse4.1" => Some(Level::Sse41),
            "avx2" => Some(Level::Avx2),
            "avx512" | "avx-512" => Some(Level::Avx512),
            _ => None,
        }
    }

    /// True when this CPU can run kernels of this level.
    #[must_use]
    pub fn is_supported(self) -> bool {
        self <= detected()
    }

    /// Number of f32 lanes per vector (1 for the scalar path).
    #[must_use]
    pub const fn lanes(self) -> usize {
        match self {
            Level::Scalar => 1,
            Level::Sse41 => 4,
            Level::Avx2 => 8,
            Level::Avx512 => 16,
        }
    }
}

/// The best level this CPU supports (ignores `PROCTEX_SIMD`).
#[must_use]
pub fn detected() -> Level {
    static L: OnceLock<Level> = OnceLock::new();
    *L.get_or_init(detect)
}

#[cfg(target_arch = "x86_64")]
fn detect() -> Level {
    if std::arch::is_x86_feature_detected!("avx512f") {
        Level::Avx512
    } else if std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("fma")
    {
        Level::Avx2
    } else if std::arch::is_x86_feature_detected!("sse4.1") {
        Level::Sse41
    } else {
        Level::Scalar
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn detect() -> Level {
    Level::Scalar
}

/// The level kernels use: [`detected`], lowered by `PROCTEX_SIMD` if set to a
/// lower level's name. Read once per process.
#[must_use]
pub fn active() -> Level {
    static L: OnceLock<Level> = OnceLock::new();
    *L.get_or_init(|| {
        let best = detected();
        match std::env::var("PROCTEX_SIMD")
            .ok()
            .and_then(|s| Level::parse(&s))
        {
            Some(req) => req.min(best),
            None => best,
        }
    })
}

/// The levels this CPU supports, lowest first (always includes `Scalar`).
#[must_use]
pub fn supported() -> Vec<Level> {
    Level::ALL
        .into_iter()
        .filter(|l| l.is_supported())
        .collect()
}

/// The levels the SIMD tests compare (every level this CPU supports),
/// saying on stderr which levels they cannot run here, so a missing level is
/// a visible skip rather than a silent comparison of the scalar path with
/// itself.
#[cfg(test)]
pub(crate) fn tested_levels() -> Vec<Level> {
    let missing: Vec<&str> = Level::ALL
        .into_iter()
        .filter(|l| !l.is_supported())
        .map(Level::name)
        .collect();
    if !missing.is_empty() {
        eprintln!(
            "SIMD tests skip levels this CPU lacks: {}",
            missing.join(", ")
        );
    }
    supported()
}

/// Defines a dispatching entry point `unsafe $name(level, args..)` for the
/// generic kernel `$imp::<B: Backend>(args..)`: one `#[target_feature]` copy
/// per x86 level, the [`backend::Lane1`] copy for `Level::Scalar` and other
/// targets. Unsafe only because kernels write through raw output pointers.
macro_rules! entry {
    ($(#[$m:meta])* $vis:vis fn $name:ident = $imp:ident ($($p:ident : $t:ty),* $(,)?)) => {
        $(#[$m])*
        #[allow(clippy::too_many_arguments)]
        $vis unsafe fn $name(level: $crate::simd::Level, $($p: $t),*) {
            #[cfg(target_arch = "x86_64")]
            {
                use $crate::simd::backend::{Avx2, Avx512, Sse41};
                #[target_feature(enable = "avx512f")]
                #[allow(clippy::too_many_arguments)]
                unsafe fn avx512($($p: $t),*) {
                    // SAFETY: the caller's contract, at a level the caller checked.
                    unsafe { $imp::<Avx512>($($p),*) }
                }
                #[target_feature(enable = "avx2,fma")]
                #[allow(clippy::too_many_arguments)]
                unsafe fn avx2($($p: $t),*) {
                    // SAFETY: the caller's contract, at a level the caller checked.
                    unsafe { $imp::<Avx2>($($p),*) }
                }
                #[target_feature(enable = "sse4.1")]
                #[allow(clippy::too_many_arguments)]
                unsafe fn sse41($($p: $t),*) {
                    // SAFETY: the caller's contract, at a level the caller checked.
                    unsafe { $imp::<Sse41>($($p),*) }
                }
                let level = level.min($crate::simd::detected());
                // SAFETY: `level` is at most the detected level, so the CPU
                // executes the enabled instructions.
                unsafe {
                    match level {
                        $crate::simd::Level::Avx512 => return avx512($($p),*),
                        $crate::simd::Level::Avx2 => return avx2($($p),*),
                        $crate::simd::Level::Sse41 => return sse41($($p),*),
                        _ => {}
                    }
                }
            }
            // SAFETY: the one-lane backend is plain scalar code.
            unsafe { $imp::<$crate::simd::backend::Lane1>($($p),*) }
        }
    };
}
pub(crate) use entry;

/// Defines a safe `$vis fn $name<generics>(level, args)` that runs the safe
/// function `$imp(args)` compiled for the instruction set of `level`
/// (`#[target_feature]` copies for AVX-512F, AVX2 and SSE4.1; `level` is
/// first lowered to what the CPU supports, so the copies only run where
/// their instructions exist), or as plain code for `Level::Scalar` and
/// other targets. For loops the compiler vectorises itself (the
/// reaction-diffusion step, the table batch's block code): every level
/// performs the same IEEE operations (Rust never contracts to FMA), so
/// every level gives the same bits. `$imp` should be `#[inline(always)]`,
/// so that its body is compiled inside each copy.
macro_rules! multiversion {
    ($(#[$m:meta])* $vis:vis fn $name:ident [$($gen:tt)*] = $imp:ident ($($p:ident : $t:ty),* $(,)?) $(-> $ret:ty)? $(where [$($wc:tt)*])?) => {
        $(#[$m])*
        #[allow(clippy::too_many_arguments)]
        $vis fn $name<$($gen)*>(level: $crate::simd::Level, $($p: $t),*) $(-> $ret)? $(where $($wc)*)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                #[allow(clippy::too_many_arguments)]
                fn avx512<$($gen)*>($($p: $t),*) $(-> $ret)? $(where $($wc)*)? { $imp($($p),*) }
                #[target_feature(enable = "avx2")]
                #[allow(clippy::too_many_arguments)]
                fn avx2<$($gen)*>($($p: $t),*) $(-> $ret)? $(where $($wc)*)? { $imp($($p),*) }
                #[target_feature(enable = "sse4.1")]
                #[allow(clippy::too_many_arguments)]
                fn sse41<$($gen)*>($($p: $t),*) $(-> $ret)? $(where $($wc)*)? { $imp($($p),*) }
                match level.min($crate::simd::detected()) {
                    // SAFETY: the level is at most the detected one, so the
                    // CPU executes the enabled instructions.
                    $crate::simd::Level::Avx512 => return unsafe { avx512($($p),*) },
                    // SAFETY: as above.
                    $crate::simd::Level::Avx2 => return unsafe { avx2($($p),*) },
                    // SAFETY: as above.
                    $crate::simd::Level::Sse41 => return unsafe { sse41($($p),*) },
                    _ => {}
                }
            }
            let _ = level;
            $imp($($p),*)
        }
    };
}
pub(crate) use multiversion;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_parse_and_order() {
        for l in Level::ALL {
            assert_eq!(Level::parse(l.name()), Some(l));
        }
        assert_eq!(Level::parse(" AVX512 "), Some(Level::Avx512));
        assert_eq!(Level::parse("sse4.1"), Some(Level::Sse41));
        assert_eq!(Level::parse("neon"), None);
        assert!(Level::Scalar < Level::Sse41 && Level::Avx2 < Level::Avx512);
        assert!(active() <= detected());
        assert_eq!(supported()[0], Level::Scalar);
        assert!(supported().contains(&detected()));
    }
}
