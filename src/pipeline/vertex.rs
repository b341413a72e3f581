//! The vertex stage: once per vertex (not per triangle corner), in
//! parallel. Clip coordinates for everything, and for Gouraud shading the
//! lit colors of both sides.

use super::geometry::ObjectGeometry;
use super::setup::WinVertex;
use crate::lighting::{Color, Environment, MaterialX8, shade, shade_x8};
use crate::wide::{LANES, Vec3x8};
use glam::{Mat4, Vec4};
use rayon::prelude::*;

/// Each vertex's clip-space position.
pub fn clip_positions(g: &ObjectGeometry, clip_from_world: Mat4) -> Vec<Vec4> {
    g.positions.par_iter().map(|p| clip_from_world * p.extend(1.0)).collect()
}

/// Each vertex lit with its normal and, for a two-sided light model, with
/// the negated normal (else the same color twice).
pub fn gouraud_colors(g: &ObjectGeometry, env: &Environment) -> Vec<[Color; 2]> {
    (0..g.positions.len())
        .into_par_iter()
        .map(|i| {
            let (p, n) = (g.positions[i], g.normals[i]);
            let material = &g.materials[g.vertex_materials[i] as usize];
            let front = shade(p, n, material, env);
            let back = if env.model.two_sided { shade(p, -n, material, env) } else { front };
            [front, back]
        })
        .collect()
}

/// Bits of [`WindowVertex::outside`]: one per clip plane the vertex is
/// outside of (near, far, the four guard-band planes), and one for a
/// non-finite position. The planes are those of [`super::clip`], tested the
/// same way, so a triangle whose three vertices are all inside is exactly a
/// triangle that clipping would pass through untouched.
pub const OUTSIDE_NAN: u8 = 1 << 6;

/// A vertex ready for triangle setup, with its clip outcode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowVertex {
    pub win: WinVertex,
    pub outside: u8,
}

/// Each vertex's window position and outcode, from its world position:
/// the vertex stage of the fast path, in one pass.
pub fn window_vertices(g: &ObjectGeometry, clip_from_world: Mat4, width: u32, height: u32) -> Vec<WindowVertex> {
    let mut out = Vec::new();
    window_vertices_into(g, clip_from_world, width, height, &mut out);
    out
}

/// [`window_vertices`] into `out`, reusing its memory.
pub fn window_vertices_into(
    g: &ObjectGeometry,
    clip_from_world: Mat4,
    width: u32,
    height: u32,
    out: &mut Vec<WindowVertex>,
) {
    let planes = super::clip::planes((width, height));
    g.positions
        .par_iter()
        .map(|p| {
            let c = clip_from_world * p.extend(1.0);
            let hidden = WinVertex { x: 0, y: 0, z: 0.0, inv_w: 0.0 };
            if !c.is_finite() {
                return WindowVertex { win: hidden, outside: OUTSIDE_NAN };
            }
            let mut outside = 0;
            for (k, plane) in planes.iter().enumerate() {
                if plane.eq.dot(c) < 0.0 {
                    outside |= 1 << k;
                }
            }
            let win = if outside == 0 { WinVertex::new(c, width, height) } else { hidden };
            WindowVertex { win, outside }
        })
        .collect_into_vec(out);
}

/// [`gouraud_colors`] eight vertices at a time, with the lighting equation
/// on eight lanes: the fast path's vertex lighting.
pub fn gouraud_colors_x8(g: &ObjectGeometry, env: &Environment) -> Vec<[Color; 2]> {
    let mut out = Vec::new();
    gouraud_colors_x8_into(g, env, &mut out);
    out
}

/// [`gouraud_colors_x8`] into `out`, reusing its memory.
pub fn gouraud_colors_x8_into(g: &ObjectGeometry, env: &Environment, out: &mut Vec<[Color; 2]>) {
    let n = g.positions.len();
    out.clear();
    out.resize(n, [Color::BLACK; 2]);
    out.par_chunks_mut(LANES).enumerate().for_each(|(chunk, colors)| {
        let base = chunk * LANES;
        let lane = |i: usize| (base + i).min(n - 1);
        let p = Vec3x8::from_lanes(&std::array::from_fn(|i| g.positions[lane(i)]));
        let normal = Vec3x8::from_lanes(&std::array::from_fn(|i| g.normals[lane(i)]));
        let m = MaterialX8::from_lanes(&std::array::from_fn(|i| &g.materials[g.vertex_materials[lane(i)] as usize]));
        let front = shade_x8(p, normal, &m, env);
        let back = if env.model.two_sided { shade_x8(p, -normal, &m, env) } else { front };
        for (i, c) in colors.iter_mut().enumerate() {
            *c = [front.lane(i), back.lane(i)];
        }
    });
}
