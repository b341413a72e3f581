//! `lumina batch MANIFEST -o OUT_DIR`: many objects, many views each, for
//! datasets. Each object of the manifest ([`manifest`]) that is this
//! process's share ([`shard`]) gets `OUT_DIR/<id>/` with one image per view
//! ([`rig`]), its extra outputs, `transforms.json` and `cameras.json`
//! ([`cameras`]), and last `meta.json`, the mark that the object is
//! complete: a rerun skips the objects whose `meta.json` matches the
//! settings and whose files are all there. Every file is written under a
//! temporary name and renamed into place.
//!
//! Two stages run side by side: a loader thread reads the next object's
//! files and places its frame while the current one is drawn, one view
//! after another from the same placed geometry (the camera moved, one
//! target kept). A failing object is recorded in `status-<I>-of-<N>.jsonl`
//! and skipped; Ctrl-C or SIGTERM ends the batch after the file being
//! written, and the object being drawn is left without its `meta.json`.

mod cameras;
mod manifest;
mod rig;
mod shard;

use super::outputs::write_extra;
use super::render::{GammaArg, ShadingArg, load_scene, parse_size};
use super::{CliError, INTERRUPTED, STOPS_ON_INTERRUPT, warn};
use crate::frame::{Frame, available_memory};
use crate::mesh::Meshes;
use crate::output;
use crate::output::formats::{self, Kind, Options};
use crate::raster::Rasterizer;
use crate::scene::{Gamma, MAX_SAMPLES, Scene, Shading};
use clap::{Args, ValueEnum};
use manifest::Entry;
use rig::Rig;
use serde::Serialize;
use shard::Shard;
use std::io::{IsTerminal, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

#[derive(Debug, Args)]
pub(super) struct BatchArgs {
    /// The objects: a text file with one mesh or scene path per line, or
    /// JSONL (.jsonl) with {"id", "path", "scene"} per line; paths are
    /// relative to the manifest.
    manifest: PathBuf,
    /// The folder for OUT_DIR/ID/ and the status records (created if
    /// needed).
    #[arg(short, long, value_name = "OUT_DIR")]
    output: PathBuf,
    /// The image size of every view.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "512x512")]
    size: (u32, u32),
    /// Override every object's shading model.
    #[arg(long, value_enum)]
    shading: Option<ShadingArg>,
    /// Override the supersampling per axis (1..=8).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SAMPLES)))]
    samples: Option<u32>,
    /// Override the output encoding.
    #[arg(long, value_enum)]
    gamma: Option<GammaArg>,
    /// Views per object (default 12; a rig file gives its own).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    views: Option<u32>,
    /// Where the views look from: `orbit` (rings at --elevations), `sphere`
    /// (a Fibonacci sphere turned by --seed), or a JSON file of cameras.
    #[arg(long, value_name = "orbit|sphere|FILE.json", default_value = "orbit")]
    rig: String,
    /// The orbit's rings, degrees above the xz-plane; the views are shared
    /// out over them in order.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "30", allow_hyphen_values = true)]
    elevations: Vec<f64>,
    /// The sphere rig's seed.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// The lights (the headlight of a bare mesh, or a scene's lights) move
    /// with the camera, or stay in the world where the scene puts them.
    #[arg(long, value_enum, default_value = "camera")]
    lights: LightsArg,
    /// What each view writes: color (always, NNN.png), depth, normals
    /// (world space), ids, triangle-ids (depth_NNN.EXT, …).
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "color")]
    outputs: Vec<OutputArg>,
    /// The extra outputs' format (npy, exr, png, pfm).
    #[arg(long, value_name = "EXT", default_value = "npy")]
    outputs_format: String,
    /// This process's share: the objects at manifest positions p with
    /// p mod N = I. Default: from SLURM_ARRAY_TASK_ID (with
    /// SLURM_ARRAY_TASK_COUNT or _MIN/_MAX), or from JOB_COMPLETION_INDEX
    /// with --shard-count; else every object.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// The number of shards, for JOB_COMPLETION_INDEX (a Kubernetes
    /// Indexed Job's completions).
    #[arg(long, value_name = "N")]
    shard_count: Option<u64>,
    /// Give up an object that takes longer (loading and drawing), checked
    /// between views.
    #[arg(long, value_name = "SECONDS")]
    timeout_s: Option<f64>,
    /// Give up an object with more triangles, before its frame is placed.
    #[arg(long, value_name = "N")]
    max_triangles: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
enum LightsArg {
    Camera,
    World,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
enum OutputArg {
    Color,
    Depth,
    Normals,
    Ids,
    TriangleIds,
}

/// What decides an object's files: written into its `meta.json`, and
/// compared on a rerun.
#[derive(Serialize)]
struct Settings {
    size: [u32; 2],
    shading: Option<String>,
    samples: Option<u32>,
    gamma: Option<String>,
    views: usize,
    rig: String,
    elevations: Option<Vec<f64>>,
    seed: Option<u64>,
    lights: LightsArg,
    outputs: Vec<OutputArg>,
    outputs_format: Option<String>,
}

/// Everything the batch reads besides the manifest, checked before
/// anything is drawn.
struct Plan {
    out: PathBuf,
    manifest: PathBuf,
    size: (u32, u32),
    shading: Option<Shading>,
    samples: Option<u32>,
    gamma: Option<Gamma>,
    views: Vec<rig::View>,
    lights_follow: bool,
    /// The extra outputs: their kinds, names (`depth`) and whether ids
    /// are the triangles'.
    extra: Vec<(Kind, &'static str, bool)>,
    /// The extra outputs' extension.
    extra_format: String,
    digits: usize,
    timeout_s: Option<f64>,
    max_triangles: Option<u64>,
    settings: serde_json::Value,
}

impl Plan {
    fn color_file(&self, k: usize) -> String {
        format!("{k:0w$}.png", w = self.digits)
    }

    /// View `k`'s extra outputs: `depth_007.npy`, …
    fn extra_files(&self, k: usize) -> Vec<(Kind, String, bool)> {
        let name = |stem: &str| format!("{stem}_{k:0w$}.{}", self.extra_format, w = self.digits);
        self.extra.iter().map(|(kind, stem, t)| (*kind, name(stem), *t)).collect()
    }

    /// Every file of a complete object but `meta.json`.
    fn files(&self) -> Vec<String> {
        let mut files = Vec::new();
        for k in 0..self.views.len() {
            files.push(self.color_file(k));
            files.extend(self.extra_files(k).into_iter().map(|(_, f, _)| f));
        }
        files.extend(["transforms.json".to_string(), "cameras.json".to_string()]);
        files
    }
}

fn plan(args: &BatchArgs) -> Result<Plan, CliError> {
    let rig = match args.rig.as_str() {
        "orbit" => {
            if args.elevations.is_empty() || args.elevations.iter().any(|e| !(-90.0..=90.0).contains(e)) {
                return Err(CliError::msg("--elevations: each ring's elevation is in -90..=90 degrees"));
            }
            Rig::Orbit(args.elevations.clone())
        }
        "sphere" => Rig::Sphere(args.seed),
        file => Rig::File(rig::read_file(Path::new(file)).map_err(CliError::msg)?),
    };
    let n = match (rig.fixed_views(), args.views) {
        (Some(n), Some(v)) if n != v as usize => {
            return Err(CliError::msg(format!("--views {v}: the rig {} has {n} views", args.rig)));
        }
        (Some(n), _) => n,
        (None, v) => v.unwrap_or(12) as usize,
    };
    if let Rig::Orbit(e) = &rig
        && e.len() > n
    {
        return Err(CliError::msg(format!("--elevations gives {} rings for {n} views: some would be empty", e.len())));
    }
    let mut extra = Vec::new();
    let mut outputs = vec![OutputArg::Color];
    for o in &args.outputs {
        if outputs.contains(o) && *o != OutputArg::Color {
            return Err(CliError::msg(format!("--outputs names {o:?} twice")));
        }
        let (kind, stem, triangles) = match o {
            OutputArg::Color => continue,
            OutputArg::Depth => (Kind::Depth, "depth", false),
            OutputArg::Normals => (Kind::Normals, "normals", false),
            OutputArg::Ids => (Kind::Ids, "ids", false),
            OutputArg::TriangleIds => (Kind::Ids, "triangle-ids", true),
        };
        let sample = format!("{stem}.{}", args.outputs_format);
        formats::check(Path::new(&sample), kind).map_err(|e| CliError::msg(format!("--outputs-format: {e}")))?;
        extra.push((kind, stem, triangles));
        outputs.push(*o);
    }
    if let Some(t) = args.timeout_s
        && !(t.is_finite() && t > 0.0)
    {
        return Err(CliError::msg(format!("--timeout-s must be above 0, got {t}")));
    }
    let views = rig.views(n);
    let settings = Settings {
        size: [args.size.0, args.size.1],
        shading: args.shading.map(|s| format!("{s:?}").to_lowercase()),
        samples: args.samples,
        gamma: args.gamma.map(|g| format!("{g:?}").to_lowercase()),
        views: n,
        rig: args.rig.clone(),
        elevations: matches!(rig, Rig::Orbit(_)).then(|| args.elevations.clone()),
        seed: matches!(rig, Rig::Sphere(_)).then_some(args.seed),
        lights: args.lights,
        outputs,
        outputs_format: (!extra.is_empty()).then(|| args.outputs_format.clone()),
    };
    Ok(Plan {
        out: args.output.clone(),
        manifest: args.manifest.clone(),
        size: args.size,
        shading: args.shading.map(ShadingArg::shading),
        samples: args.samples,
        gamma: args.gamma.map(GammaArg::gamma),
        digits: (n.saturating_sub(1)).to_string().len().max(3),
        views,
        lights_follow: args.lights == LightsArg::Camera,
        extra,
        extra_format: args.outputs_format.clone(),
        timeout_s: args.timeout_s,
        max_triangles: args.max_triangles,
        settings: serde_json::to_value(settings).map_err(|e| CliError::msg(e.to_string()))?,
    })
}

/// `meta.json`.
#[derive(Serialize)]
struct Meta<'a> {
    id: &'a str,
    source: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    scene: Option<&'a serde_json::Map<String, serde_json::Value>>,
    lumina: &'static str,
    triangles: usize,
    bounds: Bounds,
    settings: &'a serde_json::Value,
    files: Vec<String>,
}

#[derive(Serialize)]
struct Bounds {
    min: [f64; 3],
    max: [f64; 3],
}

/// One line of `status-<I>-of-<N>.jsonl`.
#[derive(Serialize)]
struct Record<'a> {
    id: &'a str,
    source: &'a str,
    status: &'static str,
    reason: Option<String>,
    seconds: f64,
    views: usize,
}

/// Whether `dir` holds the complete object of `entry` as `plan` makes it:
/// its `meta.json` says so, and every file it lists is there.
fn complete(dir: &Path, entry: &Entry, plan: &Plan) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("meta.json")) else { return false };
    let Ok(meta) = serde_json::from_str::<serde_json::Value>(&text) else { return false };
    let scene = entry.scene.as_ref().map(|s| serde_json::Value::Object(s.clone()));
    let files = plan.files();
    meta["id"] == entry.id.as_str()
        && meta["source"] == entry.source.as_str()
        && meta.get("scene") == scene.as_ref()
        && meta["lumina"] == env!("CARGO_PKG_VERSION")
        && meta["settings"] == plan.settings
        && meta["files"].as_array().is_some_and(|f| f.len() == files.len() && f.iter().zip(&files).all(|(a, b)| a == b))
        && files.iter().all(|f| dir.join(f).is_file())
}

/// What the loader hands the drawing stage.
enum Prepared {
    /// Complete from an earlier run.
    Skip,
    /// Placed, after `load` of loading (what the object's time-out counts,
    /// not its wait for the drawing stage).
    Ready {
        frame: Box<Frame>,
        load: Duration,
    },
    Failed {
        reason: String,
        load: Duration,
    },
}

/// The scene of `entry`: its file, or a bare mesh with the JSONL line's
/// tables laid over the defaults.
fn scene_of(entry: &Entry, manifest: &Path) -> Result<Scene, String> {
    let Some(tables) = &entry.scene else { return load_scene(&entry.path).map_err(|e| e.to_string()) };
    if entry.path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml")) {
        return Err("\"scene\" tables go with a mesh path: a .toml scene has its own".into());
    }
    let mut doc = toml::Table::new();
    let mut object = toml::Table::new();
    object.insert("mesh".into(), toml::Value::String(entry.source.clone()));
    for (key, value) in tables {
        let value = toml::Value::try_from(value).map_err(|e| format!("\"scene\" {key}: {e}"))?;
        match key.as_str() {
            "object" => return Err("\"scene\" has no \"object\": the line's path is its one object".into()),
            "material" => {
                object.insert(key.clone(), value);
            }
            _ => {
                doc.insert(key.clone(), value);
            }
        }
    }
    doc.insert("object".into(), toml::Value::Array(vec![toml::Value::Table(object)]));
    let text = toml::to_string(&doc).map_err(|e| format!("\"scene\": {e}"))?;
    // Resolved against the manifest's folder, as the line's path is.
    crate::scene::parse_scene(manifest, &text).map_err(|e| {
        let key = e.key.map(|k| format!("{k}: ")).unwrap_or_default();
        format!("\"scene\" of line {}: {key}{}", entry.line, e.reason)
    })
}

/// Reads `entry`'s files and places its frame (the loader's stage).
fn prepare(entry: &Entry, plan: &Plan) -> Prepared {
    let started = Instant::now();
    if complete(&plan.out.join(&entry.id), entry, plan) {
        return Prepared::Skip;
    }
    let load = || -> Result<Frame, String> {
        let mut scene = scene_of(entry, &plan.manifest)?;
        (scene.image.width, scene.image.height) = plan.size;
        if let Some(s) = plan.samples {
            scene.image.samples = s;
        }
        if let Some(g) = plan.gamma {
            scene.image.gamma = g;
        }
        if let Some(s) = plan.shading {
            scene.objects.iter_mut().for_each(|o| o.shading = s);
        }
        for w in &scene.warnings {
            warn(format!("{}: {w}", entry.id));
        }
        let mut warnings = Vec::new();
        let meshes: Meshes = scene.load_meshes(&mut warnings).map_err(|e| e.to_string())?;
        for w in &warnings {
            warn(format!("{}: {w}", entry.id));
        }
        let triangles: u64 = meshes.values().map(|m| m.triangles.len() as u64).sum();
        if let Some(max) = plan.max_triangles
            && triangles > max
        {
            return Err(format!("{triangles} triangles, more than --max-triangles {max}"));
        }
        let frame = Frame::new(&scene, &meshes).map_err(|e| e.to_string())?;
        let bytes = frame.framebuffer_bytes() + if plan.extra.is_empty() { 0 } else { frame.aux_bytes() };
        frame.check_memory(bytes, available_memory()).map_err(|e| e.to_string())?;
        Ok(frame)
    };
    let result = catch_unwind(AssertUnwindSafe(load));
    let load = started.elapsed();
    match result {
        Ok(Ok(frame)) => Prepared::Ready { frame: Box::new(frame), load },
        Ok(Err(reason)) => Prepared::Failed { reason, load },
        Err(_) => Prepared::Failed { reason: "internal error (a panic, reported above)".into(), load },
    }
}

/// Why drawing an object stopped.
enum Stop {
    Failed(String),
    Interrupted,
}

/// Writes a file of the object through its temporary name.
fn write_json(path: &Path, value: &impl Serialize) -> Result<(), String> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    text.push('\n');
    output::write_file(path, "JSON", |w| w.write_all(text.as_bytes()).map_err(|e| e.to_string()))
        .map_err(|e| e.to_string())
}

/// Removes what an interrupted write left in `dir`: temporary files, and
/// the completion mark of an object about to be drawn again.
fn clear(dir: &Path) -> Result<(), String> {
    let why = |e: std::io::Error| format!("{}: {}", dir.display(), crate::mesh::io_reason(&e));
    std::fs::create_dir_all(dir).map_err(why)?;
    match std::fs::remove_file(dir.join("meta.json")) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(why(e)),
        _ => {}
    }
    for item in std::fs::read_dir(dir).map_err(why)? {
        let name = item.map_err(why)?.file_name();
        let name = name.to_string_lossy();
        if name.starts_with('.') && name.ends_with(".tmp") {
            let _ = std::fs::remove_file(dir.join(&*name));
        }
    }
    Ok(())
}

/// Draws every view of `entry` from `frame` and writes its files, its
/// `meta.json` last; the number of views drawn.
fn draw(entry: &Entry, frame: &mut Frame, started: Instant, plan: &Plan) -> Result<usize, Stop> {
    let dir = plan.out.join(&entry.id);
    clear(&dir).map_err(Stop::Failed)?;
    let (lo, hi) = frame.bounds();
    let (w, h) = plan.size;
    let fov_y = frame_fov(frame);
    let aspect = f64::from(w) / f64::from(h);
    let cams = plan
        .views
        .iter()
        .map(|v| rig::camera(v, lo, hi, fov_y, aspect, &entry.path))
        .collect::<Result<Vec<_>, _>>()
        .map_err(Stop::Failed)?;
    let aux = !plan.extra.is_empty();
    let mut target = if aux { frame.aux_target() } else { frame.target() }.map_err(|e| Stop::Failed(e.to_string()))?;
    let (mut cv, mut nerf) = (Vec::new(), Vec::new());
    for (k, cam) in cams.iter().enumerate() {
        if INTERRUPTED.load(Ordering::SeqCst) {
            return Err(Stop::Interrupted);
        }
        if let Some(t) = plan.timeout_s
            && started.elapsed().as_secs_f64() > t
        {
            return Err(Stop::Failed(format!("timed out: more than --timeout-s {t} after {k} views")));
        }
        frame.set_camera(*cam, plan.lights_follow);
        frame.draw_into(Rasterizer::Tiled, &mut target);
        let samples = frame.image.samples;
        let image = target.framebuffer.resolve(samples, frame.image.gamma);
        if aux {
            let pixels = target.framebuffer.resolve_aux(samples).expect("drawn with them");
            let files: Vec<(Kind, PathBuf, bool)> =
                plan.extra_files(k).into_iter().map(|(kind, f, t)| (kind, dir.join(f), t)).collect();
            write_extra(frame, &pixels, &files, false, Options::default()).map_err(|e| Stop::Failed(e.to_string()))?;
        }
        let file = plan.color_file(k);
        output::write_png(&dir.join(&file), &image).map_err(|e| Stop::Failed(e.to_string()))?;
        cv.push(cameras::opencv(cam, fov_y, w, h, file.clone()));
        nerf.push(cameras::nerf_frame(cam, file));
    }
    write_json(&dir.join("transforms.json"), &cameras::nerf(fov_y, w, h, nerf)).map_err(Stop::Failed)?;
    write_json(&dir.join("cameras.json"), &cameras::CvCameras { width: w, height: h, views: cv })
        .map_err(Stop::Failed)?;
    let meta = Meta {
        id: &entry.id,
        source: &entry.source,
        scene: entry.scene.as_ref(),
        lumina: env!("CARGO_PKG_VERSION"),
        triangles: frame.triangles(),
        bounds: Bounds { min: lo.to_array(), max: hi.to_array() },
        settings: &plan.settings,
        files: plan.files(),
    };
    write_json(&dir.join("meta.json"), &meta).map_err(Stop::Failed)?;
    Ok(cams.len())
}

/// The vertical field of view of the frame's own camera, in degrees: what
/// the views keep (45 for a bare mesh).
fn frame_fov(frame: &Frame) -> f64 {
    let m = frame.camera.clip_from_view;
    if m.z_axis.w != 0.0 { (2.0 * (1.0 / m.y_axis.y).atan()).to_degrees() } else { 45.0 }
}

/// The status records, appended one whole line per write.
struct Status {
    file: std::fs::File,
}

impl Status {
    fn open(path: &Path) -> Result<Status, CliError> {
        let why = |e: std::io::Error| CliError::msg(format!("{}: {}", path.display(), crate::mesh::io_reason(&e)));
        let mut file = std::fs::OpenOptions::new().create(true).append(true).read(true).open(path).map_err(why)?;
        // A line cut short by a killed process ends before the next.
        let len = file.metadata().map_err(why)?.len();
        if len > 0 {
            use std::io::{Read, Seek, SeekFrom};
            let mut last = [0u8];
            file.seek(SeekFrom::Start(len - 1)).map_err(why)?;
            file.read_exact(&mut last).map_err(why)?;
            if last[0] != b'\n' {
                file.write_all(b"\n").map_err(why)?;
            }
        }
        Ok(Status { file })
    }

    fn record(&mut self, r: &Record) -> Result<(), CliError> {
        let mut line = serde_json::to_string(r).map_err(|e| CliError::msg(e.to_string()))?;
        line.push('\n');
        self.file.write_all(line.as_bytes()).map_err(CliError::from)
    }
}

/// A bar on a terminal, a line per object otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    total: usize,
    done: usize,
}

impl Progress {
    fn new(total: usize) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = indicatif::ProgressBar::new(total as u64);
            let style =
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} objects, {per_sec}, ETA {eta} {msg}")
                    .expect("a valid template");
            bar.set_style(style);
            bar
        });
        Progress { bar, total, done: 0 }
    }

    fn object(&mut self, id: &str, status: &str, detail: &str) {
        self.done += 1;
        match &self.bar {
            Some(bar) => {
                if status == "failed" {
                    bar.println(format!("lumina: batch: {id} failed: {detail}"));
                }
                bar.set_position(self.done as u64);
            }
            None => eprintln!("lumina: batch: [{}/{}] {id} {status}{detail}", self.done, self.total),
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Runs the batch; `Ok(false)` if some object failed.
pub(super) fn run(args: BatchArgs) -> Result<bool, CliError> {
    let plan = plan(&args)?;
    let entries = manifest::read(&args.manifest)?;
    let shard =
        shard::resolve(args.shard.as_deref(), args.shard_count, |k| std::env::var(k).ok()).map_err(CliError::msg)?;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        builder = builder.num_threads(n as usize);
    }
    let pool = builder.build().map_err(|e| CliError::msg(format!("cannot start worker threads: {e}")))?;
    std::fs::create_dir_all(&plan.out).map_err(|e| {
        CliError::msg(format!("{}: cannot create the folder: {}", plan.out.display(), crate::mesh::io_reason(&e)))
    })?;
    let mine: Vec<&Entry> = entries.iter().enumerate().filter(|(p, _)| shard.takes(*p)).map(|(_, e)| e).collect();
    STOPS_ON_INTERRUPT.store(true, Ordering::SeqCst);
    let status = Status::open(&plan.out.join(format!("status-{}.jsonl", shard.name())))?;
    batch(&plan, &mine, shard, status, &pool)
}

#[derive(Default)]
struct Counts {
    ok: usize,
    skipped: usize,
    failed: usize,
    views: usize,
}

fn batch(
    plan: &Plan,
    mine: &[&Entry],
    shard: Shard,
    mut status: Status,
    pool: &rayon::ThreadPool,
) -> Result<bool, CliError> {
    let start = Instant::now();
    let mut counts = Counts::default();
    let mut progress = Progress::new(mine.len());
    let mut interrupted_at: Option<&str> = None;
    std::thread::scope(|s| -> Result<(), CliError> {
        let (tx, rx) = std::sync::mpsc::sync_channel::<Prepared>(0);
        s.spawn(move || {
            for entry in mine {
                if INTERRUPTED.load(Ordering::SeqCst) {
                    break;
                }
                if tx.send(pool.install(|| prepare(entry, plan))).is_err() {
                    break;
                }
            }
        });
        for (entry, prepared) in mine.iter().zip(rx.iter()) {
            // Both stages call into the pool from threads of their own, so
            // that neither holds a worker while it waits for the other.
            let (state, reason, seconds, views) = match prepared {
                Prepared::Skip => ("skipped", Some("complete".to_string()), 0.0, 0),
                Prepared::Failed { reason, load } => {
                    let _ = std::fs::remove_dir_all(plan.out.join(&entry.id));
                    ("failed", Some(reason), load.as_secs_f64(), 0)
                }
                Prepared::Ready { mut frame, load } => {
                    let started = Instant::now().checked_sub(load).unwrap_or_else(Instant::now);
                    let timed_out = plan.timeout_s.filter(|t| started.elapsed().as_secs_f64() > *t);
                    let result =
                        match timed_out {
                            Some(t) => Err(Stop::Failed(format!("timed out: more than --timeout-s {t} to load"))),
                            None => catch_unwind(AssertUnwindSafe(|| {
                                pool.install(|| draw(entry, &mut frame, started, plan))
                            }))
                            .unwrap_or_else(|_| Err(Stop::Failed("internal error (a panic, reported above)".into()))),
                        };
                    match result {
                        Ok(views) => ("ok", None, started.elapsed().as_secs_f64(), views),
                        Err(Stop::Interrupted) => {
                            interrupted_at = Some(&entry.id);
                            break;
                        }
                        Err(Stop::Failed(reason)) => {
                            // What was written of it is of no use.
                            let _ = std::fs::remove_dir_all(plan.out.join(&entry.id));
                            ("failed", Some(reason), started.elapsed().as_secs_f64(), 0)
                        }
                    }
                }
            };
            match state {
                "ok" => counts.ok += 1,
                "skipped" => counts.skipped += 1,
                _ => counts.failed += 1,
            }
            counts.views += views;
            let seconds = (seconds * 1000.0).round() / 1000.0;
            let detail = match (&reason, state) {
                (Some(r), "failed") => format!(": {r}"),
                (_, "ok") => format!(", {views} views, {seconds:.2} s"),
                _ => String::new(),
            };
            status.record(&Record { id: &entry.id, source: &entry.source, status: state, reason, seconds, views })?;
            progress.object(&entry.id, state, &detail);
            if INTERRUPTED.load(Ordering::SeqCst) {
                break;
            }
        }
        drop(rx);
        Ok(())
    })?;
    progress.finish();
    let secs = start.elapsed().as_secs_f64();
    let done = counts.ok + counts.skipped + counts.failed;
    let summary = format!(
        "lumina batch: shard {} of {}: {done} of {} objects: {} ok, {} skipped, {} failed; {} views in {secs:.2} s: {:.2} objects/s, {:.1} views/s",
        shard.index,
        shard.count,
        mine.len(),
        counts.ok,
        counts.skipped,
        counts.failed,
        counts.views,
        counts.ok as f64 / secs.max(1e-9),
        counts.views as f64 / secs.max(1e-9),
    );
    if INTERRUPTED.load(Ordering::SeqCst) {
        let left = interrupted_at.map(|id| format!("; {id} was left incomplete, a rerun draws it")).unwrap_or_default();
        return Err(CliError::msg(format!("interrupted: {summary}{left}")));
    }
    println!("{summary}");
    Ok(counts.failed == 0)
}
