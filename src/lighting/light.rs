//! Lights and the light model.

use super::Color;
use glam::Vec3;

/// Where a light is and which way it shines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// At infinity; `direction` is the unit vector the light travels along.
    Directional {
        direction: Vec3,
    },
    Point {
        position: Vec3,
    },
    /// A point light limited to a cone around `direction` (unit), with
    /// `cos_cutoff` the cosine of the cone's half-angle.
    Spot {
        position: Vec3,
        direction: Vec3,
        cos_cutoff: f32,
        exponent: f32,
    },
}

/// One light (GL_LIGHTi), world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    pub ambient: Color,
    pub diffuse: Color,
    pub specular: Color,
    /// `[kc, kl, kq]`: att = 1 / (kc + kl d + kq d²), point and spot only.
    pub attenuation: [f32; 3],
}

impl Light {
    /// The default light of a scene without lights: a headlight shining
    /// along the camera's forward axis.
    #[must_use]
    pub fn headlight(forward: Vec3) -> Self {
        Light {
            kind: LightKind::Directional { direction: forward },
            ambient: Color::BLACK,
            diffuse: Color::WHITE,
            specular: Color::WHITE,
            attenuation: [1.0, 0.0, 0.0],
        }
    }
}

/// The specular term's model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpecularModel {
    /// Blinn's half vector: (n·h)^s, h = normalize(l + v).
    #[default]
    Blinn,
    /// Phong's reflection vector: (r·v)^s, r = 2(n·l)n − l.
    Phong,
}

/// The scene-wide light model (glLightModel and the spec's extras).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightingModel {
    pub global_ambient: Color,
    pub specular: SpecularModel,
    pub local_viewer: bool,
    pub two_sided: bool,
    pub clamp_attenuation: bool,
}

impl Default for LightingModel {
    fn default() -> Self {
        LightingModel {
            global_ambient: Color::splat(0.2),
            specular: SpecularModel::Blinn,
            local_viewer: false,
            two_sided: true,
            clamp_attenuation: false,
        }
    }
}
