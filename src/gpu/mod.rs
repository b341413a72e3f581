//! The GPU backend (cargo feature `gpu`): the same frame drawn through
//! wgpu, with the lighting equation in a WGSL fragment shader (Phong), a
//! vertex shader (Gouraud) or per face (flat).
//!
//! It reads what the CPU path reads — a [`Frame`]'s world-space vertex
//! tables, its lights, and each material's products with the lights
//! already reduced to linear RGB ([`crate::lighting::Terms`]) — so rgb and
//! spectral mode, the Fresnel reflectances and vertex colors need nothing
//! of their own here. `lighting.wgsl` is [`crate::lighting::shade`] term
//! for term; `draw.wgsl` holds the three shading models, as
//! `pipeline::shader` does for the CPU:
//!
//! - **Gouraud**: the equation per vertex in the vertex shader, with the
//!   normal and its negation (two-sided lighting), the fragment taking the
//!   side its facing says.
//! - **Phong**: position and normal interpolated, the normal renormalized,
//!   the equation per fragment.
//! - **Flat**: lumina's rule — the geometric normal and L and V at the
//!   centroid — which a provoking vertex cannot give: the triangle is
//!   drawn without an index buffer, each corner reads all three of its
//!   triangle's vertices from a storage buffer and hands the face's color
//!   on with `@interpolate(flat)`. Phong with vertex colors draws the same
//!   way, to blend its corners' products with barycentric coordinates.
//! - **Interpolation** `perspective` is the hardware's; `screen` carries
//!   each attribute as a·w beside w, both perspective-correct, and divides
//!   (lavapipe loses `@interpolate(linear)` attributes on the triangles it
//!   clips: `draw.wgsl` explains). On a triangle the near plane clips the
//!   two paths part: the CPU gives the new vertices the attributes linear
//!   in clip space, this construction continues the whole triangle's
//!   screen-linear ones. Depth is the CPU's clip matrix with z mapped from
//!   −w..w to 0..w (`pack`), so near and far clip where the CPU's do, and
//!   the x, y, w rows are the CPU's own f32s.
//! - **Snapping**: the vertex stage moves each vertex in front of the
//!   near plane to the window position the CPU's setup snaps it to (1/256 of a sample, rounded half
//!   away from zero). The device snaps for coverage as well, but may
//!   interpolate from the unsnapped position, and where a texture is
//!   minified 1/512 of a sample moves the texels read by whole texels.
//! - **Textures** are not read through the device's sampler: its level of
//!   detail and its filter weights are computed at a precision each device
//!   picks (Vulkan's `subTexelPrecisionBits`: 8 fraction bits for the
//!   weights on common hardware), far from 1/255 of
//!   the CPU's. Every mip level of every texture goes up in one storage
//!   buffer instead (`pack::Textures`: a header per level, then the linear
//!   f32 texels), and `texture.wgsl` is [`crate::texture`]'s sampling —
//!   wrap, nearest, bilinear, trilinear — in the same arithmetic, with
//!   products that f32 would round taken exactly (`fma`), as the CPU takes
//!   them in f64. The level of detail is GL's formula over the texture
//!   coordinates' `dpdxFine` and `dpdyFine`: the differences along the 2×2
//!   quad's row and column, which the CPU's reference rasterizer takes
//!   (helper invocations are the quad's samples outside the triangle).
//!   Each term is multiplied by its texel where `Terms::modulated` does —
//!   `shade` takes the texels — so flat lights the centroid per fragment
//!   with the fragment's texels, Phong (with vertex colors too) per
//!   fragment, and Gouraud multiplies the interpolated color by the diffuse
//!   texel. An alpha mask discards the fragment (the material's alpha
//!   times the diffuse texel's below its cutoff); a `double_sided`
//!   material is lit by the two-sided rule under a one-sided light model.
//! - **Samples**: the frame is drawn at N×N the image's size into an f32
//!   target, read back, and resolved by [`crate::framebuffer`]: the same
//!   box filter and the same encoding as the CPU path, in the same code.
//!
//! Geometry is uploaded once ([`GpuFrame`]) and drawn any number of times.
//! An object larger than the device's buffers is split into chunks, drawn
//! in order (`pack::chunks`). Errors — no adapter, a device lost, a
//! validation or out-of-memory error, an image larger than the device's
//! textures, textures larger than its storage buffers — come back as [`Error::Gpu`], never as a panic.

mod frame;
mod pack;

pub use frame::{GpuFrame, GpuTimes};

use crate::Error;
use crate::frame::Frame;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// What `lumina info` tells of an adapter.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterInfo {
    /// The device's name ("llvmpipe (LLVM 15.0.6, 256 bits)").
    pub name: String,
    /// The API: Vulkan, Metal, Dx12.
    pub backend: String,
    /// Discrete, integrated, virtual, CPU or other.
    pub device_type: String,
    /// The driver and its version.
    pub driver: String,
}

impl AdapterInfo {
    fn of(info: &wgpu::AdapterInfo) -> AdapterInfo {
        let driver = match (info.driver.is_empty(), info.driver_info.is_empty()) {
            (false, false) => format!("{} ({})", info.driver, info.driver_info),
            (false, true) => info.driver.clone(),
            (true, _) => info.driver_info.clone(),
        };
        AdapterInfo {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            device_type: format!("{:?}", info.device_type),
            driver,
        }
    }
}

/// The one line for a machine without an adapter.
pub const NO_ADAPTER: &str =
    "no GPU adapter found: install a Vulkan driver (e.g. mesa-vulkan-drivers) or use --backend cpu";

/// Keeps Mesa's device-selection layer from trying to reach a Wayland or
/// X display when there is none (it prints "XDG_RUNTIME_DIR is invalid or
/// not set" and carries on; it is not an error): sets `NODEVICE_SELECT=1`
/// where `XDG_RUNTIME_DIR` is not set and the user has not chosen.
///
/// # Safety
///
/// It sets an environment variable: call it before any other thread
/// exists (the binary does, first thing).
pub unsafe fn quiet_loader() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() && std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: the caller promises that no other thread runs.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}

fn instance() -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
}

/// Every adapter wgpu finds (on the backends `WGPU_BACKEND` allows).
pub fn adapters() -> Vec<AdapterInfo> {
    let instance = instance();
    pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()))
        .iter()
        .map(|a| AdapterInfo::of(&a.get_info()))
        .collect()
}

/// How the backend may use the device (tests shrink the buffers to split
/// small meshes into chunks).
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// The largest buffer to make, in bytes; `None`: the device's limit.
    pub max_buffer_bytes: Option<u64>,
}

/// A device to draw frames on, with the shaders compiled.
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: AdapterInfo,
    limits: wgpu::Limits,
    options: Options,
    /// Whether the render pass can be timed on the device.
    timestamps: bool,
    /// Errors the device reported outside an error scope, and a loss.
    errors: Arc<Mutex<Vec<String>>>,
    layouts: Layouts,
    /// `lighting.wgsl` and `draw.wgsl`.
    module: wgpu::ShaderModule,
    pipelines: Mutex<HashMap<PipelineKey, wgpu::RenderPipeline>>,
}

struct Layouts {
    scene: wgpu::BindGroupLayout,
    object: wgpu::BindGroupLayout,
    pipeline: wgpu::PipelineLayout,
}

/// What a render pipeline is specialized for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct PipelineKey {
    shading: crate::scene::Shading,
    screen_linear: bool,
    cull: crate::scene::Cull,
    colored: bool,
    textured: bool,
    masked: bool,
}

/// The color target: linear f32 samples, as the CPU's framebuffer holds.
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

fn gpu_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Gpu(format!("{what}: {e}"))
}

impl Gpu {
    /// The first adapter of the most capable kind (or the one whose name
    /// contains `WGPU_ADAPTER_NAME`), and a device on it with its limits.
    pub fn new() -> Result<Gpu, Error> {
        Gpu::with_options(Options::default())
    }

    /// [`Gpu::new`] with `options`.
    pub fn with_options(options: Options) -> Result<Gpu, Error> {
        let instance = instance();
        let adapter = match std::env::var("WGPU_ADAPTER_NAME") {
            Ok(want) => {
                let all = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
                let names: Vec<String> = all.iter().map(|a| a.get_info().name).collect();
                all.into_iter().find(|a| a.get_info().name.to_lowercase().contains(&want.to_lowercase())).ok_or_else(
                    || {
                        Error::Gpu(format!(
                            "no GPU adapter's name contains WGPU_ADAPTER_NAME='{want}' (found: {})",
                            if names.is_empty() { "none".to_string() } else { names.join(", ") }
                        ))
                    },
                )?
            }
            Err(_) => pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                ..Default::default()
            }))
            .map_err(|_| Error::Gpu(NO_ADAPTER.to_string()))?,
        };
        let info = AdapterInfo::of(&adapter.get_info());
        let limits = adapter.limits();
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let features = if timestamps { wgpu::Features::TIMESTAMP_QUERY } else { wgpu::Features::empty() };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("lumina"),
            required_features: features,
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| gpu_error(&format!("cannot open a device on {}", info.name), e))?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| sink.lock().unwrap().push(e.to_string())));
        let sink = errors.clone();
        device.set_device_lost_callback(move |reason, message| {
            sink.lock().unwrap().push(format!("the GPU device was lost ({reason:?}): {message}"));
        });
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let layouts = Layouts::new(&device);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lumina"),
            source: wgpu::ShaderSource::Wgsl(
                format!(
                    "{}\n{}\n{}",
                    include_str!("lighting.wgsl"),
                    include_str!("texture.wgsl"),
                    include_str!("draw.wgsl")
                )
                .into(),
            ),
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            let info = pollster::block_on(module.get_compilation_info());
            let messages: Vec<String> = info.messages.iter().map(|m| m.message.clone()).collect();
            return Err(gpu_error("the shaders do not compile", format!("{e}: {}", messages.join("; "))));
        }
        Ok(Gpu {
            device,
            queue,
            info,
            limits,
            options,
            timestamps,
            errors,
            layouts,
            module,
            pipelines: Mutex::new(HashMap::new()),
        })
    }

    /// The adapter drawing.
    pub fn adapter(&self) -> &AdapterInfo {
        &self.info
    }

    /// Uploads `frame`'s geometry, lights and materials, ready to draw.
    pub fn upload(&self, frame: &Frame) -> Result<GpuFrame<'_>, Error> {
        GpuFrame::new(self, frame)
    }

    /// Draws `frame` once and reads back the 8-bit image.
    pub fn render(&self, frame: &Frame) -> Result<crate::Image, Error> {
        self.upload(frame)?.render()
    }

    /// The first error the device reported outside a scope, or its loss.
    fn reported(&self) -> Result<(), Error> {
        match self.errors.lock().unwrap().first() {
            Some(e) => Err(Error::Gpu(e.clone())),
            None => Ok(()),
        }
    }

    /// The largest buffer the backend makes.
    fn max_buffer(&self) -> u64 {
        let device = self.limits.max_buffer_size.min(self.limits.max_storage_buffer_binding_size);
        self.options.max_buffer_bytes.map_or(device, |m| m.min(device))
    }

    fn pipeline(&self, key: PipelineKey) -> wgpu::RenderPipeline {
        let mut cache = self.pipelines.lock().unwrap();
        cache.entry(key).or_insert_with(|| self.make_pipeline(key)).clone()
    }

    fn make_pipeline(&self, key: PipelineKey) -> wgpu::RenderPipeline {
        use crate::scene::{Cull, Shading};
        let module = &self.module;
        let (vertex, fragment) = match (key.shading, key.colored) {
            (Shading::Flat, _) => ("flat_vertex", "flat_fragment"),
            (Shading::Gouraud, _) => ("gouraud_vertex", "gouraud_fragment"),
            (Shading::Phong, false) => ("phong_vertex", "phong_fragment"),
            (Shading::Phong, true) => ("colored_phong_vertex", "colored_phong_fragment"),
        };
        let indexed = uses_index_buffer(key.shading, key.colored);
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Uint32, 2 => Float32x3];
        let layout = wgpu::VertexBufferLayout {
            array_stride: pack::VERTEX_BYTES,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        };
        let layouts = [Some(layout)];
        let buffers = if indexed { &layouts[..] } else { &[] };
        let flag = |on: bool| if on { 1.0 } else { 0.0 };
        let constants = [
            ("COLORED", flag(key.colored)),
            ("SCREEN", flag(key.screen_linear)),
            ("TEXTURED", flag(key.textured)),
            ("MASKED", flag(key.masked)),
        ];
        let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
        self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("lumina draw"),
            layout: Some(&self.layouts.pipeline),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some(vertex),
                compilation_options: options.clone(),
                buffers,
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: match key.cull {
                    Cull::None => None,
                    Cull::Back => Some(wgpu::Face::Back),
                    Cull::Front => Some(wgpu::Face::Front),
                },
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                // Ties go to the first drawn, as on the CPU.
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some(fragment),
                compilation_options: options,
                targets: &[Some(COLOR_FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// Whether an object is drawn from an index buffer, its vertices as
/// attributes; else each corner reads its triangle from storage.
fn uses_index_buffer(shading: crate::scene::Shading, colored: bool) -> bool {
    use crate::scene::Shading;
    match shading {
        Shading::Flat => false,
        Shading::Gouraud => true,
        Shading::Phong => !colored,
    }
}

impl Layouts {
    fn new(device: &wgpu::Device) -> Layouts {
        let both = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let entry = |binding: u32, uniform: bool| stage_entry(binding, uniform, both);
        // The textures are read by fragments only and the texture
        // coordinates by vertices only: each stage then reads 8 storage
        // buffers, WebGPU's default limit.
        let scene = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lumina scene"),
            entries: &[
                entry(0, true),
                entry(1, false),
                entry(2, false),
                stage_entry(3, false, wgpu::ShaderStages::FRAGMENT),
            ],
        });
        let object = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lumina object"),
            entries: &[
                entry(0, false),
                entry(1, false),
                entry(2, false),
                entry(3, false),
                entry(4, false),
                stage_entry(5, false, wgpu::ShaderStages::VERTEX),
            ],
        });
        let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lumina"),
            bind_group_layouts: &[Some(&scene), Some(&object)],
            immediate_size: 0,
        });
        Layouts { scene, object, pipeline }
    }
}

/// A buffer binding seen by `visibility`.
fn stage_entry(binding: u32, uniform: bool, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: if uniform {
                wgpu::BufferBindingType::Uniform
            } else {
                wgpu::BufferBindingType::Storage { read_only: true }
            },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}
