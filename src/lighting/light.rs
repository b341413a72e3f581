//! Lights and the light model.

use super::Paint;
use glam::Vec3;

/// Where a light is and which way it shines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// At infinity.
    Directional {
        /// Unit vector the light travels along, from the light into the scene.
        direction: Vec3,
    },
    /// At a position, shining every way.
    Point {
        /// Where the light is, in the space of the shaded points.
        position: Vec3,
    },
    /// A point light limited to a cone around `direction`.
    Spot {
        /// Where the light is, in the space of the shaded points.
        position: Vec3,
        /// Unit vector along the cone's axis, away from the light.
        direction: Vec3,
        /// Cosine of the cone's half-angle (the scene's `cutoff`, 0..=90°): a
        /// point with `c = (-l)·direction` below it gets no light.
        cos_cutoff: f32,
        /// The spot exponent, 0..=128: inside the cone the light is scaled by
        /// `c^exponent`.
        exponent: f32,
    },
}

/// One light (GL_LIGHTi), world space.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// What kind of light, with its position and direction.
    pub kind: LightKind,
    /// GL_AMBIENT: the light's ambient color (may exceed 1).
    pub ambient: Paint,
    /// GL_DIFFUSE: the light's diffuse color (may exceed 1).
    pub diffuse: Paint,
    /// GL_SPECULAR: the light's specular color (may exceed 1).
    pub specular: Paint,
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
            ambient: Paint::BLACK,
            diffuse: Paint::WHITE,
            specular: Paint::WHITE,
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
#[derive(Clone, Debug, PartialEq)]
pub struct LightingModel {
    /// GL_LIGHT_MODEL_AMBIENT: ambient light everywhere, reflected by each
    /// material's ambient color.
    pub global_ambient: Paint,
    /// How the specular term is computed.
    pub specular: SpecularModel,
    /// GL_LIGHT_MODEL_LOCAL_VIEWER: true, v = normalize(eye − p) at each
    /// point; false, v is the constant direction toward the viewer. The
    /// frame picks its [`Viewer`](crate::lighting::Viewer) by it.
    pub local_viewer: bool,
    /// GL_LIGHT_MODEL_TWO_SIDE: back-facing fragments are lit with the
    /// negated normal.
    pub two_sided: bool,
    /// Whether attenuation is clamped to at most 1 (OpenGL does not clamp).
    pub clamp_attenuation: bool,
}

impl Default for LightingModel {
    fn default() -> Self {
        LightingModel {
            global_ambient: Paint::grey(0.2),
            specular: SpecularModel::Blinn,
            local_viewer: false,
            two_sided: true,
            clamp_attenuation: false,
        }
    }
}
