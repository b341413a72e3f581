//! Setup and binning: which triangles each tile must rasterize.

use super::{ObjectVertices, TILE};
use crate::pipeline::clip::clip_triangle;
use crate::pipeline::setup::{Footprint, SetupTriangle, WinVertex, setup, setup_window};
use crate::scene::{Cull, Interpolation};
use glam::{Mat4, Vec3};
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
        Grid { width, height, tiles_x: (width as usize).div_ceil(TILE), tiles_y: (height as usize).div_ceil(TILE) }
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

/// A triangle in a tile's bin: its window vertices, copied out of the
/// vertex table, and what shading needs of it, so that rasterizing and
/// shading a tile read its bin in order instead of gathering from all over
/// the mesh.
#[derive(Clone, Copy, Debug)]
pub(super) struct Record {
    /// Unused for a clipped piece.
    pub win: [WinVertex; 3],
    /// The triangle's index in its object, with [`PIECE`] set for a clipped
    /// piece: then the rest is an index into the chunk's pieces.
    pub triangle: u32,
    pub vertices: [u32; 3],
    pub material: u32,
}

/// A clipped piece of a triangle, set up.
pub(super) struct Piece {
    pub triangle: u32,
    pub setup: SetupTriangle,
}

/// The binned triangles of one contiguous run of one object's triangles.
pub(super) struct Chunk {
    pub object: usize,
    pub perspective: bool,
    /// Per tile, in draw order, the triangles whose bounds touch it.
    pub bins: Vec<Vec<Record>>,
    pub pieces: Vec<Piece>,
}

impl Chunk {
    /// The set-up triangle of a record, and its triangle index.
    #[inline(always)]
    pub fn setup(&self, r: &Record, grid: &Grid) -> Option<(u32, SetupTriangle)> {
        if r.triangle & PIECE != 0 {
            let piece = &self.pieces[(r.triangle & !PIECE) as usize];
            return Some((piece.triangle, piece.setup));
        }
        let s = setup_window(r.win, [Vec3::X, Vec3::Y, Vec3::Z], grid.width, grid.height, self.perspective)?;
        Some((r.triangle, s))
    }
}

fn culled(cull: Cull, front: bool) -> bool {
    match cull {
        Cull::None => false,
        Cull::Back => !front,
        Cull::Front => front,
    }
}

/// Appends `entry` to the bins of the tiles that the footprint touches.
#[inline(always)]
fn bin_into(bins: &mut [Vec<Record>], grid: &Grid, f: &Footprint, entry: Record) {
    let (tx0, tx1) = (f.x0 as usize / TILE, f.x1 as usize / TILE);
    let (ty0, ty1) = (f.y0 as usize / TILE, f.y1 as usize / TILE);
    for ty in ty0..=ty1 {
        for tx in tx0..=tx1 {
            bins[ty * grid.tiles_x + tx].push(entry);
        }
    }
}

/// Sets up and bins every triangle of every object, in draw order.
pub(super) fn bin_all(objects: &[ObjectVertices], grid: &Grid, clip_from_world: Mat4) -> Vec<Chunk> {
    let mut work = Vec::new();
    for (o, obj) in objects.iter().enumerate() {
        let n = obj.geometry.triangles.len();
        work.extend((0..n.div_ceil(CHUNK)).map(|c| (o, c * CHUNK..((c + 1) * CHUNK).min(n))));
    }
    work.into_par_iter()
        .map(|(o, range)| {
            let obj = &objects[o];
            let g = obj.geometry;
            let perspective = g.interpolation == Interpolation::Perspective;
            let mut chunk = Chunk {
                object: o,
                perspective,
                bins: vec![Vec::new(); grid.tiles_x * grid.tiles_y],
                pieces: Vec::new(),
            };
            for t in range {
                let tri = g.triangles[t];
                let v = tri.map(|i| obj.window[i as usize]);
                let outside = [v[0].outside, v[1].outside, v[2].outside];
                if outside[0] & outside[1] & outside[2] != 0 {
                    continue;
                }
                if outside[0] | outside[1] | outside[2] == 0 {
                    let win = [v[0].win, v[1].win, v[2].win];
                    let Some(f) = Footprint::new(&win, grid.width, grid.height) else { continue };
                    if !culled(g.cull, f.front) && f.may_cover_a_centre() {
                        let record =
                            Record { win, triangle: t as u32, vertices: tri, material: g.triangle_materials[t] };
                        bin_into(&mut chunk.bins, grid, &f, record);
                    }
                    continue;
                }
                // The rare triangle that crosses the near or far plane or the
                // guard band: clipped exactly as the reference path clips it.
                let clip = tri.map(|i| clip_from_world * g.positions[i as usize].extend(1.0));
                clip_triangle(clip, !perspective, (grid.width, grid.height), |piece| {
                    let win = piece.map(|c| WinVertex::new(c.clip, grid.width, grid.height));
                    let Some(f) = Footprint::new(&win, grid.width, grid.height) else { return };
                    let Some(s) = setup(piece, grid.width, grid.height, perspective) else { return };
                    if !culled(g.cull, f.front) && f.may_cover_a_centre() {
                        let record = Record {
                            win,
                            triangle: PIECE | chunk.pieces.len() as u32,
                            vertices: tri,
                            material: g.triangle_materials[t],
                        };
                        bin_into(&mut chunk.bins, grid, &f, record);
                        chunk.pieces.push(Piece { triangle: t as u32, setup: s });
                    }
                });
            }
            chunk
        })
        .collect()
}
