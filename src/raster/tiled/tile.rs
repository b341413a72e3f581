//! Rasterizing one tile into its visibility buffer.

use super::TILE;
use super::bin::{Chunk, TileRect};
use super::triangle::RasterTriangle;
use crate::pipeline::setup::SetupTriangle;
use crate::wide::{F32s, F32x8, I32x8, LANES, kernel, load_2x4, prefetch, store_2x4};

/// How many records ahead rasterization prefetches.
const AHEAD: usize = 8;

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
    pub depth: Vec<f32>,
    /// Per sample: index into `drawn` of the triangle that won it, or NONE.
    pub visible: Vec<u32>,
    pub drawn: Vec<Drawn>,
}

impl Default for Scratch {
    fn default() -> Self {
        let n = TILE * TILE + TILE + LANES;
        Scratch { runs: Vec::new(), depth: vec![1.0; n], visible: vec![NONE; n], drawn: Vec::new() }
    }
}

kernel! {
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
    scratch.depth.fill(1.0);
    scratch.visible.fill(NONE);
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
    let mut this = runs.first().map_or(&[][..], |first| first.records(chunks));
    this.iter().take(AHEAD).for_each(prefetch);
    for (r, run) in runs.iter().enumerate() {
        let (chunk, start) = (&chunks[run.chunk as usize], run.start as usize);
        let following = runs.get(r + 1).map_or(&[][..], |next| next.records(chunks));
        for (k, tri) in this.iter().enumerate() {
            if let Some(ahead) = this.get(k + AHEAD).or_else(|| following.get(k + AHEAD - this.len())) {
                prefetch(ahead);
            }
            let id = scratch.drawn.len() as u32;
            let won = if tri.is_big() {
                rasterize_big(scratch, tri, &chunk.big[tri.e[0] as usize], t, id)
            } else if tri.x1.min(t.x1 - 1) - tri.x0.max(t.x0) < 4 {
                rasterize_narrow::<AVX2>(scratch, tri, t, id, &lanes)
            } else {
                rasterize_small(scratch, tri, t, id, &lanes)
            };
            if won {
                scratch.drawn.push(Drawn { chunk: run.chunk, triangle: (start + k) as u32 });
            }
        }
        this = following;
    }
    scratch.runs = runs;
}

/// The depth test of eight neighbouring samples starting at `local` in the
/// tile, of which those in `covered` are covered. Returns whether any won.
#[inline(always)]
fn depth_test(scratch: &mut Scratch, local: usize, covered: crate::wide::M32x8, z: F32x8, id: u32) -> bool {
    let depth: &mut [f32; LANES] = (&mut scratch.depth[local..local + LANES]).try_into().expect("eight lanes");
    let visible: &mut [u32; LANES] = (&mut scratch.visible[local..local + LANES]).try_into().expect("eight lanes");
    let old = F32s(*depth);
    let pass = covered & z.lt(old);
    *depth = pass.select(z, old).0;
    *visible = pass.select_u32([id; LANES], *visible);
    pass.any()
}

/// The depth test of four samples at `local` and the four below them.
#[inline(always)]
fn depth_test_2x4<const AVX2: bool>(
    scratch: &mut Scratch,
    local: usize,
    covered: crate::wide::M32x8,
    z: F32x8,
    id: u32,
) -> bool {
    // SAFETY (of each call): `AVX2` is the kernel's, true only in its
    // AVX2 version.
    let old = F32s(unsafe { load_2x4::<AVX2, _>(&scratch.depth, local, TILE) });
    let visible = unsafe { load_2x4::<AVX2, _>(&scratch.visible, local, TILE) };
    let pass = covered & z.lt(old);
    unsafe {
        store_2x4::<AVX2, _>(&mut scratch.depth, local, TILE, pass.select(z, old).0);
        store_2x4::<AVX2, _>(&mut scratch.visible, local, TILE, pass.select_u32([id; LANES], visible));
    }
    pass.any()
}

/// Each lane's column and row in a block of four columns by two rows, and
/// in a run of eight.
struct Lanes {
    column: I32x8,
    row: I32x8,
    iota: I32x8,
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
            row: I32x8([0, 0, 0, 0, 1, 1, 1, 1]),
            iota: I32x8::IOTA,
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
    let (x0, x1) = (s.x0.max(t.x0), s.x1.min(t.x1 - 1));
    let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
    let (block_column, block_row) = (lanes.column, lanes.row);
    let column = block_column + I32x8::splat(x0 - s.x0);
    let mut row = block_row + I32x8::splat(y0 - s.y0);
    // No closures here: they would not inherit the kernel's target features.
    let (mut e0, mut e1, mut e2) = (
        column * s.step_x[0] + row * s.step_y[0] + I32x8::splat(s.e[0]),
        column * s.step_x[1] + row * s.step_y[1] + I32x8::splat(s.e[1]),
        column * s.step_x[2] + row * s.step_y[2] + I32x8::splat(s.e[2]),
    );
    let (d0, d1, d2) = (I32x8::splat(2 * s.step_y[0]), I32x8::splat(2 * s.step_y[1]), I32x8::splat(2 * s.step_y[2]));
    let in_columns = block_column.le(x1 - x0);
    let z_row = F32x8::splat(s.depth.z) + column.to_f32() * s.depth.dzdx;
    let mut won = false;
    let mut y = y0;
    while y <= y1 {
        let inside = (e0 | e1 | e2).non_negative() & in_columns & (block_row + I32x8::splat(y)).le(y1);
        let z = z_row + row.to_f32() * s.depth.dzdy;
        let local = (y - t.y0) as usize * TILE + (x0 - t.x0) as usize;
        won |= depth_test_2x4::<AVX2>(scratch, local, inside, z, id);
        e0 = e0 + d0;
        e1 = e1 + d1;
        e2 = e2 + d2;
        row = row + I32x8::splat(2);
        y += 2;
    }
    won
}

/// A triangle whose edge functions fit in i32: eight centres of a row at a
/// time, coverage from the edge functions stepped exactly.
#[inline(always)]
fn rasterize_small(scratch: &mut Scratch, s: &RasterTriangle, t: TileRect, id: u32, lanes: &Lanes) -> bool {
    let (x0, x1) = (s.x0.max(t.x0), s.x1.min(t.x1 - 1));
    let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
    let mut won = false;
    let columns = lanes.iota + I32x8::splat(x0 - s.x0);
    // No closures here: they would not inherit the kernel's target features.
    let [sx0, sx1, sx2] = s.step_x;
    let (mut e0, mut e1, mut e2) = (
        columns * sx0 + I32x8::splat(s.e[0] + s.step_y[0] * (y0 - s.y0)),
        columns * sx1 + I32x8::splat(s.e[1] + s.step_y[1] * (y0 - s.y0)),
        columns * sx2 + I32x8::splat(s.e[2] + s.step_y[2] * (y0 - s.y0)),
    );
    let (sy0, sy1, sy2) = (I32x8::splat(s.step_y[0]), I32x8::splat(s.step_y[1]), I32x8::splat(s.step_y[2]));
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
            won |= depth_test(scratch, local, inside, z, id);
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

/// A large triangle: each row's covered span solved exactly (in i64), then
/// depth-tested eight samples at a time.
#[inline(always)]
fn rasterize_big(scratch: &mut Scratch, s: &RasterTriangle, setup: &SetupTriangle, t: TileRect, id: u32) -> bool {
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
            won |= depth_test(scratch, local, inside, z, id);
            x += LANES as i32;
        }
    }
    won
}
