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
use crate::pipeline::geometry::ObjectGeometry;
use crate::pipeline::setup::{self, SetupTriangle};
use crate::pipeline::{clip, shader::FragmentShader};
use crate::scene::Interpolation;
use glam::{Vec3, Vec4};

/// Clips, sets up, culls and rasterizes each triangle of one object, in
/// order; `clip` holds its vertices' clip coordinates.
pub fn draw_object(g: &ObjectGeometry, clip: &[Vec4], fb: &mut Framebuffer, mut shader: impl FragmentShader) {
    let perspective = g.interpolation == Interpolation::Perspective;
    let (w, h) = (fb.width, fb.height);
    for (t, tri) in g.triangles.iter().enumerate() {
        let v = tri.map(|i| clip[i as usize]);
        clip::clip_triangle(v, !perspective, (w, h), |piece| {
            let Some(s) = setup::setup(piece, w, h, perspective) else {
                return;
            };
            if !g.cull.culls(s.front) {
                shader.begin(t, s.front);
                draw(&s, fb, |bary| shader.fragment(bary));
            }
        });
    }
}

/// Rasterizes `tri` into `fb`: every covered sample that passes the depth
/// test (less than what is stored) gets `shade(bary)`, with `bary` the
/// fragment's barycentric coordinates in the original triangle.
pub fn draw(tri: &SetupTriangle, fb: &mut Framebuffer, mut shade: impl FnMut(Vec3) -> Color) {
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
            // ... divided by the area are the pixel's barycentric weights in
            // screen space. Depth is a plane over the screen.
            let z = tri.depth_at(x, y);
            let i = first + x as usize;
            if z < fb.depth[i] {
                fb.depth[i] = z;
                fb.color[i] = shade(tri.barycentrics(e));
            }
            for (v, edge) in e.iter_mut().zip(&tri.edges) {
                *v += edge.step_x;
            }
        }
    }
}
