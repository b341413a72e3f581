//! The color models drawn as solids, with lumina's own renderer: the RGB
//! and CMY cubes, the HSV hexcone and the HLS double hexcone. Each is a
//! mesh whose vertex colors are the model's colors at the vertices, drawn
//! unlit (by default) so that a pixel shows the color of the point it sees.
//!
//! - **RGB / CMY cube**: x, y, z are the model's three coordinates (R, G,
//!   B or C, M, Y) over the unit cube. The colors are linear in position,
//!   so two triangles per face interpolate them exactly.
//! - **HSV hexcone**: V is the height (black at the apex, y = 0; V = 1 on
//!   the top face, y = 1), H the polar angle around the axis (red along +x,
//!   counter-clockwise seen from above), and S the distance from the axis
//!   as a fraction of the way to the hexagonal boundary at that height and
//!   angle.
//! - **HLS double hexcone**: L is the height (black at the bottom apex,
//!   white at the top, y = 2L − 1), pure hues on the rim at L = 0.5; H and
//!   S as in the hexcone.
//!
//! **How fine.** In the hexcones a color is linear in position along the
//! axis and along the radius (for a fixed hue), but not around it: the hue
//! is an angle, and the hexagon's edges are straight. Each 60° sector is
//! split into 16 segments of hue: along a segment the interpolated color
//! then differs from the model's by at most 0.14/255 (evaluated at 200
//! points per segment; 8 segments gave 0.52/255, 4 gave 1.7/255), under
//! half a step of 8-bit output. Along the other directions one segment is
//! exact.
//!
//! **The cut** (`cut`) removes a quarter: the cubes' octant at (1, 1, 1)
//! of the model's coordinates, the hexcones' quarter of hue centred on the
//! camera's side, so that the inside shows: the cut faces are planes of one
//! hue (hexcones) or of one half-coordinate (cubes), colored as the model
//! says there.

use super::Meshes;
use crate::color::{Hls, Hsv, Rgb};
use crate::lighting::{Color, Light, LightKind, LightingModel, MaterialPatch, Paint};
use crate::mesh::{FileNormals, Mesh, NO_MATERIAL, NormalWeighting};
use crate::scene::{
    CameraSettings, ColorMode, Cull, Gamma, ImageSettings, Interpolation, NormalsMode, Object, Projection, Scene,
    SceneLight, Shading,
};
use glam::{DMat4, DVec3, Vec3};
use std::f64::consts::PI;
use std::path::PathBuf;

/// Which model's solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solid {
    /// The RGB cube.
    Rgb,
    /// The CMY cube.
    Cmy,
    /// The HSV hexcone.
    Hsv,
    /// The HLS double hexcone.
    Hls,
}

impl Solid {
    /// The solid's name, for captions.
    pub fn name(self) -> &'static str {
        match self {
            Solid::Rgb => "the RGB cube",
            Solid::Cmy => "the CMY cube",
            Solid::Hsv => "the HSV hexcone",
            Solid::Hls => "the HLS double hexcone",
        }
    }
}

/// Segments of hue in each 60° sector of a hexcone (see the module's
/// documentation).
pub const HUE_SEGMENTS_PER_SECTOR: u32 = 16;

/// How a solid is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The image's width and height.
    pub size: (u32, u32),
    /// The camera's angle around the vertical axis, degrees, from +z
    /// toward +x.
    pub azimuth: f64,
    /// The camera's angle above the horizontal, degrees (−90..=90).
    pub elevation: f64,
    /// Whether a quarter is cut away (see the module's documentation).
    pub cut: bool,
    /// Lit by a light and the global ambient, instead of showing each
    /// point's color as it is.
    pub lit: bool,
}

impl Default for View {
    fn default() -> Self {
        View { size: (600, 600), azimuth: 35.0, elevation: 25.0, cut: false, lit: false }
    }
}

/// The solid's mesh: vertex colors the model's colors (device values),
/// each flat face with its own normal, triangles counter-clockwise seen
/// from outside. `cut_hue` is the hue, in degrees, at the middle of the
/// quarter a hexcone's cut removes (`None`: no cut); a cube's cut is its
/// octant at (1, 1, 1).
pub fn mesh(solid: Solid, cut: bool, cut_hue: f64) -> Mesh {
    let mut b = Builder::default();
    match solid {
        Solid::Rgb => cube(&mut b, cut, |c| Rgb::new(c.x, c.y, c.z)),
        Solid::Cmy => cube(&mut b, cut, |c| Rgb::new(1.0 - c.x, 1.0 - c.y, 1.0 - c.z)),
        Solid::Hsv | Solid::Hls => hexcone(&mut b, solid, cut.then_some(cut_hue)),
    }
    b.finish()
}

/// The scene that draws `solid` as `view` says, and its mesh.
pub fn scene(solid: Solid, view: View) -> (Scene, Meshes) {
    let name = PathBuf::from(format!("{}.solid", solid.name()));
    // The hue facing the camera: azimuth 0 looks from +z, where the hue is
    // 270° (hue counter-clockwise from +x seen from above: +x 0°, −z 90°).
    let facing_hue = 270.0 + view.azimuth;
    let mesh = mesh(solid, view.cut, facing_hue);
    let (lo, hi) =
        mesh.positions.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| (l.min(*p), h.max(*p)));
    let (target, radius) = ((lo + hi) / 2.0, (hi - lo).length() / 2.0);
    let fov_y: f64 = 30.0;
    let (az, el) = (view.azimuth.to_radians(), view.elevation.clamp(-90.0, 90.0).to_radians());
    let toward = DVec3::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos());
    let distance = 1.1 * radius / (fov_y / 2.0).to_radians().sin();
    // Looking straight down or up, "up" is the way the azimuth faces.
    let up = if el.cos() < 1e-6 { -DVec3::new(az.sin(), 0.0, az.cos()) * el.sin().signum() } else { DVec3::Y };
    let camera = CameraSettings {
        projection: Projection::Perspective,
        position: Some(target + toward * distance),
        target: Some(target),
        up: Some(up),
        fov_y,
        ..CameraSettings::default()
    };
    let (lighting, lights, material) = if view.lit {
        let mut key = Light::headlight(Vec3::ZERO);
        let dir = (-toward + DVec3::new(-0.4, -0.6, 0.0)).normalize();
        key.kind = LightKind::Directional { direction: dir.as_vec3() };
        key.diffuse = Paint::grey(0.85);
        key.specular = Paint::grey(0.35);
        let lighting = LightingModel { global_ambient: Paint::grey(0.3), ..LightingModel::default() };
        let material =
            MaterialPatch { specular: Some(Paint::grey(0.25)), shininess: Some(40.0), ..MaterialPatch::default() };
        (lighting, vec![SceneLight { light: key, position: None }], material)
    } else {
        // Unlit: a_m · A_global with A_global white, and one light of no
        // color (so no headlight): each pixel is its vertex colors,
        // interpolated, exactly.
        let mut dark = Light::headlight(Vec3::NEG_Z);
        (dark.diffuse, dark.specular) = (Paint::BLACK, Paint::BLACK);
        let lighting = LightingModel { global_ambient: Paint::WHITE, ..LightingModel::default() };
        let material =
            MaterialPatch { specular: Some(Paint::BLACK), emission: Some(Paint::BLACK), ..MaterialPatch::default() };
        (lighting, vec![SceneLight { light: dark, position: None }], material)
    };
    let scene = Scene {
        path: name.clone(),
        image: ImageSettings {
            width: view.size.0,
            height: view.size.1,
            background: Color::new(0.1, 0.1, 0.12),
            transparent: false,
            gamma: Gamma::Linear,
            samples: 2,
        },
        camera,
        normals: NormalsMode::Auto,
        normal_weighting: NormalWeighting::Area,
        color: ColorMode::default(),
        lighting,
        lights,
        objects: vec![Object {
            mesh: name.clone(),
            surface: None,
            world_from_object: DMat4::IDENTITY,
            shading: Shading::Phong,
            interpolation: Interpolation::Perspective,
            cull: Cull::Back,
            normals: NormalsMode::Auto,
            normal_weighting: NormalWeighting::Area,
            filter: Default::default(),
            material,
            vertex_colors: true,
            line: 1,
        }],
        warnings: vec![],
    };
    (scene, Meshes::from([(name, mesh)]))
}

/// Collects flat faces: positions with their colors, a normal per face.
#[derive(Default)]
struct Builder {
    positions: Vec<DVec3>,
    colors: Vec<Color>,
    normals: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    corners: Vec<[u32; 3]>,
}

impl Builder {
    /// A flat face over parameters `[0, 1]²` in a grid of `[nu, nv]`
    /// segments: `at(u, v)` gives each grid point's position and color.
    /// Zero-area triangles (where an edge collapses to a point) are left
    /// out; the face's normal is its triangles' (they lie in one plane),
    /// turned to agree with `outward`.
    fn face(&mut self, [nu, nv]: [u32; 2], outward: DVec3, at: impl Fn(f64, f64) -> (DVec3, Rgb)) {
        let base = self.positions.len() as u32;
        for j in 0..=nv {
            for i in 0..=nu {
                let (p, c) = at(f64::from(i) / f64::from(nu), f64::from(j) / f64::from(nv));
                self.positions.push(p);
                self.colors.push(Color::from_f64(c.to_array()));
            }
        }
        let id = |i: u32, j: u32| base + j * (nu + 1) + i;
        let mut tris = Vec::new();
        let mut normal = DVec3::ZERO;
        for j in 0..nv {
            for i in 0..nu {
                for t in [[id(i, j), id(i + 1, j), id(i + 1, j + 1)], [id(i, j), id(i + 1, j + 1), id(i, j + 1)]] {
                    let [a, b, c] = t.map(|k| self.positions[k as usize]);
                    let n = (b - a).cross(c - a);
                    if n.length() > 1e-12 {
                        normal += n;
                        tris.push(t);
                    }
                }
            }
        }
        let flip = normal.dot(outward) < 0.0;
        let normal = if flip { -normal } else { normal }.normalize();
        self.normals.push(normal);
        let n = (self.normals.len() - 1) as u32;
        for [a, b, c] in tris {
            self.triangles.push(if flip { [a, c, b] } else { [a, b, c] });
            self.corners.push([n; 3]);
        }
    }

    fn finish(self) -> Mesh {
        Mesh {
            positions: self.positions,
            triangle_materials: vec![NO_MATERIAL; self.triangles.len()],
            triangles: self.triangles,
            normals: Some(FileNormals { normals: self.normals, corners: self.corners }),
            colors: Some(self.colors),
            ..Mesh::default()
        }
    }
}

/// A cube over `[0, 1]³` whose color at a point is `color(point)`; with
/// `cut`, its octant at (1, 1, 1) removed.
fn cube(b: &mut Builder, cut: bool, color: impl Fn(DVec3) -> Rgb + Copy) {
    // Each face in four quarters, so the cut leaves three of them; the
    // colors are linear, so one segment per quarter is exact.
    for axis in 0..3 {
        for side in [0.0, 1.0] {
            for qu in [0.0, 0.5] {
                for qv in [0.0, 0.5] {
                    let point = |u: f64, v: f64| {
                        let mut p = DVec3::ZERO;
                        p[axis] = side;
                        p[(axis + 1) % 3] = qu + 0.5 * u;
                        p[(axis + 2) % 3] = qv + 0.5 * v;
                        p
                    };
                    // The quarter inside the removed octant.
                    if cut && side == 1.0 && qu == 0.5 && qv == 0.5 {
                        continue;
                    }
                    let mut outward = DVec3::ZERO;
                    outward[axis] = if side == 0.0 { -1.0 } else { 1.0 };
                    b.face([1, 1], outward, |u, v| {
                        let p = point(u, v);
                        (p, color(p))
                    });
                }
            }
        }
        if cut {
            // The cut's face on the plane axis = 1/2, facing +axis.
            let mut outward = DVec3::ZERO;
            outward[axis] = 1.0;
            b.face([1, 1], outward, |u, v| {
                let mut p = DVec3::splat(0.5);
                p[(axis + 1) % 3] = 0.5 + 0.5 * u;
                p[(axis + 2) % 3] = 0.5 + 0.5 * v;
                (p, color(p))
            });
        }
    }
}

/// The hexagon's distance from its centre at polar angle `h` (degrees),
/// for corners at distance 1 at multiples of 60°.
fn hexagon_radius(h: f64) -> f64 {
    let off = (h.rem_euclid(60.0) - 30.0).to_radians();
    (PI / 6.0).cos() / off.cos()
}

/// The unit direction of hue `h` (degrees) in the xz plane: red along +x,
/// counter-clockwise seen from above (+y).
fn hue_direction(h: f64) -> DVec3 {
    let a = h.to_radians();
    DVec3::new(a.cos(), 0.0, -a.sin())
}

/// A hexcone (HSV) or double hexcone (HLS), its hues in segments of
/// [`HUE_SEGMENTS_PER_SECTOR`] per sector; with `cut`, the quarter of hue
/// centred on that hue removed.
fn hexcone(b: &mut Builder, solid: Solid, cut: Option<f64>) {
    // The hue range drawn, and its pieces: whole sectors' segments, with
    // the cut's edges as extra boundaries.
    let (start, end) = match cut {
        Some(h) => (h + 45.0, h + 315.0),
        None => (0.0, 360.0),
    };
    let step = 60.0 / f64::from(HUE_SEGMENTS_PER_SECTOR);
    let mut hues = vec![start];
    let mut k = (start / step).floor() + 1.0;
    while k * step < end - 1e-9 {
        hues.push(k * step);
        k += 1.0;
    }
    hues.push(end);
    // Height of a point of lightness or value t, and the hexagon's scale there.
    let hsv = solid == Solid::Hsv;
    let height = |t: f64| if hsv { 1.5 * t } else { 2.0 * t - 1.0 };
    let color =
        |h: f64, s: f64, t: f64| -> Rgb { if hsv { Hsv { h, s, v: t }.into() } else { Hls { h, l: t, s }.into() } };
    let point = |h: f64, s: f64, t: f64, scale: f64| {
        hue_direction(h) * (s * scale * hexagon_radius(h)) + DVec3::new(0.0, height(t), 0.0)
    };
    for w in hues.windows(2) {
        let (h0, h1) = (w[0], w[1]);
        let mid = (h0 + h1) / 2.0;
        let hue = |u: f64| h0 + (h1 - h0) * u;
        if hsv {
            // The top face (V = 1) and the side (S = 1), one segment of hue.
            b.face([1, 1], DVec3::Y, |u, v| (point(hue(u), v, 1.0, 1.0), color(hue(u), v, 1.0)));
            let out = hue_direction(mid) - DVec3::Y * 0.5;
            b.face([1, 1], out, |u, v| (point(hue(u), 1.0, v, v), color(hue(u), 1.0, v)));
        } else {
            // The upper and lower cones (S = 1), split at the rim.
            let up = hue_direction(mid) + DVec3::Y;
            b.face([1, 1], up, |u, v| {
                let l = 0.5 + 0.5 * v;
                (point(hue(u), 1.0, l, 2.0 * (1.0 - l)), color(hue(u), 1.0, l))
            });
            let down = hue_direction(mid) - DVec3::Y;
            b.face([1, 1], down, |u, v| {
                let l = 0.5 * v;
                (point(hue(u), 1.0, l, 2.0 * l), color(hue(u), 1.0, l))
            });
        }
    }
    let Some(_) = cut else { return };
    // The cut's two faces, each a plane of one hue, facing into the
    // removed quarter.
    for (h, turn) in [(start, -90.0), (end, 90.0)] {
        let out = hue_direction(h + turn);
        if hsv {
            b.face([1, 1], out, |u, v| (point(h, u, v, v), color(h, u, v)));
        } else {
            b.face([1, 1], out, |u, v| {
                let l = 0.5 + 0.5 * v;
                (point(h, u, l, 2.0 * (1.0 - l)), color(h, u, l))
            });
            b.face([1, 1], out, |u, v| {
                let l = 0.5 * v;
                (point(h, u, l, 2.0 * l), color(h, u, l))
            });
        }
    }
}
