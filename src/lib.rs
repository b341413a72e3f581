//! lumina renders light: color models, the fixed-function lighting
//! equation, and flat, Gouraud and Phong shading of triangle meshes, on the
//! CPU, exactly to the equations.
//!
//! The color library ([`color`]) stands on its own. The renderer follows
//! the data flow of [`pipeline`]: a [`scene`] and its [`mesh`]es become a
//! [`frame::Frame`], which is drawn by a [`raster`]izer into a
//! [`framebuffer`], resolved to an image and written by [`output`].

pub mod cli;
pub mod color;
pub mod frame;
pub mod framebuffer;
pub mod fuzzing;
pub mod lighting;
pub mod mesh;
pub mod output;
mod pages;
pub mod pictures;
pub mod pipeline;
pub mod raster;
pub mod scene;
pub mod wide;

#[cfg(test)]
mod test_rng;

/// Everything that can stop a render, with a message that says where and why.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    #[error(transparent)]
    Mesh(#[from] mesh::MeshError),
    /// The image's buffers do not fit.
    #[error("{0}")]
    Memory(String),
    /// The output file cannot be written.
    #[error("{0}")]
    Output(String),
}
