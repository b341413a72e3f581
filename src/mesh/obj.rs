//! Wavefront OBJ: `v` (and the common `v x y z r g b` extension: a color
//! per vertex, linear RGB), `vn`, `vt` (texture coordinates, v flipped to
//! lumina's v down the image: v' = 1 − v), `f` (every `v/vt/vn` form,
//! negative indices), `mtllib` and `usemtl`. Other statements (`o`, `g`,
//! `s`, …) do not change how a mesh is lit, and are skipped.
//!
//! Hand-written rather than tobj: errors must name the line, a face corner
//! without `vn` must fall back to the computed normal per corner, and an
//! index out of range is an error, not a panic or a silent skip.

use super::{FileNormals, FileUvs, Mesh, MeshError, NO_MATERIAL, NO_NORMAL, NO_UV, fan, mtl, text};
use crate::lighting::{Color, MaterialPatch};
use glam::DVec3;
use std::collections::HashMap;
use std::path::Path;

pub(super) fn parse(path: &Path, bytes: &[u8], warnings: &mut Vec<String>) -> Result<Mesh, MeshError> {
    let mut mesh = Mesh::default();
    let mut normals = Vec::new();
    let mut corner_normals: Vec<[u32; 3]> = Vec::new();
    let mut uvs: Vec<[f32; 2]> = Vec::new();
    let mut corner_uvs: Vec<[u32; 3]> = Vec::new();
    let mut library: HashMap<String, MaterialPatch> = HashMap::new();
    let mut used: Vec<String> = Vec::new();
    let mut current = NO_MATERIAL;
    let mut corners: Vec<(u32, u32, u32)> = Vec::new();
    let mut colors = Vec::new();
    // Whether the vertices give colors (decided by the first), and the line
    // of one that breaks the rule.
    let (mut colored, mut partly_colored) = (None, None);

    for (line, text) in text::statements(bytes) {
        let mut words = text.split_ascii_whitespace();
        let Some(op) = words.next() else { continue };
        let fail = |reason: String| MeshError::at_line(path, line, reason);
        match op {
            "v" | "vn" => {
                let numbers = if op == "v" { 6 } else { 3 };
                let xyz: Vec<f64> = words
                    .take(numbers)
                    .map(|w| text::number(w.as_bytes()).filter(|x| x.is_finite()))
                    .collect::<Option<_>>()
                    .ok_or_else(|| fail(format!("'{op}' needs 3 finite numbers")))?;
                if xyz.len() < 3 {
                    return Err(fail(format!("'{op}' needs 3 finite numbers")));
                }
                let p = DVec3::new(xyz[0], xyz[1], xyz[2]);
                if op == "vn" {
                    normals.push(p);
                    continue;
                }
                mesh.positions.push(p);
                // `v x y z r g b`: a color per vertex (`v x y z w`, the
                // rational form, has none).
                match xyz[3..] {
                    [r, g, b] if colored != Some(false) => {
                        colored = Some(true);
                        colors.push(Color::from_f64([r, g, b]));
                    }
                    [_, _, _] => partly_colored = Some(line),
                    _ if colored == Some(true) => partly_colored = Some(line),
                    _ => colored = Some(false),
                }
            }
            "vt" => {
                // `vt u [v [w]]`: v and w default to 0.
                let uv: Vec<f64> = words
                    .take(2)
                    .map(|w| text::number(w.as_bytes()).filter(|x| x.is_finite()))
                    .collect::<Option<_>>()
                    .filter(|v: &Vec<f64>| !v.is_empty())
                    .ok_or_else(|| fail("'vt' needs 1 or 2 finite numbers".into()))?;
                let v = uv.get(1).copied().unwrap_or(0.0);
                uvs.push([uv[0] as f32, (1.0 - v) as f32]);
            }
            "f" => {
                corners.clear();
                for w in words {
                    corners.push(corner(w, mesh.positions.len(), uvs.len(), normals.len()).map_err(fail)?);
                }
                if corners.len() < 3 {
                    return Err(fail("a face needs at least 3 corners".into()));
                }
                fan(&corners, |[a, b, c]| {
                    mesh.triangles.push([a.0, b.0, c.0]);
                    corner_uvs.push([a.1, b.1, c.1]);
                    corner_normals.push([a.2, b.2, c.2]);
                    mesh.triangle_materials.push(current);
                });
            }
            "mtllib" => {
                let dir = path.parent().unwrap_or(Path::new("."));
                for name in words {
                    library.extend(mtl::parse_file(&dir.join(name), warnings)?);
                }
            }
            "usemtl" => {
                let name = words.collect::<Vec<_>>().join(" ");
                current = match used.iter().position(|n| *n == name) {
                    Some(k) => k as u32,
                    None => {
                        used.push(name);
                        (used.len() - 1) as u32
                    }
                };
            }
            _ => {}
        }
    }

    for name in &used {
        let patch = library.get(name).cloned().unwrap_or_else(|| {
            warnings
                .push(format!("{}: usemtl '{name}' is not defined in a .mtl file: using the defaults", path.display()));
            MaterialPatch::default()
        });
        mesh.materials.push(patch);
    }
    match partly_colored {
        None if colored == Some(true) => mesh.colors = Some(colors),
        None => {}
        Some(line) => warnings.push(format!(
            "{}:{line}: only some vertices give a color (v x y z r g b): the vertex colors are not used",
            path.display()
        )),
    }
    if corner_normals.iter().flatten().any(|&n| n != NO_NORMAL) {
        mesh.normals = Some(FileNormals { normals, corners: corner_normals });
    }
    if corner_uvs.iter().flatten().any(|&t| t != NO_UV) {
        mesh.uvs = Some(FileUvs { uvs, corners: corner_uvs });
    }
    Ok(mesh)
}

/// The mesh as OBJ text that [`parse`](crate::mesh::parse) reads back as the same mesh, bit for
/// bit: positions and normals in f64's shortest round-trip form, vertex
/// colors (`v x y z r g b`) where the mesh has them, faces as triangles
/// with a normal per corner where the mesh has them. Materials are not
/// written (a scene gives them).
pub fn write(mesh: &Mesh) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let num = |x: f64| x + 0.0; // no "-0"
    for (i, p) in mesh.positions.iter().enumerate() {
        let _ = write!(out, "v {} {} {}", num(p.x), num(p.y), num(p.z));
        if let Some(c) = mesh.colors.as_ref().map(|c| c[i]) {
            // The f32 channels as the f64 values they are: read as f64 and
            // rounded to f32, they come back exactly.
            let _ = write!(out, " {} {} {}", f64::from(c.r), f64::from(c.g), f64::from(c.b));
        }
        out.push('\n');
    }
    if let Some(n) = &mesh.normals {
        for v in &n.normals {
            let _ = writeln!(out, "vn {} {} {}", num(v.x), num(v.y), num(v.z));
        }
    }
    for (t, tri) in mesh.triangles.iter().enumerate() {
        out.push('f');
        for (k, v) in tri.iter().enumerate() {
            let _ = write!(out, " {}", v + 1);
            match mesh.normals.as_ref().map(|n| n.corners[t][k]) {
                Some(NO_NORMAL) | None => {}
                Some(n) => {
                    let _ = write!(out, "//{}", n + 1);
                }
            }
        }
        out.push('\n');
    }
    out
}

/// One face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`: its 0-based position
/// index, texture coordinate index (or [`NO_UV`]) and normal index (or
/// [`NO_NORMAL`]). Negative indices count back from the last element read
/// so far.
fn corner(word: &str, positions: usize, uvs: usize, normals: usize) -> Result<(u32, u32, u32), String> {
    let fields: Vec<&str> = word.split('/').collect();
    if fields.len() > 3 || fields[0].is_empty() {
        return Err(format!("malformed face corner '{word}'"));
    }
    let resolve = |s: &str, count: usize, what: &str| -> Result<u32, String> {
        let i: i64 = s.parse().map_err(|_| format!("malformed face corner '{word}'"))?;
        let index = match i {
            0 => return Err(format!("index 0 in face corner '{word}'")),
            i if i > 0 => i - 1,
            i => count as i64 + i,
        };
        if index < 0 || index >= count as i64 {
            let plural = match what {
                "vertex" => "vertices",
                "normal" => "normals",
                _ => "texture coordinates",
            };
            return Err(format!("{what} index out of range in '{word}' ({count} {plural} defined)"));
        }
        Ok(index as u32)
    };
    let v = resolve(fields[0], positions, "vertex")?;
    let t = match fields.get(1) {
        Some(s) if !s.is_empty() => resolve(s, uvs, "texture coordinate")?,
        _ => NO_UV,
    };
    let n = match fields.get(2) {
        Some(s) if !s.is_empty() => resolve(s, normals, "normal")?,
        _ => NO_NORMAL,
    };
    Ok((v, t, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(s: &str) -> Result<Mesh, MeshError> {
        parse(Path::new("t.obj"), s.as_bytes(), &mut vec![])
    }

    #[test]
    fn quads_fan_and_normals_per_corner() {
        let m = parse_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3 -1//1 # quad\n").unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        let n = m.normals.unwrap();
        assert_eq!(n.corners, vec![[0, 0, NO_NORMAL], [0, NO_NORMAL, 0]]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse_str("v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(e.to_string(), "t.obj:3: vertex index out of range in '3' (2 vertices defined)");
        let e = parse_str("v 0 0\n").unwrap_err();
        assert!(e.to_string().starts_with("t.obj:1: 'v' needs 3"), "{e}");
        let e = parse_str("v 0 0 nan\n").unwrap_err();
        assert!(e.to_string().starts_with("t.obj:1:"), "{e}");
        let e = parse_str("v 0 0 0\nf 1 1\n").unwrap_err();
        assert!(e.to_string().contains("at least 3 corners"), "{e}");
        let e = parse_str("v 0 0 0\nf 0 1 1\n").unwrap_err();
        assert!(e.to_string().contains("index 0"), "{e}");
        let e = parse_str("v 0 0 0\nf 1//x 1 1\n").unwrap_err();
        assert!(e.to_string().contains("malformed face corner"), "{e}");
    }

    #[test]
    fn texture_coordinates_per_corner_with_v_flipped() {
        let m = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25 0.75\nvt 1\nf 1/1 2/2 3\nf 1/-1 2/1/ 3//\n").unwrap();
        let uv = m.uvs.unwrap();
        assert_eq!(uv.uvs, vec![[0.25, 0.25], [1.0, 1.0]]);
        assert_eq!(uv.corners, vec![[0, 1, NO_UV], [1, 0, NO_UV]]);
        assert!(parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\n").unwrap().uvs.is_none());
        let e = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2 3\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.obj:5: texture coordinate index out of range in '1/2' (1 texture coordinates defined)"
        );
        let e = parse_str("vt x\n").unwrap_err();
        assert_eq!(e.to_string(), "t.obj:1: 'vt' needs 1 or 2 finite numbers");
    }

    #[test]
    fn vertex_colors_when_every_vertex_has_one() {
        let m = parse_str("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n").unwrap();
        assert_eq!(
            m.colors.unwrap(),
            vec![Color::new(1.0, 0.0, 0.0), Color::new(0.0, 1.0, 0.0), Color::new(0.0, 0.0, 0.5)]
        );
        // `v x y z w` is the rational form, not a color.
        assert!(parse_str("v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nf 1 2 3\n").unwrap().colors.is_none());
        for text in ["v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nf 1 2 3\n", "v 0 0 0\nv 1 0 0 1 1 1\nv 0 1 0\nf 1 2 3\n"] {
            let mut w = vec![];
            let m = parse(Path::new("t.obj"), text.as_bytes(), &mut w).unwrap();
            assert!(m.colors.is_none());
            assert!(w[0].starts_with("t.obj:2: only some vertices give a color"), "{w:?}");
        }
    }

    #[test]
    fn written_meshes_read_back_bit_for_bit() {
        let mut m = parse_str("v 0.1 -0 1e-7\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3\nf 2 4 3\n").unwrap();
        m.positions[0] = DVec3::new(0.1 + 0.2, std::f64::consts::PI, -1.0 / 3.0);
        m.colors = Some(vec![Color::new(0.1, 1.0 / 3.0, 0.7); 4]);
        let back = parse_str(&write(&m)).unwrap();
        let bits = |v: &[DVec3]| v.iter().map(|p| p.to_array().map(f64::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&back.positions), bits(&m.positions));
        assert_eq!(back.triangles, m.triangles);
        let (a, b) = (back.normals.unwrap(), m.normals.unwrap());
        assert_eq!((bits(&a.normals), a.corners), (bits(&b.normals), b.corners));
        assert_eq!(back.colors, m.colors);
    }

    #[test]
    fn undefined_material_warns_and_uses_defaults() {
        let mut w = vec![];
        let m = parse(Path::new("t.obj"), b"v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl nope\nf 1 2 3\n", &mut w).unwrap();
        assert_eq!(m.triangle_materials, vec![0]);
        assert_eq!(m.materials, vec![MaterialPatch::default()]);
        assert!(w[0].contains("usemtl 'nope'"), "{w:?}");
    }
}
