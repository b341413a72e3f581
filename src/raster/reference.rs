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
use crate::lighting::Environment;
use crate::pipeline::clip;
use crate::pipeline::geometry::ObjectGeometry;
use crate::pipeline::setup::{self, SetupTriangle};
use crate::pipeline::shader::{AuxTriangle, FragmentShader, Quad, Rays};
use crate::scene::Interpolation;
use glam::{Vec3, Vec4};

/// What the extra outputs need of the frame: the object's index, the
/// light model (its two-sided rule) and the rays through the samples.
#[derive(Clone, Copy)]
pub struct AuxFrame<'a> {
    /// The object's first triangle in the frame's count of triangles
    /// ([`Aux::id`](crate::framebuffer::Aux::id)).
    pub first: u32,
    pub env: &'a Environment,
    pub rays: &'a Rays,
}

/// Clips, sets up, culls and rasterizes each triangle of one object, in
/// order; `clip` holds its vertices' clip coordinates. Where the
/// framebuffer has [`Aux`](crate::framebuffer::Aux) planes, `aux` says what
/// fills them.
pub fn draw_object(
    g: &ObjectGeometry,
    clip: &[Vec4],
    fb: &mut Framebuffer,
    mut shader: impl FragmentShader,
    aux: AuxFrame,
) {
    let with_aux = fb.aux.is_some();
    let rays = aux.rays;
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
                let aux = with_aux.then(|| AuxTriangle::new(g, *tri, aux.first, t, s.front, aux.env));
                draw(&s, fb, aux.as_ref().map(|a| (a, rays)), |bary, quad| shader.fragment(bary, quad));
            }
        });
    }
}

/// Rasterizes `tri` into `fb`: every covered sample that passes the depth
/// test (less than what is stored) gets `shade(bary, quad)` (unless that
/// discards it), with `bary`
/// the fragment's barycentric coordinates in the original triangle and
/// `quad` its 2×2 quad's ([`Quad`], from the edge functions one column and
/// one row over), and where `fb` has [`Aux`](crate::framebuffer::Aux)
/// planes, `aux`'s values there.
pub fn draw(
    tri: &SetupTriangle,
    fb: &mut Framebuffer,
    aux: Option<(&AuxTriangle, &Rays)>,
    mut shade: impl FnMut(Vec3, &dyn Fn() -> Quad) -> Option<Color>,
) {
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
                let bary = tri.barycentrics(e);
                let quad = || {
                    // This sample and its neighbour in the quad: the one
                    // after it where it is even, before it where odd.
                    let pair = |odd: bool| if odd { [-1, 0] } else { [0, 1] };
                    let shifted = |steps: [i64; 3], by: i64| [0, 1, 2].map(|k| e[k] + steps[k] * by);
                    let (sx, sy) = (tri.edges.map(|g| g.step_x), tri.edges.map(|g| g.step_y));
                    Quad {
                        x: pair(x % 2 != 0).map(|by| tri.barycentrics(shifted(sx, by))),
                        y: pair(y % 2 != 0).map(|by| tri.barycentrics(shifted(sy, by))),
                    }
                };
                // A discarded fragment writes nothing.
                if let Some(color) = shade(bary, &quad) {
                    fb.depth[i] = z;
                    fb.color[i] = color;
                    if let (Some((a, rays)), Some(planes)) = (aux, fb.aux.as_mut()) {
                        planes.depth[i] = rays.depth(x as u32, y as u32, a.plane);
                        planes.normal[i] = a.normal_at(bary).to_array();
                        planes.id[i] = a.id;
                    }
                }
            }
            for (v, edge) in e.iter_mut().zip(&tri.edges) {
                *v += edge.step_x;
            }
        }
    }
}
