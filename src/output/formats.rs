//! The extra outputs' file formats, chosen by the file's extension:
//!
//! | output | `.png` | `.exr` | `.npy` | `.pfm` | `.jpg` |
//! |---|---|---|---|---|---|
//! | color | RGB (RGBA with alpha), 8 or 16 bits, encoded | f32 R, G, B (A, premultiplied), linear | f32 H×W×3 (×4), linear | f32 RGB, linear | 8-bit RGB, `quality` |
//! | depth | 16-bit gray, near–far scaled, 0 background | f32 `Z`, inf background | f32 H×W | f32 gray | — |
//! | normals | RGB n·0.5 + 0.5, 8 or 16 bits, 0 background | f32 `X`, `Y`, `Z` | f32 H×W×3 | f32 RGB | — |
//! | ids | 16-bit gray | u32 `id` | u32 H×W | — | — |
//!
//! The float formats hold the framebuffer's values as they are: neither
//! clamped nor encoded. A 16-bit depth PNG stores `v = 1 + round((d −
//! near) / (far − near) · 65534)` for a depth d and 0 for the background,
//! and says so in its `lumina:depth` text chunk with the near and far
//! planes. PFM rows run bottom to top, as the format has them. Writers are
//! crates where one is made for the format (`png`, `exr`, `npyz`,
//! `jpeg-encoder`); PFM, a header and raw floats, is written here.

use super::write_file;
use crate::Error;
use crate::color::srgb_encode;
use crate::framebuffer::{Encoder, Image};
use crate::scene::Gamma;
use std::io::{Seek, Write};
use std::path::Path;

/// A file format, from an output path's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.png`
    Png,
    /// `.exr`
    Exr,
    /// `.npy`
    Npy,
    /// `.pfm`
    Pfm,
    /// `.jpg`, `.jpeg`
    Jpeg,
}

/// Which of a frame's outputs a file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The color image.
    Color,
    /// Eye-space depth.
    Depth,
    /// Shading normals.
    Normals,
    /// Object or triangle ids.
    Ids,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Color => "the color image",
            Kind::Depth => "depth",
            Kind::Normals => "normals",
            Kind::Ids => "ids",
        }
    }
}

/// How the files are written: PNG's bits per channel (8 or 16) and JPEG's
/// quality (1–100).
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// PNG's bits per channel: 8 or 16.
    pub bit_depth: u8,
    /// JPEG's quality, 1–100.
    pub quality: u8,
}

impl Default for Options {
    fn default() -> Self {
        Options { bit_depth: 8, quality: 90 }
    }
}

impl Format {
    /// The format of `path`, by its extension (any case).
    pub fn of(path: &Path) -> Result<Format, String> {
        let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        Ok(match ext.as_deref() {
            Some("png") => Format::Png,
            Some("exr") => Format::Exr,
            Some("npy") => Format::Npy,
            Some("pfm") => Format::Pfm,
            Some("jpg" | "jpeg") => Format::Jpeg,
            _ => {
                return Err(format!(
                    "{}: unknown image format: the extension says the format (.png, .exr, .npy, .pfm, .jpg)",
                    path.display()
                ));
            }
        })
    }

    fn holds(self, kind: Kind) -> bool {
        !matches!((self, kind), (Format::Jpeg, Kind::Depth | Kind::Normals | Kind::Ids) | (Format::Pfm, Kind::Ids))
    }
}

/// The format `path` will be written in for `kind`, or why it cannot be:
/// checked before rendering.
pub fn check(path: &Path, kind: Kind) -> Result<Format, String> {
    let format = Format::of(path)?;
    if !format.holds(kind) {
        let works = match kind {
            Kind::Ids => ".png (16-bit), .exr, .npy",
            _ => ".png, .exr, .npy, .pfm",
        };
        return Err(format!("{}: {} cannot be written as {format:?}: use {works}", path.display(), kind.name()));
    }
    Ok(format)
}

/// One output of a frame, per pixel, row-major, `width × height`.
pub enum Plane<'a> {
    /// The color: the 8-bit image as the resolve encoded it, the linear
    /// colors (of the covered samples only, where there is alpha), and
    /// the share of covered samples if the image has alpha.
    #[allow(missing_docs)]
    Color { image: &'a Image, linear: &'a [[f32; 3]], alpha: Option<&'a [f32]>, gamma: Gamma },
    /// Eye-space depth, infinity for the background; the near and far
    /// planes scale it in a PNG.
    #[allow(missing_docs)]
    Depth { depth: &'a [f32], near: f64, far: f64 },
    /// Unit normals, zero for the background.
    Normals(&'a [[f32; 3]]),
    /// Ids, 0 for the background.
    Ids(&'a [u32]),
}

impl Plane<'_> {
    fn kind(&self) -> Kind {
        match self {
            Plane::Color { .. } => Kind::Color,
            Plane::Depth { .. } => Kind::Depth,
            Plane::Normals(_) => Kind::Normals,
            Plane::Ids(_) => Kind::Ids,
        }
    }
}

/// Writes `plane` (`width × height` pixels) to `path`, in the format its
/// extension names, atomically.
pub fn write(path: &Path, plane: &Plane, width: u32, height: u32, options: Options) -> Result<(), Error> {
    let format = check(path, plane.kind()).map_err(Error::Output)?;
    if let Plane::Ids(ids) = plane
        && format == Format::Png
        && let Some(&big) = ids.iter().find(|&&id| id > u32::from(u16::MAX))
    {
        return Err(Error::Output(format!("{}: id {big} does not fit a 16-bit PNG: use .exr or .npy", path.display())));
    }
    if format == Format::Jpeg && (width > 65535 || height > 65535) {
        return Err(Error::Output(format!("{}: JPEG images are at most 65535 pixels a side", path.display())));
    }
    let what = match format {
        Format::Png => "PNG",
        Format::Exr => "OpenEXR",
        Format::Npy => "NumPy array",
        Format::Pfm => "PFM",
        Format::Jpeg => "JPEG",
    };
    write_file(path, what, |w| match format {
        Format::Png => png(w, plane, width, height, options).map_err(|e| e.to_string()),
        Format::Exr => exr(w, plane, width, height),
        Format::Npy => npy(w, plane, width, height).map_err(|e| e.to_string()),
        Format::Pfm => pfm(w, plane, width, height).map_err(|e| e.to_string()),
        Format::Jpeg => jpeg(w, plane, width, height, options),
    })
}

/// A PNG of `plane` to `w` (for `-o -`, standard output).
pub fn write_png_to(w: impl Write, plane: &Plane, width: u32, height: u32, options: Options) -> Result<(), Error> {
    png(w, plane, width, height, options).map_err(|e| Error::Output(format!("cannot write PNG: {e}")))
}

/// `v` in 0..1 to 16 bits, encoded by `gamma`.
fn quantize16(v: f32, gamma: Gamma) -> u16 {
    let v = f64::from(v).clamp(0.0, 1.0);
    let v = if gamma == Gamma::Srgb { srgb_encode(v) } else { v };
    (65535.0 * v + 0.5) as u16
}

fn png(w: impl Write, plane: &Plane, width: u32, height: u32, options: Options) -> Result<(), png::EncodingError> {
    use png::{BitDepth, ColorType};
    let sixteen = options.bit_depth == 16;
    let mut text = None;
    let (color, depth, data): (ColorType, BitDepth, Vec<u8>) = match plane {
        Plane::Color { image, alpha: None, .. } if !sixteen => (ColorType::Rgb, BitDepth::Eight, image.rgb.clone()),
        Plane::Color { linear, alpha, gamma, .. } => {
            let channels = if alpha.is_some() { 4 } else { 3 };
            let mut data = Vec::with_capacity(linear.len() * channels * if sixteen { 2 } else { 1 });
            let encoder = Encoder::new(*gamma);
            for (i, c) in linear.iter().enumerate() {
                let a = alpha.map(|a| a[i]);
                if sixteen {
                    for v in c {
                        data.extend(quantize16(*v, *gamma).to_be_bytes());
                    }
                    if let Some(a) = a {
                        data.extend(quantize16(a, Gamma::Linear).to_be_bytes());
                    }
                } else {
                    data.extend(c.map(|v| encoder.encode(f64::from(v).clamp(0.0, 1.0))));
                    if let Some(a) = a {
                        data.push((255.0 * f64::from(a).clamp(0.0, 1.0) + 0.5) as u8);
                    }
                }
            }
            let color = if alpha.is_some() { ColorType::Rgba } else { ColorType::Rgb };
            (color, if sixteen { BitDepth::Sixteen } else { BitDepth::Eight }, data)
        }
        Plane::Depth { depth, near, far } => {
            let scale = 65534.0 / (far - near);
            let data = depth
                .iter()
                .flat_map(|&d| {
                    let v = if d.is_finite() {
                        1 + ((f64::from(d) - near) * scale).clamp(0.0, 65534.0).round() as u16
                    } else {
                        0
                    };
                    v.to_be_bytes()
                })
                .collect();
            text = Some(format!(
                "near={near} far={far}: a pixel v > 0 has depth near + (v - 1) / 65534 * (far - near); 0 is the background"
            ));
            (ColorType::Grayscale, BitDepth::Sixteen, data)
        }
        Plane::Normals(normals) => {
            let mut data = Vec::with_capacity(normals.len() * 3 * if sixteen { 2 } else { 1 });
            for n in normals.iter() {
                let background = *n == [0.0; 3];
                for v in n {
                    let v = if background { 0.0 } else { v * 0.5 + 0.5 };
                    if sixteen {
                        data.extend(quantize16(v, Gamma::Linear).to_be_bytes());
                    } else {
                        data.push((255.0 * f64::from(v).clamp(0.0, 1.0) + 0.5) as u8);
                    }
                }
            }
            (ColorType::Rgb, if sixteen { BitDepth::Sixteen } else { BitDepth::Eight }, data)
        }
        Plane::Ids(ids) => {
            (ColorType::Grayscale, BitDepth::Sixteen, ids.iter().flat_map(|&id| (id as u16).to_be_bytes()).collect())
        }
    };
    let mut encoder = png::Encoder::new(w, width, height);
    encoder.set_color(color);
    encoder.set_depth(depth);
    encoder.set_compression(png::Compression::Fast);
    if let Some(text) = text {
        encoder.add_text_chunk("lumina:depth".to_string(), text)?;
    }
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&data)?;
    writer.finish()
}

fn exr(w: impl Write + Seek, plane: &Plane, width: u32, height: u32) -> Result<(), String> {
    use exr::prelude::*;
    let f32s = |name: &str, v: Vec<f32>| AnyChannel::new(name, FlatSamples::F32(v));
    let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = match plane {
        Plane::Color { linear, alpha, .. } => {
            let a = |i: usize| alpha.map_or(1.0, |a| a[i]);
            let channel = |k: usize| linear.iter().enumerate().map(|(i, c)| c[k] * a(i)).collect();
            let mut c = SmallVec::from_vec(vec![f32s("R", channel(0)), f32s("G", channel(1)), f32s("B", channel(2))]);
            if let Some(alpha) = alpha {
                c.push(f32s("A", alpha.to_vec()));
            }
            c
        }
        Plane::Depth { depth, .. } => SmallVec::from_vec(vec![f32s("Z", depth.to_vec())]),
        Plane::Normals(n) => {
            let channel = |k: usize| n.iter().map(|v| v[k]).collect();
            SmallVec::from_vec(vec![f32s("X", channel(0)), f32s("Y", channel(1)), f32s("Z", channel(2))])
        }
        Plane::Ids(ids) => SmallVec::from_vec(vec![AnyChannel::new("id", FlatSamples::U32(ids.to_vec()))]),
    };
    let layer = Layer::new(
        (width as usize, height as usize),
        LayerAttributes::named("lumina"),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(channels),
    );
    Image::from_layer(layer).write().non_parallel().to_buffered(w).map_err(|e| e.to_string())
}

fn npy(w: impl Write, plane: &Plane, width: u32, height: u32) -> std::io::Result<()> {
    use npyz::WriterBuilder;
    let (h, wd) = (u64::from(height), u64::from(width));
    match plane {
        Plane::Color { linear, alpha, .. } => {
            let shape = [h, wd, if alpha.is_some() { 4 } else { 3 }];
            let mut out = npyz::WriteOptions::new().default_dtype().shape(&shape).writer(w).begin_nd()?;
            for (i, c) in linear.iter().enumerate() {
                out.extend(c.iter().copied())?;
                if let Some(a) = alpha {
                    out.push(&a[i])?;
                }
            }
            out.finish()
        }
        Plane::Depth { depth, .. } => {
            let mut out = npyz::WriteOptions::new().default_dtype().shape(&[h, wd]).writer(w).begin_nd()?;
            out.extend(depth.iter().copied())?;
            out.finish()
        }
        Plane::Normals(n) => {
            let mut out = npyz::WriteOptions::new().default_dtype().shape(&[h, wd, 3]).writer(w).begin_nd()?;
            out.extend(n.iter().flatten().copied())?;
            out.finish()
        }
        Plane::Ids(ids) => {
            let mut out = npyz::WriteOptions::new().default_dtype().shape(&[h, wd]).writer(w).begin_nd()?;
            out.extend(ids.iter().copied())?;
            out.finish()
        }
    }
}

fn pfm(mut w: impl Write, plane: &Plane, width: u32, height: u32) -> std::io::Result<()> {
    let (gray, values): (bool, Vec<[f32; 3]>) = match plane {
        Plane::Color { linear, .. } => (false, linear.to_vec()),
        Plane::Depth { depth, .. } => (true, depth.iter().map(|&d| [d, 0.0, 0.0]).collect()),
        Plane::Normals(n) => (false, n.to_vec()),
        Plane::Ids(_) => unreachable!("check refuses ids as PFM"),
    };
    // A negative scale: little-endian floats.
    write!(w, "{}\n{width} {height}\n-1.0\n", if gray { "Pf" } else { "PF" })?;
    for row in values.chunks_exact(width as usize).rev() {
        for v in row {
            let channels = if gray { &v[..1] } else { &v[..] };
            for c in channels {
                w.write_all(&c.to_le_bytes())?;
            }
        }
    }
    Ok(())
}

fn jpeg(w: impl Write, plane: &Plane, width: u32, height: u32, options: Options) -> Result<(), String> {
    let Plane::Color { image, .. } = plane else { unreachable!("check refuses all but color as JPEG") };
    let encoder = jpeg_encoder::Encoder::new(w, options.quality);
    encoder.encode(&image.rgb, width as u16, height as u16, jpeg_encoder::ColorType::Rgb).map_err(|e| e.to_string())
}
