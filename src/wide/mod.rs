//! Eight lanes at once, for the fast path: f32 for shading and depth,
//! i32 for coverage.
//!
//! `F32x8` is a plain `[f32; 8]` with element-wise operations written as
//! index loops over the lanes, all `#[inline(always)]`. The compiler turns
//! each loop into SIMD instructions (SSE2 on any x86-64, as two 4-wide
//! operations; AVX2 or AVX-512 where the build enables them), and because
//! every operation is an IEEE-754 basic operation (add, mul, div, sqrt,
//! compare, bit select, int conversion), the vector code and the same loop
//! run lane by lane give the same bits: there is no approximate reciprocal
//! and no fused multiply-add in only some backends. `pow` is the one
//! transcendental: repeated squaring in f64 for an integer exponent, else a
//! polynomial `exp2(e · log2(x))`, built from those same operations, so it
//! too is identical at every width. The lane types use
//! no intrinsics (index loops are what the auto-vectorizer handles best,
//! hence the `needless_range_loop` allowance); only `memory` does, for
//! moving data: prefetches, streaming stores, and transposes into and out
//! of lanes, where what the vectorizer made of plain copies measured
//! slower.
//!
//! **Kernels.** `kernel!` compiles a function twice (baseline and AVX2,
//! picked at run time), or three times with AVX-512 for the few kernels
//! measured faster so on CPUs that run 512-bit work at full clock
//! ([`has_avx512_kernels`]: AMD's). Kernel bodies avoid closures: a closure
//! does not inherit the enclosing function's target features, so it is
//! compiled for the baseline and called, not inlined (the AVX2 build of the
//! tile rasterizer ran 2× slower until they were removed).
//!
//! **Intrinsics beside portable twins.** Where the vectorizer assembled a
//! hot loop from 4-wide halves with inserts, shuffles and blends, or
//! spilled, the loop has an AVX2 twin in intrinsics, chosen by the `const
//! AVX2` that `kernel!` gives each body: in `memory`, the moves into and
//! out of lanes (`transpose_4x8`, `transpose_8x4`, `vec3_columns`,
//! `write_color_pairs`); outside `wide`, a narrow triangle's setup and its
//! blocks of two rows by four samples, a tiny record's blocks, the
//! eight-wide rows of wider triangles, and the setup's sixteen centres of
//! eight tiny triangles. Unit tests hold each twin to the portable form's
//! bits on thousands of random inputs.
//!
//! **AVX-512 for the lighting.** The lighting of a batch of 64 samples
//! (`shade::Batch::light`) is compiled a third time with AVX-512 and called
//! where the CPU has it ([`has_avx512`]): thirty-two registers of sixteen
//! lanes hold most of a batch's values, which spill at every operation with
//! AVX2's sixteen of eight. Whole kernels so compiled measured slower on
//! Intel. The same IEEE operations, so the same bits: `LUMINA_NO_AVX2` and
//! `LUMINA_NO_AVX512` switch the builds off, `LUMINA_AVX512_KERNELS=0|1`
//! the third builds of whole kernels, and a CLI test renders with each.
//!
//! The rule that paid most: look at what the vectorizer made of a hot loop
//! before measuring around it.
#![allow(clippy::needless_range_loop)]

mod f64;
mod int;
mod math;
mod memory;
mod vec3;

pub use f64::F64x8;
pub use int::I32x8;
pub use math::pow0_scalar;
pub use memory::{
    Plain, prefetch, prefetch_at, store_whole, stream_copy, stream_fence, stream_line, transpose_4x8, transpose_8x4,
    vec3_columns, write_color_pairs,
};
#[cfg(target_arch = "x86_64")]
pub use memory::{hidden_ps, stream_line_avx};
pub use vec3::{Vec3s, Vec3x8};

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

pub const LANES: usize = 8;

/// `N` f32 lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct F32s<const N: usize>(pub [f32; N]);

/// A lane mask: all bits set (true) or clear (false) per lane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M32s<const N: usize>(pub [u32; N]);

/// Eight f32 lanes, the fast path's usual width.
pub type F32x8 = F32s<LANES>;
pub type M32x8 = M32s<LANES>;

impl<const N: usize> F32s<N> {
    pub const ZERO: Self = F32s([0.0; N]);
    pub const ONE: Self = F32s([1.0; N]);

    #[inline(always)]
    pub fn splat(v: f32) -> Self {
        F32s([v; N])
    }

    #[inline(always)]
    pub fn sqrt(self) -> Self {
        let mut o = self.0;
        for i in 0..N {
            o[i] = self.0[i].sqrt();
        }
        F32s(o)
    }

    /// The lane-wise maximum (`o` where either is NaN).
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        let mut r = self.0;
        for i in 0..N {
            r[i] = if self.0[i] > o.0[i] { self.0[i] } else { o.0[i] };
        }
        F32s(r)
    }

    /// The lane-wise minimum (`o` where either is NaN).
    #[inline(always)]
    pub fn min(self, o: Self) -> Self {
        let mut r = self.0;
        for i in 0..N {
            r[i] = if self.0[i] < o.0[i] { self.0[i] } else { o.0[i] };
        }
        F32s(r)
    }

    #[inline(always)]
    pub fn lt(self, o: Self) -> M32s<N> {
        let mut m = [0u32; N];
        for i in 0..N {
            m[i] = if self.0[i] < o.0[i] { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    #[inline(always)]
    pub fn gt(self, o: Self) -> M32s<N> {
        o.lt(self)
    }

    #[inline(always)]
    pub fn ge(self, o: Self) -> M32s<N> {
        let mut m = [0u32; N];
        for i in 0..N {
            m[i] = if self.0[i] >= o.0[i] { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    #[inline(always)]
    pub fn eq(self, o: Self) -> M32s<N> {
        let mut m = [0u32; N];
        for i in 0..N {
            m[i] = if self.0[i] == o.0[i] { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    /// Set where the lane is neither infinite nor NaN.
    #[inline(always)]
    pub fn finite(self) -> M32s<N> {
        let mut m = [0u32; N];
        for i in 0..N {
            m[i] = if self.0[i].abs() < f32::INFINITY { u32::MAX } else { 0 };
        }
        M32s(m)
    }

    /// Clamped to `[0, 1]`; NaN becomes 0.
    #[inline(always)]
    pub fn clamp01(self) -> Self {
        let positive = self.gt(Self::ZERO);
        positive.select(self.min(Self::ONE), Self::ZERO)
    }

    /// `x^e` for `x >= 0` with `0^0 = 1`, to about 2e-6, or nearly
    /// correctly rounded for an integer `e` (see `math`).
    #[inline(always)]
    pub fn pow0(self, e: Self) -> Self {
        math::pow0(self, e)
    }

    /// [`F32s::pow0`] with the exponent `e` in every lane, the same bits.
    #[inline(always)]
    pub fn pow0_uniform(self, e: f32) -> Self {
        math::pow0_uniform(self, e)
    }
}

impl<const N: usize> M32s<N> {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: bool) -> Self {
        M32s([if v { u32::MAX } else { 0 }; N])
    }

    /// `a`'s lanes where the mask is set, else `b`'s.
    #[inline(always)]
    pub fn select_mask(self, a: M32s<N>, b: M32s<N>) -> M32s<N> {
        let mut r = [0u32; N];
        for i in 0..N {
            r[i] = (a.0[i] & self.0[i]) | (b.0[i] & !self.0[i]);
        }
        M32s(r)
    }

    /// `a` where the mask is set, else `b`.
    #[inline(always)]
    pub fn select(self, a: F32s<N>, b: F32s<N>) -> F32s<N> {
        let mut r = [0f32; N];
        for i in 0..N {
            r[i] = f32::from_bits((a.0[i].to_bits() & self.0[i]) | (b.0[i].to_bits() & !self.0[i]));
        }
        F32s(r)
    }

    #[inline(always)]
    pub fn all(self) -> bool {
        let mut acc = u32::MAX;
        for i in 0..N {
            acc &= self.0[i];
        }
        acc == u32::MAX
    }

    #[inline(always)]
    pub fn any(self) -> bool {
        let mut acc = 0;
        for i in 0..N {
            acc |= self.0[i];
        }
        acc != 0
    }
}

macro_rules! binary {
    ($trait:ident, $fn:ident, $op:tt) => {
        impl<const N: usize> $trait for F32s<N> {
            type Output = F32s<N>;
            #[inline(always)]
            fn $fn(self, o: F32s<N>) -> F32s<N> {
                let mut r = self.0;
                for i in 0..N {
                    r[i] = self.0[i] $op o.0[i];
                }
                F32s(r)
            }
        }
        impl<const N: usize> $trait<f32> for F32s<N> {
            type Output = F32s<N>;
            #[inline(always)]
            fn $fn(self, o: f32) -> F32s<N> {
                self $op F32s::<N>::splat(o)
            }
        }
    };
}
binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl<const N: usize> Neg for F32s<N> {
    type Output = F32s<N>;
    #[inline(always)]
    fn neg(self) -> F32s<N> {
        let mut r = self.0;
        for i in 0..N {
            r[i] = -self.0[i];
        }
        F32s(r)
    }
}

impl<const N: usize> BitAnd for M32s<N> {
    type Output = M32s<N>;
    #[inline(always)]
    fn bitand(self, o: M32s<N>) -> M32s<N> {
        let mut r = self.0;
        for i in 0..N {
            r[i] &= o.0[i];
        }
        M32s(r)
    }
}

impl<const N: usize> BitOr for M32s<N> {
    type Output = M32s<N>;
    #[inline(always)]
    fn bitor(self, o: M32s<N>) -> M32s<N> {
        let mut r = self.0;
        for i in 0..N {
            r[i] |= o.0[i];
        }
        M32s(r)
    }
}

impl<const N: usize> Not for M32s<N> {
    type Output = M32s<N>;
    #[inline(always)]
    fn not(self) -> M32s<N> {
        let mut r = self.0;
        for i in 0..N {
            r[i] = !r[i];
        }
        M32s(r)
    }
}

/// Whether the kernels run their AVX2 build: the CPU has AVX2 and the
/// environment variable `LUMINA_NO_AVX2` is not set (a switch for checking
/// that both builds give the same bits). Decided once per process.
#[inline]
pub fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        static AVX2: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *AVX2
            .get_or_init(|| std::arch::is_x86_feature_detected!("avx2") && std::env::var_os("LUMINA_NO_AVX2").is_none())
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether the fast path's lighting of a batch runs its AVX-512 build (and
/// whether [`has_avx512_kernels`] may say yes): the
/// CPU has AVX-512 F, VL, DQ and BW, and neither `LUMINA_NO_AVX512` nor
/// `LUMINA_NO_AVX2` is set (switches for checking that every build gives
/// the same bits). Decided once per process.
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx512() -> bool {
    use std::arch::is_x86_feature_detected as has;
    static AVX512: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *AVX512.get_or_init(|| {
        has!("avx512f")
            && has!("avx512vl")
            && has!("avx512dq")
            && has!("avx512bw")
            && std::env::var_os("LUMINA_NO_AVX512").is_none()
            && has_avx2()
    })
}

/// Whether the kernels marked `avx512;` in `kernel!` run their AVX-512
/// build: the CPU has what [`has_avx512`] asks, and runs 512-bit work at
/// full speed. AMD's cores with AVX-512 (Zen 4 and later) do; Intel's
/// server cores lower their clock for it and give up a port, and there
/// these builds measured slower (docs/PERFORMANCE.md). Decided once per
/// process; `LUMINA_AVX512_KERNELS=1` or `=0` overrides the vendor's rule
/// (for checking that every build gives the same bits).
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx512_kernels() -> bool {
    static KERNELS: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *KERNELS.get_or_init(|| {
        let full_speed = match std::env::var("LUMINA_AVX512_KERNELS").as_deref() {
            Ok("1") => true,
            Ok("0") => false,
            _ => is_amd(),
        };
        full_speed && has_avx512()
    })
}

/// Whether the CPU is AMD's (its CPUID vendor string).
#[cfg(target_arch = "x86_64")]
fn is_amd() -> bool {
    let id = std::arch::x86_64::__cpuid(0);
    let word = |w: &[u8; 4]| u32::from_le_bytes(*w);
    [id.ebx, id.edx, id.ecx] == [word(b"Auth"), word(b"enti"), word(b"cAMD")]
}

/// Defines a function whose body is compiled twice: for the baseline
/// target, and with AVX2 enabled, chosen at run time by [`has_avx2`]. The
/// body must reach the lanes only through `#[inline(always)]` functions, so
/// that they are compiled into each version. Both versions run the same IEEE
/// operations in the same order (no fused multiply-add is formed without
/// fast-math), so they produce the same bits; only the width differs.
///
/// The body sees `const AVX2: bool`, true in the AVX2 version only, for
/// the rare loop written out in AVX2 intrinsics beside its portable form
/// (the rasterizer's narrow triangles): it may call the intrinsic one
/// where `AVX2` holds.
///
/// Written `kernel! { avx512; fn ... }`, the body is compiled a third time,
/// with AVX-512 as well (`AVX2` true), and that version runs where
/// [`has_avx512_kernels`] says. The kernels so marked are those measured
/// faster so built: thirty-two registers where AVX2's sixteen spill, the
/// same bits (no fused multiply-add, no reassociation, in either).
macro_rules! kernel {
    (avx512; $(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $body:block) => {
        $crate::wide::kernel! { avx512; $(#[$meta])* $vis fn $name($($arg: $ty),*) -> () $body }
    };
    (avx512; $(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty $body:block) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            $crate::wide::kernel! {
                @version avx512, "avx2,avx512f,avx512vl,avx512bw,avx512dq", $crate::wide::has_avx512_kernels(),
                ($($arg: $ty),*) -> $ret $body
            }
            $crate::wide::kernel! { @versions ($($arg: $ty),*) -> $ret $body }
        }
    };
    ($(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $body:block) => {
        $crate::wide::kernel! { $(#[$meta])* $vis fn $name($($arg: $ty),*) -> () $body }
    };
    ($(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty $body:block) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            $crate::wide::kernel! { @versions ($($arg: $ty),*) -> $ret $body }
        }
    };
    // The AVX2 and baseline versions. Each version is a function of its
    // own, so that the one that runs is the only body on the stack (in an
    // unoptimized build every local of a body takes its stack slot, run or
    // not).
    (@versions ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block) => {{
        $crate::wide::kernel! { @version avx2, "avx2", $crate::wide::has_avx2(), ($($arg: $ty),*) -> $ret $body }
        fn baseline($($arg: $ty),*) -> $ret {
            #[allow(dead_code)]
            const AVX2: bool = false;
            $body
        }
        baseline($($arg),*)
    }};
    // A version, named `$version` (as profiles show it), with the target
    // features `$features` (AVX2 among them), returned from the enclosing
    // function where `$has` says the CPU has them.
    (@version $version:ident, $features:literal, $has:expr, ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block) => {
        #[cfg(target_arch = "x86_64")]
        {
            #[target_feature(enable = $features)]
            unsafe fn $version($($arg: $ty),*) -> $ret {
                #[allow(dead_code)]
                const AVX2: bool = true;
                $body
            }
            if $has {
                // SAFETY: the CPU has the features, as `$has` checked.
                return unsafe { $version($($arg),*) };
            }
        }
    };
}
pub(crate) use kernel;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn select_and_compare() {
        let a = F32s([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        let m = a.lt(F32x8::splat(4.0));
        let s = m.select(F32x8::ONE, F32x8::ZERO);
        assert_eq!(s.0, [1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(m.any() && !(!m & m).any());
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn is_amd_reads_the_vendor_the_kernel_reports() {
        // Linux names the vendor in /proc/cpuinfo; elsewhere there is nothing to hold it to.
        if let Ok(info) = std::fs::read_to_string("/proc/cpuinfo") {
            let vendor =
                info.lines().find_map(|l| l.strip_prefix("vendor_id")).map(|v| v.trim_start_matches([' ', '\t', ':']));
            if let Some(vendor) = vendor {
                assert_eq!(is_amd(), vendor == "AuthenticAMD", "vendor {vendor:?}");
            }
        }
    }

    #[test]
    fn clamp_handles_nan() {
        let v = F32s([f32::NAN, -1.0, 0.5, 2.0, 0.0, 1.0, f32::INFINITY, f32::NEG_INFINITY]);
        assert_eq!(v.clamp01().0, [0.0, 0.0, 0.5, 1.0, 0.0, 1.0, 1.0, 0.0]);
    }
}
