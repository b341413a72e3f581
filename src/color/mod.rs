//! Color models and interpolation *in* a model.
//!
//! Every model converts to and from [`Rgb`], the hub: the device's
//! sRGB-encoded values in 0..1 (what CSS calls `srgb`). The lecture's models
//! are exact algebra on those values:
//!
//! | model | type | components |
//! |---|---|---|
//! | RGB | [`Rgb`] | r, g, b in 0..1 |
//! | CMY | [`Cmy`] | `[C M Y] = [1 1 1] - [R G B]` |
//! | YIQ | [`Yiq`] | FCC NTSC matrix, as CPython's `colorsys` |
//! | HSV | [`Hsv`] | hexcone: H in degrees 0..360, S and V in 0..1 |
//! | HLS | [`Hls`] | double hexcone: H, L, S; pure colors at L = 0.5, S = 1 |
//!
//! Beyond the lecture, the CIE-based models first decode the sRGB transfer
//! curve: [`LinearRgb`], [`Xyz`] (D65), [`Lab`] (CIELAB, D65 white),
//! [`Oklab`] and [`Oklch`].
//!
//! [`complement`] takes a color's complement both ways the lecture gives:
//! `1 − c` in RGB, the hue turned by 180° in HSV and HLS.
//!
//! Conversions never clamp. A color outside the RGB cube is returned as
//! computed; [`Rgb::in_gamut`] and [`Rgb::clamped`] make clamping an explicit
//! choice of the caller.
//!
//! ```
//! use lumina::color::{mix, HueMethod, Model, Rgb};
//! let red = Rgb::new(1.0, 0.0, 0.0);
//! let green = Rgb::new(0.0, 1.0, 0.0);
//! // In RGB the midpoint is a dark olive...
//! let olive = mix(red, green, 0.5, Model::Rgb, HueMethod::Shorter);
//! assert_eq!(olive, [0.5, 0.5, 0.0]);
//! // ...which is (60, 1, 0.5) in HSV. Interpolated *in* HSV it is yellow.
//! let yellow = mix(red, green, 0.5, Model::Hsv, HueMethod::Shorter);
//! assert_eq!(yellow, [60.0, 1.0, 1.0]);
//! ```

mod cie;
mod cmy;
mod complement;
mod hls;
mod hsv;
mod hue;
mod literal;
mod matrix;
mod mix;
mod model;
mod oklab;
mod rgb;
pub mod spectrum;
mod yiq;

pub use cie::{Lab, LinearRgb, Xyz, srgb_decode, srgb_encode};
pub use cmy::Cmy;
pub use complement::{COMPLEMENT_MODELS, NoComplement, complement};
pub use hls::Hls;
pub use hsv::Hsv;
pub use hue::{HueMethod, wrap_degrees};
pub use literal::{ColorLiteral, LiteralError, parse_components, parse_literal};
pub use mix::mix;
pub use model::{Model, RangeError};
pub use oklab::{Oklab, Oklch};
pub use rgb::Rgb;
pub use yiq::Yiq;
