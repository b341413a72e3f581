//! PLY (Stanford polygon format): ascii, binary little and big endian.
//!
//! `vertex` gives `x y z` and, when all three are present, `nx ny nz`;
//! `face` gives `vertex_indices` (or `vertex_index`). Every other element
//! and property is read past and ignored. Element counts are checked
//! against the bytes left before anything is allocated, so a header that
//! declares 10^12 vertices is an error, not an allocation failure.
//!
//! An ASCII body with one record per line (as writers lay it out) is read
//! in parallel by [`super::ply_lines`]; anything else, and every error, is
//! read token by token here.
//!
//! Hand-written: the PLY crates either build a generic property map per
//! element (several times slower on the 871k-triangle dragon) or do not
//! bound counts before allocating.

use super::text::{self, Tokens};
use super::{FileNormals, Mesh, MeshError, NO_MATERIAL, fan};
use glam::DVec3;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Ascii,
    Binary { big_endian: bool },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
pub(super) struct Property {
    pub name: String,
    /// For a list, the type of its length; the item type is `value`.
    pub list: Option<Scalar>,
    pub value: Scalar,
}

#[derive(Clone, Debug)]
pub(super) struct Element {
    pub name: String,
    pub count: u64,
    pub properties: Vec<Property>,
}

pub(super) struct Header {
    format: Format,
    pub elements: Vec<Element>,
    /// Byte offset of the body, and the line it starts on.
    pub body: usize,
    body_line: usize,
}

impl Header {
    pub(super) fn is_ascii(&self) -> bool {
        self.format == Format::Ascii
    }
}

pub(super) fn parse_header(path: &Path, bytes: &[u8]) -> Result<Header, MeshError> {
    if !bytes.starts_with(b"ply") {
        return Err(MeshError::at(path, "not a PLY file (no 'ply' magic)"));
    }
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut pos = 0;
    for line_no in 1.. {
        let Some(len) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(MeshError::at(path, "no end_header in the PLY header"));
        };
        let line = String::from_utf8_lossy(&bytes[pos..pos + len]);
        pos += len + 1;
        let w: Vec<&str> = line.split_ascii_whitespace().collect();
        let fail = || MeshError::at_line(path, line_no, format!("malformed PLY header line '{}'", line.trim()));
        match w.as_slice() {
            [] | ["ply"] => {}
            ["comment" | "obj_info", ..] => {}
            ["end_header"] => {
                let format = format.ok_or_else(|| MeshError::at(path, "no format line in the PLY header"))?;
                return Ok(Header { format, elements, body: pos, body_line: line_no + 1 });
            }
            ["format", f, _version] => {
                format = Some(match *f {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::Binary { big_endian: false },
                    "binary_big_endian" => Format::Binary { big_endian: true },
                    _ => {
                        return Err(MeshError::at_line(path, line_no, format!("unknown PLY format '{f}'")));
                    }
                });
            }
            ["element", name, count] => elements.push(Element {
                name: name.to_string(),
                count: count.parse().map_err(|_| fail())?,
                properties: vec![],
            }),
            ["property", "list", len, item, name] => {
                let e = elements.last_mut().ok_or_else(fail)?;
                e.properties.push(Property {
                    name: name.to_string(),
                    list: Some(Scalar::parse(len).ok_or_else(fail)?),
                    value: Scalar::parse(item).ok_or_else(fail)?,
                });
            }
            ["property", ty, name] => {
                let e = elements.last_mut().ok_or_else(fail)?;
                e.properties.push(Property {
                    name: name.to_string(),
                    list: None,
                    value: Scalar::parse(ty).ok_or_else(fail)?,
                });
            }
            _ => return Err(fail()),
        }
    }
    unreachable!("the header loop only ends by returning")
}

/// Reads the values of a PLY body, one at a time, ascii or binary.
trait Values {
    fn scalar(&mut self, ty: Scalar) -> Result<f64, MeshError>;
    /// A list length.
    fn length(&mut self, ty: Scalar) -> Result<usize, MeshError> {
        let n = self.scalar(ty)?;
        // A whole number that fits: the cast saturates and maps NaN to 0,
        // so anything else fails the round trip.
        if (n as u32) as f64 != n {
            return Err(self.error(format!("invalid list length {n}")));
        }
        Ok(n as usize)
    }
    fn error(&mut self, reason: String) -> MeshError;
    fn remaining(&self) -> usize;
}

struct Ascii<'a> {
    path: &'a Path,
    tokens: Tokens<'a>,
    /// The line of the last token read: where an error is.
    line: usize,
}

impl Values for Ascii<'_> {
    fn scalar(&mut self, _ty: Scalar) -> Result<f64, MeshError> {
        self.line = self.tokens.line();
        let Some(tok) = self.tokens.next_token() else {
            return Err(self.error("unexpected end of data".into()));
        };
        text::index(tok).ok_or_else(|| {
            let t = String::from_utf8_lossy(tok).into_owned();
            self.error(format!("'{t}' is not a number"))
        })
    }
    fn error(&mut self, reason: String) -> MeshError {
        MeshError::at_line(self.path, self.line, reason)
    }
    fn remaining(&self) -> usize {
        self.tokens.remaining()
    }
}

struct Binary<'a> {
    path: &'a Path,
    bytes: &'a [u8],
    pos: usize,
    big_endian: bool,
}

impl Binary<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], MeshError> {
        let Some(chunk) = self.bytes.get(self.pos..self.pos + N) else {
            return Err(self.error("unexpected end of data".into()));
        };
        self.pos += N;
        let mut b: [u8; N] = chunk.try_into().expect("N bytes");
        if self.big_endian {
            b.reverse();
        }
        Ok(b)
    }
}

impl Values for Binary<'_> {
    fn scalar(&mut self, ty: Scalar) -> Result<f64, MeshError> {
        Ok(match ty {
            Scalar::I8 => f64::from(i8::from_le_bytes(self.take()?)),
            Scalar::U8 => f64::from(u8::from_le_bytes(self.take()?)),
            Scalar::I16 => f64::from(i16::from_le_bytes(self.take()?)),
            Scalar::U16 => f64::from(u16::from_le_bytes(self.take()?)),
            Scalar::I32 => f64::from(i32::from_le_bytes(self.take()?)),
            Scalar::U32 => f64::from(u32::from_le_bytes(self.take()?)),
            Scalar::F32 => f64::from(f32::from_le_bytes(self.take()?)),
            Scalar::F64 => f64::from_le_bytes(self.take()?),
        })
    }
    fn error(&mut self, reason: String) -> MeshError {
        MeshError::at_byte(self.path, self.pos, reason)
    }
    fn remaining(&self) -> usize {
        self.bytes.len().saturating_sub(self.pos)
    }
}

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
    match header.format {
        Format::Ascii => {
            if let Some(b) = super::ply_lines::read(&header, body).filter(|_| lines) {
                return Ok(mesh_of(b.positions, b.normals, b.triangles));
            }
            read_body(&header, &mut Ascii { path, tokens: Tokens::new(body, header.body_line), line: header.body_line })
        }
        Format::Binary { big_endian } => read_body(&header, &mut Binary { path, bytes: body, pos: 0, big_endian }),
    }
}

fn read_body(header: &Header, r: &mut impl Values) -> Result<Mesh, MeshError> {
    let vertex_count = header.elements.iter().find(|e| e.name == "vertex").map_or(0, |e| e.count);
    let mut mesh = Mesh::default();
    let mut normals: Vec<DVec3> = Vec::new();
    let mut corners: Vec<u32> = Vec::new();
    for element in &header.elements {
        // Each record takes at least one byte per value (binary) or two
        // (a digit and a separator, ascii): a bound checked before allocating.
        let min_record: usize = element.properties.iter().map(|p| p.list.unwrap_or(p.value).size().min(2)).sum();
        if element.count.saturating_mul(min_record.max(1) as u64) > r.remaining() as u64 + 1 {
            return Err(r.error(format!(
                "element '{}' declares {} records, more than the {} bytes left can hold",
                element.name,
                element.count,
                r.remaining()
            )));
        }
        let count = element.count as usize;
        let find = |n: &str| element.properties.iter().position(|p| p.name == n && p.list.is_none());
        match element.name.as_str() {
            "vertex" => {
                let [Some(x), Some(y), Some(z)] = [find("x"), find("y"), find("z")] else {
                    return Err(r.error("the vertex element has no x, y, z".into()));
                };
                let normal = match [find("nx"), find("ny"), find("nz")] {
                    [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                    _ => None,
                };
                mesh.positions.reserve_exact(count);
                if normal.is_some() {
                    normals.reserve_exact(count);
                }
                let mut values = vec![0.0; element.properties.len()];
                for _ in 0..count {
                    read_record(element, r, &mut values, |_, _| Ok(()))?;
                    mesh.positions.push(DVec3::new(values[x], values[y], values[z]));
                    if let Some([a, b, c]) = normal {
                        normals.push(DVec3::new(values[a], values[b], values[c]));
                    }
                }
            }
            "face" => {
                let list = element
                    .properties
                    .iter()
                    .position(|p| p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index"))
                    .ok_or_else(|| r.error("the face element has no vertex_indices list".into()))?;
                mesh.triangles.reserve(count);
                let mut values = vec![0.0; element.properties.len()];
                for face in 0..count {
                    corners.clear();
                    read_record(element, r, &mut values, |k, v| {
                        if k == list {
                            if (v as u32) as f64 != v || v >= vertex_count as f64 {
                                return Err(format!(
                                    "face {}: vertex index {v} out of range ({vertex_count} vertices)",
                                    face + 1
                                ));
                            }
                            corners.push(v as u32);
                        }
                        Ok(())
                    })?;
                    if corners.len() < 3 {
                        return Err(r.error(format!("face {} has fewer than 3 corners", face + 1)));
                    }
                    fan(&corners, |t| mesh.triangles.push(t));
                }
            }
            _ => {
                let mut values = vec![0.0; element.properties.len()];
                for _ in 0..count {
                    read_record(element, r, &mut values, |_, _| Ok(()))?;
                }
            }
        }
    }
    if !header.elements.iter().any(|e| e.name == "vertex") {
        return Err(r.error("no vertex element".into()));
    }
    Ok(mesh_of(mesh.positions, normals, mesh.triangles))
}

/// The mesh of a PLY body's vertices (with their normals, if any) and
/// triangles.
pub(super) fn mesh_of(positions: Vec<DVec3>, normals: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Mesh {
    let normals = (!normals.is_empty()).then(|| FileNormals { normals, corners: triangles.clone() });
    Mesh { positions, triangle_materials: vec![NO_MATERIAL; triangles.len()], triangles, normals, ..Mesh::default() }
}

/// Reads one record: scalars into `values`, list items through `item`
/// (called with the property's index and the value).
fn read_record(
    element: &Element,
    r: &mut impl Values,
    values: &mut [f64],
    mut item: impl FnMut(usize, f64) -> Result<(), String>,
) -> Result<(), MeshError> {
    for (k, p) in element.properties.iter().enumerate() {
        match p.list {
            None => values[k] = r.scalar(p.value)?,
            Some(len_ty) => {
                let n = r.length(len_ty)?;
                for _ in 0..n {
                    let v = r.scalar(p.value)?;
                    item(k, v).map_err(|reason| r.error(reason))?;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let header = parse_header(Path::new("t.ply"), bytes).unwrap();
        let body = &bytes[header.body..];
        let path = Path::new("t.ply");
        read_body(&header, &mut Ascii { path, tokens: Tokens::new(body, header.body_line), line: header.body_line })
            .unwrap()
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
            assert!(super::super::ply_lines::read(&header, &variant.as_bytes()[header.body..]).is_none());
            let m = parse(Path::new("t.ply"), variant.as_bytes()).unwrap();
            assert_eq!(m.positions, reference.positions);
            assert_eq!(m.triangles.len(), reference.triangles.len());
        }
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
