//! Cache hints and streaming stores: the fast path's memory traffic is
//! most of its cost, and these say where it goes.

/// Asks for the cache line holding `v`, without waiting for it: for the
/// fast path's reads that hop between short runs of records, which the
/// hardware's own prefetcher does not foresee.
#[inline(always)]
pub fn prefetch<T>(v: &T) {
    // SAFETY: SSE is part of x86-64's baseline, and a prefetch reads
    // nothing: it is a hint, valid for any address.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>((v as *const T).cast())
    };
}

/// Writes `value`, a record of whole aligned 16-byte blocks (a cache line
/// or part of one), into `dst` with streaming stores: the line is not read
/// first, and does not displace the cache (the fast path's bins are written
/// once and read much later). Call [`stream_fence`] before other threads
/// read what was written.
#[inline(always)]
pub fn stream_line<T: Plain>(dst: &mut T, value: &T) {
    const { assert!(size_of::<T>() % 16 == 0 && align_of::<T>() >= 16, "whole aligned 16-byte blocks") };
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{__m128i, _mm_loadu_si128, _mm_stream_si128};
        let (from, to) = ((value as *const T).cast::<__m128i>(), (dst as *mut T).cast::<__m128i>());
        for k in 0..size_of::<T>() / 16 {
            // SAFETY: SSE2 is part of x86-64's baseline; `to` is 16-byte
            // aligned (T's alignment), both are whole 16-byte blocks long,
            // and every byte of `value` is initialized (`T: Plain`).
            unsafe { _mm_stream_si128(to.add(k), _mm_loadu_si128(from.add(k))) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        *dst = *value;
    }
}

/// Orders earlier [`stream_line`] stores before later stores.
#[inline(always)]
pub fn stream_fence() {
    // SAFETY: SSE is part of x86-64's baseline; a fence has no operands.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_sfence()
    };
}

/// Types with no padding, whose values may be copied as plain bytes.
///
/// # Safety
/// Every byte of a value of the type must be initialized.
pub unsafe trait Plain: Copy {}

// SAFETY: a float has no padding.
unsafe impl Plain for f32 {}
// SAFETY: `Color` is `repr(C)`: three f32 without padding.
unsafe impl Plain for crate::lighting::Color {}

/// Copies `src` into `dst` (of the same length), the whole cache lines
/// with streaming stores: for output written once per frame and not read
/// again within it (a tile's colors and depths), which normal stores would
/// first read from memory, line by line. (One thread's store rate into the
/// 1080p framebuffer measured 5.7 GB/s with normal stores.) The partial
/// lines at either end, which a neighbouring tile may share, get normal
/// stores. Call [`stream_fence`] before other threads read what was written.
#[inline(always)]
pub fn stream_copy<T: Plain>(dst: &mut [T], src: &[T]) {
    assert_eq!(dst.len(), src.len(), "stream_copy of slices of different lengths");
    let n = size_of_val(src);
    let (to, from) = (dst.as_mut_ptr().cast::<u8>(), src.as_ptr().cast::<u8>());
    let head = to.align_offset(64).min(n);
    let lines = (n - head) / 64;
    let tail = head + lines * 64;
    // SAFETY: `src` and `dst` are distinct slices (one is borrowed mutably)
    // of `n` initialized bytes (`T: Plain`); every range below lies within
    // 0..n, and the streaming stores go to 64-byte aligned lines.
    unsafe {
        copy_bytes(from, to, head);
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{__m128i, _mm_loadu_si128, _mm_stream_si128};
            for line in 0..lines {
                let at = head + line * 64;
                for k in 0..4 {
                    let (s, d) = (from.add(at + 16 * k).cast::<__m128i>(), to.add(at + 16 * k).cast::<__m128i>());
                    _mm_stream_si128(d, _mm_loadu_si128(s));
                }
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        copy_bytes(from.add(head), to.add(head), tail - head);
        copy_bytes(from.add(tail), to.add(tail), n - tail);
    }
}

/// Copies the `n < 64` bytes of a partial line, without the call to
/// `memcpy` that `copy_nonoverlapping` of an unknown length becomes (a
/// call per end of each row of a tile cost more than the row's lines).
///
/// # Safety
/// As for `copy_nonoverlapping(from, to, n)`.
#[inline(always)]
unsafe fn copy_bytes(from: *const u8, to: *mut u8, n: usize) {
    for i in 0..n {
        // SAFETY: as the caller promises, for each byte.
        unsafe { to.add(i).write(from.add(i).read()) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stream_copy_copies_every_length_and_offset() {
        let src: Vec<f32> = (0..300).map(|i| i as f32 * 0.5 - 7.0).collect();
        for start in 0..20 {
            for len in [0, 1, 3, 15, 16, 17, 31, 32, 33, 64, 100, 255] {
                let mut dst = vec![-1f32; 320];
                stream_copy(&mut dst[start..start + len], &src[..len]);
                stream_fence();
                assert_eq!(&dst[start..start + len], &src[..len], "start {start}, length {len}");
                assert!(dst[..start].iter().chain(&dst[start + len..]).all(|&v| v == -1.0), "outside the range");
            }
        }
    }
}
