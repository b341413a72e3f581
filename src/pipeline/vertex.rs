//! The vertex stage: once per vertex (not per triangle corner), in
//! parallel. Clip coordinates for everything, and for Gouraud shading the
//! lit colors of both sides.

use super::geometry::ObjectGeometry;
use crate::lighting::{Color, Environment, shade};
use glam::{Mat4, Vec4};
use rayon::prelude::*;

/// Each vertex's clip-space position.
pub fn clip_positions(g: &ObjectGeometry, clip_from_world: Mat4) -> Vec<Vec4> {
    g.positions
        .par_iter()
        .map(|p| clip_from_world * p.extend(1.0))
        .collect()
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
            let back = if env.model.two_sided {
                shade(p, -n, material, env)
            } else {
                front
            };
            [front, back]
        })
        .collect()
}
