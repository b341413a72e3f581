//! The fast path's triangle records, written once at setup and copied into
//! the bins of the tiles a triangle touches: what rasterization reads (one
//! cache line), and what shading reads for the triangles that win a sample,
//! in a parallel array. Binned, both passes read a tile's triangles in
//! order, from memory laid out in that order; apart, rasterization streams
//! only the half it needs.

use crate::pipeline::setup::{DepthPlane, ONE, SetupTriangle};

/// Largest extent, in fixed-point units, of a triangle rasterized with i32
/// edge functions: within such a triangle's bounds every edge function
/// relative to the bounds' corner is below `2 · 2^14 · 2^14 = 2^29`.
pub(super) const SMALL_EXTENT: i64 = 1 << 14;

/// No index ([`ShadingTriangle::piece`]).
pub(super) const NO_INDEX: u32 = u32::MAX;

/// What rasterizing a triangle reads: one cache line.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(super) struct RasterTriangle {
    /// Inclusive pixel bounds, clipped to the viewport.
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    /// Each edge function minus its bias at the centre of pixel (x0, y0),
    /// so that a centre is covered where all three are `>= 0`, and the edge
    /// functions' steps per column and per row: for a triangle small
    /// enough for i32 edge functions. For a larger one (see
    /// [`RasterTriangle::is_big`]) the steps are zero and `e[0]` is the
    /// index of its full setup in the chunk's `big` list.
    pub e: [i32; 3],
    pub step_x: [i32; 3],
    pub step_y: [i32; 3],
    pub depth: DepthPlane,
}

impl RasterTriangle {
    /// Too large for i32 edge functions. (A triangle with area has no edge
    /// whose steps are both zero, so zero steps can mark this.)
    #[inline(always)]
    pub fn is_big(&self) -> bool {
        self.step_x[0] == 0 && self.step_y[0] == 0
    }
}

/// A set-up triangle, both records.
#[derive(Clone, Copy, Debug)]
pub(super) struct BinnedTriangle {
    pub raster: RasterTriangle,
    pub shading: ShadingTriangle,
}

/// What shading a triangle's samples reads: one cache line.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(super) struct ShadingTriangle {
    /// The pixel the planes start from.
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
    /// The material's index, with [`FRONT`] set for a counter-clockwise
    /// triangle (so that the record is one cache line).
    material: u32,
    /// Index in the chunk's `pieces` list for a clipped piece, or
    /// [`NO_INDEX`].
    pub piece: u32,
}

/// [`ShadingTriangle`]'s bit for a front face.
const FRONT: u32 = 1 << 31;

const _: () = assert!(size_of::<RasterTriangle>() == 64 && size_of::<ShadingTriangle>() == 64, "cache lines");

impl ShadingTriangle {
    pub fn new(x0: i32, y0: i32, lambda: [[f32; 3]; 3], vertices: [u32; 3], material: u32, front: bool) -> Self {
        debug_assert!(material < FRONT, "material indices are below 2^31");
        let material = material | if front { FRONT } else { 0 };
        ShadingTriangle { x0, y0, lambda, vertices, material, piece: NO_INDEX }
    }

    #[inline(always)]
    pub fn material(&self) -> u32 {
        self.material & !FRONT
    }

    #[inline(always)]
    pub fn front(&self) -> bool {
        self.material & FRONT != 0
    }
}

/// The record of a set-up triangle (or clipped piece), whose full setup, if
/// it is big, will be at `big` in the chunk's list. `inv_w` is per corner in the order given to
/// setup (1 for screen-linear interpolation).
#[inline(always)]
pub(super) fn records(
    s: &SetupTriangle,
    inv_w: [f32; 3],
    vertices: [u32; 3],
    material: u32,
    big: u32,
) -> BinnedTriangle {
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
    };
    // Setup ordered the corners counter-clockwise (swapping 1 and 2 of a
    // front face); the weights go back to the given order.
    let order = if s.front { [0, 2, 1] } else { [0, 1, 2] };
    let inv_area = 1.0 / s.area as f64;
    let lambda = [0, 1, 2].map(|j| {
        let (k, w) = (order[j], f64::from(inv_w[j]) * inv_area);
        [(at[k] as f64 * w) as f32, (s.edges[k].step_x as f64 * w) as f32, (s.edges[k].step_y as f64 * w) as f32]
    });
    let shading = ShadingTriangle::new(x0 as i32, y0 as i32, lambda, vertices, material, s.front);
    BinnedTriangle { raster, shading }
}
