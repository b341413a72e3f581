//! Triangle setup of eight triangles at once, for the common case: all
//! three corners inside every clip plane and the triangle small enough for
//! i32 edge functions. Everything else goes to the scalar setup.
//!
//! Each step is a loop over the eight lanes, branch-free, which the
//! compiler turns into vector instructions (the covered centres of tiny
//! triangles are written in AVX2 beside their portable twin: the
//! compiler's version of those spilled). The arithmetic is that of the
//! scalar setup's, with the same values: twice the area exact (in i32
//! here, as the triangles it takes are small; in f64 there), the depth
//! plane in f64 from the exact edge functions, so that the depth plane has
//! the same bits as [`setup_footprint`] gives the reference rasterizer (a
//! test checks it).
//!
//! [`setup_footprint`]: crate::pipeline::setup::setup_footprint
#![allow(clippy::needless_range_loop)]

use super::TILE;
use super::triangle::{FEW, RasterTriangle, SMALL_EXTENT};
use crate::pipeline::setup::{DepthPlane, ONE};
use crate::pipeline::vertex::NO_POSITION;
use crate::scene::Cull;
use crate::wide::{F32s, F32x8, F64x8, I32x8, LANES, M32s, M32x8};

const HALF: i32 = (ONE / 2) as i32;

/// Eight triangles' corners in window coordinates, as set up.
#[derive(Default)]
pub(super) struct Corners {
    pub x: [[i32; LANES]; 3],
    pub y: [[i32; LANES]; 3],
    pub z: [[f32; LANES]; 3],
    /// The lanes that hold a triangle: the first `count`. Of those, the
    /// fast setup takes the ones whose corners all have a window position
    /// (see [`NO_POSITION`]).
    pub count: usize,
}

/// What became of a lane (as the tests read [`Setup::lanes`]).
#[cfg(test)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Outcome {
    /// Culled, without area, or covering no pixel centre.
    Dropped,
    Kept,
    /// Too large for the fast setup (or not a valid lane).
    Scalar,
}

/// The set-up lanes, lane by lane as computed; [`Setup::raster`] puts
/// together one lane's record, for the kept lanes only.
pub(super) struct Setup {
    kept: M32x8,
    /// Lanes for the scalar setup.
    scalar: M32x8,
    front: M32x8,
    bounds: [I32x8; 4],
    e: [I32x8; 3],
    step_x: [I32x8; 3],
    step_y: [I32x8; 3],
    /// [`RasterTriangle::centres`].
    centres: I32x8,
    /// The index of the tile that holds the bounds, or -1 where they cross
    /// tiles: found here for eight lanes at once, where finding it for each
    /// kept lane cost as much as a third of its append.
    tile: I32x8,
    /// The depth plane: z, dz/dx, dz/dy.
    depth: [F32x8; 3],
}

impl Setup {
    /// Lane `i`'s outcome, from its bits in [`Setup::lanes`].
    #[cfg(test)]
    fn outcome<const AVX2: bool>(&self, i: usize) -> Outcome {
        let (kept, scalar) = self.lanes::<AVX2>();
        if scalar >> i & 1 != 0 {
            Outcome::Scalar
        } else if kept >> i & 1 != 0 {
            Outcome::Kept
        } else {
            Outcome::Dropped
        }
    }

    /// The kept lanes and the scalar ones, as bits (lane `i` is bit `i`).
    /// `AVX2`: called from the AVX2 version of a kernel.
    #[inline(always)]
    pub fn lanes<const AVX2: bool>(&self) -> (u32, u32) {
        let scalar = self.scalar.bits::<AVX2>();
        (self.kept.bits::<AVX2>() & !scalar, scalar)
    }

    /// The tile that lane `i`'s bounds lie within, if one does (the
    /// index of [`Grid::tile`](super::bin::Grid::tile)).
    #[inline(always)]
    pub fn tile(&self, i: usize) -> Option<usize> {
        let t = self.tile.0[i];
        (t >= 0).then_some(t as usize)
    }

    /// The front faces' lanes.
    #[inline(always)]
    pub fn fronts(&self) -> M32x8 {
        self.front
    }

    #[cfg(test)]
    fn front(&self, i: usize) -> bool {
        self.front.lane(i)
    }

    /// Lane `i`'s raster record.
    #[inline(always)]
    pub fn raster(&self, i: usize) -> RasterTriangle {
        // By reference: destructured by value, the lanes were copied whole
        // (640 bytes through the stack) for each kept lane.
        let [x0, y0, x1, y1] = &self.bounds;
        let [e, sx, sy] = [&self.e, &self.step_x, &self.step_y];
        RasterTriangle {
            x0: x0.0[i],
            y0: y0.0[i],
            x1: x1.0[i],
            y1: y1.0[i],
            e: [e[0].0[i], e[1].0[i], e[2].0[i]],
            step_x: [sx[0].0[i], sx[1].0[i], sx[2].0[i]],
            step_y: [sy[0].0[i], sy[1].0[i]],
            centres: self.centres.0[i] as u32,
            depth: DepthPlane { z: self.depth[0].0[i], dzdx: self.depth[1].0[i], dzdy: self.depth[2].0[i] },
        }
    }
}

/// The first `count` lanes (at most eight), from a table: compared with
/// the lane indices, the vectorizer widened the count to 64 bits and packed
/// the masks down again, ~30 instructions per group.
#[inline(always)]
fn first_lanes(count: usize) -> M32x8 {
    const FIRST: [[u32; LANES]; LANES + 1] = {
        let mut t = [[0; LANES]; LANES + 1];
        let mut n = 0;
        while n <= LANES {
            let mut i = 0;
            while i < n {
                t[n][i] = u32::MAX;
                i += 1;
            }
            n += 1;
        }
        t
    };
    M32s(FIRST[count.min(LANES)])
}

/// Sets up eight triangles (see the module's documentation). Each line is
/// an operation on all eight lanes; no closures, which would not inherit a
/// kernel's target features. `AVX2`: called from the AVX2 version of a
/// kernel.
#[inline(always)]
pub(super) fn set_up<const AVX2: bool>(c: &Corners, width: u32, height: u32, cull: Cull) -> Setup {
    let (ax, ay, bx, by, cx, cy) =
        (I32x8(c.x[0]), I32x8(c.y[0]), I32x8(c.x[1]), I32x8(c.y[1]), I32x8(c.x[2]), I32x8(c.y[2]));
    // Twice the area, exact in i32 for the lanes this setup takes: their
    // corners' differences are at most 2^14 (`small`, below), so each
    // product is at most 2^28. The other lanes go to the scalar setup,
    // whatever theirs wrapped to.
    let area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    let (half, zero) = (I32x8::splat(HALF), I32x8::splat(0));
    let front = area.lt(zero);
    // Corners 1 and 2 swapped for a front face, so the area is positive.
    let x = [ax, front.select_i32(cx, bx), front.select_i32(bx, cx)];
    let y = [ay, front.select_i32(cy, by), front.select_i32(by, cy)];
    let (z1, z2) = (F32s(c.z[1]), F32s(c.z[2]));
    let z =
        [F64x8::from_f32(F32s(c.z[0])), F64x8::from_f32(front.select(z2, z1)), F64x8::from_f32(front.select(z1, z2))];
    let (min_x, max_x) = (ax.min(bx).min(cx), ax.max(bx).max(cx));
    let (min_y, max_y) = (ay.min(by).min(cy), ay.max(by).max(cy));
    // First and last pixel whose centre lies within the bounds
    // (arithmetic shifts are floor divisions by ONE).
    let x0 = ((min_x + I32x8::splat(HALF - 1)) >> 8).max(zero);
    let y0 = ((min_y + I32x8::splat(HALF - 1)) >> 8).max(zero);
    let x1 = ((max_x - half) >> 8).min(I32x8::splat(width as i32 - 1));
    let y1 = ((max_y - half) >> 8).min(I32x8::splat(height as i32 - 1));
    let culled = front.select_mask(M32x8::splat(cull.culls(true)), M32x8::splat(cull.culls(false)));
    let none = I32x8::splat(NO_POSITION.x);
    let valid = first_lanes(c.count) & !ax.eq(none) & !bx.eq(none) & !cx.eq(none);
    let mut keep = valid & !area.eq(zero) & !culled & !x1.lt(x0) & !y1.lt(y0);
    let extent = I32x8::splat(SMALL_EXTENT as i32 + 1);
    let small = (max_x - min_x).lt(extent) & (max_y - min_y).lt(extent);
    // Edge k runs between the corners other than k; E at the centre of
    // (x0, y0), exact in i32 for a small triangle.
    let (px, py) = ((x0 << 8) + half, (y0 << 8) + half);
    let mut at = [zero; 3];
    let mut bias = [zero; 3];
    let mut step_x = [zero; 3];
    let mut step_y = [zero; 3];
    for (k, (a, b)) in [(1, 2), (2, 0), (0, 1)].into_iter().enumerate() {
        let (dx, dy) = (x[b] - x[a], y[b] - y[a]);
        at[k] = dx * (py - y[a]) - dy * (px - x[a]);
        let top_left = dy.lt(zero) | (dy.eq(zero) & zero.lt(dx));
        bias[k] = top_left.select_i32(zero, I32x8::splat(1));
        step_x[k] = (zero - dy) << 8;
        step_y[k] = dx << 8;
    }
    // Bounds of at most four columns and four rows (most of a dense mesh's
    // triangles): the centres the triangle covers, as its record's bits
    // (`4 · row + column`), and whether it covers one. The centres' edge
    // functions are stepped from the first one's, by additions.
    let (w, h) = (x1 - x0 + I32x8::splat(1), y1 - y0 + I32x8::splat(1));
    let few = w.le(FEW) & h.le(FEW);
    let e = [at[0] - bias[0], at[1] - bias[1], at[2] - bias[2]];
    #[cfg(target_arch = "x86_64")]
    let (centres, within) = if AVX2 {
        // SAFETY: `AVX2` is the kernel's: true only in its AVX2 version.
        unsafe { centres_avx2(e, step_x, step_y, w, h) }
    } else {
        centres(e, step_x, step_y, w, h)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let (centres, within) = centres(e, step_x, step_y, w, h);
    let centres = few.select_i32(centres & within, zero);
    keep = keep & (!few | !centres.eq(zero));
    // Kept in the record only for bounds within one tile, so that the
    // rasterizer need not clip them.
    let shift = TILE.trailing_zeros();
    let one_tile = (x0 >> shift).eq(x1 >> shift) & (y0 >> shift).eq(y1 >> shift);
    let centres = one_tile.select_i32(centres, zero);
    let tiles_x = (width as usize).div_ceil(TILE) as i32;
    let tile = one_tile.select_i32((y0 >> shift) * tiles_x + (x0 >> shift), I32x8::splat(-1));
    // The depth plane, as setup_footprint computes it.
    let inv_area = F64x8::splat(1.0) / F64x8::from_i32(area).abs();
    let dz = [(z[1] - z[0]) * inv_area, (z[2] - z[0]) * inv_area];
    let depth = [
        (z[0] + (F64x8::from_i32(at[1]) * dz[0] + F64x8::from_i32(at[2]) * dz[1])).to_f32(),
        (F64x8::from_i32(step_x[1]) * dz[0] + F64x8::from_i32(step_x[2]) * dz[1]).to_f32(),
        (F64x8::from_i32(step_y[1]) * dz[0] + F64x8::from_i32(step_y[2]) * dz[1]).to_f32(),
    ];
    // A corner whose depth is not finite (its 1/w is not: at or next to the
    // clip-space origin, which is inside every clip plane) has no window
    // position: the scalar setup drops its triangle, as the reference path
    // does.
    let projected = F32s(c.z[0]).finite() & F32s(c.z[1]).finite() & F32s(c.z[2]).finite();
    Setup {
        kept: keep,
        scalar: !(valid & small & projected),
        front,
        bounds: [x0, y0, x1, y1],
        e,
        step_x,
        step_y,
        centres,
        tile,
        depth,
    }
}

/// The centres of the first [`FEW`] columns of the first [`FEW`] rows from
/// the bounds' first pixel whose edge functions `e` (stepped by `step_x`
/// and `step_y`) are all `>= 0`, as [`RasterTriangle::centres`]'s bits;
/// and the bits of the centres within bounds of `w` columns by `h` rows
/// (meaningful where both are at most [`FEW`]). Integer arithmetic, so
/// [`centres_avx2`] gives the same bits whatever its formulas.
#[inline(always)]
fn centres(e: [I32x8; 3], step_x: [I32x8; 3], step_y: [I32x8; 3], w: I32x8, h: I32x8) -> (I32x8, I32x8) {
    let zero = I32x8::splat(0);
    let (mut row_start, mut centres) = (e, zero);
    for row in 0..FEW {
        let mut e = row_start;
        for column in 0..FEW {
            let bit = I32x8::splat(1 << (FEW * row + column));
            centres = centres | (e[0] | e[1] | e[2]).non_negative().select_i32(bit, zero);
            for k in 0..3 {
                e[k] = e[k] + step_x[k];
            }
        }
        for k in 0..3 {
            row_start[k] = row_start[k] + step_y[k];
        }
    }
    let mut within = zero;
    for row in 0..FEW {
        for column in 0..FEW {
            let inside = I32x8::splat(column).lt(w) & I32x8::splat(row).lt(h);
            within = within | inside.select_i32(I32x8::splat(1 << (FEW * row + column)), zero);
        }
    }
    (centres, within)
}

/// [`centres`] in AVX2: left to the vectorizer, the sixteen centres' three
/// edge functions were computed in 4-wide halves, with broadcasts,
/// shuffles and spills, ~300 instructions per eight triangles.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn centres_avx2(e: [I32x8; 3], step_x: [I32x8; 3], step_y: [I32x8; 3], w: I32x8, h: I32x8) -> (I32x8, I32x8) {
    use std::arch::x86_64::*;
    use std::mem::transmute;
    // SAFETY (all below): AVX2 is enabled (the caller's promise); the lane
    // types are 32 bytes of eight 32-bit lanes, as the registers are.
    unsafe {
        let mut row_start = transmute::<[I32x8; 3], [__m256i; 3]>(e);
        let step_x = transmute::<[I32x8; 3], [__m256i; 3]>(step_x);
        let step_y = transmute::<[I32x8; 3], [__m256i; 3]>(step_y);
        let mut centres = _mm256_setzero_si256();
        for row in 0..FEW {
            let mut e = row_start;
            for column in 0..FEW {
                // Covered where all three are >= 0: the sign of their `or`.
                let all = _mm256_or_si256(_mm256_or_si256(e[0], e[1]), e[2]);
                let bit = _mm256_set1_epi32(1 << (FEW * row + column));
                centres = _mm256_or_si256(centres, _mm256_andnot_si256(_mm256_srai_epi32::<31>(all), bit));
                for k in 0..3 {
                    e[k] = _mm256_add_epi32(e[k], step_x[k]);
                }
            }
            for k in 0..3 {
                row_start[k] = _mm256_add_epi32(row_start[k], step_y[k]);
            }
        }
        // Within the bounds: the low `w` bits of each row (`2^w - 1`), times
        // one bit in each of the first `h` rows (no carries: the rows' bits
        // are four apart). Counts of 32 or more shift to 0.
        let one = _mm256_set1_epi32(1);
        let (w, h) = (transmute::<I32x8, __m256i>(w), transmute::<I32x8, __m256i>(h));
        let columns = _mm256_sub_epi32(_mm256_sllv_epi32(one, w), one);
        let first_rows = _mm256_sub_epi32(_mm256_sllv_epi32(one, _mm256_slli_epi32::<2>(h)), one);
        let rows = _mm256_and_si256(first_rows, _mm256_set1_epi32(0x1111));
        let within = _mm256_mullo_epi32(columns, rows);
        (transmute::<__m256i, I32x8>(centres), transmute::<__m256i, I32x8>(within))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::setup::{Footprint, WinVertex, setup_footprint};
    use crate::raster::tiled::bin::Grid;
    use crate::raster::tiled::triangle::record;
    use crate::raster::tiled::triangle::within_a_tile;
    use glam::Vec3;

    /// A corner without a window position (non-finite depth: next to the
    /// clip-space origin; or marked [`NO_POSITION`]: outside a clip plane)
    /// sends its lane to the scalar setup, which drops or clips it, as do
    /// the lanes past `count`; the other lanes are kept.
    #[test]
    fn corners_without_a_window_position_go_to_the_scalar_setup() {
        let mut c = Corners::default();
        for i in 0..LANES {
            let x0 = 256 * (1 + 4 * i as i32);
            for (k, (dx, dy)) in [(0, 0), (0, 3 * 256), (3 * 256, 0)].into_iter().enumerate() {
                (c.x[k][i], c.y[k][i], c.z[k][i]) = (x0 + dx, 256 + dy, 0.5);
            }
        }
        c.count = LANES - 1;
        (c.z[1][2], c.z[0][5]) = (f32::NAN, f32::INFINITY);
        (c.x[2][1], c.x[0][4]) = (NO_POSITION.x, NO_POSITION.x);
        let lanes = set_up::<false>(&c, 64, 16, Cull::None);
        for i in 0..LANES {
            let want = if [1, 2, 4, 5, 7].contains(&i) { Outcome::Scalar } else { Outcome::Kept };
            assert_eq!(lanes.outcome::<false>(i), want, "lane {i}");
        }
    }

    /// The eight-lane setup keeps exactly the triangles the scalar setup
    /// keeps, with the same records, bit for bit, in its portable form and
    /// in AVX2.
    #[test]
    fn lanes_equal_the_scalar_setup() {
        let mut rng = crate::test_rng::XorShift(0x9e37_79b9_7f4a_7c15);
        let mut rnd = |range: i32| rng.below(range);
        let (width, height) = (96, 80);
        let (mut kept, mut dropped, mut with_centres) = (0, 0, 0);
        for round in 0..4000 {
            let cull = [Cull::None, Cull::Back, Cull::Front][round % 3];
            let mut c = Corners::default();
            let mut win = [[WinVertex { x: 0, y: 0, z: 0.0, inv_w: 1.0 }; 3]; LANES];
            for (i, w) in win.iter_mut().enumerate() {
                // Mostly tiny triangles (a few pixels, in 1/256 steps), some
                // up to the largest the fast setup takes, some beyond it.
                let spread = [3 * 256, 40 * 256, 70 * 256][rnd(3) as usize];
                let (cx, cy) = (rnd(width * 256), rnd(height * 256));
                for (k, v) in w.iter_mut().enumerate() {
                    v.x = cx + rnd(spread) - spread / 2;
                    v.y = cy + rnd(spread) - spread / 2;
                    v.z = rnd(1 << 20) as f32 / (1 << 20) as f32;
                    (c.x[k][i], c.y[k][i], c.z[k][i]) = (v.x, v.y, v.z);
                }
            }
            c.count = LANES;
            let portable = set_up::<false>(&c, width as u32, height as u32, cull);
            #[cfg(target_arch = "x86_64")]
            if crate::wide::has_avx2() {
                let twin = set_up::<true>(&c, width as u32, height as u32, cull);
                for i in 0..LANES {
                    let outcome = twin.outcome::<true>(i);
                    assert_eq!(outcome, portable.outcome::<false>(i), "AVX2, lane {i} of round {round}");
                    if outcome == Outcome::Kept {
                        assert_eq!(twin.raster(i).centres, portable.raster(i).centres, "AVX2, lane {i}");
                    }
                }
            }
            for (i, w) in win.iter().enumerate() {
                let scalar = Footprint::new(w, width as u32, height as u32).filter(|f| {
                    let culled = cull.culls(f.front);
                    !culled && f.may_cover_a_centre()
                });
                let outcome = portable.outcome::<false>(i);
                let Some(f) = scalar else {
                    assert_ne!(outcome, Outcome::Kept, "lane {i} of round {round}: {w:?}");
                    dropped += 1;
                    continue;
                };
                let s = setup_footprint(&f, *w, [Vec3::X, Vec3::Y, Vec3::Z], true);
                let raster = record(&s, 0);
                if raster.is_big() {
                    assert_eq!(outcome, Outcome::Scalar, "a large triangle goes to the scalar setup");
                    continue;
                }
                assert_eq!(outcome, Outcome::Kept, "lane {i} of round {round}: {w:?}");
                let r = portable.raster(i);
                assert_eq!([r.x0, r.y0, r.x1, r.y1], [raster.x0, raster.y0, raster.x1, raster.y1]);
                assert_eq!((r.e, r.step_x, r.step_y), (raster.e, raster.step_x, raster.step_y));
                assert_eq!(r.centres, raster.centres, "lane {i} of round {round}: {w:?}");
                let (grid, [x0, y0, x1, y1]) = (Grid::new(width as u32, height as u32), [r.x0, r.y0, r.x1, r.y1]);
                let tile =
                    within_a_tile(x0, y0, x1, y1).then(|| grid.tile(x0 as usize / TILE, y0 as usize / TILE).index);
                assert_eq!(portable.tile(i), tile, "lane {i} of round {round}: {w:?}");
                assert_eq!(r.depth, s.depth, "the depth plane the reference rasterizer uses");
                assert_eq!(portable.front(i), s.front);
                kept += 1;
                with_centres += usize::from(r.centres != 0);
            }
        }
        assert!(with_centres > 2_000 && kept - with_centres > 3_000, "{with_centres} of {kept} with centres");
        assert!(kept > 10_000 && dropped > 1_000, "kept {kept}, dropped {dropped}");
    }
}
