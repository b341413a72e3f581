//! Setup and binning: which triangles each tile must rasterize.

use super::{ObjectVertices, TILE};
use crate::pipeline::clip::clip_triangle;
use crate::pipeline::setup::{SetupTriangle, setup, setup_window};
use crate::scene::{Cull, Interpolation};
use glam::Vec3;
use rayon::prelude::*;

/// Triangles per chunk of setup work. Fixed, so that binning (and so the
/// image) does not depend on the number of threads.
const CHUNK: usize = 16 * 1024;

/// A bin entry with this bit set names a clipped piece of the chunk.
pub(super) const PIECE: u32 = 1 << 31;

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
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
}

impl Grid {
    pub fn new(width: u32, height: u32) -> Grid {
        Grid {
            width,
            height,
            tiles_x: (width as usize).div_ceil(TILE),
            tiles_y: (height as usize).div_ceil(TILE),
        }
    }

    pub fn tile(&self, tx: usize, ty: usize) -> TileRect {
        let (x0, y0) = ((tx * TILE) as i64, (ty * TILE) as i64);
        TileRect {
            index: ty * self.tiles_x + tx,
            x0,
            y0,
            x1: (x0 + TILE as i64).min(i64::from(self.width)),
            y1: (y0 + TILE as i64).min(i64::from(self.height)),
        }
    }
}

/// A clipped piece of a triangle, set up.
pub(super) struct Piece {
    pub triangle: u32,
    pub setup: SetupTriangle,
}

/// The binned triangles of one contiguous run of one object's triangles.
pub(super) struct Chunk {
    pub object: usize,
    /// Per tile, in draw order: a triangle index of the object, or
    /// `PIECE | index` into `pieces`.
    pub bins: Vec<Vec<u32>>,
    pub pieces: Vec<Piece>,
}

/// The triangle `t` of `o`, set up, if it needs no clipping.
#[inline]
pub(super) fn setup_unclipped(o: &ObjectVertices, t: usize, grid: &Grid) -> Option<SetupTriangle> {
    let tri = o.geometry.triangles[t];
    let v = tri.map(|i| o.window[i as usize].win);
    let perspective = o.geometry.interpolation == Interpolation::Perspective;
    setup_window(
        v,
        [Vec3::X, Vec3::Y, Vec3::Z],
        grid.width,
        grid.height,
        perspective,
    )
}

fn culled(cull: Cull, front: bool) -> bool {
    match cull {
        Cull::None => false,
        Cull::Back => !front,
        Cull::Front => front,
    }
}

/// Whether a set-up triangle covers any pixel centre: its bounds may hold
/// centres that it misses, which for small triangles is cheap to check.
fn covers_a_centre(s: &SetupTriangle) -> bool {
    if (s.x1 - s.x0 + 1) * (s.y1 - s.y0 + 1) > 4 {
        return true;
    }
    (s.y0..=s.y1).any(|y| (s.x0..=s.x1).any(|x| s.covers(x, y)))
}

fn bin_into(bins: &mut [Vec<u32>], grid: &Grid, s: &SetupTriangle, entry: u32) {
    let (tx0, tx1) = (s.x0 as usize / TILE, s.x1 as usize / TILE);
    let (ty0, ty1) = (s.y0 as usize / TILE, s.y1 as usize / TILE);
    for ty in ty0..=ty1 {
        for tx in tx0..=tx1 {
            bins[ty * grid.tiles_x + tx].push(entry);
        }
    }
}

/// Sets up and bins every triangle of every object, in draw order.
pub(super) fn bin_all(objects: &[ObjectVertices], grid: &Grid) -> Vec<Chunk> {
    let mut work = Vec::new();
    for (o, obj) in objects.iter().enumerate() {
        let n = obj.geometry.triangles.len();
        work.extend((0..n.div_ceil(CHUNK)).map(|c| (o, c * CHUNK..((c + 1) * CHUNK).min(n))));
    }
    work.into_par_iter()
        .map(|(o, range)| {
            let obj = &objects[o];
            let g = obj.geometry;
            let mut chunk = Chunk {
                object: o,
                bins: vec![Vec::new(); grid.tiles_x * grid.tiles_y],
                pieces: Vec::new(),
            };
            for t in range {
                let tri = g.triangles[t];
                let outside = tri.map(|i| obj.window[i as usize].outside);
                if outside[0] & outside[1] & outside[2] != 0 {
                    continue;
                }
                if outside[0] | outside[1] | outside[2] == 0 {
                    let Some(s) = setup_unclipped(obj, t, grid) else {
                        continue;
                    };
                    if !culled(g.cull, s.front) && covers_a_centre(&s) {
                        bin_into(&mut chunk.bins, grid, &s, t as u32);
                    }
                    continue;
                }
                let perspective = g.interpolation == Interpolation::Perspective;
                let v = tri.map(|i| obj.clip[i as usize]);
                clip_triangle(v, !perspective, (grid.width, grid.height), |piece| {
                    let Some(s) = setup(piece, grid.width, grid.height, perspective) else {
                        return;
                    };
                    if !culled(g.cull, s.front) && covers_a_centre(&s) {
                        bin_into(&mut chunk.bins, grid, &s, PIECE | chunk.pieces.len() as u32);
                        chunk.pieces.push(Piece {
                            triangle: t as u32,
                            setup: s,
                        });
                    }
                });
            }
            chunk
        })
        .collect()
}
