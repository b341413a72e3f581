//! The three shading models, as fragment shaders over the original
//! triangle's barycentric coordinates. They differ only in where they call
//! [`shade`]: per triangle, per vertex, or per pixel.

use super::geometry::ObjectGeometry;
use crate::lighting::{Color, Environment, shade};
use glam::Vec3;

/// What the rasterizer calls: `begin` once per (clipped) triangle, then
/// `fragment` for each covered pixel that passes the depth test.
pub trait FragmentShader {
    fn begin(&mut self, triangle: usize, front: bool);
    fn fragment(&self, bary: Vec3) -> Color;
}

/// The two-sided rule: a back-facing fragment is lit with the negated
/// normal, if the light model is two-sided.
fn facing_normal(n: Vec3, front: bool, env: &Environment) -> Vec3 {
    if front || !env.model.two_sided { n } else { -n }
}

/// Flat: the equation once per triangle, at its centroid, with its
/// geometric normal normalize((v1 − v0) × (v2 − v0)), and with vertex
/// colors the mean of its corners' colors.
pub struct Flat<'a> {
    pub geometry: &'a ObjectGeometry,
    pub env: &'a Environment,
    pub color: Color,
}

impl FragmentShader for Flat<'_> {
    fn begin(&mut self, triangle: usize, front: bool) {
        let g = self.geometry;
        let [a, b, c] = g.triangles[triangle].map(|i| g.positions[i as usize]);
        let centroid = (a + b + c) / 3.0;
        let normal = facing_normal((b - a).cross(c - a).normalize_or_zero(), front, self.env);
        let terms = &g.terms[g.triangle_materials[triangle] as usize];
        self.color = if g.colors.is_empty() {
            shade(centroid, normal, terms, self.env)
        } else {
            // The mean of the corners' colors (their products), at the
            // centroid.
            let corners = g.triangles[triangle].map(|i| i as usize);
            shade(centroid, normal, &terms.with_vertex(&g.vertex_terms.mean(corners)), self.env)
        };
    }

    fn fragment(&self, _bary: Vec3) -> Color {
        self.color
    }
}

/// Gouraud: vertex colors (lit by the vertex stage, front and back)
/// interpolated across the triangle.
pub struct Gouraud<'a> {
    pub geometry: &'a ObjectGeometry,
    /// Per vertex: the color lit with the normal, and with its negation.
    pub colors: &'a [[Color; 2]],
    pub corners: [[Color; 2]; 3],
    pub side: usize,
}

impl FragmentShader for Gouraud<'_> {
    fn begin(&mut self, triangle: usize, front: bool) {
        self.corners = self.geometry.triangles[triangle].map(|i| self.colors[i as usize]);
        self.side = usize::from(!front);
    }

    fn fragment(&self, b: Vec3) -> Color {
        let s = self.side;
        self.corners[0][s] * b.x + self.corners[1][s] * b.y + self.corners[2][s] * b.z
    }
}

/// Phong: position and normal (and a vertex color) interpolated, the
/// normal renormalized, the equation evaluated per pixel.
pub struct Phong<'a> {
    pub geometry: &'a ObjectGeometry,
    pub env: &'a Environment,
    pub corners: [u32; 3],
    pub material: usize,
    pub front: bool,
}

impl FragmentShader for Phong<'_> {
    fn begin(&mut self, triangle: usize, front: bool) {
        self.corners = self.geometry.triangles[triangle];
        self.material = self.geometry.triangle_materials[triangle] as usize;
        self.front = front;
    }

    fn fragment(&self, b: Vec3) -> Color {
        let g = self.geometry;
        let [i, j, k] = self.corners.map(|c| c as usize);
        let p = g.positions[i] * b.x + g.positions[j] * b.y + g.positions[k] * b.z;
        let n = (g.normals[i] * b.x + g.normals[j] * b.y + g.normals[k] * b.z).normalize_or_zero();
        let terms = &g.terms[self.material];
        let n = facing_normal(n, self.front, self.env);
        if g.colors.is_empty() {
            shade(p, n, terms, self.env)
        } else {
            // The color (its products) interpolated with the normal.
            let vertex = g.vertex_terms.blend([i, j, k], b.to_array());
            shade(p, n, &terms.with_vertex(&vertex), self.env)
        }
    }
}
