use std::fmt;
use std::path::{Path, PathBuf};

/// A mesh file that cannot be used: the file, where in it, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct MeshError {
    /// The file the error is in: the mesh, or an `.mtl` it names.
    pub path: PathBuf,
    /// 1-based line (text formats) or byte offset (binary formats).
    pub location: Option<Location>,
    /// What is wrong, without the file or location.
    pub reason: String,
}

/// Where in a mesh file an error is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line of a text file.
    Line(usize),
    /// A byte offset into binary data (in a PLY file, from the end of the
    /// header).
    Byte(usize),
}

impl MeshError {
    /// An error with no line or byte offset.
    pub fn at(path: &Path, reason: impl Into<String>) -> Self {
        MeshError { path: path.to_path_buf(), location: None, reason: reason.into() }
    }

    /// An error at the 1-based `line` of a text file.
    pub fn at_line(path: &Path, line: usize, reason: impl Into<String>) -> Self {
        MeshError { location: Some(Location::Line(line)), ..MeshError::at(path, reason) }
    }

    /// An error at byte `offset` of a file's binary data (for PLY, counted
    /// from the end of the header).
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
