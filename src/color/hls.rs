//! HLS, the double hexcone of Tektronix as given by Foley and van Dam.

use super::Rgb;
use super::hue::{hexcone_hue, wrap_degrees};

/// Hue in degrees `0..360`, lightness and saturation in `0..1`. Black and
/// white are the two apexes; the pure colors lie at L = 0.5, S = 1.
///
/// Achromatic colors get H = 0 and S = 0, as in CPython's `colorsys`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hls {
    /// Hue in degrees: `0..360` when converted from [`Rgb`]; any other value
    /// is wrapped on the way back.
    pub h: f64,
    /// Lightness in `0..1`: black at 0, white at 1, the pure colors at 0.5.
    pub l: f64,
    /// Saturation in `0..1`; 0 for greys.
    pub s: f64,
}

impl From<Rgb> for Hls {
    fn from(rgb: Rgb) -> Self {
        let max = rgb.r.max(rgb.g).max(rgb.b);
        let min = rgb.r.min(rgb.g).min(rgb.b);
        let sum = max + min;
        let range = max - min;
        let l = sum / 2.0;
        if range == 0.0 {
            return Hls { h: 0.0, l, s: 0.0 };
        }
        // `2 - max - min`, not `2 - sum`: the two round differently and
        // colorsys (gh-106498) uses this form.
        let s = if l <= 0.5 { range / sum } else { range / (2.0 - max - min) };
        Hls { h: hexcone_hue(rgb.to_array(), max, range) * 360.0, l, s }
    }
}

impl From<Hls> for Rgb {
    fn from(Hls { h, l, s }: Hls) -> Self {
        if s == 0.0 {
            return Rgb::new(l, l, l);
        }
        let m2 = if l <= 0.5 { l * (1.0 + s) } else { l + s - l * s };
        let m1 = 2.0 * l - m2;
        let h = wrap_degrees(h) / 360.0;
        Rgb::new(channel(m1, m2, h + 1.0 / 3.0), channel(m1, m2, h), channel(m1, m2, h - 1.0 / 3.0))
    }
}

/// One RGB channel of the double hexcone: a trapezoid in hue between the
/// minimum `m1` and the maximum `m2`.
fn channel(m1: f64, m2: f64, hue: f64) -> f64 {
    let hue = hue.rem_euclid(1.0);
    if hue < 1.0 / 6.0 {
        m1 + (m2 - m1) * hue * 6.0
    } else if hue < 0.5 {
        m2
    } else if hue < 2.0 / 3.0 {
        m1 + (m2 - m1) * (2.0 / 3.0 - hue) * 6.0
    } else {
        m1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pure_colors_sit_at_half_lightness() {
        assert_eq!(Hls::from(Rgb::new(0.0, 1.0, 0.0)), Hls { h: 120.0, l: 0.5, s: 1.0 });
        assert_eq!(Hls::from(Rgb::WHITE), Hls { h: 0.0, l: 1.0, s: 0.0 });
        assert_eq!(Rgb::from(Hls { h: 0.0, l: 0.5, s: 1.0 }), Rgb::new(1.0, 0.0, 0.0));
    }
}
