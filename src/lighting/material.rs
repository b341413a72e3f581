//! Materials: how a surface answers each term of the lighting equation, as
//! a scene describes it: each color an RGB triple or a spectrum
//! ([`Paint`]), and the specular reflectance w(i, λ) that stands where the
//! classic model has a constant ks ([`Fresnel`]).

use super::Color;
use crate::color::spectrum::Spectrum;
use crate::texture::TextureMap;
use std::sync::Arc;

/// A color as a scene gives it: linear RGB, or a spectrum with a scale. A
/// light's spectrum is normalized to luminance Y = 1 before its scale; a
/// reflectance's is taken as it is, times its scale.
#[derive(Clone, Debug, PartialEq)]
pub enum Paint {
    /// Linear RGB, per channel.
    Rgb(Color),
    /// A function of wavelength, and the factor it is taken times.
    Spectrum(Arc<Spectrum>, f64),
}

impl Paint {
    /// Black (RGB 0, 0, 0).
    pub const BLACK: Paint = Paint::Rgb(Color::BLACK);
    /// White (RGB 1, 1, 1).
    pub const WHITE: Paint = Paint::Rgb(Color::WHITE);

    /// A grey of RGB value `v`.
    pub const fn grey(v: f32) -> Paint {
        Paint::Rgb(Color::splat(v))
    }

    /// The RGB color, if this is one.
    pub fn rgb(&self) -> Option<Color> {
        match self {
            Paint::Rgb(c) => Some(*c),
            Paint::Spectrum(..) => None,
        }
    }
}

impl From<Color> for Paint {
    fn from(c: Color) -> Paint {
        Paint::Rgb(c)
    }
}

/// The specular reflectance w(i, λ): what multiplies the light's specular
/// color, with i the angle of incidence (cos i = max(n·l, 0)).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Fresnel {
    /// The classic model: the material's specular color, ks, at every
    /// angle.
    #[default]
    Constant,
    /// Schlick's approximation from the reflectance at normal incidence
    /// F0: `F0 + (1 − F0)(1 − cos i)⁵`.
    Schlick(Paint),
    /// The exact unpolarized Fresnel reflectance of a dielectric of this
    /// index of refraction (> 0).
    Dielectric(f64),
    /// The exact unpolarized Fresnel reflectance of a conductor of complex
    /// index of refraction `n + ik`.
    Conductor {
        /// The real part of the index, per wavelength.
        n: Arc<Spectrum>,
        /// The extinction coefficient, per wavelength.
        k: Arc<Spectrum>,
    },
}

/// The fixed-function material (GL_EMISSION, GL_AMBIENT, GL_DIFFUSE,
/// GL_SPECULAR, GL_SHININESS), and its specular reflectance.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// GL_EMISSION: light given off, whatever the lights (a spectrum here
    /// is a light's).
    pub emission: Paint,
    /// GL_AMBIENT: reflectance of ambient light, global and per light.
    pub ambient: Paint,
    /// GL_DIFFUSE: reflectance of diffuse light, scaled by max(n·l, 0).
    pub diffuse: Paint,
    /// GL_SPECULAR: reflectance of the specular highlight (ks), where
    /// `fresnel` is [`Fresnel::Constant`].
    pub specular: Paint,
    /// GL_SHININESS: the specular exponent, 0..=1000 (beyond OpenGL's 128).
    pub shininess: f32,
    /// What stands for ks in the specular term.
    pub fresnel: Fresnel,
    /// Textures that multiply the terms' colors where the surface has
    /// texture coordinates.
    pub maps: TextureMaps,
    /// The surface's opacity, 0..=1 (glTF's base color alpha factor; 1
    /// elsewhere): a fragment's alpha is this times the alpha of the
    /// diffuse map's texel, where there is one. Compared with
    /// `alpha_cutoff` only: lumina draws every surface opaque.
    pub alpha: f32,
    /// glTF's alpha mode MASK with its cutoff: a fragment whose alpha (see
    /// `alpha`) is below the cutoff is discarded, as if not drawn; `None`
    /// (OPAQUE, and BLEND, drawn opaque): every fragment is kept.
    pub alpha_cutoff: Option<f32>,
    /// glTF's `doubleSided`: back faces are lit with the negated normal even
    /// where the light model is one-sided (`[lighting] two_sided = false`),
    /// as GL_LIGHT_MODEL_TWO_SIDE for this material alone. `false`: the
    /// light model decides. It never culls: only an object's `cull` does.
    pub double_sided: bool,
}

/// The textures a material may have, one per term (MTL `map_Ke`,
/// `map_Ka`, `map_Kd`, `map_Ks`; glTF's emissive and base color textures).
/// Each one's filtered texel multiplies its term's color, GL's
/// `GL_MODULATE`: the term's paint is the factor, the texture the color.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TextureMaps {
    /// Multiplies the emission.
    pub emission: Option<TextureMap>,
    /// Multiplies the ambient reflectance.
    pub ambient: Option<TextureMap>,
    /// Multiplies the diffuse reflectance.
    pub diffuse: Option<TextureMap>,
    /// Multiplies the specular reflectance.
    pub specular: Option<TextureMap>,
}

impl TextureMaps {
    /// Whether no term has a texture.
    pub fn is_empty(&self) -> bool {
        self.emission.is_none() && self.ambient.is_none() && self.diffuse.is_none() && self.specular.is_none()
    }
}

impl Default for Material {
    /// The spec's defaults (OpenGL's, but for a dimmer specular).
    fn default() -> Self {
        Material {
            emission: Paint::BLACK,
            ambient: Paint::grey(0.2),
            diffuse: Paint::grey(0.8),
            specular: Paint::grey(0.3),
            shininess: 32.0,
            fresnel: Fresnel::Constant,
            maps: TextureMaps::default(),
            alpha: 1.0,
            alpha_cutoff: None,
            double_sided: false,
        }
    }
}

impl Material {
    /// This material with `color` as its ambient and diffuse colors: what a
    /// vertex color does to it (GL's `GL_COLOR_MATERIAL` with
    /// `GL_AMBIENT_AND_DIFFUSE`).
    #[must_use]
    pub fn with_color(&self, color: Color) -> Material {
        Material { ambient: Paint::Rgb(color), diffuse: Paint::Rgb(color), ..self.clone() }
    }
}

/// Some of a material's terms: what an `.mtl` entry or a scene's
/// `[object.material]` sets, laid over another material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MaterialPatch {
    /// Replaces the emission if set.
    pub emission: Option<Paint>,
    /// Replaces the ambient reflectance if set.
    pub ambient: Option<Paint>,
    /// Replaces the diffuse reflectance if set.
    pub diffuse: Option<Paint>,
    /// Replaces the specular reflectance if set.
    pub specular: Option<Paint>,
    /// Replaces the shininess if set.
    pub shininess: Option<f32>,
    /// Replaces the specular reflectance w(i, λ) if set.
    pub fresnel: Option<Fresnel>,
    /// Each texture that is set replaces that term's texture.
    pub maps: TextureMaps,
    /// Replaces the opacity if set.
    pub alpha: Option<f32>,
    /// Sets alpha mode MASK with this cutoff if set.
    pub alpha_cutoff: Option<f32>,
    /// Replaces `double_sided` if set.
    pub double_sided: Option<bool>,
}

impl MaterialPatch {
    /// `base` with this patch's terms in place of its own.
    #[must_use]
    pub fn over(&self, base: &Material) -> Material {
        let pick = |p: &Option<Paint>, b: &Paint| p.clone().unwrap_or_else(|| b.clone());
        Material {
            emission: pick(&self.emission, &base.emission),
            ambient: pick(&self.ambient, &base.ambient),
            diffuse: pick(&self.diffuse, &base.diffuse),
            specular: pick(&self.specular, &base.specular),
            shininess: self.shininess.unwrap_or(base.shininess),
            fresnel: self.fresnel.clone().unwrap_or_else(|| base.fresnel.clone()),
            maps: TextureMaps {
                emission: self.maps.emission.clone().or_else(|| base.maps.emission.clone()),
                ambient: self.maps.ambient.clone().or_else(|| base.maps.ambient.clone()),
                diffuse: self.maps.diffuse.clone().or_else(|| base.maps.diffuse.clone()),
                specular: self.maps.specular.clone().or_else(|| base.maps.specular.clone()),
            },
            alpha: self.alpha.unwrap_or(base.alpha),
            alpha_cutoff: self.alpha_cutoff.or(base.alpha_cutoff),
            double_sided: self.double_sided.unwrap_or(base.double_sided),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patches_layer() {
        let mtl = MaterialPatch { diffuse: Some(Paint::grey(0.5)), shininess: Some(8.0), ..Default::default() };
        let scene =
            MaterialPatch { shininess: Some(64.0), fresnel: Some(Fresnel::Dielectric(1.5)), ..Default::default() };
        let m = scene.over(&mtl.over(&Material::default()));
        assert_eq!(m.diffuse, Paint::grey(0.5));
        assert_eq!(m.shininess, 64.0);
        assert_eq!(m.ambient, Paint::grey(0.2));
        assert_eq!(m.fresnel, Fresnel::Dielectric(1.5));
    }
}
