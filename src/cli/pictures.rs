//! `lumina compare`, `lumina profile` and `lumina turntable`.

use super::render::{load_meshes, load_scene, parse_size};
use super::{CliError, warn};
use crate::frame::{Frame, available_memory};
use crate::mesh::Meshes;
use crate::output;
use crate::output::formats::Kind;
use crate::pictures::compare::{Region, comparison_sheet};
use crate::pictures::profile::profile;
use crate::pictures::turntable::{Axis, orbit};
use crate::pictures::{NormalSource, Variant};
use crate::raster::Rasterizer;
use crate::scene::{Interpolation, Scene, Shading};
use clap::{Args, ValueEnum};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ModelArg {
    Flat,
    Gouraud,
    Phong,
}

impl From<ModelArg> for Shading {
    fn from(m: ModelArg) -> Shading {
        match m {
            ModelArg::Flat => Shading::Flat,
            ModelArg::Gouraud => Shading::Gouraud,
            ModelArg::Phong => Shading::Phong,
        }
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum InterpolationArg {
    /// Each object's own (the scene's).
    Scene,
    Perspective,
    Screen,
    /// Perspective and screen, one row each.
    Both,
}

#[derive(Debug, Args)]
pub(super) struct CompareArgs {
    /// A scene file or a bare mesh.
    input: PathBuf,
    /// The sheet to write (PNG).
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// The shading models, one panel each.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "flat,gouraud,phong")]
    models: Vec<ModelArg>,
    #[arg(long, value_enum, default_value = "scene")]
    interpolation: InterpolationArg,
    /// Where the normals come from, a row of panels each: analytic (the
    /// surface's or the file's own), area, mean or angle (averaged from the
    /// faces so weighted). Default: each object's own.
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = parse_normals)]
    normals: Vec<NormalSource>,
    /// Named illuminants (D65, D50, A, E, F2, F7, F11), a row of panels
    /// each: every light's spectrum becomes the illuminant, keeping its
    /// luminance, drawn in spectral mode.
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = parse_illuminant)]
    illuminants: Vec<&'static str>,
    /// Color modes, a row of panels each: `rgb` (per channel) and
    /// `spectral` (per wavelength), to show where they differ.
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = parse_color_mode)]
    color: Vec<bool>,
    /// Outline this region (pixels of a panel) and show it magnified in
    /// every panel.
    #[arg(long, value_name = "X,Y,W,H", value_parser = parse_region)]
    zoom: Option<Region>,
    /// The size of each panel (default: 480 wide, the scene's aspect).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Look through a camera of the mesh files (glTF): its name, or its
    /// index among the file's cameras.
    #[arg(long, value_name = "NAME|INDEX")]
    camera: Option<String>,
}

#[derive(Debug, Args)]
pub(super) struct ProfileArgs {
    /// A scene file or a bare mesh.
    input: PathBuf,
    /// The image row to plot (0 is the top).
    #[arg(long, value_name = "Y")]
    row: u32,
    #[arg(long, value_enum, value_delimiter = ',', default_value = "flat,gouraud,phong")]
    models: Vec<ModelArg>,
    /// The chart to write: .svg or .png.
    #[arg(short, long, value_name = "OUT.svg|png")]
    output: Option<PathBuf>,
    /// Print the row's pixels and luminance per model as CSV on stdout.
    #[arg(long)]
    csv: bool,
    /// Override the render size.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Look through a camera of the mesh files (glTF): its name, or its
    /// index among the file's cameras.
    #[arg(long, value_name = "NAME|INDEX")]
    camera: Option<String>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum AxisArg {
    X,
    Y,
    Z,
}

#[derive(Debug, Args)]
pub(super) struct TurntableArgs {
    /// A scene file or a bare mesh.
    input: PathBuf,
    /// The folder for frame_0001.png, frame_0002.png, … (created if needed).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    /// Frames in one turn.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    frames: u32,
    /// The axis of the orbit, through the camera's target.
    #[arg(long, value_enum, default_value = "y")]
    axis: AxisArg,
    /// Frames per second of the animated file.
    #[arg(long, value_name = "F", default_value_t = 24.0)]
    fps: f64,
    /// Also write the turn as an animated GIF.
    #[arg(long, value_name = "OUT.gif")]
    gif: Option<PathBuf>,
    /// Also write the turn as an animated PNG.
    #[arg(long, value_name = "OUT.png")]
    apng: Option<PathBuf>,
    /// Override the render size.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Extra outputs per frame, from the same rasterization:
    /// depth_0001.EXT, normals_0001.EXT, ids_0001.EXT, triangle-ids_0001.EXT
    /// (comma-separated: depth, normals, ids, triangle-ids).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    outputs: Vec<ExtraOutput>,
    /// The extra outputs' format (npy, exr, png, pfm).
    #[arg(long, value_name = "EXT", default_value = "npy")]
    outputs_format: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum ExtraOutput {
    Depth,
    Normals,
    Ids,
    TriangleIds,
}

impl ExtraOutput {
    fn file_stem(self) -> &'static str {
        match self {
            ExtraOutput::Depth => "depth",
            ExtraOutput::Normals => "normals",
            ExtraOutput::Ids => "ids",
            ExtraOutput::TriangleIds => "triangle-ids",
        }
    }

    fn kind(self) -> Kind {
        match self {
            ExtraOutput::Depth => Kind::Depth,
            ExtraOutput::Normals => Kind::Normals,
            ExtraOutput::Ids | ExtraOutput::TriangleIds => Kind::Ids,
        }
    }
}

fn parse_region(s: &str) -> Result<Region, String> {
    let v: Vec<u32> = s
        .split(',')
        .map(|p| p.trim().parse::<u32>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("'{s}' is not X,Y,W,H (four whole numbers)"))?;
    match v.as_slice() {
        [x, y, w, h] if *w > 0 && *h > 0 => Ok((*x, *y, *w, *h)),
        [_, _, _, _] => Err(format!("'{s}': the region's width and height must be at least 1")),
        _ => Err(format!("'{s}' is not X,Y,W,H (four whole numbers)")),
    }
}

/// The scene, sized, and its meshes, loaded.
fn prepare(
    input: &Path,
    size: Option<(u32, u32)>,
    default_width: Option<u32>,
    camera: Option<&str>,
) -> Result<(Scene, Meshes), CliError> {
    let mut scene = load_scene(input)?;
    match (size, default_width) {
        (Some((w, h)), _) => (scene.image.width, scene.image.height) = (w, h),
        (None, Some(w)) => {
            let h = (u64::from(scene.image.height) * u64::from(w) / u64::from(scene.image.width)).max(1) as u32;
            (scene.image.width, scene.image.height) = (w, h);
        }
        (None, None) => {}
    }
    scene.warnings.iter().for_each(warn);
    let meshes = load_meshes(&mut scene, camera)?;
    let frame = Frame::new(&scene, &meshes)?;
    frame.check_memory(frame.render_bytes(Rasterizer::Tiled), available_memory())?;
    Ok((scene, meshes))
}

fn parse_normals(s: &str) -> Result<NormalSource, String> {
    NormalSource::ALL
        .into_iter()
        .find(|n| n.name() == s)
        .ok_or_else(|| format!("'{s}' is not a source of normals (analytic, area, mean or angle)"))
}

fn parse_illuminant(s: &str) -> Result<&'static str, String> {
    use crate::color::spectrum::Spectrum;
    Spectrum::ILLUMINANTS
        .into_iter()
        .find(|n| *n == s)
        .ok_or_else(|| format!("'{s}' is not a named illuminant ({})", Spectrum::ILLUMINANTS.join(", ")))
}

fn parse_color_mode(s: &str) -> Result<bool, String> {
    match s {
        "rgb" => Ok(false),
        "spectral" => Ok(true),
        _ => Err(format!("'{s}' is not a color mode (rgb or spectral)")),
    }
}

/// The rows of a sheet besides its models: the interpolations, sources of
/// normals, illuminants and color modes asked for (empty: the scene's).
#[derive(Default)]
struct Axes<'a> {
    normals: &'a [NormalSource],
    illuminants: &'a [&'static str],
    spectral: &'a [bool],
}

/// `values` as options, or one `None` where there are none.
fn or_scene<T: Copy>(values: &[T]) -> Vec<Option<T>> {
    if values.is_empty() { vec![None] } else { values.iter().copied().map(Some).collect() }
}

/// The panels: each interpolation, each source of normals, each
/// illuminant, each color mode, each model.
fn variants(models: &[ModelArg], interpolation: InterpolationArg, axes: Axes) -> Vec<Variant> {
    let interps: Vec<Option<Interpolation>> = match interpolation {
        InterpolationArg::Scene => vec![None],
        InterpolationArg::Perspective => vec![Some(Interpolation::Perspective)],
        InterpolationArg::Screen => vec![Some(Interpolation::Screen)],
        InterpolationArg::Both => vec![Some(Interpolation::Perspective), Some(Interpolation::Screen)],
    };
    let mut out = Vec::new();
    for &interpolation in &interps {
        for n in or_scene(axes.normals) {
            for illuminant in or_scene(axes.illuminants) {
                for spectral in or_scene(axes.spectral) {
                    for &m in models {
                        out.push(Variant { shading: m.into(), interpolation, normals: n, illuminant, spectral });
                    }
                }
            }
        }
    }
    out
}

fn check_output_folder(path: &Path) -> Result<(), CliError> {
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !folder.is_dir() {
        return Err(CliError::msg(format!("{}: the output folder does not exist", path.display())));
    }
    Ok(())
}

pub(super) fn compare(args: CompareArgs) -> Result<(), CliError> {
    check_output_folder(&args.output)?;
    let (scene, meshes) = prepare(&args.input, args.size, Some(480), args.camera.as_deref())?;
    if let Some((x, y, w, h)) = args.zoom {
        if x + w > scene.image.width || y + h > scene.image.height {
            return Err(CliError::msg(format!(
                "--zoom {x},{y},{w},{h} reaches outside the {}×{} panel",
                scene.image.width, scene.image.height
            )));
        }
    }
    if !args.illuminants.is_empty() && args.color.contains(&false) {
        return Err(CliError::msg("--illuminants draws in spectral mode: it cannot be shown with --color rgb"));
    }
    let axes = Axes { normals: &args.normals, illuminants: &args.illuminants, spectral: &args.color };
    let vs = variants(&args.models, args.interpolation, axes);
    let sheet = comparison_sheet(&scene, &meshes, &vs, args.models.len(), args.zoom)?;
    output::write_png(&args.output, &sheet.into_image())?;
    Ok(())
}

pub(super) fn profile_cmd(args: ProfileArgs) -> Result<(), CliError> {
    if args.output.is_none() && !args.csv {
        return Err(CliError::msg("give -o OUT.svg|png, --csv, or both"));
    }
    let svg = match &args.output {
        None => false,
        Some(p) => {
            check_output_folder(p)?;
            match p.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
                Some("svg") => true,
                Some("png") => false,
                _ => return Err(CliError::msg(format!("{}: the chart must be .svg or .png", p.display()))),
            }
        }
    };
    let (scene, meshes) = prepare(&args.input, args.size, None, args.camera.as_deref())?;
    if args.row >= scene.image.height {
        return Err(CliError::msg(format!("--row {} is outside the image (rows 0..{})", args.row, scene.image.height)));
    }
    let p = profile(&scene, &meshes, &variants(&args.models, InterpolationArg::Scene, Axes::default()), args.row)?;
    if args.csv {
        std::io::stdout().lock().write_all(p.csv().as_bytes())?;
    }
    if let Some(path) = &args.output {
        if svg {
            let text = p.to_svg().map_err(|e| CliError::msg(format!("{}: {e}", path.display())))?;
            output::write_file(path, "SVG", |w| w.write_all(text.as_bytes()).map_err(|e| e.to_string()))?;
        } else {
            output::write_png(path, &p.to_image())?;
        }
    }
    Ok(())
}

/// Reports progress: a bar on a terminal, a line every few seconds otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    total: u64,
    start: Instant,
    last: Instant,
}

impl Progress {
    fn new(total: u64) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = indicatif::ProgressBar::new(total);
            let style = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames, {per_sec}, ETA {eta}")
                .expect("a valid template");
            bar.set_style(style);
            bar
        });
        let now = Instant::now();
        Progress { bar, total, start: now, last: now }
    }

    fn frame_done(&mut self, done: u64) {
        if let Some(bar) = &self.bar {
            bar.set_position(done);
            return;
        }
        if self.last.elapsed() >= Duration::from_secs(2) || done == self.total {
            let secs = self.start.elapsed().as_secs_f64();
            let rate = done as f64 / secs.max(1e-9);
            let eta = (self.total - done) as f64 / rate.max(1e-9);
            eprintln!("lumina: turntable: frame {done}/{} ({rate:.1} frames/s, ETA {eta:.0} s)", self.total);
            self.last = Instant::now();
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// An animated file being written, frame by frame, to its temporary name.
enum Animation {
    Gif { encoder: gif::Encoder<std::io::BufWriter<std::fs::File>>, delay: u16 },
    Apng { writer: png::Writer<std::io::BufWriter<std::fs::File>> },
}

pub(super) fn turntable(args: TurntableArgs) -> Result<(), CliError> {
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= 1000.0) {
        return Err(CliError::msg(format!("--fps must be in (0, 1000], got {}", args.fps)));
    }
    for p in args.gif.iter().chain(&args.apng) {
        check_output_folder(p)?;
    }
    // The extra outputs' formats, checked before anything is drawn.
    let extra_of = |k: u32, digits: usize| -> Vec<(Kind, PathBuf, bool)> {
        args.outputs
            .iter()
            .map(|o| {
                let name = format!("{}_{:0digits$}.{}", o.file_stem(), k + 1, args.outputs_format);
                (o.kind(), args.output.join(name), *o == ExtraOutput::TriangleIds)
            })
            .collect()
    };
    for (kind, path, _) in extra_of(0, 4) {
        crate::output::formats::check(&path, kind).map_err(CliError::msg)?;
    }
    let (scene, meshes) = prepare(&args.input, args.size, None, None)?;
    std::fs::create_dir_all(&args.output).map_err(|e| {
        CliError::msg(format!("{}: cannot create the folder: {}", args.output.display(), crate::mesh::io_reason(&e)))
    })?;
    let camera = Frame::new(&scene, &meshes)?.camera;
    let axis = match args.axis {
        AxisArg::X => Axis::X,
        AxisArg::Y => Axis::Y,
        AxisArg::Z => Axis::Z,
    };
    // Ctrl-C ends the turn after the frame being written: only whole
    // frames are ever left (each is written to a temporary name first).
    super::STOPS_ON_INTERRUPT.store(true, Ordering::SeqCst);
    let interrupted = &super::INTERRUPTED;
    let (w, h) = (scene.image.width, scene.image.height);
    let mut animations = Vec::new();
    let result = (|| -> Result<u32, CliError> {
        if let Some(path) = &args.gif {
            let file = std::io::BufWriter::new(std::fs::File::create(output::temporary_path(path))?);
            let mut encoder = gif::Encoder::new(file, w as u16, h as u16, &[]).map_err(gif_error)?;
            encoder.set_repeat(gif::Repeat::Infinite).map_err(gif_error)?;
            animations
                .push((path.clone(), Animation::Gif { encoder, delay: (100.0 / args.fps).round().max(1.0) as u16 }));
        }
        if let Some(path) = &args.apng {
            let file = std::io::BufWriter::new(std::fs::File::create(output::temporary_path(path))?);
            let mut encoder = png::Encoder::new(file, w, h);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.set_animated(args.frames, 0).map_err(png_error)?;
            encoder.set_frame_delay((1000.0 / args.fps).round().max(1.0) as u16, 1000).map_err(png_error)?;
            animations.push((path.clone(), Animation::Apng { writer: encoder.write_header().map_err(png_error)? }));
        }
        let digits = args.frames.to_string().len().max(4);
        let mut progress = Progress::new(u64::from(args.frames));
        for k in 0..args.frames {
            if interrupted.load(Ordering::SeqCst) {
                progress.finish();
                return Ok(k);
            }
            let degrees = 360.0 * f64::from(k) / f64::from(args.frames);
            let turned = orbit(&scene, &camera, camera.target, axis, degrees);
            let frame = Frame::new(&turned, &meshes)?;
            let image = if args.outputs.is_empty() {
                frame.render()?
            } else {
                let fb = frame.draw_aux(Rasterizer::Tiled)?;
                let samples = frame.image.samples;
                let aux = fb.resolve_aux(samples).expect("drawn with them");
                super::outputs::write_extra(&frame, &aux, &extra_of(k, digits), false, Default::default())?;
                fb.resolve(samples, frame.image.gamma)
            };
            output::write_png(&args.output.join(format!("frame_{:0digits$}.png", k + 1)), &image)?;
            for (_, a) in &mut animations {
                match a {
                    Animation::Gif { encoder, delay } => {
                        let mut frame = gif::Frame::from_rgb_speed(w as u16, h as u16, &image.rgb, 10);
                        frame.delay = *delay;
                        encoder.write_frame(&frame).map_err(gif_error)?;
                    }
                    Animation::Apng { writer } => writer.write_image_data(&image.rgb).map_err(png_error)?,
                }
            }
            progress.frame_done(u64::from(k + 1));
        }
        progress.finish();
        Ok(args.frames)
    })();
    let finished = matches!(result, Ok(n) if n == args.frames);
    for (path, a) in animations {
        let tmp = output::temporary_path(&path);
        let closed = match a {
            Animation::Gif { encoder, .. } => encoder.into_inner().map(|_| ()).map_err(|e| e.to_string()),
            Animation::Apng { writer } => writer.finish().map_err(|e| e.to_string()),
        };
        if finished && closed.is_ok() {
            std::fs::rename(&tmp, &path)?;
        } else {
            let _ = std::fs::remove_file(&tmp);
        }
    }
    match result? {
        n if n == args.frames => Ok(()),
        n => Err(CliError::msg(format!("interrupted after {n} complete frames; no animated file was written"))),
    }
}

fn gif_error(e: gif::EncodingError) -> CliError {
    CliError::msg(format!("GIF: {e}"))
}

fn png_error(e: png::EncodingError) -> CliError {
    CliError::msg(format!("APNG: {e}"))
}
