//! The body of an ASCII PLY file read in parallel, for the layout every
//! writer uses: one record per line. The body is cut into pieces at line
//! starts; the newlines of each piece are counted (in parallel), which
//! tells each piece which records its lines hold; then the pieces are
//! parsed in parallel and joined in order, so the mesh is the same whatever
//! the number of threads.
//!
//! A gzipped file is parsed while it is inflated ([`read_gz_streaming`]):
//! each piece of whole lines is parsed by a worker as soon as it is out of
//! the decoder.
//!
//! Only the well-formed case is taken here: any line that is not exactly
//! one record as the header describes (a record split over lines, a blank
//! line, a bad number, an index out of range, too few lines) makes [`read`]
//! return `None`, and the token-by-token reader in [`super::tokens`] reads the
//! file again and reports the problem with its line. Values are parsed as
//! there (each plain decimal in one pass by [`number_at`], which gives what
//! the token reader's `text::index` gives, and anything else by those very
//! functions), so both readers give the same mesh.

use super::header::{Body, Element, Header, VertexLayout, mesh_of, parse_header};
use crate::mesh::read::io_reason;
use crate::mesh::{Mesh, MeshError, fan, text};
use flate2::read::MultiGzDecoder;
use rayon::prelude::*;
use std::io::Read;
use std::path::Path;

/// Bytes per piece of parallel work (about 10,000 lines of the dragon).
const PIECE_BYTES: usize = 256 * 1024;

/// How to read one element's records.
struct Layout<'a> {
    element: &'a Element,
    /// Index of its first record among all lines of the body.
    first_line: u64,
    /// Where a vertex element's attributes are.
    vertex: Option<VertexLayout>,
    /// The face's vertex list, for a face element.
    list: Option<usize>,
    /// What its records are: matched once per element, not by name per line.
    kind: Kind,
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Vertex,
    Face,
    Other,
}

/// How to read each element's records, the number of records (lines) in
/// all, and the number of vertices; `None` if the elements are not what
/// the fast reader takes.
fn layouts(header: &Header) -> Option<(Vec<Layout<'_>>, u64, u64)> {
    let vertex_count = header.elements.iter().find(|e| e.name == "vertex")?.count;
    let mut layouts = Vec::new();
    let mut line = 0u64;
    for element in &header.elements {
        let layout = Layout {
            element,
            first_line: line,
            vertex: VertexLayout::of(element),
            list: element
                .properties
                .iter()
                .position(|p| p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index")),
            kind: match element.name.as_str() {
                "vertex" => Kind::Vertex,
                "face" => Kind::Face,
                _ => Kind::Other,
            },
        };
        if (layout.kind == Kind::Vertex && layout.vertex.is_none())
            || (layout.kind == Kind::Face && layout.list.is_none())
        {
            return None;
        }
        line = line.checked_add(element.count)?;
        layouts.push(layout);
    }
    Some((layouts, line, vertex_count))
}

/// The pieces' bodies joined in order; `None` if any piece failed.
fn join(parts: Vec<Option<Body>>) -> Option<Body> {
    let parts: Vec<Body> = parts.into_iter().collect::<Option<_>>()?;
    // Each list reserved whole: grown by doubling, the lists were copied
    // again and again into fresh pages.
    let mut out = Body {
        positions: Vec::with_capacity(parts.iter().map(|p| p.positions.len()).sum()),
        normals: Vec::with_capacity(parts.iter().map(|p| p.normals.len()).sum()),
        colors: Vec::with_capacity(parts.iter().map(|p| p.colors.len()).sum()),
        uvs: Vec::with_capacity(parts.iter().map(|p| p.uvs.len()).sum()),
        triangles: Vec::with_capacity(parts.iter().map(|p| p.triangles.len()).sum()),
    };
    for part in &parts {
        out.append(part);
    }
    Some(out)
}

/// The streamed pieces' bodies, appended in file order as they are parsed
/// (a piece parsed before one ahead of it waits for it), so that no join is
/// left for after the inflating: joined at the end, the dragon's 21 MB of
/// positions and triangles took ~20 ms on one thread, in fresh pages.
struct Assembly {
    body: Body,
    /// Index of the next piece to append.
    next: usize,
    /// Pieces parsed ahead of `next`.
    waiting: Vec<(usize, Option<Body>)>,
    failed: bool,
}

impl Assembly {
    /// Room for the header's counts, where the system gives it: a hint, as
    /// a streamed file's counts are not yet checked against its size.
    fn new(layouts: &[Layout]) -> Self {
        let count = |kind: Kind| layouts.iter().filter(|l| l.kind == kind).map(|l| l.element.count).sum::<u64>();
        let (vertices, faces) = (count(Kind::Vertex) as usize, count(Kind::Face) as usize);
        let mut body = Body::default();
        let _ = body.positions.try_reserve_exact(vertices);
        let vertex = layouts.iter().find_map(|l| l.vertex.filter(|_| l.kind == Kind::Vertex));
        if vertex.is_some_and(|v| v.normal.is_some()) {
            let _ = body.normals.try_reserve_exact(vertices);
        }
        if vertex.is_some_and(|v| v.color.is_some()) {
            let _ = body.colors.try_reserve_exact(vertices);
        }
        if vertex.is_some_and(|v| v.uv.is_some()) {
            let _ = body.uvs.try_reserve_exact(vertices);
        }
        let _ = body.triangles.try_reserve_exact(faces);
        Assembly { body, next: 0, waiting: Vec::new(), failed: false }
    }

    fn add(&mut self, index: usize, part: Option<Body>) {
        self.waiting.push((index, part));
        while let Some(k) = self.waiting.iter().position(|(i, _)| *i == self.next) {
            match self.waiting.swap_remove(k).1 {
                Some(part) => self.body.append(&part),
                None => self.failed = true,
            }
            self.next += 1;
        }
    }

    /// The body, if every one of `pieces` was parsed.
    fn finish(self, pieces: usize) -> Option<Body> {
        (!self.failed && self.next == pieces).then_some(self.body)
    }
}

/// The newlines in `bytes`, counted by `memchr`'s vector loop: on the
/// inflating thread's path, where a byte-by-byte count took 14 ms of the
/// dragon's ~80 ms of inflating, and `memchr` 2.6 ms.
fn newlines(bytes: &[u8]) -> u64 {
    memchr::memchr_iter(b'\n', bytes).count() as u64
}

/// Reads the body (see the module's documentation); `None` where the
/// token reader must.
pub(super) fn read(header: &Header, body: &[u8]) -> Option<Body> {
    let (layouts, records, vertex_count) = layouts(header)?;
    // Pieces of whole lines.
    let mut cuts = vec![0];
    while let Some(&last) = cuts.last() {
        let want = last + PIECE_BYTES;
        if want >= body.len() {
            break;
        }
        match memchr::memchr(b'\n', &body[want..]) {
            Some(i) => cuts.push(want + i + 1),
            None => break,
        }
    }
    cuts.push(body.len());
    let pieces: Vec<&[u8]> = cuts.windows(2).map(|w| &body[w[0]..w[1]]).collect();
    let counts: Vec<u64> = pieces.par_iter().map(|p| newlines(p)).collect();
    let mut first = Vec::with_capacity(pieces.len());
    let mut total = 0u64;
    for n in &counts {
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
    join(parts)
}

/// A gzipped PLY file, read while it is inflated: this thread inflates
/// pieces of whole lines, and the other workers parse each piece of an
/// ASCII body as soon as it is whole. Anything the fast reader does not
/// take — a binary body, a record not on one line, any error — is left to
/// `fallback`, which reads the file again, whole, as without streaming.
///
/// A parsed piece's buffer is inflated into again: the inflating thread,
/// the one that sets the pace, took fresh pages for each piece before
/// (8,000 page faults for the dragon), to keep the text for the fallback.
pub(crate) fn read_gz_streaming(
    path: &Path,
    input: impl Read + Send,
    limit: u64,
    fallback: impl FnOnce() -> Result<Mesh, MeshError>,
) -> Result<Mesh, MeshError> {
    let mut gz = MultiGzDecoder::new(input).take(limit + 1);
    let inflate_error = |e: std::io::Error| MeshError::at(path, format!("cannot inflate gzip data: {}", io_reason(&e)));
    let too_large = || MeshError::at(path, format!("larger than the {} GiB lumina reads", limit >> 30));
    // Buffers of parsed pieces, to inflate into again.
    let spare = std::sync::Mutex::new(Vec::<Vec<u8>>::new());
    let mut carry = Vec::new();
    let mut total = 0u64;
    let mut eof = false;
    // Inflates the next piece: PIECE_BYTES or more, up to a line's end.
    let mut next_piece = |carry: &mut Vec<u8>| -> Result<Option<Vec<u8>>, MeshError> {
        if eof {
            return Ok(None);
        }
        let mut buf = spare.lock().expect("no panics while held").pop().unwrap_or_default();
        buf.clear();
        buf.append(carry);
        let start = buf.len();
        buf.resize(start + PIECE_BYTES, 0);
        let mut filled = start;
        while filled < buf.len() {
            match gz.read(&mut buf[filled..]) {
                Ok(0) => {
                    eof = true;
                    break;
                }
                Ok(n) => filled += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(inflate_error(e)),
            }
        }
        buf.truncate(filled);
        total += (filled - start) as u64;
        if total > limit {
            return Err(too_large());
        }
        if !eof && let Some(end) = memchr::memrchr(b'\n', &buf) {
            carry.extend_from_slice(&buf[end + 1..]);
            buf.truncate(end + 1);
        }
        Ok((!buf.is_empty()).then_some(buf))
    };
    // The header: pieces until one holds its end.
    let mut head = Vec::new();
    let header = loop {
        match next_piece(&mut carry)? {
            Some(piece) => head.extend_from_slice(&piece),
            None => break None,
        }
        if let Some(end) = find(&head, b"end_header\n") {
            break parse_header(path, &head[..end + b"end_header\n".len()]).ok();
        }
        if head.len() > 1 << 20 {
            break None;
        }
    };
    let fast = header.as_ref().filter(|h| h.is_ascii()).and_then(layouts);
    let Some((layouts, records, vertex_count)) = fast else {
        return fallback();
    };
    let body_start = header.as_ref().map_or(0, |h| h.body);
    let mut lines = 0u64;
    let mut parsed = 0;
    let mut ends_line = true;
    let assembly = std::sync::Mutex::new(Assembly::new(&layouts));
    rayon::scope(|scope| -> Result<(), MeshError> {
        let mut piece = head.split_off(body_start);
        loop {
            if !piece.is_empty() {
                let first = lines;
                lines += newlines(&piece);
                ends_line = piece.last() == Some(&b'\n');
                if first < records {
                    let (index, layouts, assembly, spare) = (parsed, &layouts, &assembly, &spare);
                    parsed += 1;
                    scope.spawn(move |_| {
                        let part = read_piece(&piece, first, records, layouts, vertex_count);
                        assembly.lock().expect("no panics while held").add(index, part);
                        spare.lock().expect("no panics while held").push(piece);
                    });
                }
            }
            match next_piece(&mut carry)? {
                Some(p) => piece = p,
                None => return Ok(()),
            }
        }
    })?;
    // The last line may end the data without a newline.
    lines += u64::from(!ends_line);
    let body = assembly.into_inner().expect("no panics while held").finish(parsed);
    match body.filter(|_| lines >= records) {
        Some(body) => Ok(mesh_of(body)),
        None => fallback(),
    }
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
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

/// Where the spaces (not the newline) from `bytes[i..]` on end.
#[inline(always)]
fn skip_spaces(bytes: &[u8], i: usize) -> usize {
    let spaces = bytes[i.min(bytes.len())..].iter().take_while(|&&b| b != b'\n' && b.is_ascii_whitespace()).count();
    i + spaces
}

/// Whether a token ends at `bytes[i]`.
#[inline(always)]
fn ends(bytes: &[u8], i: usize) -> bool {
    bytes.get(i).is_none_or(|b| b.is_ascii_whitespace())
}

/// The next number of the line at `bytes[*pos..]`, leaving `pos` after it:
/// [`token`] then [`text::index`], the same value or `None`, in one pass
/// over a plain decimal's bytes (the two passes, each byte looked at twice,
/// were 34 instructions a byte of the dragon's text). Anything but a plain
/// decimal followed by whitespace goes through those two.
#[inline(always)]
fn number_at(bytes: &[u8], pos: &mut usize) -> Option<f64> {
    let start = skip_spaces(bytes, *pos);
    if let Some((v, len)) = text::plain_prefix(bytes.get(start..).unwrap_or_default())
        && ends(bytes, start + len)
    {
        *pos = start + len;
        return Some(v);
    }
    *pos = start;
    text::index(token(bytes, pos)?)
}

/// The next number of the line as a whole number below 2^32 ([`number_at`]
/// and the check that it is one), without going through f64 for the plain
/// digits that list sizes and vertex indices are.
#[inline(always)]
fn whole_at(bytes: &[u8], pos: &mut usize) -> Option<u32> {
    let start = skip_spaces(bytes, *pos);
    let (w, n) = text::digits(bytes.get(start..).unwrap_or_default());
    // Nine digits are below 2^32.
    if (1..=9).contains(&n) && ends(bytes, start + n) {
        *pos = start + n;
        return Some(w as u32);
    }
    let v = number_at(bytes, pos)?;
    ((v as u32) as f64 == v).then_some(v as u32)
}

/// The end of a record's line: nothing but spaces left on it. Leaves `pos`
/// past the newline.
#[inline(always)]
fn end_of_line(bytes: &[u8], pos: &mut usize) -> Option<()> {
    let end = skip_spaces(bytes, *pos);
    *pos = end + 1;
    (end >= bytes.len() || bytes[end] == b'\n').then_some(())
}

/// A face's triangles, fanned from its first corner; `None` for fewer than
/// three corners.
#[inline(always)]
fn face(corners: &[u32], triangles: &mut Vec<[u32; 3]>) -> Option<()> {
    if corners.len() < 3 {
        return None;
    }
    fan(corners, |t| triangles.push(t));
    Some(())
}

/// The next vertex index of a face's list.
#[inline(always)]
fn index_at(bytes: &[u8], pos: &mut usize, vertex_count: u64) -> Option<u32> {
    let v = whole_at(bytes, pos)?;
    (u64::from(v) < vertex_count).then_some(v)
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
        // The element's lines in this piece, read in one loop.
        let end = layouts.get(e + 1).map_or(records, |next| next.first_line).min(records);
        if layout.kind == Kind::Face && layout.element.properties.len() == 1 {
            // A face of its vertex list alone, as most writers give it: most
            // lines of a mesh, and most lists of three (the general loop
            // below kept its state in memory, ~150 instructions a line).
            while line < end && pos < piece.len() {
                let n = whole_at(piece, &mut pos)?;
                if n == 3 {
                    let a = index_at(piece, &mut pos, vertex_count)?;
                    let b = index_at(piece, &mut pos, vertex_count)?;
                    let c = index_at(piece, &mut pos, vertex_count)?;
                    body.triangles.push([a, b, c]);
                } else {
                    corners.clear();
                    for _ in 0..n {
                        corners.push(index_at(piece, &mut pos, vertex_count)?);
                    }
                    face(&corners, &mut body.triangles)?;
                }
                end_of_line(piece, &mut pos)?;
                line += 1;
            }
            continue;
        }
        let properties = &layout.element.properties;
        values.resize(properties.len(), 0.0);
        while line < end && pos < piece.len() {
            corners.clear();
            for (k, p) in properties.iter().enumerate() {
                match p.list {
                    None => values[k] = number_at(piece, &mut pos)?,
                    Some(_) => {
                        let n = whole_at(piece, &mut pos)?;
                        for _ in 0..n {
                            if Some(k) == layout.list {
                                corners.push(index_at(piece, &mut pos, vertex_count)?);
                            } else {
                                number_at(piece, &mut pos)?;
                            }
                        }
                    }
                }
            }
            end_of_line(piece, &mut pos)?;
            line += 1;
            match layout.kind {
                Kind::Vertex => layout.vertex.as_ref()?.push(&values, &mut body),
                Kind::Face => face(&corners, &mut body.triangles)?,
                Kind::Other => {}
            }
        }
    }
    Some(body)
}

#[cfg(test)]
mod tests {
    use super::*;
    use flate2::{Compression, write::GzEncoder};
    use glam::DVec3;
    use std::io::Write;

    fn gzip(bytes: &[u8]) -> Vec<u8> {
        let mut e = GzEncoder::new(Vec::new(), Compression::fast());
        e.write_all(bytes).unwrap();
        e.finish().unwrap()
    }

    /// A PLY of an n×n grid of quads, written one record per line.
    fn grid(n: usize) -> String {
        let mut s = format!(
            "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
            n * n,
            (n - 1) * (n - 1)
        );
        for i in 0..n * n {
            s += &format!("{} {} 0.{}\n", (i % n) as f64 * 0.01, (i / n) as f64 * 0.01, i % 89);
        }
        for i in 0..(n - 1) * (n - 1) {
            let v = (i / (n - 1)) * n + i % (n - 1);
            s += &format!("4 {} {} {} {}\n", v, v + 1, v + n + 1, v + n);
        }
        s
    }

    /// The fallback: the file inflated whole, then read.
    fn whole(path: &Path, gz: &[u8], limit: u64) -> Result<Mesh, MeshError> {
        let bytes = crate::mesh::inflate(gz, limit).map_err(|e| MeshError::at(path, e))?;
        super::super::parse(path, &bytes)
    }

    fn streamed(bytes: &[u8]) -> Result<Mesh, MeshError> {
        let path = Path::new("s.ply.gz");
        let gz = gzip(bytes);
        read_gz_streaming(path, &gz[..], 1 << 30, || whole(path, &gz, 1 << 30))
    }

    #[test]
    fn streaming_equals_reading_whole() {
        let text = grid(200);
        assert!(text.len() > 3 * PIECE_BYTES, "several pieces");
        let whole = super::super::parse(Path::new("s.ply"), text.as_bytes()).unwrap();
        let m = streamed(text.as_bytes()).unwrap();
        assert_eq!(m.positions, whole.positions);
        assert_eq!(m.triangles, whole.triangles);
        assert_eq!(m.triangles.len(), 2 * 199 * 199);
        // A record over two lines is read by the token reader.
        let split = text.replacen("\n4 ", "\n4\n", 1);
        assert_eq!(streamed(split.as_bytes()).unwrap().triangles, whole.triangles);
    }

    /// `number_at` and `whole_at` read what `token` then `text::index` read
    /// (and leave the same position), on lines of random tokens of the
    /// characters numbers are written with, and others.
    #[test]
    fn numbers_read_as_token_then_index() {
        let mut rng = crate::test_rng::XorShift(0x853c_49e6_748f_ea9b);
        let alphabet = b"0123456789012345678901234567890123456789...--e+x \t\r";
        let (mut plain, mut wholes) = (0, 0);
        for _ in 0..200_000 {
            let len = rng.below(22) as usize;
            let mut line: Vec<u8> = (0..len).map(|_| alphabet[rng.below(alphabet.len() as i32) as usize]).collect();
            line.push(b'\n');
            let start = rng.below(line.len() as i32) as usize;
            let (mut want_pos, mut got_pos) = (start, start);
            let want = token(&line, &mut want_pos).and_then(text::index);
            let got = number_at(&line, &mut got_pos);
            assert_eq!(
                got.map(f64::to_bits),
                want.map(f64::to_bits),
                "{:?} from {start}",
                String::from_utf8_lossy(&line)
            );
            if want.is_some() {
                assert_eq!(got_pos, want_pos, "{:?} from {start}", String::from_utf8_lossy(&line));
                plain += 1;
            }
            let mut whole_pos = start;
            let whole = want.filter(|&v| (v as u32) as f64 == v).map(|v| v as u32);
            assert_eq!(whole_at(&line, &mut whole_pos), whole, "{:?} from {start}", String::from_utf8_lossy(&line));
            if whole.is_some() {
                assert_eq!(whole_pos, want_pos);
                wholes += 1;
            }
        }
        assert!(plain > 20_000 && wholes > 10_000, "{plain} numbers, {wholes} whole");
    }

    #[test]
    fn a_record_ends_with_its_line() {
        let mut pos = 1;
        assert_eq!(end_of_line(b"3 \t\r\n4", &mut pos), Some(()));
        assert_eq!(pos, 5, "past the newline");
        let mut pos = 0;
        assert_eq!(end_of_line(b"  ", &mut pos), Some(()), "the end of the data ends a line");
        for more in [&b" 5\n"[..], b"\t-\n", b"x"] {
            assert_eq!(end_of_line(more, &mut 0), None, "{more:?}");
        }
    }

    /// A mesh of triangles (the faces read by their own loop), with the
    /// line ends and spaces writers give, reads as the token reader reads
    /// it; an index out of range still sends it to the token reader.
    #[test]
    fn triangle_faces_equal_the_token_reader() {
        let n = 120;
        let mut text = format!(
            "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
            n * n,
            2 * (n - 1) * (n - 1)
        );
        for i in 0..n * n {
            text += &format!("{} -{} 0.{} \r\n", (i % n) as f64 * 0.01, (i / n) as f64 * 0.013, i % 89);
        }
        for i in 0..(n - 1) * (n - 1) {
            let v = (i / (n - 1)) * n + i % (n - 1);
            text += &format!("3 {} {} {}\n3\t{} {} {}  \n", v, v + 1, v + n + 1, v, v + n + 1, v + n);
        }
        assert!(text.len() > 3 * PIECE_BYTES, "several pieces");
        let whole = super::super::parse(Path::new("t.ply"), text.as_bytes()).unwrap();
        let header = parse_header(Path::new("t.ply"), text.as_bytes()).unwrap();
        let fast = read(&header, &text.as_bytes()[header.body..]).expect("the fast reader takes it");
        assert_eq!(fast.positions, whole.positions);
        assert_eq!(fast.triangles, whole.triangles);
        assert_eq!(fast.triangles.len(), 2 * (n - 1) * (n - 1));
        assert_eq!(streamed(text.as_bytes()).unwrap().triangles, whole.triangles);
        let out_of_range = text.replacen("\n3 0 1 121\n", &format!("\n3 0 1 {}\n", n * n), 1);
        assert_ne!(out_of_range, text);
        assert!(read(&header, &out_of_range.as_bytes()[header.body..]).is_none());
    }

    /// Pieces parsed in any order are appended in file order; a failed or
    /// a missing piece leaves no body.
    #[test]
    fn assembly_appends_in_file_order() {
        let text = grid(3);
        let header = parse_header(Path::new("a.ply"), text.as_bytes()).unwrap();
        let (layouts, _, _) = layouts(&header).unwrap();
        let part = |i: u32| {
            Some(Body { positions: vec![DVec3::splat(f64::from(i))], triangles: vec![[i; 3]], ..Body::default() })
        };
        let mut a = Assembly::new(&layouts);
        for i in [2, 0, 3, 1] {
            a.add(i as usize, part(i));
        }
        let body = a.finish(4).unwrap();
        assert_eq!(body.triangles, vec![[0; 3], [1; 3], [2; 3], [3; 3]]);
        assert_eq!(body.positions[3], DVec3::splat(3.0));
        let mut failed = Assembly::new(&layouts);
        failed.add(1, part(1));
        failed.add(0, None);
        assert!(failed.finish(2).is_none());
        let mut missing = Assembly::new(&layouts);
        missing.add(1, part(1));
        assert!(missing.finish(2).is_none());
    }

    #[test]
    fn streaming_errors_are_the_whole_files_errors() {
        let text = grid(40);
        let bad = text.replacen("\n4 0 1 41 40\n", "\n4 0 1 41 4000\n", 1);
        let want = super::super::parse(Path::new("s.ply.gz"), bad.as_bytes()).unwrap_err();
        assert_eq!(streamed(bad.as_bytes()).unwrap_err(), want);
        let gz = gzip(text.as_bytes());
        let path = Path::new("s.ply.gz");
        let truncated =
            read_gz_streaming(path, &gz[..gz.len() / 2], 1 << 30, || whole(path, &gz[..gz.len() / 2], 1 << 30));
        assert!(truncated.unwrap_err().reason.starts_with("cannot inflate gzip data"));
        let small_limit = read_gz_streaming(path, &gz[..], 1000, || whole(path, &gz, 1000));
        assert!(small_limit.unwrap_err().reason.starts_with("larger than"));
    }
}
