//! A frame uploaded to the device: its buffers, its bind groups, its
//! target; drawn, timed and read back.

use super::pack::{self, Chunk};
use super::{COLOR_FORMAT, DEPTH_FORMAT, Gpu, PipelineKey, gpu_error, uses_index_buffer};
use crate::Error;
use crate::frame::Frame;
use crate::framebuffer::{Image, Samples, resolve};
use crate::lighting::Color;
use crate::scene::{ImageSettings, Interpolation};
use std::time::{Duration, Instant};
use wgpu::util::DeviceExt;

/// A frame on the device, drawn as often as asked.
pub struct GpuFrame<'g> {
    gpu: &'g Gpu,
    scene: wgpu::BindGroup,
    draws: Vec<Draw>,
    color: wgpu::Texture,
    depth: wgpu::TextureView,
    /// The sample grid: the image times the supersampling.
    grid: (u32, u32),
    image: ImageSettings,
    timer: Option<Timer>,
    triangles: usize,
}

/// One chunk of one object: a draw call.
struct Draw {
    pipeline: wgpu::RenderPipeline,
    group: wgpu::BindGroup,
    /// The vertex and index buffers, for an indexed draw.
    indexed: Option<(wgpu::Buffer, wgpu::Buffer)>,
    /// Corners: three per triangle.
    corners: u32,
}

/// Timestamps around the render pass.
struct Timer {
    queries: wgpu::QuerySet,
    resolved: wgpu::Buffer,
    read: wgpu::Buffer,
}

/// How long one frame took.
#[derive(Clone, Copy, Debug)]
pub struct GpuTimes {
    /// The render pass on the device, from its timestamps (where the
    /// device has them).
    pub device: Option<Duration>,
    /// From the submission to the device saying it is done, as the host
    /// waits.
    pub wall: Duration,
}

/// A scope catching validation and out-of-memory errors, turned into an
/// [`Error`] naming `what`.
fn scoped<T>(gpu: &Gpu, what: &str, f: impl FnOnce() -> T) -> Result<T, Error> {
    let memory = gpu.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let out = f();
    let v = pollster::block_on(validation.pop());
    let m = pollster::block_on(memory.pop());
    if let Some(e) = m.or(v) {
        return Err(gpu_error(what, e));
    }
    gpu.reported()?;
    Ok(out)
}

impl<'g> GpuFrame<'g> {
    pub(super) fn new(gpu: &'g Gpu, frame: &Frame) -> Result<GpuFrame<'g>, Error> {
        let grid = frame.sample_grid();
        let max = gpu.limits.max_texture_dimension_2d;
        if grid.0 > max || grid.1 > max {
            return Err(Error::Gpu(format!(
                "the {}×{} sample grid (the image times samples = {}) is larger than {}'s largest texture, {max}×{max}: \
                 lower the size or the samples, or use --backend cpu",
                grid.0, grid.1, frame.image.samples, gpu.info.name
            )));
        }
        let textures = pack::Textures::new(&frame.objects);
        let bytes = textures.bytes.len() as u64;
        if bytes > gpu.max_buffer() {
            return Err(Error::Gpu(format!(
                "the scene's textures and their mip levels take {bytes} bytes, more than {}'s largest storage buffer, \
                 {} bytes: use smaller textures or --backend cpu",
                gpu.info.name,
                gpu.max_buffer()
            )));
        }
        scoped(gpu, "cannot upload the scene", || GpuFrame::upload(gpu, frame, grid, &textures))
    }

    fn upload(gpu: &'g Gpu, frame: &Frame, grid: (u32, u32), textures: &pack::Textures) -> GpuFrame<'g> {
        let device = &gpu.device;
        let buffer = |label: &str, bytes: &[u8], usage: wgpu::BufferUsages| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents: bytes, usage })
        };
        let storage = wgpu::BufferUsages::STORAGE;
        let env = buffer("env", &pack::env(frame), wgpu::BufferUsages::UNIFORM);
        let lights = buffer("lights", &pack::lights(frame), storage);
        let tables = pack::Tables::new(&frame.objects);
        let table_buffer = buffer("fresnel tables", &tables.bytes, storage);
        let texture_buffer = buffer("textures", &textures.bytes, storage);
        let scene = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &gpu.layouts.scene,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: env.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: lights.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: table_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: texture_buffer.as_entire_binding() },
            ],
        });

        let max = gpu.max_buffer();
        let mut draws = Vec::new();
        for g in &frame.objects {
            if g.triangles.is_empty() {
                continue;
            }
            let colored = !g.colors.is_empty();
            let key = PipelineKey {
                shading: g.shading,
                screen_linear: g.interpolation == Interpolation::Screen,
                cull: g.cull,
                colored,
                textured: !g.uvs.is_empty(),
                masked: g.materials.iter().any(|m| m.alpha_cutoff.is_some()),
            };
            let pipeline = gpu.pipeline(key);
            let (materials, light_terms) = pack::materials(g, &tables, textures);
            let materials = buffer("materials", &materials, storage);
            let light_terms = buffer("light terms", &light_terms, storage);
            let vertex_bytes =
                if colored { (16 * g.vertex_terms.stride as u64).max(pack::VERTEX_BYTES) } else { pack::VERTEX_BYTES };
            let max_vertices = (max / vertex_bytes).max(3) as usize;
            let max_triangles = (max / 12).max(1) as usize;
            let indexed = uses_index_buffer(g.shading, colored);
            for chunk in pack::chunks(g, max_vertices, max_triangles) {
                draws.push(Self::chunk(gpu, g, &chunk, &materials, &light_terms, pipeline.clone(), indexed));
            }
        }

        let target = |label: &str, format: wgpu::TextureFormat, usage: wgpu::TextureUsages| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width: grid.0, height: grid.1, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
                texture_binding_view_dimension: None,
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let color = target("color", COLOR_FORMAT, attachment | wgpu::TextureUsages::COPY_SRC);
        let depth = target("depth", DEPTH_FORMAT, attachment).create_view(&Default::default());
        let timer = gpu.timestamps.then(|| Timer {
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("frame"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolved: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamps"),
                size: 16,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            read: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamps read"),
                size: 16,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
        });
        GpuFrame { gpu, scene, draws, color, depth, grid, image: frame.image, timer, triangles: frame.triangles() }
    }

    fn chunk(
        gpu: &Gpu,
        g: &crate::pipeline::geometry::ObjectGeometry,
        chunk: &Chunk,
        materials: &wgpu::Buffer,
        light_terms: &wgpu::Buffer,
        pipeline: wgpu::RenderPipeline,
        indexed: bool,
    ) -> Draw {
        use wgpu::BufferUsages as U;
        let device = &gpu.device;
        let buffer = |label: &str, bytes: &[u8], usage: U| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents: bytes, usage })
        };
        let vertices = buffer("vertices", &pack::vertices(g, chunk), U::STORAGE | U::VERTEX);
        let indices = buffer("indices", &pack::indices(chunk), U::STORAGE | U::INDEX);
        let vertex_terms = buffer("vertex terms", &pack::vertex_terms(g, chunk), U::STORAGE);
        let uvs = buffer("texture coordinates", &pack::uvs(g, chunk), U::STORAGE);
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object"),
            layout: &gpu.layouts.object,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: materials.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light_terms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: vertex_terms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: vertices.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: indices.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 5, resource: uvs.as_entire_binding() },
            ],
        });
        let corners = 3 * chunk.triangles.len() as u32;
        Draw { pipeline, group, indexed: indexed.then_some((vertices, indices)), corners }
    }

    /// Triangles over all objects, as [`Frame::triangles`] counts them.
    pub fn triangles(&self) -> usize {
        self.triangles
    }

    /// Draw calls: one per chunk of each object with triangles.
    pub fn draws(&self) -> usize {
        self.draws.len()
    }

    /// Draws the frame into its target and waits for the device.
    pub fn draw(&self) -> Result<GpuTimes, Error> {
        let gpu = self.gpu;
        let device = &gpu.device;
        let c = self.image.background;
        let mut encoder = device.create_command_encoder(&Default::default());
        let view = self.color.create_view(&Default::default());
        scoped(gpu, "cannot draw the frame", || {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: f64::from(c.r),
                            g: f64::from(c.g),
                            b: f64::from(c.b),
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                timestamp_writes: self.timer.as_ref().map(|t| wgpu::RenderPassTimestampWrites {
                    query_set: &t.queries,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: Some(1),
                }),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.scene, &[]);
            for d in &self.draws {
                pass.set_pipeline(&d.pipeline);
                pass.set_bind_group(1, &d.group, &[]);
                match &d.indexed {
                    Some((vertices, indices)) => {
                        pass.set_vertex_buffer(0, vertices.slice(..));
                        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                        pass.draw_indexed(0..d.corners, 0, 0..1);
                    }
                    None => pass.draw(0..d.corners, 0..1),
                }
            }
        })?;
        if let Some(t) = &self.timer {
            encoder.resolve_query_set(&t.queries, 0..2, &t.resolved, 0);
            encoder.copy_buffer_to_buffer(&t.resolved, 0, &t.read, 0, 16);
        }
        let t0 = Instant::now();
        gpu.queue.submit([encoder.finish()]);
        self.wait()?;
        let wall = t0.elapsed();
        let device_time = match &self.timer {
            Some(t) => {
                let bytes = self.map(&t.read, 16)?;
                let stamp = |k: usize| u64::from_le_bytes(bytes[8 * k..8 * k + 8].try_into().unwrap());
                let ticks = stamp(1).saturating_sub(stamp(0));
                Some(Duration::from_nanos((ticks as f64 * f64::from(gpu.queue.get_timestamp_period())) as u64))
            }
            None => None,
        };
        Ok(GpuTimes { device: device_time, wall })
    }

    fn wait(&self) -> Result<(), Error> {
        self.gpu
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| gpu_error("the GPU did not finish", e))?;
        self.gpu.reported()
    }

    /// The first `len` bytes of a mappable buffer, once the device has
    /// written them.
    fn map(&self, buffer: &wgpu::Buffer, len: u64) -> Result<Vec<u8>, Error> {
        let slice = buffer.slice(..len);
        let (send, receive) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = send.send(r);
        });
        self.wait()?;
        match receive.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(gpu_error("cannot read back from the GPU", e)),
            Err(_) => return Err(Error::Gpu("cannot read back from the GPU: the device went away".into())),
        }
        let bytes = slice.get_mapped_range().map_err(|e| gpu_error("cannot read back from the GPU", e))?.to_vec();
        buffer.unmap();
        Ok(bytes)
    }

    /// The samples the last [`GpuFrame::draw`] left, row 0 at the top, read
    /// back in bands of rows that fit the device's buffers.
    pub fn read(&self) -> Result<Samples<Color>, Error> {
        let (w, h) = self.grid;
        let row = u64::from(w) * 16;
        let align = u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let padded = row.div_ceil(align) * align;
        let band = (self.gpu.max_buffer() / padded).clamp(1, u64::from(h)) as u32;
        let staging = self.gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("read back"),
            size: padded * u64::from(band),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut samples = Samples::new(64);
        samples
            .try_reserve_exact(w as usize * h as usize)
            .map_err(|_| Error::Memory(format!("cannot allocate a {w}×{h} framebuffer")))?;
        let mut y = 0;
        while y < h {
            let rows = band.min(h - y);
            let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.color,
                    mip_level: 0,
                    origin: wgpu::Origin3d { x: 0, y, z: 0 },
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer: &staging,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(padded as u32),
                        rows_per_image: Some(rows),
                    },
                },
                wgpu::Extent3d { width: w, height: rows, depth_or_array_layers: 1 },
            );
            self.gpu.queue.submit([encoder.finish()]);
            let bytes = self.map(&staging, padded * u64::from(rows))?;
            for r in 0..rows as usize {
                let line = &bytes[r * padded as usize..][..row as usize];
                for px in line.chunks_exact(16) {
                    let f = |k: usize| f32::from_le_bytes(px[4 * k..4 * k + 4].try_into().unwrap());
                    samples.push(Color::new(f(0), f(1), f(2)));
                }
            }
            y += rows;
        }
        Ok(samples)
    }

    /// Draws, reads back and resolves the frame to an 8-bit image, as the
    /// CPU path resolves its framebuffer.
    pub fn render(&self) -> Result<Image, Error> {
        self.draw()?;
        let samples = self.read()?;
        let (w, h) = self.grid;
        Ok(resolve(&samples, w, h, self.image.samples, self.image.gamma))
    }
}
