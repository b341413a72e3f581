//! lumina renders light: color models, the fixed-function lighting
//! equation, and flat, Gouraud and Phong shading of triangle meshes, on the
//! CPU, exactly to the equations.
//!
//! A [`Scene`] says what to draw (objects naming their [`Mesh`]es, lights,
//! a camera, the image); a [`Frame`] is that scene placed in the world,
//! ready to draw any number of times; drawing it gives a [`Framebuffer`] of
//! linear samples, resolved to an 8-bit [`Image`]:
//!
//! ```
//! use lumina::glam::DVec3;
//! use lumina::scene::{Scene, SceneLight};
//!
//! let mut scene = Scene::for_mesh("examples/bunny.obj");
//! scene.camera.position = Some(DVec3::new(-0.1, 0.2, 0.35));
//! scene.lights.push(SceneLight::directional(DVec3::new(-1.0, -1.0, -1.0)).unwrap());
//! let meshes = scene.load_meshes(&mut Vec::new())?;
//! let image = lumina::Frame::new(&scene, &meshes)?.render()?;
//! assert_eq!((image.width, image.height), (640, 480));
//! let path = std::env::temp_dir().join("lumina-doc-bunny.png");
//! lumina::output::write_png(&path, &image)?;
//! # Ok::<(), lumina::Error>(())
//! ```
//!
//! The parts, in the order data flows through them:
//!
//! - [`scene`]: the scene file (TOML), validated, with every error naming
//!   the file, line and key; [`mesh`]: OBJ/MTL, PLY and STL files.
//! - [`lighting`]: the lighting equation ([`lighting::shade`]), its lights
//!   and materials.
//! - [`frame`]: the scene placed and drawn by a [`Rasterizer`]: the
//!   lecture's scanline algorithm ([`Rasterizer::Reference`]), or the fast
//!   tiled path, which gives the same coverage and depth, bit for bit.
//! - [`framebuffer`]: samples, resolved to an image; [`output`]: PNG files.
//! - `gpu` (cargo feature `gpu`): the same frame drawn through wgpu, the
//!   equation in WGSL shaders.
//! - [`pictures`]: the images that explain: shading models side by side,
//!   profiles, ramps, turntables.
//! - [`color`] stands apart: the color models (RGB, CMY, YIQ, HSV, HLS and
//!   the CIE-based ones) and interpolation in each.

#![warn(missing_docs)]

pub mod color;
pub mod frame;
pub mod framebuffer;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod lighting;
pub mod mesh;
pub mod output;
pub mod pictures;
pub mod raster;
pub mod scene;
pub mod texture;

// The stages, the SIMD lanes, the command line and the fuzz targets'
// bodies: public for the binary, the benches, the integration tests and
// the fuzz crate, not part of the library's API.
#[doc(hidden)]
pub mod cli;
#[doc(hidden)]
pub mod fuzzing;
#[doc(hidden)]
pub mod pipeline;
#[doc(hidden)]
pub mod wide;

mod pages;

pub use glam;

pub use frame::{Frame, Target};
pub use framebuffer::{Framebuffer, Image};
pub use mesh::Mesh;
pub use raster::Rasterizer;
pub use scene::Scene;

#[cfg(test)]
mod test_rng;

/// Everything that can stop a render, with a message that says where and why.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scene file is invalid.
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    /// A mesh file cannot be read or used.
    #[error(transparent)]
    Mesh(#[from] mesh::MeshError),
    /// The image's buffers do not fit.
    #[error("{0}")]
    Memory(String),
    /// The output file cannot be written.
    #[error("{0}")]
    Output(String),
    /// The GPU backend cannot draw: no adapter, a device lost, a resource
    /// the device cannot hold.
    #[error("{0}")]
    Gpu(String),
}
