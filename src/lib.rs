//! lumina renders light: color models, the fixed-function lighting
//! equation, and flat, Gouraud and Phong shading of triangle meshes, on the
//! CPU, exactly to the equations.
//!
//! The color library ([`color`]) stands on its own.

pub mod cli;
pub mod color;
pub mod lighting;
pub mod mesh;
pub mod scene;
