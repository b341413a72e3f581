//! Eight f64 lanes: the setup's depth planes, from the exact edge
//! functions, and the vertex stage's snap to fixed point, each computed as
//! its scalar twin computes it, so that both give the same bits.
#![allow(clippy::needless_range_loop)]

use super::{F32s, F32x8, I32x8, LANES};
use std::ops::{Add, Div, Mul, Sub};

#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct F64x8(pub [f64; LANES]);

impl F64x8 {
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        F64x8([v; LANES])
    }

    /// Exact: every i32 is an f64.
    #[inline(always)]
    pub fn from_i32(v: I32x8) -> Self {
        let mut r = [0f64; LANES];
        for i in 0..LANES {
            r[i] = f64::from(v.0[i]);
        }
        F64x8(r)
    }

    /// Exact: every f32 is an f64.
    #[inline(always)]
    pub fn from_f32(v: F32x8) -> Self {
        let mut r = [0f64; LANES];
        for i in 0..LANES {
            r[i] = f64::from(v.0[i]);
        }
        F64x8(r)
    }

    /// Rounded to the nearest f32, as `as f32` rounds.
    #[inline(always)]
    pub fn to_f32(self) -> F32x8 {
        let mut r = [0f32; LANES];
        for i in 0..LANES {
            r[i] = self.0[i] as f32;
        }
        F32s(r)
    }

    #[inline(always)]
    pub fn abs(self) -> Self {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].abs();
        }
        F64x8(r)
    }

    /// The magnitude of `self` with the sign of `sign`, as `f64::copysign`.
    #[inline(always)]
    pub fn copysign(self, sign: F64x8) -> Self {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = r[i].copysign(sign.0[i]);
        }
        F64x8(r)
    }

    /// Truncated toward zero and saturated, as `as i32` converts (NaN
    /// becomes 0). Clamped first, so that the conversion itself needs no
    /// checks and stays one vector instruction.
    #[inline(always)]
    pub fn to_i32(self) -> I32x8 {
        let mut r = [0i32; LANES];
        for i in 0..LANES {
            let v = self.0[i];
            let clamped = if v >= -2_147_483_648.0 { v } else { -2_147_483_648.0 };
            let clamped = if clamped <= 2_147_483_647.0 { clamped } else { 2_147_483_647.0 };
            // NaN fails both comparisons above and is still NaN here.
            let clamped = if v.is_nan() { 0.0 } else { clamped };
            // SAFETY: `clamped` is finite and within i32's range.
            r[i] = unsafe { clamped.to_int_unchecked::<i32>() };
        }
        I32x8(r)
    }
}

macro_rules! binary {
    ($trait:ident, $fn:ident, $op:tt) => {
        impl $trait for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $fn(self, o: F64x8) -> F64x8 {
                let mut r = self.0;
                for i in 0..LANES {
                    r[i] = self.0[i] $op o.0[i];
                }
                F64x8(r)
            }
        }
    };
}
binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = F64x8::from_i32(I32x8([1 << 25, -(1 << 25), 3, -7, 0, 1, 2, 3]));
        let b = F64x8::from_f32(F32s([0.1, 2.5, -1.0, 1e-8, 0.0, -0.0, 7.0, 1.0]));
        let got = ((a * b - b) / (a + F64x8::splat(0.5))).to_f32();
        for i in 0..LANES {
            let want = ((a.0[i] * b.0[i] - b.0[i]) / (a.0[i] + 0.5)) as f32;
            assert_eq!(got.0[i].to_bits(), want.to_bits(), "lane {i}");
        }
        assert_eq!(F64x8::splat(-2.0).abs(), F64x8::splat(2.0));
        assert_eq!(
            F64x8([0.5, 1.0, -3.0, -0.0, 0.0, 7.0, 8.0, 9.0]).copysign(b).0,
            [0.5, 1.0, -3.0, 0.0, 0.0, -7.0, 8.0, 9.0]
        );
    }

    #[test]
    fn to_i32_converts_as_as_does() {
        let edge = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            2_147_483_647.9,
            2_147_483_648.0,
            -2_147_483_648.9,
            -2_147_483_649.0,
            -0.0,
            0.99,
            -0.99,
            -1.5,
            1e300,
        ];
        for lanes in edge.chunks(LANES).map(|c| std::array::from_fn(|i| c.get(i).copied().unwrap_or(3.7))) {
            let got = F64x8(lanes).to_i32();
            for i in 0..LANES {
                assert_eq!(got.0[i], lanes[i] as i32, "{}", lanes[i]);
            }
        }
    }
}
