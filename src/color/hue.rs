//! Hue: an angle in degrees, shared by the hexcone models and OKLCH.

use std::fmt;
use std::str::FromStr;

/// An angle wrapped into `0..360`. Hue is periodic, so a hue of 400 on
/// input is the hue 40, not an error.
#[must_use]
pub fn wrap_degrees(h: f64) -> f64 {
    let w = h.rem_euclid(360.0);
    // rem_euclid of a tiny negative number rounds up to exactly 360.
    if w >= 360.0 { 0.0 } else { w }
}

/// The hue of the hexcone models as a fraction of a turn in `0..1`, by the
/// Foley–van Dam algorithm exactly as CPython's `colorsys` writes it: the
/// distances of the two smaller components from the largest, relative to
/// the range, place the color within its sixth of the hexagon.
///
/// `max` and `range` must be the RGB maximum and `max - min`, with
/// `range != 0`.
pub(super) fn hexcone_hue(rgb: [f64; 3], max: f64, range: f64) -> f64 {
    let [r, g, b] = rgb;
    let rc = (max - r) / range;
    let gc = (max - g) / range;
    let bc = (max - b) / range;
    let sixths = if r == max {
        bc - gc
    } else if g == max {
        2.0 + rc - bc
    } else {
        4.0 + gc - rc
    };
    (sixths / 6.0).rem_euclid(1.0)
}

/// Which way round the hue circle an interpolation goes, as CSS Color 4
/// defines it for polar color spaces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HueMethod {
    /// The arc of at most 180°.
    #[default]
    Shorter,
    /// The arc of at least 180°.
    Longer,
    /// Counter-clockwise: the hue only grows (modulo 360).
    Increasing,
    /// Clockwise: the hue only shrinks (modulo 360).
    Decreasing,
}

impl HueMethod {
    /// Every method, in the order CSS Color 4 lists them.
    pub const ALL: [HueMethod; 4] =
        [HueMethod::Shorter, HueMethod::Longer, HueMethod::Increasing, HueMethod::Decreasing];

    /// The method's keyword in CSS and on the command line: `shorter`,
    /// `longer`, `increasing` or `decreasing`. [`str::parse`] reads it back.
    pub fn name(self) -> &'static str {
        match self {
            HueMethod::Shorter => "shorter",
            HueMethod::Longer => "longer",
            HueMethod::Increasing => "increasing",
            HueMethod::Decreasing => "decreasing",
        }
    }

    /// Adjusts two hues in `0..360` so that going linearly from the first
    /// to the second follows this method's arc (CSS Color 4, §12.4).
    #[must_use]
    pub fn fix_up(self, mut h1: f64, mut h2: f64) -> (f64, f64) {
        let delta = h2 - h1;
        match self {
            HueMethod::Shorter => {
                if delta > 180.0 {
                    h1 += 360.0;
                } else if delta < -180.0 {
                    h2 += 360.0;
                }
            }
            HueMethod::Longer => {
                if 0.0 < delta && delta < 180.0 {
                    h1 += 360.0;
                } else if -180.0 < delta && delta <= 0.0 {
                    h2 += 360.0;
                }
            }
            HueMethod::Increasing => {
                if h2 < h1 {
                    h2 += 360.0;
                }
            }
            HueMethod::Decreasing => {
                if h1 < h2 {
                    h1 += 360.0;
                }
            }
        }
        (h1, h2)
    }
}

impl fmt::Display for HueMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for HueMethod {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        HueMethod::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown hue method '{s}' (expected shorter, longer, increasing or decreasing)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_hue_in_range() {
        assert_eq!(wrap_degrees(400.0), 40.0);
        assert_eq!(wrap_degrees(-90.0), 270.0);
        assert_eq!(wrap_degrees(360.0), 0.0);
        assert_eq!(wrap_degrees(-1e-20), 0.0);
    }

    #[test]
    fn css_hue_fix_up() {
        // 350 -> 10: the short way crosses 0, the long way goes through 180.
        assert_eq!(HueMethod::Shorter.fix_up(350.0, 10.0), (350.0, 370.0));
        assert_eq!(HueMethod::Longer.fix_up(350.0, 10.0), (350.0, 10.0));
        assert_eq!(HueMethod::Increasing.fix_up(350.0, 10.0), (350.0, 370.0));
        assert_eq!(HueMethod::Decreasing.fix_up(10.0, 350.0), (370.0, 350.0));
        assert_eq!(HueMethod::Longer.fix_up(0.0, 0.0), (0.0, 360.0));
    }
}
