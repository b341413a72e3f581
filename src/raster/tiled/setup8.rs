//! Triangle setup of eight triangles at once, for the common case: all
//! three corners inside every clip plane and the triangle small enough for
//! i32 edge functions. Everything else goes to the scalar setup.
//!
//! Each step is a loop over the eight lanes, branch-free, which the
//! compiler turns into vector instructions. The arithmetic is that of the
//! scalar setup, operation for operation: twice the area in f64 (exact:
//! corners are below 2^25 in fixed point, so the products are below 2^52),
//! the depth plane in f64 from the exact edge functions, so that the depth
//! plane has the same bits as [`setup_footprint`] gives the reference
//! rasterizer (a test checks it).
//!
//! [`setup_footprint`]: crate::pipeline::setup::setup_footprint
#![allow(clippy::needless_range_loop)]

use super::triangle::{RasterTriangle, SMALL_EXTENT, ShadingTriangle};
use crate::pipeline::setup::{DepthPlane, ONE};
use crate::scene::Cull;
use crate::wide::LANES;

const HALF: i32 = (ONE / 2) as i32;

/// Eight triangles' corners in window coordinates, as set up.
#[derive(Default)]
pub(super) struct Corners {
    pub x: [[i32; LANES]; 3],
    pub y: [[i32; LANES]; 3],
    pub z: [[f32; LANES]; 3],
    /// 1 for screen-linear interpolation.
    pub inv_w: [[f32; LANES]; 3],
    /// Lanes that hold a triangle the fast setup may take.
    pub valid: [bool; LANES],
}

/// What became of a lane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Outcome {
    /// Culled, without area, or covering no pixel centre.
    Dropped,
    Kept,
    /// Too large for the fast setup (or not a valid lane).
    Scalar,
}

/// The set-up lanes.
pub(super) struct Setup {
    pub outcome: [Outcome; LANES],
    pub raster: [RasterTriangle; LANES],
    pub lambda: [[[f32; 3]; 3]; LANES],
    pub front: [bool; LANES],
}

/// Sets up eight triangles (see the module's documentation).
#[inline(always)]
pub(super) fn set_up(c: &Corners, width: u32, height: u32, cull: Cull) -> Setup {
    let (w1, h1) = (width as i32 - 1, height as i32 - 1);
    let mut area = [0f64; LANES];
    let mut front = [false; LANES];
    // Corners 1 and 2 swapped for a front face, so the area is positive.
    let (mut x, mut y, mut z) = ([[0i32; LANES]; 3], [[0i32; LANES]; 3], [[0f64; LANES]; 3]);
    let (mut x0, mut y0, mut x1, mut y1) = ([0i32; LANES], [0i32; LANES], [0i32; LANES], [0i32; LANES]);
    let mut keep = [false; LANES];
    let mut small = [false; LANES];
    for i in 0..LANES {
        let (ax, ay, bx, by, cx, cy) = (c.x[0][i], c.y[0][i], c.x[1][i], c.y[1][i], c.x[2][i], c.y[2][i]);
        let a = (bx - ax) as f64 * (cy - ay) as f64 - (by - ay) as f64 * (cx - ax) as f64;
        let f = a < 0.0;
        front[i] = f;
        area[i] = a.abs();
        x[0][i] = ax;
        y[0][i] = ay;
        x[1][i] = if f { cx } else { bx };
        y[1][i] = if f { cy } else { by };
        x[2][i] = if f { bx } else { cx };
        y[2][i] = if f { by } else { cy };
        z[0][i] = f64::from(c.z[0][i]);
        z[1][i] = f64::from(if f { c.z[2][i] } else { c.z[1][i] });
        z[2][i] = f64::from(if f { c.z[1][i] } else { c.z[2][i] });
        let (min_x, max_x) = (ax.min(bx).min(cx), ax.max(bx).max(cx));
        let (min_y, max_y) = (ay.min(by).min(cy), ay.max(by).max(cy));
        // First and last pixel whose centre lies within the bounds
        // (arithmetic shifts are floor divisions by ONE).
        x0[i] = ((min_x + HALF - 1) >> 8).max(0);
        y0[i] = ((min_y + HALF - 1) >> 8).max(0);
        x1[i] = ((max_x - HALF) >> 8).min(w1);
        y1[i] = ((max_y - HALF) >> 8).min(h1);
        let culled = cull.culls(f);
        keep[i] = c.valid[i] & (a != 0.0) & !culled & (x0[i] <= x1[i]) & (y0[i] <= y1[i]);
        small[i] = (max_x - min_x <= SMALL_EXTENT as i32) & (max_y - min_y <= SMALL_EXTENT as i32);
    }
    // Edge k runs between the corners other than k; E at the centre of
    // (x0, y0), exact in i32 for a small triangle.
    let mut at = [[0i32; LANES]; 3];
    let mut bias = [[0i32; LANES]; 3];
    let mut step_x = [[0i32; LANES]; 3];
    let mut step_y = [[0i32; LANES]; 3];
    for (k, (a, b)) in [(1, 2), (2, 0), (0, 1)].into_iter().enumerate() {
        for i in 0..LANES {
            let (dx, dy) = (x[b][i] - x[a][i], y[b][i] - y[a][i]);
            let (px, py) = ((x0[i] << 8) + HALF, (y0[i] << 8) + HALF);
            at[k][i] = dx.wrapping_mul(py - y[a][i]).wrapping_sub(dy.wrapping_mul(px - x[a][i]));
            let top_left = (dy < 0) | ((dy == 0) & (dx > 0));
            bias[k][i] = i32::from(!top_left);
            step_x[k][i] = -dy << 8;
            step_y[k][i] = dx << 8;
        }
    }
    // Bounds of at most four centres: does the triangle cover one?
    for i in 0..LANES {
        let (w, h) = (x1[i] - x0[i] + 1, y1[i] - y0[i] + 1);
        let mut covers = w * h > 4;
        for j in 0..4 {
            let (dx, dy) = match w {
                1 => (0, j),
                2 => (j & 1, j >> 1),
                _ => (j, 0),
            };
            let mut inside = j < w * h;
            for k in 0..3 {
                let e =
                    at[k][i].wrapping_add(step_x[k][i].wrapping_mul(dx)).wrapping_add(step_y[k][i].wrapping_mul(dy));
                inside &= e >= bias[k][i];
            }
            covers |= inside;
        }
        keep[i] &= covers;
    }
    // The depth plane, as setup_footprint computes it.
    let mut depth = [DepthPlane { z: 0.0, dzdx: 0.0, dzdy: 0.0 }; LANES];
    let mut lambda = [[[0f32; 3]; 3]; LANES];
    for i in 0..LANES {
        let inv_area = 1.0 / area[i];
        let dz = [(z[1][i] - z[0][i]) * inv_area, (z[2][i] - z[0][i]) * inv_area];
        // No closures here: they would not inherit the kernel's target
        // features.
        depth[i] = DepthPlane {
            z: (z[0][i] + (f64::from(at[1][i]) * dz[0] + f64::from(at[2][i]) * dz[1])) as f32,
            dzdx: (f64::from(step_x[1][i]) * dz[0] + f64::from(step_x[2][i]) * dz[1]) as f32,
            dzdy: (f64::from(step_y[1][i]) * dz[0] + f64::from(step_y[2][i]) * dz[1]) as f32,
        };
        // Interpolation weights per vertex in the mesh's order: vertex 1 is
        // corner 2 of a front face, and vertex 2 corner 1.
        for j in 0..3 {
            let k = if front[i] && j > 0 { 3 - j } else { j };
            let w = f64::from(c.inv_w[j][i]) * inv_area;
            lambda[i][j] = [
                (f64::from(at[k][i]) * w) as f32,
                (f64::from(step_x[k][i]) * w) as f32,
                (f64::from(step_y[k][i]) * w) as f32,
            ];
        }
    }
    let mut outcome = [Outcome::Dropped; LANES];
    let mut raster = [RasterTriangle {
        x0: 0,
        y0: 0,
        x1: 0,
        y1: 0,
        e: [0; 3],
        step_x: [0; 3],
        step_y: [0; 3],
        depth: DepthPlane { z: 0.0, dzdx: 0.0, dzdy: 0.0 },
    }; LANES];
    for i in 0..LANES {
        outcome[i] = if !c.valid[i] || !small[i] {
            Outcome::Scalar
        } else if keep[i] {
            Outcome::Kept
        } else {
            Outcome::Dropped
        };
        raster[i] = RasterTriangle {
            x0: x0[i],
            y0: y0[i],
            x1: x1[i],
            y1: y1[i],
            e: [at[0][i] - bias[0][i], at[1][i] - bias[1][i], at[2][i] - bias[2][i]],
            step_x: [step_x[0][i], step_x[1][i], step_x[2][i]],
            step_y: [step_y[0][i], step_y[1][i], step_y[2][i]],
            depth: depth[i],
        };
    }
    Setup { outcome, raster, lambda, front }
}

/// The shading record of a kept lane.
#[inline(always)]
pub(super) fn shading(s: &Setup, i: usize, vertices: [u32; 3], material: u32) -> ShadingTriangle {
    ShadingTriangle::new(s.raster[i].x0, s.raster[i].y0, s.lambda[i], vertices, material, s.front[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::setup::{Footprint, WinVertex, setup_footprint};
    use crate::raster::tiled::triangle::records;
    use glam::Vec3;

    /// The eight-lane setup keeps exactly the triangles the scalar setup
    /// keeps, with the same records, bit for bit.
    #[test]
    fn lanes_equal_the_scalar_setup() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = |range: i32| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % range as u64) as i32
        };
        let (width, height) = (96, 80);
        let (mut kept, mut dropped) = (0, 0);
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
                    v.inv_w = 0.5 + rnd(1000) as f32 / 1000.0;
                    (c.x[k][i], c.y[k][i], c.z[k][i], c.inv_w[k][i]) = (v.x, v.y, v.z, v.inv_w);
                }
                c.valid[i] = true;
            }
            let lanes = set_up(&c, width as u32, height as u32, cull);
            for (i, w) in win.iter().enumerate() {
                let scalar = Footprint::new(w, width as u32, height as u32).filter(|f| {
                    let culled = cull.culls(f.front);
                    !culled && f.may_cover_a_centre()
                });
                let outcome = lanes.outcome[i];
                let Some(f) = scalar else {
                    assert_ne!(outcome, Outcome::Kept, "lane {i} of round {round}: {w:?}");
                    dropped += 1;
                    continue;
                };
                let s = setup_footprint(&f, *w, [Vec3::X, Vec3::Y, Vec3::Z], true);
                let t = records(&s, w.map(|v| v.inv_w), [0, 1, 2], 0, 0);
                let (raster, shading) = (t.raster, t.shading);
                if raster.is_big() {
                    assert_eq!(outcome, Outcome::Scalar, "a large triangle goes to the scalar setup");
                    continue;
                }
                assert_eq!(outcome, Outcome::Kept, "lane {i} of round {round}: {w:?}");
                let r = lanes.raster[i];
                assert_eq!([r.x0, r.y0, r.x1, r.y1], [raster.x0, raster.y0, raster.x1, raster.y1]);
                assert_eq!((r.e, r.step_x, r.step_y), (raster.e, raster.step_x, raster.step_y));
                assert_eq!(r.depth, s.depth, "the depth plane the reference rasterizer uses");
                assert_eq!(lanes.lambda[i], shading.lambda);
                assert_eq!(lanes.front[i], shading.front());
                kept += 1;
            }
        }
        assert!(kept > 10_000 && dropped > 1_000, "kept {kept}, dropped {dropped}");
    }
}
