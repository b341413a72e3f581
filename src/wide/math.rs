//! `pow` built from IEEE basic operations only, so that every SIMD width
//! and the scalar twin agree bit for bit: an integer exponent (a
//! material's shininess, a spot's exponent, nearly always) by squaring in
//! f64, any other from `exp2` and `log2`.

use super::{F32s, F32x8, M32s};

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

/// The largest exponent raised by squaring: the scene format's shininess
/// stops at 1000, a spot's exponent at 128.
const BY_SQUARING: u32 = 1024;

/// `x^e` lane by lane, for `x >= 0` and finite `e >= 0`, with `0^0 = 1`;
/// bases below 2^-126 count as 0, results below 2^-126 flush to 0. A lane
/// whose exponent is an integer up to [`BY_SQUARING`] is raised by
/// squaring ([`by_squaring`]), any other by [`by_logarithm`]; each lane's
/// result depends on its own `x` and `e` only, whatever its neighbours'.
#[inline(always)]
pub fn pow0<const N: usize>(x: F32s<N>, e: F32s<N>) -> F32s<N> {
    let (mut k, mut integer) = ([0u32; N], [0u32; N]);
    for i in 0..N {
        let (whole, is_whole) = whole_exponent(e.0[i]);
        k[i] = whole;
        integer[i] = if is_whole { u32::MAX } else { 0 };
    }
    let integer = M32s(integer);
    let (positive, base) = bases(x);
    let r = if integer.all() {
        by_squaring(base, k)
    } else if !integer.any() {
        by_logarithm(base, e)
    } else {
        integer.select(by_squaring(base, k), by_logarithm(base, e))
    };
    at_zero_bases(positive, r, e.eq(F32s::<N>::ZERO))
}

/// [`pow0`] with one exponent `e` for every lane, the same bits: the
/// exponent's checks made once, not lane by lane (a material's shininess,
/// a spot's exponent).
#[inline(always)]
pub fn pow0_uniform<const N: usize>(x: F32s<N>, e: f32) -> F32s<N> {
    let (whole, is_whole) = whole_exponent(e);
    let (positive, base) = bases(x);
    let r = if is_whole { raise_all(base, whole) } else { by_logarithm(base, F32s::<N>::splat(e)) };
    at_zero_bases(positive, r, if e == 0.0 { M32s([u32::MAX; N]) } else { M32s([0; N]) })
}

/// An exponent's whole part, clamped to 0..=[`BY_SQUARING`], and whether
/// the exponent is that whole number.
#[inline(always)]
fn whole_exponent(e: f32) -> (u32, bool) {
    // SAFETY: clamped to 0..=BY_SQUARING (`max` and `min` return the other
    // operand for NaN), so within u32. (`as u32` gives the same value, but
    // its saturation and NaN checks keep a loop scalar.)
    let whole: u32 = unsafe { e.max(0.0).min(BY_SQUARING as f32).to_int_unchecked() };
    (whole, whole as f32 == e)
}

/// The lanes of [`pow0`]'s bases that count as positive (2^-126 or more),
/// and the bases to raise: those, and 1 in the other lanes.
#[inline(always)]
fn bases<const N: usize>(x: F32s<N>) -> (M32s<N>, F32s<N>) {
    let positive = x.ge(F32s::<N>::splat(f32::MIN_POSITIVE));
    (positive, positive.select(x, F32s::<N>::ONE))
}

/// The raised bases `r`, and in the lanes whose base counts as 0: 1 where
/// the exponent is 0 (`at_zero`), else 0.
#[inline(always)]
fn at_zero_bases<const N: usize>(positive: M32s<N>, r: F32s<N>, at_zero: M32s<N>) -> F32s<N> {
    positive.select(r, at_zero.select(F32s::<N>::ONE, F32s::<N>::ZERO))
}

/// `x^k` for integers `k`, by squaring in f64, where the ten squarings and
/// products of `x^1024` err by ~2^-43 at most, so that the one rounding to
/// f32 is nearly all the error: closer to `powf` than [`by_logarithm`].
/// When every lane has the same exponent (one material, or a spot's), only
/// its set bits multiply, thirty-two lanes at a time so that they stay in
/// registers; otherwise each lane multiplies where its own bit is set.
/// Either way each lane goes through the same operations on its values, so
/// gets the same bits.
#[inline(always)]
fn by_squaring<const N: usize>(x: F32s<N>, k: [u32; N]) -> F32s<N> {
    let mut uniform = true;
    for i in 0..N {
        uniform &= k[i] == k[0];
    }
    if uniform {
        return raise_all(x, k[0]);
    }
    let (mut base, mut acc, mut bits) = ([0f64; N], [1f64; N], 0);
    for i in 0..N {
        base[i] = f64::from(x.0[i]);
        bits |= k[i];
    }
    let mut bit = 0;
    while bits >> bit != 0 {
        for i in 0..N {
            acc[i] = if k[i] >> bit & 1 != 0 { acc[i] * base[i] } else { acc[i] };
        }
        bit += 1;
        if bits >> bit != 0 {
            for i in 0..N {
                base[i] *= base[i];
            }
        }
    }
    let mut r = [0f32; N];
    for i in 0..N {
        r[i] = to_f32_flushed(acc[i]);
    }
    F32s(r)
}

/// Every lane of `x` to the power `k`: thirty-two lanes at a time where
/// they divide evenly (in AVX2 eight registers of bases and eight of
/// products, all sixteen, and no spills), else sixteen or eight, so that
/// their bases and products stay in registers. Against sixteen at a time,
/// the exponent's bits are walked half as often, with two chains of
/// products to overlap (the dragon's Phong shading: 2.5 M instructions a
/// frame fewer).
#[inline(always)]
fn raise_all<const N: usize>(x: F32s<N>, k: u32) -> F32s<N> {
    let mut r = [0f32; N];
    if N % 32 == 0 {
        raise_runs::<32>(&x.0, k, &mut r);
    } else if N % 16 == 0 {
        raise_runs::<16>(&x.0, k, &mut r);
    } else if N % 8 == 0 {
        raise_runs::<8>(&x.0, k, &mut r);
    } else {
        raise_runs::<1>(&x.0, k, &mut r);
    }
    F32s(r)
}

/// `x^k` into `out`, `C` lanes at a time (the lengths are multiples of `C`).
#[inline(always)]
fn raise_runs<const C: usize>(x: &[f32], k: u32, out: &mut [f32]) {
    for (out, x) in out.chunks_exact_mut(C).zip(x.chunks_exact(C)) {
        out.copy_from_slice(&raise::<C>(x.try_into().expect("C lanes"), k));
    }
}

/// `C` lanes of `x^k`, for one `k`: the bases and their running products
/// in registers while the exponent's bits are walked.
#[inline(always)]
fn raise<const C: usize>(x: &[f32; C], k: u32) -> [f32; C] {
    let (mut base, mut acc) = ([0f64; C], [1f64; C]);
    for i in 0..C {
        base[i] = f64::from(x[i]);
    }
    let mut bits = k;
    while bits != 0 {
        if bits & 1 != 0 {
            for i in 0..C {
                acc[i] *= base[i];
            }
        }
        bits >>= 1;
        if bits != 0 {
            for i in 0..C {
                base[i] *= base[i];
            }
        }
    }
    let mut r = [0f32; C];
    for i in 0..C {
        r[i] = to_f32_flushed(acc[i]);
    }
    r
}

/// Rounded to f32, results below 2^-126 flushed to 0.
#[inline(always)]
fn to_f32_flushed(v: f64) -> f32 {
    let v = v as f32;
    if v < f32::MIN_POSITIVE { 0.0 } else { v }
}

/// `x^e` as `exp2(e · log2(x))`, for positive, normal `x`.
#[inline(always)]
fn by_logarithm<const N: usize>(x: F32s<N>, e: F32s<N>) -> F32s<N> {
    let y = e * log2(x);
    let underflow = y.lt(F32s::<N>::splat(-126.0));
    let clamped = y.max(F32s::<N>::splat(-127.0)).min(F32s::<N>::splat(127.0));
    underflow.select(F32s::<N>::ZERO, exp2(clamped))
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

    /// An integer exponent's power is within one f32 step of the exact
    /// power (f64's `powf`, rounded once), for every base of the sweep.
    #[test]
    fn integer_exponents_are_nearly_correctly_rounded() {
        for i in 1..=20_000 {
            let x = i as f32 / 20_000.0;
            for e in [1.0f32, 2.0, 3.0, 5.0, 20.0, 32.0, 48.0, 77.0, 128.0, 500.0, 1000.0, 1024.0] {
                let exact = (x as f64).powf(e as f64);
                let want = if exact < f32::MIN_POSITIVE as f64 { 0.0 } else { exact as f32 };
                let got = pow0_scalar(x, e);
                let steps = (got.to_bits() as i64 - want.to_bits() as i64).abs();
                assert!(steps <= 1, "{x}^{e}: {got} against {want}");
            }
        }
    }

    /// A lane's power depends on its own base and exponent only: the same
    /// lanes among neighbours of the same exponent, of other integer
    /// exponents, and of fractional ones give the same bits.
    #[test]
    fn a_lane_is_raised_alike_whatever_its_neighbours() {
        let mut rng = crate::test_rng::XorShift(0x9e37_79b9_7f4a_7c15);
        for _ in 0..2_000 {
            let x = rng.below(1_000_001) as f32 / 1_000_000.0;
            let e = [0.0, 1.0, 7.0, 48.0, 128.0, 1000.0, 0.5, 77.7, 1500.0][rng.below(9) as usize];
            let alone = pow0(F32x8::splat(x), F32x8::splat(e)).0[3];
            let neighbours =
                [[e; LANES], [0.0, 3.0, 64.0, e, 1000.0, 5.0, 48.0, 2.0], [0.5, 3.0, 64.0, e, 1.5, 5.0, 48.0, 999.9]];
            for others in neighbours {
                let bases = [0.3, 0.9, 1e-30, x, 0.0, 1.0, 0.75, 0.5];
                let got = pow0(F32s(bases), F32s(others)).0[3];
                assert_eq!(got.to_bits(), alone.to_bits(), "{x}^{e} beside {others:?}");
            }
        }
    }

    /// Fractional exponents, and integers above `BY_SQUARING`, go by the
    /// logarithm, to its bound.
    #[test]
    fn other_exponents_go_by_the_logarithm() {
        for i in 0..=2000 {
            let x = i as f32 / 2000.0;
            for e in [0.25f32, 0.5, 2.5, 47.9, 77.7, 999.5, 1025.0, 1500.0] {
                let want = if x > 0.0 { (x as f64).powf(e as f64) } else { 0.0 };
                let got = pow0_scalar(x, e) as f64;
                assert!((got - want).abs() < 2e-6, "{x}^{e}: {got} against {want}");
                if x > 0.0 {
                    let by_log = by_logarithm(F32x8::splat(x), F32x8::splat(e)).0[0];
                    assert_eq!(pow0_scalar(x, e).to_bits(), by_log.to_bits(), "{x}^{e}");
                }
            }
        }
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

    /// One exponent for every lane gives the bits of that exponent in each
    /// lane: integers (by squaring), fractions and integers past
    /// `BY_SQUARING` (by the logarithm), 0, and NaN.
    #[test]
    fn a_uniform_exponent_gives_the_lanes_bits() {
        let mut rng = crate::test_rng::XorShift(0x0123_4567_89ab_cdef);
        for e in [0.0f32, 1.0, 2.0, 7.0, 48.0, 128.0, 1000.0, 1024.0, 0.5, 77.7, 1025.0, 1500.0, f32::NAN] {
            for _ in 0..200 {
                let x: [f32; 64] = std::array::from_fn(|i| match i % 16 {
                    0 => 0.0,
                    1 => 1e-40,
                    2 => 1.0,
                    _ => rng.below(1_000_001) as f32 / 1_000_000.0,
                });
                let (uniform, lanes) = (pow0_uniform(F32s(x), e), pow0(F32s(x), F32s::<64>::splat(e)));
                assert_eq!(uniform.0.map(f32::to_bits), lanes.0.map(f32::to_bits), "exponent {e}");
                // And as each lane alone among neighbours of other exponents,
                // which raise lane by lane rather than in runs of lanes.
                for (i, &x) in x.iter().enumerate().step_by(5) {
                    let mixed = pow0(
                        F32s([x, 0.3, 0.9, 0.5, 1.0, 0.7, 0.2, 0.1]),
                        F32s([e, 3.0, 64.0, 5.0, 0.5, 2.0, 1.0, 9.0]),
                    );
                    assert_eq!(uniform.0[i].to_bits(), mixed.0[0].to_bits(), "{x}^{e}");
                }
            }
        }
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
