//! PLY (Stanford polygon format): ascii, binary little and big endian.
//!
//! `vertex` gives `x y z` and, when all three are present, `nx ny nz`
//! (and `red green blue`: vertex colors; `u v`, `s t` or `texture_u
//! texture_v`: texture coordinates, v flipped to lumina's v down the image);
//! `face` gives `vertex_indices` (or `vertex_index`). Every other element
//! and property is read past and ignored. Element counts are checked
//! against the bytes left before anything is allocated, so a header that
//! declares 10^12 vertices is an error, not an allocation failure.
//!
//! An ASCII body with one record per line (as writers lay it out) is read
//! in parallel by [`lines`]; anything else, and every error, is
//! read token by token by [`tokens`].
//!
//! Hand-written: the PLY crates either build a generic property map per
//! element (several times slower on the 871k-triangle dragon) or do not
//! bound counts before allocating.

mod header;
mod lines;
mod tokens;

pub(crate) use lines::read_gz_streaming;

use crate::mesh::{Mesh, MeshError};
use header::{mesh_of, parse_header};
use std::path::Path;

pub(crate) fn parse(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    parse_with(path, bytes, true)
}

/// [`parse`] with the token reader only: what the parallel line reader must
/// agree with (the fuzz target checks it).
pub(crate) fn parse_by_tokens(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    parse_with(path, bytes, false)
}

fn parse_with(path: &Path, bytes: &[u8], lines: bool) -> Result<Mesh, MeshError> {
    let header = parse_header(path, bytes)?;
    let body = &bytes[header.body..];
    if lines && header.is_ascii() {
        if let Some(b) = lines::read(&header, body) {
            return Ok(mesh_of(b));
        }
    }
    tokens::read(path, &header, body)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn ascii(body: &str) -> String {
        format!(
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n{body}"
        )
    }

    #[test]
    fn ascii_quad_fans_and_ignores_extra_properties() {
        let m =
            parse(Path::new("q.ply"), ascii("0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n4 0 1 2 3\n").as_bytes()).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(m.normals.is_none());
    }

    /// The token reader alone, as the parallel line reader's fallback.
    fn by_tokens(bytes: &[u8]) -> Mesh {
        parse_by_tokens(Path::new("t.ply"), bytes).unwrap()
    }

    /// A PLY of a `rows`×`rows` grid, with normals, an extra property per
    /// vertex and per face, and quads.
    fn grid(rows: usize) -> String {
        let mut s = format!(
            "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty float confidence\nproperty float nx\nproperty float ny\nproperty float nz\nelement face {}\nproperty uchar flags\nproperty list uchar int vertex_indices\nend_header\n",
            rows * rows,
            (rows - 1) * (rows - 1)
        );
        for i in 0..rows * rows {
            let (x, y) = (i % rows, i / rows);
            s += &format!("{} {} -0.0{} 1 0 0.{} 1\n", x as f64 * 0.001, y as f64 * 0.0137, i % 97, i % 10);
        }
        for i in 0..(rows - 1) * (rows - 1) {
            let (x, y) = (i % (rows - 1), i / (rows - 1));
            let v = y * rows + x;
            s += &format!("7 4 {} {} {} {}\n", v, v + 1, v + rows + 1, v + rows);
        }
        s
    }

    #[test]
    fn parallel_lines_equal_the_token_reader() {
        // Large enough for many pieces of parallel work.
        let text = grid(160);
        assert!(text.len() > 4 * 256 * 1024);
        let fast = parse(Path::new("t.ply"), text.as_bytes()).unwrap();
        let slow = by_tokens(text.as_bytes());
        assert_eq!(fast.positions, slow.positions);
        assert_eq!(fast.triangles, slow.triangles);
        assert_eq!(fast.normals.as_ref().map(|n| &n.normals), slow.normals.as_ref().map(|n| &n.normals));
        assert_eq!(fast.positions.len(), 160 * 160);
        assert_eq!(fast.triangles.len(), 2 * 159 * 159);
        // Without a final newline, too.
        let trimmed = parse(Path::new("t.ply"), text.trim_end().as_bytes()).unwrap();
        assert_eq!(trimmed.triangles, slow.triangles);
    }

    #[test]
    fn records_not_one_per_line_fall_back_to_tokens() {
        let text = grid(40);
        let line_broken = text.replacen("\n7 4 ", "\n7\n4 ", 3);
        let blank_line = text.replacen("\n7 4 ", "\n\n7 4 ", 1);
        let two_per_line = text.replacen("1\n7 4 ", "1 7 4 ", 1) + "7 4 0 1 41 40\n";
        let reference = by_tokens(text.as_bytes());
        for variant in [line_broken, blank_line, two_per_line] {
            let header = parse_header(Path::new("t.ply"), variant.as_bytes()).unwrap();
            assert!(lines::read(&header, &variant.as_bytes()[header.body..]).is_none());
            let m = parse(Path::new("t.ply"), variant.as_bytes()).unwrap();
            assert_eq!(m.positions, reference.positions);
            assert_eq!(m.triangles.len(), reference.triangles.len());
        }
    }

    #[test]
    fn texture_coordinates_under_each_name_with_v_flipped() {
        for (u, v) in [("u", "v"), ("s", "t"), ("texture_u", "texture_v")] {
            let text = format!(
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float {u}\nproperty float {v}\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 1 0.25\n0 1 0 0.5 1\n3 0 1 2\n"
            );
            for m in [parse(Path::new("t.ply"), text.as_bytes()).unwrap(), by_tokens(text.as_bytes())] {
                let uv = m.uvs.expect("texture coordinates");
                assert_eq!(uv.uvs, vec![[0.0, 1.0], [1.0, 0.75], [0.5, 0.0]], "{u} {v}");
                assert_eq!(uv.corners, vec![[0, 1, 2]]);
            }
        }
        assert!(
            parse(Path::new("q.ply"), ascii("0 0 0 9\n1 0 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 2\n").as_bytes())
                .unwrap()
                .uvs
                .is_none()
        );
    }

    #[test]
    fn vertex_colors_as_uchar_or_float() {
        use crate::lighting::Color;
        let header = |ty: &str| {
            format!(
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty {ty} red\nproperty {ty} green\nproperty {ty} blue\nproperty {ty} alpha\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
            )
        };
        let uchar = header("uchar") + "0 0 0 255 0 51 255\n1 0 0 0 255 0 128\n0 1 0 0 0 255 0\n3 0 1 2\n";
        let float = header("float") + "0 0 0 1 0 0.2 1\n1 0 0 0 1 0 0.5\n0 1 0 0 0 1 0\n3 0 1 2\n";
        for text in [uchar, float] {
            // The line reader and the token reader alike.
            for m in [parse(Path::new("c.ply"), text.as_bytes()).unwrap(), by_tokens(text.as_bytes())] {
                let colors = m.colors.expect("vertex colors");
                assert_eq!(colors[0], Color::new(1.0, 0.0, 0.2));
                assert_eq!(colors[1..], [Color::new(0.0, 1.0, 0.0), Color::new(0.0, 0.0, 1.0)]);
            }
        }
        // A color of another type is not read; without one, none.
        let short = header("short") + "0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 0\n3 0 1 2\n";
        assert!(parse(Path::new("c.ply"), short.as_bytes()).unwrap().colors.is_none());
        assert!(
            parse(Path::new("q.ply"), ascii("0 0 0 9\n1 0 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 2\n").as_bytes())
                .unwrap()
                .colors
                .is_none()
        );
        let bad = header("float") + "0 0 0 -1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 0\n3 0 1 2\n";
        let e = crate::mesh::parse(crate::mesh::MeshFormat::Ply, Path::new("c.ply"), bad.as_bytes(), &mut vec![])
            .unwrap_err();
        assert!(e.to_string().contains("vertex 1 has a color that is negative"), "{e}");
    }

    #[test]
    fn binary_both_endians() {
        for big in [false, true] {
            let mut b = format!(
                "ply\nformat binary_{}_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n",
                if big { "big" } else { "little" }
            )
            .into_bytes();
            for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
                b.extend(if big { v.to_be_bytes() } else { v.to_le_bytes() });
            }
            b.push(3);
            for i in [0u32, 1, 2] {
                b.extend(if big { i.to_be_bytes() } else { i.to_le_bytes() });
            }
            let m = parse(Path::new("b.ply"), &b).unwrap();
            assert_eq!(m.positions[1], DVec3::X);
            assert_eq!(m.triangles, vec![[0, 1, 2]]);
        }
    }

    #[test]
    fn errors() {
        let e =
            parse(Path::new("q.ply"), ascii("0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 9\n").as_bytes()).unwrap_err();
        assert_eq!(e.to_string(), "q.ply:15: face 1: vertex index 9 out of range (4 vertices)");
        let e =
            parse(Path::new("q.ply"), ascii("0 0 0 0\n1 0 x 0\n1 1 0 0\n0 1 0 0\n3 0 1 2\n").as_bytes()).unwrap_err();
        assert_eq!(e.to_string(), "q.ply:12: 'x' is not a number");
        let e = parse(Path::new("q.ply"), ascii("0 0 0 0\n1 0 0 0\n").as_bytes()).unwrap_err();
        assert!(e.to_string().contains("declares 4 records"), "{e}");
        let e = parse(Path::new("q.ply"), ascii("0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n3 0 1").as_bytes()).unwrap_err();
        assert!(e.to_string().contains("unexpected end of data"), "{e}");
        let huge = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
        let e = parse(Path::new("h.ply"), huge.as_bytes()).unwrap_err();
        assert!(e.to_string().contains("declares 1000000000000 records"), "{e}");
        let e = parse(Path::new("h.ply"), b"PLY\n").unwrap_err();
        assert!(e.to_string().contains("not a PLY file"), "{e}");
        let e = parse(Path::new("h.ply"), b"ply\nformat ascii 1.0\nelement vertex\n").unwrap_err();
        assert_eq!(e.to_string(), "h.ply:3: malformed PLY header line 'element vertex'");
    }
}
