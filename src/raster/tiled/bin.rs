//! Setup and binning: which triangles each tile must rasterize.

use super::setup8::{self, Outcome};
use super::triangle::{RasterTriangle, ShadingKey, record};
use super::{ObjectVertices, TILE};
use crate::pipeline::clip::clip_triangle;
use crate::pipeline::setup::{Footprint, SetupTriangle, WinVertex, setup, setup_footprint};
use crate::scene::Interpolation;
use crate::wide::{LANES, kernel, prefetch, stream_fence, stream_line};
use glam::{Mat4, Vec3};
use rayon::prelude::*;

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

/// The set-up and binned triangles of one contiguous run of one object's
/// triangles.
#[derive(Default)]
pub(super) struct Chunk {
    pub object: usize,
    /// The bins: tile `t`'s triangles are `raster[offsets[t]..offsets[t + 1]]`,
    /// in draw order. A triangle whose bounds touch several tiles is copied
    /// into each: rasterizing and shading a tile then stream through memory
    /// instead of gathering records from all over the chunk (measured on
    /// the dragon: rasterization 1.9× faster, shading's gather of drawn
    /// triangles 2× faster).
    pub raster: Vec<RasterTriangle>,
    /// The shading keys, at the same positions as `raster`.
    pub keys: Vec<ShadingKey>,
    offsets: Vec<u32>,
    /// Full setups of the triangles too large for i32 edge functions.
    pub big: Vec<SetupTriangle>,
    /// Clipped pieces: each corner's barycentric coordinates in its mesh
    /// triangle.
    pub pieces: Vec<[Vec3; 3]>,
}

impl Chunk {
    /// The range of `raster` (and `keys`) binned into tile `t`.
    #[inline(always)]
    pub fn bin(&self, t: usize) -> std::ops::Range<usize> {
        self.offsets[t] as usize..self.offsets[t + 1] as usize
    }

    fn push(&mut self, unbinned: &mut Unbinned, s: SetupTriangle, key: ShadingKey) {
        let r = record(&s, self.big.len() as u32);
        if r.is_big() {
            self.big.push(s);
        }
        unbinned.push(r, key);
    }

    /// Sorts the raster records into the tiles their bounds touch (a
    /// counting sort, keeping draw order within each tile).
    fn bin_into_tiles(&mut self, unbinned: &Unbinned, grid: &Grid, stream: bool) {
        let offsets = &mut self.offsets;
        offsets.clear();
        offsets.resize(grid.tiles() + 1, 0);
        for t in &unbinned.raster {
            let ([tx0, tx1], [ty0, ty1]) = grid.tiles_of(t);
            for ty in ty0..=ty1 {
                for c in &mut offsets[ty * grid.tiles_x + tx0 + 1..=ty * grid.tiles_x + tx1 + 1] {
                    *c += 1;
                }
            }
        }
        for i in 1..offsets.len() {
            offsets[i] += offsets[i - 1];
        }
        let mut next = offsets.clone();
        let total = offsets[grid.tiles()] as usize;
        let (raster, keys) = (&mut self.raster, &mut self.keys);
        raster.clear();
        raster.reserve(total);
        keys.clear();
        keys.reserve(total);
        let (raster_spare, keys_spare) =
            (&mut raster.spare_capacity_mut()[..total], &mut keys.spare_capacity_mut()[..total]);
        for (t, key) in unbinned.raster.iter().zip(&unbinned.keys) {
            let ([tx0, tx1], [ty0, ty1]) = grid.tiles_of(t);
            for ty in ty0..=ty1 {
                for n in &mut next[ty * grid.tiles_x + tx0..=ty * grid.tiles_x + tx1] {
                    if stream {
                        stream_line(&mut raster_spare[*n as usize], t);
                        stream_line(&mut keys_spare[*n as usize], key);
                    } else {
                        raster_spare[*n as usize].write(*t);
                        keys_spare[*n as usize].write(*key);
                    }
                    *n += 1;
                }
            }
        }
        stream_fence();
        // SAFETY: each of the first `total` slots was written exactly once:
        // over the loop, `next[k]` runs from offsets[k] to offsets[k + 1].
        unsafe {
            raster.set_len(total);
            keys.set_len(total);
        }
    }
}

/// Sets up and bins every triangle of every object, in draw order, into
/// `chunks` (whose memory is reused: fresh pages cost more than the copy
/// into them, 10 % of a dragon frame).
pub(super) fn bin_all(chunks: &mut Vec<Chunk>, objects: &[ObjectVertices], grid: &Grid, clip_from_world: Mat4) {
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
    chunks.resize_with(work.len(), Chunk::default);
    thread_local! {
        /// A worker's unbinned records, kept from chunk to chunk (and frame
        /// to frame), so that they stay in cache.
        static UNBINNED: std::cell::RefCell<Unbinned> = const {
            std::cell::RefCell::new(Unbinned { raster: Vec::new(), keys: Vec::new() })
        };
    }
    chunks.par_iter_mut().zip(work).for_each(|(chunk, (o, range))| {
        let frame = FrameBinning { objects, grid, clip_from_world, stream };
        UNBINNED.with_borrow_mut(|unbinned| set_up_chunk(chunk, unbinned, &frame, o, range))
    });
}

/// A chunk's set-up triangles in draw order, before binning.
pub(super) struct Unbinned {
    raster: Vec<RasterTriangle>,
    keys: Vec<ShadingKey>,
}

impl Unbinned {
    #[inline(always)]
    fn push(&mut self, raster: RasterTriangle, key: ShadingKey) {
        self.raster.push(raster);
        self.keys.push(key);
    }

    fn clear(&mut self) {
        self.raster.clear();
        self.keys.clear();
    }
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

kernel! {
    /// Sets up and bins one chunk: the triangles `range` of object `o`.
    fn set_up_chunk(
        chunk: &mut Chunk,
        unbinned: &mut Unbinned,
        frame: &FrameBinning,
        o: usize,
        range: std::ops::Range<usize>,
    ) {
        set_up_chunk_body(chunk, unbinned, frame, o, range)
    }
}

#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn set_up_chunk_body(
    chunk: &mut Chunk,
    unbinned: &mut Unbinned,
    frame: &FrameBinning,
    o: usize,
    range: std::ops::Range<usize>,
) {
    let FrameBinning { objects, grid, clip_from_world, stream } = *frame;
    let obj = &objects[o];
    let g = obj.geometry;
    let perspective = g.interpolation == Interpolation::Perspective;
    chunk.object = o;
    chunk.big.clear();
    chunk.pieces.clear();
    unbinned.clear();
    let mut corners = setup8::Corners::default();
    let mut inv_w = [[1f32; 3]; LANES];
    let mut group = range.start;
    while group < range.end {
        let count = (range.end - group).min(LANES);
        // The vertices of the group after next, asked for now: the mesh's
        // vertex order only roughly follows its triangle order.
        for t in (group + 2 * LANES..range.end).take(LANES) {
            for v in g.triangles[t] {
                prefetch(&obj.window[v as usize]);
            }
        }
        for i in 0..LANES {
            let t = group + i.min(count - 1);
            let tri = g.triangles[t];
            let v = [obj.window[tri[0] as usize], obj.window[tri[1] as usize], obj.window[tri[2] as usize]];
            for (k, v) in v.iter().enumerate() {
                corners.x[k][i] = v.win.x;
                corners.y[k][i] = v.win.y;
                corners.z[k][i] = v.win.z;
                inv_w[i][k] = if perspective { v.win.inv_w } else { 1.0 };
            }
            corners.valid[i] = i < count && (v[0].outside | v[1].outside | v[2].outside) == 0;
        }
        let set = setup8::set_up(&corners, grid.width, grid.height, g.cull);
        for i in 0..count {
            let t = group + i;
            match set.outcome(i) {
                Outcome::Dropped => {}
                Outcome::Kept => {
                    let key = ShadingKey::new(g.triangles[t], g.triangle_materials[t], set.front(i), inv_w[i]);
                    unbinned.push(set.raster(i), key);
                }
                Outcome::Scalar => set_up_one(chunk, unbinned, obj, t, grid, clip_from_world),
            }
        }
        group += count;
    }
    chunk.bin_into_tiles(unbinned, grid, stream);
}

/// The scalar setup of triangle `t`: a large one, or one that needs
/// clipping (crossing the near or far plane or the guard band), clipped
/// exactly as the reference path clips it.
#[inline(never)]
fn set_up_one(
    chunk: &mut Chunk,
    unbinned: &mut Unbinned,
    obj: &ObjectVertices,
    t: usize,
    grid: &Grid,
    clip_from_world: Mat4,
) {
    let g = obj.geometry;
    let perspective = g.interpolation == Interpolation::Perspective;
    let (w, h) = (grid.width, grid.height);
    let tri = g.triangles[t];
    let material = g.triangle_materials[t];
    let v = tri.map(|i| obj.window[i as usize]);
    let outside = [v[0].outside, v[1].outside, v[2].outside];
    if outside[0] & outside[1] & outside[2] != 0 {
        return;
    }
    if outside[0] | outside[1] | outside[2] == 0 {
        let win = [v[0].win, v[1].win, v[2].win];
        let Some(f) = Footprint::new(&win, w, h) else { return };
        if g.cull.culls(f.front) || !f.may_cover_a_centre() {
            return;
        }
        let s = setup_footprint(&f, win, [Vec3::X, Vec3::Y, Vec3::Z], perspective);
        let inv_w = if perspective { win.map(|v| v.inv_w) } else { [1.0; 3] };
        let front = s.front;
        chunk.push(unbinned, s, ShadingKey::new(tri, material, front, inv_w));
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
        let mut key = ShadingKey::new(tri, material, s.front, inv_w);
        key.piece = chunk.pieces.len() as u32;
        chunk.pieces.push(piece.map(|c| c.bary));
        chunk.push(unbinned, s, key);
    });
}
