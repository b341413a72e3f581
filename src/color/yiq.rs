//! YIQ, the NTSC broadcast encoding: luminance Y and two chroma axes.

use super::Rgb;

/// Y (luminance), I (orange–blue) and Q (purple–green).
///
/// The coefficients are the FCC NTSC ones exactly as CPython 3.11's
/// `colorsys` writes them (Lib/colorsys.py), so that both agree to 1e-12:
///
/// ```text
/// Y = 0.30 R + 0.59 G + 0.11 B
/// I = 0.74 (R - Y) - 0.27 (B - Y)
/// Q = 0.48 (R - Y) + 0.41 (B - Y)
/// ```
///
/// and back with colorsys' inverse matrix. Unlike `colorsys.yiq_to_rgb`,
/// which clamps silently, the inverse returns what it computes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Yiq {
    /// Luminance: 0 for black, 1 for white.
    pub y: f64,
    /// Orange (positive) to blue (negative); within ±0.599 inside the gamut.
    pub i: f64,
    /// Purple (positive) to green (negative); within ±0.5251 inside the gamut.
    pub q: f64,
}

impl From<Rgb> for Yiq {
    fn from(Rgb { r, g, b }: Rgb) -> Self {
        let y = 0.30 * r + 0.59 * g + 0.11 * b;
        Yiq { y, i: 0.74 * (r - y) - 0.27 * (b - y), q: 0.48 * (r - y) + 0.41 * (b - y) }
    }
}

impl From<Yiq> for Rgb {
    #[rustfmt::skip]
    fn from(Yiq { y, i, q }: Yiq) -> Self {
        Rgb::new(
            y + 0.9468822170900693 * i + 0.6235565819861433 * q,
            y - 0.27478764629897834 * i - 0.6356910791873801 * q,
            y - 1.1085450346420322 * i + 1.7090069284064666 * q,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_has_no_chroma() {
        let w = Yiq::from(Rgb::WHITE);
        assert!((w.y - 1.0).abs() < 1e-15 && w.i.abs() < 1e-15 && w.q.abs() < 1e-15);
    }
}
