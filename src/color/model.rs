//! Run-time choice of a color model: names, component ranges, and the
//! conversions as plain `[f64; 3]` triples, all through [`Rgb`].

use super::{Cmy, Hls, Hsv, Lab, LinearRgb, Oklab, Oklch, Rgb, Xyz, Yiq};
use std::fmt;
use std::str::FromStr;

/// Below this saturation (HSV, HLS) or chroma (OKLCH) a color counts as
/// achromatic, so its hue is powerless. Greys converted to OKLCH have a
/// chroma of order 1e-16, not 0; the threshold is coloraide's.
pub const ACHROMATIC_THRESHOLD: f64 = 1e-6;

/// A color model, as named on the command line and in color literals.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Model {
    /// sRGB-encoded device values ([`Rgb`]), `rgb`.
    Rgb,
    /// Subtractive primaries ([`Cmy`]), `cmy`.
    Cmy,
    /// NTSC luminance and chroma ([`Yiq`]), `yiq`.
    Yiq,
    /// The hexcone ([`Hsv`]), `hsv`.
    Hsv,
    /// The double hexcone ([`Hls`]), `hls`.
    Hls,
    /// Linear-light sRGB ([`LinearRgb`]), `linear`.
    Linear,
    /// CIE XYZ relative to D65 ([`Xyz`]), `xyz`.
    Xyz,
    /// CIELAB relative to D65 ([`Lab`]), `lab`.
    Lab,
    /// Ottosson's perceptual space ([`Oklab`]), `oklab`.
    Oklab,
    /// OKLab in polar form ([`Oklch`]), `oklch`.
    Oklch,
}

/// A component outside the range its model allows.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{model} component {component} = {value} is {reason}")]
pub struct RangeError {
    /// The model whose range was checked.
    pub model: Model,
    /// The component's name, as [`Model::components`] gives it.
    pub component: &'static str,
    /// The value rejected.
    pub value: f64,
    /// Why: `not a finite number` or `outside 0..1`.
    pub reason: &'static str,
}

impl Model {
    /// Every model, in the order messages list them.
    pub const ALL: [Model; 10] = [
        Model::Rgb,
        Model::Cmy,
        Model::Yiq,
        Model::Hsv,
        Model::Hls,
        Model::Linear,
        Model::Xyz,
        Model::Lab,
        Model::Oklab,
        Model::Oklch,
    ];

    /// The lowercase name used on the command line and in color literals;
    /// [`str::parse`] reads it back.
    pub fn name(self) -> &'static str {
        match self {
            Model::Rgb => "rgb",
            Model::Cmy => "cmy",
            Model::Yiq => "yiq",
            Model::Hsv => "hsv",
            Model::Hls => "hls",
            Model::Linear => "linear",
            Model::Xyz => "xyz",
            Model::Lab => "lab",
            Model::Oklab => "oklab",
            Model::Oklch => "oklch",
        }
    }

    /// The names of the three components, in order.
    pub fn components(self) -> [&'static str; 3] {
        match self {
            Model::Rgb | Model::Linear => ["r", "g", "b"],
            Model::Cmy => ["c", "m", "y"],
            Model::Yiq => ["y", "i", "q"],
            Model::Hsv => ["h", "s", "v"],
            Model::Hls => ["h", "l", "s"],
            Model::Xyz => ["x", "y", "z"],
            Model::Lab | Model::Oklab => ["l", "a", "b"],
            Model::Oklch => ["l", "c", "h"],
        }
    }

    /// Index of the hue component of a polar model.
    pub fn hue_index(self) -> Option<usize> {
        match self {
            Model::Hsv | Model::Hls => Some(0),
            Model::Oklch => Some(2),
            _ => None,
        }
    }

    /// Whether the hue of these polar coordinates is powerless (CSS Color
    /// 4): the color is a grey, so any hue names the same color.
    pub fn hue_is_powerless(self, c: [f64; 3]) -> bool {
        match self {
            Model::Hsv => c[1].abs() < ACHROMATIC_THRESHOLD || c[2] == 0.0,
            Model::Hls => c[2].abs() < ACHROMATIC_THRESHOLD || c[1] == 0.0 || (1.0 - c[1]).abs() < ACHROMATIC_THRESHOLD,
            Model::Oklch => c[1].abs() < ACHROMATIC_THRESHOLD,
            _ => false,
        }
    }

    /// Checks that each component is finite and within the model's range:
    /// 0..=1 for RGB, CMY and linear, and for S, V, L of HSV and HLS. A hue
    /// may be any finite number (it wraps); the CIE models are unbounded.
    pub fn check(self, c: [f64; 3]) -> Result<(), RangeError> {
        let unit = |i: usize| match self {
            Model::Rgb | Model::Cmy | Model::Linear => true,
            Model::Hsv | Model::Hls => i != 0,
            _ => false,
        };
        for (i, &value) in c.iter().enumerate() {
            let reason = if !value.is_finite() {
                "not a finite number"
            } else if unit(i) && !(0.0..=1.0).contains(&value) {
                "outside 0..1"
            } else {
                continue;
            };
            return Err(RangeError { model: self, component: self.components()[i], value, reason });
        }
        Ok(())
    }

    /// These coordinates of this model, as a device color.
    #[must_use]
    pub fn to_rgb(self, [a, b, c]: [f64; 3]) -> Rgb {
        match self {
            Model::Rgb => Rgb::new(a, b, c),
            Model::Cmy => Cmy { c: a, m: b, y: c }.into(),
            Model::Yiq => Yiq { y: a, i: b, q: c }.into(),
            Model::Hsv => Hsv { h: a, s: b, v: c }.into(),
            Model::Hls => Hls { h: a, l: b, s: c }.into(),
            Model::Linear => LinearRgb { r: a, g: b, b: c }.into(),
            Model::Xyz => LinearRgb::from(Xyz { x: a, y: b, z: c }).into(),
            Model::Lab => LinearRgb::from(Xyz::from(Lab { l: a, a: b, b: c })).into(),
            Model::Oklab => LinearRgb::from(Xyz::from(Oklab { l: a, a: b, b: c })).into(),
            Model::Oklch => LinearRgb::from(Xyz::from(Oklab::from(Oklch { l: a, c: b, h: c }))).into(),
        }
    }

    /// A device color's coordinates in this model.
    #[must_use]
    pub fn from_rgb(self, rgb: Rgb) -> [f64; 3] {
        let linear = || LinearRgb::from(rgb);
        match self {
            Model::Rgb => rgb.to_array(),
            Model::Cmy => {
                let Cmy { c, m, y } = rgb.into();
                [c, m, y]
            }
            Model::Yiq => {
                let Yiq { y, i, q } = rgb.into();
                [y, i, q]
            }
            Model::Hsv => {
                let Hsv { h, s, v } = rgb.into();
                [h, s, v]
            }
            Model::Hls => {
                let Hls { h, l, s } = rgb.into();
                [h, l, s]
            }
            Model::Linear => {
                let LinearRgb { r, g, b } = linear();
                [r, g, b]
            }
            Model::Xyz => {
                let Xyz { x, y, z } = linear().into();
                [x, y, z]
            }
            Model::Lab => {
                let Lab { l, a, b } = Xyz::from(linear()).into();
                [l, a, b]
            }
            Model::Oklab => {
                let Oklab { l, a, b } = Xyz::from(linear()).into();
                [l, a, b]
            }
            Model::Oklch => {
                let Oklch { l, c, h } = Oklab::from(Xyz::from(linear())).into();
                [l, c, h]
            }
        }
    }

    /// Converts coordinates of this model into another, through RGB.
    #[must_use]
    pub fn convert(self, to: Model, c: [f64; 3]) -> [f64; 3] {
        to.from_rgb(self.to_rgb(c))
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Model {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Model::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            let names: Vec<_> = Model::ALL.iter().map(|m| m.name()).collect();
            format!("unknown color model '{s}' (expected one of {})", names.join(", "))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in Model::ALL {
            assert_eq!(m.name().parse::<Model>(), Ok(m));
        }
        assert!("rgba".parse::<Model>().unwrap_err().contains("unknown color model 'rgba'"));
    }

    #[test]
    fn ranges() {
        assert!(Model::Rgb.check([1.0, 0.0, 0.5]).is_ok());
        assert!(Model::Rgb.check([1.1, 0.0, 0.5]).is_err());
        assert!(Model::Hsv.check([720.0, 1.0, 1.0]).is_ok());
        assert!(Model::Hsv.check([0.0, -0.1, 1.0]).is_err());
        assert!(Model::Lab.check([50.0, -200.0, 300.0]).is_ok());
        assert!(Model::Lab.check([f64::NAN, 0.0, 0.0]).is_err());
        assert!(Model::Yiq.check([0.0, f64::INFINITY, 0.0]).is_err());
    }
}
