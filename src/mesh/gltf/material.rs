//! glTF materials as the fixed-function material lumina lights with, one
//! [`MaterialPatch`] per glTF material a primitive uses (a primitive
//! without one gets lumina's default material, as an OBJ face without
//! `usemtl` does: glTF's own default, a white metal of roughness 1, would
//! be one flat highlight).
//!
//! - ambient = diffuse = the base color factor's RGB; the base color
//!   texture (sRGB) in `maps.ambient` and `maps.diffuse`. Metalness does
//!   not darken them: without an environment to reflect, a metal would be
//!   black but for its highlight.
//! - alpha = the base color factor's alpha; `alphaMode` MASK gives
//!   `alpha_cutoff` (`alphaCutoff`, 0.5 by default); BLEND is drawn opaque
//!   (a warning).
//! - emission = `emissiveFactor` × KHR_materials_emissive_strength's
//!   `emissiveStrength`; the emissive texture (sRGB) in `maps.emission`.
//! - specular = mix(0.04, base color, metallic) per channel: the
//!   reflectance at normal incidence of a dielectric (4 %) or of the metal
//!   (its base color), as the metallic-roughness model defines it;
//!   shininess = 2/α² − 2 with α = roughness², clamped to 0..=1000 (the
//!   Blinn-Phong exponent whose lobe matches a GGX lobe of that α at its
//!   peak).
//! - `doubleSided` → `double_sided` (lit on both sides whatever the light
//!   model).
//! - a sampler's `wrapS` / `wrapT` → the maps' wrap (REPEAT, CLAMP_TO_EDGE,
//!   MIRRORED_REPEAT); its filters are not used: `lumina render --filter`
//!   decides.

use super::Notes;
use super::buffers::{self, Fail, fail, valid};
use crate::lighting::{Color, MaterialPatch, Paint, TextureMaps};
use crate::texture::{Texture, TextureMap, Wrap};
use gltf::json;
use std::borrow::Cow;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// The shininess of a roughness: 2/α² − 2 with α = roughness², in 0..=1000.
pub(crate) fn shininess(roughness: f32) -> f32 {
    let alpha = f64::from(roughness.clamp(0.0, 1.0)).powi(2);
    let s = 2.0 / (alpha * alpha) - 2.0;
    if s.is_finite() { s.clamp(0.0, 1000.0) as f32 } else { 1000.0 }
}

/// The materials of one file, converted as primitives use them.
pub(super) struct Materials {
    /// Per glTF material, its index in `patches` once converted.
    map: Vec<Option<u32>>,
    patches: Vec<MaterialPatch>,
    /// Decoded images, by image index and whether decoded as sRGB.
    images: HashMap<(usize, bool), Arc<Texture>>,
}

impl Materials {
    pub fn new(count: usize) -> Self {
        Materials { map: vec![None; count], patches: vec![], images: HashMap::new() }
    }

    pub fn into_patches(self) -> Vec<MaterialPatch> {
        self.patches
    }

    /// The mesh's material index of glTF material `m` (converted on first
    /// use); `pointer` is where the primitive names it.
    pub fn index(
        &mut self,
        root: &json::Root,
        buffers: &[Cow<'_, [u8]>],
        dir: &Path,
        m: usize,
        notes: &mut Notes,
        pointer: &str,
    ) -> Result<u32, Fail> {
        let slot = *self.map.get(m).ok_or_else(|| fail(pointer, format!("there is no material {m}")))?;
        if let Some(k) = slot {
            return Ok(k);
        }
        let patch = self.convert(root, buffers, dir, m, notes)?;
        self.patches.push(patch);
        let k = (self.patches.len() - 1) as u32;
        self.map[m] = Some(k);
        Ok(k)
    }

    fn convert(
        &mut self,
        root: &json::Root,
        buffers: &[Cow<'_, [u8]>],
        dir: &Path,
        m: usize,
        notes: &mut Notes,
    ) -> Result<MaterialPatch, Fail> {
        let pointer = format!("/materials/{m}");
        let mat = &root.materials[m];
        let pbr = &mat.pbr_metallic_roughness;
        let [r, g, b, a] = pbr.base_color_factor.0;
        let finite_nonneg = |v: &[f32], key: &str| {
            if v.iter().all(|c| c.is_finite() && *c >= 0.0) {
                Ok(())
            } else {
                Err(fail(format!("{pointer}/{key}"), format!("components must be finite and >= 0, got {v:?}")))
            }
        };
        finite_nonneg(&[r, g, b, a], "pbrMetallicRoughness/baseColorFactor")?;
        let strength =
            mat.extensions.as_ref().and_then(|e| e.emissive_strength.as_ref()).map_or(1.0, |s| s.emissive_strength.0);
        let emissive = mat.emissive_factor.0.map(|c| c * strength);
        finite_nonneg(&emissive, "emissiveFactor")?;
        let metallic = pbr.metallic_factor.0;
        let roughness = pbr.roughness_factor.0;
        if !(metallic.is_finite() && roughness.is_finite()) {
            return Err(fail(
                format!("{pointer}/pbrMetallicRoughness"),
                "metallicFactor and roughnessFactor must be finite",
            ));
        }
        let metallic = metallic.clamp(0.0, 1.0);
        let base = Color::new(r, g, b);
        let mix = |c: f32| 0.04 * (1.0 - metallic) + c * metallic;
        let specular = Color::new(mix(r), mix(g), mix(b));
        let alpha_cutoff = match valid(&mat.alpha_mode) {
            Some(json::material::AlphaMode::Opaque) => None,
            Some(json::material::AlphaMode::Mask) => {
                let c = mat.alpha_cutoff.as_ref().map_or(0.5, |c| c.0);
                if !(c.is_finite() && c >= 0.0) {
                    return Err(fail(format!("{pointer}/alphaCutoff"), format!("must be finite and >= 0, got {c}")));
                }
                Some(c)
            }
            Some(json::material::AlphaMode::Blend) => {
                notes.once("alpha mode BLEND is drawn opaque: lumina does not blend");
                None
            }
            None => return Err(fail(format!("{pointer}/alphaMode"), "not a valid alpha mode")),
        };
        if pbr.metallic_roughness_texture.is_some() {
            notes.once("metallic-roughness textures are not used (their factors are)");
        }
        if mat.normal_texture.is_some() || mat.occlusion_texture.is_some() {
            notes.once("normal and occlusion textures are not used");
        }
        let base_map = match &pbr.base_color_texture {
            Some(info) => {
                self.map(root, buffers, dir, info, &format!("{pointer}/pbrMetallicRoughness/baseColorTexture"), notes)?
            }
            None => None,
        };
        let emission_map = match &mat.emissive_texture {
            Some(info) => self.map(root, buffers, dir, info, &format!("{pointer}/emissiveTexture"), notes)?,
            None => None,
        };
        Ok(MaterialPatch {
            emission: Some(Paint::Rgb(Color::new(emissive[0], emissive[1], emissive[2]))),
            ambient: Some(Paint::Rgb(base)),
            diffuse: Some(Paint::Rgb(base)),
            specular: Some(Paint::Rgb(specular)),
            shininess: Some(shininess(roughness)),
            fresnel: None,
            maps: TextureMaps { emission: emission_map, ambient: base_map.clone(), diffuse: base_map, specular: None },
            alpha: Some(a.min(1.0)),
            alpha_cutoff,
            double_sided: Some(mat.double_sided),
        })
    }

    /// A color texture (decoded as sRGB) with its sampler's wrap modes.
    fn map(
        &mut self,
        root: &json::Root,
        buffers: &[Cow<'_, [u8]>],
        dir: &Path,
        info: &json::texture::Info,
        pointer: &str,
        notes: &mut Notes,
    ) -> Result<Option<TextureMap>, Fail> {
        if info.tex_coord != 0 {
            notes.once(format!("textures on TEXCOORD_{} are not used (lumina reads TEXCOORD_0)", info.tex_coord));
            return Ok(None);
        }
        let t = info.index.value();
        let tp = format!("/textures/{t}");
        let texture =
            root.textures.get(t).ok_or_else(|| fail(format!("{pointer}/index"), format!("there is no texture {t}")))?;
        let wrap = match texture.sampler {
            None => [Wrap::Repeat; 2],
            Some(s) => {
                let sp = format!("/samplers/{}", s.value());
                let sampler = root
                    .samplers
                    .get(s.value())
                    .ok_or_else(|| fail(format!("{tp}/sampler"), format!("there is no sampler {}", s.value())))?;
                let wrap = |w: &json::validation::Checked<json::texture::WrappingMode>, key: &str| match valid(w) {
                    Some(json::texture::WrappingMode::Repeat) => Ok(Wrap::Repeat),
                    Some(json::texture::WrappingMode::ClampToEdge) => Ok(Wrap::Clamp),
                    Some(json::texture::WrappingMode::MirroredRepeat) => Ok(Wrap::Mirror),
                    None => Err(fail(format!("{sp}/{key}"), "not a valid wrap mode")),
                };
                [wrap(&sampler.wrap_s, "wrapS")?, wrap(&sampler.wrap_t, "wrapT")?]
            }
        };
        let i = texture.source.value();
        let ip = format!("/images/{i}");
        if let Some(texture) = self.images.get(&(i, true)) {
            return Ok(Some(TextureMap { texture: texture.clone(), wrap }));
        }
        let image = root.images.get(i).ok_or_else(|| fail(format!("{tp}/source"), format!("there is no image {i}")))?;
        let bytes: Cow<'_, [u8]> = match (&image.uri, image.buffer_view) {
            (Some(uri), _) => buffers::resolve_uri(dir, uri, &format!("{ip}/uri"))?,
            (None, Some(v)) => Cow::Borrowed(buffers::view(root, buffers, v.value())?),
            (None, None) => return Err(fail(&ip, "an image with neither a uri nor a bufferView")),
        };
        let texture = Arc::new(Texture::decode(&bytes, true).map_err(|e| fail(&ip, e.to_string()))?);
        self.images.insert((i, true), texture.clone());
        Ok(Some(TextureMap { texture, wrap }))
    }
}
