//! Image files to 8-bit RGBA, their size checked before their texels are
//! allocated; the 8-bit to linear tables.

use super::{MAX_TEXTURE_SIDE, MAX_TEXTURE_TEXELS};
use crate::color::srgb_decode;
use std::sync::OnceLock;

/// Why an image could not become a texture.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct TextureError(String);

impl TextureError {
    pub(crate) fn new(reason: impl Into<String>) -> TextureError {
        TextureError(reason.into())
    }
}

pub(super) fn check_size(width: u32, height: u32) -> Result<(), TextureError> {
    if width == 0 || height == 0 {
        return Err(TextureError::new(format!("a {width}×{height} image has no texels")));
    }
    if width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
        return Err(TextureError::new(format!(
            "a {width}×{height} image is over the largest texture side, {MAX_TEXTURE_SIDE}"
        )));
    }
    if u64::from(width) * u64::from(height) > MAX_TEXTURE_TEXELS {
        return Err(TextureError::new(format!(
            "a {width}×{height} image is over the most texels a texture may have, {MAX_TEXTURE_TEXELS}"
        )));
    }
    Ok(())
}

/// 8-bit values to linear floats: through sRGB's curve, or divided by 255.
pub(super) fn table(srgb: bool) -> &'static [f32; 256] {
    static SRGB: OnceLock<[f32; 256]> = OnceLock::new();
    static LINEAR: OnceLock<[f32; 256]> = OnceLock::new();
    if srgb {
        SRGB.get_or_init(|| std::array::from_fn(|i| srgb_decode(i as f64 / 255.0) as f32))
    } else {
        LINEAR.get_or_init(|| std::array::from_fn(|i| i as f32 / 255.0))
    }
}

/// A PNG or JPEG file's texels as 8-bit RGBA.
pub(super) fn rgba8(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), TextureError> {
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        png_rgba8(bytes)
    } else if bytes.starts_with(&[0xFF, 0xD8]) {
        jpeg_rgba8(bytes)
    } else {
        Err(TextureError::new("not a PNG or JPEG image (the textures lumina reads)"))
    }
}

fn png_rgba8(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), TextureError> {
    let bad = |e: png::DecodingError| TextureError::new(format!("PNG: {e}"));
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().map_err(bad)?;
    let (width, height) = (reader.info().width, reader.info().height);
    check_size(width, height)?;
    let size = reader.output_buffer_size().ok_or_else(|| TextureError::new("PNG: the image is too large"))?;
    let mut buf = vec![0; size];
    let frame = reader.next_frame(&mut buf).map_err(bad)?;
    buf.truncate(frame.buffer_size());
    let channels = match frame.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err(TextureError::new("PNG: an indexed image was not expanded")),
    };
    Ok((width, height, expand(&buf, channels)))
}

fn jpeg_rgba8(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), TextureError> {
    use zune_jpeg::zune_core::bytestream::ZCursor;
    use zune_jpeg::zune_core::colorspace::ColorSpace;
    use zune_jpeg::zune_core::options::DecoderOptions;
    let side = MAX_TEXTURE_SIDE as usize;
    let options =
        DecoderOptions::default().jpeg_set_out_colorspace(ColorSpace::RGB).set_max_width(side).set_max_height(side);
    let mut decoder = zune_jpeg::JpegDecoder::new_with_options(ZCursor::new(bytes), options);
    let bad = |e: zune_jpeg::errors::DecodeErrors| TextureError::new(format!("JPEG: {e:?}"));
    decoder.decode_headers().map_err(bad)?;
    let info = decoder.info().ok_or_else(|| TextureError::new("JPEG: no image header"))?;
    let (width, height) = (u32::from(info.width), u32::from(info.height));
    check_size(width, height)?;
    let rgb = decoder.decode().map_err(bad)?;
    if rgb.len() as u64 != u64::from(width) * u64::from(height) * 3 {
        return Err(TextureError::new("JPEG: the decoder gave a different size than the header"));
    }
    Ok((width, height, expand(&rgb, 3)))
}

/// Gray, gray-alpha, RGB or RGBA texels to RGBA.
fn expand(texels: &[u8], channels: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(texels.len() / channels * 4);
    for t in texels.chunks_exact(channels) {
        out.extend_from_slice(&match *t {
            [g] => [g, g, g, 255],
            [g, a] => [g, g, g, a],
            [r, g, b] => [r, g, b, 255],
            [r, g, b, a] => [r, g, b, a],
            _ => unreachable!("1 to 4 channels"),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png_of(width: u32, height: u32, color: png::ColorType, data: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(color);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.write_header().unwrap().write_image_data(data).unwrap();
        out
    }

    #[test]
    fn png_channels_become_rgba() {
        let gray = png_of(2, 1, png::ColorType::Grayscale, &[10, 200]);
        assert_eq!(rgba8(&gray).unwrap(), (2, 1, vec![10, 10, 10, 255, 200, 200, 200, 255]));
        let rgb = png_of(1, 1, png::ColorType::Rgb, &[1, 2, 3]);
        assert_eq!(rgba8(&rgb).unwrap(), (1, 1, vec![1, 2, 3, 255]));
    }

    #[test]
    fn jpeg_decodes_to_its_size() {
        let mut out = Vec::new();
        let encoder = jpeg_encoder::Encoder::new(&mut out, 100);
        encoder.encode(&[128; 8 * 4 * 3], 8, 4, jpeg_encoder::ColorType::Rgb).unwrap();
        let (w, h, rgba) = rgba8(&out).unwrap();
        assert_eq!((w, h, rgba.len()), (8, 4, 8 * 4 * 4));
        assert!(rgba.chunks(4).all(|t| t[0].abs_diff(128) <= 1 && t[3] == 255));
    }

    #[test]
    fn bad_bytes_are_errors() {
        assert!(rgba8(b"GIF89a").is_err());
        let good = png_of(2, 1, png::ColorType::Grayscale, &[10, 200]);
        assert!(rgba8(&good[..good.len() - 20]).is_err());
        assert!(rgba8(&[0xFF, 0xD8, 0xFF, 0x00]).is_err());
    }
}
