//! The scene file as serde reads it: every value optional and wrapped in
//! [`Spanned`], so that validation can say on which line it stands.
//! `deny_unknown_fields` makes a misspelt key an error, not a default.

use serde::Deserialize;
use toml::Spanned;

pub(super) type Field<T> = Option<Spanned<T>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub image: Field<RawImage>,
    pub camera: Field<RawCamera>,
    pub render: Field<RawRender>,
    pub lighting: Field<RawLighting>,
    #[serde(default)]
    pub light: Vec<Spanned<RawLight>>,
    #[serde(default)]
    pub object: Vec<Spanned<RawObject>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawImage {
    pub width: Field<i64>,
    pub height: Field<i64>,
    pub background: Field<RawBackground>,
    pub gamma: Field<String>,
    pub samples: Field<i64>,
}

/// `[image] background`: a color, or `"transparent"`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawBackground {
    Color(Vec<f64>),
    Word(String),
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera {
    pub projection: Field<String>,
    pub position: Field<Vec<f64>>,
    pub target: Field<Vec<f64>>,
    pub up: Field<Vec<f64>>,
    pub fov_y: Field<f64>,
    pub ortho_height: Field<f64>,
    pub near: Field<f64>,
    pub far: Field<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRender {
    pub shading: Field<String>,
    pub interpolation: Field<String>,
    pub cull: Field<String>,
    pub normals: Field<String>,
    pub normal_weighting: Field<String>,
    pub filter: Field<String>,
    pub color: Field<String>,
    pub wavelengths: Field<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLighting {
    /// RGB or a spectrum: read in validation.
    pub global_ambient: Field<toml::Value>,
    pub specular: Field<String>,
    pub local_viewer: Field<bool>,
    pub two_sided: Field<bool>,
    pub clamp_attenuation: Field<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLight {
    #[serde(rename = "type")]
    pub kind: Field<String>,
    pub direction: Field<Vec<f64>>,
    pub position: Field<Vec<f64>>,
    pub ambient: Field<toml::Value>,
    pub diffuse: Field<toml::Value>,
    pub specular: Field<toml::Value>,
    pub attenuation: Field<Vec<f64>>,
    pub cutoff: Field<f64>,
    pub exponent: Field<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObject {
    pub mesh: Field<String>,
    pub surface: Field<RawSurface>,
    pub translate: Field<Vec<f64>>,
    /// A number or an array of three: checked in validation.
    pub scale: Field<toml::Value>,
    pub rotate: Field<Vec<f64>>,
    pub shading: Field<String>,
    pub interpolation: Field<String>,
    pub cull: Field<String>,
    pub normals: Field<String>,
    pub normal_weighting: Field<String>,
    pub filter: Field<String>,
    pub material: Field<RawMaterial>,
}

/// `surface = { type = …, … }`: every key any type takes; validation says
/// which apply to the type given.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSurface {
    #[serde(rename = "type")]
    pub kind: Field<String>,
    pub radius: Field<f64>,
    pub major: Field<f64>,
    pub minor: Field<f64>,
    pub height: Field<f64>,
    pub caps: Field<bool>,
    pub file: Field<String>,
    pub segments: Field<Vec<i64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    pub emission: Field<toml::Value>,
    pub ambient: Field<toml::Value>,
    pub diffuse: Field<toml::Value>,
    pub specular: Field<toml::Value>,
    pub shininess: Field<f64>,
    pub specular_reflectance: Field<toml::Value>,
    /// `"vertex"`: the mesh's vertex colors as ambient and diffuse.
    pub color: Field<String>,
    pub alpha: Field<f64>,
    pub alpha_cutoff: Field<f64>,
    pub double_sided: Field<bool>,
}
