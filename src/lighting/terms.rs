//! The equation's colors for one frame: each material's products with each
//! light's colors, term by term, reduced once to linear RGB.
//!
//! The lighting equation is linear in its colors: every term is a product
//! of one of the material's colors (or its w(i, λ)) with one of the light's
//! (or the global ambient), times factors of geometry that do not depend
//! on the wavelength (n·l, att, spot, the specular power). So
//!
//! ```text
//! ∫ (e + a_m A + Σ_i reach_i (a_m a_i + (n·l) d_m d_i + f spec w s_i)) x̄ȳz̄ dλ
//!   = E + Σ_i reach_i (AA_i + (n·l) DD_i + f spec SS_i(cos i))
//! ```
//!
//! with each product `AA_i = ∫ a_m(λ) a_i(λ) x̄ȳz̄(λ) dλ` (then taken to linear
//! sRGB) computed once per frame. In rgb mode the products are per channel:
//! `AA_i = a_m ⊙ a_i`, exactly the equation's own products, in f32, so an
//! RGB scene draws the same bits as before there were spectra. In spectral
//! mode they are integrals over the wavelengths of the frame's
//! [`Spectra`]: the equation evaluated per wavelength, exactly, at the cost
//! per pixel of rgb mode. Only the exact Fresnel reflectances depend on the
//! angle and the wavelength together; their products are tabulated over
//! cos i (257 entries, linear between them: off by at most ~4e-5).

use super::{Color, Fresnel, Light, Material, Paint};
use crate::color::spectrum::{Observer, Spectrum, fresnel_conductor, fresnel_dielectric};
use std::collections::HashMap;
use std::sync::Arc;

/// How a frame reduces its colors: per channel (rgb) or per wavelength
/// (spectral), with the observer and wavelengths that reduce spectra.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectra {
    /// The wavelengths and the CIE 1931 observer there.
    pub observer: Observer,
    /// Whether the equation is evaluated per wavelength.
    pub spectral: bool,
}

impl Default for Spectra {
    /// Rgb mode, spectra reduced on the standard grid (360–830 nm by 5).
    fn default() -> Self {
        Spectra { observer: Observer::standard(), spectral: false }
    }
}

/// `a` times `b`, per channel, in f32: the equation's own products.
fn times(a: Color, b: Color) -> Color {
    Color::new(a.r * b.r, a.g * b.g, a.b * b.b)
}

fn color_of(c: [f64; 3]) -> Color {
    Color::from_f64(c)
}

impl Spectra {
    /// Spectral mode on the grid `start..=end` by `step` nm.
    pub fn spectral(start: f64, end: f64, step: f64) -> Spectra {
        Spectra { observer: Observer::new(start, end, step), spectral: true }
    }

    /// A light's color in rgb mode: its RGB, or its spectrum's color at
    /// luminance 1, times its scale.
    pub fn light_rgb(&self, p: &Paint) -> Color {
        match p {
            Paint::Rgb(c) => *c,
            Paint::Spectrum(s, k) => {
                let rgb = self.observer.rgb_of(&self.observer.normalized(s));
                color_of(rgb.map(|c| c * k))
            }
        }
    }

    /// A reflectance's color in rgb mode: its RGB, or its spectrum's color
    /// under D65.
    pub fn reflectance_rgb(&self, p: &Paint) -> Color {
        match p {
            Paint::Rgb(c) => *c,
            Paint::Spectrum(s, k) => {
                let v: Vec<f64> = self.observer.sample(s).iter().map(|v| v * k).collect();
                color_of(self.observer.reflectance_rgb(&v))
            }
        }
    }

    /// A light per wavelength: its spectrum at luminance 1 times its
    /// scale, or its RGB upsampled (D65 times the reflectance of it).
    pub fn light_samples(&self, p: &Paint) -> Vec<f64> {
        match p {
            Paint::Rgb(c) => {
                let c = c.to_array().map(f64::from);
                let d65 = self.observer.d65();
                match self.observer.upsample(c) {
                    Spectrum::Constant(g) => d65.iter().map(|l| l * g).collect(),
                    r => self.observer.sample(&r).iter().zip(d65).map(|(r, l)| r * l).collect(),
                }
            }
            Paint::Spectrum(s, k) => self.observer.normalized(s).iter().map(|v| v * k).collect(),
        }
    }

    /// A reflectance per wavelength: its spectrum times its scale, or its
    /// RGB upsampled.
    pub fn reflectance_samples(&self, p: &Paint) -> Vec<f64> {
        match p {
            Paint::Rgb(c) => self.observer.sample(&self.observer.upsample(c.to_array().map(f64::from))),
            Paint::Spectrum(s, k) => self.observer.sample(s).iter().map(|v| v * k).collect(),
        }
    }

    /// The linear sRGB of the product of two sampled spectra.
    fn product(&self, a: &[f64], b: &[f64]) -> Color {
        let v: Vec<f64> = a.iter().zip(b).map(|(a, b)| a * b).collect();
        color_of(self.observer.rgb_of(&v))
    }
}

/// A material as the frame's lights see it: the equation's colors, each
/// product reduced to linear RGB ([`Terms::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Terms {
    /// `e`: the emission.
    pub emission: Color,
    /// `a_m · A_global`.
    pub global: Color,
    /// Per light of the frame, in order: its products.
    pub lights: Vec<LightTerms>,
    /// The specular exponent.
    pub shininess: f32,
}

/// One light's products with a material's colors.
#[derive(Clone, Debug, PartialEq)]
pub struct LightTerms {
    /// `a_m · a_i`.
    pub ambient: Color,
    /// `d_m · d_i`.
    pub diffuse: Color,
    /// `w(i) · s_i` (`s_m · s_i` for a constant ks).
    pub specular: Specular,
}

/// A light's specular product with a material, by the angle of incidence.
#[derive(Clone, Debug, PartialEq)]
pub enum Specular {
    /// The same at every angle: `s_m · s_i`.
    Constant(Color),
    /// Schlick's: `normal + rest · (1 − cos i)⁵`, with `normal = F0 · s_i`
    /// and `rest = (1 − F0) · s_i`.
    Schlick {
        /// `F0 · s_i`.
        normal: Color,
        /// `(1 − F0) · s_i`.
        rest: Color,
    },
    /// Tabulated over cos i ([`FresnelTable`]).
    Table(Arc<FresnelTable>),
}

/// `(1 − c)⁵`, as the scalar and the lanes both compute it.
#[inline(always)]
pub(crate) fn fifth(c: f32) -> f32 {
    let m = 1.0 - c;
    let m2 = m * m;
    m2 * m2 * m
}

impl Specular {
    /// The product at an angle of incidence of cosine `cos_i` (0..=1).
    pub fn at(&self, cos_i: f32) -> Color {
        match self {
            Specular::Constant(c) => *c,
            Specular::Schlick { normal, rest } => {
                let f = fifth(cos_i);
                Color::new(normal.r + rest.r * f, normal.g + rest.g * f, normal.b + rest.b * f)
            }
            Specular::Table(t) => t.at(cos_i),
        }
    }
}

/// A product tabulated over cos i: `TABLE + 1` entries at cos i = j / TABLE.
#[derive(Clone, Debug, PartialEq)]
pub struct FresnelTable(pub Vec<Color>);

/// Intervals of [`FresnelTable`].
pub const TABLE: usize = 256;

impl FresnelTable {
    /// The product at `cos_i` (clamped to 0..=1), linear between entries.
    pub fn at(&self, cos_i: f32) -> Color {
        let x = cos_i.clamp(0.0, 1.0) * TABLE as f32;
        let j = (x as usize).min(TABLE - 1);
        let f = x - j as f32;
        let (a, b) = (self.0[j], self.0[j + 1]);
        Color::new(a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f)
    }
}

impl Terms {
    /// The material `m`'s products with each of `lights` and with the
    /// global ambient `global`, reduced as `spectra` says.
    pub fn new(m: &Material, lights: &[Light], global: &Paint, spectra: &Spectra) -> Terms {
        if spectra.spectral {
            Self::spectral(m, lights, global, spectra)
        } else {
            Self::rgb(m, lights, global, spectra)
        }
    }

    /// [`Terms::new`] with the lights and global ambient of `env`.
    pub fn for_env(m: &Material, env: &super::Environment, spectra: &Spectra) -> Terms {
        Terms::new(m, &env.lights, &env.model.global_ambient, spectra)
    }

    fn rgb(m: &Material, lights: &[Light], global: &Paint, spectra: &Spectra) -> Terms {
        let r = |p: &Paint| spectra.reflectance_rgb(p);
        let l = |p: &Paint| spectra.light_rgb(p);
        let (ambient, diffuse, specular) = (r(&m.ambient), r(&m.diffuse), r(&m.specular));
        // w(cos i) per channel: a reflectance for each angle, under D65.
        let table = |w: &dyn Fn(f64, f64) -> f64| -> Vec<Color> {
            (0..=TABLE)
                .map(|j| {
                    let cos = j as f64 / TABLE as f64;
                    let v: Vec<f64> = spectra.observer.wavelengths.iter().map(|&nm| w(cos, nm)).collect();
                    color_of(spectra.observer.reflectance_rgb(&v))
                })
                .collect()
        };
        let w = fresnel_of(&m.fresnel);
        let w_table = w.as_ref().map(|w| table(w.as_ref()));
        let f0 = match &m.fresnel {
            Fresnel::Schlick(f0) => Some(r(f0)),
            _ => None,
        };
        Terms {
            emission: l(&m.emission),
            global: times(ambient, l(global)),
            lights: lights
                .iter()
                .map(|light| {
                    let s_i = l(&light.specular);
                    LightTerms {
                        ambient: times(ambient, l(&light.ambient)),
                        diffuse: times(diffuse, l(&light.diffuse)),
                        specular: match (&f0, &w_table) {
                            (Some(f0), _) => Specular::Schlick {
                                normal: times(*f0, s_i),
                                rest: times(Color::new(1.0 - f0.r, 1.0 - f0.g, 1.0 - f0.b), s_i),
                            },
                            (None, Some(t)) => {
                                Specular::Table(Arc::new(FresnelTable(t.iter().map(|w| times(*w, s_i)).collect())))
                            }
                            (None, None) => Specular::Constant(times(specular, s_i)),
                        },
                    }
                })
                .collect(),
            shininess: m.shininess,
        }
    }

    fn spectral(m: &Material, lights: &[Light], global: &Paint, spectra: &Spectra) -> Terms {
        let r = |p: &Paint| spectra.reflectance_samples(p);
        let l = |p: &Paint| spectra.light_samples(p);
        let (ambient, diffuse, specular) = (r(&m.ambient), r(&m.diffuse), r(&m.specular));
        let nm = &spectra.observer.wavelengths;
        let w = fresnel_of(&m.fresnel);
        let f0 = match &m.fresnel {
            Fresnel::Schlick(f0) => Some(r(f0)),
            _ => None,
        };
        Terms {
            emission: color_of(spectra.observer.rgb_of(&l(&m.emission))),
            global: spectra.product(&ambient, &l(global)),
            lights: lights
                .iter()
                .map(|light| {
                    let s_i = l(&light.specular);
                    LightTerms {
                        ambient: spectra.product(&ambient, &l(&light.ambient)),
                        diffuse: spectra.product(&diffuse, &l(&light.diffuse)),
                        specular: match (&f0, &w) {
                            (Some(f0), _) => {
                                let rest: Vec<f64> = f0.iter().map(|f| 1.0 - f).collect();
                                Specular::Schlick {
                                    normal: spectra.product(f0, &s_i),
                                    rest: spectra.product(&rest, &s_i),
                                }
                            }
                            (None, Some(w)) => Specular::Table(Arc::new(FresnelTable(
                                (0..=TABLE)
                                    .map(|j| {
                                        let cos = j as f64 / TABLE as f64;
                                        let v: Vec<f64> = nm.iter().map(|&nm| w(cos, nm)).collect();
                                        spectra.product(&v, &s_i)
                                    })
                                    .collect(),
                            ))),
                            (None, None) => Specular::Constant(spectra.product(&specular, &s_i)),
                        },
                    }
                })
                .collect(),
            shininess: m.shininess,
        }
    }

    /// These terms with a vertex's own ambient and diffuse products (its
    /// color's, [`VertexTerms`]) in place of the material's.
    #[must_use]
    pub fn with_vertex(&self, v: &[Color]) -> Terms {
        let mut t = self.clone();
        t.global = v[0];
        for (i, light) in t.lights.iter_mut().enumerate() {
            (light.ambient, light.diffuse) = (v[1 + 2 * i], v[2 + 2 * i]);
        }
        t
    }

    /// These terms with texels multiplying their material's colors, each
    /// term by its own ([`crate::lighting::TextureMaps`], GL's
    /// `GL_MODULATE`): the equation is linear in each material color, so
    /// multiplying the color multiplies its products. A tabulated w(i, λ)
    /// has no color to multiply, and keeps its own.
    pub fn modulated(&self, t: &Texels) -> Terms {
        let mut out = self.clone();
        out.emission = self.emission * t.emission;
        out.global = self.global * t.ambient;
        for light in &mut out.lights {
            light.ambient = light.ambient * t.ambient;
            light.diffuse = light.diffuse * t.diffuse;
            light.specular = match &light.specular {
                Specular::Constant(c) => Specular::Constant(*c * t.specular),
                Specular::Schlick { normal, rest } => {
                    Specular::Schlick { normal: *normal * t.specular, rest: *rest * t.specular }
                }
                table @ Specular::Table(_) => table.clone(),
            };
        }
        out
    }
}

/// The filtered texels of a material's textures at one fragment, linear
/// RGB, white for a term without a texture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Texels {
    /// Multiplies the emission.
    pub emission: Color,
    /// Multiplies the ambient reflectance.
    pub ambient: Color,
    /// Multiplies the diffuse reflectance.
    pub diffuse: Color,
    /// Multiplies the specular reflectance.
    pub specular: Color,
    /// The diffuse map's texel's alpha (1 without one), which multiplies
    /// the material's for its alpha mask.
    pub alpha: f32,
}

impl Default for Texels {
    fn default() -> Self {
        Texels {
            emission: Color::WHITE,
            ambient: Color::WHITE,
            diffuse: Color::WHITE,
            specular: Color::WHITE,
            alpha: 1.0,
        }
    }
}

/// The exact Fresnel reflectance of `fresnel` by (cos i, nm), if it has
/// one (Schlick's and the constant are products of their own).
#[allow(clippy::type_complexity)]
fn fresnel_of(fresnel: &Fresnel) -> Option<Box<dyn Fn(f64, f64) -> f64>> {
    match fresnel {
        Fresnel::Constant | Fresnel::Schlick(_) => None,
        Fresnel::Dielectric(ior) => {
            let ior = *ior;
            Some(Box::new(move |cos, _| fresnel_dielectric(cos, ior)))
        }
        Fresnel::Conductor { n, k } => {
            let (n, k) = (n.clone(), k.clone());
            Some(Box::new(move |cos, nm| fresnel_conductor(cos, n.at(nm), k.at(nm))))
        }
    }
}

/// Per vertex of an object whose material takes vertex colors, the
/// products its color gives: `a_v · A_global`, then per light `a_v · a_i`
/// and `d_v · d_i` (the color being both its ambient and diffuse), so
/// `1 + 2 × lights` colors a vertex, one after another.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VertexTerms {
    /// Colors per vertex.
    pub stride: usize,
    /// The products, vertex after vertex.
    pub values: Vec<Color>,
}

impl VertexTerms {
    /// The products of each of `colors` with `lights` and `global`. In
    /// spectral mode each color is upsampled to a reflectance once (equal
    /// colors share it); what a triangle interpolates between its vertices
    /// is then the reflectance spectrum, and so these products.
    pub fn new(colors: &[Color], lights: &[Light], global: &Paint, spectra: &Spectra) -> VertexTerms {
        let stride = 1 + 2 * lights.len();
        let mut values = Vec::with_capacity(colors.len() * stride);
        if spectra.spectral {
            let g = spectra.light_samples(global);
            let ls: Vec<[Vec<f64>; 2]> =
                lights.iter().map(|l| [spectra.light_samples(&l.ambient), spectra.light_samples(&l.diffuse)]).collect();
            let mut seen: HashMap<[u32; 3], usize> = HashMap::new();
            for c in colors {
                let key = c.to_array().map(f32::to_bits);
                if let Some(&at) = seen.get(&key) {
                    values.extend_from_within(at..at + stride);
                    continue;
                }
                seen.insert(key, values.len());
                let rho = spectra.reflectance_samples(&Paint::Rgb(*c));
                values.push(spectra.product(&rho, &g));
                for [a, d] in &ls {
                    values.push(spectra.product(&rho, a));
                    values.push(spectra.product(&rho, d));
                }
            }
        } else {
            let g = spectra.light_rgb(global);
            let ls: Vec<[Color; 2]> =
                lights.iter().map(|l| [spectra.light_rgb(&l.ambient), spectra.light_rgb(&l.diffuse)]).collect();
            for &c in colors {
                values.push(times(c, g));
                for [a, d] in &ls {
                    values.push(times(c, *a));
                    values.push(times(c, *d));
                }
            }
        }
        VertexTerms { stride, values }
    }

    /// Vertex `v`'s products.
    pub fn of(&self, v: usize) -> &[Color] {
        &self.values[v * self.stride..(v + 1) * self.stride]
    }

    /// The products of vertices `v` blended with weights `w`, each as
    /// `(a w₀ + b w₁) + c w₂` (what a point of their triangle has).
    pub fn blend(&self, v: [usize; 3], w: [f32; 3]) -> Vec<Color> {
        let [a, b, c] = v.map(|v| self.of(v));
        (0..self.stride).map(|k| (a[k] * w[0] + b[k] * w[1]) + c[k] * w[2]).collect()
    }

    /// The mean of vertices `v`'s products, `(a + b + c) · ⅓`.
    pub fn mean(&self, v: [usize; 3]) -> Vec<Color> {
        let [a, b, c] = v.map(|v| self.of(v));
        (0..self.stride).map(|k| (a[k] + b[k] + c[k]) * (1.0 / 3.0)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn rgb_products_are_the_equations() {
        let m = Material {
            ambient: Paint::Rgb(Color::new(0.3, 0.2, 0.1)),
            diffuse: Paint::Rgb(Color::new(0.7, 0.5, 0.3)),
            specular: Paint::Rgb(Color::new(0.5, 0.6, 0.7)),
            ..Material::default()
        };
        let mut light = Light::headlight(Vec3::Z);
        light.ambient = Paint::Rgb(Color::new(0.1, 0.2, 0.3));
        let t = Terms::new(&m, &[light], &Paint::grey(0.2), &Spectra::default());
        assert_eq!(t.global, Color::new(0.3 * 0.2, 0.2 * 0.2, 0.1 * 0.2));
        assert_eq!(t.lights[0].ambient, Color::new(0.3 * 0.1, 0.2 * 0.2, 0.1 * 0.3));
        assert_eq!(t.lights[0].specular, Specular::Constant(Color::new(0.5, 0.6, 0.7)));
    }

    #[test]
    fn grey_scenes_agree_in_both_modes() {
        let m = Material { diffuse: Paint::grey(0.6), ..Material::default() };
        let mut light = Light::headlight(Vec3::Z);
        light.diffuse = Paint::grey(0.8);
        let rgb = Terms::new(&m, std::slice::from_ref(&light), &Paint::grey(0.2), &Spectra::default());
        let spectral = Terms::new(&m, &[light], &Paint::grey(0.2), &Spectra::spectral(360.0, 830.0, 5.0));
        let close = |a: Color, b: Color| (a.r - b.r).abs().max((a.g - b.g).abs()).max((a.b - b.b).abs()) < 1e-6;
        assert!(close(rgb.global, spectral.global), "{rgb:?} {spectral:?}");
        assert!(close(rgb.lights[0].diffuse, spectral.lights[0].diffuse));
    }

    #[test]
    fn schlick_and_tables_at_the_ends() {
        let s = Specular::Schlick { normal: Color::splat(0.04), rest: Color::splat(0.96) };
        assert_eq!(s.at(1.0), Color::splat(0.04));
        assert_eq!(s.at(0.0), Color::splat(1.0));
        let m = Material { fresnel: Fresnel::Dielectric(1.5), ..Material::default() };
        let t = Terms::new(&m, &[Light::headlight(Vec3::Z)], &Paint::BLACK, &Spectra::default());
        let Specular::Table(table) = &t.lights[0].specular else { panic!() };
        assert!((table.at(1.0).g - 0.04).abs() < 1e-6 && (table.at(0.0).g - 1.0).abs() < 1e-6);
        // Between entries, within the linear interpolation's error.
        let exact = fresnel_dielectric(0.3, 1.5) as f32;
        assert!((table.at(0.3).r - exact).abs() < 5e-5, "{} {exact}", table.at(0.3).r);
    }
}
