//! The lighting equation and what it reads: materials, lights, and the
//! light model (OpenGL 2.1 fixed-function, §2.14.1).
//!
//! Everything is in world space and f32, as a GPU evaluates it. The shading
//! models differ only in *where* they call [`shade`]: once per triangle
//! (flat), per vertex (Gouraud) or per pixel (Phong). What the equation
//! reads of a material is its [`Terms`]: its colors' products with each
//! light's, per channel (rgb mode) or integrated over the wavelengths
//! (spectral mode), computed once per frame.

mod color;
mod equation;
mod light;
mod material;
mod terms;
mod wide;

pub use color::Color;
pub use equation::{Environment, Explain, Viewer, shade, shade_explained};
pub use light::{Light, LightKind, LightingModel, SpecularModel};
pub use material::{Fresnel, Material, MaterialPatch, Paint, TextureMaps};
pub use terms::{FresnelTable, LightTerms, Spectra, Specular, TABLE, Terms, Texels, VertexTerms};
#[doc(hidden)]
pub use wide::{
    ColorS, ColorX8, ColoredLanes, MaterialLanes, MaterialS, MaterialX8, OneMaterial, shade_both_sides, shade_lanes,
    shade_x8,
};
