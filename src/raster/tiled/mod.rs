//! The fast rasterizer: tiled, multithreaded, with deferred shading.
//!
//! 1. **Vertex stage**, once per vertex, in parallel: window coordinates
//!    and clip outcodes; Gouraud colors, thirty-two vertices at a time.
//! 2. **Setup and binning** (`bin`), in parallel over fixed chunks of
//!    triangles: cull, drop triangles that cover no pixel centre, clip the
//!    few that need it, and append each survivor to the bins of the 64×64
//!    tiles its bounds touch. Chunks are fixed, not per thread, so the bins
//!    are the same whatever the thread count.
//! 3. **Rasterization** (`tile`), in parallel over bands of tiles, each
//!    tile owned by one worker: the tile's triangles, in draw order, update
//!    a tile-local depth buffer and a visibility buffer that records which
//!    triangle won each sample. Coverage, depth and barycentrics come from
//!    the same [`SetupTriangle`](crate::pipeline::setup::SetupTriangle)
//!    methods as the reference rasterizer, so the two agree exactly.
//! 4. **Shading** (`shade`), per tile, once per visible sample, the
//!    lighting equation on 32 or 64 samples at a time, into a tile buffer
//!    streamed out to the framebuffer. A triangle whose material reads
//!    textures is shaded apart, one sample at a time, by the reference's
//!    own fragment shader, at the barycentric coordinates of the sample and
//!    its 2×2 quad rebuilt from the triangle's weight planes.
//!
//! Why deferred: the workloads this is built for are setup-bound (a few
//! fragments per triangle, the file's face order running back to front), so
//! shading at rasterization time would light each pixel about twice.

mod bin;
mod setup8;
mod shade;
mod slabs;
mod tile;
mod triangle;

use crate::framebuffer::{Encoder, Framebuffer, Image};
use crate::lighting::{Color, Environment};
use crate::pipeline::geometry::ObjectGeometry;
use crate::pipeline::setup::WinVertex;
use crate::pipeline::shader::Rays;
use crate::pipeline::vertex;
use crate::scene::Shading;
use glam::Mat4;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Tile side in samples.
pub const TILE: usize = 64;

/// Memory the fast path keeps between frames drawn into one framebuffer
/// (the vertex stage's output and the bins: fresh pages cost more than
/// the work written into them), and how long the last frame's stages took.
#[derive(Default)]
pub struct Workspace {
    chunks: Vec<bin::Chunk>,
    /// Where the chunks' bins take their memory.
    slabs: std::sync::Arc<slabs::SlabPool>,
    /// Per object, the vertex stage's output buffers.
    vertices: Vec<VertexBuffers>,
}

/// The last frame's stages. Rasterization and shading run per tile on all
/// workers: their figures are summed over the workers (processor time),
/// the others are wall time.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stages {
    pub vertex: Duration,
    pub setup_and_binning: Duration,
    pub rasterization: Duration,
    pub shading: Duration,
}

/// One object's vertex-stage output buffers, kept between frames.
type VertexBuffers = (Vec<WinVertex>, Vec<u8>, Vec<[Color; 2]>);

/// One object's output of the vertex stage.
pub(crate) struct ObjectVertices<'a> {
    pub geometry: &'a ObjectGeometry,
    /// Window positions ([`vertex::NO_POSITION`] for a vertex outside some
    /// clip plane) and clip outcodes.
    pub window: Vec<WinVertex>,
    pub outcodes: Vec<u8>,
    /// Gouraud only: each vertex lit with its normal and its negation.
    pub colors: Vec<[Color; 2]>,
    /// Whether the shading interpolates the geometry's vertex colors (an
    /// object that takes them, not Gouraud-shaded: Gouraud's were lit with
    /// them in the vertex stage).
    pub colored: bool,
    /// Whether some material of the object has a texture that it reads
    /// (the object has texture coordinates): its triangles of such a
    /// material are shaded by the reference's fragment shaders.
    pub textured: bool,
    /// The object's first triangle in the frame's count of triangles
    /// ([`Aux::id`](crate::framebuffer::Aux::id)).
    pub first_triangle: u32,
}

/// Draws every object into `fb`, writing every sample (the ones no
/// triangle covers get the background and depth 1), so `fb` need not be
/// cleared. `workspace` keeps the bins and vertex buffers for the next
/// frame. Returns the stages' times.
pub fn draw(scene: &SceneRef, workspace: &mut Workspace, fb: &mut Framebuffer) -> Stages {
    let (w, h) = (fb.width, fb.height);
    let band_samples = TILE * w as usize;
    let bands = fb.color.chunks_mut(band_samples).zip(fb.depth.chunks_mut(band_samples));
    let mut out: Vec<shade::Out> = bands.map(|(color, depth)| shade::Out::Planes { color, depth, aux: None }).collect();
    if let Some(aux) = &mut fb.aux {
        let planes = aux.depth.chunks_mut(band_samples).zip(aux.normal.chunks_mut(band_samples));
        for (o, ((depth, normal), id)) in out.iter_mut().zip(planes.zip(aux.id.chunks_mut(band_samples))) {
            if let shade::Out::Planes { aux, .. } = o {
                *aux = Some(shade::AuxBand { depth, normal, id });
            }
        }
    }
    draw_bands(scene, (w, h), workspace, out.into_par_iter())
}

/// Draws every object straight into `image` (one sample per pixel, every
/// pixel written): each tile encodes its colors as the framebuffer's
/// resolve would ([`Framebuffer::resolve`] with one sample, byte for byte),
/// so a one-frame render needs no f32 framebuffer, no depth plane written
/// out, and no resolve pass. Returns the stages' times.
pub fn draw_image(scene: &SceneRef, image: &mut Image, encoder: Encoder) -> Stages {
    let (w, h) = (image.width, image.height);
    let mut workspace = Workspace::default();
    let out = image.rgb.par_chunks_mut(TILE * w as usize * 3).map(|rgb| shade::Out::Bytes { rgb, encoder });
    draw_bands(scene, (w, h), &mut workspace, out)
}

/// What a frame draws: the objects in world space, the lights, the camera's
/// clip transform, and the background of the samples no triangle covers.
#[derive(Clone, Copy)]
pub struct SceneRef<'a> {
    pub objects: &'a [ObjectGeometry],
    pub env: &'a Environment,
    pub clip_from_world: Mat4,
    pub background: Color,
    /// The rays through the sample centres (for the extra outputs' depth).
    pub rays: Rays,
}

/// The stages of a frame into `out`, one band of tile rows per item.
fn draw_bands<'o>(
    scene: &SceneRef,
    (w, h): (u32, u32),
    workspace: &mut Workspace,
    out: impl IndexedParallelIterator<Item = shade::Out<'o>>,
) -> Stages {
    let SceneRef { objects, env, clip_from_world, background, ref rays } = *scene;
    let start = Instant::now();
    let mut buffers = std::mem::take(&mut workspace.vertices);
    buffers.resize_with(objects.len(), Default::default);
    let mut first_triangle = 0u32;
    let vertices: Vec<ObjectVertices> = objects
        .iter()
        .zip(buffers.drain(..))
        .map(|(g, (mut window, mut outcodes, mut colors))| {
            let first = first_triangle;
            // Within u32 where there are extra outputs: their target is
            // refused beyond it.
            first_triangle = first_triangle.wrapping_add(g.triangles.len() as u32);
            vertex::window_vertices(g, clip_from_world, w, h, &mut window, &mut outcodes);
            if g.shading == Shading::Gouraud {
                vertex::gouraud_colors_wide(g, env, &mut colors);
            } else {
                colors.clear();
            }
            let colored = !g.colors.is_empty() && g.shading != Shading::Gouraud;
            let textured = !g.uvs.is_empty() && g.materials.iter().any(|m| !m.maps.is_empty());
            ObjectVertices { geometry: g, window, outcodes, colors, colored, textured, first_triangle: first }
        })
        .collect();
    let vertex = start.elapsed();
    let grid = bin::Grid::new(w, h);
    let mut chunks = std::mem::take(&mut workspace.chunks);
    bin::bin_all(&mut chunks, &workspace.slabs, &vertices, &grid, clip_from_world);
    let setup_and_binning = start.elapsed() - vertex;
    let (raster_ns, shade_ns) = (AtomicU64::new(0), AtomicU64::new(0));
    let any_colored = vertices.iter().any(|v| v.colored);
    let any_textured = vertices.iter().any(|v| v.textured);
    out.enumerate().for_each_init(
        || (tile::Scratch::default(), shade::ShadeScratch::default()),
        |(scratch, shade_scratch), (band, mut out)| {
            for tx in 0..grid.tiles_x {
                let t = grid.tile(tx, band);
                let t0 = Instant::now();
                tile::rasterize(scratch, &chunks, t);
                let t1 = Instant::now();
                let job = shade::TileJob {
                    scratch,
                    chunks: &chunks,
                    objects: &vertices,
                    env,
                    grid: &grid,
                    background,
                    tile: t,
                    any_colored,
                    any_textured,
                    rays,
                };
                shade::shade_tile(&job, shade_scratch, &mut out);
                raster_ns.fetch_add((t1 - t0).as_nanos() as u64, Ordering::Relaxed);
                shade_ns.fetch_add(t1.elapsed().as_nanos() as u64, Ordering::Relaxed);
            }
        },
    );
    workspace.chunks = chunks;
    workspace.vertices = vertices.into_iter().map(|v| (v.window, v.outcodes, v.colors)).collect();
    Stages {
        vertex,
        setup_and_binning,
        rasterization: Duration::from_nanos(raster_ns.into_inner()),
        shading: Duration::from_nanos(shade_ns.into_inner()),
    }
}
