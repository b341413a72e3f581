//! The token-by-token body reader: ascii or binary, any layout, and the
//! line or byte offset of every error.

use super::header::{Body, Element, Format, Header, Scalar, VertexLayout, mesh_of};
use crate::mesh::text::{self, Tokens};
use crate::mesh::{Mesh, MeshError, fan};
use std::path::Path;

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

/// Reads the body of a PLY file whose header is `header`.
pub(super) fn read(path: &Path, header: &Header, body: &[u8]) -> Result<Mesh, MeshError> {
    match header.format {
        Format::Ascii => {
            let tokens = Tokens::new(body, header.body_line);
            read_body(header, &mut Ascii { path, tokens, line: header.body_line })
        }
        Format::Binary { big_endian } => read_body(header, &mut Binary { path, bytes: body, pos: 0, big_endian }),
    }
}

fn read_body(header: &Header, r: &mut impl Values) -> Result<Mesh, MeshError> {
    let vertex_count = header.elements.iter().find(|e| e.name == "vertex").map_or(0, |e| e.count);
    let mut mesh = Body::default();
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
        match element.name.as_str() {
            "vertex" => {
                let Some(layout) = VertexLayout::of(element) else {
                    return Err(r.error("the vertex element has no x, y, z".into()));
                };
                mesh.positions.reserve_exact(count);
                if layout.normal.is_some() {
                    mesh.normals.reserve_exact(count);
                }
                if layout.color.is_some() {
                    mesh.colors.reserve_exact(count);
                }
                if layout.uv.is_some() {
                    mesh.uvs.reserve_exact(count);
                }
                let mut values = vec![0.0; element.properties.len()];
                for _ in 0..count {
                    read_record(element, r, &mut values, |_, _| Ok(()))?;
                    layout.push(&values, &mut mesh);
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
    Ok(mesh_of(mesh))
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
