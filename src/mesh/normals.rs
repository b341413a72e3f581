//! Vertex normals computed from the faces around each vertex.

use glam::DVec3;

/// How the faces around a vertex are weighted when averaging their normals.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NormalWeighting {
    /// The sum of unnormalized cross products: each face counts by its area.
    #[default]
    Area,
    /// The lecture's arithmetic mean of the adjacent unit face normals.
    Mean,
    /// Unit face normals weighted by the face's angle at the vertex
    /// (Thürmer and Wüthrich), independent of how a surface is tessellated.
    Angle,
}

/// One normal per position: the weighted sum of the normals of the
/// triangles that use that position index (no welding of equal
/// coordinates), normalized. Degenerate triangles contribute nothing, and a
/// vertex whose sum is zero gets a zero normal (lit by ambient and emission
/// only).
pub fn computed_normals(positions: &[DVec3], triangles: &[[u32; 3]], weighting: NormalWeighting) -> Vec<DVec3> {
    let mut sum = vec![DVec3::ZERO; positions.len()];
    for t in triangles {
        let p = t.map(|i| positions[i as usize]);
        let cross = (p[1] - p[0]).cross(p[2] - p[0]);
        match weighting {
            NormalWeighting::Area => t.iter().for_each(|&i| sum[i as usize] += cross),
            NormalWeighting::Mean => {
                let n = cross.normalize_or_zero();
                t.iter().for_each(|&i| sum[i as usize] += n);
            }
            NormalWeighting::Angle => {
                let n = cross.normalize_or_zero();
                for k in 0..3 {
                    let a = p[(k + 1) % 3] - p[k];
                    let b = p[(k + 2) % 3] - p[k];
                    let angle = a.cross(b).length().atan2(a.dot(b));
                    sum[t[k] as usize] += n * angle;
                }
            }
        }
    }
    sum.into_iter().map(DVec3::normalize_or_zero).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A corner where a big and a small triangle meet at a right angle:
    /// each weighting gives a different normal.
    fn corner() -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let p = vec![DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.0, 2.0, 0.0), DVec3::new(0.0, 0.0, 1.0)];
        (p, vec![[0, 1, 2], [0, 3, 1]])
    }

    #[test]
    fn weightings_differ_as_defined() {
        let (p, t) = corner();
        let area = computed_normals(&p, &t, NormalWeighting::Area)[0];
        let mean = computed_normals(&p, &t, NormalWeighting::Mean)[0];
        let angle = computed_normals(&p, &t, NormalWeighting::Angle)[0];
        // Area: (0,0,4) + (0,2,0) -> normalize(0, 2, 4).
        assert!((area - DVec3::new(0.0, 2.0, 4.0).normalize()).length() < 1e-15);
        // Mean: +z and +y, equally.
        assert!((mean - DVec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-15);
        // Both corners are right angles, so angle weighting equals the mean here.
        assert!((angle - mean).length() < 1e-15);
        // Vertex 2 only touches the first triangle.
        assert_eq!(computed_normals(&p, &t, NormalWeighting::Area)[2], DVec3::Z);
    }

    #[test]
    fn degenerate_and_unused_vertices_get_zero() {
        let p = vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0, DVec3::Y];
        let n = computed_normals(&p, &[[0, 1, 2]], NormalWeighting::Angle);
        assert!(n.iter().all(|v| *v == DVec3::ZERO), "{n:?}");
    }
}
