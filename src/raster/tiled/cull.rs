//! Culling whole clusters ([`crate::pipeline::clusters`]) before setup:
//! a cluster whose bounds lie outside the view, or whose faces all turn
//! the culled way, is not set up at all.
//!
//! Both tests are exact: a cluster is dropped only where each of its
//! triangles would have been dropped, or drawn no sample, one by one.
//! - **Frustum:** the bounding box's eight corners in clip space all lie
//!   beyond one side of the view (x = ±w, y = ±w, z = ±w) by a margin
//!   larger than the vertex stage's rounding; a linear function over a box
//!   takes its extremes at the corners, so every vertex lies beyond it too.
//! - **Cone:** where the object culls back (or front) faces, every face
//!   normal within the cluster's cone turns away from (towards) the eye at
//!   every point of the box's bounding sphere, by an angle whose cosine
//!   exceeds what snapping the corners to the 1/256-sample grid can change
//!   on screen: the screen area of a face of perimeter P and area A at
//!   distance w is about A·cos φ·s²/w² (s: samples per unit length at
//!   w = 1), and moving its corners by δ = 1/512 changes it by at most
//!   about √2·δ·P·s/w, so the facing cannot turn where
//!   cos φ > √2·δ·(P/A)·w_max²/(w_min·s). The margin used is four times
//!   that.

use crate::pipeline::clusters::{CLUSTER, Cluster, Cone};
use crate::pipeline::geometry::ObjectGeometry;
use crate::scene::Cull;
use glam::{DMat4, DVec3, DVec4, Mat4};
use std::ops::Range;

/// What the clusters' tests dropped in a frame, summed over the objects.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Culling {
    pub clusters: usize,
    pub triangles: usize,
    /// Clusters, and their triangles, outside the view.
    pub frustum: (usize, usize),
    /// Clusters, and their triangles, facing the culled way.
    pub cone: (usize, usize),
    /// Triangles handed to setup.
    pub set_up: usize,
}

/// The view the clusters are tested against.
pub(super) struct View {
    clip_from_world: DMat4,
    /// The eye, homogeneous: a point (w = 1) for a perspective camera, the
    /// direction towards the viewer (w = 0) for an orthographic one.
    eye: DVec4,
    /// Samples per world unit at clip w = 1, the smaller of the two axes.
    scale: f64,
}

/// Margin, relative to the size of the terms that made it, by which a
/// clip coordinate must lie beyond a plane: f32's rounding in the vertex
/// stage is a few parts in 10^7.
const CLIP_MARGIN: f64 = 1e-5;

/// How far snapping moves a corner, in samples, per axis.
const SNAP: f64 = 0.5 / crate::pipeline::setup::ONE as f64;

impl View {
    pub fn new(clip_from_world: Mat4, width: u32, height: u32) -> View {
        let m = clip_from_world.as_dmat4();
        let eye = m.inverse() * DVec4::new(0.0, 0.0, -1.0, 0.0);
        let eye = if eye.w.abs() > 1e-12 * eye.truncate().length() {
            eye / eye.w
        } else {
            eye.truncate().normalize_or_zero().extend(0.0)
        };
        let row = |r: usize| m.row(r).truncate().length();
        let scale = (0.5 * f64::from(width) * row(0)).min(0.5 * f64::from(height) * row(1));
        View { clip_from_world: m, eye, scale }
    }
}

/// The runs of `g`'s triangles that survive its clusters' tests, merged
/// where they follow each other, appended to `runs`; the counts added to
/// `culling`. All of the triangles where `g` has no clusters.
pub(super) fn surviving_runs(g: &ObjectGeometry, view: &View, runs: &mut Vec<Range<usize>>, culling: &mut Culling) {
    let n = g.triangles.len();
    culling.triangles += n;
    if g.clusters.len() != n.div_ceil(CLUSTER) {
        culling.set_up += n;
        runs.extend((n > 0).then_some(0..n));
        return;
    }
    culling.clusters += g.clusters.len();
    let mut open: Option<Range<usize>> = None;
    for (c, cluster) in g.clusters.iter().enumerate() {
        let range = c * CLUSTER..((c + 1) * CLUSTER).min(n);
        let len = range.len();
        match test(cluster, g.cull, view) {
            Some(Dropped::Frustum) => culling.frustum = (culling.frustum.0 + 1, culling.frustum.1 + len),
            Some(Dropped::Cone) => culling.cone = (culling.cone.0 + 1, culling.cone.1 + len),
            None => {
                culling.set_up += len;
                open = match open {
                    Some(o) if o.end == range.start => Some(o.start..range.end),
                    Some(o) => {
                        runs.push(o);
                        Some(range)
                    }
                    None => Some(range),
                };
                continue;
            }
        }
    }
    runs.extend(open);
}

enum Dropped {
    Frustum,
    Cone,
}

fn test(c: &Cluster, cull: Cull, view: &View) -> Option<Dropped> {
    let (lo, hi) = (c.min.as_dvec3(), c.max.as_dvec3());
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let m = view.clip_from_world;
    let abs = DMat4::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs(), m.w_axis.abs());
    let corners: [DVec3; 8] = std::array::from_fn(|i| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    });
    // Per plane (w + x, w - x, w + y, w - y, w + z, w - z), whether every
    // corner lies beyond it by the margin.
    let mut beyond = [true; 6];
    let (mut w_min, mut w_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in corners {
        let clip = m * p.extend(1.0);
        let size = abs * p.abs().extend(1.0);
        for (axis, b) in beyond.chunks_exact_mut(2).enumerate() {
            let (v, s) = (clip[axis], size[axis] + size.w);
            b[0] &= clip.w + v < -CLIP_MARGIN * s;
            b[1] &= clip.w - v < -CLIP_MARGIN * s;
        }
        (w_min, w_max) = (w_min.min(clip.w), w_max.max(clip.w));
    }
    if beyond.iter().any(|&b| b) {
        return Some(Dropped::Frustum);
    }
    let cone = c.cone?;
    let away = match cull {
        Cull::None => return None,
        // Back faces turn away from the eye: their normals point along the
        // rays from it.
        Cull::Back => 1.0,
        Cull::Front => -1.0,
    };
    turned(&cone, away, lo, hi, (w_min, w_max), view).then_some(Dropped::Cone)
}

/// Whether every normal of `cone` (negated where `away` is -1) makes a
/// positive cosine with every ray from the eye into the box `lo..hi`,
/// larger than the snapping margin (see the module's doc).
fn turned(cone: &Cone, away: f64, lo: DVec3, hi: DVec3, (w_min, w_max): (f64, f64), view: &View) -> bool {
    if w_min <= 0.0 || view.scale <= 0.0 {
        return false;
    }
    let axis = cone.axis.as_dvec3() * away;
    let spread = f64::from(cone.cos_spread).clamp(0.0, 1.0).acos();
    let margin = 4.0 * std::f64::consts::SQRT_2 * SNAP * f64::from(cone.perimeter_per_area) * (w_max * w_max / w_min)
        / view.scale;
    let (centre, radius) = (0.5 * (lo + hi), 0.5 * (hi - lo).length());
    let cosine = if view.eye.w == 0.0 {
        // Orthographic: every ray runs against `eye`'s direction.
        let ray = -view.eye.truncate();
        let angle = axis.dot(ray).clamp(-1.0, 1.0).acos();
        (angle + spread).cos()
    } else {
        let d = centre - view.eye.truncate();
        let distance = d.length();
        if distance <= radius {
            return false;
        }
        let angle = (axis.dot(d) / distance).clamp(-1.0, 1.0).acos();
        // n̂ · (p - eye) ≥ |d| cos(angle + spread) - radius, over rays no
        // longer than |d| + radius.
        if angle + spread >= std::f64::consts::FRAC_PI_2 {
            return false;
        }
        (distance * (angle + spread).cos() - radius) / (distance + radius)
    };
    cosine > margin && margin.is_finite()
}
