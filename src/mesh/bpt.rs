//! Bicubic Bézier patches in the plain BPT text format: the number of
//! patches, then per patch a line `3 3` (its degrees in u and v) and its 16
//! control points, one `x y z` per line, row by row. A patch's u runs along
//! its rows (the column index), v from row to row: so `∂p/∂u × ∂p/∂v`
//! points out of Newell's teapot, which ships in this form
//! (`examples/teapot.bpt`), for every one of its 32 patches.
//!
//! Only bicubic patches are read: another degree is an error naming its
//! line, as is a malformed number, a missing point, or text after the last
//! patch. The patch count is checked against the lines the file has
//! before anything is allocated.

use super::read::read_file;
use super::{MeshError, text};
use glam::DVec3;
use std::path::Path;

/// One bicubic patch: `points[i][j]`, row i (at v = i/3), column j (at
/// u = j/3).
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// The control points.
    pub points: [[DVec3; 4]; 4],
}

/// The cubic Bernstein polynomials at t and their derivatives.
fn bernstein(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t],
        [-3.0 * s * s, 3.0 * s * s - 6.0 * t * s, 6.0 * t * s - 3.0 * t * t, 3.0 * t * t],
    )
}

impl Patch {
    /// The point, ∂p/∂u, ∂p/∂v and ∂²p/∂u∂v at (u, v).
    pub fn eval(&self, u: f64, v: f64) -> [DVec3; 4] {
        let ((bu, du), (bv, dv)) = (bernstein(u), bernstein(v));
        let mut out = [DVec3::ZERO; 4];
        for i in 0..4 {
            for j in 0..4 {
                let p = self.points[i][j];
                out[0] += bv[i] * bu[j] * p;
                out[1] += bv[i] * du[j] * p;
                out[2] += dv[i] * bu[j] * p;
                out[3] += dv[i] * du[j] * p;
            }
        }
        out
    }
}

/// Reads a BPT file.
pub fn load(path: &Path) -> Result<Vec<Patch>, MeshError> {
    parse(path, &read_file(path, false)?)
}

/// Parses the text of a BPT file; `path` names it in messages.
pub fn parse(path: &Path, bytes: &[u8]) -> Result<Vec<Patch>, MeshError> {
    let text = std::str::from_utf8(bytes).map_err(|_| MeshError::at(path, "not UTF-8 text"))?;
    // Blank lines are skipped; every other line is one record.
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty());
    let last_line = text.lines().count();
    let fail = |line: usize, reason: String| MeshError::at_line(path, line, reason);
    let numbers = |line: usize, l: &str, n: usize, what: &str| -> Result<Vec<f64>, MeshError> {
        let v: Option<Vec<f64>> = l.split_ascii_whitespace().map(|w| text::number(w.as_bytes())).collect();
        match v {
            Some(v) if v.len() == n && v.iter().all(|x| x.is_finite()) => Ok(v),
            _ => Err(fail(line, format!("expected {what}, got '{l}'"))),
        }
    };
    let Some((line, first)) = lines.next() else {
        return Err(MeshError::at(path, "empty BPT file: expected the number of patches"));
    };
    let count: usize =
        first.parse().map_err(|_| fail(line, format!("expected the number of patches, got '{first}'")))?;
    if count == 0 {
        return Err(fail(line, "the file has no patches".into()));
    }
    // Each patch takes 17 lines: a bound checked before allocating.
    let available = text.lines().filter(|l| !l.trim().is_empty()).count().saturating_sub(1);
    if count > available / 17 {
        return Err(fail(
            line,
            format!("{count} patches need {} lines, more than the {available} the file has", count.saturating_mul(17)),
        ));
    }
    let mut patches = Vec::with_capacity(count);
    for k in 0..count {
        let (line, l) = lines.next().ok_or_else(|| fail(last_line, format!("patch {}: missing", k + 1)))?;
        let degrees = numbers(line, l, 2, "the patch's degrees '3 3'")?;
        if degrees != [3.0, 3.0] {
            return Err(fail(line, format!("patch {}: degrees '{l}': only bicubic patches (3 3) are read", k + 1)));
        }
        let mut points = [[DVec3::ZERO; 4]; 4];
        for n in 0..16 {
            let (line, l) =
                lines.next().ok_or_else(|| fail(last_line, format!("patch {}: {} control points of 16", k + 1, n)))?;
            let p = numbers(line, l, 3, "a control point 'x y z'")?;
            points[n / 4][n % 4] = DVec3::new(p[0], p[1], p[2]);
        }
        patches.push(Patch { points });
    }
    if let Some((line, l)) = lines.next() {
        return Err(fail(line, format!("text after the last of {count} patches: '{l}'")));
    }
    Ok(patches)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat_patch() -> String {
        let mut s = String::from("3 3\n");
        for i in 0..4 {
            for j in 0..4 {
                s += &format!("{i} {j} 0\n");
            }
        }
        s
    }

    #[test]
    fn reads_patches_row_by_row() {
        let text = format!("2\n{}\n{}", flat_patch(), flat_patch());
        let patches = parse(Path::new("t.bpt"), text.as_bytes()).unwrap();
        assert_eq!(patches.len(), 2);
        assert_eq!(patches[0].points[1][2], DVec3::new(1.0, 2.0, 0.0));
        // A plane of evenly spaced points, row i at x = i, column j at
        // y = j: p(u, v) = (3v, 3u, 0).
        let [p, pu, pv, puv] = patches[0].eval(0.25, 0.5);
        assert!((p - DVec3::new(1.5, 0.75, 0.0)).length() < 1e-12, "{p}");
        assert!((pu - DVec3::new(0.0, 3.0, 0.0)).length() < 1e-12 && (pv - DVec3::new(3.0, 0.0, 0.0)).length() < 1e-12);
        assert!(puv.length() < 1e-12);
    }

    #[test]
    fn errors_name_the_line() {
        let e = |text: String| parse(Path::new("t.bpt"), text.as_bytes()).unwrap_err().to_string();
        assert_eq!(e("x\n".into()), "t.bpt:1: expected the number of patches, got 'x'");
        assert!(
            e(format!("1\n{}", flat_patch().replace("1 2 0", "1 two 0")))
                .starts_with("t.bpt:9: expected a control point")
        );
        assert!(
            e(format!("1\n{}", flat_patch().replace("3 3", "2 3")))
                .contains("t.bpt:2: patch 1: degrees '2 3': only bicubic")
        );
        let truncated: String = format!("1\n{}", flat_patch()).lines().take(10).map(|l| format!("{l}\n")).collect();
        assert!(e(truncated).contains("more than the 9 the file has"));
        assert!(e(format!("2\n{}", flat_patch())).contains("2 patches need 34 lines"));
        assert!(e(format!("1\n{}0 0 0\n", flat_patch())).starts_with("t.bpt:19: text after the last of 1 patches"));
        assert!(e("0\n".into()).contains("no patches"));
        assert!(e(String::new()).contains("empty BPT file"));
        assert!(e("99999999999\n3 3\n".into()).contains("99999999999 patches need"));
    }
}
