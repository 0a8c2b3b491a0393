//! Integer hashing of lattice cells: the only source of randomness for lattice
//! noises. No permutation tables; the seed is mixed into the hash.
//!
//! The hash is `lowbias32(seed ^ x*PX ^ y*PY ^ z*PZ)`: three multiplications by
//! large odd constants spread each coordinate over all bits, the xor combines
//! them, and Wellons' `lowbias32` finaliser (two multiply-xorshift rounds,
//! avalanche bias ~0.17%) removes the remaining linear structure. Every step
//! is a 32-bit integer op that maps one-to-one onto SIMD lanes (see the speed
//! issue), so scalar and SIMD paths give bit-identical hashes.

/// Multiplier for the x coordinate.
pub const PX: u32 = 0x8DA6_B343;
/// Multiplier for the y coordinate.
pub const PY: u32 = 0xD816_3841;
/// Multiplier for the z coordinate.
pub const PZ: u32 = 0xCB1A_B31F;
/// Multiplier for the w coordinate (4D lattices).
pub const PW: u32 = 0xA3B1_95A1;

/// The multipliers of the axes, in order.
pub const AXIS_MUL: [u32; 4] = [PX, PY, PZ, PW];

/// Hash of a D-dimensional cell: `lowbias32(seed ^ x*PX ^ y*PY ^ z*PZ ^
/// w*PW)` over the first `D <= 4` axes; equal to [`hash2`] / [`hash3`] for
/// `D = 2, 3`.
#[inline(always)]
#[must_use]
pub fn hash_cell<const D: usize>(seed: u32, c: [i32; D]) -> u32 {
    let mut h = seed;
    for i in 0..D {
        h ^= (c[i] as u32).wrapping_mul(AXIS_MUL[i]);
    }
    lowbias32(h)
}

/// Wellons' `lowbias32` finaliser: a bijection on `u32` with good avalanche.
#[inline(always)]
#[must_use]
pub const fn lowbias32(mut h: u32) -> u32 {
    h ^= h >> 16;
    h = h.wrapping_mul(0x7FEB_352D);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846C_A68B);
    h ^= h >> 16;
    h
}

/// Hash of a 1D lattice cell.
#[inline(always)]
#[must_use]
pub const fn hash1(seed: u32, x: i32) -> u32 {
    lowbias32(seed ^ (x as u32).wrapping_mul(PX))
}

/// Hash of a 2D lattice cell.
#[inline(always)]
#[must_use]
pub const fn hash2(seed: u32, x: i32, y: i32) -> u32 {
    lowbias32(seed ^ (x as u32).wrapping_mul(PX) ^ (y as u32).wrapping_mul(PY))
}

/// Hash of a 3D lattice cell.
#[inline(always)]
#[must_use]
pub const fn hash3(seed: u32, x: i32, y: i32, z: i32) -> u32 {
    lowbias32(
        seed ^ (x as u32).wrapping_mul(PX)
            ^ (y as u32).wrapping_mul(PY)
            ^ (z as u32).wrapping_mul(PZ),
    )
}

/// Maps a hash to a float uniformly distributed in `[-1, 1]` (both ends
/// reachable: `0 -> -1`, `u32::MAX -> 1`, to within one f32 ulp).
///
/// Uses the top 24 bits so the result is exact in f32.
#[inline(always)]
#[must_use]
pub fn to_signed_unit(h: u32) -> f32 {
    (h >> 8) as f32 * (2.0 / 16_777_215.0) - 1.0
}

/// Maps a hash to a float uniformly distributed in `[0, 1)`.
#[inline(always)]
#[must_use]
pub fn to_unit(h: u32) -> f32 {
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A tiny deterministic PRNG (PCG-style LCG with xorshift output, 32-bit
/// state) for drawing several values per cell, e.g. rejection-sampled
/// gradients or sparse-convolution impulses. Seed it with a cell hash.
#[derive(Clone, Copy, Debug)]
pub struct CellRng(u32);

impl CellRng {
    /// A generator whose stream is fully determined by `state`.
    #[inline(always)]
    #[must_use]
    pub const fn new(state: u32) -> Self {
        CellRng(state)
    }

    /// The next 32 random bits.
    #[inline(always)]
    pub fn next_u32(&mut self) -> u32 {
        self.0 = self.0.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
        lowbias32(self.0)
    }

    /// A float uniform in `[0, 1)`.
    #[inline(always)]
    pub fn next_unit(&mut self) -> f32 {
        to_unit(self.next_u32())
    }

    /// A float uniform in `[-1, 1]`.
    #[inline(always)]
    pub fn next_signed(&mut self) -> f32 {
        to_signed_unit(self.next_u32())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_maps_cover_their_ranges() {
        assert_eq!(to_signed_unit(0), -1.0);
        assert_eq!(to_signed_unit(u32::MAX), 1.0);
        assert_eq!(to_unit(0), 0.0);
        assert!(to_unit(u32::MAX) < 1.0);
    }

    #[test]
    fn hash_bits_are_balanced() {
        // Each output bit of hash2 over a 64x64 block is set about half the time.
        let mut counts = [0u32; 32];
        for y in 0..64 {
            for x in 0..64 {
                let h = hash2(12345, x, y);
                for (b, c) in counts.iter_mut().enumerate() {
                    *c += (h >> b) & 1;
                }
            }
        }
        for c in counts {
            assert!((1900..2200).contains(&c), "bit count {c} of 4096");
        }
    }

    #[test]
    fn neighbouring_cells_differ() {
        assert_ne!(hash2(0, 0, 0), hash2(0, 1, 0));
        assert_ne!(hash2(0, 0, 0), hash2(0, 0, 1));
        assert_ne!(hash3(0, 0, 0, 0), hash3(0, 0, 0, 1));
        assert_ne!(hash2(1, 0, 0), hash2(2, 0, 0));
    }
}
