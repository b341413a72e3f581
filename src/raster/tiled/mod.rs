//! The fast rasterizer: tiled, multithreaded, with deferred shading.
//!
//! 1. **Vertex stage**, once per vertex, in parallel: window coordinates
//!    and clip outcodes; Gouraud colors on eight lanes.
//! 2. **Setup and binning** ([`bin`]), in parallel over fixed chunks of
//!    triangles: cull, drop triangles that cover no pixel centre, clip the
//!    few that need it, and append each survivor to the bins of the 64×64
//!    tiles its bounds touch. Chunks are fixed, not per thread, so the bins
//!    are the same whatever the thread count.
//! 3. **Rasterization** ([`tile`]), in parallel over bands of tiles, each
//!    tile owned by one worker: the tile's triangles, in draw order, update
//!    a tile-local depth buffer and a visibility buffer that records which
//!    triangle won each sample. Coverage, depth and barycentrics come from
//!    the same [`SetupTriangle`](crate::pipeline::setup::SetupTriangle)
//!    methods as the reference rasterizer, so the two agree exactly.
//! 4. **Shading** ([`shade`]), per tile, once per visible sample, the
//!    lighting equation on eight samples at a time.
//!
//! Why deferred: the workloads this is built for are setup-bound (a few
//! fragments per triangle, the file's face order running back to front), so
//! shading at rasterization time would light each pixel about twice.

mod bin;
mod setup8;
mod shade;
mod tile;
mod triangle;

use crate::framebuffer::Framebuffer;
use crate::lighting::{Color, Environment};
use crate::pipeline::geometry::ObjectGeometry;
use crate::pipeline::vertex::{self, WindowVertex};
use crate::scene::Shading;
use glam::Mat4;
use rayon::prelude::*;

/// Tile side in samples.
pub const TILE: usize = 64;

/// Memory the fast path keeps between frames drawn into one framebuffer:
/// the bins.
#[derive(Default)]
pub struct Workspace {
    chunks: Vec<bin::Chunk>,
}

/// One object's output of the vertex stage.
pub(crate) struct ObjectVertices<'a> {
    pub geometry: &'a ObjectGeometry,
    pub window: Vec<WindowVertex>,
    /// Gouraud only: each vertex lit with its normal and its negation.
    pub colors: Vec<[Color; 2]>,
}

/// Draws every object into `fb`, writing every sample (the ones no
/// triangle covers get `background` and depth 1), so `fb` need not be
/// cleared.
pub fn draw(
    objects: &[ObjectGeometry],
    env: &Environment,
    clip_from_world: Mat4,
    background: Color,
    fb: &mut Framebuffer,
) {
    let (w, h) = (fb.width, fb.height);
    let vertices: Vec<ObjectVertices> = objects
        .iter()
        .map(|g| {
            let window = vertex::window_vertices(g, clip_from_world, w, h);
            let colors = if g.shading == Shading::Gouraud { vertex::gouraud_colors_x8(g, env) } else { vec![] };
            ObjectVertices { geometry: g, window, colors }
        })
        .collect();
    let grid = bin::Grid::new(w, h);
    let mut chunks = std::mem::take(&mut fb.workspace.0.chunks);
    bin::bin_all(&mut chunks, &vertices, &grid, clip_from_world);
    let band_samples = TILE * w as usize;
    fb.color.par_chunks_mut(band_samples).zip(fb.depth.par_chunks_mut(band_samples)).enumerate().for_each_init(
        || (tile::Scratch::default(), Vec::new()),
        |(scratch, resolved), (band, (color, depth))| {
            for tx in 0..grid.tiles_x {
                let t = grid.tile(tx, band);
                tile::rasterize(scratch, &chunks, t);
                let job = shade::TileJob {
                    scratch,
                    chunks: &chunks,
                    objects: &vertices,
                    env,
                    grid: &grid,
                    background,
                    tile: t,
                };
                shade::shade_tile(&job, resolved, color, depth);
            }
        },
    );
    fb.workspace.0.chunks = chunks;
}
