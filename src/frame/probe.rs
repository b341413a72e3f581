//! Which fragment a sample shows, found the way the reference path draws:
//! every triangle in order, clipped, set up and culled the same way, with
//! the same coverage rule and depth test, at one sample only.

use super::Frame;
use crate::pipeline::clip::clip_triangle;
use crate::pipeline::setup::setup;
use crate::pipeline::vertex;
use crate::scene::Interpolation;
use glam::Vec3;

/// The front-most fragment at a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    /// Index of the object among the scene's objects, in file order.
    pub object: usize,
    /// Index of the triangle in its object's mesh ([`crate::Mesh::triangles`]).
    pub triangle: usize,
    /// Barycentric coordinates in the original triangle.
    pub bary: Vec3,
    /// Whether the triangle winds counter-clockwise on screen.
    pub front: bool,
    /// Window depth in 0..1: 0 at the near plane, 1 at the far; less is nearer.
    pub depth: f32,
}

impl Frame {
    /// The fragment that wins sample (x, y) of the sample grid, if any.
    pub fn probe(&self, x: u32, y: u32) -> Option<Probe> {
        let (w, h) = self.sample_grid();
        let mut best: Option<Probe> = None;
        for (o, g) in self.objects.iter().enumerate() {
            let clip = vertex::clip_positions(g, self.clip_from_world);
            let perspective = g.interpolation == Interpolation::Perspective;
            for (t, tri) in g.triangles.iter().enumerate() {
                clip_triangle(tri.map(|i| clip[i as usize]), !perspective, (w, h), |piece| {
                    let Some(s) = setup(piece, w, h, perspective) else { return };
                    let culled = g.cull.culls(s.front);
                    let (x, y) = (i64::from(x), i64::from(y));
                    if culled || !(s.x0..=s.x1).contains(&x) || !(s.y0..=s.y1).contains(&y) || !s.covers(x, y) {
                        return;
                    }
                    let e = s.edges.map(|edge| edge.at(x, y));
                    let depth = s.depth_at(x, y);
                    if depth < best.map_or(1.0, |b| b.depth) {
                        best = Some(Probe { object: o, triangle: t, bary: s.barycentrics(e), front: s.front, depth });
                    }
                });
            }
        }
        best
    }
}
