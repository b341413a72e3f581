//! The vertex stage: once per vertex (not per triangle corner), in
//! parallel. Clip coordinates for everything, and for Gouraud shading the
//! lit colors of both sides.

use super::geometry::ObjectGeometry;
use super::setup::WinVertex;
use crate::lighting::{Color, Environment, MaterialS, shade, shade_lanes};
use crate::wide::{LANES, Vec3s, kernel};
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
/// the vertex stage of the fast path, in one pass, into `out` (reusing its
/// memory).
pub fn window_vertices(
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

/// [`gouraud_colors`] with the lighting equation on many lanes, into `out`
/// (reusing its memory): the fast path's vertex lighting.
pub fn gouraud_colors_wide(g: &ObjectGeometry, env: &Environment, out: &mut Vec<[Color; 2]>) {
    let n = g.positions.len();
    out.clear();
    out.resize(n, [Color::BLACK; 2]);
    out.par_chunks_mut(VERTEX_BATCH).enumerate().with_min_len(256).for_each(|(chunk, colors)| {
        light_vertices(g, env, chunk * VERTEX_BATCH, colors);
    });
}

/// Vertices lit at once: four vectors of eight, whose chains of operations
/// overlap (as in the tiled shading).
const VERTEX_BATCH: usize = 4 * LANES;

kernel! {
    /// Lights vertices `base..` into `colors` (at most [`VERTEX_BATCH`]).
    fn light_vertices(g: &ObjectGeometry, env: &Environment, base: usize, colors: &mut [[Color; 2]]) {
        // Lanes past the end repeat the last vertex. No closures here: they
        // would not inherit the kernel's target features.
        let last = g.positions.len() - 1;
        let (mut p, mut normal) = ([glam::Vec3::ZERO; VERTEX_BATCH], [glam::Vec3::ZERO; VERTEX_BATCH]);
        let mut material = [&g.materials[0]; VERTEX_BATCH];
        for i in 0..VERTEX_BATCH {
            let v = (base + i).min(last);
            p[i] = g.positions[v];
            normal[i] = g.normals[v];
            material[i] = &g.materials[g.vertex_materials[v] as usize];
        }
        let (p, normal) = (Vec3s::from_lanes(&p), Vec3s::from_lanes(&normal));
        let mut same = true;
        for m in &material {
            same &= std::ptr::eq(*m, material[0]);
        }
        let m = if same { MaterialS::splat(material[0]) } else { MaterialS::from_lanes(&material) };
        let front = shade_lanes(p, normal, &m, env);
        let back = if env.model.two_sided { shade_lanes(p, -normal, &m, env) } else { front };
        for (i, c) in colors.iter_mut().enumerate() {
            *c = [front.lane(i), back.lane(i)];
        }
    }
}
