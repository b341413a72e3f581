//! The help overlay and the HUD: text in the 8×8 bitmap font (`font8x8`,
//! as the pictures' labels) over a darkened box, drawn onto the window's
//! 0RGB pixels after the image (never into the image itself).

use font8x8::{BASIC_FONTS, UnicodeFonts};

/// Every key, as the overlay lists them.
pub(super) const KEYS: &[&str] = &[
    "left drag  orbit        right/shift drag  pan",
    "wheel      zoom         r  the scene's camera",
    "1 2 3      flat / Gouraud / Phong",
    "s          the three side by side",
    "i          perspective / screen interpolation",
    "+ -        samples      [ ]  shininess",
    "a d p      ambient / diffuse / specular term",
    "b          Blinn / Phong specular",
    "l          then drag: move the first light",
    "F12 Ctrl-S save PNG, print the render command",
    "t          HUD: frame time, triangles, the lighting at the cursor",
    "h          this help    q Esc  quit",
];

/// A `--debug-pixel` line for the overlay's width: its column padding
/// closed up (the indent kept), and the symbols the 8×8 font lacks spelled
/// in ASCII.
pub(super) fn compact(line: &str) -> String {
    let indent = line.len() - line.trim_start().len();
    let words: Vec<&str> = line.split_whitespace().collect();
    let text = " ".repeat(indent) + &words.join(" ");
    text.replace('·', "*").replace('×', "x").replace('—', "-")
}

/// The lighting terms of a `--debug-pixel` report, short enough for a box
/// at the cursor: emission, the global ambient, each light's ambient,
/// diffuse and specular, and their sum, each name with its RGB (for
/// Gouraud, those of the first vertex); a background pixel's one line.
pub(super) fn terms(report: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in report.lines() {
        let t = line.trim_start();
        let words: Vec<&str> = t.split_whitespace().collect();
        let rgb = || words[words.len().saturating_sub(3)..].join(" ");
        let named =
            |name: &str| format!("{}{name:<9}{}", " ".repeat(line.len() - t.len()).get(4..).unwrap_or(""), rgb());
        if t.starts_with("pixel") {
            // The pixel alone (not which of its samples), to keep the box narrow.
            let head = t.split(": [[").next().unwrap_or(t);
            out.push(compact(head.split(", sample").next().unwrap_or(head)));
        } else if t.starts_with("vertex 2:") {
            out.push("(vertices 2 and 3 likewise)".into());
            break;
        } else if t.starts_with("vertex 1:") {
            out.push("vertex 1".into());
        } else if t.starts_with("e (emission)") {
            out.push(named("emission"));
        } else if t.starts_with("a_m") {
            out.push(named("A_global"));
        } else if let Some(rest) = t.strip_prefix("light ") {
            out.push(format!("light {}", rest.split(':').next().unwrap_or(rest)));
        } else if ["ambient ", "diffuse ", "specular "].iter().any(|w| t.starts_with(w)) {
            out.push(named(words[0]));
        } else if t.starts_with("sum,") {
            out.push(named("sum"));
        } else if t.starts_with("written as 8 bits") {
            out.push(format!("8 bits   {}", rgb()));
        }
    }
    out
}

/// The size in pixels of the box that [`overlay_at`] draws for `lines`.
pub(super) fn box_size(lines: &[String]) -> (usize, usize) {
    let (pad, line_h) = (6, 10);
    (lines.iter().map(|l| l.chars().count()).max().unwrap_or(0) * 8 + 2 * pad, lines.len() * line_h + 2 * pad)
}

/// Draws `lines` from the top-left corner of the `width × height` buffer,
/// on a box darkened to a quarter.
pub(super) fn overlay(buffer: &mut [u32], width: usize, height: usize, lines: &[String]) {
    overlay_at(buffer, width, height, (0, 0), lines);
}

/// Draws `lines` in a box darkened to a quarter whose top-left corner is
/// at `(x0, y0)`, cut to the `width × height` buffer.
pub(super) fn overlay_at(buffer: &mut [u32], width: usize, height: usize, (x0, y0): (usize, usize), lines: &[String]) {
    let (pad, line_h) = (6, 10);
    let (box_w, box_h) = box_size(lines);
    for y in y0..(y0 + box_h).min(height) {
        for p in &mut buffer[y * width..][..width][x0.min(width)..(x0 + box_w).min(width)] {
            *p = (*p >> 2) & 0x3f3f3f;
        }
    }
    for (i, line) in lines.iter().enumerate() {
        let top = y0 + pad + i * line_h;
        for (k, ch) in line.chars().enumerate() {
            let glyph = BASIC_FONTS.get(ch).or_else(|| BASIC_FONTS.get('?')).unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    let (x, y) = (x0 + pad + k * 8 + col, top + row);
                    if bits & (1 << col) != 0 && x < width && y < height {
                        buffer[y * width + x] = 0xf0f0f0;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn compact_closes_up_the_columns() {
        assert_eq!(super::compact("    a_m · A_global        0.1 0.2"), "    a_m * A_global 0.1 0.2");
    }

    #[test]
    fn terms_keep_each_light_and_its_three_terms() {
        let report = "pixel (3, 4), sample (6, 8) of its 2×2: [[object]] #1 (bunny.obj), triangle 7, front face, depth 0.5\n\
            \x20 barycentric coordinates (0.2000, 0.3000, 0.5000)\n\
            \x20 phong: position and normal interpolated\n\
            \x20   p (0.0000, 1.0000, 2.0000), n (0.0000, 0.0000, 1.0000)\n\
            \x20   v (toward the viewer)                 (0.0000, 0.0000, 1.0000)\n\
            \x20   e (emission)                          0.0000 0.0000 0.0000\n\
            \x20   a_m · A_global                        0.0100 0.0100 0.0100\n\
            \x20   light 1 (directional): l = (0.0000, 0.0000, 1.0000), att · spot = 1.0000\n\
            \x20     ambient   a_m · a_i                 0.0000 0.0000 0.0000\n\
            \x20     diffuse   max(n·l, 0) · d_m · d_i   0.5000 0.4000 0.3000\n\
            \x20     specular  f · spec · s_m · s_i      0.1000 0.1000 0.1000\n\
            \x20   sum, before clamping                  0.6100 0.5100 0.4100\n\
            \x20 color (clamped to [0, 1])               0.6100 0.5100 0.4100\n\
            \x20 written as 8 bits                       156 130 105\n";
        assert_eq!(
            super::terms(report),
            [
                "pixel (3, 4)",
                "emission 0.0000 0.0000 0.0000",
                "A_global 0.0100 0.0100 0.0100",
                "light 1 (directional)",
                "  ambient  0.0000 0.0000 0.0000",
                "  diffuse  0.5000 0.4000 0.3000",
                "  specular 0.1000 0.1000 0.1000",
                "sum      0.6100 0.5100 0.4100",
                "8 bits   156 130 105",
            ]
        );
        assert_eq!(super::terms("pixel (0, 0): background 0.1 0.1 0.1\n"), ["pixel (0, 0): background 0.1 0.1 0.1"]);
    }

    #[test]
    fn a_box_is_cut_to_the_buffer() {
        let lines = vec!["ab".to_string()];
        assert_eq!(super::box_size(&lines), (28, 22));
        let mut buffer = vec![0xffffffu32; 30 * 20];
        super::overlay_at(&mut buffer, 30, 20, (20, 10), &lines);
        assert_eq!(buffer[0], 0xffffff);
        assert_eq!(buffer[10 * 30 + 20], 0x3f3f3f);
        assert_eq!(buffer[11 * 30 + 29], 0x3f3f3f);
        assert_eq!(buffer[10 * 30 + 19], 0xffffff);
    }
}
