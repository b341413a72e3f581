//! Vertex normals computed from the faces around each vertex.

use glam::DVec3;
use rayon::prelude::*;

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
///
/// Each worker takes a range of the positions and goes through all the
/// triangles, adding only to its own positions: each sum is added up in
/// triangle order whichever worker holds it, so the normals have the same
/// bits for any number of threads. A triangle that touches two ranges is
/// weighed by each (the dragon's vertices and faces are written in one
/// sweep, so few do).
pub fn computed_normals(positions: &[DVec3], triangles: &[[u32; 3]], weighting: NormalWeighting) -> Vec<DVec3> {
    let mut normals = vec![DVec3::ZERO; positions.len()];
    let range = positions.len().div_ceil(rayon::current_num_threads()).max(1);
    normals.par_chunks_mut(range).enumerate().for_each(|(k, sums)| {
        let first = k * range;
        sum_range(positions, triangles, weighting, first, sums);
        sums.iter_mut().for_each(|n| *n = n.normalize_or_zero());
    });
    normals
}

/// Adds the weighted normals of the triangles into `sums`, which holds the
/// positions from index `first` on.
fn sum_range(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    weighting: NormalWeighting,
    first: usize,
    sums: &mut [DVec3],
) {
    let len = sums.len();
    let mine = |i: u32| (i as usize).wrapping_sub(first) < len;
    for t in triangles {
        if !t.iter().any(|&i| mine(i)) {
            continue;
        }
        let p = t.map(|i| positions[i as usize]);
        let cross = (p[1] - p[0]).cross(p[2] - p[0]);
        let mut add = |k: usize, n: DVec3| {
            if mine(t[k]) {
                sums[t[k] as usize - first] += n;
            }
        };
        match weighting {
            NormalWeighting::Area => (0..3).for_each(|k| add(k, cross)),
            NormalWeighting::Mean => {
                let n = cross.normalize_or_zero();
                (0..3).for_each(|k| add(k, n));
            }
            NormalWeighting::Angle => {
                let n = cross.normalize_or_zero();
                for k in 0..3 {
                    let a = p[(k + 1) % 3] - p[k];
                    let b = p[(k + 2) % 3] - p[k];
                    let angle = a.cross(b).length().atan2(a.dot(b));
                    add(k, n * angle);
                }
            }
        }
    }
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

    /// The same bits on any number of threads: each sum is added up in
    /// triangle order, whichever worker holds it.
    #[test]
    fn same_bits_on_any_number_of_threads() {
        let mut rng = crate::test_rng::XorShift(0x1234_5678_9abc_def1);
        let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        let positions: Vec<DVec3> = (0..500).map(|_| DVec3::new(unit(), unit(), unit())).collect();
        let mut rng = crate::test_rng::XorShift(0x0fed_cba9_8765_4321);
        // Indices from all over the table: most triangles touch several
        // workers' ranges, and many meet at each vertex.
        let triangles: Vec<[u32; 3]> =
            (0..3000).map(|_| std::array::from_fn(|_| (rng.next_u64() % 500) as u32)).collect();
        for weighting in [NormalWeighting::Area, NormalWeighting::Mean, NormalWeighting::Angle] {
            let on = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
                let n = pool.install(|| computed_normals(&positions, &triangles, weighting));
                n.iter().map(|v| v.to_array().map(f64::to_bits)).collect::<Vec<_>>()
            };
            let one = on(1);
            for threads in [2, 3, 7] {
                assert!(on(threads) == one, "{weighting:?} on {threads} threads");
            }
        }
    }

    #[test]
    fn degenerate_and_unused_vertices_get_zero() {
        let p = vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0, DVec3::Y];
        let n = computed_normals(&p, &[[0, 1, 2]], NormalWeighting::Angle);
        assert!(n.iter().all(|v| *v == DVec3::ZERO), "{n:?}");
    }
}
