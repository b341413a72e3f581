//! Rasterizing one tile into its visibility buffer.

use super::TILE;
use super::bin::{Chunk, Grid, TileRect};
use crate::pipeline::setup::{Edge, SetupTriangle, Weights};

/// No triangle covers the sample.
pub(super) const NONE: u32 = u32::MAX;

/// A triangle that won a sample of the tile: what shading needs of its
/// setup, and where its record is in the tile's bins.
#[derive(Clone, Copy, Debug)]
pub(super) struct Drawn {
    pub edges: [Edge; 3],
    pub weights: Weights,
    pub front: bool,
    pub chunk: u32,
    pub position: u32,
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
        Scratch { depth: vec![1.0; TILE * TILE], visible: vec![NONE; TILE * TILE], drawn: Vec::new() }
    }
}

/// Rasterizes the tile's triangles, in draw order, with a less-than depth
/// test: afterwards `visible` names each sample's front-most triangle (the
/// first drawn, on a tie), exactly as drawing them in order would leave it.
pub(super) fn rasterize(scratch: &mut Scratch, chunks: &[Chunk], grid: &Grid, t: TileRect) {
    scratch.depth.fill(1.0);
    scratch.visible.fill(NONE);
    scratch.drawn.clear();
    for (c, chunk) in chunks.iter().enumerate() {
        for (position, record) in chunk.bins[t.index].iter().enumerate() {
            let Some((_, setup)) = chunk.setup(record, grid) else { continue };
            let id = scratch.drawn.len() as u32;
            if rasterize_triangle(scratch, &setup, t, id) {
                scratch.drawn.push(Drawn {
                    edges: setup.edges,
                    weights: setup.weights,
                    front: setup.front,
                    chunk: c as u32,
                    position: position as u32,
                });
            }
        }
    }
}

/// Depth-tests the triangle's covered samples in the tile; returns whether
/// it won any. Branch-free per sample: with triangles of a few pixels,
/// coverage is a coin toss that no branch predictor gets right.
#[inline(always)]
fn rasterize_triangle(scratch: &mut Scratch, s: &SetupTriangle, t: TileRect, id: u32) -> bool {
    let (x0, x1) = (s.x0.max(t.x0), s.x1.min(t.x1 - 1));
    let (y0, y1) = (s.y0.max(t.y0), s.y1.min(t.y1 - 1));
    let [b0, b1, b2] = s.edges.map(|e| e.bias as f64);
    let steps = s.edges.map(|e| e.step_x as f64);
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
        // Exact: edge functions are integers below 2^53.
        let mut e = s.edges.map(|edge| edge.at(a, y) as f64);
        let first = (y - t.y0) as usize * TILE + (a - t.x0) as usize;
        let last = first + (b - a) as usize;
        let depth = &mut scratch.depth[first..=last];
        let visible = &mut scratch.visible[first..=last];
        for (d, v) in depth.iter_mut().zip(visible.iter_mut()) {
            let covered = (e[0] >= b0) & (e[1] >= b1) & (e[2] >= b2);
            let z = s.depth_f64(e);
            let pass = covered & (z < *d);
            *d = if pass { z } else { *d };
            *v = if pass { id } else { *v };
            won |= pass;
            for k in 0..3 {
                e[k] += steps[k];
            }
        }
    }
    won
}
