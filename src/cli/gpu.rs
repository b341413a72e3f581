//! `lumina render --backend gpu` and the GPU half of `lumina info`.

use super::CliError;
use super::timing::{Stopwatch, median};
use crate::frame::Frame;
use crate::framebuffer::resolve;
use crate::gpu::Gpu;
use crate::output;
use std::path::Path;
use std::time::Instant;

/// Draws `frame` on the GPU (after `bench` timed frames, if asked) and
/// writes the PNG.
pub(super) fn render(frame: &Frame, bench: Option<u32>, out: &Path, mut clock: Stopwatch) -> Result<(), CliError> {
    let gpu = Gpu::new()?;
    clock.lap("open the GPU device");
    let on_gpu = gpu.upload(frame)?;
    clock.lap("upload");
    if let Some(n) = bench {
        // One warm-up frame (pipelines, first-touch memory), then n.
        on_gpu.draw()?;
        let (mut wall, mut device, mut readback) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..n {
            let t = on_gpu.draw()?;
            wall.push(t.wall.as_secs_f64() * 1000.0);
            device.extend(t.device.map(|d| d.as_secs_f64() * 1000.0));
            let t0 = Instant::now();
            std::hint::black_box(on_gpu.read()?);
            readback.push(t0.elapsed().as_secs_f64() * 1000.0);
        }
        let (w, h) = frame.sample_grid();
        let range = |v: &mut Vec<f64>| format!("median={:.3} min={:.3} max={:.3}", median(v), v[0], v[v.len() - 1]);
        println!(
            "frame_ms {} backend=gpu triangles={} pixels={}",
            range(&mut wall),
            on_gpu.triangles(),
            u64::from(w) * u64::from(h)
        );
        if !device.is_empty() {
            println!("gpu_pass_ms {}", range(&mut device));
        }
        println!("readback_ms {}", range(&mut readback));
        println!("adapter: {}", gpu.adapter().name);
        clock.lap("bench");
    }
    on_gpu.draw()?;
    clock.lap("draw");
    let samples = on_gpu.read()?;
    clock.lap("read back");
    let (w, h) = frame.sample_grid();
    let image = resolve(&samples, w, h, frame.image.samples, frame.image.gamma);
    clock.lap("resolve");
    output::write_png(out, &image)?;
    clock.lap("write PNG");
    Ok(())
}

/// The adapters, one line each.
pub(super) fn adapters() -> String {
    let all = crate::gpu::adapters();
    if all.is_empty() {
        return format!("  {}\n", crate::gpu::NO_ADAPTER);
    }
    all.iter()
        .map(|a| format!("  {}: backend {}, type {}, driver {}\n", a.name, a.backend, a.device_type, a.driver))
        .collect()
}
