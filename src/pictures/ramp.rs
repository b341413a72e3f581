//! Color ramps: the same two colors interpolated in every model, one strip
//! per model (and per hue method for the polar ones), so that the path
//! between the colors can be seen to depend on the model.

use super::canvas::{Canvas, WHITE, text_width};
use crate::color::{HueMethod, Model, Rgb, mix};

/// The models a ramp shows, in order.
pub const MODELS: [Model; 9] =
    [Model::Rgb, Model::Cmy, Model::Yiq, Model::Hsv, Model::Hls, Model::Linear, Model::Lab, Model::Oklab, Model::Oklch];

const STRIP_H: i64 = 28;
const GAP: i64 = 6;

/// One strip of the ramp.
#[derive(Clone, Debug, PartialEq)]
pub struct Strip {
    /// The model the colors are interpolated in.
    pub model: Model,
    /// The hue method of a polar model's strip; `None` for the others.
    pub hue: Option<HueMethod>,
    /// The displayed colors, left to right (clamped into the cube: a screen
    /// cannot show more).
    pub pixels: Vec<[u8; 3]>,
    /// Whether any color of the strip lay outside the RGB cube.
    pub clamped: bool,
}

impl Strip {
    /// A caption: the model's name, then the hue method if any, then `*` if
    /// the strip was clamped (e.g. `hsv longer*`).
    pub fn label(&self) -> String {
        let mut s = match self.hue {
            Some(h) => format!("{} {}", self.model, h),
            None => self.model.to_string(),
        };
        if self.clamped {
            s.push('*');
        }
        s
    }
}

/// The strips from `a` to `b`, `width` pixels each: pixel x shows
/// t = x / (width − 1). Polar models get one strip per method of `hues`.
pub fn strips(a: Rgb, b: Rgb, width: u32, hues: &[HueMethod]) -> Vec<Strip> {
    let mut out = Vec::new();
    for model in MODELS {
        let methods: Vec<Option<HueMethod>> =
            if model.hue_index().is_some() { hues.iter().copied().map(Some).collect() } else { vec![None] };
        for hue in methods {
            let mut clamped = false;
            let pixels = (0..width)
                .map(|x| {
                    let t = if width > 1 { f64::from(x) / f64::from(width - 1) } else { 0.0 };
                    let rgb = model.to_rgb(mix(a, b, t, model, hue.unwrap_or_default()));
                    clamped |= !rgb.in_gamut(1e-9);
                    rgb.clamped().to_array().map(|c| (c * 255.0).round() as u8)
                })
                .collect();
            out.push(Strip { model, hue, pixels, clamped });
        }
    }
    out
}

/// The strips drawn one under the other, each labelled on its left; a `*`
/// marks strips that left the RGB cube (and were clamped for display).
pub fn draw(strips: &[Strip], title: &str) -> Canvas {
    let width = strips.first().map_or(0, |s| s.pixels.len()) as i64;
    let height = 28 + strips.len() as i64 * (STRIP_H + GAP) + 20;
    let label_w = 24 + strips.iter().map(|s| text_width(&s.label(), 2)).max().unwrap_or(0);
    let mut c = Canvas::new((label_w + width + 12) as u32, height as u32, [24, 24, 28]);
    c.text(8, 8, title, 1, WHITE);
    for (k, s) in strips.iter().enumerate() {
        let y = 28 + k as i64 * (STRIP_H + GAP);
        c.text(8, y + (STRIP_H - 16) / 2, &s.label(), 2, WHITE);
        for (x, p) in s.pixels.iter().enumerate() {
            c.fill_rect(label_w + x as i64, y, 1, STRIP_H, *p);
        }
    }
    if strips.iter().any(|s| s.clamped) {
        c.text(8, height - 14, "* left the RGB cube: clamped for display", 1, WHITE);
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_are_the_colors_and_midpoints_differ() {
        let (red, green) = (Rgb::new(1.0, 0.0, 0.0), Rgb::new(0.0, 1.0, 0.0));
        let s = strips(red, green, 101, &HueMethod::ALL);
        assert_eq!(s.len(), 6 + 3 * 4);
        for strip in &s {
            assert_eq!(strip.pixels[0], [255, 0, 0], "{}", strip.label());
            assert_eq!(strip.pixels[100], [0, 255, 0], "{}", strip.label());
        }
        let rgb = &s[0];
        let hsv = s.iter().find(|s| s.model == Model::Hsv && s.hue == Some(HueMethod::Shorter)).unwrap();
        assert_eq!(rgb.pixels[50], [128, 128, 0]);
        assert_eq!(hsv.pixels[50], [255, 255, 0]);
    }
}
