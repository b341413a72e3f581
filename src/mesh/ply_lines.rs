//! The body of an ASCII PLY file read in parallel, for the layout every
//! writer uses: one record per line. The body is cut into pieces at line
//! starts; the newlines of each piece are counted (in parallel), which
//! tells each piece which records its lines hold; then the pieces are
//! parsed in parallel and joined in order, so the mesh is the same whatever
//! the number of threads.
//!
//! Only the well-formed case is taken here: any line that is not exactly
//! one record as the header describes (a record split over lines, a blank
//! line, a bad number, an index out of range, too few lines) makes [`read`]
//! return `None`, and the token-by-token reader in [`super::ply`] reads the
//! file again and reports the problem with its line. Values are parsed by
//! the same functions as there, so both readers give the same mesh.

use super::ply::{Element, Header};
use super::{fan, text};
use glam::DVec3;
use rayon::prelude::*;

/// Bytes per piece of parallel work (about 10,000 lines of the dragon).
const PIECE_BYTES: usize = 256 * 1024;

/// What the vertex and face elements hold.
#[derive(Default)]
pub(super) struct Body {
    pub positions: Vec<DVec3>,
    /// Empty unless the vertices carry `nx ny nz`.
    pub normals: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// How to read one element's records.
struct Layout<'a> {
    element: &'a Element,
    /// Index of its first record among all lines of the body.
    first_line: u64,
    xyz: Option<[usize; 3]>,
    normal: Option<[usize; 3]>,
    /// The face's vertex list, for a face element.
    list: Option<usize>,
}

/// Reads the body (see the module's documentation); `None` where the
/// token reader must.
pub(super) fn read(header: &Header, body: &[u8]) -> Option<Body> {
    let vertex_count = header.elements.iter().find(|e| e.name == "vertex")?.count;
    let mut layouts = Vec::new();
    let mut line = 0u64;
    for element in &header.elements {
        let find = |n: &str| element.properties.iter().position(|p| p.name == n && p.list.is_none());
        let layout = Layout {
            element,
            first_line: line,
            xyz: match [find("x"), find("y"), find("z")] {
                [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                _ => None,
            },
            normal: match [find("nx"), find("ny"), find("nz")] {
                [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                _ => None,
            },
            list: element
                .properties
                .iter()
                .position(|p| p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index")),
        };
        if (element.name == "vertex" && layout.xyz.is_none()) || (element.name == "face" && layout.list.is_none()) {
            return None;
        }
        line = line.checked_add(element.count)?;
        layouts.push(layout);
    }
    let records = line;
    // Pieces of whole lines.
    let mut cuts = vec![0];
    while let Some(&last) = cuts.last() {
        let want = last + PIECE_BYTES;
        if want >= body.len() {
            break;
        }
        match body[want..].iter().position(|&b| b == b'\n') {
            Some(i) => cuts.push(want + i + 1),
            None => break,
        }
    }
    cuts.push(body.len());
    let pieces: Vec<&[u8]> = cuts.windows(2).map(|w| &body[w[0]..w[1]]).collect();
    let newlines: Vec<u64> = pieces.par_iter().map(|p| p.iter().filter(|&&b| b == b'\n').count() as u64).collect();
    let mut first = Vec::with_capacity(pieces.len());
    let mut total = 0u64;
    for n in &newlines {
        first.push(total);
        total += n;
    }
    // The last line may end the data without a newline.
    let lines = total + u64::from(body.last().is_some_and(|&b| b != b'\n'));
    if lines < records {
        return None;
    }
    let parts: Vec<Option<Body>> = pieces
        .par_iter()
        .zip(first)
        .filter(|(_, first)| *first < records)
        .map(|(piece, first)| read_piece(piece, first, records, &layouts, vertex_count))
        .collect();
    let mut out = Body::default();
    for part in parts {
        let part = part?;
        out.positions.extend_from_slice(&part.positions);
        out.normals.extend_from_slice(&part.normals);
        out.triangles.extend_from_slice(&part.triangles);
    }
    Some(out)
}

/// The next whitespace-separated token of the line at `bytes[*pos..]`,
/// leaving `pos` after it; `None` at the end of the line.
#[inline(always)]
fn token<'a>(bytes: &'a [u8], pos: &mut usize) -> Option<&'a [u8]> {
    let mut i = *pos;
    while i < bytes.len() && bytes[i] != b'\n' && bytes[i].is_ascii_whitespace() {
        i += 1;
    }
    let start = i;
    while i < bytes.len() && !bytes[i].is_ascii_whitespace() {
        i += 1;
    }
    *pos = i;
    (i > start).then(|| &bytes[start..i])
}

/// Parses the lines of one piece, the first being line `first` of the body.
fn read_piece(piece: &[u8], first: u64, records: u64, layouts: &[Layout], vertex_count: u64) -> Option<Body> {
    let mut body = Body::default();
    let mut values = Vec::new();
    let mut corners = Vec::new();
    let mut pos = 0;
    let mut line = first;
    let mut e = layouts.iter().rposition(|l| l.first_line <= line)?;
    while line < records && pos < piece.len() {
        while e + 1 < layouts.len() && layouts[e + 1].first_line <= line {
            e += 1;
        }
        let layout = &layouts[e];
        let properties = &layout.element.properties;
        values.resize(properties.len(), 0.0);
        corners.clear();
        for (k, p) in properties.iter().enumerate() {
            match p.list {
                None => values[k] = text::index(token(piece, &mut pos)?)?,
                Some(_) => {
                    let n = text::index(token(piece, &mut pos)?)?;
                    if (n as u32) as f64 != n {
                        return None;
                    }
                    for _ in 0..n as u32 {
                        let v = text::index(token(piece, &mut pos)?)?;
                        if Some(k) == layout.list {
                            if (v as u32) as f64 != v || v >= vertex_count as f64 {
                                return None;
                            }
                            corners.push(v as u32);
                        }
                    }
                }
            }
        }
        // Nothing else on the line.
        if token(piece, &mut pos).is_some() {
            return None;
        }
        pos += 1;
        line += 1;
        match layout.element.name.as_str() {
            "vertex" => {
                let [x, y, z] = layout.xyz?;
                body.positions.push(DVec3::new(values[x], values[y], values[z]));
                if let Some([a, b, c]) = layout.normal {
                    body.normals.push(DVec3::new(values[a], values[b], values[c]));
                }
            }
            "face" => {
                if corners.len() < 3 {
                    return None;
                }
                fan(&corners, |t| body.triangles.push(t));
            }
            _ => {}
        }
    }
    Some(body)
}
