//! The module tree reads as the data flow: each top-level module imports
//! only modules of lower layers (ARCHITECTURE.md draws them), and within a
//! module no two files import each other, directly or around a cycle.
//!
//! Read from the source text: every `crate::…` and `super::…` path outside
//! `#[cfg(test)]` code. A parent's `pub use` of its own children is its
//! facade, not a dependency, and a file's references to the modules it
//! belongs to are its own module's business: neither is counted.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The top-level modules, lowest layer first; a module may import those of
/// lower layers only.
const LAYERS: &[&[&str]] = &[
    &["test_rng", "pages", "wide", "color"],
    &["texture"],
    &["lighting"],
    &["mesh"],
    &["scene"],
    &["pipeline", "framebuffer"],
    &["raster"],
    &["frame"],
    &["output", "gpu"],
    &["pictures"],
    &["fuzzing", "cli"],
];

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// A source file's module path: `src/raster/tiled/bin.rs` is
/// `raster::tiled::bin`, `src/raster/tiled/mod.rs` is `raster::tiled`.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The text of a file without its test module and comments.
fn code(text: &str) -> String {
    let end = text.find("#[cfg(test)]\nmod tests").unwrap_or(text.len());
    text[..end].lines().map(|l| l.trim_start()).filter(|l| !l.starts_with("//")).map(|l| format!("{l}\n")).collect()
}

/// The paths a file's code refers to, resolved against the crate's root
/// (`super::` against the file's module), as far as their segments are
/// lowercase (modules and functions; types and constants end them).
fn references(module: &[String], code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for line in code.lines() {
        let facade = line.starts_with("pub use") || line.starts_with("pub(crate) use");
        let bytes = line.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let starts_word = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
            let mut base = if starts_word && bytes[i..].starts_with(b"crate::") {
                Vec::new()
            } else if starts_word && bytes[i..].starts_with(b"super::") {
                let mut b = module.to_vec();
                b.pop();
                b
            } else {
                i += 1;
                continue;
            };
            // Both prefixes are seven ASCII bytes long.
            let mut path = &line[i + 7..];
            while let Some(stripped) = path.strip_prefix("super::") {
                base.pop();
                path = stripped;
            }
            let segments: Vec<String> = path
                .split("::")
                .map(|s| s.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect::<String>())
                .take_while(|s| !s.is_empty() && s.chars().next().is_some_and(|c| c.is_ascii_lowercase()))
                .collect();
            base.extend(segments);
            // A facade's `pub use child::…` of its own children is not a
            // dependency.
            let own_child = facade && base.len() > module.len() && base.starts_with(module);
            if !base.is_empty() && !own_child {
                out.push(base);
            }
            i += 7;
        }
    }
    out
}

struct Tree {
    /// Module path of each file.
    files: BTreeMap<Vec<String>, PathBuf>,
    /// Per file module, the file modules it refers to.
    edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
}

fn tree() -> Tree {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut paths = Vec::new();
    rust_files(&src, &mut paths);
    let files: BTreeMap<Vec<String>, PathBuf> =
        paths.iter().filter(|p| !p.ends_with("main.rs")).map(|p| (module_of(&src, p), p.clone())).collect();
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (module, path) in &files {
        let text = std::fs::read_to_string(path).unwrap();
        for r in references(module, &code(&text)) {
            // The deepest file that holds the path; a file's references to
            // the modules it belongs to (its parents) are not counted.
            let target = (1..=r.len()).rev().map(|n| r[..n].to_vec()).find(|p| files.contains_key(p));
            if let Some(t) = target.filter(|t| t != module && !module.starts_with(t)) {
                edges.entry(module.clone()).or_default().insert(t);
            }
        }
    }
    Tree { files, edges }
}

#[test]
fn every_module_is_in_a_layer() {
    let t = tree();
    for module in t.files.keys().filter(|m| !m.is_empty()) {
        assert!(layer(&module[0]).is_some(), "src/{} is in no layer of tests/layers.rs", module[0]);
    }
}

#[test]
fn modules_import_only_lower_layers() {
    let t = tree();
    let mut wrong = Vec::new();
    for (from, tos) in &t.edges {
        for to in tos {
            let (Some(a), Some(b)) = (from.first(), to.first()) else { continue };
            if a != b && layer(b) >= layer(a) {
                wrong.push(format!("{} imports {}", from.join("::"), to.join("::")));
            }
        }
    }
    assert!(wrong.is_empty(), "imports against the layers:\n{}", wrong.join("\n"));
}

#[test]
fn no_file_imports_a_file_that_imports_it_back() {
    let t = tree();
    // Depth-first search for a cycle among the files.
    fn visit(
        node: &Vec<String>,
        edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
    ) -> Option<Vec<Vec<String>>> {
        match state.get(node) {
            Some(2) => return None,
            Some(1) => {
                let start = stack.iter().position(|n| n == node).unwrap();
                return Some(stack[start..].to_vec());
            }
            _ => {}
        }
        state.insert(node.clone(), 1);
        stack.push(node.clone());
        for next in edges.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(next, edges, state, stack) {
                return Some(cycle);
            }
        }
        stack.pop();
        state.insert(node.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in t.files.keys() {
        if let Some(cycle) = visit(node, &t.edges, &mut state, &mut Vec::new()) {
            let names: Vec<String> = cycle.iter().map(|m| m.join("::")).collect();
            panic!("a cycle of imports: {} → back to the first", names.join(" → "));
        }
    }
}

#[test]
fn the_reader_resolves_paths() {
    let m = |s: &str| s.split("::").map(String::from).collect::<Vec<_>>();
    let r = references(&m("raster::tiled::bin"), "use super::shade::Out;\nuse crate::pipeline::setup;\n");
    assert_eq!(r, vec![m("raster::tiled::shade"), m("pipeline::setup")]);
    let r = references(
        &m("raster::tiled"),
        "use super::reference;\npub use bin::X;\npub use crate::raster::tiled::bin::Y;\n",
    );
    assert_eq!(r, vec![m("raster::reference")]);
}
