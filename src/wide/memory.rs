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
    #[cfg(not(target_arch = "x86_64"))]
    let _ = v;
}

/// Asks for the cache line holding `v[i]`, without checking `i`: a
/// prefetch reads nothing and never faults, so an index past the end only
/// asks for a line that is not used.
#[inline(always)]
pub fn prefetch_at<T>(v: &[T], i: usize) {
    // SAFETY: as in `prefetch`; the address is computed, never dereferenced.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(v.as_ptr().wrapping_add(i).cast())
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (v, i);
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

/// [`stream_line`] for a record of whole aligned 32-byte blocks, in 32-byte
/// stores: half as many, for the setup's records. (The streaming stores'
/// intrinsics are inline assembly, which neither widens them nor folds
/// their addresses.)
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
pub unsafe fn stream_line_avx<T: Plain>(dst: &mut T, value: &T) {
    use std::arch::x86_64::{__m256i, _mm256_loadu_si256, _mm256_stream_si256};
    const { assert!(size_of::<T>() % 32 == 0 && align_of::<T>() >= 32, "whole aligned 32-byte blocks") };
    let (from, to) = ((value as *const T).cast::<__m256i>(), (dst as *mut T).cast::<__m256i>());
    for k in 0..size_of::<T>() / 32 {
        // SAFETY: AVX is enabled (the caller's promise); `to` is 32-byte
        // aligned (T's alignment), both are whole 32-byte blocks long, and
        // every byte of `value` is initialized (`T: Plain`).
        unsafe { _mm256_stream_si256(to.add(k), _mm256_loadu_si256(from.add(k))) };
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
// SAFETY: an integer has no padding.
unsafe impl Plain for u32 {}
// SAFETY: an array of plain values has no padding between them.
unsafe impl<T: Plain, const N: usize> Plain for [T; N] {}

/// Writes eight lanes, `new`, over `dst` with one whole store, never a
/// masked one. A depth test stores the blend of its new lanes with the ones
/// it loaded from the same place; seeing that, LLVM writes a masked store
/// (`vmaskmovps`, `vpmaskmovd`), which AMD's Zen cores run as ~42
/// micro-ops, one every 12 cycles (uops.info), where the blend and a whole
/// store it replaces are two instructions on any x86 CPU. The lanes pass
/// through an empty piece of assembly, which the optimizer cannot see
/// into. (A tile's buffers belong to one worker, so writing back the
/// unchanged lanes is safe.) `AVX2`: called from the AVX2 version of a
/// kernel; the baseline has no masked stores to avoid.
#[inline(always)]
pub fn store_whole<const AVX2: bool, T: Plain>(dst: &mut [T; 8], new: [T; 8]) {
    const { assert!(size_of::<T>() == 4, "32-bit lanes") };
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is the kernel's, true only in its AVX2 version;
        // both types are 32 bytes of plain data.
        unsafe {
            let lanes = hidden_ps(std::mem::transmute_copy::<[T; 8], std::arch::x86_64::__m256>(&new));
            *dst = std::mem::transmute_copy(&lanes);
        }
        return;
    }
    *dst = new;
}

/// `v`, hidden from the optimizer (see [`store_whole`]).
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
pub unsafe fn hidden_ps(mut v: std::arch::x86_64::__m256) -> std::arch::x86_64::__m256 {
    // SAFETY: the assembly is empty: it only claims to change `v`.
    unsafe { std::arch::asm!("/* {0} */", inout(ymm_reg) v, options(pure, nomem, nostack, preserves_flags)) };
    v
}

/// Eight 16-byte values as four columns of eight 32-bit words: word `j` of
/// value `i` is lane `i` of column `j`. Eight loads and two 4×4 transposes
/// in registers (sixteen shuffles), where moving each word into its lane
/// through memory is 32 scalar stores, read back as vectors.
#[inline(always)]
pub fn transpose_4x8<T: Plain>(rows: [&T; 8]) -> [[u32; 8]; 4] {
    const { assert!(size_of::<T>() == 16, "16-byte values") };
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::__m128i;
        let low = transpose_4x4([load(rows[0]), load(rows[1]), load(rows[2]), load(rows[3])]);
        let high = transpose_4x4([load(rows[4]), load(rows[5]), load(rows[6]), load(rows[7])]);
        // SAFETY: two 16-byte vectors are the eight words of a column, in
        // lane order; any bits are a valid u32.
        unsafe {
            [
                std::mem::transmute::<[__m128i; 2], [u32; 8]>([low[0], high[0]]),
                std::mem::transmute::<[__m128i; 2], [u32; 8]>([low[1], high[1]]),
                std::mem::transmute::<[__m128i; 2], [u32; 8]>([low[2], high[2]]),
                std::mem::transmute::<[__m128i; 2], [u32; 8]>([low[3], high[3]]),
            ]
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let mut columns = [[0u32; 8]; 4];
        for (i, row) in rows.into_iter().enumerate() {
            // SAFETY: a 16-byte `T: Plain` is 16 initialized bytes, read
            // unaligned as four words.
            let words = unsafe { (row as *const T).cast::<[u32; 4]>().read_unaligned() };
            for j in 0..4 {
                columns[j][i] = words[j];
            }
        }
        columns
    }
}

/// Four columns of eight 32-bit words as eight 16-byte rows: lane `i` of
/// column `j` is word `j` of row `i` (the inverse of [`transpose_4x8`]).
#[inline(always)]
pub fn transpose_8x4(columns: [[u32; 8]; 4]) -> [[u32; 4]; 8] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::__m128i;
        // SAFETY: eight words are two 16-byte vectors, in lane order, and
        // back; any bits are valid for both.
        let halves = |c: [u32; 8]| unsafe { std::mem::transmute::<[u32; 8], [__m128i; 2]>(c) };
        let [a, b, c, d] = [halves(columns[0]), halves(columns[1]), halves(columns[2]), halves(columns[3])];
        let low = transpose_4x4([a[0], b[0], c[0], d[0]]);
        let high = transpose_4x4([a[1], b[1], c[1], d[1]]);
        // SAFETY: as above.
        unsafe { std::mem::transmute::<[[__m128i; 4]; 2], [[u32; 4]; 8]>([low, high]) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let mut rows = [[0u32; 4]; 8];
        for (i, row) in rows.iter_mut().enumerate() {
            for j in 0..4 {
                row[j] = columns[j][i];
            }
        }
        rows
    }
}

/// The coordinates of the first eight of `v` as three columns of eight
/// lanes. Each value is read as 16 bytes, its own twelve and the next
/// one's first four (so `v` holds at least nine), then transposed in
/// registers as [`transpose_4x8`] does: where each coordinate moved into
/// its lane alone, Gouraud's vertex lighting spent a fifth of its time
/// gathering.
#[inline(always)]
pub fn vec3_columns(v: &[glam::Vec3]) -> [[f32; 8]; 3] {
    assert!(v.len() > 8, "eight values and the next");
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{__m128i, _mm_loadu_si128};
        let p = v.as_ptr().cast::<u8>();
        // SAFETY: SSE2 is part of x86-64's baseline; value i's 16 bytes
        // from `p + 12 i` lie within `v`'s `12 len` (i + 1 < len), and are
        // floats, all initialized; the loads are unaligned.
        let row = |i: usize| unsafe { _mm_loadu_si128(p.add(12 * i).cast::<__m128i>()) };
        let low = transpose_4x4([row(0), row(1), row(2), row(3)]);
        let high = transpose_4x4([row(4), row(5), row(6), row(7)]);
        // SAFETY: two 16-byte vectors are eight floats, in lane order.
        let column = |j: usize| unsafe { std::mem::transmute::<[__m128i; 2], [f32; 8]>([low[j], high[j]]) };
        [column(0), column(1), column(2)]
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let mut columns = [[0f32; 8]; 3];
        for i in 0..8 {
            (columns[0][i], columns[1][i], columns[2][i]) = (v[i].x, v[i].y, v[i].z);
        }
        columns
    }
}

/// Writes eight pairs of colors (any 24-byte plain type of six f32, such
/// as two RGB colors) from their six channels' columns (front red, green,
/// blue, back red, green, blue): lane `i` of column `j` is word `j` of
/// `out[i]`. Transposed in registers and stored as a 16-byte
/// and an 8-byte row per pair, straight into `out`: built lane by lane,
/// each color was put together from three vectors, and rows put together
/// on the stack were read back before their pieces had landed.
#[inline(always)]
pub fn write_color_pairs<T: Plain>(columns: [[f32; 8]; 6], out: &mut [std::mem::MaybeUninit<T>]) {
    const { assert!(size_of::<T>() == 24, "six 32-bit words") };
    assert!(out.len() >= 8, "eight pairs");
    let mut words = [[0u32; 8]; 6];
    for j in 0..6 {
        for i in 0..8 {
            words[j][i] = columns[j][i].to_bits();
        }
    }
    let four = transpose_8x4([words[0], words[1], words[2], words[3]]);
    let two = transpose_8x4([words[4], words[5], words[4], words[5]]);
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{__m128i, _mm_loadu_si128, _mm_storel_epi64, _mm_storeu_si128};
        let to = out.as_mut_ptr().cast::<u8>();
        for i in 0..8 {
            // SAFETY: SSE2 is part of x86-64's baseline; pair i's 24 bytes
            // from `to + 24 i` lie within `out` (i < 8 <= len), written as
            // 16 + 8 bytes, unaligned; every word a float's bits.
            unsafe {
                _mm_storeu_si128(to.add(24 * i).cast::<__m128i>(), _mm_loadu_si128(four[i].as_ptr().cast()));
                _mm_storel_epi64(to.add(24 * i + 16).cast::<__m128i>(), _mm_loadu_si128(two[i].as_ptr().cast()));
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    for i in 0..8 {
        let words: [u32; 6] = std::array::from_fn(|k| if k < 4 { four[i][k] } else { two[i][k - 4] });
        // SAFETY: `T` is 24 bytes of plain data, which six words fill.
        out[i].write(unsafe { std::mem::transmute_copy::<[u32; 6], T>(&words) });
    }
}

/// A 16-byte value's words in a register.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn load<T: Plain>(r: &T) -> std::arch::x86_64::__m128i {
    const { assert!(size_of::<T>() == 16, "16-byte values") };
    // SAFETY: SSE2 is part of x86-64's baseline; `r` is 16 initialized
    // bytes (`T: Plain` of size 16), loaded unaligned.
    unsafe { std::arch::x86_64::_mm_loadu_si128((r as *const T).cast()) }
}

/// Four rows of four words as four columns.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn transpose_4x4(r: [std::arch::x86_64::__m128i; 4]) -> [std::arch::x86_64::__m128i; 4] {
    use std::arch::x86_64::{_mm_unpackhi_epi32, _mm_unpackhi_epi64, _mm_unpacklo_epi32, _mm_unpacklo_epi64};
    // SAFETY: SSE2 is part of x86-64's baseline; shuffles of registers.
    unsafe {
        // (a0 b0 a1 b1), (c0 d0 c1 d1), (a2 b2 a3 b3), (c2 d2 c3 d3).
        let (ab01, cd01) = (_mm_unpacklo_epi32(r[0], r[1]), _mm_unpacklo_epi32(r[2], r[3]));
        let (ab23, cd23) = (_mm_unpackhi_epi32(r[0], r[1]), _mm_unpackhi_epi32(r[2], r[3]));
        [
            _mm_unpacklo_epi64(ab01, cd01),
            _mm_unpackhi_epi64(ab01, cd01),
            _mm_unpacklo_epi64(ab23, cd23),
            _mm_unpackhi_epi64(ab23, cd23),
        ]
    }
}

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

    #[derive(Clone, Copy)]
    #[repr(C)]
    struct Four([u32; 4]);
    // SAFETY: four words, no padding.
    unsafe impl Plain for Four {}

    #[test]
    fn transpose_puts_word_j_of_row_i_in_lane_i_of_column_j() {
        let rows: Vec<Four> = (0..8).map(|i| Four([i, 100 + i, 200 + i, 300 + i])).collect();
        let refs = [&rows[0], &rows[1], &rows[2], &rows[3], &rows[4], &rows[5], &rows[6], &rows[7]];
        let columns = transpose_4x8(refs);
        for (j, column) in columns.iter().enumerate() {
            assert_eq!(*column, std::array::from_fn::<u32, 8, _>(|i| 100 * j as u32 + i as u32), "column {j}");
        }
        let back = transpose_8x4(columns);
        for (i, row) in back.iter().enumerate() {
            assert_eq!(*row, rows[i].0, "row {i}");
        }
    }

    #[test]
    fn vec3_columns_are_the_coordinates_of_eight_values() {
        let v: Vec<glam::Vec3> = (0..9).map(|i| glam::Vec3::new(i as f32, 10.0 + i as f32, -(i as f32))).collect();
        let [x, y, z] = vec3_columns(&v);
        for i in 0..8 {
            assert_eq!([x[i], y[i], z[i]], v[i].to_array(), "value {i}");
        }
    }

    #[test]
    fn color_pairs_are_written_from_their_columns() {
        let mut columns = [[0f32; 8]; 6];
        for (j, column) in columns.iter_mut().enumerate() {
            *column = std::array::from_fn(|i| (10 * i + j) as f32);
        }
        // One pair more than written, which must stay as it was.
        let mut out = [std::mem::MaybeUninit::new([[-1f32; 3]; 2]); 9];
        write_color_pairs(columns, &mut out[..8]);
        for (i, pair) in out.iter().enumerate() {
            // SAFETY: every pair was initialized above.
            let [front, back] = unsafe { pair.assume_init() };
            let want = if i < 8 { std::array::from_fn(|j| (10 * i + j) as f32) } else { [-1.0; 6] };
            assert_eq!([front, back].concat(), want, "pair {i}");
        }
    }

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

    #[test]
    fn store_whole_writes_every_lane_in_both_builds() {
        let (floats, words) = (std::array::from_fn(|i| i as f32 - 3.5), std::array::from_fn(|i| 7 * i as u32 + 1));
        let (mut f, mut w) = ([f32::NAN; 8], [u32::MAX; 8]);
        store_whole::<false, f32>(&mut f, floats);
        store_whole::<false, u32>(&mut w, words);
        assert_eq!((f, w), (floats, words));
        if crate::wide::has_avx2() {
            let (mut f, mut w) = ([f32::NAN; 8], [u32::MAX; 8]);
            store_whole::<true, f32>(&mut f, floats);
            store_whole::<true, u32>(&mut w, words);
            assert_eq!((f, w), (floats, words));
        }
    }
}
