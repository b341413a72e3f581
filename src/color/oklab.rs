//! OKLab and OKLCH (Björn Ottosson, 2020): a perceptual space built on
//! CIE XYZ through an LMS cone response and a cube root.

use super::Xyz;
use super::hue::wrap_degrees;
use super::matrix::{Mat3, inverse, mul};
use std::sync::LazyLock;

/// Lightness L (0..1) and the opponent axes a (green–red), b (blue–yellow).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oklab {
    /// Lightness: 0 for black, 1 for white.
    pub l: f64,
    /// Green (negative) to red (positive).
    pub a: f64,
    /// Blue (negative) to yellow (positive).
    pub b: f64,
}

/// OKLab in polar form: lightness, chroma C = |(a, b)|, hue in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oklch {
    /// Lightness, as [`Oklab::l`].
    pub l: f64,
    /// Chroma, `hypot(a, b)` ≥ 0; 0 for greys.
    pub c: f64,
    /// Hue in degrees, the angle of (a, b) from the +a axis: `0..360` when
    /// converted from [`Oklab`]; any value converts back.
    pub h: f64,
}

/// The matrices of CSS Color 4 (§9.2, "Converting OKLab colors"): XYZ (D65)
/// to the LMS cone response, and the cube-rooted response to OKLab. They are
/// Ottosson's, recomputed at full double precision; the inverses are
/// computed from them exactly rather than taken rounded.
#[rustfmt::skip]
const LMS_FROM_XYZ: Mat3 = [
    [0.819022437996703,   0.3619062600528904, -0.1288737815209879],
    [0.03298365393238847, 0.9292868615863434,  0.03614466635064236],
    [0.04817718935962421, 0.2642395317527308,  0.6335478284694309],
];
#[rustfmt::skip]
const LAB_FROM_LMS: Mat3 = [
    [0.21045426830931396,   0.7936177747023053,  -0.0040720430116192585],
    [1.9779985324311686,   -2.42859224204858,     0.450593709617411],
    [0.025904042465547734,  0.7827717124575297,  -0.8086757549230774],
];
static XYZ_FROM_LMS: LazyLock<Mat3> = LazyLock::new(|| inverse(&LMS_FROM_XYZ));
static LMS_FROM_LAB: LazyLock<Mat3> = LazyLock::new(|| inverse(&LAB_FROM_LMS));

impl From<Xyz> for Oklab {
    fn from(c: Xyz) -> Self {
        let lms = mul(&LMS_FROM_XYZ, [c.x, c.y, c.z]).map(f64::cbrt);
        let [l, a, b] = mul(&LAB_FROM_LMS, lms);
        Oklab { l, a, b }
    }
}

impl From<Oklab> for Xyz {
    fn from(c: Oklab) -> Self {
        let lms = mul(&LMS_FROM_LAB, [c.l, c.a, c.b]).map(|x| x * x * x);
        let [x, y, z] = mul(&XYZ_FROM_LMS, lms);
        Xyz { x, y, z }
    }
}

impl From<Oklab> for Oklch {
    fn from(c: Oklab) -> Self {
        Oklch { l: c.l, c: c.a.hypot(c.b), h: wrap_degrees(c.b.atan2(c.a).to_degrees()) }
    }
}

impl From<Oklch> for Oklab {
    fn from(c: Oklch) -> Self {
        let (sin, cos) = c.h.to_radians().sin_cos();
        Oklab { l: c.l, a: c.c * cos, b: c.c * sin }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::{LinearRgb, Rgb};

    #[test]
    fn white_is_l1_without_chroma() {
        let w = Oklab::from(Xyz::from(LinearRgb::from(Rgb::WHITE)));
        assert!((w.l - 1.0).abs() < 1e-6 && w.a.abs() < 1e-6 && w.b.abs() < 1e-6, "{w:?}");
    }
}
