//! Textures: images decoded to linear RGBA, their mipmap chains, and how
//! they are sampled (wrap modes and filters, GL's rules).
//!
//! A [`Texture`] is built once, when a scene loads: the file's 8-bit
//! texels decoded (sRGB to linear for color maps, before any filtering, as
//! GL's sRGB formats do), then the chain of levels down to 1×1, each texel
//! the mean of the 2×2 texels above it (the last row or column alone
//! where a side is odd: GL leaves the filter open, this is the box filter
//! most drivers use). Sampling reads the levels; it never allocates.
//!
//! PNG goes through the `png` crate and JPEG through `zune-jpeg`; both are
//! asked for the image's size first, and a texture over
//! [`MAX_TEXTURE_SIDE`] per side or [`MAX_TEXTURE_TEXELS`] in all is
//! refused before anything is allocated for it.

mod decode;
mod sample;

pub use decode::TextureError;
pub use sample::level_of_detail;

use std::sync::Arc;

/// The largest side of a texture, in texels (GL_MAX_TEXTURE_SIZE of
/// common hardware).
pub const MAX_TEXTURE_SIDE: u32 = 16384;
/// The most texels one texture may have (its first level): 64 Mi, 1 GiB
/// of linear RGBA f32 with the chain.
pub const MAX_TEXTURE_TEXELS: u64 = 1 << 26;

/// How texture coordinates outside 0..1 map into the texture
/// (GL_TEXTURE_WRAP_S/T).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// GL_REPEAT: the fractional part.
    #[default]
    Repeat,
    /// GL_CLAMP_TO_EDGE: the edge texels continue.
    Clamp,
    /// GL_MIRRORED_REPEAT: every other repeat mirrored.
    Mirror,
}

/// How a texture is filtered where it is sampled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Filter {
    /// GL_NEAREST: the texel the point falls in, on level 0.
    Nearest,
    /// GL_LINEAR: the four nearest texels of level 0, weighted.
    Bilinear,
    /// GL_LINEAR_MIPMAP_LINEAR: bilinear on the two levels around the level
    /// of detail, mixed by its fraction.
    #[default]
    Trilinear,
}

/// One level of a texture's mipmap chain: linear RGBA (straight alpha),
/// row by row from the top (the image's first row, v = 1 in GL's
/// convention; see [`Texture`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    /// Texels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width × height` texels.
    pub texels: Vec<[f32; 4]>,
}

/// A decoded texture and its mipmap chain.
///
/// Texture coordinates follow GL and glTF's reading of an image file:
/// (0, 0) is the first texel of the file's first row and (1, 1) the far
/// corner, v growing down the file. OBJ and PLY give v growing up; their
/// loaders flip it (v' = 1 − v) so that everything here has one rule.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Level 0 (the image) first, down to 1×1.
    pub levels: Vec<Level>,
}

/// A texture as a material uses it: the image and how it wraps.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureMap {
    /// The decoded texture, shared by every material that names the file.
    pub texture: Arc<Texture>,
    /// Wrap along u (S) and v (T).
    pub wrap: [Wrap; 2],
}

impl Texture {
    /// A texture from 8-bit RGBA texels, row by row from the top; `srgb`
    /// decodes the color channels from sRGB (alpha is linear always).
    pub fn from_rgba8(width: u32, height: u32, rgba: &[u8], srgb: bool) -> Result<Texture, TextureError> {
        decode::check_size(width, height)?;
        if rgba.len() as u64 != u64::from(width) * u64::from(height) * 4 {
            return Err(TextureError::new(format!("{} bytes do not hold {width}×{height} RGBA texels", rgba.len())));
        }
        let table = decode::table(srgb);
        let texels = rgba
            .chunks_exact(4)
            .map(|t| [table[t[0] as usize], table[t[1] as usize], table[t[2] as usize], f32::from(t[3]) / 255.0])
            .collect();
        Ok(Texture::from_level(Level { width, height, texels }))
    }

    /// Decodes a PNG or JPEG file's bytes (told apart by their signature).
    pub fn decode(bytes: &[u8], srgb: bool) -> Result<Texture, TextureError> {
        let (width, height, rgba) = decode::rgba8(bytes)?;
        Texture::from_rgba8(width, height, &rgba, srgb)
    }

    /// A texture whose first level is `level`, with its chain built.
    pub fn from_level(level: Level) -> Texture {
        let mut levels = vec![level];
        while let Some(next) = levels.last().and_then(half) {
            levels.push(next);
        }
        Texture { levels }
    }

    /// The first level's size.
    pub fn size(&self) -> (u32, u32) {
        (self.levels[0].width, self.levels[0].height)
    }
}

/// The next level down: each side halved (rounded down, at least 1), each
/// texel the mean of the 2×2 block above it; `None` below 1×1.
fn half(level: &Level) -> Option<Level> {
    if level.width == 1 && level.height == 1 {
        return None;
    }
    let (w, h) = ((level.width / 2).max(1), (level.height / 2).max(1));
    let at = |x: u32, y: u32| level.texels[(y.min(level.height - 1) * level.width + x.min(level.width - 1)) as usize];
    let mut texels = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let (x0, y0) = (2 * x, 2 * y);
            let (x1, y1) = (if level.width > 1 { x0 + 1 } else { x0 }, if level.height > 1 { y0 + 1 } else { y0 });
            let block = [at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1)];
            texels.push(std::array::from_fn(|c| block.iter().map(|t| t[c]).sum::<f32>() / 4.0));
        }
    }
    Some(Level { width: w, height: h, texels })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_down_to_one_texel_with_box_means() {
        let rgba: Vec<u8> = (0..4 * 2 * 4).map(|i| (i * 7 % 256) as u8).collect();
        let t = Texture::from_rgba8(4, 2, &rgba, false).unwrap();
        let sizes: Vec<_> = t.levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(4, 2), (2, 1), (1, 1)]);
        let l0 = &t.levels[0];
        let mean = |c: usize, xs: [usize; 4]| xs.iter().map(|&i| l0.texels[i][c]).sum::<f32>() / 4.0;
        for c in 0..4 {
            assert!((t.levels[1].texels[0][c] - mean(c, [0, 1, 4, 5])).abs() < 1e-6);
            assert!((t.levels[1].texels[1][c] - mean(c, [2, 3, 6, 7])).abs() < 1e-6);
        }
        let top = &t.levels[2].texels[0];
        for c in 0..4 {
            let all = l0.texels.iter().map(|t| t[c]).sum::<f32>() / 8.0;
            assert!((top[c] - all).abs() < 1e-6);
        }
    }

    #[test]
    fn srgb_decoded_once_alpha_linear() {
        let t = Texture::from_rgba8(1, 1, &[188, 188, 188, 128], true).unwrap();
        let [r, _, _, a] = t.levels[0].texels[0];
        // sRGB 188/255 is linear 0.5029 (IEC 61966-2-1).
        assert!((r - 0.502_886).abs() < 1e-5, "{r}");
        assert!((a - 128.0 / 255.0).abs() < 1e-7);
        let raw = Texture::from_rgba8(1, 1, &[188, 188, 188, 128], false).unwrap();
        assert!((raw.levels[0].texels[0][0] - 188.0 / 255.0).abs() < 1e-7);
    }

    #[test]
    fn sizes_refused_before_allocation() {
        assert!(Texture::from_rgba8(0, 4, &[], false).is_err());
        assert!(Texture::from_rgba8(MAX_TEXTURE_SIDE + 1, 1, &[], false).is_err());
        assert!(Texture::from_rgba8(2, 2, &[0; 15], false).is_err());
    }
}
