//! STL, binary and ascii. Facet normals are not read: STL corners are never
//! shared, so the computed normals are the facets' geometric normals
//! anyway, without trusting the files' often-wrong normals.

use super::text::Tokens;
use super::{Mesh, MeshError, NO_MATERIAL, text};
use glam::DVec3;
use std::path::Path;

pub(super) fn parse(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    // A binary STL is recognised by its size, not by the first bytes: many
    // exporters write "solid" into a binary header.
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes(bytes[80..84].try_into().expect("4 bytes")) as u64;
        if bytes.len() as u64 == 84 + 50 * n {
            return Ok(binary(bytes, n as usize));
        }
    }
    if !bytes.trim_ascii_start().starts_with(b"solid") {
        return Err(MeshError::at(
            path,
            "neither a binary STL (its size does not match its triangle count) nor an ascii STL (no 'solid')",
        ));
    }
    ascii(path, bytes)
}

fn binary(bytes: &[u8], n: usize) -> Mesh {
    let mut positions = Vec::with_capacity(3 * n);
    for record in bytes[84..].chunks_exact(50) {
        for corner in 0..3 {
            let at = 12 + 12 * corner;
            let f = |k: usize| {
                f64::from(f32::from_le_bytes(record[at + 4 * k..at + 4 * k + 4].try_into().expect("4 bytes")))
            };
            positions.push(DVec3::new(f(0), f(1), f(2)));
        }
    }
    soup(positions)
}

fn ascii(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    let mut tokens = Tokens::new(bytes, 1);
    let mut positions = Vec::new();
    while let Some(tok) = tokens.next_token() {
        if tok != b"vertex" {
            continue;
        }
        let mut p = [0.0; 3];
        for c in &mut p {
            let line = tokens.line();
            *c = tokens
                .next_token()
                .and_then(text::number)
                .ok_or_else(|| MeshError::at_line(path, line, "malformed vertex coordinate"))?;
        }
        positions.push(DVec3::from_array(p));
    }
    if positions.len() % 3 != 0 {
        return Err(MeshError::at(
            path,
            format!("malformed ascii STL: {} vertices, not a multiple of 3", positions.len()),
        ));
    }
    Ok(soup(positions))
}

/// Every three positions make a triangle of their own.
fn soup(positions: Vec<DVec3>) -> Mesh {
    let n = positions.len() / 3;
    let triangles = (0..n as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    Mesh { positions, triangles, triangle_materials: vec![NO_MATERIAL; n], ..Mesh::default() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_facets() {
        let s = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        let m = parse(Path::new("t.stl"), s).unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
        assert_eq!(m.positions[1], DVec3::X);
    }

    #[test]
    fn binary_with_solid_in_its_header() {
        let mut b = b"solid but binary".to_vec();
        b.resize(80, 0);
        b.extend(1u32.to_le_bytes());
        b.extend([0u8; 12]);
        for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            b.extend(v.to_le_bytes());
        }
        b.extend([0u8; 2]);
        let m = parse(Path::new("t.stl"), &b).unwrap();
        assert_eq!(m.positions[2], DVec3::Y);
    }

    #[test]
    fn errors() {
        let e = parse(Path::new("t.stl"), b"solid\nvertex 0 0 x\n").unwrap_err();
        assert_eq!(e.to_string(), "t.stl:2: malformed vertex coordinate");
        let e = parse(Path::new("t.stl"), b"solid\nvertex 0 0 0\n").unwrap_err();
        assert!(e.to_string().contains("not a multiple of 3"));
        let e = parse(Path::new("t.stl"), b"garbage").unwrap_err();
        assert!(e.to_string().contains("neither a binary STL"));
    }
}
