//! Seeds: a typed, hashable source of decorrelated randomness.
//!
//! A [`Seed`] is never used as an index into a global permutation table; it is
//! mixed into the integer hash of a lattice cell (see [`crate::hash`]). Octaves
//! and sub-components derive their own seeds with [`Seed::derive`], so two
//! octaves of a fractal sum never share their random values.

/// A 64-bit seed. Equal seeds give bit-identical fields; different seeds give
/// uncorrelated ones.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Seed(pub u64);

impl Seed {
    /// A seed from a plain integer.
    #[must_use]
    pub const fn new(value: u64) -> Self {
        Seed(value)
    }

    /// A new seed derived from this one and a `salt` (an octave index, a
    /// component number...). Derivation is a strong 64-bit mix, so
    /// `derive(0)`, `derive(1)`, ... are independent of each other and of `self`.
    #[must_use]
    pub const fn derive(self, salt: u64) -> Self {
        Seed(splitmix64(
            self.0 ^ splitmix64(salt.wrapping_add(0x632B_E59B_D9B4_E019)),
        ))
    }

    /// The 32-bit value mixed into lattice hashes. Nearby seeds (1, 2, 3) give
    /// unrelated 32-bit values.
    #[must_use]
    pub const fn hash32(self) -> u32 {
        let h = splitmix64(self.0);
        (h ^ (h >> 32)) as u32
    }
}

impl From<u64> for Seed {
    fn from(v: u64) -> Self {
        Seed(v)
    }
}

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
#[must_use]
pub const fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derive_and_hash_are_pinned() {
        // Known answers (computed independently from the SplitMix64
        // definition): a change of the derivation changes every texture.
        assert_eq!(Seed(7).derive(3), Seed(0xa796_98f2_a0cd_e86d));
        assert_eq!(Seed(7).derive(4), Seed(0xb7d4_591b_d4c6_16ff));
        assert_eq!(Seed(0).derive(0), Seed(0x88ce_4b48_a676_5bfc));
        assert_eq!(Seed(1).hash32(), 0x1808_712d);
        assert_eq!(Seed(2).hash32(), 0x8bcf_6310);
    }

    #[test]
    fn derived_seeds_are_distinct() {
        let mut seen = std::collections::HashSet::new();
        for s in 0..64u64 {
            for salt in 0..64u64 {
                assert!(seen.insert(Seed(s).derive(salt)), "{s} {salt}");
            }
        }
    }
}
