//! Wavefront MTL: the fixed-function part of a material (`Ka`, `Kd`, `Ks`,
//! `Ke`, `Ns`) and its texture maps (`map_Ka`, `map_Kd`, `map_Ks`,
//! `map_Ke`: a PNG or JPEG file relative to the `.mtl`, decoded as sRGB,
//! each multiplying its term's color). Of a map's options, `-clamp on`
//! clamps both coordinates (else they repeat); the others (`-o`, `-s`,
//! `-t`, `-mm`, `-bm`, `-blendu`, …) are skipped with a warning. The other
//! statements are skipped.

use super::{MeshError, read::io_reason, text};
use crate::lighting::{Color, MaterialPatch, Paint};
use crate::texture::{Texture, TextureMap, Wrap};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub(super) fn parse_file(path: &Path, warnings: &mut Vec<String>) -> Result<HashMap<String, MaterialPatch>, MeshError> {
    let bytes = std::fs::read(path)
        .map_err(|e| MeshError::at(path, format!("cannot open material library: {}", io_reason(&e))))?;
    parse(path, &bytes, warnings)
}

/// The options a map statement may give, with how many values each takes
/// (`-o`, `-s`, `-t` take one to three numbers).
const MAP_OPTIONS: &[(&str, usize)] = &[
    ("-blendu", 1),
    ("-blendv", 1),
    ("-bm", 1),
    ("-boost", 1),
    ("-cc", 1),
    ("-clamp", 1),
    ("-imfchan", 1),
    ("-mm", 2),
    ("-o", 3),
    ("-s", 3),
    ("-t", 3),
    ("-texres", 1),
];

/// A map statement's words after its name: its wrap mode and file name;
/// skipped options are named in `skipped`.
fn map_statement<'a>(words: &[&'a str], skipped: &mut Vec<&'a str>) -> Result<(Wrap, String), String> {
    let mut wrap = Wrap::Repeat;
    let mut i = 0;
    while let Some(&(option, count)) = words.get(i).and_then(|w| MAP_OPTIONS.iter().find(|(o, _)| o == w)) {
        i += 1;
        let values = if count == 3 {
            // One to three numbers.
            words[i..].iter().take(3).take_while(|w| text::number(w.as_bytes()).is_some()).count().max(1)
        } else {
            count
        };
        let Some(args) = words.get(i..i + values) else {
            return Err(format!("{option} needs {values} value(s)"));
        };
        if option == "-clamp" {
            wrap = match args[0] {
                "on" => Wrap::Clamp,
                "off" => Wrap::Repeat,
                other => return Err(format!("-clamp must be on or off, got '{other}'")),
            };
        } else {
            skipped.push(option);
        }
        i += values;
    }
    if i >= words.len() {
        return Err("a map statement needs a file name".into());
    }
    Ok((wrap, words[i..].join(" ")))
}

pub(super) fn parse(
    path: &Path,
    bytes: &[u8],
    warnings: &mut Vec<String>,
) -> Result<HashMap<String, MaterialPatch>, MeshError> {
    let mut out: HashMap<String, MaterialPatch> = HashMap::new();
    let mut current: Option<String> = None;
    let mut textures: HashMap<PathBuf, Arc<Texture>> = HashMap::new();
    let mut skipped_options: Vec<&str> = Vec::new();
    let statements: Vec<_> = text::statements(bytes).collect();
    for (line, text) in &statements {
        let line = *line;
        let mut words = text.split_ascii_whitespace();
        let Some(op) = words.next() else { continue };
        let fail = |reason: String| MeshError::at_line(path, line, reason);
        if op == "newmtl" {
            let name = words.collect::<Vec<_>>().join(" ");
            out.entry(name.clone()).or_default();
            current = Some(name);
            continue;
        }
        let is_map = matches!(op, "map_Ka" | "map_Kd" | "map_Ks" | "map_Ke");
        if !is_map && !matches!(op, "Ka" | "Kd" | "Ks" | "Ke" | "Ns") {
            continue;
        }
        let Some(name) = &current else {
            return Err(fail(format!("{op} before newmtl")));
        };
        if is_map {
            let words: Vec<&str> = words.collect();
            let (wrap, file) = map_statement(&words, &mut skipped_options).map_err(|r| fail(format!("{op}: {r}")))?;
            let file = path.parent().unwrap_or(Path::new(".")).join(file);
            let texture = match textures.get(&file) {
                Some(t) => t.clone(),
                None => {
                    let t = Arc::new(read_texture(&file).map_err(|r| fail(format!("{op}: {r}")))?);
                    textures.insert(file, t.clone());
                    t
                }
            };
            let map = Some(TextureMap { texture, wrap: [wrap; 2] });
            let patch = out.get_mut(name).expect("newmtl inserted it");
            match op {
                "map_Ka" => patch.maps.ambient = map,
                "map_Kd" => patch.maps.diffuse = map,
                "map_Ks" => patch.maps.specular = map,
                _ => patch.maps.emission = map,
            }
            continue;
        }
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
    skipped_options.sort_unstable();
    skipped_options.dedup();
    if !skipped_options.is_empty() {
        warnings.push(format!("{}: texture map options {} are not used", path.display(), skipped_options.join(", ")));
    }
    Ok(out)
}

/// A texture file, decoded as sRGB; only regular files are read.
fn read_texture(file: &Path) -> Result<Texture, String> {
    let bytes = match std::fs::metadata(file) {
        Ok(m) if m.is_file() => std::fs::read(file),
        Ok(_) => return Err(format!("{} is not a file", file.display())),
        Err(e) => Err(e),
    }
    .map_err(|e| format!("cannot read texture {}: {}", file.display(), io_reason(&e)))?;
    Texture::decode(&bytes, true).map_err(|e| format!("{}: {e}", file.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_lighting_terms() {
        let lib =
            parse(Path::new("m.mtl"), b"newmtl a\nKa 0.1 0.2 0.3\nKd 0.5\nNs 10\nnewmtl b\n", &mut vec![]).unwrap();
        let a = &lib["a"];
        assert_eq!(a.ambient, Some(Paint::Rgb(Color::new(0.1, 0.2, 0.3))));
        assert_eq!(a.diffuse, Some(Paint::Rgb(Color::new(0.5, 0.5, 0.5))));
        assert_eq!(a.shininess, Some(10.0));
        assert_eq!(lib["b"], MaterialPatch::default());
    }

    #[test]
    fn errors_name_the_line() {
        let p = |text: &[u8]| parse(Path::new("m.mtl"), text, &mut vec![]);
        let e = p(b"newmtl a\nNs 2000\n").unwrap_err();
        assert_eq!(e.to_string(), "m.mtl:2: Ns out of range 0..=1000, got 2000");
        let e = p(b"Kd 1 1 1\n").unwrap_err();
        assert!(e.to_string().contains("before newmtl"));
        let e = p(b"newmtl a\nKd x\n").unwrap_err();
        assert!(e.to_string().contains("m.mtl:2: malformed Kd"));
        let e = p(b"newmtl a\nKd -1 0 0\n").unwrap_err();
        assert!(e.to_string().contains(">= 0"));
        let e = p(b"newmtl a\n\nmap_Kd -clamp on missing.png\n").unwrap_err();
        assert_eq!(e.to_string(), "m.mtl:3: map_Kd: cannot read texture missing.png: No such file or directory");
        let e = p(b"newmtl a\nmap_Kd -clamp\n").unwrap_err();
        assert_eq!(e.to_string(), "m.mtl:2: map_Kd: -clamp needs 1 value(s)");
        let e = p(b"newmtl a\nmap_Ka -clamp maybe x.png\n").unwrap_err();
        assert_eq!(e.to_string(), "m.mtl:2: map_Ka: -clamp must be on or off, got 'maybe'");
    }

    #[test]
    fn map_statements_options_and_file_names() {
        let mut skipped = vec![];
        let words = |s: &'static str| s.split_ascii_whitespace().collect::<Vec<_>>();
        assert_eq!(map_statement(&words("a b.png"), &mut skipped), Ok((Wrap::Repeat, "a b.png".into())));
        let w = words("-o 0.5 0.5 -clamp on -s 2 -mm 0 1 -bm 0.3 tex.png");
        assert_eq!(map_statement(&w, &mut skipped), Ok((Wrap::Clamp, "tex.png".into())));
        assert_eq!(skipped, vec!["-o", "-s", "-mm", "-bm"]);
        assert!(map_statement(&words("-clamp off"), &mut skipped).is_err());
    }

    #[test]
    fn maps_decode_once_as_srgb_relative_to_the_library() {
        let dir = tempfile::tempdir().unwrap();
        let mut png = Vec::new();
        let mut e = png::Encoder::new(&mut png, 1, 1);
        e.set_color(png::ColorType::Rgb);
        e.write_header().unwrap().write_image_data(&[188, 188, 188]).unwrap();
        std::fs::write(dir.path().join("t.png"), &png).unwrap();
        let mtl = dir.path().join("m.mtl");
        let mut warnings = vec![];
        let lib = parse(
            &mtl,
            b"newmtl a\nmap_Kd -clamp on -bm 2 t.png\nmap_Ke t.png\nnewmtl b\nmap_Ks -s 1 1 1 t.png\n",
            &mut warnings,
        )
        .unwrap();
        let (d, e) = (lib["a"].maps.diffuse.as_ref().unwrap(), lib["a"].maps.emission.as_ref().unwrap());
        assert_eq!((d.wrap, e.wrap), ([Wrap::Clamp; 2], [Wrap::Repeat; 2]));
        assert!(Arc::ptr_eq(&d.texture, &lib["b"].maps.specular.as_ref().unwrap().texture));
        assert!((d.texture.levels[0].texels[0][0] - 0.502_886).abs() < 1e-5);
        assert!(lib["a"].maps.ambient.is_none());
        assert_eq!(warnings, vec![format!("{}: texture map options -bm, -s are not used", mtl.display())]);
        std::fs::write(&mtl, "not an image").unwrap();
        let bad = parse(&mtl, b"newmtl a\nmap_Kd m.mtl\n", &mut vec![]).unwrap_err();
        assert!(
            bad.to_string().contains("m.mtl:2: map_Kd: ")
                && bad.to_string().ends_with("not a PNG or JPEG image (the textures lumina reads)"),
            "{bad}"
        );
    }
}
