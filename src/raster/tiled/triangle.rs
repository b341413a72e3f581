//! The fast path's triangle records, written once at binning: what
//! rasterization reads (copied into each tile's bin) and what shading reads
//! (kept once per triangle, for the triangles that win a sample).

use crate::pipeline::setup::{DepthPlane, ONE, SetupTriangle};

/// Largest extent, in fixed-point units, of a triangle rasterized with i32
/// edge functions: within such a triangle's bounds every edge function
/// relative to the bounds' corner is below `2 · 2^14 · 2^14 = 2^29`.
pub(super) const SMALL_EXTENT: i64 = 1 << 14;

/// [`RasterTriangle::shading`] bit: too large for i32 edge functions; its
/// full setup is in the chunk's `big` list.
pub(super) const BIG: u32 = 1 << 31;

/// No index ([`ShadingTriangle::piece`]).
pub(super) const NO_INDEX: u32 = u32::MAX;

/// What rasterizing a triangle reads.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub(super) struct RasterTriangle {
    /// Inclusive pixel bounds, clipped to the viewport.
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    /// Unless [`BIG`]: each edge function minus its bias at the centre of
    /// pixel (x0, y0), so that a centre is covered where all three are
    /// `>= 0`, and the edge functions' steps per column and per row. For a
    /// [`BIG`] triangle, `e[0]` is the index of its full setup in the
    /// chunk's `big` list.
    pub e: [i32; 3],
    pub step_x: [i32; 3],
    pub step_y: [i32; 3],
    pub depth: DepthPlane,
    /// Index of the triangle's [`ShadingTriangle`] in its chunk, with
    /// [`BIG`] set for a large triangle.
    pub shading: u32,
}

/// What shading a triangle's samples reads.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(super) struct ShadingTriangle {
    /// The pixel (x0, y0) the planes start from.
    pub x0: i32,
    pub y0: i32,
    /// Per vertex of the mesh triangle (in its own order), the plane of its
    /// unnormalized interpolation weight from (x0, y0): `[at (x0, y0), per
    /// column, per row]`. Normalized by their sum they are the barycentric
    /// coordinates (perspective-correct or screen-linear). For a clipped
    /// piece, they weight the piece's corners instead.
    pub lambda: [[f32; 3]; 3],
    /// The mesh triangle's vertices, in its own order.
    pub vertices: [u32; 3],
    pub material: u32,
    pub front: bool,
    /// Index in the chunk's `pieces` list for a clipped piece, or
    /// [`NO_INDEX`].
    pub piece: u32,
}

/// Both records of a set-up triangle (or clipped piece) whose shading
/// record will be at `index` (and, if it is big, whose full setup will be
/// at `big` in the chunk's list). `inv_w` is per corner in the order given to
/// setup (1 for screen-linear interpolation).
#[inline(always)]
pub(super) fn records(
    s: &SetupTriangle,
    inv_w: [f32; 3],
    vertices: [u32; 3],
    material: u32,
    index: u32,
    big: u32,
) -> (RasterTriangle, ShadingTriangle) {
    let (x0, y0) = (s.x0, s.y0);
    // The corners' extent: an edge's step_y is its dx times ONE, its
    // step_x its -dy times ONE.
    let extent = |step: [i64; 3]| step.iter().map(|v| v.abs()).max().unwrap_or(0);
    let small = extent(s.edges.map(|e| e.step_y)) <= SMALL_EXTENT * ONE
        && extent(s.edges.map(|e| e.step_x)) <= SMALL_EXTENT * ONE;
    let at = s.edges.map(|edge| edge.at(x0, y0));
    let raster = RasterTriangle {
        x0: x0 as i32,
        y0: y0 as i32,
        x1: s.x1 as i32,
        y1: s.y1 as i32,
        e: if small { [0, 1, 2].map(|k| (at[k] - s.edges[k].bias) as i32) } else { [big as i32, 0, 0] },
        step_x: if small { s.edges.map(|edge| edge.step_x as i32) } else { [0; 3] },
        step_y: if small { s.edges.map(|edge| edge.step_y as i32) } else { [0; 3] },
        depth: s.depth,
        shading: index | if small { 0 } else { BIG },
    };
    // Setup ordered the corners counter-clockwise (swapping 1 and 2 of a
    // front face); the weights go back to the given order.
    let order = if s.front { [0, 2, 1] } else { [0, 1, 2] };
    let inv_area = 1.0 / s.area as f64;
    let lambda = [0, 1, 2].map(|j| {
        let (k, w) = (order[j], f64::from(inv_w[j]) * inv_area);
        [(at[k] as f64 * w) as f32, (s.edges[k].step_x as f64 * w) as f32, (s.edges[k].step_y as f64 * w) as f32]
    });
    let shading =
        ShadingTriangle { x0: x0 as i32, y0: y0 as i32, lambda, vertices, material, front: s.front, piece: NO_INDEX };
    (raster, shading)
}
