//! Eight f32 lanes at once, for the fast path's shading.
//!
//! `F32x8` is a plain `[f32; 8]` with element-wise operations written as
//! loops over the lanes. The compiler turns each loop into SIMD
//! instructions (SSE2 on any x86-64, two 4-wide operations; AVX2 and
//! AVX-512 where the build enables them), and because every operation is an
//! IEEE-754 basic operation (add, mul, div, sqrt, min, max, compare, bit
//! select), the vector code and the same loop run lane by lane give the same
//! bits: there is no approximate reciprocal and no fused multiply-add in only
//! some backends. `pow` is the one transcendental: a polynomial `exp2(e ·
//! log2(x))` built from those same operations, so it too is identical at
//! every width. Intrinsics never appear outside this module (there are
//! none at all).

mod math;
mod vec3;

pub use vec3::Vec3x8;

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

pub const LANES: usize = 8;

/// Eight f32 lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct F32x8(pub [f32; LANES]);

/// A lane mask: all bits set (true) or clear (false) per lane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M32x8(pub [u32; LANES]);

impl F32x8 {
    pub const ZERO: F32x8 = F32x8([0.0; LANES]);
    pub const ONE: F32x8 = F32x8([1.0; LANES]);

    #[inline(always)]
    pub fn splat(v: f32) -> Self {
        F32x8([v; LANES])
    }

    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f32) -> Self {
        F32x8(std::array::from_fn(f))
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f32) -> f32) -> Self {
        let mut out = self.0;
        for v in &mut out {
            *v = f(*v);
        }
        F32x8(out)
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let mut out = self.0;
        for (v, w) in out.iter_mut().zip(o.0) {
            *v = f(*v, w);
        }
        F32x8(out)
    }

    #[inline(always)]
    fn compare(self, o: Self, f: impl Fn(f32, f32) -> bool) -> M32x8 {
        let mut out = [0u32; LANES];
        for ((m, a), b) in out.iter_mut().zip(self.0).zip(o.0) {
            *m = if f(a, b) { u32::MAX } else { 0 };
        }
        M32x8(out)
    }

    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f32::sqrt)
    }

    /// The lane-wise maximum; NaN lanes of `self` give `o`.
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        self.zip(o, |a, b| if a > b { a } else { b })
    }

    #[inline(always)]
    pub fn min(self, o: Self) -> Self {
        self.zip(o, |a, b| if a < b { a } else { b })
    }

    #[inline(always)]
    pub fn lt(self, o: Self) -> M32x8 {
        self.compare(o, |a, b| a < b)
    }

    #[inline(always)]
    pub fn gt(self, o: Self) -> M32x8 {
        self.compare(o, |a, b| a > b)
    }

    #[inline(always)]
    pub fn eq(self, o: Self) -> M32x8 {
        self.compare(o, |a, b| a == b)
    }

    /// Clamped to `[0, 1]`; NaN becomes 0.
    #[inline(always)]
    pub fn clamp01(self) -> Self {
        self.map(|v| {
            if v > 0.0 {
                if v < 1.0 { v } else { 1.0 }
            } else {
                0.0
            }
        })
    }

    /// `x^e` for `x >= 0` with `0^0 = 1`, accurate to about 1e-6 relative
    /// for the exponents of the lighting equation (see `math`).
    #[inline(always)]
    pub fn pow0(self, e: Self) -> Self {
        math::pow0(self, e)
    }
}

impl M32x8 {
    /// `a` where the mask is set, else `b`.
    #[inline(always)]
    pub fn select(self, a: F32x8, b: F32x8) -> F32x8 {
        F32x8(std::array::from_fn(|i| {
            f32::from_bits((a.0[i].to_bits() & self.0[i]) | (b.0[i].to_bits() & !self.0[i]))
        }))
    }

    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().any(|&m| m != 0)
    }
}

macro_rules! binary {
    ($trait:ident, $fn:ident, $op:tt) => {
        impl $trait for F32x8 {
            type Output = F32x8;
            #[inline(always)]
            fn $fn(self, o: F32x8) -> F32x8 {
                self.zip(o, |a, b| a $op b)
            }
        }
        impl $trait<f32> for F32x8 {
            type Output = F32x8;
            #[inline(always)]
            fn $fn(self, o: f32) -> F32x8 {
                self.zip(F32x8::splat(o), |a, b| a $op b)
            }
        }
    };
}
binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl Neg for F32x8 {
    type Output = F32x8;
    #[inline(always)]
    fn neg(self) -> F32x8 {
        self.map(|v| -v)
    }
}

impl BitAnd for M32x8 {
    type Output = M32x8;
    #[inline(always)]
    fn bitand(self, o: M32x8) -> M32x8 {
        M32x8(std::array::from_fn(|i| self.0[i] & o.0[i]))
    }
}

impl BitOr for M32x8 {
    type Output = M32x8;
    #[inline(always)]
    fn bitor(self, o: M32x8) -> M32x8 {
        M32x8(std::array::from_fn(|i| self.0[i] | o.0[i]))
    }
}

impl Not for M32x8 {
    type Output = M32x8;
    #[inline(always)]
    fn not(self) -> M32x8 {
        M32x8(self.0.map(|m| !m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn select_and_compare() {
        let a = F32x8::from_fn(|i| i as f32);
        let m = a.lt(F32x8::splat(4.0));
        let s = m.select(F32x8::ONE, F32x8::ZERO);
        assert_eq!(s.0, [1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(m.any() && !(!m & m).any());
    }

    #[test]
    fn clamp_handles_nan() {
        let v = F32x8([
            f32::NAN,
            -1.0,
            0.5,
            2.0,
            0.0,
            1.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ]);
        assert_eq!(v.clamp01().0, [0.0, 0.0, 0.5, 1.0, 0.0, 1.0, 1.0, 0.0]);
    }
}
