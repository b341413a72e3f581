use std::fmt;
use std::path::{Path, PathBuf};

/// A mesh file that cannot be used: the file, where in it, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct MeshError {
    pub path: PathBuf,
    /// 1-based line (text formats) or byte offset (binary formats).
    pub location: Option<Location>,
    pub reason: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    Line(usize),
    Byte(usize),
}

impl MeshError {
    pub fn at(path: &Path, reason: impl Into<String>) -> Self {
        MeshError { path: path.to_path_buf(), location: None, reason: reason.into() }
    }

    pub fn at_line(path: &Path, line: usize, reason: impl Into<String>) -> Self {
        MeshError { location: Some(Location::Line(line)), ..MeshError::at(path, reason) }
    }

    pub fn at_byte(path: &Path, offset: usize, reason: impl Into<String>) -> Self {
        MeshError { location: Some(Location::Byte(offset)), ..MeshError::at(path, reason) }
    }
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        match self.location {
            Some(Location::Line(l)) => write!(f, ":{l}")?,
            Some(Location::Byte(b)) => write!(f, ": byte {b}")?,
            None => {}
        }
        write!(f, ": {}", self.reason)
    }
}
