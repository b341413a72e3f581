//! The pipeline, in the order data flows through it:
//!
//! ```text
//! scene + meshes ─▶ geometry (world-space vertex tables, materials)
//!                 ─▶ vertex stage (clip coordinates; Gouraud: lit vertices)
//!                 ─▶ clip (near, far, guard band)
//!                 ─▶ triangle setup (fixed point, edge functions, facing, cull)
//!                 ─▶ rasterize (coverage, depth test, interpolation)
//!                 ─▶ shade (flat / Gouraud / Phong fragment shader)
//!                 ─▶ framebuffer ─▶ resolve ─▶ image
//! ```
//!
//! (Rendering an image without supersampling, the fast path's tiles write
//! the image's bytes themselves: the same bytes, without the f32
//! framebuffer.)
//!
//! Objects and their triangles are drawn in file order, so depth ties go to
//! the first drawn.
//!
//! This module holds the stages; [`crate::raster`] rasterizes with them,
//! and [`crate::frame::Frame`] drives them for a frame.

pub mod clip;
pub mod geometry;
pub mod setup;
pub mod shader;
pub mod vertex;
