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
    /// What each sample shows besides its color, where the frame was asked
    /// for it ([`Framebuffer::with_aux`]).
    pub aux: Option<Aux>,
}

/// What each sample shows besides its color: the extra outputs, written by
/// the rasterizers with the color, of the fragment that won the sample,
/// in 20 bytes a sample (one id for the object and the triangle: the
/// planes are written for every sample of a frame that asks for any
/// output). [`PixelAux`] holds them per pixel, the id split.
#[derive(Clone, Debug, PartialEq)]
pub struct Aux {
    /// The eye-space distance along the view axis, in scene units, of the
    /// surface at the sample's centre ([`crate::pipeline::shader::Rays`]);
    /// infinity for the background.
    pub depth: Samples<f32>,
    /// The shading normal, world space: the interpolated vertex normal
    /// (flat: the face normal), renormalized, negated on the back of a
    /// two-sided surface, as the lighting used it; zero for the
    /// background.
    pub normal: Samples<[f32; 3]>,
    /// The triangle's index among all the frame's triangles (each object's
    /// in its mesh's order, polygons fanned, the objects in scene order)
    /// plus one; 0 for the background. [`Aux::ids_at`] splits it.
    pub id: Samples<u32>,
    /// Each object's first triangle in that count.
    pub first_triangles: Vec<u32>,
}

/// [`Aux`]'s depth, normal and id for a sample no triangle covers.
pub const AUX_BACKGROUND: (f32, [f32; 3], u32) = (f32::INFINITY, [0.0; 3], 0);

impl Aux {
    /// The planes of `n` samples, every one the background, for objects
    /// whose first triangles (in the frame's count) are `first_triangles`.
    fn new(n: usize, first_triangles: Vec<u32>) -> Result<Aux, ()> {
        fn plane<T: Copy>(n: usize, v: T) -> Result<Samples<T>, ()> {
            let mut p = Samples::new(64);
            p.try_reserve_exact(n).map_err(|_| ())?;
            p.resize(n, v);
            Ok(p)
        }
        let (d, n_, i) = AUX_BACKGROUND;
        Ok(Aux { depth: plane(n, d)?, normal: plane(n, n_)?, id: plane(n, i)?, first_triangles })
    }

    fn clear(&mut self) {
        let (d, n, i) = AUX_BACKGROUND;
        self.depth.fill(d);
        self.normal.fill(n);
        self.id.fill(i);
    }

    /// Sample `i`'s object index plus one and its triangle's index in the
    /// object's mesh plus one; both 0 for the background.
    #[inline]
    pub fn ids_at(&self, i: usize) -> [u32; 2] {
        split_id(&self.first_triangles, self.id[i])
    }
}

/// An [`Aux::id`] split into the object's index plus one and the
/// triangle's in its mesh plus one.
#[inline]
fn split_id(first_triangles: &[u32], id: u32) -> [u32; 2] {
    if id == 0 {
        return [0, 0];
    }
    let t = id - 1;
    // The last object that starts at or before t (objects without
    // triangles start where the next one does, and are passed over).
    let object = first_triangles.partition_point(|&f| f <= t) - 1;
    [object as u32 + 1, t - first_triangles[object] + 1]
}

/// Bytes per sample of [`Aux`].
pub const AUX_BYTES_PER_SAMPLE: u64 = 20;

/// The extra outputs per pixel: of the pixel's sample nearest its centre
/// (the top-left of the middle four with an even number of samples per
/// axis), never blended, so that an id never mixes two objects; and the
/// share of its samples some triangle covers.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelAux {
    /// Pixels per row.
    pub width: u32,
    /// Rows of pixels.
    pub height: u32,
    /// As [`Aux::depth`], per pixel, row-major.
    pub depth: Vec<f32>,
    /// As [`Aux::normal`].
    pub normal: Vec<[f32; 3]>,
    /// The object's index in the scene plus one; 0 for the background.
    pub object: Vec<u32>,
    /// The triangle's index in its object's mesh (polygons fanned, in file
    /// order) plus one; 0 for the background.
    pub triangle: Vec<u32>,
    /// Covered samples over all samples: k / N² with samples = N.
    pub alpha: Vec<f32>,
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
        Ok(Framebuffer { width, height, color, depth, aux: None })
    }

    /// [`Framebuffer::new`] with the [`Aux`] planes, which the rasterizers
    /// then fill too, for objects of `triangles` triangles each.
    pub fn with_aux(width: u32, height: u32, background: Color, triangles: &[usize]) -> Result<Framebuffer, String> {
        let mut first = Vec::with_capacity(triangles.len());
        let mut total = 0u64;
        for &n in triangles {
            first.push(total as u32);
            total += n as u64;
        }
        if total >= u64::from(u32::MAX) {
            return Err(format!("{total} triangles are more than the triangle ids' 32 bits can count"));
        }
        let mut fb = Framebuffer::new(width, height, background)?;
        let n = width as usize * height as usize;
        fb.aux = Some(
            Aux::new(n, first)
                .map_err(|_| format!("cannot allocate the extra outputs of a {width}×{height} framebuffer"))?,
        );
        Ok(fb)
    }

    /// Every sample back to `background` and the far plane (and the
    /// [`Aux`] planes to [`AUX_BACKGROUND`]).
    pub fn clear(&mut self, background: Color) {
        self.color.fill(background);
        self.depth.fill(1.0);
        if let Some(aux) = &mut self.aux {
            aux.clear();
        }
    }

    /// The extra outputs per pixel ([`PixelAux`]), if the framebuffer has
    /// its [`Aux`] planes.
    pub fn resolve_aux(&self, samples: u32) -> Option<PixelAux> {
        let aux = self.aux.as_ref()?;
        let (w, h, s) = (self.width / samples, self.height / samples, samples as usize);
        let middle = (s - 1) / 2;
        let row = self.width as usize;
        let n = w as usize * h as usize;
        let mut out = PixelAux {
            width: w,
            height: h,
            depth: vec![0.0; n],
            normal: vec![[0.0; 3]; n],
            object: vec![0; n],
            triangle: vec![0; n],
            alpha: vec![0.0; n],
        };
        // Rows in parallel, each pixel from its middle sample.
        let wide = w as usize;
        let planes = out.depth.par_chunks_mut(wide).zip(out.normal.par_chunks_mut(wide));
        let ids = out.object.par_chunks_mut(wide).zip(out.triangle.par_chunks_mut(wide));
        planes.zip(ids).zip(out.alpha.par_chunks_mut(wide)).enumerate().for_each(
            |(y, (((depth, normal), (object, triangle)), alpha))| {
                for x in 0..wide {
                    let at = (y * s + middle) * row + x * s + middle;
                    (depth[x], normal[x]) = (aux.depth[at], aux.normal[at]);
                    [object[x], triangle[x]] = aux.ids_at(at);
                    let mut covered = 0;
                    for sy in 0..s {
                        let first = (y * s + sy) * row + x * s;
                        covered += aux.id[first..first + s].iter().filter(|&&i| i != 0).count();
                    }
                    alpha[x] = covered as f32 / (s * s) as f32;
                }
            },
        );
        Some(out)
    }

    /// The linear color per pixel, the box filter of its samples, neither
    /// clamped nor encoded (for the float formats); with `straight`, of
    /// the covered samples only (an image with alpha: the background does
    /// not bleed into its edges), black where none is.
    pub fn resolve_linear(&self, samples: u32, straight: bool) -> Vec<[f32; 3]> {
        let (w, h, s) = (self.width / samples, self.height / samples, samples as usize);
        let row = self.width as usize;
        let covered = |i: usize| !straight || self.aux.as_ref().is_none_or(|a| a.id[i] != 0);
        let mut out = Vec::with_capacity(w as usize * h as usize);
        for y in 0..h as usize {
            for x in 0..w as usize {
                let (mut sum, mut k) = ([0.0f64; 3], 0usize);
                for sy in 0..s {
                    for sx in 0..s {
                        let i = (y * s + sy) * row + x * s + sx;
                        if covered(i) {
                            let c = self.color[i];
                            sum = [sum[0] + f64::from(c.r), sum[1] + f64::from(c.g), sum[2] + f64::from(c.b)];
                            k += 1;
                        }
                    }
                }
                let scale = if k == 0 { 0.0 } else { 1.0 / k as f64 };
                out.push(sum.map(|v| (v * scale) as f32));
            }
        }
        out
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

    /// Frame-wide triangle ids split into objects and triangles, past
    /// objects without triangles.
    #[test]
    fn ids_split_into_objects_and_triangles() {
        let fb = Framebuffer::with_aux(1, 1, Color::BLACK, &[3, 0, 2, 0, 0, 4]).unwrap();
        let first = &fb.aux.as_ref().unwrap().first_triangles;
        assert_eq!(first, &[0, 3, 3, 5, 5, 5]);
        let want = [[0, 0], [1, 1], [1, 2], [1, 3], [3, 1], [3, 2], [6, 1], [6, 2], [6, 3], [6, 4]];
        for (id, want) in want.into_iter().enumerate() {
            assert_eq!(split_id(first, id as u32), want, "id {id}");
        }
        assert!(Framebuffer::with_aux(1, 1, Color::BLACK, &[u32::MAX as usize]).is_err());
    }
}
