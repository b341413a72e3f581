//! Materials: how a surface answers each term of the lighting equation.

use super::Color;

/// The fixed-function material (GL_EMISSION, GL_AMBIENT, GL_DIFFUSE,
/// GL_SPECULAR, GL_SHININESS).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// GL_EMISSION: color given off, whatever the lights.
    pub emission: Color,
    /// GL_AMBIENT: reflectance of ambient light, global and per light.
    pub ambient: Color,
    /// GL_DIFFUSE: reflectance of diffuse light, scaled by max(n·l, 0).
    pub diffuse: Color,
    /// GL_SPECULAR: reflectance of the specular highlight.
    pub specular: Color,
    /// GL_SHININESS: the specular exponent, 0..=1000 (beyond OpenGL's 128).
    pub shininess: f32,
}

impl Default for Material {
    /// The spec's defaults (OpenGL's, but for a dimmer specular).
    fn default() -> Self {
        Material {
            emission: Color::BLACK,
            ambient: Color::splat(0.2),
            diffuse: Color::splat(0.8),
            specular: Color::splat(0.3),
            shininess: 32.0,
        }
    }
}

impl Material {
    /// This material with `color` as its ambient and diffuse colors: what a
    /// vertex color does to it (GL's `GL_COLOR_MATERIAL` with
    /// `GL_AMBIENT_AND_DIFFUSE`).
    #[must_use]
    pub fn with_color(self, color: Color) -> Material {
        Material { ambient: color, diffuse: color, ..self }
    }
}

/// Some of a material's terms: what an `.mtl` entry or a scene's
/// `[object.material]` sets, laid over another material.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MaterialPatch {
    /// Replaces [`Material::emission`] (`.mtl` `Ke`); `None` keeps the base's.
    pub emission: Option<Color>,
    /// Replaces [`Material::ambient`] (`.mtl` `Ka`); `None` keeps the base's.
    pub ambient: Option<Color>,
    /// Replaces [`Material::diffuse`] (`.mtl` `Kd`); `None` keeps the base's.
    pub diffuse: Option<Color>,
    /// Replaces [`Material::specular`] (`.mtl` `Ks`); `None` keeps the base's.
    pub specular: Option<Color>,
    /// Replaces [`Material::shininess`] (`.mtl` `Ns`); `None` keeps the base's.
    pub shininess: Option<f32>,
}

impl MaterialPatch {
    /// `base` with this patch's terms in place of its own.
    #[must_use]
    pub fn over(&self, base: Material) -> Material {
        Material {
            emission: self.emission.unwrap_or(base.emission),
            ambient: self.ambient.unwrap_or(base.ambient),
            diffuse: self.diffuse.unwrap_or(base.diffuse),
            specular: self.specular.unwrap_or(base.specular),
            shininess: self.shininess.unwrap_or(base.shininess),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patches_layer() {
        let mtl = MaterialPatch { diffuse: Some(Color::splat(0.5)), shininess: Some(8.0), ..Default::default() };
        let scene = MaterialPatch { shininess: Some(64.0), ..Default::default() };
        let m = scene.over(mtl.over(Material::default()));
        assert_eq!(m.diffuse, Color::splat(0.5));
        assert_eq!(m.shininess, 64.0);
        assert_eq!(m.ambient, Color::splat(0.2));
    }
}
