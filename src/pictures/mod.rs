//! Pictures that explain: the shading models side by side, the luminance
//! along a row (where Mach bands show), color ramps in every model, and
//! turntables. Each is built from ordinary renders of the pipeline, so
//! what they show is exactly what `lumina render` draws.

pub mod canvas;
pub mod compare;
pub mod profile;
pub mod ramp;
pub mod turntable;

use crate::Error;
use crate::frame::Frame;
use crate::framebuffer::Image;
use crate::mesh::Meshes;
use crate::scene::{Interpolation, Scene, Shading};

/// One way of shading a scene: every object with this model (and, if
/// given, this interpolation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Variant {
    /// The shading model every object gets.
    pub shading: Shading,
    /// The interpolation every object gets; `None` keeps each object's own.
    pub interpolation: Option<Interpolation>,
}

impl Variant {
    /// A caption: the shading model's name, with ` / perspective` or
    /// ` / screen` after it when the interpolation is set.
    pub fn label(&self) -> String {
        match self.interpolation {
            None => self.shading.name().to_string(),
            Some(Interpolation::Perspective) => format!("{} / perspective", self.shading.name()),
            Some(Interpolation::Screen) => format!("{} / screen", self.shading.name()),
        }
    }

    /// The scene with every object drawn this way.
    pub fn apply(&self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        for o in &mut s.objects {
            o.shading = self.shading;
            if let Some(i) = self.interpolation {
                o.interpolation = i;
            }
        }
        s
    }
}

/// Renders `scene` drawn as `variant`.
pub fn render_variant(scene: &Scene, meshes: &Meshes, variant: Variant) -> Result<Image, Error> {
    Frame::new(&variant.apply(scene), meshes)?.render()
}

/// Relative luminance of an 8-bit pixel as written (Rec. 709 weights on the
/// encoded values, in 0..1): what the eye compares across a Mach band.
pub fn luminance([r, g, b]: [u8; 3]) -> f64 {
    (0.2126 * f64::from(r) + 0.7152 * f64::from(g) + 0.0722 * f64::from(b)) / 255.0
}
