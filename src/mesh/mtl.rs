//! Wavefront MTL: the fixed-function part of a material (`Ka`, `Kd`, `Ks`,
//! `Ke`, `Ns`). Texture maps and the other statements are skipped.

use super::{MeshError, read::io_reason, text};
use crate::lighting::{Color, MaterialPatch, Paint};
use std::collections::HashMap;
use std::path::Path;

pub(super) fn parse_file(path: &Path) -> Result<HashMap<String, MaterialPatch>, MeshError> {
    let bytes = std::fs::read(path)
        .map_err(|e| MeshError::at(path, format!("cannot open material library: {}", io_reason(&e))))?;
    parse(path, &bytes)
}

pub(super) fn parse(path: &Path, bytes: &[u8]) -> Result<HashMap<String, MaterialPatch>, MeshError> {
    let mut out: HashMap<String, MaterialPatch> = HashMap::new();
    let mut current: Option<String> = None;
    for (line, text) in text::statements(bytes) {
        let mut words = text.split_ascii_whitespace();
        let Some(op) = words.next() else { continue };
        let fail = |reason: String| MeshError::at_line(path, line, reason);
        if op == "newmtl" {
            let name = words.collect::<Vec<_>>().join(" ");
            out.entry(name.clone()).or_default();
            current = Some(name);
            continue;
        }
        if !matches!(op, "Ka" | "Kd" | "Ks" | "Ke" | "Ns") {
            continue;
        }
        let Some(name) = &current else {
            return Err(fail(format!("{op} before newmtl")));
        };
        let values: Vec<f64> = words
            .map(|w| text::number(w.as_bytes()).filter(|x| x.is_finite()))
            .collect::<Option<_>>()
            .filter(|v: &Vec<f64>| !v.is_empty())
            .ok_or_else(|| fail(format!("malformed {op} value")))?;
        let patch = out.get_mut(name).expect("newmtl inserted it");
        if op == "Ns" {
            if !(0.0..=1000.0).contains(&values[0]) {
                return Err(fail(format!("Ns out of range 0..=1000, got {}", values[0])));
            }
            patch.shininess = Some(values[0] as f32);
            continue;
        }
        // `Kd 0.5` with one value is a grey.
        let rgb = if values.len() >= 3 { [values[0], values[1], values[2]] } else { [values[0]; 3] };
        if rgb.iter().any(|&c| c < 0.0) {
            return Err(fail(format!("{op} components must be >= 0")));
        }
        let color = Some(Paint::Rgb(Color::new(rgb[0] as f32, rgb[1] as f32, rgb[2] as f32)));
        match op {
            "Ka" => patch.ambient = color,
            "Kd" => patch.diffuse = color,
            "Ks" => patch.specular = color,
            _ => patch.emission = color,
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_lighting_terms() {
        let lib =
            parse(Path::new("m.mtl"), b"newmtl a\nKa 0.1 0.2 0.3\nKd 0.5\nNs 10\nmap_Kd x.png\nnewmtl b\n").unwrap();
        let a = &lib["a"];
        assert_eq!(a.ambient, Some(Paint::Rgb(Color::new(0.1, 0.2, 0.3))));
        assert_eq!(a.diffuse, Some(Paint::Rgb(Color::new(0.5, 0.5, 0.5))));
        assert_eq!(a.shininess, Some(10.0));
        assert_eq!(lib["b"], MaterialPatch::default());
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse(Path::new("m.mtl"), b"newmtl a\nNs 2000\n").unwrap_err();
        assert_eq!(e.to_string(), "m.mtl:2: Ns out of range 0..=1000, got 2000");
        let e = parse(Path::new("m.mtl"), b"Kd 1 1 1\n").unwrap_err();
        assert!(e.to_string().contains("before newmtl"));
        let e = parse(Path::new("m.mtl"), b"newmtl a\nKd x\n").unwrap_err();
        assert!(e.to_string().contains("m.mtl:2: malformed Kd"));
        let e = parse(Path::new("m.mtl"), b"newmtl a\nKd -1 0 0\n").unwrap_err();
        assert!(e.to_string().contains(">= 0"));
    }
}
