//! Complementary colors, the lecture's two ways: white minus the color in
//! the cube models (`1 − c` in RGB and CMY), and the hue turned half a turn
//! in the polar ones (HSV, HLS, and OKLCH), the other coordinates kept.
//!
//! The two disagree for every color that is not fully saturated: RGB's
//! complement of `rgb(0.8, 0.6, 0.4)` is `rgb(0.2, 0.4, 0.6)`, HSV's is
//! `hsv(210, 0.5, 0.8)` = `rgb(0.4, 0.6, 0.8)`. White minus a color keeps
//! the sum of the two white; the hue turned keeps the color's value and
//! saturation.
//!
//! ```
//! use lumina::color::{complement, Model};
//! assert_eq!(complement([0.8, 0.6, 0.4], Model::Rgb), Ok([0.19999999999999996, 0.4, 0.6]));
//! let hsv = Model::Hsv.from_rgb(lumina::color::Rgb::new(0.8, 0.6, 0.4));
//! let turned = complement(hsv, Model::Hsv).unwrap();
//! let rgb = Model::Hsv.to_rgb(turned);
//! assert!((rgb.r - 0.4).abs() < 1e-12 && (rgb.g - 0.6).abs() < 1e-12 && (rgb.b - 0.8).abs() < 1e-12);
//! ```

use super::{Model, wrap_degrees};

/// The models [`complement`] takes.
pub const COMPLEMENT_MODELS: [Model; 5] = [Model::Rgb, Model::Cmy, Model::Hsv, Model::Hls, Model::Oklch];

/// [`complement`] was asked for a model without one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0} has no complement: complements are taken in rgb, cmy (1 - c), hsv, hls or oklch (hue + 180)")]
pub struct NoComplement(pub Model);

/// The complement of the color with coordinates `c` in `model`, in the same
/// model: `1 − c` for RGB and CMY; the hue plus 180° (wrapped into
/// `0..360`) for HSV, HLS and OKLCH. An achromatic color's hue is
/// powerless, so in a polar model it is its own complement (coordinates
/// unchanged). Every other model is an error.
pub fn complement(c: [f64; 3], model: Model) -> Result<[f64; 3], NoComplement> {
    match model {
        Model::Rgb | Model::Cmy => Ok(c.map(|x| 1.0 - x)),
        Model::Hsv | Model::Hls | Model::Oklch => {
            if model.hue_is_powerless(c) {
                return Ok(c);
            }
            let h = model.hue_index().expect("a polar model");
            let mut out = c;
            out[h] = wrap_degrees(c[h] + 180.0);
            Ok(out)
        }
        other => Err(NoComplement(other)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;

    #[test]
    fn cube_models_subtract_from_white() {
        assert_eq!(complement([1.0, 0.0, 0.25], Model::Rgb), Ok([0.0, 1.0, 0.75]));
        assert_eq!(complement([0.0, 0.5, 1.0], Model::Cmy), Ok([1.0, 0.5, 0.0]));
    }

    #[test]
    fn polar_models_turn_the_hue() {
        assert_eq!(complement([30.0, 0.5, 0.8], Model::Hsv), Ok([210.0, 0.5, 0.8]));
        assert_eq!(complement([270.0, 0.4, 0.6], Model::Hls), Ok([90.0, 0.4, 0.6]));
        assert_eq!(complement([0.7, 0.1, 350.0], Model::Oklch), Ok([0.7, 0.1, 170.0]));
        // Greys have no hue to turn.
        assert_eq!(complement([120.0, 0.0, 0.5], Model::Hsv), Ok([120.0, 0.0, 0.5]));
        assert_eq!(complement([120.0, 1.0, 0.5], Model::Hls), Ok([120.0, 1.0, 0.5]));
    }

    #[test]
    fn the_two_ways_disagree_unless_fully_saturated() {
        let c = Rgb::new(0.8, 0.6, 0.4);
        let rgb = complement(c.to_array(), Model::Rgb).unwrap();
        let hsv = Model::Hsv.to_rgb(complement(Model::Hsv.from_rgb(c), Model::Hsv).unwrap()).to_array();
        for (got, want) in rgb.iter().zip([0.2, 0.4, 0.6]) {
            assert!((got - want).abs() < 1e-12, "{rgb:?}");
        }
        for (got, want) in hsv.iter().zip([0.4, 0.6, 0.8]) {
            assert!((got - want).abs() < 1e-12, "{hsv:?}");
        }
        // Fully saturated red: both give cyan.
        let red = Rgb::new(1.0, 0.0, 0.0);
        let by_hue = Model::Hsv.to_rgb(complement(Model::Hsv.from_rgb(red), Model::Hsv).unwrap());
        assert_eq!(by_hue.to_array(), complement(red.to_array(), Model::Rgb).unwrap());
    }

    #[test]
    fn other_models_have_none() {
        for m in [Model::Yiq, Model::Linear, Model::Xyz, Model::Lab, Model::Oklab] {
            let e = complement([0.5; 3], m).unwrap_err();
            assert!(e.to_string().starts_with(&format!("{m} has no complement")), "{e}");
        }
    }
}
