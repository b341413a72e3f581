//! `pow` from `exp2` and `log2`, lane by lane, from IEEE basic operations
//! only, so that every SIMD width and the scalar loop agree bit for bit.

use super::F32x8;

const SQRT_2: f32 = std::f32::consts::SQRT_2;

/// log2 of one positive, finite, normal f32: x = m · 2^k with m in
/// [√½, √2), then log2 m = (2 / ln 2) · atanh(t) with t = (m − 1)/(m + 1),
/// |t| ≤ 0.172, by its odd series to t^9 (truncation < 4e-10).
#[inline(always)]
fn log2(x: f32) -> f32 {
    let bits = x.to_bits();
    let mut k = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    if m > SQRT_2 {
        m *= 0.5;
        k += 1;
    }
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let series =
        t * (2.0 + t2 * (2.0 / 3.0 + t2 * (2.0 / 5.0 + t2 * (2.0 / 7.0 + t2 * (2.0 / 9.0)))));
    k as f32 + series * std::f32::consts::LOG2_E
}

/// 2^x: x = n + f with n an integer and f in [−½, ½], 2^f by the Cephes
/// `exp2f` polynomial (relative error ~1e-7), 2^n by the exponent bits.
/// Underflows to 0 below −126 and saturates at 2^127.
#[inline(always)]
fn exp2(x: f32) -> f32 {
    if x < -126.0 {
        return 0.0;
    }
    let x = if x > 127.0 { 127.0 } else { x };
    let n = (x + 0.5).floor();
    let f = x - n;
    let p = f
        * (((((1.535_336_2e-4 * f + 1.339_887_4e-3) * f + 9.618_437e-3) * f + 5.550_332_5e-2) * f
            + 0.240_226_48)
            * f
            + std::f32::consts::LN_2);
    (1.0 + p) * f32::from_bits(((n as i32 + 127) as u32) << 23)
}

/// One lane of [`pow0`].
#[inline(always)]
pub fn pow0_scalar(x: f32, e: f32) -> f32 {
    if x > 0.0 {
        // Subnormal bases (below 2^-126) are as good as 0 here.
        if x < f32::MIN_POSITIVE {
            if e == 0.0 { 1.0 } else { 0.0 }
        } else {
            exp2(e * log2(x))
        }
    } else if e == 0.0 {
        1.0
    } else {
        0.0
    }
}

#[inline(always)]
pub fn pow0(x: F32x8, e: F32x8) -> F32x8 {
    F32x8(std::array::from_fn(|i| pow0_scalar(x.0[i], e.0[i])))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow_matches_std_for_the_lighting_range() {
        let mut worst: f64 = 0.0;
        for i in 0..=2000 {
            let x = i as f32 / 2000.0;
            for e in [
                0.0f32, 0.5, 1.0, 2.0, 5.0, 20.0, 32.0, 77.0, 128.0, 150.0, 1000.0,
            ] {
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
        assert_eq!(pow0_scalar(0.5, 1000.0), 0.0);
        assert!((pow0_scalar(0.5, 2.0) - 0.25).abs() < 1e-7);
    }

    #[test]
    fn lanes_equal_the_scalar_twin() {
        let x = F32x8([0.0, 1e-30, 0.1, 0.5, 0.7, 0.9, 0.999, 1.0]);
        let e = F32x8([0.0, 1.0, 3.0, 30.0, 0.0, 128.0, 1000.0, 7.0]);
        let v = pow0(x, e);
        for i in 0..crate::wide::LANES {
            assert_eq!(v.0[i].to_bits(), pow0_scalar(x.0[i], e.0[i]).to_bits());
        }
    }
}
