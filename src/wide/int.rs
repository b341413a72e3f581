//! Eight i32 lanes: exact edge functions, eight pixel centres at once.
#![allow(clippy::needless_range_loop)]

use super::{F32s, F32x8, LANES, M32s, M32x8};
use std::ops::{Add, BitAnd, BitOr, Mul, Shl, Shr, Sub};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct I32x8(pub [i32; LANES]);

impl I32x8 {
    /// 0, 1, …, 7: the lane offsets of eight neighbouring columns.
    pub const IOTA: I32x8 = I32x8([0, 1, 2, 3, 4, 5, 6, 7]);

    #[inline(always)]
    pub fn splat(v: i32) -> Self {
        I32x8([v; LANES])
    }

    /// Set where the lane is `>= 0`.
    #[inline(always)]
    pub fn non_negative(self) -> M32x8 {
        let mut m = [0u32; LANES];
        for i in 0..LANES {
            m[i] = if self.0[i] >= 0 { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    /// Set where the lane is `<= v`.
    #[inline(always)]
    pub fn le(self, v: i32) -> M32x8 {
        let mut m = [0u32; LANES];
        for i in 0..LANES {
            m[i] = if self.0[i] <= v { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    /// Set where the lane is `< o`.
    #[inline(always)]
    pub fn lt(self, o: I32x8) -> M32x8 {
        let mut m = [0u32; LANES];
        for i in 0..LANES {
            m[i] = if self.0[i] < o.0[i] { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    /// Set where the lane equals `o`.
    #[inline(always)]
    pub fn eq(self, o: I32x8) -> M32x8 {
        let mut m = [0u32; LANES];
        for i in 0..LANES {
            m[i] = if self.0[i] == o.0[i] { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    #[inline(always)]
    pub fn min(self, o: I32x8) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].min(o.0[i]);
        }
        I32x8(r)
    }

    #[inline(always)]
    pub fn max(self, o: I32x8) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].max(o.0[i]);
        }
        I32x8(r)
    }

    #[inline(always)]
    pub fn to_f32(self) -> F32x8 {
        let mut r = [0f32; LANES];
        for i in 0..LANES {
            r[i] = self.0[i] as f32;
        }
        F32s(r)
    }
}

impl Add for I32x8 {
    type Output = I32x8;
    /// Wrapping, like the machine's lanes; the rasterizer's ranges are
    /// chosen so that it never wraps.
    #[inline(always)]
    fn add(self, o: I32x8) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].wrapping_add(o.0[i]);
        }
        I32x8(r)
    }
}

impl Mul<i32> for I32x8 {
    type Output = I32x8;
    #[inline(always)]
    fn mul(self, k: i32) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].wrapping_mul(k);
        }
        I32x8(r)
    }
}

impl Shr<u32> for I32x8 {
    type Output = I32x8;
    /// Arithmetic: a floor division by `2^k`.
    #[inline(always)]
    fn shr(self, k: u32) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] >>= k;
        }
        I32x8(r)
    }
}

impl Shl<u32> for I32x8 {
    type Output = I32x8;
    /// Wrapping, like the machine's lanes.
    #[inline(always)]
    fn shl(self, k: u32) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].wrapping_shl(k);
        }
        I32x8(r)
    }
}

impl Sub for I32x8 {
    type Output = I32x8;
    /// Wrapping, like [`Add`].
    #[inline(always)]
    fn sub(self, o: I32x8) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].wrapping_sub(o.0[i]);
        }
        I32x8(r)
    }
}

impl Mul for I32x8 {
    type Output = I32x8;
    /// Wrapping: the low 32 bits of each product.
    #[inline(always)]
    fn mul(self, o: I32x8) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].wrapping_mul(o.0[i]);
        }
        I32x8(r)
    }
}

impl BitAnd for I32x8 {
    type Output = I32x8;
    #[inline(always)]
    fn bitand(self, o: I32x8) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] &= o.0[i];
        }
        I32x8(r)
    }
}

impl BitOr for I32x8 {
    type Output = I32x8;
    #[inline(always)]
    fn bitor(self, o: I32x8) -> I32x8 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] |= o.0[i];
        }
        I32x8(r)
    }
}

impl M32x8 {
    /// From one flag per lane.
    #[inline(always)]
    pub fn from_bools(b: [bool; LANES]) -> M32x8 {
        let mut m = [0u32; LANES];
        for i in 0..LANES {
            m[i] = if b[i] { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    /// Whether lane `i` is set.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> bool {
        self.0[i] != 0
    }

    /// Bit `i` set where lane `i` is. `AVX2`: called from the AVX2 version
    /// of a kernel, which takes the lanes' signs in one instruction
    /// (gathered lane by lane, the bits made the vectorizer rebuild a whole
    /// eight-lane setup around them in 4-wide halves).
    #[inline(always)]
    pub fn bits<const AVX2: bool>(&self) -> u32 {
        #[cfg(target_arch = "x86_64")]
        if AVX2 {
            // SAFETY: `AVX2` is the kernel's: true only in its AVX2 version.
            return unsafe { mask_bits_avx2(self) };
        }
        let mut bits = 0;
        for i in 0..LANES {
            bits |= u32::from(self.0[i] != 0) << i;
        }
        bits
    }

    /// `a` where the mask is set, else `b`, for i32 lanes.
    #[inline(always)]
    pub fn select_i32(self, a: I32x8, b: I32x8) -> I32x8 {
        let mut r = [0i32; LANES];
        for i in 0..LANES {
            r[i] = (a.0[i] & self.0[i] as i32) | (b.0[i] & !self.0[i] as i32);
        }
        I32x8(r)
    }

    /// `a` where the mask is set, else `b`, for u32 lanes.
    #[inline(always)]
    pub fn select_u32(self, a: [u32; LANES], b: [u32; LANES]) -> [u32; LANES] {
        let mut r = [0u32; LANES];
        for i in 0..LANES {
            r[i] = (a[i] & self.0[i]) | (b[i] & !self.0[i]);
        }
        r
    }
}

/// [`M32x8::bits`] in AVX2: a set lane is all ones, so its sign is set.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn mask_bits_avx2(m: &M32x8) -> u32 {
    use std::arch::x86_64::{__m256, _mm256_movemask_ps};
    // SAFETY: AVX2 is enabled (the caller's promise); a mask is 32 bytes of
    // eight 32-bit lanes, as the register is.
    unsafe { _mm256_movemask_ps(std::mem::transmute::<M32x8, __m256>(*m)) as u32 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_tests_and_steps() {
        let e = I32x8::splat(-3) + I32x8::IOTA * 2;
        assert_eq!(e.0, [-3, -1, 1, 3, 5, 7, 9, 11]);
        assert_eq!(e.non_negative().0.map(|m| m != 0), [false, false, true, true, true, true, true, true]);
        assert!(!(e | I32x8::splat(i32::MIN)).non_negative().any());
        assert_eq!(I32x8::IOTA.le(2).0.map(|m| m != 0), [true, true, true, false, false, false, false, false]);
    }

    /// A mask's bits are its lanes in order, portably and in AVX2.
    #[test]
    fn mask_bits_are_the_lanes_in_order() {
        for bits in 0..256u32 {
            let m = M32x8::from_bools(std::array::from_fn(|i| bits >> i & 1 != 0));
            assert_eq!(m.bits::<false>(), bits);
            #[cfg(target_arch = "x86_64")]
            if crate::wide::has_avx2() {
                assert_eq!(m.bits::<true>(), bits, "AVX2");
            }
        }
    }
}
