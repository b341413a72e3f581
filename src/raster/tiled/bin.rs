//! Setup and binning: which triangles each tile must rasterize.

use super::setup8;
use super::slabs::{SLAB, SlabPool, Slabs};
use super::triangle::{RasterTriangle, ShadingKey, record};
use super::{ObjectVertices, TILE};
use crate::pipeline::clip::clip_triangle;
use crate::pipeline::setup::{Footprint, SetupTriangle, WinVertex, setup, setup_footprint};
use crate::scene::Interpolation;
#[cfg(target_arch = "x86_64")]
use crate::wide::stream_line_avx;
use crate::wide::{LANES, kernel, prefetch_at, stream_fence, stream_line, transpose_4x8};
use glam::{Mat4, Vec3};
use rayon::prelude::*;
use std::sync::Arc;

/// Triangles per chunk of setup work. Fixed, so that binning (and so the
/// image) does not depend on the number of threads.
const CHUNK: usize = 16 * 1024;

/// Bins of frames with more triangle records than this are written with
/// streaming stores: 16 MiB, four times a core's L2 cache.
const STREAM_ABOVE_BYTES: usize = 16 << 20;

/// The tile grid over the sample grid.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grid {
    pub width: u32,
    pub height: u32,
    pub tiles_x: usize,
    pub tiles_y: usize,
}

/// A tile's sample rectangle, half-open.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TileRect {
    pub index: usize,
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Grid {
    pub fn new(width: u32, height: u32) -> Grid {
        Grid { width, height, tiles_x: (width as usize).div_ceil(TILE), tiles_y: (height as usize).div_ceil(TILE) }
    }

    pub fn tiles(&self) -> usize {
        self.tiles_x * self.tiles_y
    }

    pub fn tile(&self, tx: usize, ty: usize) -> TileRect {
        let (x0, y0) = ((tx * TILE) as i32, (ty * TILE) as i32);
        TileRect {
            index: ty * self.tiles_x + tx,
            x0,
            y0,
            x1: (x0 + TILE as i32).min(self.width as i32),
            y1: (y0 + TILE as i32).min(self.height as i32),
        }
    }

    /// The tiles (inclusive ranges of columns and rows) a triangle's
    /// bounds touch.
    #[inline(always)]
    fn tiles_of(&self, t: &RasterTriangle) -> ([usize; 2], [usize; 2]) {
        let tile = |v: i32| v as usize / TILE;
        ([tile(t.x0), tile(t.x1)], [tile(t.y0), tile(t.y1)])
    }
}

/// Records per bin block. (32 measured ~1 ms slower on the dragon, 128
/// and 512 no faster.)
const BLOCK: usize = 64;

/// No block ([`Chunk`]'s chains).
const NO_BLOCK: u32 = u32::MAX;

/// The set-up and binned triangles of one contiguous run of one object's
/// triangles.
///
/// Each record is written once, straight into the bins of the tiles its
/// bounds touch: a tile's bin is a chain of blocks of [`BLOCK`] records
/// from the chunk's slabs, in draw order. A triangle whose bounds touch several
/// tiles is copied into each: rasterizing and shading a tile then stream
/// through memory instead of gathering records from all over the chunk
/// (measured on the dragon: rasterization 1.9× faster, shading's gather of
/// drawn triangles 2× faster).
#[derive(Default)]
pub(super) struct Chunk {
    pub object: usize,
    /// The object's triangle the chunk's range starts at.
    pub first: usize,
    /// The blocks, [`SLAB_BLOCKS`] to a slab: slot `i` is record `i % SLAB`
    /// of slab `i / SLAB`, and block `b` holds the [`BLOCK`] slots from
    /// `b * BLOCK`. Kept from frame to frame, so that their pages are not
    /// touched fresh; only the slots the chains name hold this frame's
    /// records.
    slabs: Slabs,
    /// Blocks in use this frame.
    blocks: usize,
    /// Per tile, its bin's ends, side by side (read together).
    bins: Vec<Bin>,
    /// Per block, the next block of the same tile, or [`NO_BLOCK`].
    next: Vec<u32>,
    /// Full setups of the triangles too large for i32 edge functions.
    pub big: Vec<SetupTriangle>,
    /// Clipped pieces: each corner's barycentric coordinates in its mesh
    /// triangle, and that triangle's index in the object.
    pub pieces: Vec<[Vec3; 3]>,
    pub piece_triangles: Vec<u32>,
}

/// The ends of a tile's chain of blocks.
#[derive(Clone, Copy)]
struct Bin {
    /// The first block, or [`NO_BLOCK`].
    head: u32,
    /// The slot after the last record (0: none yet).
    end: u32,
}

/// Blocks per slab (64 KiB of raster records and 32 KiB of keys; a
/// chunk's last slab is mostly unused: 64 blocks to a slab measured the
/// same speed and 4 MB more peak memory on the dragon).
const SLAB_BLOCKS: usize = SLAB / BLOCK;

/// The runs of one tile's bin in a chunk, in draw order: per block, its
/// first slot and its records.
pub(super) struct Runs<'a> {
    chunk: &'a Chunk,
    block: u32,
    end: usize,
}

impl<'a> Runs<'a> {
    /// Block `b`'s first slot and its records: all of them but in the
    /// tile's last block.
    #[inline(always)]
    fn run(&self, b: usize) -> (usize, &'a [RasterTriangle]) {
        let start = b * BLOCK;
        let end = if self.chunk.next[b] == NO_BLOCK { self.end } else { start + BLOCK };
        (start, self.chunk.records(start, end - start))
    }
}

impl<'a> Iterator for Runs<'a> {
    type Item = (usize, &'a [RasterTriangle]);

    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        if self.block == NO_BLOCK {
            return None;
        }
        let b = self.block as usize;
        self.block = self.chunk.next[b];
        Some(self.run(b))
    }
}

impl Chunk {
    /// An empty chunk whose bins take their slabs from `pool`.
    fn new(pool: &Arc<SlabPool>) -> Chunk {
        Chunk { slabs: Slabs::new(pool.clone()), ..Chunk::default() }
    }

    /// The raster record and the shading key in slot `i`, from one lookup
    /// of its slab.
    #[inline(always)]
    pub fn records_in(&self, i: usize) -> (&RasterTriangle, &ShadingKey) {
        let slab = self.slabs.get(i / SLAB);
        (&slab.raster[i % SLAB], &slab.keys[i % SLAB])
    }

    /// The `len` records from slot `start`, of one block.
    #[inline(always)]
    pub fn records(&self, start: usize, len: usize) -> &[RasterTriangle] {
        let at = start % SLAB;
        &self.slabs.get(start / SLAB).raster[at..at + len]
    }

    /// The runs binned into tile `t`.
    #[inline(always)]
    pub fn bin(&self, t: usize) -> Runs<'_> {
        let Bin { head, end } = self.bins[t];
        Runs { chunk: self, block: head, end: end as usize }
    }

    /// Empties the bins for a frame of `tiles` tiles.
    fn clear(&mut self, tiles: usize) {
        self.blocks = 0;
        self.bins.clear();
        self.bins.resize(tiles, Bin { head: NO_BLOCK, end: 0 });
        self.big.clear();
        self.pieces.clear();
        self.piece_triangles.clear();
    }

    /// A fresh block for tile `t`, chained after its last one.
    #[cold]
    #[inline(never)]
    fn new_block(&mut self, t: usize) -> usize {
        let b = self.blocks;
        self.blocks += 1;
        if self.slabs.len() * SLAB_BLOCKS < self.blocks {
            self.slabs.grow();
        }
        if self.next.len() < self.blocks {
            self.next.resize(self.blocks, NO_BLOCK);
        }
        self.next[b] = NO_BLOCK;
        match self.bins[t].end as usize {
            0 => self.bins[t].head = b as u32,
            end => self.next[end / BLOCK - 1] = b as u32,
        }
        b * BLOCK
    }

    /// Appends a set-up triangle (or clipped piece), whose full setup is
    /// kept if it is big, to the bins of the tiles its bounds touch.
    fn push(&mut self, grid: &Grid, stream: bool, s: SetupTriangle, key: ShadingKey) {
        let r = record(&s, self.big.len() as u32);
        if r.is_big() {
            self.big.push(s);
        }
        self.append::<false>(grid, stream, &r, &key);
    }

    /// Appends a record to the bins of the tiles its bounds touch, in
    /// draw order. `AVX2`: called from the AVX2 version of a kernel.
    #[inline(always)]
    fn append<const AVX2: bool>(&mut self, grid: &Grid, stream: bool, r: &RasterTriangle, key: &ShadingKey) {
        let ([tx0, tx1], [ty0, ty1]) = grid.tiles_of(r);
        if tx0 == tx1 && ty0 == ty1 {
            // Most triangles touch one tile: the loops' bounds and counts
            // cost as much as the append itself.
            self.append_to::<AVX2>(ty0 * grid.tiles_x + tx0, stream, r, key);
            return;
        }
        for ty in ty0..=ty1 {
            for t in ty * grid.tiles_x + tx0..=ty * grid.tiles_x + tx1 {
                self.append_to::<AVX2>(t, stream, r, key);
            }
        }
    }

    /// Appends a record to tile `t`'s bin.
    #[inline(always)]
    fn append_to<const AVX2: bool>(&mut self, t: usize, stream: bool, r: &RasterTriangle, key: &ShadingKey) {
        // The bin looked up once on the common path (indexed again after the
        // store, it was checked again).
        let bin = &mut self.bins[t];
        let slot = if bin.end as usize % BLOCK != 0 {
            bin.end += 1;
            bin.end as usize - 1
        } else {
            let slot = self.new_block(t);
            self.bins[t].end = slot as u32 + 1;
            slot
        };
        let slab = self.slabs.get_mut(slot / SLAB);
        let (raster, keys) = (&mut slab.raster[slot % SLAB], &mut slab.keys[slot % SLAB]);
        if stream {
            #[cfg(target_arch = "x86_64")]
            if AVX2 {
                // SAFETY: `AVX2` is the kernel's: true only in its AVX2 version.
                unsafe { (stream_line_avx(raster, r), stream_line_avx(keys, key)) };
                return;
            }
            stream_line(raster, r);
            stream_line(keys, key);
        } else {
            *raster = *r;
            *keys = *key;
        }
    }
}

/// Sets up and bins every triangle of every object, in draw order, into
/// `chunks` (whose memory is reused: fresh pages cost more than the copy
/// into them, 10 % of a dragon frame).
pub(super) fn bin_all(
    chunks: &mut Vec<Chunk>,
    pool: &Arc<SlabPool>,
    objects: &[ObjectVertices],
    grid: &Grid,
    clip_from_world: Mat4,
) {
    let mut work = Vec::new();
    for (o, obj) in objects.iter().enumerate() {
        let n = obj.geometry.triangles.len();
        work.extend((0..n.div_ceil(CHUNK)).map(|c| (o, c * CHUNK..((c + 1) * CHUNK).min(n))));
    }
    // Bins far larger than the caches are written with streaming stores
    // (the stores then need not read each line first: setup and binning of
    // the dragon 38 -> 33 ms); bins that fit are written normally, so that
    // they are still in cache when the tiles read them (the bunny's frame
    // measured 10 % slower streamed).
    let triangles: usize = objects.iter().map(|o| o.geometry.triangles.len()).sum();
    let stream = triangles * (size_of::<RasterTriangle>() + size_of::<ShadingKey>()) > STREAM_ABOVE_BYTES;
    chunks.truncate(work.len());
    pool.settle();
    chunks.resize_with(work.len(), || Chunk::new(pool));
    chunks.par_iter_mut().zip(work).for_each(|(chunk, (o, range))| {
        let frame = FrameBinning { objects, grid, clip_from_world, stream };
        set_up_chunk(chunk, &frame, o, range)
    });
}

/// What setting up any chunk of the frame reads.
#[derive(Clone, Copy)]
pub(super) struct FrameBinning<'a> {
    objects: &'a [ObjectVertices<'a>],
    grid: &'a Grid,
    clip_from_world: Mat4,
    /// Write the bins with streaming stores.
    stream: bool,
}

kernel! { avx512;
    /// Sets up and bins one chunk: the triangles `range` of object `o`.
    fn set_up_chunk(
        chunk: &mut Chunk,
        frame: &FrameBinning,
        o: usize,
        range: std::ops::Range<usize>,
    ) {
        set_up_chunk_body::<AVX2>(chunk, frame, o, range)
    }
}

#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn set_up_chunk_body<const AVX2: bool>(
    chunk: &mut Chunk,
    frame: &FrameBinning,
    o: usize,
    range: std::ops::Range<usize>,
) {
    let FrameBinning { objects, grid, clip_from_world, stream } = *frame;
    let obj = &objects[o];
    let g = obj.geometry;
    let perspective = g.interpolation == Interpolation::Perspective;
    chunk.object = o;
    chunk.first = range.start;
    chunk.clear(grid.tiles());
    let mut corners = setup8::Corners::default();
    let triangles = &g.triangles[range.clone()];
    let mut group = range.start;
    while group < range.end {
        let count = (range.end - group).min(LANES);
        let at = group - range.start;
        // The vertices of the group after next, asked for now: the mesh's
        // vertex order only roughly follows its triangle order. (By
        // address, unchecked: a prefetch never faults. Checked, the
        // prefetches were a tenth of the setup's instructions. A whole group
        // or none, so that the loop's bounds are static: taken one triangle
        // at a time, the loop's checks added a third to each prefetch.)
        if let Some(ahead) = triangles.get(at + 2 * LANES..at + 3 * LANES) {
            for tri in ahead {
                for &v in tri {
                    prefetch_at(&obj.window, v as usize);
                }
            }
        }
        // The group's corners into lanes (the last triangle repeated past
        // the chunk's end), each corner's eight vertices transposed in
        // registers.
        let mut tris = [[0u32; 3]; LANES];
        match triangles.get(at..at + LANES) {
            Some(whole) => tris.copy_from_slice(whole),
            None => {
                for (i, tri) in tris.iter_mut().enumerate() {
                    *tri = triangles[at + i.min(count - 1)];
                }
            }
        }
        let mut materials = [0u32; LANES];
        match g.triangle_materials.get(group..group + LANES) {
            Some(whole) => materials.copy_from_slice(whole),
            None => materials[..count].copy_from_slice(&g.triangle_materials[group..group + count]),
        }
        let mut inv_w = [[1f32; LANES]; 3];
        for k in 0..3 {
            let mut rows = [&obj.window[tris[0][k] as usize]; LANES];
            for i in 1..LANES {
                rows[i] = &obj.window[tris[i][k] as usize];
            }
            let [x, y, z, w] = transpose_4x8(rows);
            for i in 0..LANES {
                corners.x[k][i] = x[i] as i32;
                corners.y[k][i] = y[i] as i32;
                corners.z[k][i] = f32::from_bits(z[i]);
                if perspective {
                    inv_w[k][i] = f32::from_bits(w[i]);
                }
            }
        }
        corners.count = count;
        let set = setup8::set_up::<AVX2>(&corners, grid.width, grid.height, g.cull);
        // The kept and scalar lanes visited as set bits, in order: a branch
        // per lane on whether a tiny triangle covers a centre is as good as
        // random.
        let (kept, scalar) = set.lanes::<AVX2>();
        let material_words = ShadingKey::material_words(materials, set.fronts());
        let mut lanes = (kept | scalar) & ((1 << count) - 1);
        while lanes != 0 {
            let i = lanes.trailing_zeros() as usize;
            lanes &= lanes - 1;
            let t = group + i;
            if scalar & (1 << i) != 0 {
                set_up_one(chunk, obj, t, grid, clip_from_world, stream);
            } else {
                let inv_w = [inv_w[0][i], inv_w[1][i], inv_w[2][i]];
                let key = ShadingKey::from_word(tris[i], material_words[i], inv_w, (t - range.start) as u32);
                let r = set.raster(i);
                match set.tile(i) {
                    Some(tile) => chunk.append_to::<AVX2>(tile, stream, &r, &key),
                    None => chunk.append::<AVX2>(grid, stream, &r, &key),
                }
            }
        }
        group += count;
    }
    stream_fence();
}

/// The scalar setup of triangle `t`: a large one, or one that needs
/// clipping (crossing the near or far plane or the guard band), clipped
/// exactly as the reference path clips it.
#[inline(never)]
fn set_up_one(chunk: &mut Chunk, obj: &ObjectVertices, t: usize, grid: &Grid, clip_from_world: Mat4, stream: bool) {
    let g = obj.geometry;
    let perspective = g.interpolation == Interpolation::Perspective;
    let (w, h) = (grid.width, grid.height);
    let tri = g.triangles[t];
    let material = g.triangle_materials[t];
    let outside = tri.map(|i| obj.outcodes[i as usize]);
    if outside[0] & outside[1] & outside[2] != 0 {
        return;
    }
    if outside[0] | outside[1] | outside[2] == 0 {
        let win = tri.map(|i| obj.window[i as usize]);
        let Some(f) = Footprint::new(&win, w, h) else { return };
        if g.cull.culls(f.front) || !f.may_cover_a_centre() {
            return;
        }
        let s = setup_footprint(&f, win, [Vec3::X, Vec3::Y, Vec3::Z], perspective);
        let inv_w = if perspective { win.map(|v| v.inv_w) } else { [1.0; 3] };
        let front = s.front;
        let offset = (t - chunk.first) as u32;
        chunk.push(grid, stream, s, ShadingKey::new(tri, material, front, inv_w, offset));
        return;
    }
    let clip = tri.map(|i| clip_from_world * g.positions[i as usize].extend(1.0));
    clip_triangle(clip, !perspective, (w, h), |piece| {
        let win = piece.map(|c| WinVertex::new(c.clip, w, h));
        let Some(f) = Footprint::new(&win, w, h) else { return };
        let Some(s) = setup(piece, w, h, perspective) else { return };
        if g.cull.culls(f.front) || !f.may_cover_a_centre() {
            return;
        }
        let inv_w = if perspective { win.map(|v| v.inv_w) } else { [1.0; 3] };
        let mut key = ShadingKey::new(tri, material, s.front, inv_w, 0);
        key.set_piece(chunk.pieces.len());
        chunk.pieces.push(piece.map(|c| c.bary));
        chunk.piece_triangles.push(t as u32);
        chunk.push(grid, stream, s, key);
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::setup::DepthPlane;

    /// A record with the given inclusive pixel bounds.
    fn bounds(x0: i32, y0: i32, x1: i32, y1: i32) -> RasterTriangle {
        RasterTriangle {
            x0,
            y0,
            x1,
            y1,
            e: [0; 3],
            step_x: [1; 3],
            step_y: [1; 2],
            centres: 0,
            depth: DepthPlane { z: 0.5, dzdx: 0.0, dzdy: 0.0 },
        }
    }

    /// Each tile's bin holds, in draw order, the records whose bounds touch
    /// it: across blocks and slabs, with each kind of store (normal,
    /// streamed, streamed from an AVX2 kernel), and again after the chunk
    /// is reused for another frame.
    #[test]
    fn bins_keep_draw_order_across_blocks_and_slabs() {
        let grid = Grid::new(3 * TILE as u32 - 5, 2 * TILE as u32);
        let mut rng = crate::test_rng::XorShift(0x9e37_79b9_7f4a_7c15);
        let mut chunk = Chunk::default();
        for (frame, stream, avx2) in [(0, false, false), (1, true, false), (2, false, false), (3, true, true)] {
            if avx2 && !crate::wide::has_avx2() {
                continue;
            }
            chunk.clear(grid.tiles());
            let mut expected = vec![Vec::new(); grid.tiles()];
            let records = 2 * SLAB + frame * 100;
            let mut corner = Vec::new();
            for n in 0..records as u32 {
                // Two in three in tile 0, so that its bin spans slabs; some
                // across two or more tiles.
                let (x0, y0) = if rng.below(3) < 2 {
                    (rng.below(60), rng.below(60))
                } else {
                    (rng.below(grid.width as i32), rng.below(grid.height as i32))
                };
                let (x1, y1) = (
                    (x0 + rng.below(3) * rng.below(40)).min(grid.width as i32 - 1),
                    (y0 + rng.below(2) * rng.below(80)).min(grid.height as i32 - 1),
                );
                // The depth plane, at the line's end, tells the record's own.
                let depth = DepthPlane { z: n as f32, dzdx: 0.0, dzdy: 0.0 };
                let r = RasterTriangle { depth, ..bounds(x0, y0, x1, y1) };
                let key = ShadingKey::new([n, 0, 0], 0, false, [1.0; 3], 0);
                if avx2 {
                    chunk.append::<true>(&grid, stream, &r, &key);
                } else {
                    chunk.append::<false>(&grid, stream, &r, &key);
                }
                corner.push((x0, y0, x1, y1));
                for ty in y0 as usize / TILE..=y1 as usize / TILE {
                    for tx in x0 as usize / TILE..=x1 as usize / TILE {
                        expected[ty * grid.tiles_x + tx].push(n);
                    }
                }
            }
            stream_fence();
            assert!(expected[0].len() > SLAB, "tile 0's bin spans slabs");
            assert!(expected.iter().all(|bin| !bin.is_empty()), "every tile has records");
            for (t, want) in expected.iter().enumerate() {
                let slots: Vec<usize> = chunk.bin(t).flat_map(|(start, run)| start..start + run.len()).collect();
                let got: Vec<u32> = slots.iter().map(|&i| chunk.records_in(i).1.vertices[0]).collect();
                assert_eq!(&got, want, "frame {frame}, tile {t}");
                let records = chunk.bin(t).flat_map(|(_, run)| run.iter());
                for (r, &i) in records.zip(&slots) {
                    let (raster, key) = chunk.records_in(i);
                    assert!(std::ptr::eq(r, raster), "frame {frame}, tile {t}: slot {i}");
                    let n = key.vertices[0] as usize;
                    let (got, depth) = ((r.x0, r.y0, r.x1, r.y1), r.depth.z);
                    assert_eq!((got, depth), (corner[n], n as f32), "frame {frame}, tile {t}: the key's own record");
                }
            }
        }
    }
}
