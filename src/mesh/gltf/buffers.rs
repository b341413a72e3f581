//! The bytes behind a glTF document: the GLB container's chunks, the
//! buffers (the GLB's BIN chunk, data URIs, files beside the document),
//! and accessors read straight from them, every range checked against the
//! bytes that back it before anything is allocated.

use super::super::read::{MAX_FILE_BYTES, io_reason};
use base64::Engine;
use gltf::json;
use gltf::json::accessor::{ComponentType, Type};
use gltf::json::validation::Checked;
use std::borrow::Cow;
use std::path::Path;

/// A problem at a JSON pointer (`/accessors/3`) of the document, or in the
/// GLB container (an empty pointer).
#[derive(Debug)]
pub(super) struct Fail {
    pub pointer: String,
    pub reason: String,
}

pub(super) fn fail(pointer: impl Into<String>, reason: impl Into<String>) -> Fail {
    Fail { pointer: pointer.into(), reason: reason.into() }
}

/// The most elements an accessor without a buffer view (all zeros, or
/// zeros under sparse values) may have: such an accessor costs the file no
/// bytes, so its count is bounded here instead of by the file's size.
pub(super) const MAX_UNBACKED_ELEMENTS: u64 = 1 << 24;

/// A GLB file's JSON chunk and its BIN chunk, if any, borrowed from the
/// file's bytes. Chunks of other types are skipped, as the format says.
pub(super) fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), Fail> {
    let word = |at: usize| bytes.get(at..at + 4).map(|w| u32::from_le_bytes(w.try_into().expect("4 bytes")));
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(fail("", format!("a GLB file needs a 12-byte header, the file has {} bytes", bytes.len())));
    };
    if version != 2 {
        return Err(fail("", format!("GLB version {version}: lumina reads glTF 2.0 (version 2)")));
    }
    if u64::from(length) > bytes.len() as u64 {
        return Err(fail(
            "",
            format!("the GLB header says {length} bytes, the file has {}: it is truncated", bytes.len()),
        ));
    }
    let body = &bytes[..length as usize];
    let (mut at, mut json, mut bin) = (12usize, None, None);
    while at < body.len() {
        let (Some(chunk_length), Some(kind)) = (word(at), body.get(at + 4..at + 8)) else {
            return Err(fail("", format!("the GLB chunk header at byte {at} is cut short")));
        };
        let start = at + 8;
        let Some(end) = start.checked_add(chunk_length as usize).filter(|&e| e <= body.len()) else {
            return Err(fail(
                "",
                format!(
                    "the GLB chunk at byte {at} says {chunk_length} bytes, only {} follow",
                    body.len().saturating_sub(start)
                ),
            ));
        };
        let data = &body[start..end];
        match kind {
            b"JSON" if json.is_none() && at == 12 => json = Some(data),
            b"BIN\0" if bin.is_none() && json.is_some() => bin = Some(data),
            b"JSON" | b"BIN\0" => {
                return Err(fail("", format!("the GLB chunk at byte {at} is a second or misplaced {kind:?} chunk")));
            }
            _ if at == 12 => return Err(fail("", "the first GLB chunk is not the JSON chunk")),
            _ => {}
        }
        // Chunks are padded to four bytes.
        at = end.div_ceil(4) * 4;
    }
    let json = json.ok_or_else(|| fail("", "the GLB file has no JSON chunk"))?;
    Ok((json, bin))
}

/// The value, if it is one of the enumeration's.
pub(super) fn valid<T>(c: &Checked<T>) -> Option<&T> {
    match c {
        Checked::Valid(v) => Some(v),
        Checked::Invalid => None,
    }
}

/// Whether `uri` is a data URI.
fn is_data(uri: &str) -> bool {
    uri.get(..5).is_some_and(|s| s.eq_ignore_ascii_case("data:"))
}

/// The bytes a URI names: a data URI's (base64) or a file's, relative to
/// `dir`. Other schemes are refused.
pub(super) fn resolve_uri(dir: &Path, uri: &str, pointer: &str) -> Result<Cow<'static, [u8]>, Fail> {
    if is_data(uri) {
        let Some((head, data)) = uri.split_once(',') else {
            return Err(fail(pointer, "a data URI without a ','"));
        };
        if !head.to_ascii_lowercase().ends_with(";base64") {
            return Err(fail(pointer, "a data URI that is not base64 (lumina reads ';base64,' data URIs)"));
        }
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(data.trim_end())
            .map_err(|e| fail(pointer, format!("the data URI's base64 is malformed: {e}")))?;
        return Ok(Cow::Owned(bytes));
    }
    if let Some((scheme, _)) = uri.split_once(':') {
        if scheme.len() > 1 && scheme.chars().all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c)) {
            return Err(fail(pointer, format!("'{uri}': lumina reads files and data URIs, not {scheme}: URIs")));
        }
    }
    let relative = percent_decode(uri).ok_or_else(|| fail(pointer, format!("'{uri}' is not a valid URI")))?;
    if Path::new(&relative).is_absolute() {
        return Err(fail(pointer, format!("'{uri}' is an absolute path: glTF URIs are relative to the file")));
    }
    let file = dir.join(&relative);
    let meta = std::fs::metadata(&file)
        .map_err(|e| fail(pointer, format!("cannot open {}: {}", file.display(), io_reason(&e))))?;
    if !meta.is_file() {
        return Err(fail(pointer, format!("{} is not a file", file.display())));
    }
    let size = meta.len();
    if size > MAX_FILE_BYTES {
        return Err(fail(
            pointer,
            format!("{} is larger than the {} GiB lumina reads", file.display(), MAX_FILE_BYTES >> 30),
        ));
    }
    let bytes = std::fs::read(&file)
        .map_err(|e| fail(pointer, format!("cannot read {}: {}", file.display(), io_reason(&e))))?;
    Ok(Cow::Owned(bytes))
}

/// `%XX` escapes decoded (a relative URI's path, as UTF-8).
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Every buffer's bytes, each at least its `byteLength` (and cut to it).
pub(super) fn buffers<'a>(root: &json::Root, bin: Option<&'a [u8]>, dir: &Path) -> Result<Vec<Cow<'a, [u8]>>, Fail> {
    let mut out = Vec::with_capacity(root.buffers.len());
    for (i, buffer) in root.buffers.iter().enumerate() {
        let pointer = format!("/buffers/{i}");
        let bytes: Cow<'a, [u8]> = match &buffer.uri {
            Some(uri) => resolve_uri(dir, uri, &format!("{pointer}/uri"))?,
            None if i == 0 => Cow::Borrowed(
                bin.ok_or_else(|| fail(&pointer, "a buffer without a uri, but the file has no GLB BIN chunk"))?,
            ),
            None => {
                return Err(fail(&pointer, "a buffer without a uri (only the first buffer may be a GLB's BIN chunk)"));
            }
        };
        let length = buffer.byte_length.0;
        if length > bytes.len() as u64 {
            return Err(fail(&pointer, format!("byteLength is {length}, but its data has {} bytes", bytes.len())));
        }
        out.push(match bytes {
            Cow::Borrowed(b) => Cow::Borrowed(&b[..length as usize]),
            Cow::Owned(mut b) => {
                b.truncate(length as usize);
                Cow::Owned(b)
            }
        });
    }
    Ok(out)
}

/// The bytes of buffer view `index`, checked against its buffer.
pub(super) fn view<'a>(root: &json::Root, buffers: &'a [Cow<'_, [u8]>], index: usize) -> Result<&'a [u8], Fail> {
    let pointer = format!("/bufferViews/{index}");
    let view = root.buffer_views.get(index).ok_or_else(|| fail(&pointer, "there is no such buffer view"))?;
    let b = view.buffer.value();
    let buffer = buffers.get(b).ok_or_else(|| fail(format!("{pointer}/buffer"), format!("there is no buffer {b}")))?;
    let offset = view.byte_offset.map_or(0, |o| o.0);
    let length = view.byte_length.0;
    match offset.checked_add(length) {
        Some(end) if end <= buffer.len() as u64 => Ok(&buffer[offset as usize..end as usize]),
        _ => Err(fail(
            pointer,
            format!(
                "bytes {offset}..{} are past the end of buffer {b} ({} bytes)",
                offset as u128 + length as u128,
                buffer.len()
            ),
        )),
    }
}

/// An accessor's elements, ready to be read: where each starts, its type,
/// and the sparse substitutions.
pub(super) struct Accessor<'a> {
    pub pointer: String,
    pub count: usize,
    pub dims: usize,
    component: ComponentType,
    normalized: bool,
    /// The view's bytes from the accessor's first element on, and the
    /// stride; `None`: every element is zero.
    dense: Option<(&'a [u8], usize)>,
    sparse: Option<Sparse<'a>>,
}

struct Sparse<'a> {
    count: usize,
    indices: &'a [u8],
    index_component: ComponentType,
    values: &'a [u8],
}

fn component_size(c: ComponentType) -> usize {
    match c {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

fn dims(t: Type) -> usize {
    match t {
        Type::Scalar => 1,
        Type::Vec2 => 2,
        Type::Vec3 => 3,
        Type::Vec4 | Type::Mat2 => 4,
        Type::Mat3 => 9,
        Type::Mat4 => 16,
    }
}

/// Whether `count` elements of `size` bytes, every `stride` bytes, fit in
/// `length` bytes.
fn fits(count: u64, size: u64, stride: u64, length: u64) -> bool {
    count == 0 || (count - 1).checked_mul(stride).and_then(|s| s.checked_add(size)).is_some_and(|end| end <= length)
}

impl<'a> Accessor<'a> {
    /// Accessor `index`, every range it reads checked against its buffer
    /// views, which are checked against their buffers.
    pub fn new(root: &json::Root, buffers: &'a [Cow<'_, [u8]>], index: usize) -> Result<Accessor<'a>, Fail> {
        let pointer = format!("/accessors/{index}");
        let a = root.accessors.get(index).ok_or_else(|| fail(&pointer, "there is no such accessor"))?;
        let Some(component) = valid(&a.component_type).map(|c| c.0) else {
            return Err(fail(format!("{pointer}/componentType"), "not a valid component type"));
        };
        let Checked::Valid(kind) = a.type_ else {
            return Err(fail(format!("{pointer}/type"), "not a valid accessor type"));
        };
        let dims = dims(kind);
        if matches!(kind, Type::Mat2 | Type::Mat3 | Type::Mat4) {
            return Err(fail(format!("{pointer}/type"), "a matrix accessor where lumina reads vertex data"));
        }
        let size = (component_size(component) * dims) as u64;
        let count = a.count.0;
        let dense = match a.buffer_view {
            Some(v) => {
                let bytes = view(root, buffers, v.value())?;
                let stride = match root.buffer_views[v.value()].byte_stride {
                    Some(s) if (s.0 as u64) < size || s.0 % component_size(component) != 0 => {
                        return Err(fail(
                            format!("/bufferViews/{}/byteStride", v.value()),
                            format!("a stride of {} bytes for {size}-byte elements", s.0),
                        ));
                    }
                    Some(s) => s.0 as u64,
                    None => size,
                };
                let offset = a.byte_offset.map_or(0, |o| o.0);
                let rest = (bytes.len() as u64)
                    .checked_sub(offset)
                    .filter(|_| fits(count, size, stride, bytes.len() as u64 - offset));
                let Some(_) = rest else {
                    return Err(fail(
                        &pointer,
                        format!(
                            "{count} elements of {size} bytes, every {stride} bytes from byte {offset}, run past the end of buffer view {} ({} bytes)",
                            v.value(),
                            bytes.len()
                        ),
                    ));
                };
                Some((&bytes[offset as usize..], stride as usize))
            }
            None => {
                if count > MAX_UNBACKED_ELEMENTS {
                    return Err(fail(
                        &pointer,
                        format!(
                            "{count} elements without a buffer view, more than the {MAX_UNBACKED_ELEMENTS} lumina allows"
                        ),
                    ));
                }
                None
            }
        };
        let sparse = match &a.sparse {
            None => None,
            Some(s) => {
                let sp = format!("{pointer}/sparse");
                let n = s.count.0;
                if n > count {
                    return Err(fail(format!("{sp}/count"), format!("{n} sparse elements in an accessor of {count}")));
                }
                let Some(index_component) = valid(&s.indices.component_type).map(|c| c.0) else {
                    return Err(fail(format!("{sp}/indices/componentType"), "not a valid index component type"));
                };
                let part = |bv: usize, offset: u64, size: u64, what: &str| -> Result<&'a [u8], Fail> {
                    let bytes = view(root, buffers, bv)?;
                    match n.checked_mul(size).and_then(|l| l.checked_add(offset)) {
                        Some(end) if end <= bytes.len() as u64 => Ok(&bytes[offset as usize..end as usize]),
                        _ => Err(fail(
                            format!("{sp}/{what}"),
                            format!(
                                "{n} elements of {size} bytes from byte {offset} run past the end of buffer view {bv} ({} bytes)",
                                bytes.len()
                            ),
                        )),
                    }
                };
                let indices = part(
                    s.indices.buffer_view.value(),
                    s.indices.byte_offset.0,
                    component_size(index_component) as u64,
                    "indices",
                )?;
                let values = part(s.values.buffer_view.value(), s.values.byte_offset.0, size, "values")?;
                Some(Sparse { count: n as usize, indices, index_component, values })
            }
        };
        Ok(Accessor { pointer, count: count as usize, dims, component, normalized: a.normalized, dense, sparse })
    }

    /// Fails unless the accessor has `dims` components per element.
    pub fn expect(&self, dims: usize, what: &str) -> Result<(), Fail> {
        if self.dims != dims {
            return Err(fail(
                &self.pointer,
                format!("{what} needs {dims} components per element, the accessor has {}", self.dims),
            ));
        }
        Ok(())
    }

    /// Fails unless the components are floats or, where `normalized_ok`,
    /// normalized unsigned integers (what the specification allows for the
    /// attribute).
    pub fn expect_float(&self, normalized_ok: bool, what: &str) -> Result<(), Fail> {
        let ok = self.component == ComponentType::F32
            || normalized_ok && self.normalized && matches!(self.component, ComponentType::U8 | ComponentType::U16);
        if !ok {
            return Err(fail(&self.pointer, format!("{what} cannot have the component type {:?}", self.component)));
        }
        Ok(())
    }

    /// Calls `out(i, element)` for every element in order, the components
    /// as floats (normalized integers mapped to 0..1 or −1..1), then again
    /// for each sparse substitution (an index out of range is an error).
    pub fn floats<const N: usize>(&self, mut out: impl FnMut(usize, [f32; N])) -> Result<(), Fail> {
        assert_eq!(N, self.dims, "read with the accessor's dimensions");
        let norm = self.normalized;
        match self.component {
            ComponentType::F32 => self.each(&mut out, |b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]), 4),
            ComponentType::U8 if norm => self.each(&mut out, |b| f32::from(b[0]) / 255.0, 1),
            ComponentType::U16 if norm => {
                self.each(&mut out, |b| f32::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0, 2)
            }
            ComponentType::I8 if norm => self.each(&mut out, |b| (f32::from(b[0] as i8) / 127.0).max(-1.0), 1),
            ComponentType::I16 if norm => {
                self.each(&mut out, |b| (f32::from(i16::from_le_bytes([b[0], b[1]])) / 32767.0).max(-1.0), 2)
            }
            ComponentType::U8 => self.each(&mut out, |b| f32::from(b[0]), 1),
            ComponentType::I8 => self.each(&mut out, |b| f32::from(b[0] as i8), 1),
            ComponentType::U16 => self.each(&mut out, |b| f32::from(u16::from_le_bytes([b[0], b[1]])), 2),
            ComponentType::I16 => self.each(&mut out, |b| f32::from(i16::from_le_bytes([b[0], b[1]])), 2),
            ComponentType::U32 => self.each(&mut out, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32, 4),
        }
    }

    fn each<const N: usize>(
        &self,
        out: &mut impl FnMut(usize, [f32; N]),
        read: impl Fn(&[u8]) -> f32,
        size: usize,
    ) -> Result<(), Fail> {
        let element = |bytes: &[u8]| -> [f32; N] { std::array::from_fn(|k| read(&bytes[k * size..])) };
        match self.dense {
            Some((bytes, stride)) => {
                for i in 0..self.count {
                    out(i, element(&bytes[i * stride..]));
                }
            }
            None => (0..self.count).for_each(|i| out(i, [0.0; N])),
        }
        if let Some(s) = &self.sparse {
            for k in 0..s.count {
                let i = self.sparse_index(s, k)?;
                out(i, element(&s.values[k * N * size..]));
            }
        }
        Ok(())
    }

    fn sparse_index(&self, s: &Sparse<'_>, k: usize) -> Result<usize, Fail> {
        let i = read_index(s.indices, s.index_component, k) as usize;
        if i >= self.count {
            return Err(fail(
                format!("{}/sparse/indices", self.pointer),
                format!("sparse index {i} is out of range for {} elements", self.count),
            ));
        }
        Ok(i)
    }

    /// Calls `out(i, index)` for every element of an index accessor
    /// (unsigned, not normalized, scalar), then for its sparse substitutions.
    pub fn indices(&self, mut out: impl FnMut(usize, u32)) -> Result<(), Fail> {
        if self.dims != 1
            || self.normalized
            || !matches!(self.component, ComponentType::U8 | ComponentType::U16 | ComponentType::U32)
        {
            return Err(fail(&self.pointer, "indices must be unsigned integer scalars, not normalized"));
        }
        let c = self.component;
        match self.dense {
            Some((bytes, stride)) => match c {
                ComponentType::U32 if stride == 4 => {
                    for (i, w) in bytes.chunks_exact(4).take(self.count).enumerate() {
                        out(i, u32::from_le_bytes([w[0], w[1], w[2], w[3]]));
                    }
                }
                ComponentType::U16 if stride == 2 => {
                    for (i, w) in bytes.chunks_exact(2).take(self.count).enumerate() {
                        out(i, u32::from(u16::from_le_bytes([w[0], w[1]])));
                    }
                }
                _ => (0..self.count).for_each(|i| out(i, read_index(&bytes[i * stride..], c, 0))),
            },
            None => (0..self.count).for_each(|i| out(i, 0)),
        }
        if let Some(s) = &self.sparse {
            let size = component_size(c);
            for k in 0..s.count {
                let i = self.sparse_index(s, k)?;
                out(i, read_index(&s.values[k * size..], c, 0));
            }
        }
        Ok(())
    }
}

/// The `k`th unsigned index of component type `c` in `bytes`.
fn read_index(bytes: &[u8], c: ComponentType, k: usize) -> u32 {
    match c {
        ComponentType::U8 | ComponentType::I8 => u32::from(bytes[k]),
        ComponentType::U16 | ComponentType::I16 => u32::from(u16::from_le_bytes([bytes[2 * k], bytes[2 * k + 1]])),
        ComponentType::U32 | ComponentType::F32 => {
            u32::from_le_bytes([bytes[4 * k], bytes[4 * k + 1], bytes[4 * k + 2], bytes[4 * k + 3]])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glb(json: &[u8], bin: Option<&[u8]>) -> Vec<u8> {
        let pad = |b: &[u8], with: u8| {
            let mut v = b.to_vec();
            while v.len() % 4 != 0 {
                v.push(with);
            }
            v
        };
        let (json, bin) = (pad(json, b' '), bin.map(|b| pad(b, 0)));
        let mut body = Vec::new();
        body.extend((json.len() as u32).to_le_bytes());
        body.extend(b"JSON");
        body.extend(&json);
        if let Some(bin) = &bin {
            body.extend((bin.len() as u32).to_le_bytes());
            body.extend(b"BIN\0");
            body.extend(bin);
        }
        let mut out = b"glTF".to_vec();
        out.extend(2u32.to_le_bytes());
        out.extend((12 + body.len() as u32).to_le_bytes());
        out.extend(body);
        out
    }

    #[test]
    fn glb_chunks_split_and_truncation_found() {
        let file = glb(b"{}", Some(&[1, 2, 3, 4]));
        let (json, bin) = split_glb(&file).unwrap();
        assert_eq!(json, b"{}  ");
        assert_eq!(bin, Some(&[1u8, 2, 3, 4][..]));
        for cut in 0..file.len() {
            assert!(split_glb(&file[..cut]).is_err(), "cut at {cut}");
        }
        let mut bad = file.clone();
        bad[4] = 1;
        assert!(split_glb(&bad).unwrap_err().reason.contains("version 1"));
        let mut bad = file.clone();
        bad[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(split_glb(&bad).unwrap_err().reason.contains("says 4294967295 bytes"));
    }

    #[test]
    fn uris() {
        let d = resolve_uri(Path::new("."), "data:application/octet-stream;base64,AQID", "/buffers/0/uri").unwrap();
        assert_eq!(&d[..], &[1, 2, 3]);
        let e = resolve_uri(Path::new("."), "https://x/y.bin", "/buffers/0/uri").unwrap_err();
        assert!(e.reason.contains("not https: URIs"), "{}", e.reason);
        assert_eq!(percent_decode("a%20b.bin").as_deref(), Some("a b.bin"));
        assert_eq!(percent_decode("a%2"), None);
        let e = resolve_uri(Path::new("/nonexistent"), "x.bin", "/buffers/1/uri").unwrap_err();
        assert!(e.reason.starts_with("cannot open /nonexistent/x.bin"), "{}", e.reason);
    }

    #[test]
    fn ranges_fit() {
        assert!(fits(0, 12, 12, 0));
        assert!(fits(2, 12, 16, 28));
        assert!(!fits(2, 12, 16, 27));
        assert!(!fits(u64::MAX, 12, 16, 100));
    }
}
