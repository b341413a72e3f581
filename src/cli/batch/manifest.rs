//! The manifest: one object per line, as a path (a text manifest) or a JSON
//! object (JSONL, `.jsonl` or `.ndjson`: `{"id", "path", "scene"}`).
//!
//! Paths are relative to the manifest's folder. A text line's object is
//! named by the line's index from 0 in six digits (`000007`), so the same
//! file may appear twice; blank lines and lines starting with `#` name no
//! object (in JSONL too) but keep their index. Every error names the
//! manifest, the line and the reason, and stops the batch before anything
//! is drawn.

use crate::cli::CliError;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// One object of the manifest.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Entry {
    /// The name of its folder in the output.
    pub id: String,
    /// The path as the manifest gives it.
    pub source: String,
    /// The path resolved against the manifest's folder.
    pub path: PathBuf,
    /// A JSONL line's `scene`: tables of the scene file laid over a bare
    /// mesh's defaults.
    pub scene: Option<serde_json::Map<String, serde_json::Value>>,
    /// The manifest's line, from 1.
    pub line: usize,
}

/// The longest id kept: a folder name on every file system.
const MAX_ID: usize = 128;

/// Reads the manifest at `path`.
pub(crate) fn read(path: &Path) -> Result<Vec<Entry>, CliError> {
    let bytes = std::fs::read(path).map_err(|e| {
        CliError::msg(format!("{}: cannot read the manifest: {}", path.display(), crate::mesh::io_reason(&e)))
    })?;
    let text = String::from_utf8(bytes)
        .map_err(|_| CliError::msg(format!("{}: the manifest is not UTF-8 text", path.display())))?;
    let jsonl = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("jsonl") || e.eq_ignore_ascii_case("ndjson"));
    let folder = path.parent().unwrap_or(Path::new(""));
    parse(&text, jsonl, folder).map_err(|(line, reason)| CliError::msg(format!("{}:{line}: {reason}", path.display())))
}

/// The entries of a manifest's `text`, its paths resolved against `folder`;
/// or the line (from 1) and the reason of the first error.
pub(crate) fn parse(text: &str, jsonl: bool, folder: &Path) -> Result<Vec<Entry>, (usize, String)> {
    let mut entries = Vec::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let (id, source, scene) =
            if jsonl { json_line(trimmed).map_err(|r| (line, r))? } else { (None, trimmed.to_string(), None) };
        let id = match id {
            Some(id) => {
                check_id(&id).map_err(|r| (line, r))?;
                id
            }
            None => format!("{index:06}"),
        };
        if let Some(first) = seen.insert(id.clone(), line) {
            return Err((line, format!("the id '{id}' was given already on line {first}")));
        }
        entries.push(Entry { id, path: folder.join(&source), source, scene, line });
    }
    if entries.is_empty() {
        return Err((text.lines().count().max(1), "the manifest names no object".into()));
    }
    Ok(entries)
}

type Scene = serde_json::Map<String, serde_json::Value>;

/// A JSONL line's id, path and scene.
fn json_line(text: &str) -> Result<(Option<String>, String, Option<Scene>), String> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("not a JSON object: {e}"))?;
    let serde_json::Value::Object(mut object) = value else {
        return Err("not a JSON object: a line is {\"id\": …, \"path\": …, \"scene\": {…}}".into());
    };
    let id = match object.remove("id") {
        None | Some(serde_json::Value::Null) => None,
        Some(serde_json::Value::String(s)) => Some(s),
        Some(serde_json::Value::Number(n)) if n.is_u64() || n.is_i64() => Some(n.to_string()),
        Some(other) => return Err(format!("\"id\" must be a string or a whole number, got {other}")),
    };
    let path = match object.remove("path") {
        Some(serde_json::Value::String(s)) if !s.trim().is_empty() => s,
        Some(other) => return Err(format!("\"path\" must be a non-empty string, got {other}")),
        None => return Err("no \"path\": each line names a mesh or scene file".into()),
    };
    let scene = match object.remove("scene") {
        None | Some(serde_json::Value::Null) => None,
        Some(serde_json::Value::Object(m)) => Some(m),
        Some(other) => return Err(format!("\"scene\" must be an object of scene tables, got {other}")),
    };
    if let Some(key) = object.keys().next() {
        return Err(format!("unknown key \"{key}\" (a line has \"id\", \"path\" and \"scene\")"));
    }
    Ok((id, path, scene))
}

/// An id names a folder: letters, digits, `.`, `_` and `-`, not starting
/// with `.`, at most [`MAX_ID`] bytes.
fn check_id(id: &str) -> Result<(), String> {
    let fine = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-');
    if id.is_empty() || id.len() > MAX_ID || id.starts_with('.') || !id.chars().all(fine) {
        return Err(format!(
            "the id '{id}' cannot name a folder: 1 to {MAX_ID} letters, digits, '.', '_' or '-', not starting with '.'"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_lines_are_named_by_their_index() {
        let e = parse("a.obj\n\n# note\nsub/b.ply\na.obj\n", false, Path::new("m")).unwrap();
        let ids: Vec<&str> = e.iter().map(|e| e.id.as_str()).collect();
        assert_eq!(ids, ["000000", "000003", "000004"]);
        assert_eq!(e[1].path, Path::new("m/sub/b.ply"));
        assert_eq!(e[1].source, "sub/b.ply");
        assert_eq!(e[1].line, 4);
    }

    #[test]
    fn jsonl_lines_give_id_path_and_scene() {
        let text = "{\"id\": \"cube\", \"path\": \"c.obj\", \"scene\": {\"image\": {\"samples\": 2}}}\n{\"path\": \"d.obj\"}\n{\"id\": 7, \"path\": \"e.obj\"}";
        let e = parse(text, true, Path::new("")).unwrap();
        assert_eq!(e[0].id, "cube");
        assert_eq!(e[0].scene.as_ref().unwrap()["image"]["samples"], 2);
        assert_eq!(e[1].id, "000001");
        assert_eq!(e[2].id, "7");
    }

    #[test]
    fn errors_name_the_line_and_reason() {
        let bad = |text: &str, jsonl: bool| parse(text, jsonl, Path::new("")).unwrap_err();
        assert_eq!(bad("{\"path\": \"a\"}\n{oops", true).0, 2);
        assert!(bad("{\"path\": \"a\"}\n{oops", true).1.contains("not a JSON object"));
        assert!(bad("{\"id\": \"x\"}", true).1.contains("no \"path\""));
        assert!(bad("{\"id\": \"../x\", \"path\": \"a\"}", true).1.contains("cannot name a folder"));
        assert!(bad("{\"id\": \".x\", \"path\": \"a\"}", true).1.contains("cannot name a folder"));
        assert!(bad("{\"path\": \"a\", \"size\": 3}", true).1.contains("unknown key \"size\""));
        let dup = bad("{\"id\": \"a\", \"path\": \"a\"}\n{\"id\": \"a\", \"path\": \"b\"}", true);
        assert_eq!(dup, (2, "the id 'a' was given already on line 1".into()));
        assert_eq!(bad("\n# only\n", false).1, "the manifest names no object");
        assert!(bad("[1]", true).1.contains("not a JSON object"));
    }
}
