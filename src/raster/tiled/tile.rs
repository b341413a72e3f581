//! Rasterizing one tile into its visibility buffer.

use super::bin::{Chunk, Grid, PIECE, TileRect, setup_unclipped};
use super::{ObjectVertices, TILE};
use crate::pipeline::setup::SetupTriangle;

/// No triangle covers the sample.
pub(super) const NONE: u32 = u32::MAX;

/// A triangle drawn in the tile: what shading needs to know about it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Drawn {
    pub object: u32,
    pub triangle: u32,
    pub setup: SetupTriangle,
}

/// A worker's tile-local buffers, reused from tile to tile.
pub(super) struct Scratch {
    pub depth: Vec<f32>,
    /// Per sample: index into `drawn` of the triangle that won it, or NONE.
    pub visible: Vec<u32>,
    pub drawn: Vec<Drawn>,
}

impl Default for Scratch {
    fn default() -> Self {
        Scratch {
            depth: vec![1.0; TILE * TILE],
            visible: vec![NONE; TILE * TILE],
            drawn: Vec::new(),
        }
    }
}

/// Rasterizes the tile's triangles, in draw order, with a less-than depth
/// test: afterwards `visible` names each sample's front-most triangle (the
/// first drawn, on a tie), exactly as drawing them in order would leave it.
pub(super) fn rasterize(
    scratch: &mut Scratch,
    chunks: &[Chunk],
    objects: &[ObjectVertices],
    grid: &Grid,
    t: TileRect,
) {
    scratch.depth.fill(1.0);
    scratch.visible.fill(NONE);
    scratch.drawn.clear();
    for chunk in chunks {
        let bin = &chunk.bins[t.index];
        if bin.is_empty() {
            continue;
        }
        let obj = &objects[chunk.object];
        for &entry in bin {
            let (triangle, setup) = if entry & PIECE != 0 {
                let piece = &chunk.pieces[(entry & !PIECE) as usize];
                (piece.triangle, piece.setup)
            } else {
                let Some(s) = setup_unclipped(obj, entry as usize, grid) else {
                    continue;
                };
                (entry, s)
            };
            let id = scratch.drawn.len() as u32;
            if rasterize_triangle(scratch, &setup, t, id) {
                scratch.drawn.push(Drawn {
                    object: chunk.object as u32,
                    triangle,
                    setup,
                });
            }
        }
    }
}

/// Depth-tests the triangle's covered samples in the tile; returns whether
/// it won any.
#[inline]
fn rasterize_triangle(scratch: &mut Scratch, s: &SetupTriangle, t: TileRect, id: u32) -> bool {
    let (x0, x1) = (s.x0.max(t.x0), s.x1.min(t.x1 - 1));
    let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
    let mut won = false;
    for y in y0..=y1 {
        // Narrow rows test each centre; wide rows solve for the span. Both
        // are the coverage rule of SetupTriangle.
        let (a, b) = if x1 - x0 < 8 {
            (x0, x1)
        } else {
            let (a, b) = s.span(y);
            (a.max(x0), b.min(x1))
        };
        if a > b {
            continue;
        }
        let mut e = s.edges.map(|edge| edge.at(a, y));
        let row = (y - t.y0) as usize * TILE;
        for x in a..=b {
            if e[0] >= s.edges[0].bias && e[1] >= s.edges[1].bias && e[2] >= s.edges[2].bias {
                let i = row + (x - t.x0) as usize;
                let z = s.depth(e);
                if z < scratch.depth[i] {
                    scratch.depth[i] = z;
                    scratch.visible[i] = id;
                    won = true;
                }
            }
            for (v, edge) in e.iter_mut().zip(&s.edges) {
                *v += edge.step_x;
            }
        }
    }
    won
}
