//! `pow` from `exp2` and `log2`, branch-free over the lanes and built from
//! IEEE basic operations only, so that every SIMD width and the scalar twin
//! agree bit for bit.

use super::{F32s, F32x8};

const SQRT_2: f32 = std::f32::consts::SQRT_2;

/// log2 of positive, finite, normal values: x = m · 2^k with m in
/// [√½, √2), then log2 m = (2 / ln 2) · atanh(t) with t = (m − 1)/(m + 1),
/// |t| ≤ 0.172, by its odd series to t^9 (truncation < 4e-10).
#[inline(always)]
fn log2<const N: usize>(x: F32s<N>) -> F32s<N> {
    let mut k = [0f32; N];
    let mut m = [0f32; N];
    for i in 0..N {
        let bits = x.0[i].to_bits();
        let big = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000) > SQRT_2;
        // The mantissa in [1, 2), halved (and the exponent raised) above √2.
        let exponent = ((bits >> 23) & 0xff) as i32 - 127 + i32::from(big);
        m[i] = f32::from_bits((bits & 0x007f_ffff) | if big { 0x3f00_0000 } else { 0x3f80_0000 });
        k[i] = exponent as f32;
    }
    let m = F32s(m);
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let series = t * ((t2 * ((t2 * ((t2 * ((t2 * (2.0 / 9.0)) + 2.0 / 7.0)) + 2.0 / 5.0)) + 2.0 / 3.0)) + 2.0);
    F32s(k) + series * std::f32::consts::LOG2_E
}

/// 2^x for x in [−127, 127] (a precondition: pow0 clamps its argument):
/// x = n + f with n = floor(x + ½) and f in
/// [−½, ½], 2^f by the Cephes `exp2f` polynomial (relative error ~1e-7),
/// 2^n by the exponent bits.
#[inline(always)]
fn exp2<const N: usize>(x: F32s<N>) -> F32s<N> {
    let mut n = [0f32; N];
    let mut scale = [0f32; N];
    for i in 0..N {
        // floor by truncation, corrected below zero (no libm call: x86-64's
        // baseline has no SIMD floor).
        let r = x.0[i] + 0.5;
        debug_assert!((-127.0..=127.0).contains(&x.0[i]), "exp2 of {}", x.0[i]);
        // SAFETY: x is in [−127, 127] (pow0 clamps it; NaN never reaches
        // here), so r is finite and within i32. (`as i32` gives the same
        // value, but its saturation and NaN checks kept this loop scalar.)
        let t: i32 = unsafe { r.to_int_unchecked() };
        let fl = if (t as f32) > r { t - 1 } else { t };
        n[i] = fl as f32;
        scale[i] = f32::from_bits(((fl + 127) as u32) << 23);
    }
    let f = x - F32s(n);
    let p = f
        * ((f
            * ((f * ((f * ((f * ((f * 1.535_336_2e-4) + 1.339_887_4e-3)) + 9.618_437e-3)) + 5.550_332_5e-2))
                + 0.240_226_48))
            + std::f32::consts::LN_2);
    (p + 1.0) * F32s(scale)
}

/// `x^e` lane by lane, for `x >= 0` and finite `e >= 0`, with `0^0 = 1`;
/// bases below 2^-126 count as 0, results below 2^-126 flush to 0.
#[inline(always)]
pub fn pow0<const N: usize>(x: F32s<N>, e: F32s<N>) -> F32s<N> {
    let tiny = F32s::<N>::splat(f32::MIN_POSITIVE);
    let positive = x.ge(tiny);
    let y = e * log2(positive.select(x, F32s::<N>::ONE));
    let underflow = y.lt(F32s::<N>::splat(-126.0));
    let clamped = y.max(F32s::<N>::splat(-127.0)).min(F32s::<N>::splat(127.0));
    let r = underflow.select(F32s::<N>::ZERO, exp2(clamped));
    let at_zero = e.eq(F32s::<N>::ZERO).select(F32s::<N>::ONE, F32s::<N>::ZERO);
    positive.select(r, at_zero)
}

/// One lane of `pow0`, for scalar callers and for tests.
pub fn pow0_scalar(x: f32, e: f32) -> f32 {
    pow0(F32x8::splat(x), F32x8::splat(e)).0[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wide::LANES;

    #[test]
    fn pow_matches_std_for_the_lighting_range() {
        let mut worst: f64 = 0.0;
        for i in 0..=2000 {
            let x = i as f32 / 2000.0;
            for e in [0.0f32, 0.5, 1.0, 2.0, 5.0, 20.0, 32.0, 77.0, 128.0, 150.0, 1000.0] {
                let want = if x > 0.0 {
                    (x as f64).powf(e as f64)
                } else if e == 0.0 {
                    1.0
                } else {
                    0.0
                };
                let got = pow0_scalar(x, e) as f64;
                // Absolute error is what shows in an 8-bit channel.
                worst = worst.max((got - want).abs());
            }
        }
        assert!(worst < 2e-6, "worst absolute error {worst}");
    }

    #[test]
    fn pow_special_values() {
        assert_eq!(pow0_scalar(0.0, 0.0), 1.0);
        assert_eq!(pow0_scalar(0.0, 3.0), 0.0);
        assert_eq!(pow0_scalar(1.0, 1000.0), 1.0);
        assert_eq!(pow0_scalar(1e-40, 2.0), 0.0);
        assert_eq!(pow0_scalar(1e-40, 0.0), 1.0);
        assert_eq!(pow0_scalar(0.5, 1000.0), 0.0);
        assert!((pow0_scalar(0.5, 2.0) - 0.25).abs() < 1e-7);
        assert!((pow0_scalar(2.0, 3.0) - 8.0).abs() < 1e-5);
    }

    #[test]
    fn lanes_equal_the_scalar_twin() {
        let x = F32s([0.0, 1e-30, 0.1, 0.5, 0.7, 0.9, 0.999, 1.0]);
        let e = F32s([0.0, 1.0, 3.0, 30.0, 0.0, 128.0, 1000.0, 7.0]);
        let v = pow0(x, e);
        for i in 0..LANES {
            assert_eq!(v.0[i].to_bits(), pow0_scalar(x.0[i], e.0[i]).to_bits());
        }
    }
}
