//! HSV, the hexcone of Smith (1978) as given by Foley and van Dam.

use super::Rgb;
use super::hue::{hexcone_hue, wrap_degrees};

/// Hue in degrees `0..360`, saturation and value in `0..1`. V is the
/// largest RGB component; the pure colors lie on the hexcone's top face.
///
/// Achromatic colors (r = g = b) get H = 0, as in CPython's `colorsys`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hsv {
    /// Hue in degrees: `0..360` when converted from [`Rgb`]; any other value
    /// is wrapped on the way back.
    pub h: f64,
    /// Saturation in `0..1`, `(max - min) / max`; 0 for greys.
    pub s: f64,
    /// Value in `0..1`: the largest RGB component.
    pub v: f64,
}

impl From<Rgb> for Hsv {
    fn from(rgb: Rgb) -> Self {
        let max = rgb.r.max(rgb.g).max(rgb.b);
        let min = rgb.r.min(rgb.g).min(rgb.b);
        let range = max - min;
        if range == 0.0 {
            return Hsv { h: 0.0, s: 0.0, v: max };
        }
        Hsv { h: hexcone_hue(rgb.to_array(), max, range) * 360.0, s: range / max, v: max }
    }
}

impl From<Hsv> for Rgb {
    fn from(Hsv { h, s, v }: Hsv) -> Self {
        if s == 0.0 {
            return Rgb::new(v, v, v);
        }
        // Which sixth of the hexagon, and how far into it.
        let h6 = wrap_degrees(h) / 360.0 * 6.0;
        let sextant = h6.trunc();
        let f = h6 - sextant;
        let p = v * (1.0 - s);
        let q = v * (1.0 - s * f);
        let t = v * (1.0 - s * (1.0 - f));
        match sextant as u8 % 6 {
            0 => Rgb::new(v, t, p),
            1 => Rgb::new(q, v, p),
            2 => Rgb::new(p, v, t),
            3 => Rgb::new(p, q, v),
            4 => Rgb::new(t, p, v),
            _ => Rgb::new(v, p, q),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primaries_and_greys() {
        let yellow = Hsv::from(Rgb::new(1.0, 1.0, 0.0));
        assert_eq!(yellow, Hsv { h: 60.0, s: 1.0, v: 1.0 });
        let grey = Hsv::from(Rgb::new(0.5, 0.5, 0.5));
        assert_eq!(grey, Hsv { h: 0.0, s: 0.0, v: 0.5 });
        assert_eq!(Rgb::from(Hsv { h: 240.0, s: 1.0, v: 1.0 }), Rgb::new(0.0, 0.0, 1.0));
        assert_eq!(Rgb::from(Hsv { h: 600.0, s: 1.0, v: 1.0 }), Rgb::new(0.0, 0.0, 1.0));
    }
}
