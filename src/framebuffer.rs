//! The framebuffer (linear color and depth per sample) and its resolve to
//! an 8-bit image: clamp, box filter, gamma, round to nearest.

mod encode;

pub use encode::{Encoder, quantize};

use crate::lighting::Color;
use crate::scene::Gamma;
use aligned_vec::{AVec, ConstAlign};
use rayon::prelude::*;

/// Bytes per sample: an f32 RGB color and an f32 depth.
pub const BYTES_PER_SAMPLE: u64 = 16;

/// A framebuffer plane: one value per sample, starting on a cache line, so
/// that where the row length is a multiple of 16 samples every row starts
/// on one too, and the fast path's tiles write whole lines with streaming
/// stores (a partial line must be read first: on the 1080p dragon the
/// partial lines at the tiles' ends cost ~1.5 ms a frame on two threads).
pub type Samples<T> = AVec<T, ConstAlign<64>>;

/// Color and depth per sample, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Framebuffer {
    /// Samples per row; for a frame, the image's width times `samples`.
    pub width: u32,
    /// Rows of samples; for a frame, the image's height times `samples`.
    pub height: u32,
    /// Linear color per sample, row-major, `width × height` of them; not
    /// clamped (the resolve clamps).
    pub color: Samples<Color>,
    /// Window depth, cleared to 1 (the far plane); a fragment is kept when
    /// its depth is less than what is stored.
    pub depth: Samples<f32>,
}

/// An 8-bit RGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Pixels per row.
    pub width: u32,
    /// Rows of pixels.
    pub height: u32,
    /// `width × height × 3` bytes: R, G, B per pixel, row-major, encoded as
    /// the scene's gamma says.
    pub rgb: Vec<u8>,
}

impl Framebuffer {
    /// A cleared framebuffer, or an error if its memory cannot be had.
    pub fn new(width: u32, height: u32, background: Color) -> Result<Framebuffer, String> {
        let n = width as usize * height as usize;
        let mut color = Samples::new(64);
        let mut depth = Samples::new(64);
        color
            .try_reserve_exact(n)
            .and_then(|_| depth.try_reserve_exact(n))
            .map_err(|_| format!("cannot allocate a {width}×{height} framebuffer"))?;
        color.resize(n, background);
        depth.resize(n, 1.0);
        Ok(Framebuffer { width, height, color, depth })
    }

    /// Every sample back to `background` and the far plane.
    pub fn clear(&mut self, background: Color) {
        self.color.fill(background);
        self.depth.fill(1.0);
    }

    /// The image: each pixel the average of its `samples × samples` clamped
    /// linear samples, encoded and rounded to 8 bits (`floor(255 v + 0.5)`).
    pub fn resolve(&self, samples: u32, gamma: Gamma) -> Image {
        resolve(&self.color, self.width, self.height, samples, gamma)
    }
}

/// [`Framebuffer::resolve`] of the colors `color` of a `width × height`
/// sample grid (row-major, row 0 at the top), wherever they were drawn.
pub fn resolve(color: &[Color], width: u32, height: u32, samples: u32, gamma: Gamma) -> Image {
    assert_eq!(color.len(), width as usize * height as usize, "a {width}×{height} grid");
    let (w, h, s) = (width / samples, height / samples, samples as usize);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    let scale = 1.0 / (s * s) as f64;
    let encoder = Encoder::new(gamma);
    // Rows in parallel: each pixel depends on its own samples only.
    rgb.par_chunks_mut(w as usize * 3).enumerate().for_each(|(y, out)| {
        for (x, pixel) in out.chunks_exact_mut(3).enumerate() {
            let mut sum = [0.0f64; 3];
            for sy in 0..s {
                let row = (y * s + sy) * width as usize;
                for sx in 0..s {
                    let c = color[row + x * s + sx].clamp01();
                    sum[0] += f64::from(c.r);
                    sum[1] += f64::from(c.g);
                    sum[2] += f64::from(c.b);
                }
            }
            for (p, v) in pixel.iter_mut().zip(sum) {
                *p = encoder.encode(v * scale);
            }
        }
    });
    Image { width: w, height: h, rgb }
}

/// One sample as a pixel of an image without supersampling: what
/// [`Framebuffer::resolve`] makes of it with `samples = 1`, byte for byte
/// (its sum of one clamped sample, times one, is the sample).
#[inline]
pub fn encode_sample(c: Color, encoder: &Encoder) -> [u8; 3] {
    let c = c.clamp01();
    [encoder.encode(f64::from(c.r)), encoder.encode(f64::from(c.g)), encoder.encode(f64::from(c.b))]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolve_averages_clamped_samples() {
        let mut fb = Framebuffer::new(2, 2, Color::BLACK).unwrap();
        fb.color =
            Samples::from_slice(64, &[Color::splat(2.0), Color::splat(0.0), Color::splat(0.5), Color::splat(0.5)]);
        let img = fb.resolve(2, Gamma::Linear);
        // (1 + 0 + 0.5 + 0.5) / 4 = 0.5 -> 128 (127.5 rounds up).
        assert_eq!(img.rgb, vec![128, 128, 128]);
    }
}
