//! The three shading models, as fragment shaders over the original
//! triangle's barycentric coordinates. They differ only in where they call
//! [`shade`]: per triangle, per vertex, or per pixel.
//!
//! Textures ([`crate::lighting::TextureMaps`]) are read per fragment in all
//! three, at the texture coordinates interpolated as everything else is
//! (perspective-correct unless the object says `interpolation = "screen"`),
//! with the level of detail from the fragment's 2×2 quad
//! ([`crate::texture::level_of_detail`]). Flat and Phong light the fragment
//! with its material's colors times the texels, term by term; Gouraud,
//! whose vertices were lit before any texel was known, multiplies the
//! interpolated color by the diffuse texture's texel (the fixed-function
//! pipeline's `GL_MODULATE` of the lit color).

use super::geometry::ObjectGeometry;
use crate::lighting::{Color, Environment, Material, Texels, shade};
use crate::scene::Shading;
use crate::texture::{TextureMap, level_of_detail};
use glam::{DMat4, DVec3, DVec4, Vec3};
use std::sync::Arc;

/// The barycentric coordinates, in the same triangle, of the fragment's
/// 2×2 quad: of its row's even and odd columns (`x`), and of its column's
/// even and odd rows (`y`), whether or not the triangle covers them (a
/// GPU's helper invocations). Differences across them are GL's fine
/// derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quad {
    pub x: [Vec3; 2],
    pub y: [Vec3; 2],
}

/// What the rasterizer calls: `begin` once per (clipped) triangle, then
/// `fragment` for each covered pixel that passes the depth test, with its
/// barycentric coordinates and, where a texture needs them, its quad's.
/// `None` discards the fragment (a material's alpha mask): neither its
/// color nor its depth is written.
pub trait FragmentShader {
    fn begin(&mut self, triangle: usize, front: bool);
    fn fragment(&self, bary: Vec3, quad: &dyn Fn() -> Quad) -> Option<Color>;
}

/// Whether material `m` keeps a fragment of alpha `texel` (its diffuse
/// texel's; 1 without one): glTF's alpha mode MASK keeps those whose alpha,
/// the material's times the texel's, is at least the cutoff.
fn kept(m: &Material, texel: f32) -> bool {
    m.alpha_cutoff.is_none_or(|cutoff| m.alpha * texel >= cutoff)
}

/// Whether a back face of material `m` is lit with the negated normal:
/// the light model's two-sided rule, or the material's own (glTF's
/// `doubleSided`).
fn two_sided(m: &Material, env: &Environment) -> bool {
    env.model.two_sided || m.double_sided
}

/// The texels of material `material`'s textures at a fragment of a
/// triangle with corners `corners`, if the material has a texture and the
/// object texture coordinates.
pub fn texels(
    g: &ObjectGeometry,
    material: usize,
    corners: [u32; 3],
    bary: Vec3,
    quad: &dyn Fn() -> Quad,
) -> Option<Texels> {
    let maps = &g.materials[material].maps;
    if g.uvs.is_empty() || maps.is_empty() {
        return None;
    }
    let c = corners.map(|i| g.uvs[i as usize]);
    let uv = |b: Vec3| [c[0][0] * b.x + c[1][0] * b.y + c[2][0] * b.z, c[0][1] * b.x + c[1][1] * b.y + c[2][1] * b.z];
    let at = uv(bary);
    let q = quad();
    let ([x0, x1], [y0, y1]) = (q.x.map(uv), q.y.map(uv));
    let (d_dx, d_dy) = ([x1[0] - x0[0], x1[1] - x0[1]], [y1[0] - y0[0], y1[1] - y0[1]]);
    let read = |map: &Option<TextureMap>| match map {
        None => [1.0; 4],
        Some(m) => {
            let lod = level_of_detail(m.texture.size(), d_dx, d_dy);
            m.texture.sample(g.filter, m.wrap, at, lod)
        }
    };
    let rgb = |[r, g, b, _]: [f32; 4]| Color::new(r, g, b);
    let diffuse = read(&maps.diffuse);
    // A map that is the diffuse one (glTF's base color is the ambient and
    // the diffuse color) is read once.
    let same = |m: &Option<TextureMap>| match (m, &maps.diffuse) {
        (Some(a), Some(d)) => Arc::ptr_eq(&a.texture, &d.texture) && a.wrap == d.wrap,
        _ => false,
    };
    let ambient = if same(&maps.ambient) { diffuse } else { read(&maps.ambient) };
    Some(Texels {
        emission: rgb(read(&maps.emission)),
        ambient: rgb(ambient),
        diffuse: rgb(diffuse),
        specular: rgb(read(&maps.specular)),
        alpha: diffuse[3],
    })
}

/// The two-sided rule: a back-facing fragment is lit with the negated
/// normal, if the light model (or the material) is two-sided.
fn facing_normal(n: Vec3, front: bool, two_sided: bool) -> Vec3 {
    if front || !two_sided { n } else { -n }
}

/// Flat: the equation once per triangle, at its centroid, with its
/// geometric normal normalize((v1 − v0) × (v2 − v0)), and with vertex
/// colors the mean of its corners' colors.
pub struct Flat<'a> {
    pub geometry: &'a ObjectGeometry,
    pub env: &'a Environment,
    pub color: Color,
    /// The triangle, for a textured material's fragments: its corners,
    /// material, centroid and facing normal.
    pub textured: Option<([u32; 3], usize, Vec3, Vec3)>,
    /// Whether the triangle's material keeps its fragments (without a
    /// texture, its alpha is the material's alone).
    pub kept: bool,
}

impl FragmentShader for Flat<'_> {
    fn begin(&mut self, triangle: usize, front: bool) {
        let g = self.geometry;
        let [a, b, c] = g.triangles[triangle].map(|i| g.positions[i as usize]);
        let centroid = (a + b + c) / 3.0;
        let material = g.triangle_materials[triangle] as usize;
        let two_sided = two_sided(&g.materials[material], self.env);
        let normal = facing_normal((b - a).cross(c - a).normalize_or_zero(), front, two_sided);
        let terms = &g.terms[material];
        self.kept = kept(&g.materials[material], 1.0);
        self.textured = (!g.uvs.is_empty() && !g.materials[material].maps.is_empty()).then_some((
            g.triangles[triangle],
            material,
            centroid,
            normal,
        ));
        self.color = if g.colors.is_empty() {
            shade(centroid, normal, terms, self.env)
        } else {
            // The mean of the corners' colors (their products), at the
            // centroid.
            let corners = g.triangles[triangle].map(|i| i as usize);
            shade(centroid, normal, &terms.with_vertex(&g.vertex_terms.mean(corners)), self.env)
        };
    }

    fn fragment(&self, bary: Vec3, quad: &dyn Fn() -> Quad) -> Option<Color> {
        let Some((corners, material, centroid, normal)) = self.textured else {
            return self.kept.then_some(self.color);
        };
        let g = self.geometry;
        let t = texels(g, material, corners, bary, quad).expect("a textured material");
        if !kept(&g.materials[material], t.alpha) {
            return None;
        }
        let terms = &g.terms[material];
        Some(if g.colors.is_empty() {
            shade(centroid, normal, &terms.modulated(&t), self.env)
        } else {
            let corners = corners.map(|i| i as usize);
            shade(centroid, normal, &terms.with_vertex(&g.vertex_terms.mean(corners)).modulated(&t), self.env)
        })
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
    /// The triangle's corners and material, for its texture.
    pub triangle: ([u32; 3], usize),
}

impl FragmentShader for Gouraud<'_> {
    fn begin(&mut self, triangle: usize, front: bool) {
        self.corners = self.geometry.triangles[triangle].map(|i| self.colors[i as usize]);
        self.side = usize::from(!front);
        self.triangle = (self.geometry.triangles[triangle], self.geometry.triangle_materials[triangle] as usize);
    }

    fn fragment(&self, b: Vec3, quad: &dyn Fn() -> Quad) -> Option<Color> {
        let s = self.side;
        let c = self.corners[0][s] * b.x + self.corners[1][s] * b.y + self.corners[2][s] * b.z;
        let material = &self.geometry.materials[self.triangle.1];
        match texels(self.geometry, self.triangle.1, self.triangle.0, b, quad) {
            Some(t) => kept(material, t.alpha).then_some(c * t.diffuse),
            None => kept(material, 1.0).then_some(c),
        }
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

    fn fragment(&self, b: Vec3, quad: &dyn Fn() -> Quad) -> Option<Color> {
        let g = self.geometry;
        let [i, j, k] = self.corners.map(|c| c as usize);
        let p = g.positions[i] * b.x + g.positions[j] * b.y + g.positions[k] * b.z;
        let n = (g.normals[i] * b.x + g.normals[j] * b.y + g.normals[k] * b.z).normalize_or_zero();
        let terms = &g.terms[self.material];
        let material = &g.materials[self.material];
        let n = facing_normal(n, self.front, two_sided(material, self.env));
        let texels = texels(g, self.material, self.corners, b, quad);
        if !kept(material, texels.map_or(1.0, |t| t.alpha)) {
            return None;
        }
        Some(match (g.colors.is_empty(), texels) {
            (true, None) => shade(p, n, terms, self.env),
            (true, Some(t)) => shade(p, n, &terms.modulated(&t), self.env),
            (false, t) => {
                // The color (its products) interpolated with the normal.
                let vertex = terms.with_vertex(&g.vertex_terms.blend([i, j, k], b.to_array()));
                shade(p, n, &t.map_or(vertex.clone(), |t| vertex.modulated(&t)), self.env)
            }
        })
    }
}

/// The rays through the sample centres of a frame, for the extra outputs'
/// depth: the eye's distance along the view axis to where the ray meets the
/// triangle's plane, in f64. That is the surface drawn, exactly; the depth
/// buffer holds it only as the rasterizer's snapped vertices give it (4e-5
/// relative on a plane at 50°, measured against the ray–plane formula).
///
/// Over a plane the depth is affine in the sample's column and row under
/// an orthographic projection, and its reciprocal is under a perspective
/// one: with the ray r(x, y) = r0 + x·rx + y·ry scaled to unit length
/// along the view axis, a plane through a with normal n is met at depth
/// d = n·(a − eye) / n·r. So each triangle's depth is three coefficients
/// ([`SurfaceDepth`]), and each sample's two multiply-adds (and a division).
#[derive(Clone, Copy, Debug)]
pub struct Rays {
    /// Perspective: the ray at sample (0, 0) and its steps per column and
    /// row, each with a unit component along the view axis. Orthographic:
    /// the ray's origin on the near plane, and its steps.
    at: DVec3,
    dx: DVec3,
    dy: DVec3,
    eye: DVec3,
    forward: DVec3,
    /// A perspective projection (else orthographic).
    perspective: bool,
}

/// One plane's depth over the samples ([`Rays`]): affine, or its
/// reciprocal affine.
#[derive(Clone, Copy, Debug, Default)]
pub struct SurfaceDepth {
    at: f64,
    dx: f64,
    dy: f64,
    reciprocal: bool,
}

impl SurfaceDepth {
    /// The depth at sample (x, y).
    #[inline]
    pub fn at(&self, x: u32, y: u32) -> f32 {
        let v = (self.at + self.dx * f64::from(x)) + self.dy * f64::from(y);
        (if self.reciprocal { 1.0 / v } else { v }) as f32
    }

    /// [`SurfaceDepth::at`] of eight samples, the same operations lane by
    /// lane (written for the compiler to vectorize).
    #[inline(always)]
    pub fn at_lanes(&self, xy: [(u32, u32); 8]) -> [f32; 8] {
        let mut v = [0f64; 8];
        for i in 0..8 {
            v[i] = (self.at + self.dx * f64::from(xy[i].0)) + self.dy * f64::from(xy[i].1);
        }
        let mut d = [0f32; 8];
        for i in 0..8 {
            d[i] = if self.reciprocal { (1.0 / v[i]) as f32 } else { v[i] as f32 };
        }
        d
    }
}

impl Rays {
    /// The rays of a `width × height` sample grid, from the inverse of the
    /// clip transform (of positions in the frame's coordinates), the eye
    /// and the unit view direction in the same coordinates.
    pub fn new(world_from_clip: DMat4, width: u32, height: u32, eye: DVec3, forward: DVec3, perspective: bool) -> Rays {
        // The centre of sample (x, y) on the near plane.
        let near = |x: f64, y: f64| {
            let ndc = DVec4::new(
                (x + 0.5) / f64::from(width) * 2.0 - 1.0,
                1.0 - (y + 0.5) / f64::from(height) * 2.0,
                -1.0,
                1.0,
            );
            let h = world_from_clip * ndc;
            h.truncate() / h.w
        };
        let (p, px, py) = (near(0.0, 0.0), near(1.0, 0.0), near(0.0, 1.0));
        if perspective {
            // The near plane's points are affine in (x, y); rays to them,
            // divided by the near plane's distance, have a unit depth.
            let k = 1.0 / (p - eye).dot(forward);
            Rays { at: (p - eye) * k, dx: (px - p) * k, dy: (py - p) * k, eye, forward, perspective }
        } else {
            Rays { at: p, dx: px - p, dy: py - p, eye, forward, perspective }
        }
    }

    /// The depth of the plane through `a` with normal `n` over the samples.
    /// (Inlined: the fast path's shading calls it per visible triangle.)
    #[inline(always)]
    pub fn surface(&self, (a, n): (DVec3, DVec3)) -> SurfaceDepth {
        if self.perspective {
            // 1 / d = n·r(x, y) / n·(a − eye).
            let k = 1.0 / n.dot(a - self.eye);
            SurfaceDepth { at: n.dot(self.at) * k, dx: n.dot(self.dx) * k, dy: n.dot(self.dy) * k, reciprocal: true }
        } else {
            // From the ray's origin o(x, y) along the view axis: d = (o −
            // eye)·forward + n·(a − o) / n·forward.
            let m = 1.0 / n.dot(self.forward);
            SurfaceDepth {
                at: (self.at - self.eye).dot(self.forward) + n.dot(a - self.at) * m,
                dx: self.dx.dot(self.forward) - n.dot(self.dx) * m,
                dy: self.dy.dot(self.forward) - n.dot(self.dy) * m,
                reciprocal: false,
            }
        }
    }

    /// The depth at sample (x, y) of the plane through `a` with normal `n`.
    pub fn depth(&self, x: u32, y: u32, plane: (DVec3, DVec3)) -> f32 {
        self.surface(plane).at(x, y)
    }
}

/// What a triangle's fragments give the extra outputs
/// ([`crate::framebuffer::Aux`]): the definition, which the fast path
/// follows. The normal is the interpolated vertex normal (flat: the face
/// normal), renormalized, negated on the back of a two-sided surface, as
/// the lighting used it; the depth is [`Rays::depth`] of its plane.
#[derive(Clone, Copy, Debug)]
pub struct AuxTriangle {
    /// Each corner's normal, facing as the two-sided rule says; for flat
    /// shading all three the face normal.
    pub normals: [Vec3; 3],
    /// The triangle's index in the frame's count plus one
    /// ([`Aux::id`](crate::framebuffer::Aux::id)).
    pub id: u32,
    /// A corner and the (unnormalized) normal of its plane, in f64.
    pub plane: (DVec3, DVec3),
}

impl AuxTriangle {
    /// Triangle `t` of an object (geometry `g`) whose first triangle is
    /// `first` in the frame's count, facing `front`. (Its vertices are
    /// `vertices`, as the caller has them at hand.)
    pub fn new(g: &ObjectGeometry, vertices: [u32; 3], first: u32, t: usize, front: bool, env: &Environment) -> Self {
        let corners = vertices.map(|i| i as usize);
        let p = corners.map(|i| g.positions[i]);
        let normals = match g.shading {
            Shading::Flat => [(p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero(); 3],
            _ => corners.map(|i| g.normals[i]),
        };
        let material = &g.materials[g.triangle_materials[t] as usize];
        let side = if front || !two_sided(material, env) { 1.0 } else { -1.0 };
        let [a, b, c] = p.map(|p| p.as_dvec3());
        AuxTriangle { normals: normals.map(|n| n * side), id: first + t as u32 + 1, plane: (a, (b - a).cross(c - a)) }
    }

    /// The normal at barycentric coordinates `b`.
    #[inline]
    pub fn normal_at(&self, b: Vec3) -> Vec3 {
        ((self.normals[0] * b.x + self.normals[1] * b.y) + self.normals[2] * b.z).normalize_or_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`Rays::depth`] is where the ray through the sample's centre (from
    /// the near plane's point to the far plane's, by the inverse
    /// projection) meets the plane, in both projections.
    #[test]
    fn depth_is_the_ray_plane_intersection() {
        let eye = DVec3::new(0.3, 0.2, 5.0);
        let view = DMat4::look_at_rh(eye, DVec3::ZERO, DVec3::Y);
        let forward = (DVec3::ZERO - eye).normalize();
        let plane = (DVec3::new(0.1, -0.2, -1.0), DVec3::new(0.2, 0.7, 0.5));
        for (projection, perspective) in [
            (DMat4::perspective_rh_gl(0.8, 1.5, 0.5, 40.0), true),
            (DMat4::orthographic_rh_gl(-3.0, 3.0, -2.0, 2.0, 0.5, 40.0), false),
        ] {
            let inverse = (projection * view).inverse();
            let rays = Rays::new(inverse, 300, 200, eye, forward, perspective);
            for (x, y) in [(0, 0), (64, 128), (127, 191), (100, 150), (299, 0), (299, 199)] {
                let ndc = |z: f64| {
                    let h =
                        inverse * DVec4::new((x as f64 + 0.5) / 150.0 - 1.0, 1.0 - (y as f64 + 0.5) / 100.0, z, 1.0);
                    h.truncate() / h.w
                };
                let (p, q) = (ndc(-1.0), ndc(1.0));
                let t = (plane.0 - p).dot(plane.1) / (q - p).dot(plane.1);
                let want = (p + (q - p) * t - eye).dot(forward);
                let got = f64::from(rays.depth(x, y, plane));
                assert!((got - want).abs() <= 1e-6 * want.abs(), "({x}, {y}): {got} against {want}");
            }
            let surface = rays.surface(plane);
            let xy = [(0, 0), (64, 128), (127, 191), (100, 150), (299, 0), (299, 199), (3, 7), (250, 11)];
            let lanes = surface.at_lanes(xy);
            for (i, (x, y)) in xy.into_iter().enumerate() {
                assert_eq!(lanes[i].to_bits(), surface.at(x, y).to_bits(), "lane {i}: the same bits as one at a time");
            }
        }
    }
}
