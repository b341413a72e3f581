//! The help overlay: text in the 8×8 bitmap font (`font8x8`, as the
//! pictures' labels) over a darkened box, drawn onto the window's 0RGB
//! pixels after the image (never into the image itself).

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

/// Draws `lines` from the top-left corner of the `width × height` buffer,
/// on a box darkened to a quarter.
pub(super) fn overlay(buffer: &mut [u32], width: usize, height: usize, lines: &[String]) {
    let (pad, line_h) = (6, 10);
    let box_w = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0) * 8 + 2 * pad;
    let box_h = lines.len() * line_h + 2 * pad;
    for y in 0..box_h.min(height) {
        for p in &mut buffer[y * width..y * width + box_w.min(width)] {
            *p = (*p >> 2) & 0x3f3f3f;
        }
    }
    for (i, line) in lines.iter().enumerate() {
        let y0 = pad + i * line_h;
        for (k, ch) in line.chars().enumerate() {
            let glyph = BASIC_FONTS.get(ch).or_else(|| BASIC_FONTS.get('?')).unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    let (x, y) = (pad + k * 8 + col, y0 + row);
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
}
