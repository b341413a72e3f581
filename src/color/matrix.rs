//! 3×3 matrices for the linear steps of the CIE-based models.

pub(super) type Mat3 = [[f64; 3]; 3];

pub(super) fn mul(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    m.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
}

/// The inverse by cofactors. The published inverse matrices are rounded to
/// a few digits, so forward and back would not round-trip to 1e-12; the
/// exact inverse of the forward matrix does.
pub(super) fn inverse(m: &Mat3) -> Mat3 {
    let cof = |r: usize, c: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (c1, c2) = ((c + 1) % 3, (c + 2) % 3);
        m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]
    };
    let det = m[0][0] * cof(0, 0) + m[0][1] * cof(0, 1) + m[0][2] * cof(0, 2);
    let mut inv = [[0.0; 3]; 3];
    for (r, row) in inv.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = cof(c, r) / det;
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity() {
        let m = [[2.0, 1.0, 0.5], [0.0, 3.0, 1.0], [1.0, 0.0, 4.0]];
        let inv = inverse(&m);
        for (i, basis) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].into_iter().enumerate() {
            let back = mul(&m, mul(&inv, basis));
            for (k, x) in back.into_iter().enumerate() {
                let want = if k == i { 1.0 } else { 0.0 };
                assert!((x - want).abs() < 1e-15, "{back:?}");
            }
        }
    }
}
