//! The PLY header (format, elements, properties) and what both body
//! readers share.

use crate::lighting::Color;
use crate::mesh::{FileNormals, FileUvs, Mesh, MeshError, NO_MATERIAL};
use glam::DVec3;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Format {
    Ascii,
    Binary { big_endian: bool },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

/// What the vertex and face elements hold, as either body reader gathers it.
#[derive(Default)]
pub(super) struct Body {
    pub positions: Vec<DVec3>,
    /// Empty unless the vertices carry `nx ny nz`.
    pub normals: Vec<DVec3>,
    /// Empty unless the vertices carry `red green blue`.
    pub colors: Vec<Color>,
    /// Empty unless the vertices carry texture coordinates (`u v`, `s t`
    /// or `texture_u texture_v`), v already flipped (1 − v).
    pub uvs: Vec<[f32; 2]>,
    pub triangles: Vec<[u32; 3]>,
}

impl Body {
    /// `part`'s lists after this body's: the next piece of the file.
    pub fn append(&mut self, part: &Body) {
        self.positions.extend_from_slice(&part.positions);
        self.normals.extend_from_slice(&part.normals);
        self.colors.extend_from_slice(&part.colors);
        self.uvs.extend_from_slice(&part.uvs);
        self.triangles.extend_from_slice(&part.triangles);
    }
}

/// Where a vertex element's attributes are among its properties.
#[derive(Clone, Copy, Debug)]
pub(super) struct VertexLayout {
    pub xyz: [usize; 3],
    pub normal: Option<[usize; 3]>,
    /// `red green blue`, and the factor that takes their type's range to
    /// 0..1: 1/255 for `uchar`, 1/65535 for `ushort`, 1 for `float` and
    /// `double`. Colors of another type are not read.
    pub color: Option<([usize; 3], f64)>,
    /// The first of `u v`, `s t`, `texture_u texture_v` the element has.
    pub uv: Option<[usize; 2]>,
}

impl VertexLayout {
    /// The layout of a vertex element, or `None` if it has no `x y z`.
    pub fn of(element: &Element) -> Option<VertexLayout> {
        let find = |n: &str| element.properties.iter().position(|p| p.name == n && p.list.is_none());
        let three = |names: [&str; 3]| match names.map(find) {
            [Some(a), Some(b), Some(c)] => Some([a, b, c]),
            _ => None,
        };
        let color = three(["red", "green", "blue"]).and_then(|rgb| {
            let types = rgb.map(|k| element.properties[k].value);
            let scale = match types {
                [Scalar::U8, Scalar::U8, Scalar::U8] => 1.0 / 255.0,
                [Scalar::U16, Scalar::U16, Scalar::U16] => 1.0 / 65535.0,
                t if t.iter().all(|s| matches!(s, Scalar::F32 | Scalar::F64)) => 1.0,
                _ => return None,
            };
            Some((rgb, scale))
        });
        let uv =
            [["u", "v"], ["s", "t"], ["texture_u", "texture_v"]].into_iter().find_map(|names| match names.map(find) {
                [Some(a), Some(b)] => Some([a, b]),
                _ => None,
            });
        Some(VertexLayout { xyz: three(["x", "y", "z"])?, normal: three(["nx", "ny", "nz"]), color, uv })
    }

    /// Appends the vertex whose property values are `values` to `body`.
    #[inline(always)]
    pub fn push(&self, values: &[f64], body: &mut Body) {
        let [x, y, z] = self.xyz;
        body.positions.push(DVec3::new(values[x], values[y], values[z]));
        if let Some([a, b, c]) = self.normal {
            body.normals.push(DVec3::new(values[a], values[b], values[c]));
        }
        if let Some(([r, g, b], scale)) = self.color {
            let channel = |k: usize| (values[k] * scale) as f32;
            body.colors.push(Color::new(channel(r), channel(g), channel(b)));
        }
        if let Some([u, v]) = self.uv {
            // PLY's v grows up the image, lumina's down it.
            body.uvs.push([values[u] as f32, (1.0 - values[v]) as f32]);
        }
    }
}

/// The mesh of a PLY body: its vertices (with their normals and colors, if
/// any) and triangles.
pub(super) fn mesh_of(body: Body) -> Mesh {
    let Body { positions, normals, colors, uvs, triangles } = body;
    let normals = (!normals.is_empty()).then(|| FileNormals { normals, corners: triangles.clone() });
    let uvs = (!uvs.is_empty()).then(|| FileUvs { uvs, corners: triangles.clone() });
    let colors = (!colors.is_empty()).then_some(colors);
    Mesh {
        positions,
        triangle_materials: vec![NO_MATERIAL; triangles.len()],
        triangles,
        normals,
        colors,
        uvs,
        ..Mesh::default()
    }
}
