//! The fast path's triangle records, written once at setup and copied into
//! the bins of the tiles a triangle touches: what rasterization reads (one
//! cache line), and, in a parallel array, the little more that shading
//! needs for the triangles that win a sample (half a line): the
//! interpolation weights are rebuilt from the raster record ([`weights`])
//! for the visible triangles only, instead of being written for all of
//! them. Binned, both passes read a tile's triangles in order, from memory
//! laid out in that order.

use super::TILE;
use crate::pipeline::setup::{DepthPlane, ONE, SetupTriangle};
use crate::wide::{LANES, M32x8, Plain};

/// Largest extent, in fixed-point units, of a triangle rasterized with i32
/// edge functions: within such a triangle's bounds every edge function
/// relative to the bounds' corner is below `2 · 2^14 · 2^14 = 2^29`.
pub(super) const SMALL_EXTENT: i64 = 1 << 14;

/// [`ShadingKey::index`]'s bit for a clipped piece.
const PIECE: u32 = 1 << 31;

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
    /// The first two edges' steps per row: the third's is minus their sum
    /// ([`RasterTriangle::steps_y`]), since the three edges' steps cancel,
    /// and the word that frees holds `centres`.
    pub step_y: [i32; 2],
    /// For a small triangle whose bounds are at most four columns by four
    /// rows, within one tile, the pixel centres it covers, as the setup
    /// found them: bit `4 · (y - y0) + (x - x0)` for the centre of pixel
    /// (x, y). 0 for any other triangle, which is rasterized from its edge
    /// functions ([`covered_centres`] computes the bits from them).
    pub centres: u32,
    pub depth: DepthPlane,
}

impl RasterTriangle {
    /// Too large for i32 edge functions. (A triangle with area has no edge
    /// whose steps are both zero, so zero steps can mark this.)
    #[inline(always)]
    pub fn is_big(&self) -> bool {
        self.step_x[0] == 0 && self.step_y[0] == 0
    }

    /// The three edges' steps per row.
    #[inline(always)]
    pub fn steps_y(&self) -> [i32; 3] {
        let [a, b] = self.step_y;
        [a, b, a.wrapping_add(b).wrapping_neg()]
    }
}

/// Most columns, and most rows, of a triangle's bounds for the centres it
/// covers to be in its record ([`RasterTriangle::centres`]).
pub(super) const FEW: i32 = 4;

/// Which of the centres within a small triangle's bounds its edge
/// functions cover, in [`RasterTriangle::centres`]'s bits, if the bounds
/// are at most [`FEW`] columns by [`FEW`] rows; otherwise 0. Exact in i64,
/// the reference for both setups' masks (which keep them only for bounds
/// within one tile: [`within_a_tile`]).
pub(super) fn covered_centres(r: &RasterTriangle) -> u32 {
    let (w, h) = (r.x1 - r.x0 + 1, r.y1 - r.y0 + 1);
    if r.is_big() || w > FEW || h > FEW {
        return 0;
    }
    let steps_y = r.steps_y();
    let mut centres = 0;
    for dy in 0..h {
        for dx in 0..w {
            let inside = (0..3).all(|k| {
                i64::from(r.e[k]) + i64::from(dx) * i64::from(r.step_x[k]) + i64::from(dy) * i64::from(steps_y[k]) >= 0
            });
            centres |= u32::from(inside) << (FEW * dy + dx);
        }
    }
    centres
}

/// What shading reads of a triangle beside its raster record.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub(super) struct ShadingKey {
    /// The mesh triangle's vertices, in its own order.
    pub vertices: [u32; 3],
    /// The material's index, with [`FRONT`] set for a counter-clockwise
    /// triangle.
    material: u32,
    /// 1/w at each corner given to setup (the vertices, or a clipped
    /// piece's corners); 1 for screen-linear interpolation.
    pub inv_w: [f32; 3],
    /// The mesh triangle's index counted from its chunk's first, or for
    /// a clipped piece [`PIECE`] and its index in the chunk's `pieces`.
    index: u32,
}

/// [`ShadingKey`]'s bit for a front face.
const FRONT: u32 = 1 << 31;

const _: () = assert!(size_of::<RasterTriangle>() == 64 && size_of::<ShadingKey>() == 32, "whole lines");

// SAFETY: both are `repr(C)` and their fields fill them: 16 + 12 + 12 + 8
// + 4 + 12 = 64 bytes, and 12 + 4 + 12 + 4 = 32.
unsafe impl Plain for RasterTriangle {}
// SAFETY: as above.
unsafe impl Plain for ShadingKey {}

impl ShadingKey {
    /// The key of the triangle `offset` after its chunk's first.
    #[inline(always)]
    pub fn new(vertices: [u32; 3], material: u32, front: bool, inv_w: [f32; 3], offset: u32) -> Self {
        debug_assert!(material < FRONT, "material indices are below 2^31");
        debug_assert!(offset < PIECE, "offsets are below 2^31");
        let material = material | if front { FRONT } else { 0 };
        ShadingKey { vertices, material, inv_w, index: offset }
    }

    /// [`ShadingKey::new`] with the material and facing given as eight
    /// lanes' words ([`ShadingKey::material_words`]), put together once for
    /// a set-up group instead of once for each kept lane.
    #[inline(always)]
    pub fn from_word(vertices: [u32; 3], material_word: u32, inv_w: [f32; 3], offset: u32) -> Self {
        ShadingKey { vertices, material: material_word, inv_w, index: offset }
    }

    /// Makes this the key of clipped piece `piece` of the chunk.
    #[inline(always)]
    pub fn set_piece(&mut self, piece: usize) {
        debug_assert!(piece < PIECE as usize, "piece indices are below 2^31");
        self.index = PIECE | piece as u32;
    }

    /// The piece's index in its chunk's `pieces`, for a clipped piece.
    #[inline(always)]
    pub fn piece(&self) -> Option<usize> {
        (self.index & PIECE != 0).then_some((self.index & !PIECE) as usize)
    }

    /// The mesh triangle's index counted from its chunk's first, for a
    /// triangle drawn whole.
    #[inline(always)]
    pub fn offset(&self) -> Option<u32> {
        (self.index & PIECE == 0).then_some(self.index)
    }

    /// Eight lanes' words of a material index and the front-face bit.
    #[inline(always)]
    pub fn material_words(materials: [u32; LANES], front: M32x8) -> [u32; LANES] {
        debug_assert!(materials.iter().all(|&m| m < FRONT), "material indices are below 2^31");
        let mut words = materials;
        for (word, front) in words.iter_mut().zip(front.0) {
            *word |= front & FRONT;
        }
        words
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

/// The raster record of a set-up triangle (or clipped piece), whose full
/// setup, if it is big, will be at `big` in the chunk's list.
#[inline(always)]
pub(super) fn record(s: &SetupTriangle, big: u32) -> RasterTriangle {
    let (x0, y0) = (s.x0, s.y0);
    // The corners' extent: an edge's step_y is its dx times ONE, its
    // step_x its -dy times ONE.
    let extent = |step: [i64; 3]| step.iter().map(|v| v.abs()).max().unwrap_or(0);
    let small = extent(s.edges.map(|e| e.step_y)) <= SMALL_EXTENT * ONE
        && extent(s.edges.map(|e| e.step_x)) <= SMALL_EXTENT * ONE;
    let at = s.edges.map(|edge| edge.at(x0, y0));
    let r = RasterTriangle {
        x0: x0 as i32,
        y0: y0 as i32,
        x1: s.x1 as i32,
        y1: s.y1 as i32,
        e: if small { [0, 1, 2].map(|k| (at[k] - s.edges[k].bias) as i32) } else { [big as i32, 0, 0] },
        step_x: if small { s.edges.map(|edge| edge.step_x as i32) } else { [0; 3] },
        step_y: if small { [s.edges[0].step_y as i32, s.edges[1].step_y as i32] } else { [0; 2] },
        centres: 0,
        depth: s.depth,
    };
    let centres = if within_a_tile(r.x0, r.y0, r.x1, r.y1) { covered_centres(&r) } else { 0 };
    let r = RasterTriangle { centres, ..r };
    debug_assert!(r.is_big() || small_edges(&r) == (at, s.area), "edges and area from the record");
    debug_assert!(r.is_big() || r.steps_y()[2] == s.edges[2].step_y as i32, "the steps per row cancel");
    r
}

/// Whether the inclusive pixel bounds lie within one tile.
#[inline(always)]
pub(super) fn within_a_tile(x0: i32, y0: i32, x1: i32, y1: i32) -> bool {
    let shift = TILE.trailing_zeros();
    (x0 >> shift == x1 >> shift) & (y0 >> shift == y1 >> shift)
}

/// A small triangle's edge functions at the centre of (x0, y0), and twice
/// its area, from its raster record: the bias is the top-left rule's,
/// recovered from the steps (an edge with `dy < 0`, or `dy = 0` and
/// `dx > 0`, is a top or left edge and has bias 0; `step_x` is `-dy · ONE`
/// and `step_y` is `dx · ONE`), and the three edge functions at any point
/// sum to twice the area. All exact in i64.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn small_edges(r: &RasterTriangle) -> ([i64; 3], i64) {
    let mut at = [0i64; 3];
    let step_y = r.steps_y();
    for k in 0..3 {
        // `&` and `|`, not `&&` and `||`: an edge's direction is as good
        // as random from one triangle to the next, and branching on it
        // cost the dragon's shading 1 ms of 25 on one thread.
        let top_left = (r.step_x[k] > 0) | ((r.step_x[k] == 0) & (step_y[k] > 0));
        at[k] = i64::from(r.e[k]) + i64::from(!top_left);
    }
    (at, at[0] + at[1] + at[2])
}

/// Per corner given to setup (the mesh triangle's vertices, or a clipped
/// piece's corners), the plane of its unnormalized interpolation weight
/// from the centre of (x0, y0): its value there, per column and per row
/// ([`Planes`]). Normalized by their sum they are the barycentric
/// coordinates (perspective-correct, or screen-linear with `inv_w` 1).
/// Computed in f64 from the exact edge functions, then rounded once.
/// `AVX2`: called from the AVX2 version of a kernel.
#[inline(always)]
pub(super) fn weights<const AVX2: bool>(r: &RasterTriangle, key: &ShadingKey, big: &[SetupTriangle]) -> Planes {
    // No closures here (nor `map` with one): shading calls this inside a
    // kernel, and a closure would not inherit its target features (an
    // array `map` here stayed an out-of-line call, ~1.5 % of a dragon frame).
    let inv_w = [f64::from(key.inv_w[0]), f64::from(key.inv_w[1]), f64::from(key.inv_w[2])];
    if r.is_big() {
        let s = &big[r.e[0] as usize];
        let (mut at, mut step_x, mut step_y) = ([0f64; 3], [0f64; 3], [0f64; 3]);
        for j in 0..3 {
            let e = &s.edges[corner_edge(key.front(), j)];
            (at[j], step_x[j], step_y[j]) = (e.at(s.x0, s.y0) as f64, e.step_x as f64, e.step_y as f64);
        }
        return Planes::new([at, step_x, step_y], inv_w);
    }
    // A small triangle's edge values are i32: below 2^29 and its bias 1
    // (see `SMALL_EXTENT`).
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is the kernel's: true only in its AVX2 version.
        return unsafe { small_weights_avx2(r, key) };
    }
    let (at, _) = small_edges(r);
    let (mut e, mut step_x, mut step_y) = ([0i32; 4], [0i32; 4], [0i32; 4]);
    for j in 0..3 {
        let k = corner_edge(key.front(), j);
        (e[j], step_x[j]) = (at[k] as i32, r.step_x[k]);
    }
    // The steps per row in the corners' order, from the two in the record
    // without indexing a third on the stack: corners 1 and 2 take edges 1
    // and 2, or 2 and 1, and the three steps cancel in either order.
    let [sy0, sy1, sy2] = r.steps_y();
    (step_y[0], step_y[1], step_y[2]) = if key.front() { (sy0, sy2, sy1) } else { (sy0, sy1, sy2) };
    let mut exact = [[0f64; 3]; 3];
    for (row, e) in exact.iter_mut().zip([e, step_x, step_y]) {
        for j in 0..3 {
            row[j] = f64::from(e[j]);
        }
    }
    Planes::new(exact, inv_w)
}

/// [`weights`] of a small triangle in AVX2, with the same bits: the edge
/// values, the top-left rule's biases and the corners' order taken from the
/// record four lanes at a time (lane 3 unused), the planes in f64 as
/// [`Planes::new`] computes them. Lane by lane, gathering, ordering and
/// converting the nine values was most of the resolve's arithmetic.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn small_weights_avx2(r: &RasterTriangle, key: &ShadingKey) -> Planes {
    use std::arch::x86_64::*;
    // SAFETY (all below): AVX2 is enabled (the caller's promise); each load
    // reads four words of the 64-byte record from a field's start (the
    // fourth is the next field's, in lane 3, which nothing uses), each
    // store writes a whole four-lane array; all unaligned.
    unsafe {
        let e = _mm_loadu_si128(r.e.as_ptr().cast());
        let step_x = _mm_loadu_si128(r.step_x.as_ptr().cast());
        // The third edge's step per row: minus the other two's sum.
        let sy01 = _mm_loadl_epi64(r.step_y.as_ptr().cast());
        let sum = _mm_add_epi32(sy01, _mm_shuffle_epi32::<0b01>(sy01));
        let step_y = _mm_blend_epi32::<0b0100>(sy01, _mm_sub_epi32(_mm_setzero_si128(), _mm_broadcastd_epi32(sum)));
        // An edge with step_x > 0, or step_x = 0 and step_y > 0, is a top or
        // left edge: its bias is 0, else 1 (see `small_edges`).
        let zero = _mm_setzero_si128();
        let top_left = _mm_or_si128(
            _mm_cmpgt_epi32(step_x, zero),
            _mm_and_si128(_mm_cmpeq_epi32(step_x, zero), _mm_cmpgt_epi32(step_y, zero)),
        );
        let at = _mm_add_epi32(_mm_add_epi32(e, _mm_set1_epi32(1)), top_left);
        // Corners 1 and 2 take edges 2 and 1 for a front face (`corner_edge`).
        // (No closure for it: a closure would not inherit the target features.)
        let front = _mm_set1_epi32(-i32::from(key.front()));
        let ordered = [
            _mm_blendv_epi8(at, _mm_shuffle_epi32::<0b11_01_10_00>(at), front),
            _mm_blendv_epi8(step_x, _mm_shuffle_epi32::<0b11_01_10_00>(step_x), front),
            _mm_blendv_epi8(step_y, _mm_shuffle_epi32::<0b11_01_10_00>(step_y), front),
        ];
        let inv_w = [key.inv_w[0], key.inv_w[1], key.inv_w[2], 0.0];
        let w = _mm256_cvtps_pd(_mm_loadu_ps(inv_w.as_ptr()));
        let mut p = [[0f32; 4]; 3];
        for (plane, v) in p.iter_mut().zip(ordered) {
            let rounded: __m128 = _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_cvtepi32_pd(v), w));
            _mm_storeu_ps(plane.as_mut_ptr(), rounded);
        }
        Planes {
            at: [p[0][0], p[0][1], p[0][2]],
            step_x: [p[1][0], p[1][1], p[1][2]],
            step_y: [p[2][0], p[2][1], p[2][2]],
        }
    }
}

/// Which edge's function weighs corner `j` of the given order: setup
/// ordered the corners counter-clockwise, swapping 1 and 2 of a front
/// face.
#[inline(always)]
fn corner_edge(front: bool, j: usize) -> usize {
    if front && j != 0 { 3 - j } else { j }
}

/// The planes of the three corners' unnormalized weights: at the centre of
/// the bounds' first pixel, and their steps per column and per row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Planes {
    pub at: [f32; 3],
    pub step_x: [f32; 3],
    pub step_y: [f32; 3],
}

impl Planes {
    /// The exact edge values `e` (value, column step, row step), each
    /// corner's multiplied by its `inv_w` in f64 (exact for a small
    /// triangle's values, below 2^29) and rounded to f32. Unlike the
    /// reference's weights, not divided by the area: the shading divides by
    /// the weights' sum at each sample anyway, and the division per visible
    /// triangle sat on the resolve's chain of dependent operations.
    #[inline(always)]
    fn new(e: [[f64; 3]; 3], w: [f64; 3]) -> Planes {
        let mut p = [[0f32; 3]; 3];
        for (plane, e) in p.iter_mut().zip(&e) {
            for j in 0..3 {
                plane[j] = (e[j] * w[j]) as f32;
            }
        }
        Planes { at: p[0], step_x: p[1], step_y: p[2] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wide::M32s;

    /// A key put together from a group's words is the one `new` builds.
    #[test]
    fn keys_from_a_groups_words_equal_those_built_alone() {
        let materials = [0, 1, 7, 3, 1 << 30, 5, 0, (1 << 31) - 1];
        let front = M32s([true, false, true, true, false, false, true, false].map(|f| if f { u32::MAX } else { 0 }));
        let words = ShadingKey::material_words(materials, front);
        for i in 0..LANES {
            let (v, w) = ([i as u32, 9, 4], [0.5, 1.0, i as f32]);
            let want = ShadingKey::new(v, materials[i], front.0[i] != 0, w, i as u32);
            let got = ShadingKey::from_word(v, words[i], w, i as u32);
            assert_eq!(got, want, "lane {i}");
            assert_eq!((got.material(), got.front()), (materials[i], front.0[i] != 0), "lane {i}");
        }
    }
    use crate::pipeline::setup::{Footprint, WinVertex, setup_footprint};
    use glam::Vec3;

    /// The weights rebuilt from a small triangle's raster record are those
    /// computed from its full setup, bit for bit.
    #[test]
    fn weights_from_the_record_equal_those_from_the_setup() {
        let mut rng = crate::test_rng::XorShift(0x2545_f491_4f6c_dd1d);
        let mut rnd = |range: i32| rng.below(range);
        let (mut checked, mut fronts) = (0, 0);
        for _ in 0..20_000 {
            let spread = [3 * 256, 40 * 256][rnd(2) as usize];
            let (cx, cy) = (rnd(96 * 256), rnd(80 * 256));
            let win: [WinVertex; 3] = std::array::from_fn(|_| WinVertex {
                x: cx + rnd(spread) - spread / 2,
                y: cy + rnd(spread) - spread / 2,
                z: 0.5,
                inv_w: 0.5 + rnd(1000) as f32 / 1000.0,
            });
            let Some(f) = Footprint::new(&win, 96, 80) else { continue };
            let s = setup_footprint(&f, win, [Vec3::X, Vec3::Y, Vec3::Z], true);
            let small = record(&s, 0);
            assert!(!small.is_big());
            let as_big = RasterTriangle { e: [0; 3], step_x: [0; 3], step_y: [0; 2], centres: 0, ..small };
            let key = ShadingKey::new([0, 1, 2], 0, s.front, win.map(|v| v.inv_w), 0);
            let want = weights::<false>(&as_big, &key, &[s]);
            assert_eq!(weights::<false>(&small, &key, &[]), want, "{win:?}");
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                assert_eq!(weights::<true>(&small, &key, &[]), want, "AVX2, {win:?}");
            }
            checked += 1;
            fronts += usize::from(s.front);
        }
        assert!(checked > 15_000 && fronts > 5_000 && checked - fronts > 5_000, "{checked} checked, {fronts} front");
    }
}
