//! The reference rasterizer: the lecture's scanline algorithm, written to
//! be read.
//!
//! For each scanline of the triangle's bounding box, the span of covered
//! pixels is found exactly from the three edge functions (one integer
//! division per edge); the span is then walked left to right. Everything
//! interpolated is linear in screen space — the edge functions themselves
//! — so it advances by constant increments: by `step_y` from one scanline
//! to the next (along the edges) and by `step_x` from one pixel to the next
//! (along the span). The increments are integers, so the walk is exact.

use crate::framebuffer::Framebuffer;
use crate::lighting::Color;
use crate::pipeline::setup::SetupTriangle;
use glam::Vec3;

/// Rasterizes `tri` into `fb`: every covered sample that passes the depth
/// test (less than what is stored) gets `shade(bary)`, with `bary` the
/// fragment's barycentric coordinates in the original triangle.
pub fn draw(tri: &SetupTriangle, fb: &mut Framebuffer, mut shade: impl FnMut(Vec3) -> Color) {
    let area = tri.area as f64;
    // The edge functions at column 0 of the current scanline.
    let mut row = tri.edges.map(|edge| edge.at(0, tri.y0));
    for y in tri.y0..=tri.y1 {
        let (x_left, x_right) = tri.span(y);
        // The edge functions at the span's first pixel centre ...
        let mut e = [0, 1, 2].map(|k| row[k] + tri.edges[k].step_x * x_left);
        for (r, edge) in row.iter_mut().zip(&tri.edges) {
            *r += edge.step_y;
        }
        let first = y as usize * fb.width as usize;
        for x in x_left..=x_right {
            // ... are the barycentric weights of the pixel in screen space.
            let l = e.map(|v| v as f64 / area);
            // Depth is linear in screen space.
            let z = (l[0] * f64::from(tri.z[0])
                + l[1] * f64::from(tri.z[1])
                + l[2] * f64::from(tri.z[2])) as f32;
            let i = first + x as usize;
            if z < fb.depth[i] {
                // Perspective-correct weights divide by each vertex's w
                // (inv_w is 1 for screen-linear interpolation).
                let q = [0, 1, 2].map(|k| l[k] * f64::from(tri.inv_w[k]));
                let sum = q[0] + q[1] + q[2];
                let bary = (tri.bary[0].as_dvec3() * q[0]
                    + tri.bary[1].as_dvec3() * q[1]
                    + tri.bary[2].as_dvec3() * q[2])
                    / sum;
                fb.depth[i] = z;
                fb.color[i] = shade(bary.as_vec3());
            }
            for (v, edge) in e.iter_mut().zip(&tri.edges) {
                *v += edge.step_x;
            }
        }
    }
}
