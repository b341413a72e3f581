use std::fmt;
use std::path::PathBuf;

/// A scene file that cannot be rendered: the file, the line, the key and
/// the reason, e.g. `scene.toml:4: [image] width: out of range 1..=16384, got 0`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct SceneError {
    /// The scene file.
    pub path: PathBuf,
    /// The 1-based line of the offending value or table; `None` where the
    /// error has no one place (the scene has no `[[object]]`).
    pub line: Option<usize>,
    /// Where in the scene, e.g. `[[light]] #2 cutoff`.
    pub key: Option<String>,
    /// What is wrong, e.g. `out of range 1..=16384, got 0`.
    pub reason: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ": {key}")?;
        }
        write!(f, ": {}", self.reason)
    }
}
