//! Rasterizing one tile into its visibility buffer.

use super::TILE;
use super::bin::{Chunk, TileRect};
use super::triangle::RasterTriangle;
use crate::pipeline::setup::SetupTriangle;
#[cfg(target_arch = "x86_64")]
use crate::wide::hidden_ps;
use crate::wide::{F32s, F32x8, I32x8, LANES, M32x8, kernel, prefetch, store_whole};

/// How many records ahead rasterization prefetches: the first read of a
/// record still waited on memory at 8 once the per-record work had shrunk
/// (dragon, one thread: rasterization 11.1-11.4 -> 10.5-10.8 ms at 12, the
/// shading after it 0-0.3 ms slower; 16 gave no more).
const AHEAD: usize = 12;

/// No triangle covers the sample.
pub(super) const NONE: u32 = u32::MAX;

/// A triangle that won a sample of the tile: its chunk, and its position
/// in the chunk's bins.
#[derive(Clone, Copy, Debug)]
pub(super) struct Drawn {
    pub chunk: u32,
    pub triangle: u32,
}

/// A run of records in a chunk's bins: `len` from slot `start`.
#[derive(Clone, Copy)]
pub(super) struct Run {
    chunk: u32,
    start: u32,
    len: u32,
}

impl Run {
    #[inline(always)]
    fn records(self, chunks: &[Chunk]) -> &[RasterTriangle] {
        chunks[self.chunk as usize].records(self.start as usize, self.len as usize)
    }
}

/// A worker's tile-local buffers, reused from tile to tile. Rows are
/// `TILE` samples apart; a run of eight lanes, or two runs of four on
/// neighbouring rows, may reach past the last sample, hence the padding.
pub(super) struct Scratch {
    /// The tile's runs of records, in draw order.
    pub(super) runs: Vec<Run>,
    pub depth: Box<[f32; SCRATCH_SAMPLES]>,
    /// Per sample: index into `drawn` of the triangle that won it, or NONE.
    pub visible: Box<[u32; SCRATCH_SAMPLES]>,
    pub drawn: Vec<Drawn>,
    /// Whether `depth` and `visible` hold their cleared values: after a
    /// tile in which no triangle won a sample (every depth test writes back
    /// the old values where it fails), so the next tile need not clear them.
    /// Half the dragon's tiles at 1080p are empty.
    clean: bool,
}

/// Samples in a tile buffer: the tile, and below it the padding (see
/// [`Scratch`]; three rows for [`tiny_rows_avx2`]'s static bound).
const SCRATCH_SAMPLES: usize = TILE * TILE + 3 * TILE + LANES;

impl Default for Scratch {
    fn default() -> Self {
        let (depth, visible) = (Box::new([1.0; SCRATCH_SAMPLES]), Box::new([NONE; SCRATCH_SAMPLES]));
        Scratch { runs: Vec::new(), depth, visible, drawn: Vec::new(), clean: true }
    }
}

kernel! { avx512;
    /// Rasterizes the tile's triangles, in draw order, with a less-than
    /// depth test: afterwards `visible` names each sample's front-most
    /// triangle (the first drawn, on a tie), exactly as drawing them in
    /// order would leave it.
    pub(super) fn rasterize(scratch: &mut Scratch, chunks: &[Chunk], t: TileRect) {
        rasterize_body::<AVX2>(scratch, chunks, t)
    }
}

/// `AVX2`: this is the AVX2 version of the kernel.
#[inline(always)]
fn rasterize_body<const AVX2: bool>(scratch: &mut Scratch, chunks: &[Chunk], t: TileRect) {
    if !scratch.clean {
        scratch.depth.fill(1.0);
        scratch.visible.fill(NONE);
    }
    scratch.drawn.clear();
    let mut runs = std::mem::take(&mut scratch.runs);
    runs.clear();
    for (c, chunk) in chunks.iter().enumerate() {
        runs.extend(chunk.bin(t.index).map(|(start, run)| Run {
            chunk: c as u32,
            start: start as u32,
            len: run.len() as u32,
        }));
    }
    // The records are read as one stream across the runs, each step asking
    // for the record AHEAD places on: the runs are short and scattered, and
    // the hardware's own prefetcher does not foresee them.
    let lanes = Lanes::new();
    // Every record's entry is written and kept by advancing past it if it
    // won: most do, and a count in a register, unlike the list's length in
    // memory, need not be reloaded after each record's stores.
    let mut drawn = std::mem::take(&mut scratch.drawn);
    drawn.resize(runs.iter().map(|run| run.len as usize).sum(), Drawn { chunk: 0, triangle: 0 });
    let mut count = 0;
    let mut this = runs.first().map_or(&[][..], |first| first.records(chunks));
    this.iter().take(AHEAD).for_each(prefetch);
    for (r, run) in runs.iter().enumerate() {
        let (chunk, start) = (&chunks[run.chunk as usize], run.start as usize);
        let following = runs.get(r + 1).map_or(&[][..], |next| next.records(chunks));
        for (k, tri) in this.iter().enumerate() {
            if let Some(ahead) = this.get(k + AHEAD).or_else(|| following.get(k + AHEAD - this.len())) {
                prefetch(ahead);
            }
            let id = count as u32;
            let won = if tri.centres != 0 {
                rasterize_tiny::<AVX2>(scratch, tri, t, id, &lanes)
            } else if tri.is_big() {
                rasterize_big::<AVX2>(scratch, tri, &chunk.big[tri.e[0] as usize], t, id)
            } else if tri.x1.min(t.x1 - 1) - tri.x0.max(t.x0) < 4 {
                rasterize_narrow::<AVX2>(scratch, tri, t, id, &lanes)
            } else {
                rasterize_small::<AVX2>(scratch, tri, t, id, &lanes)
            };
            drawn[count] = Drawn { chunk: run.chunk, triangle: (start + k) as u32 };
            count += usize::from(won);
        }
        this = following;
    }
    drawn.truncate(count);
    scratch.clean = count == 0;
    scratch.drawn = drawn;
    scratch.runs = runs;
}

/// The depth test of eight neighbouring samples starting at `local` in the
/// tile, of which those in `covered` are covered. Returns whether any won.
#[inline(always)]
fn depth_test<const AVX2: bool>(
    scratch: &mut Scratch,
    local: usize,
    covered: crate::wide::M32x8,
    z: F32x8,
    id: u32,
) -> bool {
    let depth: &mut [f32; LANES] = (&mut scratch.depth[local..local + LANES]).try_into().expect("eight lanes");
    let visible: &mut [u32; LANES] = (&mut scratch.visible[local..local + LANES]).try_into().expect("eight lanes");
    let old = F32s(*depth);
    let pass = covered & z.lt(old);
    store_whole::<AVX2, _>(depth, pass.select(z, old).0);
    let winners = pass.select_u32([id; LANES], *visible);
    store_whole::<AVX2, _>(visible, winners);
    pass.any()
}

/// The depth test of four samples at `local` and the four below them.
#[inline(always)]
fn depth_test_2x4(scratch: &mut Scratch, local: usize, covered: crate::wide::M32x8, z: F32x8, id: u32) -> bool {
    let below = local + TILE;
    let mut old = [0f32; LANES];
    let mut visible = [0u32; LANES];
    old[..4].copy_from_slice(&scratch.depth[local..local + 4]);
    old[4..].copy_from_slice(&scratch.depth[below..below + 4]);
    visible[..4].copy_from_slice(&scratch.visible[local..local + 4]);
    visible[4..].copy_from_slice(&scratch.visible[below..below + 4]);
    let old = F32s(old);
    let pass = covered & z.lt(old);
    let depth = pass.select(z, old).0;
    let visible = pass.select_u32([id; LANES], visible);
    scratch.depth[local..local + 4].copy_from_slice(&depth[..4]);
    scratch.depth[below..below + 4].copy_from_slice(&depth[4..]);
    scratch.visible[local..local + 4].copy_from_slice(&visible[..4]);
    scratch.visible[below..below + 4].copy_from_slice(&visible[4..]);
    pass.any()
}

/// Each lane's column and row in a block of four columns by two rows, and
/// in a run of eight; and its bit in a block's byte of
/// [`RasterTriangle::centres`].
struct Lanes {
    column: I32x8,
    column_f32: F32x8,
    row: I32x8,
    iota: I32x8,
    bit: I32x8,
}

impl Lanes {
    /// Opaque to the optimizer: seeing the constant patterns, it computed
    /// the edge functions and depths of a block in 4-wide halves, with
    /// scalar multiplies and dozens of shuffles to put them together
    /// (rasterization of the dragon, one thread: 22.3 ms against 19.8 ms
    /// as plain vectors).
    #[inline(always)]
    fn new() -> Lanes {
        std::hint::black_box(Lanes {
            column: I32x8([0, 1, 2, 3, 0, 1, 2, 3]),
            column_f32: F32s([0.0, 1.0, 2.0, 3.0, 0.0, 1.0, 2.0, 3.0]),
            row: I32x8([0, 0, 0, 0, 1, 1, 1, 1]),
            iota: I32x8::IOTA,
            bit: I32x8([1, 2, 4, 8, 16, 32, 64, 128]),
        })
    }
}

/// A small triangle at most four samples wide in the tile (most of them,
/// on a dense mesh): two rows at a time, so that a triangle of three rows
/// takes two steps, not three.
#[inline(always)]
fn rasterize_narrow<const AVX2: bool>(
    scratch: &mut Scratch,
    s: &RasterTriangle,
    t: TileRect,
    id: u32,
    lanes: &Lanes,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is the kernel's: true only in its AVX2 version.
        return unsafe { narrow_rows_avx2(scratch, &NarrowRows::new_avx2(s, t, id, lanes)) };
    }
    narrow_rows(scratch, &NarrowRows::new(s, t, id, lanes))
}

/// A triangle whose covered centres are in its record (its bounds at most
/// four by four, within the tile): each two rows' depths tested as a block
/// of two by four whose lanes are those centres, with no edge functions to
/// set up (setting them up for the narrow path was a third of the dragon's
/// rasterization). The depths are the narrow path's, operation for
/// operation, so the same bits.
#[inline(always)]
fn rasterize_tiny<const AVX2: bool>(
    scratch: &mut Scratch,
    s: &RasterTriangle,
    t: TileRect,
    id: u32,
    lanes: &Lanes,
) -> bool {
    // The record's bounds are within this tile (see `centres`); masked so
    // that the AVX2 loop's bound holds whatever the record says.
    let first = ((s.y0 - t.y0) as usize % TILE) * TILE + (s.x0 - t.x0) as usize % TILE;
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is the kernel's: true only in its AVX2 version;
        // `first` is within the tile.
        return unsafe { tiny_rows_avx2(scratch, s, first, id, lanes) };
    }
    let z_row = F32x8::splat(s.depth.z) + lanes.column_f32 * s.depth.dzdx;
    let (mut centres, mut row, mut local, mut won) = (s.centres, lanes.row, first, false);
    while centres != 0 {
        let inside = (I32x8::splat((centres & 0xff) as i32) & lanes.bit).eq(lanes.bit);
        let z = z_row + row.to_f32() * s.depth.dzdy;
        won |= depth_test_2x4(scratch, local, inside, z, id);
        centres >>= 8;
        row = row + I32x8::splat(2);
        local += 2 * TILE;
    }
    won
}

/// [`rasterize_tiny`]'s loop in AVX2, operation for operation (so with the
/// same bits), as [`narrow_rows_avx2`] is for the narrow rows.
///
/// # Safety
/// The CPU must have AVX2, and `first` must be a sample of the tile
/// (`< TILE * TILE`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn tiny_rows_avx2(scratch: &mut Scratch, s: &RasterTriangle, first: usize, id: u32, lanes: &Lanes) -> bool {
    use std::arch::x86_64::*;
    use std::mem::transmute;
    // Rows 2 and 3 only where a centre lies in them.
    let blocks = if s.centres >> 8 == 0 { 1 } else { 2 };
    const { assert!(TILE * TILE - 1 + 3 * TILE + 4 <= SCRATCH_SAMPLES, "two blocks from any sample fit") };
    debug_assert!(first < TILE * TILE);
    let (depth, visible) = (scratch.depth.as_mut_ptr(), scratch.visible.as_mut_ptr().cast::<f32>());
    // SAFETY: the CPU has AVX2 (the caller's promise); the lane types are
    // 32 bytes of eight 32-bit lanes, as the registers are; the blocks'
    // rows of four start at most three rows below sample `first` of the
    // tile (the caller's promise), within both buffers' padding (asserted
    // above).
    unsafe {
        let bit = transmute::<I32x8, __m256i>(lanes.bit);
        let column = transmute::<F32x8, __m256>(lanes.column_f32);
        let z_row = _mm256_add_ps(_mm256_set1_ps(s.depth.z), _mm256_mul_ps(column, _mm256_set1_ps(s.depth.dzdx)));
        let (dzdy, id) = (_mm256_set1_ps(s.depth.dzdy), _mm256_castsi256_ps(_mm256_set1_epi32(id as i32)));
        let (mut row, mut won, mut local) = (transmute::<I32x8, __m256i>(lanes.row), 0, first);
        for block in 0..blocks {
            let byte = _mm256_set1_epi32(((s.centres >> (8 * block)) & 0xff) as i32);
            let inside = _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(byte, bit), bit));
            let z = _mm256_add_ps(z_row, _mm256_mul_ps(_mm256_cvtepi32_ps(row), dzdy));
            won |= depth_test_2x4_avx2(depth, visible, local, inside, z, id);
            row = _mm256_add_epi32(row, _mm256_set1_epi32(2));
            local += 2 * TILE;
        }
        won != 0
    }
}

/// A narrow triangle set up for its rows, two at a time from `rows[0]` to
/// `rows[1]` (tile-local sample `first` is the first one's first column).
struct NarrowRows {
    /// The edge functions at the block's samples, and their steps per two
    /// rows.
    e: [I32x8; 3],
    step: [I32x8; 3],
    /// Lanes within the triangle's columns.
    in_columns: M32x8,
    /// Each lane's row in the block, and in the triangle's bounds.
    block_row: I32x8,
    row: I32x8,
    /// Depth at each lane's column in the bounds' first row.
    z_row: F32x8,
    dzdy: f32,
    rows: [i32; 2],
    first: usize,
    id: u32,
}

impl NarrowRows {
    /// A narrow triangle's blocks within tile `t`.
    #[inline(always)]
    fn new(s: &RasterTriangle, t: TileRect, id: u32, lanes: &Lanes) -> NarrowRows {
        let (x0, x1) = (s.x0.max(t.x0), s.x1.min(t.x1 - 1));
        let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
        let (block_column, block_row) = (lanes.column, lanes.row);
        let column = block_column + I32x8::splat(x0 - s.x0);
        let row = block_row + I32x8::splat(y0 - s.y0);
        let step_y = s.steps_y();
        // No closures here: they would not inherit the kernel's target features.
        let e = [
            column * s.step_x[0] + row * step_y[0] + I32x8::splat(s.e[0]),
            column * s.step_x[1] + row * step_y[1] + I32x8::splat(s.e[1]),
            column * s.step_x[2] + row * step_y[2] + I32x8::splat(s.e[2]),
        ];
        let step = [I32x8::splat(2 * step_y[0]), I32x8::splat(2 * step_y[1]), I32x8::splat(2 * step_y[2])];
        NarrowRows {
            e,
            step,
            in_columns: block_column.le(x1 - x0),
            block_row,
            row,
            z_row: F32x8::splat(s.depth.z) + column.to_f32() * s.depth.dzdx,
            dzdy: s.depth.dzdy,
            rows: [y0, y1],
            first: (y0 - t.y0) as usize * TILE + (x0 - t.x0) as usize,
            id,
        }
    }

    /// [`NarrowRows::new`] in AVX2, operation for operation (so with the
    /// same bits): left to the vectorizer, the three edges' lanes were
    /// assembled with a dozen inserts, shuffles and blends per triangle.
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn new_avx2(s: &RasterTriangle, t: TileRect, id: u32, lanes: &Lanes) -> NarrowRows {
        use std::arch::x86_64::*;
        use std::mem::transmute;
        let (x0, x1) = (s.x0.max(t.x0), s.x1.min(t.x1 - 1));
        let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
        let step_y = s.steps_y();
        // SAFETY: AVX2 is enabled (the caller's promise); the lane types are
        // 32 bytes of eight 32-bit lanes, as the registers are.
        unsafe {
            let block_column = transmute::<I32x8, __m256i>(lanes.column);
            let column = _mm256_add_epi32(block_column, _mm256_set1_epi32(x0 - s.x0));
            let row = _mm256_add_epi32(transmute::<I32x8, __m256i>(lanes.row), _mm256_set1_epi32(y0 - s.y0));
            // No closures here: they would not inherit the target features.
            let mut e = [I32x8::splat(0); 3];
            for (k, e) in e.iter_mut().enumerate() {
                let across = _mm256_mullo_epi32(column, _mm256_set1_epi32(s.step_x[k]));
                let down = _mm256_mullo_epi32(row, _mm256_set1_epi32(step_y[k]));
                *e = transmute::<__m256i, I32x8>(_mm256_add_epi32(
                    _mm256_add_epi32(across, down),
                    _mm256_set1_epi32(s.e[k]),
                ));
            }
            let past = _mm256_cmpgt_epi32(block_column, _mm256_set1_epi32(x1 - x0));
            let dx = _mm256_mul_ps(_mm256_cvtepi32_ps(column), _mm256_set1_ps(s.depth.dzdx));
            NarrowRows {
                e,
                step: [I32x8::splat(2 * step_y[0]), I32x8::splat(2 * step_y[1]), I32x8::splat(2 * step_y[2])],
                in_columns: transmute::<__m256i, M32x8>(_mm256_xor_si256(past, _mm256_set1_epi32(-1))),
                block_row: lanes.row,
                row: transmute::<__m256i, I32x8>(row),
                z_row: transmute::<__m256, F32x8>(_mm256_add_ps(_mm256_set1_ps(s.depth.z), dx)),
                dzdy: s.depth.dzdy,
                rows: [y0, y1],
                first: (y0 - t.y0) as usize * TILE + (x0 - t.x0) as usize,
                id,
            }
        }
    }
}

/// Depth-tests a narrow triangle's blocks of two rows by four columns.
#[inline(always)]
fn narrow_rows(scratch: &mut Scratch, r: &NarrowRows) -> bool {
    let ([mut e0, mut e1, mut e2], [d0, d1, d2]) = (r.e, r.step);
    let (mut row, mut won, mut y, mut local) = (r.row, false, r.rows[0], r.first);
    while y <= r.rows[1] {
        let inside = (e0 | e1 | e2).non_negative() & r.in_columns & (r.block_row + I32x8::splat(y)).le(r.rows[1]);
        let z = r.z_row + row.to_f32() * r.dzdy;
        won |= depth_test_2x4(scratch, local, inside, z, r.id);
        e0 = e0 + d0;
        e1 = e1 + d1;
        e2 = e2 + d2;
        row = row + I32x8::splat(2);
        y += 2;
        local += 2 * TILE;
    }
    won
}

/// [`narrow_rows`] in AVX2, operation for operation (so with the same
/// bits): left to the vectorizer, the blocks of two 4-sample rows made it
/// compute every lane of the loop as two 4-wide halves (rasterization of
/// the dragon, one thread: ~2 ms, a tenth, slower).
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn narrow_rows_avx2(scratch: &mut Scratch, r: &NarrowRows) -> bool {
    use std::arch::x86_64::*;
    use std::mem::transmute;
    if r.rows[1] < r.rows[0] {
        return false;
    }
    let blocks = (r.rows[1] - r.rows[0]) as usize / 2 + 1;
    let end = r.first + (2 * blocks - 1) * TILE + 4;
    assert!(end <= scratch.depth.len() && end <= scratch.visible.len(), "blocks within the tile buffers");
    let (depth, visible) = (scratch.depth.as_mut_ptr(), scratch.visible.as_mut_ptr().cast::<f32>());
    // SAFETY: the CPU has AVX2 (the caller's promise); the lane types are
    // 32 bytes of eight 32-bit lanes, as the registers are; every block's
    // two rows of four lie below `end`, within both buffers (checked
    // above).
    unsafe {
        let mut e = transmute::<[I32x8; 3], [__m256i; 3]>(r.e);
        let step = transmute::<[I32x8; 3], [__m256i; 3]>(r.step);
        let in_columns = transmute::<M32x8, __m256i>(r.in_columns);
        let block_row = transmute::<I32x8, __m256i>(r.block_row);
        let z_row = transmute::<F32x8, __m256>(r.z_row);
        let mut row = transmute::<I32x8, __m256i>(r.row);
        let dzdy = _mm256_set1_ps(r.dzdy);
        let (last, id) = (_mm256_set1_epi32(r.rows[1]), _mm256_castsi256_ps(_mm256_set1_epi32(r.id as i32)));
        let (mut won, mut y, mut local) = (0, r.rows[0], r.first);
        while y <= r.rows[1] {
            let all = _mm256_or_si256(_mm256_or_si256(e[0], e[1]), e[2]);
            let below = _mm256_cmpgt_epi32(_mm256_add_epi32(block_row, _mm256_set1_epi32(y)), last);
            let covered = _mm256_and_si256(_mm256_cmpgt_epi32(all, _mm256_set1_epi32(-1)), in_columns);
            let inside = _mm256_castsi256_ps(_mm256_andnot_si256(below, covered));
            let z = _mm256_add_ps(z_row, _mm256_mul_ps(_mm256_cvtepi32_ps(row), dzdy));
            won |= depth_test_2x4_avx2(depth, visible, local, inside, z, id);
            for k in 0..3 {
                e[k] = _mm256_add_epi32(e[k], step[k]);
            }
            row = _mm256_add_epi32(row, _mm256_set1_epi32(2));
            y += 2;
            local += 2 * TILE;
        }
        won != 0
    }
}

/// [`depth_test_2x4`] in AVX2 on the tile buffers `depth` and `visible`
/// (the winners' indices, as f32 bits), for the narrow and the tiny rows:
/// the lanes of `inside` where `z` is nearer take `z` and `id`. Returns
/// the lanes that won, as bits.
///
/// # Safety
/// The CPU must have AVX2, and both rows of four from `local` and from
/// `local + TILE` must lie within both buffers.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn depth_test_2x4_avx2(
    depth: *mut f32,
    visible: *mut f32,
    local: usize,
    inside: std::arch::x86_64::__m256,
    z: std::arch::x86_64::__m256,
    id: std::arch::x86_64::__m256,
) -> i32 {
    use std::arch::x86_64::*;
    // SAFETY: AVX2 is enabled and the rows lie within the buffers (the
    // caller's promises); the loads and stores are unaligned.
    unsafe {
        let (top, bottom) = (depth.add(local), depth.add(local + TILE));
        let old = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(_mm_loadu_ps(top)), _mm_loadu_ps(bottom));
        let pass = _mm256_and_ps(inside, _mm256_cmp_ps::<_CMP_LT_OQ>(z, old));
        let new = _mm256_blendv_ps(old, z, pass);
        _mm_storeu_ps(top, _mm256_castps256_ps128(new));
        _mm_storeu_ps(bottom, _mm256_extractf128_ps::<1>(new));
        let (top, bottom) = (visible.add(local), visible.add(local + TILE));
        let old = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(_mm_loadu_ps(top)), _mm_loadu_ps(bottom));
        let new = _mm256_blendv_ps(old, id, pass);
        _mm_storeu_ps(top, _mm256_castps256_ps128(new));
        _mm_storeu_ps(bottom, _mm256_extractf128_ps::<1>(new));
        _mm256_movemask_ps(pass)
    }
}

/// A triangle whose edge functions fit in i32: eight centres of a row at a
/// time, coverage from the edge functions stepped exactly.
#[inline(always)]
fn rasterize_small<const AVX2: bool>(
    scratch: &mut Scratch,
    s: &RasterTriangle,
    t: TileRect,
    id: u32,
    lanes: &Lanes,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is the kernel's: true only in its AVX2 version.
        return unsafe { small_rows_avx2(scratch, s, t, id, lanes) };
    }
    small_rows(scratch, s, t, id, lanes)
}

/// The rows of a small triangle, eight centres at a time.
#[inline(always)]
fn small_rows(scratch: &mut Scratch, s: &RasterTriangle, t: TileRect, id: u32, lanes: &Lanes) -> bool {
    let (x0, x1) = (s.x0.max(t.x0), s.x1.min(t.x1 - 1));
    let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
    let mut won = false;
    let columns = lanes.iota + I32x8::splat(x0 - s.x0);
    // No closures here: they would not inherit the kernel's target features.
    let [sx0, sx1, sx2] = s.step_x;
    let step_y = s.steps_y();
    let (mut e0, mut e1, mut e2) = (
        columns * sx0 + I32x8::splat(s.e[0] + step_y[0] * (y0 - s.y0)),
        columns * sx1 + I32x8::splat(s.e[1] + step_y[1] * (y0 - s.y0)),
        columns * sx2 + I32x8::splat(s.e[2] + step_y[2] * (y0 - s.y0)),
    );
    let (sy0, sy1, sy2) = (I32x8::splat(step_y[0]), I32x8::splat(step_y[1]), I32x8::splat(step_y[2]));
    let (bx0, bx1, bx2) = (I32x8::splat(sx0 * 8), I32x8::splat(sx1 * 8), I32x8::splat(sx2 * 8));
    for y in y0..=y1 {
        let dyf = (y - s.y0) as f32;
        let (mut r0, mut r1, mut r2) = (e0, e1, e2);
        let mut x = x0;
        while x <= x1 {
            let step = x - x0;
            let inside = (r0 | r1 | r2).non_negative() & (lanes.iota + I32x8::splat(step)).le(x1 - x0);
            let dx = (columns + I32x8::splat(step)).to_f32();
            let z = (F32x8::splat(s.depth.z) + dx * s.depth.dzdx) + F32x8::splat(s.depth.dzdy * dyf);
            let local = (y - t.y0) as usize * TILE + (x - t.x0) as usize;
            won |= depth_test::<false>(scratch, local, inside, z, id);
            r0 = r0 + bx0;
            r1 = r1 + bx1;
            r2 = r2 + bx2;
            x += LANES as i32;
        }
        e0 = e0 + sy0;
        e1 = e1 + sy1;
        e2 = e2 + sy2;
    }
    won
}

/// [`small_rows`] in AVX2, operation for operation (so with the same
/// bits): left to the vectorizer, each eight-sample depth test was put
/// together from 4-wide halves with blends and unpacks. Inlined whole into
/// its kernel's AVX2 and AVX-512 versions, whose features its intrinsics
/// then take: as a function of its own with AVX2 enabled, two kernels
/// calling it, LLVM stopped inlining it.
///
/// # Safety
/// The CPU must have AVX2, and the caller must be compiled with it (a
/// kernel's AVX2 or AVX-512 version), or the intrinsics are calls.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn small_rows_avx2(scratch: &mut Scratch, s: &RasterTriangle, t: TileRect, id: u32, lanes: &Lanes) -> bool {
    use std::arch::x86_64::*;
    use std::mem::transmute;
    let (x0, x1) = (s.x0.max(t.x0), s.x1.min(t.x1 - 1));
    let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
    if x1 < x0 || y1 < y0 {
        return false;
    }
    let last_run = x0 + (x1 - x0) / LANES as i32 * LANES as i32;
    let end = (y1 - t.y0) as usize * TILE + (last_run - t.x0) as usize + LANES;
    assert!(end <= scratch.depth.len() && end <= scratch.visible.len(), "runs within the tile buffers");
    let (depth, visible) = (scratch.depth.as_mut_ptr(), scratch.visible.as_mut_ptr().cast::<f32>());
    let step_y = s.steps_y();
    // SAFETY: the CPU has AVX2 (the caller's promise); the lane types are
    // 32 bytes of eight 32-bit lanes, as the registers are; every run of
    // eight lies below `end`, within both buffers (checked above).
    unsafe {
        let iota = transmute::<I32x8, __m256i>(lanes.iota);
        let columns = _mm256_add_epi32(iota, _mm256_set1_epi32(x0 - s.x0));
        let mut e = [_mm256_setzero_si256(); 3];
        let (mut down, mut across) = ([_mm256_setzero_si256(); 3], [_mm256_setzero_si256(); 3]);
        for k in 0..3 {
            let start = _mm256_set1_epi32(s.e[k] + step_y[k] * (y0 - s.y0));
            e[k] = _mm256_add_epi32(_mm256_mullo_epi32(columns, _mm256_set1_epi32(s.step_x[k])), start);
            down[k] = _mm256_set1_epi32(step_y[k]);
            across[k] = _mm256_set1_epi32(s.step_x[k] * 8);
        }
        let (z, dzdx) = (_mm256_set1_ps(s.depth.z), _mm256_set1_ps(s.depth.dzdx));
        let (span, id) = (_mm256_set1_epi32(x1 - x0), _mm256_castsi256_ps(_mm256_set1_epi32(id as i32)));
        let mut won = 0;
        for y in y0..=y1 {
            let dz_row = _mm256_set1_ps(s.depth.dzdy * (y - s.y0) as f32);
            let mut r = e;
            let mut x = x0;
            while x <= x1 {
                let step = _mm256_set1_epi32(x - x0);
                let all = _mm256_or_si256(_mm256_or_si256(r[0], r[1]), r[2]);
                let covered = _mm256_cmpgt_epi32(all, _mm256_set1_epi32(-1));
                let past = _mm256_cmpgt_epi32(_mm256_add_epi32(iota, step), span);
                let inside = _mm256_castsi256_ps(_mm256_andnot_si256(past, covered));
                let dx = _mm256_cvtepi32_ps(_mm256_add_epi32(columns, step));
                let z = _mm256_add_ps(_mm256_add_ps(z, _mm256_mul_ps(dx, dzdx)), dz_row);
                let local = (y - t.y0) as usize * TILE + (x - t.x0) as usize;
                let old = _mm256_loadu_ps(depth.add(local));
                let pass = _mm256_and_ps(inside, _mm256_cmp_ps::<_CMP_LT_OQ>(z, old));
                // Hidden, so that the blends are not made masked stores (see
                // `store_whole`).
                _mm256_storeu_ps(depth.add(local), hidden_ps(_mm256_blendv_ps(old, z, pass)));
                let winner = _mm256_loadu_ps(visible.add(local));
                _mm256_storeu_ps(visible.add(local), hidden_ps(_mm256_blendv_ps(winner, id, pass)));
                won |= _mm256_movemask_ps(pass);
                for k in 0..3 {
                    r[k] = _mm256_add_epi32(r[k], across[k]);
                }
                x += LANES as i32;
            }
            for k in 0..3 {
                e[k] = _mm256_add_epi32(e[k], down[k]);
            }
        }
        won != 0
    }
}

/// A large triangle: each row's covered span solved exactly (in i64), then
/// depth-tested eight samples at a time.
#[inline(always)]
fn rasterize_big<const AVX2: bool>(
    scratch: &mut Scratch,
    s: &RasterTriangle,
    setup: &SetupTriangle,
    t: TileRect,
    id: u32,
) -> bool {
    let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
    let mut won = false;
    for y in y0..=y1 {
        let (a, b) = setup.span(i64::from(y));
        let (a, b) = (a.max(i64::from(t.x0)) as i32, b.min(i64::from(t.x1) - 1) as i32);
        let dyf = (y - s.y0) as f32;
        let mut x = a;
        while x <= b {
            let inside = (I32x8::IOTA + I32x8::splat(x)).le(b);
            let dx = (I32x8::IOTA + I32x8::splat(x - s.x0)).to_f32();
            let z = (F32x8::splat(s.depth.z) + dx * s.depth.dzdx) + F32x8::splat(s.depth.dzdy * dyf);
            let local = (y - t.y0) as usize * TILE + (x - t.x0) as usize;
            won |= depth_test::<AVX2>(scratch, local, inside, z, id);
            x += LANES as i32;
        }
    }
    won
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::XorShift;

    /// A tile's buffers holding earlier triangles' random depths and
    /// winners, and a copy of them.
    fn random_tiles(rng: &mut XorShift) -> (Scratch, Scratch) {
        let mut scratch = Scratch { clean: false, ..Default::default() };
        for (d, v) in scratch.depth.iter_mut().zip(scratch.visible.iter_mut()) {
            (*d, *v) = (rng.below(1000) as f32 / 1000.0, rng.below(50) as u32);
        }
        let twin = Scratch {
            depth: scratch.depth.clone(),
            visible: scratch.visible.clone(),
            clean: false,
            ..Default::default()
        };
        (scratch, twin)
    }

    /// The portable form and its twin left the same depths, bit for bit,
    /// and winners, and reported the same win.
    fn assert_same_tiles(portable: &Scratch, twin: &Scratch, won: [bool; 2], what: &dyn std::fmt::Debug) {
        assert_eq!(won[0], won[1], "{what:?}");
        assert!(portable.depth.iter().zip(twin.depth.iter()).all(|(a, b)| a.to_bits() == b.to_bits()), "{what:?}");
        assert_eq!(portable.visible, twin.visible, "{what:?}");
    }

    /// A triangle whose record holds its covered centres leaves the same
    /// depths and winners, and reports the same win, through the tiny path
    /// (portable and AVX2) as through the narrow path, which finds them from
    /// the edge functions; and a record gets centres only when its bounds
    /// lie within one tile.
    #[test]
    fn tiny_records_rasterize_as_the_narrow_path_does() {
        use super::super::triangle::record;
        use crate::pipeline::setup::{Footprint, WinVertex, setup_footprint};
        let mut rng = XorShift(0x7e57_0fce_472e_5533);
        let lanes = Lanes::new();
        let (width, height) = (192, 128);
        let (mut tiny, mut across, mut wins) = (0, 0, 0);
        for round in 0..20_000u32 {
            let (cx, cy) = (rng.below(width * 256), rng.below(height * 256));
            let spread = [2 * 256, 4 * 256][rng.below(2) as usize];
            let win: [WinVertex; 3] = std::array::from_fn(|_| WinVertex {
                x: cx + rng.below(spread) - spread / 2,
                y: cy + rng.below(spread) - spread / 2,
                z: rng.below(1 << 20) as f32 / (1 << 20) as f32,
                inv_w: 1.0,
            });
            let Some(f) = Footprint::new(&win, width as u32, height as u32) else { continue };
            let s = record(&setup_footprint(&f, win, [glam::Vec3::X; 3], false), 0);
            let tile = |x: i32, y: i32| (x / TILE as i32, y / TILE as i32);
            if tile(s.x0, s.y0) != tile(s.x1, s.y1) {
                assert_eq!(s.centres, 0, "bounds across tiles: {s:?}");
                across += 1;
                continue;
            }
            if s.centres == 0 {
                continue;
            }
            let (tx, ty) = tile(s.x0, s.y0);
            let (x0, y0) = (tx * TILE as i32, ty * TILE as i32);
            let t = TileRect { index: 0, x0, y0, x1: x0 + TILE as i32, y1: y0 + TILE as i32 };
            let (mut narrow, mut portable) = random_tiles(&mut rng);
            let mut twin = Scratch {
                depth: narrow.depth.clone(),
                visible: narrow.visible.clone(),
                clean: false,
                ..Default::default()
            };
            let won = rasterize_narrow::<false>(&mut narrow, &s, t, round, &lanes);
            let tiny_won = rasterize_tiny::<false>(&mut portable, &s, t, round, &lanes);
            assert_same_tiles(&narrow, &portable, [won, tiny_won], &s);
            #[cfg(target_arch = "x86_64")]
            if crate::wide::has_avx2() {
                let twin_won = rasterize_tiny::<true>(&mut twin, &s, t, round, &lanes);
                assert_same_tiles(&narrow, &twin, [won, twin_won], &("AVX2", s));
            }
            tiny += 1;
            wins += usize::from(won);
        }
        assert!(tiny > 5_000 && across > 100 && wins > 1_000, "{tiny} tiny, {across} across tiles, {wins} wins");
    }

    /// A narrow triangle's lanes set up in AVX2 have the same bits as the
    /// portable setup, within and across the tile's edges.
    #[test]
    fn narrow_setup_has_the_same_bits_in_avx2() {
        #[cfg(target_arch = "x86_64")]
        if crate::wide::has_avx2() {
            let bits = |r: &NarrowRows| {
                (r.e, r.step, r.in_columns, r.block_row, r.row, r.z_row.0.map(f32::to_bits), r.dzdy.to_bits())
            };
            let places = |r: &NarrowRows| (r.rows, r.first, r.id);
            let mut rng = XorShift(0x05ee_d0fa_11e5);
            let lanes = Lanes::new();
            let t = TileRect { index: 0, x0: 128, y0: 64, x1: 192, y1: 128 };
            let mut checked = 0;
            for round in 0..5000 {
                let mut below = |range: i32| rng.below(range);
                let (x0, y0) = (t.x0 - 6 + below(76), t.y0 - 6 + below(76));
                let mut value = |range: i32| below(2 * range) - range;
                let s = RasterTriangle {
                    x0,
                    y0,
                    x1: x0 + value(2) + 1,
                    y1: y0 + value(5) + 4,
                    e: [value(1 << 28), value(1 << 28), value(1 << 28)],
                    step_x: [value(1 << 20), value(1 << 20), value(1 << 20)],
                    step_y: [value(1 << 20), value(1 << 20)],
                    centres: 0,
                    depth: crate::pipeline::setup::DepthPlane {
                        z: (value(1 << 19) + (1 << 19)) as f32 / (1 << 20) as f32,
                        dzdx: value(1000) as f32 * 1e-5,
                        dzdy: value(1000) as f32 * 1e-5,
                    },
                };
                if s.x1.min(t.x1 - 1) - s.x0.max(t.x0) >= 4 {
                    continue;
                }
                let portable = NarrowRows::new(&s, t, round, &lanes);
                // SAFETY: the CPU has AVX2 (checked above).
                let twin = unsafe { NarrowRows::new_avx2(&s, t, round, &lanes) };
                assert_eq!(bits(&portable), bits(&twin), "round {round}: {s:?}");
                assert_eq!(places(&portable), places(&twin), "round {round}");
                checked += 1;
            }
            assert!(checked > 3000, "{checked} narrow triangles");
        }
    }

    /// The AVX2 twin of the eight-wide rows leaves the same depths and
    /// winners, and reports the same win, as the portable loop, for small
    /// triangles within and across the tile's edges.
    #[test]
    fn small_rows_have_the_same_bits_in_avx2() {
        #[cfg(target_arch = "x86_64")]
        if crate::wide::has_avx2() {
            let mut rng = XorShift(0x1357_9bdf_2468_ace0);
            let lanes = Lanes::new();
            let t = TileRect { index: 0, x0: 64, y0: 128, x1: 128, y1: 192 };
            let (mut wins, mut losses) = (0, 0);
            for round in 0..3000 {
                let (mut scratch, mut twin) = random_tiles(&mut rng);
                let mut below = |range: i32| rng.below(range);
                let (x0, y0) = (t.x0 - 20 + below(100), t.y0 - 10 + below(80));
                let mut value = |range: i32| below(2 * range) - range;
                let s = RasterTriangle {
                    x0,
                    y0,
                    x1: x0 + value(15) + 19,
                    y1: y0 + value(6) + 6,
                    e: [value(1 << 12) + 3000, value(1 << 12) + 3000, value(1 << 12) + 3000],
                    step_x: [value(1 << 8), value(1 << 8), value(1 << 8)],
                    step_y: [value(1 << 8), value(1 << 8)],
                    centres: 0,
                    depth: crate::pipeline::setup::DepthPlane {
                        z: (value(500) + 500) as f32 / 1000.0,
                        dzdx: value(1000) as f32 * 1e-5,
                        dzdy: value(1000) as f32 * 1e-5,
                    },
                };
                let won = rasterize_small::<false>(&mut scratch, &s, t, 99, &lanes);
                let twin_won = rasterize_small::<true>(&mut twin, &s, t, 99, &lanes);
                assert_same_tiles(&scratch, &twin, [won, twin_won], &(round, s));
                if won { wins += 1 } else { losses += 1 }
            }
            assert!(wins > 1000 && losses > 200, "{wins} wins, {losses} losses");
        }
    }

    /// The AVX2 twin of the narrow rows' loop leaves the same depths and
    /// winners, and reports the same win, as the portable loop.
    #[test]
    fn narrow_rows_have_the_same_bits_in_avx2() {
        #[cfg(target_arch = "x86_64")]
        if crate::wide::has_avx2() {
            let mut rng = XorShift(0x0bad_5eed_1234_5678);
            let lanes = Lanes::new();
            let (mut wins, mut losses) = (0, 0);
            for round in 0..3000 {
                let (mut scratch, mut twin) = random_tiles(&mut rng);
                let mut lane = || I32x8(std::array::from_fn(|_| rng.below(4000) - 2000));
                let (e, step) = ([lane(), lane(), lane()], [lane(), lane(), lane()]);
                let mut rng = XorShift(round as u64 * 7919 + 1);
                let (x, y0) = (rng.below(TILE as i32 - 3), rng.below(TILE as i32 - 8));
                let y1 = y0 + rng.below(7);
                let width = rng.below(4);
                let rows = NarrowRows {
                    e,
                    step,
                    in_columns: lanes.column.le(width),
                    block_row: lanes.row,
                    row: lanes.row + I32x8::splat(rng.below(3)),
                    z_row: F32x8::splat(rng.below(1000) as f32 / 1000.0) + lanes.column.to_f32() * 0.001,
                    dzdy: (rng.below(200) - 100) as f32 / 10_000.0,
                    rows: [y0, y1],
                    first: y0 as usize * TILE + x as usize,
                    id: 99,
                };
                let won = narrow_rows(&mut scratch, &rows);
                // SAFETY: the CPU has AVX2 (checked above).
                let twin_won = unsafe { narrow_rows_avx2(&mut twin, &rows) };
                assert_same_tiles(&scratch, &twin, [won, twin_won], &round);
                if won { wins += 1 } else { losses += 1 }
            }
            assert!(wins > 500 && losses > 200, "{wins} wins, {losses} losses");
        }
    }
}
