//! `lumina render SCENE.toml|MESH -o OUT.png`.

use super::outputs::{OutputArgs, Outputs, is_stdout};
use super::timing::{Stopwatch, median};
use super::{CliError, warn};
use crate::frame::{Frame, available_memory};
use crate::mesh::{self, Meshes};
use crate::raster::Rasterizer;
use crate::scene::{Gamma, MAX_SAMPLES, MAX_SIZE, Scene, Shading, parse_scene};
use crate::{Error, output};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Debug, Args)]
pub(super) struct RenderArgs {
    /// A scene file (.toml) or a bare mesh (.obj, .ply, .stl, .ply.gz,
    /// .stl.gz: auto camera, headlight, default material).
    input: PathBuf,
    /// The PNG to write.
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// Override the image size.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Override every object's shading model.
    #[arg(long, value_enum)]
    shading: Option<ShadingArg>,
    /// Override the supersampling per axis (1..=8).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SAMPLES)))]
    samples: Option<u32>,
    /// Override the output encoding.
    #[arg(long, value_enum)]
    gamma: Option<GammaArg>,
    /// Override how colors are evaluated: per channel (rgb) or per
    /// wavelength (spectral).
    #[arg(long, value_enum)]
    color: Option<ColorArg>,
    /// Time N frames after one warm-up (loading excluded) and print
    /// `frame_ms median=… min=… max=… triangles=… pixels=…`.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    bench: Option<u32>,
    /// Which rasterizer draws: the fast tiled one, or the reference
    /// scanline rasterizer (the lecture's algorithm, one thread).
    #[arg(long, value_enum, default_value = "tiled")]
    rasterizer: RasterizerArg,
    /// Where the frame is drawn: on the CPU, or on a GPU through wgpu
    /// (needs a build with `--features gpu` and a Vulkan, Metal or
    /// Direct3D 12 driver).
    #[arg(long, value_enum, default_value = "cpu")]
    backend: BackendArg,
    /// Explain one pixel: which triangle it shows, and every term of the
    /// lighting equation there (printed to stdout).
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    debug_pixel: Option<(u32, u32)>,
    /// Print the time each stage took to stderr (with --bench, the fast
    /// path's stages as medians over the timed frames).
    #[arg(long)]
    timings: bool,
    /// Look through a camera of the mesh files (glTF): its name, or its
    /// index among the file's cameras. The aspect ratio is the image's.
    #[arg(long, value_name = "NAME|INDEX")]
    camera: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    #[command(flatten)]
    outputs: OutputArgs,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(super) enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

impl ShadingArg {
    pub(super) fn shading(self) -> Shading {
        match self {
            ShadingArg::Flat => Shading::Flat,
            ShadingArg::Gouraud => Shading::Gouraud,
            ShadingArg::Phong => Shading::Phong,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum RasterizerArg {
    Tiled,
    Reference,
}

impl From<RasterizerArg> for Rasterizer {
    fn from(r: RasterizerArg) -> Self {
        match r {
            RasterizerArg::Tiled => Rasterizer::Tiled,
            RasterizerArg::Reference => Rasterizer::Reference,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum BackendArg {
    Cpu,
    Gpu,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ColorArg {
    Rgb,
    Spectral,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(super) enum GammaArg {
    Linear,
    Srgb,
}

impl GammaArg {
    pub(super) fn gamma(self) -> Gamma {
        match self {
            GammaArg::Linear => Gamma::Linear,
            GammaArg::Srgb => Gamma::Srgb,
        }
    }
}

fn parse_pixel(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("'{s}' is not X,Y (two whole numbers)");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    Ok((x.trim().parse().map_err(|_| bad())?, y.trim().parse().map_err(|_| bad())?))
}

pub(super) fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("'{s}' is not WIDTHxHEIGHT with each side in 1..={MAX_SIZE}");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let side = |v: &str| v.parse::<u32>().ok().filter(|v| (1..=MAX_SIZE).contains(v)).ok_or_else(bad);
    Ok((side(w)?, side(h)?))
}

impl From<Error> for CliError {
    fn from(e: Error) -> Self {
        CliError::msg(e.to_string())
    }
}

pub(super) fn run(args: RenderArgs) -> Result<(), CliError> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        builder = builder.num_threads(n as usize);
    }
    let pool = builder.build().map_err(|e| CliError::msg(format!("cannot start worker threads: {e}")))?;
    pool.install(|| render(&args))
}

fn render(args: &RenderArgs) -> Result<(), CliError> {
    if args.backend == BackendArg::Gpu && args.rasterizer == RasterizerArg::Reference {
        return Err(CliError::msg("--rasterizer reference draws on the CPU: it cannot go with --backend gpu"));
    }
    if args.backend == BackendArg::Gpu && !cfg!(feature = "gpu") {
        return Err(CliError::msg(
            "this lumina was built without the GPU backend: build it with `cargo build --release --features gpu`, \
             or use --backend cpu",
        ));
    }
    let mut scene = load_scene(&args.input)?;
    apply_overrides(&mut scene, args);
    let outputs = Outputs::new(&args.output, &args.outputs, scene.image.transparent)?;
    if args.backend == BackendArg::Gpu && !outputs.plain() {
        return Err(CliError::msg(
            "the GPU backend writes the color as an 8-bit PNG only: use --backend cpu for depth, normals, ids, \
             alpha and the other formats",
        ));
    }
    if is_stdout(&args.output) && (args.bench.is_some() || args.debug_pixel.is_some()) {
        return Err(CliError::msg(
            "-o - writes the PNG to standard output: it cannot go with --bench or --debug-pixel",
        ));
    }
    for w in &scene.warnings {
        warn(w);
    }
    let mut clock = Stopwatch::new(args.timings);
    let meshes = load_meshes(&mut scene, args.camera.as_deref())?;
    clock.lap("load meshes");
    let frame = Frame::new(&scene, &meshes)?;
    // The frame holds its own copy of the geometry: the meshes' memory is
    // free for drawing.
    drop(meshes);
    // `--bench` draws into a framebuffer, dropped before the render.
    let bench_bytes = match args.bench {
        Some(_) if outputs.needs_aux() => frame.framebuffer_bytes() + frame.aux_bytes(),
        Some(_) => frame.framebuffer_bytes(),
        None => 0,
    };
    let render_bytes = if outputs.plain() {
        frame.render_bytes(args.rasterizer.into())
    } else {
        frame.framebuffer_bytes() + frame.aux_bytes()
    };
    frame.check_memory(render_bytes.max(bench_bytes), available_memory())?;
    clock.lap("place geometry");
    if let Some((x, y)) = args.debug_pixel {
        if x >= frame.image.width || y >= frame.image.height {
            return Err(CliError::msg(format!(
                "--debug-pixel {x},{y} is outside the {}×{} image",
                frame.image.width, frame.image.height
            )));
        }
        print!("{}", super::explain::debug_pixel(&frame, &scene, x, y));
    }
    #[cfg(feature = "gpu")]
    if args.backend == BackendArg::Gpu {
        return super::gpu::render(&frame, args.bench, &args.output, clock);
    }
    if let Some(n) = args.bench {
        bench(&frame, n, args.rasterizer.into(), args.timings, outputs.needs_aux())?;
        clock.lap("bench");
    }
    if !outputs.plain() || is_stdout(&args.output) {
        let fb = if outputs.needs_aux() {
            frame.draw_aux(args.rasterizer.into())?
        } else {
            frame.draw_with(args.rasterizer.into())?
        };
        clock.lap("draw");
        outputs.write(&frame, &fb)?;
        clock.lap("resolve and write");
        return Ok(());
    }
    // Without supersampling, the fast path writes the 8-bit image itself.
    let (image, stages) = frame.render_timed(args.rasterizer.into())?;
    clock.lap("draw and resolve");
    if let Some(stages) = stages.filter(|_| args.timings) {
        print_stages(stages);
    }
    output::write_png(&args.output, &image)?;
    clock.lap("write PNG");
    Ok(())
}

pub(super) fn load_scene(input: &Path) -> Result<Scene, CliError> {
    let is_toml = input.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if !is_toml {
        if mesh::MeshFormat::of(input).is_none() {
            return Err(CliError::msg(format!(
                "{}: not a scene (.toml) or a mesh (.obj, .ply, .stl, .ply.gz, .stl.gz, .gltf, .glb)",
                input.display()
            )));
        }
        return Ok(Scene::for_mesh(input));
    }
    let bytes = std::fs::read(input)
        .map_err(|e| CliError::msg(format!("{}: cannot read scene file: {}", input.display(), mesh::io_reason(&e))))?;
    let text = String::from_utf8(bytes).map_err(|_| CliError::msg(format!("{}: not UTF-8 text", input.display())))?;
    Ok(parse_scene(input, &text).map_err(Error::from)?)
}

fn apply_overrides(scene: &mut Scene, args: &RenderArgs) {
    if let Some((w, h)) = args.size {
        scene.image.width = w;
        scene.image.height = h;
    }
    if let Some(s) = args.samples {
        scene.image.samples = s;
    }
    if let Some(g) = args.gamma {
        scene.image.gamma = g.gamma();
    }
    if let Some(c) = args.color {
        scene.color.spectral = matches!(c, ColorArg::Spectral);
    }
    if let Some(s) = args.shading {
        let shading = s.shading();
        scene.objects.iter_mut().for_each(|o| o.shading = shading);
    }
}

/// Each mesh file once, however many objects use it; warnings printed.
/// The files' lights light a scene without lights of its own, and
/// `camera` picks one of the files' cameras.
pub(super) fn load_meshes(scene: &mut Scene, camera: Option<&str>) -> Result<Meshes, CliError> {
    let mut warnings = Vec::new();
    let meshes = scene.load_meshes(&mut warnings).map_err(Error::from)?;
    warnings.iter().for_each(warn);
    scene.use_file_lights(&meshes);
    if let Some(which) = camera {
        scene.use_file_camera(&meshes, which).map_err(Error::from)?;
    }
    Ok(meshes)
}

/// The fast path's stages: of the frame just drawn, or with `--bench`, the
/// median of each stage over the timed frames.
fn print_stages(s: crate::raster::tiled::Stages) {
    let ms = |d: Duration| d.as_secs_f64() * 1000.0;
    eprintln!(
        "lumina:   vertex stage {:.1} ms, setup and binning {:.1} ms; rasterization {:.1} ms and shading {:.1} ms of processor time over the workers",
        ms(s.vertex),
        ms(s.setup_and_binning),
        ms(s.rasterization),
        ms(s.shading)
    );
}

/// The median of each stage over `frames` (a single frame's noise, on a
/// shared machine, is larger than most changes one wants to measure).
fn median_stages(frames: &[crate::raster::tiled::Stages]) -> crate::raster::tiled::Stages {
    use crate::raster::tiled::Stages;
    let median = |stage: fn(&Stages) -> Duration| {
        let mut v: Vec<Duration> = frames.iter().map(stage).collect();
        v.sort();
        let n = v.len();
        if n % 2 == 1 { v[n / 2] } else { (v[n / 2 - 1] + v[n / 2]) / 2 }
    };
    Stages {
        vertex: median(|s| s.vertex),
        setup_and_binning: median(|s| s.setup_and_binning),
        rasterization: median(|s| s.rasterization),
        shading: median(|s| s.shading),
    }
}

/// One warm-up frame, then `n` timed frames; prints the oracle's format.
/// With `--timings`: the median of each of the fast path's stages. With
/// `aux`, each frame is drawn with the extra outputs (resolving them per
/// pixel is, like the color's resolve, not in the time).
fn bench(frame: &Frame, n: u32, rasterizer: Rasterizer, timings: bool, aux: bool) -> Result<(), CliError> {
    // As a GL context keeps its framebuffer, frames after the first reuse it.
    let mut target = if aux { frame.aux_target()? } else { frame.target()? };
    frame.draw_into(rasterizer, &mut target);
    let mut ms = Vec::with_capacity(n as usize);
    let mut stages = Vec::with_capacity(n as usize);
    for _ in 0..n {
        let t0 = Instant::now();
        frame.draw_into(rasterizer, &mut target);
        std::hint::black_box(&target.framebuffer);
        ms.push(t0.elapsed().as_secs_f64() * 1000.0);
        stages.extend(target.stages());
    }
    let median = median(&mut ms);
    let (w, h) = frame.sample_grid();
    println!(
        "frame_ms median={median:.3} min={:.3} max={:.3} threads={} triangles={} pixels={}",
        ms[0],
        ms[ms.len() - 1],
        rayon::current_num_threads(),
        frame.triangles(),
        u64::from(w) * u64::from(h)
    );
    if timings && !stages.is_empty() {
        print_stages(median_stages(&stages));
    }
    Ok(())
}
