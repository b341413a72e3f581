//! Clusters: runs of [`CLUSTER`] consecutive triangles of a mesh, with
//! what a frame needs to drop a whole run before its vertices are read:
//! the run's world bounding box, and the cone of its faces' normals.
//!
//! The runs are the mesh's own order, not a spatial sort: meshes from
//! scanners, marching cubes and modelling tools keep neighbouring faces
//! near each other in the file, and a frame that culls nothing then sets
//! up the triangles exactly as it did without clusters (a sort would
//! scatter the vertex reads of the triangle order the file was written
//! in). A mesh in a random order gets wide clusters, which cull less but
//! never wrongly.
//!
//! What the frame tests against these bounds lives in the fast path's
//! culling, `raster::tiled::cull`; the tests there are exact, with margins
//! for rounding and for the snapping of vertices to the sample grid.

use glam::Vec3;
use rayon::prelude::*;

/// Triangles per cluster (the last one of a mesh may have fewer).
pub const CLUSTER: usize = 128;

/// A run of a mesh's triangles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cluster {
    /// World bounding box (relative to the frame's origin, as the positions
    /// are) of the run's vertices.
    pub min: Vec3,
    pub max: Vec3,
    /// The cone of the run's face normals (of `(b - a) × (c - a)` for a
    /// triangle `a b c`), or `None` where a face has no normal or the faces
    /// spread over a half-space or more.
    pub cone: Option<Cone>,
}

/// A cone of directions: every face normal `n̂` of the cluster has
/// `n̂ · axis ≥ cos_spread > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    pub axis: Vec3,
    pub cos_spread: f32,
    /// The largest ratio of perimeter to area among the cluster's faces
    /// (per world unit): how far a face's screen area may be moved by the
    /// snapping of its corners, relative to the area itself.
    pub perimeter_per_area: f32,
}

/// The clusters of a mesh's triangles, in order: cluster `c` holds
/// triangles `c * CLUSTER ..`.
pub fn clusters(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Cluster> {
    triangles.par_chunks(CLUSTER).map(|run| cluster(positions, run)).collect()
}

fn cluster(positions: &[Vec3], run: &[[u32; 3]]) -> Cluster {
    let (mut min, mut max) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    let (mut sum, mut degenerate, mut perimeter_per_area) = (Vec3::ZERO, false, 0f32);
    for tri in run {
        let [a, b, c] = tri.map(|v| positions[v as usize]);
        min = min.min(a).min(b).min(c);
        max = max.max(a).max(b).max(c);
        let n = (b - a).cross(c - a);
        let length = n.length();
        // A face of no area has no facing of its own: on screen, snapped,
        // it may turn either way.
        if length > 0.0 && length.is_finite() {
            sum += n / length;
            let perimeter = (b - a).length() + (c - b).length() + (a - c).length();
            perimeter_per_area = perimeter_per_area.max(perimeter / (0.5 * length));
        } else {
            degenerate = true;
        }
    }
    let axis = sum.normalize_or_zero();
    let cone = if degenerate || axis == Vec3::ZERO || !perimeter_per_area.is_finite() {
        None
    } else {
        let cos_spread = run
            .iter()
            .map(|tri| {
                let [a, b, c] = tri.map(|v| positions[v as usize]);
                (b - a).cross(c - a).normalize().dot(axis)
            })
            .fold(1f32, f32::min);
        // Rounded down a little: the normals above were rounded.
        let cos_spread = cos_spread - 1e-5;
        (cos_spread > 0.0).then_some(Cone { axis, cos_spread, perimeter_per_area })
    };
    Cluster { min, max, cone }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of `n × n` squares in the plane z = 0, facing +z.
    fn plane(n: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let positions = (0..=n).flat_map(|y| (0..=n).map(move |x| Vec3::new(x as f32, y as f32, 0.0))).collect();
        let at = |x: u32, y: u32| y * (n + 1) + x;
        let triangles = (0..n)
            .flat_map(|y| {
                (0..n).flat_map(move |x| {
                    [[at(x, y), at(x + 1, y), at(x + 1, y + 1)], [at(x, y), at(x + 1, y + 1), at(x, y + 1)]]
                })
            })
            .collect();
        (positions, triangles)
    }

    #[test]
    fn a_plane_makes_runs_with_a_tight_cone_and_their_bounds() {
        let (positions, triangles) = plane(16);
        let c = clusters(&positions, &triangles);
        assert_eq!(c.len(), 512usize.div_ceil(CLUSTER));
        // The first run: rows 0 to 3 of squares.
        assert_eq!((c[0].min, c[0].max), (Vec3::ZERO, Vec3::new(16.0, 4.0, 0.0)));
        let cone = c[0].cone.expect("a cone");
        assert!(cone.axis.abs_diff_eq(Vec3::Z, 1e-6) && cone.cos_spread > 0.9999);
        // Perimeter over area of a right triangle of legs 1: (2 + √2) / 0.5.
        assert!((cone.perimeter_per_area - (2.0 + 2f32.sqrt()) * 2.0).abs() < 1e-4);
    }

    #[test]
    fn faces_over_a_half_space_or_of_no_area_have_no_cone() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        // A tetrahedron's four faces, outward.
        let closed = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        assert_eq!(clusters(&positions, &closed)[0].cone, None);
        let with_a_sliver = [[0, 1, 2], [0, 1, 1]];
        assert_eq!(clusters(&positions, &with_a_sliver)[0].cone, None);
        let one = clusters(&positions, &[[0, 1, 2]]);
        assert!(one[0].cone.is_some_and(|c| c.axis.abs_diff_eq(Vec3::Z, 1e-6)));
    }
}
