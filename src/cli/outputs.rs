//! `lumina render`'s extra outputs: depth, normals, ids and alpha beside
//! the color, each file in the format its extension names, and `-o -`.

use super::CliError;
use crate::frame::Frame;
use crate::framebuffer::{Framebuffer, PixelAux};
use crate::output::formats::{self, Kind, Options, Plane};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The extra outputs asked for.
#[derive(Debug, Args)]
pub(super) struct OutputArgs {
    /// Write the eye-space depth along the view axis, in scene units
    /// (.exr, .npy, .pfm: f32, inf for the background; .png: 16-bit,
    /// scaled to near–far, 0 for the background).
    #[arg(long, value_name = "FILE")]
    depth: Option<PathBuf>,
    /// Write the shading normal the lighting used (after the two-sided
    /// flip), unit length (.png: n·0.5 + 0.5).
    #[arg(long, value_name = "FILE")]
    normals: Option<PathBuf>,
    /// The space of --normals: world, or camera (x right, y up, z toward
    /// the viewer).
    #[arg(long, value_enum, default_value = "world")]
    normals_space: NormalsSpace,
    /// Write, per pixel, the object's index + 1 (0: background).
    #[arg(long, value_name = "FILE")]
    ids: Option<PathBuf>,
    /// Write, per pixel, the triangle's index in its object + 1.
    #[arg(long, value_name = "FILE")]
    triangle_ids: Option<PathBuf>,
    /// Write the color with alpha: the share of each pixel's samples that
    /// some triangle covers (the background does not show).
    #[arg(long)]
    alpha: bool,
    /// PNG bits per channel: 8 or 16.
    #[arg(long, value_name = "8|16", default_value_t = 8)]
    bit_depth: u8,
    /// JPEG quality, 1–100.
    #[arg(long, value_name = "Q", default_value_t = 90, value_parser = clap::value_parser!(u8).range(1..=100))]
    quality: u8,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum NormalsSpace {
    World,
    Camera,
}

/// The outputs to write, checked before rendering.
pub(super) struct Outputs {
    color: PathBuf,
    extra: Vec<(Kind, PathBuf, bool)>,
    alpha: bool,
    camera_normals: bool,
    options: Options,
}

/// `-o -`: the PNG goes to standard output.
pub(super) fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

impl Outputs {
    /// The outputs of `args` with the color to `color`: every format and
    /// folder checked, so that a bad one stops the command before it
    /// renders.
    pub(super) fn new(color: &Path, args: &OutputArgs, transparent: bool) -> Result<Outputs, CliError> {
        if args.bit_depth != 8 && args.bit_depth != 16 {
            return Err(CliError::msg(format!("--bit-depth {}: PNG channels are 8 or 16 bits", args.bit_depth)));
        }
        let mut extra = Vec::new();
        for (kind, path, triangles) in [
            (Kind::Depth, &args.depth, false),
            (Kind::Normals, &args.normals, false),
            (Kind::Ids, &args.ids, false),
            (Kind::Ids, &args.triangle_ids, true),
        ] {
            if let Some(path) = path {
                if is_stdout(path) {
                    return Err(CliError::msg("only the color image (-o -) can go to standard output"));
                }
                formats::check(path, kind).map_err(CliError::msg)?;
                check_folder(path)?;
                extra.push((kind, path.clone(), triangles));
            }
        }
        if !is_stdout(color) {
            formats::check(color, Kind::Color).map_err(CliError::msg)?;
            check_folder(color)?;
        }
        let mut paths: Vec<&Path> = extra.iter().map(|(_, p, _)| p.as_path()).collect();
        paths.push(color);
        for (i, p) in paths.iter().enumerate() {
            if paths[..i].contains(p) {
                return Err(CliError::msg(format!("{}: two outputs would be written to the same file", p.display())));
            }
        }
        Ok(Outputs {
            color: color.to_path_buf(),
            extra,
            alpha: args.alpha || transparent,
            camera_normals: args.normals_space == NormalsSpace::Camera,
            options: Options { bit_depth: args.bit_depth, quality: args.quality },
        })
    }

    /// Whether the frame needs more than the 8-bit image the fast path
    /// writes by itself: the Aux planes, or the linear colors.
    pub(super) fn needs_aux(&self) -> bool {
        !self.extra.is_empty() || self.alpha
    }

    /// Whether the color is written as anything but an 8-bit RGB PNG.
    pub(super) fn plain(&self) -> bool {
        !self.needs_aux()
            && self.options.bit_depth == 8
            && (is_stdout(&self.color) || formats::Format::of(&self.color).is_ok_and(|f| f == formats::Format::Png))
    }

    /// Writes every output of `fb`, drawn from `frame` (with its Aux planes
    /// where [`Outputs::needs_aux`]).
    pub(super) fn write(&self, frame: &Frame, fb: &Framebuffer) -> Result<(), CliError> {
        let samples = frame.image.samples;
        let image = fb.resolve(samples, frame.image.gamma);
        let (w, h) = (image.width, image.height);
        let linear = fb.resolve_linear(samples, self.alpha);
        let aux = fb.resolve_aux(samples);
        let alpha = if self.alpha { aux.as_ref().map(|a| a.alpha.as_slice()) } else { None };
        let color = Plane::Color { image: &image, linear: &linear, alpha, gamma: frame.image.gamma };
        if let Some(aux) = &aux {
            write_extra(frame, aux, &self.extra, self.camera_normals, self.options)?;
        }
        if is_stdout(&self.color) {
            let mut out = std::io::stdout().lock();
            formats::write_png_to(&mut out, &color, w, h, self.options)?;
            out.flush()?;
        } else {
            formats::write(&self.color, &color, w, h, self.options)?;
        }
        Ok(())
    }
}

/// Writes each of `extra` (its kind, its file, and for ids whether they are
/// the triangles') from the resolved outputs `aux` of `frame`.
pub(super) fn write_extra(
    frame: &Frame,
    aux: &PixelAux,
    extra: &[(Kind, PathBuf, bool)],
    camera_normals: bool,
    options: Options,
) -> Result<(), CliError> {
    let (w, h) = (aux.width, aux.height);
    for (kind, path, triangles) in extra {
        let normals;
        let plane = match kind {
            Kind::Depth => {
                let (near, far) = frame.camera.near_far();
                Plane::Depth { depth: &aux.depth, near, far }
            }
            Kind::Normals if camera_normals => {
                let r = frame.camera.view_from_world;
                normals = aux
                    .normal
                    .iter()
                    .map(|n| r.transform_vector3(glam::DVec3::from(n.map(f64::from))).as_vec3().to_array())
                    .collect::<Vec<_>>();
                Plane::Normals(&normals)
            }
            Kind::Normals => Plane::Normals(&aux.normal),
            Kind::Ids if *triangles => Plane::Ids(&aux.triangle),
            Kind::Ids => Plane::Ids(&aux.object),
            Kind::Color => unreachable!("the color is written apart"),
        };
        formats::write(path, &plane, w, h, options)?;
    }
    Ok(())
}

fn check_folder(path: &Path) -> Result<(), CliError> {
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !folder.is_dir() {
        return Err(CliError::msg(format!("{}: the output folder does not exist", path.display())));
    }
    Ok(())
}
