//! An 8-bit RGB canvas for the explanatory pictures: rectangles, lines,
//! images and text (the public-domain 8×8 bitmap font of the `font8x8`
//! crate, scaled by whole pixels).

use crate::framebuffer::Image;
use font8x8::{BASIC_FONTS, UnicodeFonts};

/// An 8-bit color `[r, g, b]`, already encoded, as the image stores it.
pub type Rgb8 = [u8; 3];

/// Every channel 255.
pub const WHITE: Rgb8 = [255, 255, 255];
/// Every channel 0.
pub const BLACK: Rgb8 = [0, 0, 0];
/// Every channel 128.
pub const GREY: Rgb8 = [128, 128, 128];

/// An RGB image being drawn on; everything outside it is clipped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Canvas {
    /// Pixels per row.
    pub width: u32,
    /// Rows of pixels.
    pub height: u32,
    /// `width × height × 3` bytes: R, G, B per pixel, rows top to bottom.
    pub rgb: Vec<u8>,
}

impl Canvas {
    /// A `width × height` canvas filled with `fill`.
    pub fn new(width: u32, height: u32, fill: Rgb8) -> Canvas {
        let rgb = fill.iter().copied().cycle().take(width as usize * height as usize * 3).collect();
        Canvas { width, height, rgb }
    }

    /// The canvas as an [`Image`], without copying.
    pub fn into_image(self) -> Image {
        Image { width: self.width, height: self.height, rgb: self.rgb }
    }

    /// The color of pixel (x, y); panics outside the canvas.
    pub fn pixel(&self, x: u32, y: u32) -> Rgb8 {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Paints pixel (x, y) `c`; does nothing outside the canvas.
    pub fn set(&mut self, x: i64, y: i64, c: Rgb8) {
        if x >= 0 && y >= 0 && x < i64::from(self.width) && y < i64::from(self.height) {
            let i = (y as usize * self.width as usize + x as usize) * 3;
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    /// Fills the `w × h` rectangle whose top-left pixel is (x, y), clipped to
    /// the canvas.
    pub fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, c: Rgb8) {
        for yy in y..y + h {
            for xx in x..x + w {
                self.set(xx, yy, c);
            }
        }
    }

    /// A one-pixel outline just inside the rectangle.
    pub fn outline(&mut self, x: i64, y: i64, w: i64, h: i64, c: Rgb8) {
        self.fill_rect(x, y, w, 1, c);
        self.fill_rect(x, y + h - 1, w, 1, c);
        self.fill_rect(x, y, 1, h, c);
        self.fill_rect(x + w - 1, y, 1, h, c);
    }

    /// Copies `img` with its top-left corner at (x, y).
    pub fn blit(&mut self, img: &Image, x: i64, y: i64) {
        for yy in 0..img.height {
            for xx in 0..img.width {
                let i = (yy as usize * img.width as usize + xx as usize) * 3;
                self.set(x + i64::from(xx), y + i64::from(yy), [img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]]);
            }
        }
    }

    /// A line `width` pixels thick between two points (DDA; the pictures need
    /// no anti-aliasing).
    pub fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), width: i64, c: Rgb8) {
        let steps = (x1 - x0).abs().max((y1 - y0).abs()).ceil().max(1.0) as i64;
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let (x, y) = (x0 + (x1 - x0) * t, y0 + (y1 - y0) * t);
            self.fill_rect(x.round() as i64 - width / 2, y.round() as i64 - width / 2, width, width, c);
        }
    }

    /// Text in the 8×8 font at `scale` pixels per font pixel; returns the
    /// width drawn. Characters the font lacks are drawn as '?'.
    pub fn text(&mut self, x: i64, y: i64, s: &str, scale: i64, c: Rgb8) -> i64 {
        let mut cx = x;
        for ch in s.chars() {
            let glyph = BASIC_FONTS.get(ch).or_else(|| BASIC_FONTS.get('?')).unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits & (1 << col) != 0 {
                        self.fill_rect(cx + col * scale, y + row as i64 * scale, scale, scale, c);
                    }
                }
            }
            cx += 8 * scale;
        }
        cx - x
    }
}

/// The width of `s` in the 8×8 font at `scale`.
pub fn text_width(s: &str, scale: i64) -> i64 {
    s.chars().count() as i64 * 8 * scale
}

/// Nearest-neighbour magnification of the region `(x, y, w, h)` of `img`
/// to `out_w × out_h`.
pub fn magnify(img: &Image, (x, y, w, h): (u32, u32, u32, u32), out_w: u32, out_h: u32) -> Image {
    let mut rgb = Vec::with_capacity(out_w as usize * out_h as usize * 3);
    for oy in 0..out_h {
        for ox in 0..out_w {
            let sx = (x + ox * w / out_w).min(img.width - 1);
            let sy = (y + oy * h / out_h).min(img.height - 1);
            let i = (sy as usize * img.width as usize + sx as usize) * 3;
            rgb.extend_from_slice(&img.rgb[i..i + 3]);
        }
    }
    Image { width: out_w, height: out_h, rgb }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_draws_pixels_and_measures() {
        let mut c = Canvas::new(40, 10, BLACK);
        assert_eq!(c.text(0, 0, "Hi", 1, WHITE), 16);
        assert!(c.rgb.contains(&255));
        assert_eq!(text_width("abc", 2), 48);
    }

    #[test]
    fn magnify_repeats_pixels() {
        let img = Image { width: 2, height: 1, rgb: vec![10, 10, 10, 200, 200, 200] };
        let m = magnify(&img, (0, 0, 2, 1), 4, 2);
        assert_eq!(&m.rgb[..12], &[10, 10, 10, 10, 10, 10, 200, 200, 200, 200, 200, 200]);
    }
}
