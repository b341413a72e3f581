//! Pictures that explain: the shading models side by side, the luminance
//! along a row (where Mach bands show), color ramps in every model, and
//! turntables. Each is built from ordinary renders of the pipeline, so
//! what they show is exactly what `lumina render` draws.

pub mod canvas;
pub mod compare;
pub mod profile;
pub mod ramp;
pub mod solid;
pub mod spectra;
pub mod turntable;

use crate::Error;
use crate::color::spectrum::Spectrum;
use crate::frame::Frame;
use crate::framebuffer::Image;
use crate::lighting::Paint;
use crate::mesh::Meshes;
use crate::mesh::NormalWeighting;
use crate::scene::{Interpolation, NormalsMode, Scene, Shading};
use std::sync::Arc;

/// One way of shading a scene: every object with this model (and, if
/// given, this interpolation and these normals).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Variant {
    /// The shading model every object gets.
    pub shading: Shading,
    /// The interpolation every object gets; `None` keeps each object's own.
    pub interpolation: Option<Interpolation>,
    /// Where every object's vertex normals come from; `None` keeps each
    /// object's own.
    pub normals: Option<NormalSource>,
    /// A named illuminant ([`Spectrum::ILLUMINANTS`]) that every light's
    /// spectrum becomes, each keeping its luminance, drawn in spectral
    /// mode; `None` keeps the lights.
    pub illuminant: Option<&'static str>,
    /// Spectral (`true`) or rgb mode; `None` keeps the scene's (an
    /// illuminant always draws in spectral mode).
    pub spectral: Option<bool>,
}

/// Where vertex normals come from, for a comparison of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalSource {
    /// The surface's analytic normals, or the mesh file's own
    /// (`normals = "auto"`).
    Analytic,
    /// Averaged from the faces with this weighting (`normals = "computed"`).
    Computed(NormalWeighting),
}

impl NormalSource {
    /// Every source, in the order `analytic, area, mean, angle`.
    pub const ALL: [NormalSource; 4] = [
        NormalSource::Analytic,
        NormalSource::Computed(NormalWeighting::Area),
        NormalSource::Computed(NormalWeighting::Mean),
        NormalSource::Computed(NormalWeighting::Angle),
    ];

    /// The name `--normals` takes: `analytic`, `area`, `mean` or `angle`.
    pub fn name(self) -> &'static str {
        match self {
            NormalSource::Analytic => "analytic",
            NormalSource::Computed(NormalWeighting::Area) => "area",
            NormalSource::Computed(NormalWeighting::Mean) => "mean",
            NormalSource::Computed(NormalWeighting::Angle) => "angle",
        }
    }
}

impl Variant {
    /// A caption: the shading model's name, then the interpolation, the
    /// normals, the illuminant and the color mode where they are set
    /// (`gouraud / screen / mean normals`).
    pub fn label(&self) -> String {
        let mut label = self.shading.name().to_string();
        match self.interpolation {
            None => {}
            Some(Interpolation::Perspective) => label += " / perspective",
            Some(Interpolation::Screen) => label += " / screen",
        }
        if let Some(n) = self.normals {
            label += &format!(" / {} normals", n.name());
        }
        if let Some(i) = self.illuminant {
            label += &format!(" / {i}");
        }
        match self.spectral {
            _ if self.illuminant.is_some() => {}
            None => {}
            Some(true) => label += " / spectral",
            Some(false) => label += " / rgb",
        }
        label
    }

    /// The scene with every object drawn this way.
    pub fn apply(&self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        for o in &mut s.objects {
            o.shading = self.shading;
            if let Some(i) = self.interpolation {
                o.interpolation = i;
            }
            match self.normals {
                None => {}
                Some(NormalSource::Analytic) => o.normals = NormalsMode::Auto,
                Some(NormalSource::Computed(w)) => (o.normals, o.normal_weighting) = (NormalsMode::Computed, w),
            }
        }
        if let Some(spectral) = self.spectral {
            s.color.spectral = spectral;
        }
        if let Some(name) = self.illuminant {
            let spectrum = Arc::new(Spectrum::illuminant(name).expect("a named illuminant"));
            let relit = |p: &mut Paint| *p = Paint::Spectrum(spectrum.clone(), luminance_of(p));
            relit(&mut s.lighting.global_ambient);
            for l in &mut s.lights {
                relit(&mut l.light.ambient);
                relit(&mut l.light.diffuse);
                relit(&mut l.light.specular);
            }
            s.color.spectral = true;
        }
        s
    }
}

/// A light's luminance Y: a spectrum's scale (a light's spectrum has
/// luminance 1 before its scale), an RGB color's Rec. 709 luminance.
fn luminance_of(p: &Paint) -> f64 {
    match p {
        Paint::Rgb(c) => 0.2126 * f64::from(c.r) + 0.7152 * f64::from(c.g) + 0.0722 * f64::from(c.b),
        Paint::Spectrum(_, scale) => *scale,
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
