//! Surfaces with analytic normals: the sphere, torus, cylinder, cone and
//! bicubic Bézier patches, tessellated into meshes whose normals come from
//! the surface's equation, not from averaging faces.
//!
//! Each surface is a map p(u, v) from a rectangle of parameters, with its
//! partial derivatives written out. A vertex's normal is
//! `n = ∂p/∂u × ∂p/∂v`, normalized. Where the cross product vanishes (a
//! sphere's poles, a cone's apex, a cap's centre, the teapot's lid and
//! bottom centres, where a whole edge of the parameter rectangle maps to
//! one point) the normal is its limit as the parameters approach the edge
//! from inside: if `∂p/∂v` vanishes along `u = u₀`, then near it
//! `∂p/∂v ≈ (u − u₀) ∂²p/∂u∂v`, so `n → ±(∂p/∂u × ∂²p/∂u∂v)`, the sign
//! that of `u − u₀` (and likewise with the roles of u and v swapped).
//! Where that limit depends on the other parameter (a cone's apex: each
//! generator line has its own normal), the edge has one vertex per segment,
//! at the middle of the segment; where it does not (a sphere's pole), one
//! vertex.
//!
//! Sphere, cylinder and cone are centred at the origin with their axis
//! along y (height from −h/2 to h/2, a cone's apex up); the torus lies in
//! the xz plane around y. Triangles wind counter-clockwise seen from
//! outside. `segments = [U, V]`: U around (or along a patch's u), V along
//! (stacks, rings, or a patch's v).
//!
//! The mesh carries the normals as a file's normals (one per vertex of the
//! parameter grid, indexed per corner), so `[render] normals = "auto"`
//! uses them and `"computed"` averages the faces as for any mesh: shared
//! positions are shared indices (a sphere's seam and poles, a torus's two
//! seams, the points where Bézier patches meet), so the faces around them
//! average.

use super::bpt::Patch;
use super::{FileNormals, Mesh, MeshError, NO_MATERIAL};
use glam::DVec3;
use std::collections::HashMap;
use std::f64::consts::TAU;
#[cfg(test)]
use std::path::Path;
use std::path::PathBuf;

/// The most triangles a surface may be tessellated into, checked before
/// anything is allocated.
pub const MAX_SURFACE_TRIANGLES: u64 = 16_000_000;

/// A surface, as an `[[object]]`'s `surface = { type = … }` gives it.
/// Every `segments` is `[U, V]`: around (or along a patch's u), and along
/// (stacks, rings, or a patch's v).
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// A sphere around the origin, poles on ±y.
    Sphere {
        /// Its radius, > 0.
        radius: f64,
        /// Around (≥ 3) and pole to pole (≥ 2).
        segments: [u32; 2],
    },
    /// A torus in the xz plane, around y.
    Torus {
        /// The radius of the tube's centre circle, > `minor`.
        major: f64,
        /// The tube's radius, > 0.
        minor: f64,
        /// Around the axis (≥ 3) and around the tube (≥ 3).
        segments: [u32; 2],
    },
    /// A cylinder around y, from y = −height/2 to height/2.
    Cylinder {
        /// Its radius, > 0.
        radius: f64,
        /// Its height, > 0.
        height: f64,
        /// Whether two flat disks close it.
        caps: bool,
        /// Around (≥ 3) and along (≥ 1).
        segments: [u32; 2],
    },
    /// A cone around y, its apex at y = height/2, its base at −height/2.
    Cone {
        /// The base's radius, > 0.
        radius: f64,
        /// Its height, > 0.
        height: f64,
        /// Whether a flat disk closes the base.
        caps: bool,
        /// Around (≥ 3) and from apex to base (≥ 1).
        segments: [u32; 2],
    },
    /// Bicubic Bézier patches from a BPT file ([`super::bpt`]).
    Bezier {
        /// The BPT file.
        file: PathBuf,
        /// Per patch, along its u (≥ 1) and its v (≥ 1).
        segments: [u32; 2],
    },
}

impl Surface {
    /// The surface's type as the scene file names it.
    pub fn kind(&self) -> &'static str {
        match self {
            Surface::Sphere { .. } => "sphere",
            Surface::Torus { .. } => "torus",
            Surface::Cylinder { .. } => "cylinder",
            Surface::Cone { .. } => "cone",
            Surface::Bezier { .. } => "bezier",
        }
    }

    /// The fewest segments the type takes, `[U, V]`.
    pub fn min_segments(kind: &str) -> [u32; 2] {
        match kind {
            "sphere" => [3, 2],
            "torus" => [3, 3],
            "cylinder" | "cone" => [3, 1],
            _ => [1, 1],
        }
    }

    /// The default segments of the type, `[U, V]`.
    pub fn default_segments(kind: &str) -> [u32; 2] {
        match kind {
            "sphere" => [32, 16],
            "torus" => [48, 24],
            "cylinder" => [32, 1],
            "cone" => [32, 8],
            _ => [8, 8],
        }
    }

    /// How many triangles the surface is tessellated into (a bound, in
    /// u64, before anything is built), with `patches` the number of Bézier
    /// patches.
    pub fn triangle_count(&self, patches: u64) -> u64 {
        let grid = |[u, v]: [u32; 2]| 2 * u64::from(u) * u64::from(v);
        match self {
            Surface::Sphere { segments, .. } | Surface::Torus { segments, .. } => grid(*segments),
            Surface::Cylinder { segments, caps, .. } | Surface::Cone { segments, caps, .. } => {
                grid(*segments) + if *caps { 2 * u64::from(segments[0]) } else { 0 }
            }
            Surface::Bezier { segments, .. } => patches * grid(*segments),
        }
    }

    /// The surface tessellated, with each normal's parameters.
    pub fn tessellate(&self) -> Result<Tessellation, MeshError> {
        let mut t = Builder::default();
        match *self {
            Surface::Sphere { radius, segments } => t.grid(&Sphere { radius }, segments, Seams::AROUND_AND_POLES),
            Surface::Torus { major, minor, segments } => {
                t.grid(&Torus { major, minor }, segments, Seams { u: true, v: true, ..Seams::default() })
            }
            Surface::Cylinder { radius, height, caps, segments } => {
                t.grid(&Cylinder { radius, height }, segments, Seams { u: true, ..Seams::default() });
                if caps {
                    t.cap(radius, height / 2.0, segments[0], true);
                    t.cap(radius, -height / 2.0, segments[0], false);
                }
            }
            Surface::Cone { radius, height, caps, segments } => {
                t.grid(&Cone { radius, height }, segments, Seams { u: true, apex: true, ..Seams::default() });
                if caps {
                    t.cap(radius, -height / 2.0, segments[0], false);
                }
            }
            Surface::Bezier { ref file, segments } => {
                let patches = super::bpt::load(file)?;
                let count = self.triangle_count(patches.len() as u64);
                if count > MAX_SURFACE_TRIANGLES {
                    return Err(MeshError::at(
                        file,
                        format!("segments {segments:?} make {count} triangles, more than {MAX_SURFACE_TRIANGLES}"),
                    ));
                }
                for patch in &patches {
                    t.grid(patch, segments, Seams::default());
                }
                t.weld();
            }
        }
        Ok(t.finish())
    }
}

/// A tessellated surface: the mesh, and for each of its normals
/// (`mesh.normals`' vectors) the surface's parameters there.
#[derive(Clone, Debug)]
pub struct Tessellation {
    /// The mesh, its normals the surface's own.
    pub mesh: Mesh,
    /// Per normal: which part of the surface it is on (a Bézier patch's
    /// index, or for a cylinder or cone 0 for the side, 1 for the top cap
    /// and 2 for the bottom), and its parameters (u, v) there.
    pub params: Vec<(u32, [f64; 2])>,
}

/// A parametric surface over `[0, 1]²`, with its derivatives.
trait Parametric {
    /// The point, ∂p/∂u, ∂p/∂v and ∂²p/∂u∂v at (u, v).
    fn eval(&self, u: f64, v: f64) -> [DVec3; 4];
}

/// The unit normal ∂p/∂u × ∂p/∂v at (u, v), or its limit where that
/// vanishes (see the module's documentation); zero if even the limit does.
fn normal_at(s: &dyn Parametric, u: f64, v: f64) -> DVec3 {
    let [_, pu, pv, puv] = s.eval(u, v);
    let scale = pu.length().max(pv.length()).max(puv.length());
    let n = pu.cross(pv);
    // Relative to the derivatives' size: exact zeros where an edge
    // collapses, rounding-level values where patches' control points
    // coincide up to their last bits.
    let tiny = 1e-9 * scale;
    if n.length() > tiny * scale {
        return n.normalize();
    }
    // Approached from inside the parameter square: the sign of u − u₀.
    let inward = |t: f64| if t < 0.5 { 1.0 } else { -1.0 };
    let limit = if pv.length() <= tiny {
        pu.cross(puv) * inward(u)
    } else if pu.length() <= tiny {
        puv.cross(pv) * inward(v)
    } else {
        DVec3::ZERO
    };
    limit.normalize_or_zero()
}

/// Which edges of a grid's parameter square are joined or collapsed.
#[derive(Clone, Copy, Default)]
struct Seams {
    /// u = 1 is u = 0 (around a sphere, torus, cylinder, cone).
    u: bool,
    /// v = 1 is v = 0 (around a torus's tube).
    v: bool,
    /// v = 0 and v = 1 are each one point whose normal does not depend on
    /// u (a sphere's poles): one vertex each.
    poles: bool,
    /// v = 0 is one point whose normal depends on u (a cone's apex): one
    /// vertex per segment, at its middle.
    apex: bool,
}

impl Seams {
    const AROUND_AND_POLES: Seams = Seams { u: true, v: false, poles: true, apex: false };
}

/// Builds a tessellation: positions (shared where the grid's seams join),
/// normals (one per grid vertex) and triangles.
#[derive(Default)]
struct Builder {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    params: Vec<(u32, [f64; 2])>,
    /// Per normal, its position.
    position_of: Vec<u32>,
    /// Triangles as normal indices.
    triangles: Vec<[u32; 3]>,
    /// The part the next grid is.
    part: u32,
}

impl Builder {
    /// A vertex at (u, v) of `s`: its position (or `shared`'s), its normal.
    fn vertex(&mut self, s: &dyn Parametric, u: f64, v: f64, shared: Option<u32>) -> u32 {
        let position = shared.unwrap_or_else(|| {
            self.positions.push(s.eval(u, v)[0]);
            (self.positions.len() - 1) as u32
        });
        self.normals.push(normal_at(s, u, v));
        self.params.push((self.part, [u, v]));
        self.position_of.push(position);
        (self.normals.len() - 1) as u32
    }

    /// The grid of `[nu, nv]` segments over `s`, joined as `seams` says.
    fn grid(&mut self, s: &dyn Parametric, [nu, nv]: [u32; 2], seams: Seams) {
        let (cols, rows) = (nu as usize + 1, nv as usize + 1);
        let param = |i: usize, n: u32| i as f64 / f64::from(n);
        // ids[row][col]: the vertex (normal index) at grid point (col, row).
        let mut ids = vec![vec![0u32; cols]; rows];
        let mut poles: [Option<u32>; 2] = [None, None];
        for row in 0..rows {
            if seams.apex && row == 0 {
                continue; // the apex's vertices are made below, one per segment
            }
            for col in 0..cols {
                ids[row][col] = if seams.u && col == cols - 1 {
                    ids[row][0]
                } else if seams.v && row == rows - 1 {
                    ids[0][col]
                } else if seams.poles && (row == 0 || row == rows - 1) {
                    let end = usize::from(row != 0);
                    match poles[end] {
                        Some(id) => id,
                        None => *poles[end].insert(self.vertex(s, 0.0, param(row, nv), None)),
                    }
                } else {
                    self.vertex(s, param(col, nu), param(row, nv), None)
                };
            }
        }
        // A cone's apex: one point, a vertex per segment at its middle.
        let mut apex = Vec::new();
        if seams.apex {
            let mut at = None;
            for col in 0..nu {
                let id = self.vertex(s, (f64::from(col) + 0.5) / f64::from(nu), 0.0, at);
                at = Some(self.position_of[id as usize]);
                apex.push(id);
            }
        }
        for row in 0..rows - 1 {
            for col in 0..cols - 1 {
                let [a, b, c, d] = [ids[row][col], ids[row][col + 1], ids[row + 1][col + 1], ids[row + 1][col]];
                if seams.apex && row == 0 {
                    self.triangles.push([apex[col], c, d]);
                } else {
                    self.quad([a, b, c, d]);
                }
            }
        }
        self.part += 1;
    }

    /// Two triangles of a quad (corners in order round it), leaving out
    /// one whose corners share a position (where an edge collapses).
    fn quad(&mut self, [a, b, c, d]: [u32; 4]) {
        for t in [[a, b, c], [a, c, d]] {
            let [p, q, r] = t.map(|i| self.position_of[i as usize]);
            if p != q && q != r && p != r {
                self.triangles.push(t);
            }
        }
    }

    /// A flat disk of `radius` at height `y`, facing up (`top`) or down, as
    /// a fan of `segments` triangles around one centre vertex.
    fn cap(&mut self, radius: f64, y: f64, segments: u32, top: bool) {
        let disk = Disk { radius, y, top };
        let centre = self.vertex(&disk, 0.0, 0.0, None);
        let rim: Vec<u32> =
            (0..segments).map(|c| self.vertex(&disk, f64::from(c) / f64::from(segments), 1.0, None)).collect();
        for c in 0..segments as usize {
            let next = rim[(c + 1) % rim.len()];
            self.triangles.push([centre, next, rim[c]]);
        }
        self.part += 1;
    }

    /// Merges positions that coincide (to 1e-9 of the surface's size),
    /// where patches meet: each patch evaluates its own edge, and their
    /// last bits may differ.
    fn weld(&mut self) {
        let (lo, hi) =
            self.positions.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| (l.min(*p), h.max(*p)));
        let eps = 1e-9 * (hi - lo).max_element().max(f64::MIN_POSITIVE);
        let cell = |p: DVec3| (p / eps).round().as_i64vec3();
        let mut grid: HashMap<glam::I64Vec3, u32> = HashMap::new();
        let mut kept: Vec<DVec3> = Vec::new();
        let mut remap = Vec::with_capacity(self.positions.len());
        for &p in &self.positions {
            let c = cell(p);
            let mut found = None;
            'near: for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(&k) = grid.get(&(c + glam::I64Vec3::new(dx, dy, dz))) {
                            if (kept[k as usize] - p).length() <= eps {
                                found = Some(k);
                                break 'near;
                            }
                        }
                    }
                }
            }
            let k = found.unwrap_or_else(|| {
                kept.push(p);
                grid.insert(c, (kept.len() - 1) as u32);
                (kept.len() - 1) as u32
            });
            remap.push(k);
        }
        self.positions = kept;
        for p in &mut self.position_of {
            *p = remap[*p as usize];
        }
        let position_of = &self.position_of;
        self.triangles.retain(|t| {
            let [p, q, r] = t.map(|i| position_of[i as usize]);
            p != q && q != r && p != r
        });
    }

    fn finish(self) -> Tessellation {
        let triangles: Vec<[u32; 3]> = self.triangles.iter().map(|t| t.map(|i| self.position_of[i as usize])).collect();
        let mesh = Mesh {
            positions: self.positions,
            triangle_materials: vec![NO_MATERIAL; triangles.len()],
            triangles,
            normals: Some(FileNormals { normals: self.normals, corners: self.triangles }),
            ..Mesh::default()
        };
        Tessellation { mesh, params: self.params }
    }
}

/// p = r (sin θ cos φ, cos θ, sin θ sin φ), φ = 2π u, θ = π v.
struct Sphere {
    radius: f64,
}

impl Parametric for Sphere {
    fn eval(&self, u: f64, v: f64) -> [DVec3; 4] {
        let (phi, theta) = (TAU * u, std::f64::consts::PI * v);
        let (sp, cp, st, ct) = (phi.sin(), phi.cos(), theta.sin(), theta.cos());
        let (du, dv) = (TAU, std::f64::consts::PI);
        let r = self.radius;
        [
            r * DVec3::new(st * cp, ct, st * sp),
            r * du * DVec3::new(-st * sp, 0.0, st * cp),
            r * dv * DVec3::new(ct * cp, -st, ct * sp),
            r * du * dv * DVec3::new(-ct * sp, 0.0, ct * cp),
        ]
    }
}

/// p = ((R + r cos ψ) cos φ, −r sin ψ, (R + r cos ψ) sin φ), φ = 2π u,
/// ψ = 2π v.
struct Torus {
    major: f64,
    minor: f64,
}

impl Parametric for Torus {
    fn eval(&self, u: f64, v: f64) -> [DVec3; 4] {
        let (phi, psi) = (TAU * u, TAU * v);
        let (sp, cp, ss, cs) = (phi.sin(), phi.cos(), psi.sin(), psi.cos());
        let (big, r) = (self.major, self.minor);
        let ring = big + r * cs;
        [
            DVec3::new(ring * cp, -r * ss, ring * sp),
            TAU * DVec3::new(-ring * sp, 0.0, ring * cp),
            TAU * DVec3::new(-r * ss * cp, -r * cs, -r * ss * sp),
            TAU * TAU * DVec3::new(r * ss * sp, 0.0, -r * ss * cp),
        ]
    }
}

/// p = (r cos φ, h/2 − h v, r sin φ), φ = 2π u.
struct Cylinder {
    radius: f64,
    height: f64,
}

impl Parametric for Cylinder {
    fn eval(&self, u: f64, v: f64) -> [DVec3; 4] {
        let phi = TAU * u;
        let (sp, cp) = (phi.sin(), phi.cos());
        let (r, h) = (self.radius, self.height);
        [
            DVec3::new(r * cp, h / 2.0 - h * v, r * sp),
            TAU * DVec3::new(-r * sp, 0.0, r * cp),
            DVec3::new(0.0, -h, 0.0),
            DVec3::ZERO,
        ]
    }
}

/// p = (v r cos φ, h/2 − h v, v r sin φ), φ = 2π u: the apex at v = 0.
struct Cone {
    radius: f64,
    height: f64,
}

impl Parametric for Cone {
    fn eval(&self, u: f64, v: f64) -> [DVec3; 4] {
        let phi = TAU * u;
        let (sp, cp) = (phi.sin(), phi.cos());
        let (r, h) = (self.radius, self.height);
        [
            DVec3::new(v * r * cp, h / 2.0 - h * v, v * r * sp),
            TAU * v * r * DVec3::new(-sp, 0.0, cp),
            DVec3::new(r * cp, -h, r * sp),
            TAU * r * DVec3::new(-sp, 0.0, cp),
        ]
    }
}

/// A disk at height y: p = (v r cos φ, y, ±v r sin φ), φ = 2π u, facing up
/// (+) or down (−); the centre at v = 0.
struct Disk {
    radius: f64,
    y: f64,
    top: bool,
}

impl Parametric for Disk {
    fn eval(&self, u: f64, v: f64) -> [DVec3; 4] {
        let phi = TAU * u;
        let s = if self.top { 1.0 } else { -1.0 };
        let (sp, cp) = (phi.sin(), phi.cos());
        let r = self.radius;
        [
            DVec3::new(v * r * cp, self.y, s * v * r * sp),
            TAU * v * r * DVec3::new(-sp, 0.0, s * cp),
            r * DVec3::new(cp, 0.0, s * sp),
            TAU * r * DVec3::new(-sp, 0.0, s * cp),
        ]
    }
}

impl Parametric for Patch {
    fn eval(&self, u: f64, v: f64) -> [DVec3; 4] {
        self.eval(u, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form unit normal of `s` at part `part`, parameters (u, v).
    fn closed_form(s: &Surface, part: u32, [u, v]: [f64; 2]) -> DVec3 {
        let (phi, along) = (TAU * u, v);
        match *s {
            Surface::Sphere { .. } => {
                let theta = std::f64::consts::PI * along;
                DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin())
            }
            Surface::Torus { .. } => {
                let psi = TAU * along;
                DVec3::new(psi.cos() * phi.cos(), -psi.sin(), psi.cos() * phi.sin())
            }
            Surface::Cylinder { .. } => match part {
                0 => DVec3::new(phi.cos(), 0.0, phi.sin()),
                1 => DVec3::Y,
                _ => -DVec3::Y,
            },
            Surface::Cone { radius, height, .. } => match part {
                0 => DVec3::new(height * phi.cos(), radius, height * phi.sin()).normalize(),
                _ => -DVec3::Y,
            },
            Surface::Bezier { .. } => unreachable!("checked by finite differences"),
        }
    }

    fn surfaces(segments: [u32; 2]) -> Vec<Surface> {
        vec![
            Surface::Sphere { radius: 1.5, segments },
            Surface::Torus { major: 1.0, minor: 0.3, segments },
            Surface::Cylinder { radius: 0.5, height: 2.0, caps: true, segments },
            Surface::Cone { radius: 1.0, height: 2.0, caps: true, segments },
        ]
    }

    /// Every normal equals the closed form at its parameters, every
    /// triangle faces the way its corners' normals do, and the positions
    /// of a closed surface are shared across its seams.
    fn check(s: &Surface) {
        let t = s.tessellate().unwrap();
        let n = t.mesh.normals.as_ref().unwrap();
        assert_eq!(n.normals.len(), t.params.len());
        for (i, (&normal, &(part, uv))) in n.normals.iter().zip(&t.params).enumerate() {
            let want = closed_form(s, part, uv);
            assert!((normal - want).length() < 1e-6, "{s:?}: normal {i} at {uv:?} is {normal}, closed form {want}");
        }
        assert_eq!(t.mesh.triangles.len(), n.corners.len());
        assert!(t.mesh.triangles.len() as u64 <= s.triangle_count(0));
        for (tri, corners) in t.mesh.triangles.iter().zip(&n.corners) {
            let [a, b, c] = tri.map(|i| t.mesh.positions[i as usize]);
            let facet = (b - a).cross(c - a);
            assert!(facet.length() > 0.0, "{s:?}: a degenerate triangle");
            let mean: DVec3 = corners.iter().map(|&k| n.normals[k as usize]).sum();
            assert!(facet.dot(mean) > 0.0, "{s:?}: a triangle winds against its normals");
        }
    }

    #[test]
    fn normals_equal_the_closed_forms_at_every_segment_count() {
        for u in [3, 4, 5, 7, 12, 32, 100, 256] {
            for v in [1, 2, 3, 8, 31, 256] {
                for s in surfaces([u, v]) {
                    let [min_u, min_v] = Surface::min_segments(s.kind());
                    if u >= min_u && v >= min_v {
                        check(&s);
                    }
                }
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
        /// Any segment count from 3 to 256 (V from 1 where the type takes
        /// it), any size.
        #[test]
        fn normals_equal_the_closed_forms_for_any_segments(u in 3u32..=256, v in 1u32..=256, size in 0.01f64..100.0) {
            let segments = [u, v];
            let shapes = [
                Surface::Sphere { radius: size, segments: [u, v.max(2)] },
                Surface::Torus { major: size, minor: size * 0.4, segments: [u, v.max(3)] },
                Surface::Cylinder { radius: size, height: 2.0 * size, caps: v % 2 == 0, segments },
                Surface::Cone { radius: size, height: 3.0 * size, caps: true, segments },
            ];
            for s in &shapes {
                check(s);
            }
        }
    }

    #[test]
    fn seams_and_poles_share_positions() {
        let sphere = Surface::Sphere { radius: 1.0, segments: [12, 8] }.tessellate().unwrap().mesh;
        // Two poles and 12 around on each of the 7 inner rings.
        assert_eq!(sphere.positions.len(), 2 + 12 * 7);
        assert_eq!(sphere.triangles.len(), 2 * 12 * 7);
        let torus = Surface::Torus { major: 1.0, minor: 0.3, segments: [12, 8] }.tessellate().unwrap().mesh;
        assert_eq!((torus.positions.len(), torus.triangles.len()), (12 * 8, 2 * 12 * 8));
        let cone = Surface::Cone { radius: 1.0, height: 2.0, caps: false, segments: [12, 3] }.tessellate().unwrap();
        // One apex position with a normal per segment.
        assert_eq!(cone.mesh.positions.len(), 1 + 12 * 3);
        assert_eq!(cone.mesh.normals.unwrap().normals.len(), 12 + 12 * 3);
    }

    /// A Bézier patch's normals against central differences of its points,
    /// and at its collapsed edges against the normal just inside them.
    #[test]
    fn bezier_normals_agree_with_finite_differences() {
        let text = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/teapot.bpt")).unwrap();
        let patches = super::super::bpt::parse(Path::new("teapot.bpt"), &text).unwrap();
        let h = 1e-6;
        let mut degenerate = 0;
        for (k, patch) in patches.iter().enumerate() {
            let p = |u: f64, v: f64| patch.eval(u, v)[0];
            for i in 0..=8 {
                for j in 0..=8 {
                    let (u, v) = (f64::from(i) / 8.0, f64::from(j) / 8.0);
                    let n = normal_at(patch, u, v);
                    // One-sided at the square's edges, central inside.
                    let (u0, u1) = ((u - h).max(0.0), (u + h).min(1.0));
                    let (v0, v1) = ((v - h).max(0.0), (v + h).min(1.0));
                    let pu = (p(u1, v) - p(u0, v)) / (u1 - u0);
                    let pv = (p(u, v1) - p(u, v0)) / (v1 - v0);
                    let fd = pu.cross(pv);
                    if fd.length() > 1e-6 {
                        let want = fd.normalize();
                        assert!((n - want).length() < 1e-4, "patch {k} at ({u}, {v}): {n} against {want}");
                    } else {
                        // A collapsed edge: the limit, as seen from inside.
                        degenerate += 1;
                        let (ui, vi) = (u + (0.5 - u).signum() * 1e-4, v + (0.5 - v).signum() * 1e-4);
                        let inside = normal_at(patch, ui, vi);
                        assert!(
                            n.length() > 0.99 && (n - inside).length() < 1e-2,
                            "patch {k} at ({u}, {v}): {n}, {inside}"
                        );
                    }
                }
            }
        }
        // The lid's and the bottom's centres.
        assert!(degenerate > 0);
    }

    #[test]
    fn the_teapot_welds_where_patches_meet() {
        let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/teapot.bpt"));
        let t = Surface::Bezier { file: path, segments: [4, 4] }.tessellate().unwrap();
        // 32 patches of 5×5 grid points, far fewer positions once welded.
        let normals = t.mesh.normals.as_ref().unwrap();
        assert_eq!(normals.normals.len(), 32 * 25);
        assert!(t.mesh.positions.len() < 32 * 25 * 3 / 4, "{}", t.mesh.positions.len());
        assert!(normals.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-9));
    }
}
