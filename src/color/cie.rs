//! The CIE-based models: linear-light sRGB, XYZ (D65) and CIELAB (D65).
//!
//! These follow CSS Color 4: the plain `rgb` values are sRGB-encoded, so
//! they are decoded with the sRGB transfer curve first (sign-preserving,
//! so that out-of-gamut values map continuously).

use super::Rgb;
use super::matrix::{Mat3, inverse, mul};
use std::sync::LazyLock;

/// The sRGB electro-optical transfer function: encoded value → linear light.
#[must_use]
pub fn srgb_decode(c: f64) -> f64 {
    let a = c.abs();
    if a <= 0.04045 { c / 12.92 } else { c.signum() * ((a + 0.055) / 1.055).powf(2.4) }
}

/// The inverse of [`srgb_decode`]: linear light → encoded value.
#[must_use]
pub fn srgb_encode(c: f64) -> f64 {
    let a = c.abs();
    if a <= 0.0031308 { c * 12.92 } else { c.signum() * (1.055 * a.powf(1.0 / 2.4) - 0.055) }
}

/// Linear-light sRGB (CSS `srgb-linear`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearRgb {
    /// Red, linear light; 0..1 inside the gamut.
    pub r: f64,
    /// Green, linear light; 0..1 inside the gamut.
    pub g: f64,
    /// Blue, linear light; 0..1 inside the gamut.
    pub b: f64,
}

impl From<Rgb> for LinearRgb {
    fn from(c: Rgb) -> Self {
        let [r, g, b] = c.to_array().map(srgb_decode);
        LinearRgb { r, g, b }
    }
}

impl From<LinearRgb> for Rgb {
    fn from(c: LinearRgb) -> Self {
        Rgb::from_array([c.r, c.g, c.b].map(srgb_encode))
    }
}

/// CIE 1931 XYZ relative to the D65 white (CSS `xyz-d65`), Y = 1 for white.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Xyz {
    /// X tristimulus value (0.9505 for white).
    pub x: f64,
    /// Luminance: 0 for black, 1 for white.
    pub y: f64,
    /// Z tristimulus value (1.0891 for white).
    pub z: f64,
}

/// Linear sRGB → XYZ, the rational form of CSS Color 4 (from the sRGB
/// primaries and the D65 chromaticity (0.3127, 0.3290)).
#[rustfmt::skip]
const XYZ_FROM_LINEAR: Mat3 = [
    [506752.0 / 1228815.0,  87881.0 / 245763.0,   12673.0 /   70218.0],
    [ 87098.0 /  409605.0, 175762.0 / 245763.0,   12673.0 /  175545.0],
    [  7918.0 /  409605.0,  87881.0 / 737289.0, 1001167.0 / 1053270.0],
];
static LINEAR_FROM_XYZ: LazyLock<Mat3> = LazyLock::new(|| inverse(&XYZ_FROM_LINEAR));

impl From<LinearRgb> for Xyz {
    fn from(c: LinearRgb) -> Self {
        let [x, y, z] = mul(&XYZ_FROM_LINEAR, [c.r, c.g, c.b]);
        Xyz { x, y, z }
    }
}

impl From<Xyz> for LinearRgb {
    fn from(c: Xyz) -> Self {
        let [r, g, b] = mul(&LINEAR_FROM_XYZ, [c.x, c.y, c.z]);
        LinearRgb { r, g, b }
    }
}

/// CIELAB relative to the D65 white (CSS `lab-d65`): L 0..100, a and b
/// unbounded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lab {
    /// Lightness: 0 for black, 100 for white.
    pub l: f64,
    /// Green (negative) to red (positive).
    pub a: f64,
    /// Blue (negative) to yellow (positive).
    pub b: f64,
}

/// The D65 white point in XYZ, from its chromaticity.
const D65: [f64; 3] = [0.3127 / 0.3290, 1.0, (1.0 - 0.3127 - 0.3290) / 0.3290];
/// CIE's ε = (6/29)³ and κ = (29/3)³, as exact rationals.
const EPSILON: f64 = 216.0 / 24389.0;
const KAPPA: f64 = 24389.0 / 27.0;

impl From<Xyz> for Lab {
    fn from(c: Xyz) -> Self {
        let f = |t: f64| {
            if t > EPSILON { t.cbrt() } else { (KAPPA * t + 16.0) / 116.0 }
        };
        let [fx, fy, fz] = [c.x / D65[0], c.y / D65[1], c.z / D65[2]].map(f);
        Lab { l: 116.0 * fy - 16.0, a: 500.0 * (fx - fy), b: 200.0 * (fy - fz) }
    }
}

impl From<Lab> for Xyz {
    fn from(c: Lab) -> Self {
        let fy = (c.l + 16.0) / 116.0;
        let fx = c.a / 500.0 + fy;
        let fz = fy - c.b / 200.0;
        let inv = |f: f64| {
            let f3 = f * f * f;
            if f3 > EPSILON { f3 } else { (116.0 * f - 16.0) / KAPPA }
        };
        let y = if c.l > KAPPA * EPSILON { fy * fy * fy } else { c.l / KAPPA };
        Xyz { x: inv(fx) * D65[0], y: y * D65[1], z: inv(fz) * D65[2] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transfer_curve_round_trips_and_is_continuous() {
        // Not at the breakpoint 0.04045 itself: the standard's two branches
        // miss each other there by ~1e-7, so values within that sliver do
        // not round-trip (CSS and coloraide share the same curve).
        for c in [-0.5, 0.0, 0.01, 0.04, 0.05, 0.2, 0.5, 1.0, 1.5] {
            assert!((srgb_encode(srgb_decode(c)) - c).abs() < 1e-12);
        }
        assert!((srgb_decode(0.5) - 0.214_041_140_482_232_55).abs() < 1e-15);
    }

    #[test]
    fn white_is_d65_and_l_100() {
        let xyz = Xyz::from(LinearRgb::from(Rgb::WHITE));
        for (got, want) in [xyz.x, xyz.y, xyz.z].into_iter().zip(D65) {
            assert!((got - want).abs() < 1e-12, "{xyz:?}");
        }
        let lab = Lab::from(xyz);
        assert!((lab.l - 100.0).abs() < 1e-12 && lab.a.abs() < 1e-12 && lab.b.abs() < 1e-12);
    }
}
