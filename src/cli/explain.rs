//! `lumina render --debug-pixel X,Y`: every term of the lighting equation
//! at one pixel, as the lecture writes it.

use crate::frame::Frame;
use crate::framebuffer::quantize;
use crate::lighting::{Color, Explain, LightKind, shade_explained};
use crate::scene::{Scene, Shading};
use glam::Vec3;
use std::fmt::Write;

fn c(c: Color) -> String {
    format!("{:.4} {:.4} {:.4}", c.r, c.g, c.b)
}

fn v(v: Vec3) -> String {
    format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z)
}

/// Writes the terms into a report.
struct Report<'a> {
    out: String,
    kinds: Vec<&'a str>,
}

impl Explain for Report<'_> {
    fn start(&mut self, emission: Color, global_ambient: Color, view: Vec3) {
        let _ = writeln!(self.out, "    {:<38}{}", "v (toward the viewer)", v(view));
        let _ = writeln!(self.out, "    {:<38}{}", "e (emission)", c(emission));
        let _ = writeln!(self.out, "    {:<38}{}", "a_m · A_global", c(global_ambient));
    }

    fn light(&mut self, i: usize, l: Vec3, reach: f32, ambient: Color, diffuse: Color, specular: Color) {
        let _ = writeln!(self.out, "    light {} ({}): l = {}, att · spot = {reach:.4}", i + 1, self.kinds[i], v(l));
        let _ = writeln!(self.out, "      {:<36}{}", "ambient   a_m · a_i", c(ambient));
        let _ = writeln!(self.out, "      {:<36}{}", "diffuse   max(n·l, 0) · d_m · d_i", c(diffuse));
        let _ = writeln!(self.out, "      {:<36}{}", "specular  f · spec · s_m · s_i", c(specular));
    }

    fn total(&mut self, unclamped: Color) {
        let _ = writeln!(self.out, "    {:<38}{}", "sum, before clamping", c(unclamped));
    }
}

/// The report for pixel (x, y) of the image (its first sample when
/// supersampled).
pub(super) fn debug_pixel(frame: &Frame, scene: &Scene, x: u32, y: u32) -> String {
    let s = frame.image.samples;
    let mut out = format!("pixel ({x}, {y})");
    if s > 1 {
        let _ = write!(out, ", sample ({}, {}) of its {}×{}", x * s, y * s, s, s);
    }
    let Some(p) = frame.probe(x * s, y * s) else {
        let _ = writeln!(out, ": background {}", c(frame.image.background));
        return out;
    };
    let g = &frame.objects[p.object];
    let tri = g.triangles[p.triangle].map(|i| i as usize);
    let base = &g.terms[g.triangle_materials[p.triangle] as usize];
    let env = &frame.env;
    let kinds: Vec<&str> = env
        .lights
        .iter()
        .map(|l| match l.kind {
            LightKind::Directional { .. } => "directional",
            LightKind::Point { .. } => "point",
            LightKind::Spot { .. } => "spot",
        })
        .collect();
    let _ = writeln!(
        out,
        ": [[object]] #{} ({}), triangle {}, {} face, depth {:.6}",
        p.object + 1,
        scene.objects[p.object].mesh.display(),
        p.triangle + 1,
        if p.front { "front" } else { "back" },
        p.depth
    );
    let _ = writeln!(out, "  barycentric coordinates {}", v(p.bary));
    let flip = |n: Vec3| if p.front || !env.model.two_sided { n } else { -n };
    let side = if p.front || !env.model.two_sided { "" } else { " (negated: a back face, two-sided lighting)" };
    let offset = frame.origin.as_vec3();
    let color = match g.shading {
        Shading::Flat | Shading::Phong => {
            let [a, b, cc] = tri.map(|i| g.positions[i]);
            let (point, n, how) = if g.shading == Shading::Flat {
                let n = (b - a).cross(cc - a).normalize_or_zero();
                ((a + b + cc) / 3.0, n, "flat: the centroid and the geometric normal")
            } else {
                let bc = p.bary;
                let n = g.normals[tri[0]] * bc.x + g.normals[tri[1]] * bc.y + g.normals[tri[2]] * bc.z;
                (a * bc.x + b * bc.y + cc * bc.z, n.normalize_or_zero(), "phong: position and normal interpolated")
            };
            let _ = writeln!(out, "  {how}");
            let _ = writeln!(out, "    p {}, n {}{side}", v(point + offset), v(flip(n)));
            let mut terms = base.clone();
            if !g.colors.is_empty() {
                let [ca, cb, cc] = tri.map(|i| g.colors[i]);
                let (color, products) = if g.shading == Shading::Flat {
                    ((ca + cb + cc) * (1.0 / 3.0), g.vertex_terms.mean(tri))
                } else {
                    (ca * p.bary.x + cb * p.bary.y + cc * p.bary.z, g.vertex_terms.blend(tri, p.bary.to_array()))
                };
                let _ = writeln!(out, "    {:<38}{}", "vertex color (ambient, diffuse)", c(color));
                terms = terms.with_vertex(&products);
            }
            let mut report = Report { out: String::new(), kinds: kinds.clone() };
            let color = shade_explained(point, flip(n), &terms, env, &mut report);
            out += &report.out;
            color
        }
        Shading::Gouraud => {
            let _ = writeln!(out, "  gouraud: each vertex lit, the colors interpolated");
            let mut colors = [Color::BLACK; 3];
            for (k, &i) in tri.iter().enumerate() {
                let n = flip(g.normals[i]);
                let _ = writeln!(out, "  vertex {}: p {}, n {}{side}", k + 1, v(g.positions[i] + offset), v(n));
                let mut m = g.terms[g.vertex_materials[i] as usize].clone();
                if let Some(&vc) = g.colors.get(i) {
                    let _ = writeln!(out, "    {:<38}{}", "vertex color (ambient, diffuse)", c(vc));
                    m = m.with_vertex(g.vertex_terms.of(i));
                }
                let mut report = Report { out: String::new(), kinds: kinds.clone() };
                colors[k] = shade_explained(g.positions[i], n, &m, env, &mut report);
                out += &report.out;
                let _ = writeln!(out, "    {:<38}{}", "vertex color", c(colors[k]));
            }
            colors[0] * p.bary.x + colors[1] * p.bary.y + colors[2] * p.bary.z
        }
    };
    let _ = writeln!(out, "  {:<40}{}", "color (clamped to [0, 1])", c(color));
    let bytes = color.to_array().map(|ch| quantize(f64::from(ch), frame.image.gamma));
    let _ = writeln!(out, "  {:<40}{} {} {}", "written as 8 bits", bytes[0], bytes[1], bytes[2]);
    if s > 1 {
        let _ = writeln!(out, "  (the pixel averages its {} samples; this is one of them)", s * s);
    }
    out
}
