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
//! Outputs are named: `color` (8-bit, as the PNG the command line writes,
//! byte for byte; or with `linear=True`, float32 linear light, the mean of
//! each pixel's samples before clamping), and the extra outputs of the same
//! rasterization, as `lumina render --depth …` writes them
//! (`Framebuffer::resolve_aux`): `depth` (float32 H×W, the eye-space
//! distance along the view axis, inf for the background), `normals`
//! (float32 H×W×3, world space), `ids` and `triangle_ids` (uint32 H×W, the
//! object's and the triangle's index + 1, 0 for the background) and
//! `alpha` (float32 H×W, the share of covered samples).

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
pub const OUTPUTS: [&str; 6] = ["color", "depth", "normals", "ids", "triangle_ids", "alpha"];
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
    let aux = wanted.iter().any(|o| *o != "color");
    let draw = || -> Result<(Option<Color>, Option<lumina::framebuffer::PixelAux>), String> {
        let fail = |e: lumina::Error| match e {
            lumina::Error::Scene(e) if native.generated => without_lines(e, "").to_string(),
            e => e.to_string(),
        };
        let (frame, target) = native.kept(key);
        let frame = match frame {
            Some(frame) => frame,
            None => Arc::new(Frame::new(&s, &native.meshes).map_err(fail)?),
        };
        // A kept target serves if it has the extra outputs' planes where
        // they are asked for.
        let mut target = match target.filter(|t| !aux || t.framebuffer.aux.is_some()) {
            Some(target) => target,
            None => {
                let aux_bytes = if aux { frame.aux_bytes() } else { 0 };
                frame
                    .check_memory(frame.framebuffer_bytes() + aux_bytes, lumina::frame::available_memory())
                    .map_err(fail)?;
                if aux { frame.aux_target() } else { frame.target() }.map_err(fail)?
            }
        };
        frame.draw_into(Rasterizer::Tiled, &mut target);
        let color = wanted.contains(&"color").then(|| {
            if linear {
                Color::Linear(box_filter(&target.framebuffer, s.image.samples as usize))
            } else {
                Color::Bytes(target.framebuffer.resolve(s.image.samples, s.image.gamma).rgb)
            }
        });
        let planes = if aux { target.framebuffer.resolve_aux(s.image.samples) } else { None };
        native.keep(key, frame, target);
        Ok((color, planes))
    };
    let (color, planes) = py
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
    if let Some(p) = planes {
        let shape = [height, width];
        for name in &wanted {
            match *name {
                "depth" => out.set_item("depth", PyArray1::from_vec(py, p.depth.clone()).reshape(shape)?)?,
                "normals" => {
                    let flat: Vec<f32> = p.normal.iter().flatten().copied().collect();
                    out.set_item("normals", PyArray1::from_vec(py, flat).reshape([height, width, 3])?)?
                }
                "ids" => out.set_item("ids", PyArray1::from_vec(py, p.object.clone()).reshape(shape)?)?,
                "triangle_ids" => {
                    out.set_item("triangle_ids", PyArray1::from_vec(py, p.triangle.clone()).reshape(shape)?)?
                }
                "alpha" => out.set_item("alpha", PyArray1::from_vec(py, p.alpha.clone()).reshape(shape)?)?,
                _ => {}
            }
        }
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
            return Err(error(format!("outputs: '{name}' is unknown; supported: {}", OUTPUTS.join(", "))));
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
