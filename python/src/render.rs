//! `render`: a scene drawn to NumPy arrays, with the command line's
//! overrides.
//!
//! The overrides are `lumina render`'s: `size` sets the image's width and
//! height, `samples` the supersampling per axis, `shading` every object's
//! model, `threads` the worker threads (a pool of that many for the call;
//! by default rayon's global pool, one worker per core). The scene itself
//! is not changed: each call draws a copy with the overrides applied. The
//! frame placed for those overrides is kept in the scene (one at a time),
//! so that drawing a scene again at the same settings does not place its
//! meshes again.
//!
//! Outputs are named: `color` now (8-bit, as the PNG the command line
//! writes, byte for byte; or with `linear=True`, float32 linear light, the
//! mean of each pixel's samples before clamping). The names in
//! [`PLANNED_OUTPUTS`] are refused with a message saying which work; each
//! one added later is one more arm in [`render`] and one more key in the
//! dict returned.

use crate::scene::{FrameKey, PyScene, without_lines};
use crate::{error, guarded};
use lumina::scene::{MAX_SAMPLES, MAX_SIZE, Shading};
use lumina::{Frame, Rasterizer};
use numpy::PyArray1;
use numpy::prelude::*;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// The outputs `render` can give.
pub const OUTPUTS: [&str; 1] = ["color"];
/// Outputs known by name but not drawn yet.
pub const PLANNED_OUTPUTS: [&str; 3] = ["depth", "normals", "ids"];
/// The most worker threads a call may ask for.
const MAX_THREADS: i64 = 1024;

/// What one render gives back, before it becomes NumPy arrays.
enum Color {
    Bytes(Vec<u8>),
    Linear(Vec<f32>),
}

/// Renders `scene` (see `lumina.render`).
#[pyfunction]
#[pyo3(signature = (scene, *, size=None, shading=None, samples=None, outputs=vec!["color".to_string()], threads=None, linear=false))]
#[allow(clippy::too_many_arguments)]
pub fn render<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyScene>,
    size: Option<(i64, i64)>,
    shading: Option<String>,
    samples: Option<i64>,
    outputs: Vec<String>,
    threads: Option<i64>,
    linear: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let wanted = check_outputs(&outputs)?;
    let native = scene.get();
    let mut s = native.scene.clone();
    if let Some((w, h)) = size {
        let side = |v: i64| u32::try_from(v).ok().filter(|v| (1..=MAX_SIZE).contains(v));
        let (Some(w), Some(h)) = (side(w), side(h)) else {
            return Err(error(format!("size: ({w}, {h}) is not (width, height) with each side in 1..={MAX_SIZE}")));
        };
        (s.image.width, s.image.height) = (w, h);
    }
    if let Some(n) = samples {
        s.image.samples = u32::try_from(n)
            .ok()
            .filter(|n| (1..=MAX_SAMPLES).contains(n))
            .ok_or_else(|| error(format!("samples: {n} is out of range 1..={MAX_SAMPLES}")))?;
    }
    let shading = match shading {
        None => None,
        Some(name) => Some(
            Shading::ALL
                .into_iter()
                .find(|m| m.name() == name)
                .ok_or_else(|| error(format!("shading: unknown model '{name}' (expected flat, gouraud or phong)")))?,
        ),
    };
    if let Some(model) = shading {
        s.objects.iter_mut().for_each(|o| o.shading = model);
    }
    let key = FrameKey { width: s.image.width, height: s.image.height, samples: s.image.samples, shading };
    let pool = match threads {
        None => None,
        Some(n) if (1..=MAX_THREADS).contains(&n) => Some(n as usize),
        Some(n) => return Err(error(format!("threads: {n} is out of range 1..={MAX_THREADS}"))),
    };
    let (width, height) = (s.image.width as usize, s.image.height as usize);
    let draw = || -> Result<Option<Color>, String> {
        if !wanted.contains(&"color") {
            return Ok(None);
        }
        let fail = |e: lumina::Error| match e {
            lumina::Error::Scene(e) if native.generated => without_lines(e, "").to_string(),
            e => e.to_string(),
        };
        let (frame, target) = native.kept(key);
        let frame = match frame {
            Some(frame) => frame,
            None => Arc::new(Frame::new(&s, &native.meshes).map_err(fail)?),
        };
        let mut target = match target {
            Some(target) => target,
            None => {
                frame.check_memory(frame.framebuffer_bytes(), available_memory()).map_err(fail)?;
                frame.target().map_err(fail)?
            }
        };
        frame.draw_into(Rasterizer::Tiled, &mut target);
        let color = if linear {
            Color::Linear(box_filter(&target.framebuffer, s.image.samples as usize))
        } else {
            Color::Bytes(target.framebuffer.resolve(s.image.samples, s.image.gamma).rgb)
        };
        native.keep(key, frame, target);
        Ok(Some(color))
    };
    let color = py
        .detach(|| {
            guarded(|| match pool {
                None => draw(),
                Some(n) => rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| format!("cannot start {n} worker threads: {e}"))?
                    .install(draw),
            })
        })
        .map_err(error)?;
    let out = PyDict::new(py);
    match color {
        Some(Color::Bytes(rgb)) => out.set_item("color", PyArray1::from_vec(py, rgb).reshape([height, width, 3])?)?,
        Some(Color::Linear(rgb)) => out.set_item("color", PyArray1::from_vec(py, rgb).reshape([height, width, 3])?)?,
        None => {}
    }
    Ok(out)
}

/// The outputs asked for, each known and drawable, none twice.
fn check_outputs(outputs: &[String]) -> PyResult<Vec<&'static str>> {
    if outputs.is_empty() {
        return Err(error(format!("outputs: empty; give at least one of {}", OUTPUTS.join(", "))));
    }
    let mut wanted = Vec::new();
    for name in outputs {
        let Some(known) = OUTPUTS.iter().find(|o| **o == name) else {
            let why = if PLANNED_OUTPUTS.contains(&name.as_str()) { "is not supported yet" } else { "is unknown" };
            return Err(error(format!("outputs: '{name}' {why}; supported: {}", OUTPUTS.join(", "))));
        };
        if wanted.contains(known) {
            return Err(error(format!("outputs: '{name}' is asked for twice")));
        }
        wanted.push(*known);
    }
    Ok(wanted)
}

/// Each pixel's mean of its `samples²` linear samples, not clamped:
/// `height × width × 3` floats, rows top to bottom.
fn box_filter(fb: &lumina::Framebuffer, samples: usize) -> Vec<f32> {
    let (fw, s) = (fb.width as usize, samples);
    let (w, h) = (fw / s, fb.height as usize / s);
    let scale = 1.0 / (s * s) as f64;
    let mut out = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f64; 3];
            for sy in 0..s {
                let row = (y * s + sy) * fw;
                for sx in 0..s {
                    let c = fb.color[row + x * s + sx];
                    sum[0] += f64::from(c.r);
                    sum[1] += f64::from(c.g);
                    sum[2] += f64::from(c.b);
                }
            }
            out.extend(sum.map(|v| (v * scale) as f32));
        }
    }
    out
}

/// The kernel's `MemAvailable` (8 GiB where it cannot be read), as the
/// command line checks a render against it.
fn available_memory() -> u64 {
    let fallback = 8 << 30;
    let Ok(info) = std::fs::read_to_string("/proc/meminfo") else {
        return fallback;
    };
    info.lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .map_or(fallback, |kb| kb * 1024)
}
