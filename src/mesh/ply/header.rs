//! The PLY header (format, elements, properties) and what both body
//! readers share.

use crate::mesh::{FileNormals, Mesh, MeshError, NO_MATERIAL};
use glam::DVec3;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Format {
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
    pub fn parse(name: &str) -> Option<Scalar> {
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

    pub fn size(self) -> usize {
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
    pub format: Format,
    pub elements: Vec<Element>,
    /// Byte offset of the body, and the line it starts on.
    pub body: usize,
    pub body_line: usize,
}

impl Header {
    pub fn is_ascii(&self) -> bool {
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

/// The mesh of a PLY body's vertices (with their normals, if any) and
/// triangles.
pub(super) fn mesh_of(positions: Vec<DVec3>, normals: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Mesh {
    let normals = (!normals.is_empty()).then(|| FileNormals { normals, corners: triangles.clone() });
    Mesh { positions, triangle_materials: vec![NO_MATERIAL; triangles.len()], triangles, normals, ..Mesh::default() }
}
