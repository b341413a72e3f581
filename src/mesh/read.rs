//! Reading a mesh file's bytes, inflating gzip.

use super::MeshError;
use flate2::read::MultiGzDecoder;
use std::io::Read;
use std::path::Path;

/// The largest file lumina reads, after decompression: a bound on memory
/// that no real mesh reaches (the 871k-triangle dragon is 30 MiB as text),
/// and that stops a small gzip bomb from exhausting memory.
pub const MAX_FILE_BYTES: u64 = 4 << 30;

pub(super) fn open(path: &Path) -> Result<std::fs::File, MeshError> {
    std::fs::File::open(path).map_err(|e| MeshError::at(path, format!("cannot open mesh file: {}", io_reason(&e))))
}

pub(super) fn read_file(path: &Path, gz: bool) -> Result<Vec<u8>, MeshError> {
    let file = open(path)?;
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut bytes = Vec::new();
    let result = if gz {
        // The gzip trailer holds the inflated size modulo 2^32: only a hint.
        inflate_into(file, MAX_FILE_BYTES, &mut bytes)
    } else {
        if size > MAX_FILE_BYTES {
            return Err(MeshError::at(path, too_large()));
        }
        bytes
            .try_reserve_exact(size as usize)
            .map_err(|_| MeshError::at(path, "not enough memory to read the file"))?;
        (&file).take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)
    };
    result.map_err(|e| {
        let what = if gz { "cannot inflate gzip data" } else { "cannot read" };
        MeshError::at(path, format!("{what}: {}", io_reason(&e)))
    })?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(MeshError::at(path, too_large()));
    }
    Ok(bytes)
}

/// Inflates gzip data (members one after another) into `out`, reading at
/// most `limit + 1` inflated bytes, so that a bomb cannot exhaust memory.
fn inflate_into(input: impl Read, limit: u64, out: &mut Vec<u8>) -> std::io::Result<usize> {
    MultiGzDecoder::new(input).take(limit + 1).read_to_end(out)
}

/// Inflates gzip bytes held in memory, refusing more than `limit` inflated
/// bytes.
pub fn inflate(bytes: &[u8], limit: u64) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    inflate_into(bytes, limit, &mut out).map_err(|e| format!("cannot inflate gzip data: {}", io_reason(&e)))?;
    if out.len() as u64 > limit {
        return Err(format!("inflates to more than {limit} bytes"));
    }
    Ok(out)
}

fn too_large() -> String {
    format!("larger than the {} GiB lumina reads", MAX_FILE_BYTES >> 30)
}

/// The OS's reason without Rust's "(os error 2)" suffix.
pub fn io_reason(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}
