//! The lighting equation, as one pure function.

use super::{Color, Light, LightKind, LightingModel, SpecularModel, Terms};
use glam::Vec3;

/// Where the viewer is, for the specular term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viewer {
    /// `local_viewer = true`: v = normalize(eye − p).
    Local {
        /// The eye, in the space of the shaded points.
        eye: Vec3,
    },
    /// `local_viewer = false`: v is one constant unit vector toward the
    /// viewer (minus the camera's forward axis).
    Infinite {
        /// Unit vector toward the viewer.
        toward_viewer: Vec3,
    },
}

impl Viewer {
    fn direction_from(self, p: Vec3) -> Vec3 {
        match self {
            Viewer::Local { eye } => (eye - p).normalize_or_zero(),
            Viewer::Infinite { toward_viewer } => toward_viewer,
        }
    }
}

/// Everything the equation reads besides the surface point and material.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The scene-wide light model.
    pub model: LightingModel,
    /// The lights, in order. Empty means none: the default headlight is
    /// added by the frame, not here.
    pub lights: Vec<Light>,
    /// Where the specular term's `v` points.
    pub viewer: Viewer,
}

/// The color of point `p` with unit normal `n` (world space), of a
/// material whose colors' products with the lights are `t`:
///
/// ```text
/// color = e + a_m * A_global
///        + sum_i att_i * spot_i * ( a_m * a_i
///                                 + max(n·l_i, 0) * d_m * d_i
///                                 + f_i * spec_i * w(i) * s_i )
/// ```
///
/// with `l_i` the unit vector from `p` toward light i, `f_i = 1` if
/// `n·l_i > 0` else 0, `spec_i = max(n·h_i, 0)^s` (Blinn) or
/// `max(r_i·v, 0)^s` (Phong), `0^0 = 1`, and `w(i)` the specular
/// reflectance at the angle of incidence (cos i = max(n·l_i, 0); the
/// classic model's constant `s_m`). Each product of colors is `t`'s
/// ([`Terms`]): per channel in rgb mode, integrated over the wavelengths in
/// spectral mode. The result is clamped to `[0, 1]` per channel. A zero `n`
/// (a vertex whose adjacent faces cancel) leaves emission and ambient terms
/// only.
#[must_use]
pub fn shade(p: Vec3, n: Vec3, t: &Terms, env: &Environment) -> Color {
    shade_explained(p, n, t, env, &mut ())
}

/// Hears the terms of the lighting equation as [`shade_explained`]
/// evaluates them; `--debug-pixel` prints them. Every method does nothing
/// by default, and `()` hears nothing, so [`shade`] costs no more for it.
pub trait Explain {
    /// `e` and `a_m · A_global`, and the viewer direction `v`.
    fn start(&mut self, _emission: Color, _global_ambient: Color, _v: Vec3) {}
    /// Light `i`: the direction `l` toward it, `att · spot`, and what its
    /// ambient, diffuse and specular terms add (reach included).
    fn light(&mut self, _i: usize, _l: Vec3, _reach: f32, _ambient: Color, _diffuse: Color, _specular: Color) {}
    /// The sum before it is clamped to `[0, 1]`.
    fn total(&mut self, _unclamped: Color) {}
}

impl Explain for () {}

/// [`shade`], telling `out` each term.
pub fn shade_explained(p: Vec3, n: Vec3, t: &Terms, env: &Environment, out: &mut impl Explain) -> Color {
    let v = env.viewer.direction_from(p);
    let mut color = t.emission + t.global;
    out.start(t.emission, t.global, v);
    for (i, light) in env.lights.iter().enumerate() {
        let (l, reach) = incidence(light, p, env.model.clamp_attenuation);
        if reach == 0.0 {
            out.light(i, l, reach, Color::BLACK, Color::BLACK, Color::BLACK);
            continue;
        }
        let lt = &t.lights[i];
        let n_dot_l = n.dot(l);
        let ambient = lt.ambient;
        let diffuse = lt.diffuse * n_dot_l.max(0.0);
        let mut term = ambient + diffuse;
        let mut specular = Color::BLACK;
        if n_dot_l > 0.0 {
            let spec = specular_term(n, l, v, n_dot_l, t.shininess, env.model.specular);
            specular = lt.specular.at(n_dot_l) * spec;
            term += specular;
        }
        out.light(i, l, reach, ambient * reach, diffuse * reach, specular * reach);
        color += term * reach;
    }
    out.total(color);
    color.clamp01()
}

/// The unit vector from `p` toward the light, and `att · spot`, the share
/// of the light that reaches `p`.
fn incidence(light: &Light, p: Vec3, clamp_attenuation: bool) -> (Vec3, f32) {
    let (position, spot) = match light.kind {
        LightKind::Directional { direction } => return (-direction, 1.0),
        LightKind::Point { position } => (position, None),
        LightKind::Spot { position, direction, cos_cutoff, exponent } => {
            (position, Some((direction, cos_cutoff, exponent)))
        }
    };
    let to_light = position - p;
    let d = to_light.length();
    // A point exactly at the light has no direction to it: only the
    // ambient term (through l = 0) remains.
    let l = if d > 0.0 { to_light / d } else { Vec3::ZERO };
    let mut reach = attenuation(light.attenuation, d, clamp_attenuation);
    if let Some((direction, cos_cutoff, exponent)) = spot {
        reach *= spot_factor((-l).dot(direction), cos_cutoff, exponent);
    }
    (l, reach)
}

/// att = 1 / (kc + kl d + kq d²), optionally clamped to 1.
fn attenuation([kc, kl, kq]: [f32; 3], d: f32, clamp: bool) -> f32 {
    let att = 1.0 / (kc + kl * d + kq * d * d);
    if clamp { att.min(1.0) } else { att }
}

/// 0 outside the cone (c < cos cutoff), else c^exponent.
fn spot_factor(c: f32, cos_cutoff: f32, exponent: f32) -> f32 {
    if c < cos_cutoff { 0.0 } else { pow0(c, exponent) }
}

/// The specular factor: (n·h)^s with Blinn's half vector, or (r·v)^s with
/// Phong's reflection of l about n.
fn specular_term(n: Vec3, l: Vec3, v: Vec3, n_dot_l: f32, shininess: f32, model: SpecularModel) -> f32 {
    let cosine = match model {
        SpecularModel::Blinn => {
            let h = l + v;
            let len = h.length();
            if len > 0.0 { n.dot(h) / len } else { 0.0 }
        }
        SpecularModel::Phong => (2.0 * n_dot_l * n - l).dot(v),
    };
    pow0(cosine.max(0.0), shininess)
}

/// `x^e` for `x >= 0`, with `0^0 = 1`.
fn pow0(x: f32, e: f32) -> f32 {
    if x > 0.0 {
        x.powf(e)
    } else if e == 0.0 {
        1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::{Material, Paint};

    /// The equation for a material with RGB colors.
    fn shade(p: Vec3, n: Vec3, m: &Material, env: &Environment) -> Color {
        super::shade(p, n, &Terms::for_env(m, env, &Default::default()), env)
    }

    fn env(lights: Vec<Light>) -> Environment {
        Environment {
            model: LightingModel { global_ambient: Paint::BLACK, ..LightingModel::default() },
            lights,
            viewer: Viewer::Infinite { toward_viewer: Vec3::Z },
        }
    }

    fn matte() -> Material {
        Material {
            ambient: Paint::Rgb(Color::BLACK),
            specular: Paint::Rgb(Color::BLACK),
            diffuse: Paint::Rgb(Color::splat(0.5)),
            ..Material::default()
        }
    }

    #[test]
    fn lambert_at_sixty_degrees() {
        let dir = Vec3::new(0.0, -(60f32.to_radians().sin()), -(60f32.to_radians().cos()));
        let e = env(vec![Light::headlight(dir)]);
        let c = shade(Vec3::ZERO, Vec3::Z, &matte(), &e);
        assert!((c.r - 0.25).abs() < 1e-6, "{c:?}");
    }

    #[test]
    fn point_light_attenuation() {
        let mut light = Light::headlight(Vec3::Z);
        light.kind = LightKind::Point { position: Vec3::new(0.0, 0.0, 2.0) };
        light.attenuation = [0.5, 0.25, 0.125];
        let c = shade(Vec3::ZERO, Vec3::Z, &matte(), &env(vec![light.clone()]));
        // att = 1 / (0.5 + 0.5 + 0.5) = 2/3; n·l = 1.
        assert!((c.r - 0.5 * 2.0 / 3.0).abs() < 1e-6, "{c:?}");
        let mut e = env(vec![light.clone()]);
        e.model.clamp_attenuation = true;
        light.attenuation = [0.25, 0.0, 0.0];
        e.lights = vec![light.clone()];
        assert!((shade(Vec3::ZERO, Vec3::Z, &matte(), &e).r - 0.5).abs() < 1e-6);
    }

    #[test]
    fn spot_cone_and_exponent() {
        let mut light = Light::headlight(Vec3::Z);
        light.ambient = Paint::grey(1.0);
        let cos_cutoff = 30f32.to_radians().cos();
        light.kind =
            LightKind::Spot { position: Vec3::new(0.0, 0.0, 1.0), direction: -Vec3::Z, cos_cutoff, exponent: 2.0 };
        let m = Material { ambient: Paint::Rgb(Color::splat(0.1)), ..matte() };
        let inside = shade(Vec3::ZERO, Vec3::Z, &m, &env(vec![light.clone()]));
        assert!((inside.r - (0.1 + 0.5)).abs() < 1e-6, "{inside:?}");
        // 45° off axis: outside the 30° cone, even the light's ambient is gone.
        let outside = shade(Vec3::new(1.0, 0.0, 0.0), Vec3::Z, &m, &env(vec![light.clone()]));
        assert_eq!(outside, Color::BLACK);
    }

    #[test]
    fn blinn_and_phong_highlights() {
        // Light from 45° in the xz plane, viewer along +z, shininess 1.
        let dir = -Vec3::new(1.0, 0.0, 1.0).normalize();
        let m = Material {
            diffuse: Paint::Rgb(Color::BLACK),
            ambient: Paint::Rgb(Color::BLACK),
            specular: Paint::Rgb(Color::WHITE),
            shininess: 1.0,
            ..Material::default()
        };
        let mut e = env(vec![Light::headlight(dir)]);
        let blinn = shade(Vec3::ZERO, Vec3::Z, &m, &e).r;
        // h is at 22.5° from n.
        assert!((blinn - 22.5f32.to_radians().cos()).abs() < 1e-6, "{blinn}");
        e.model.specular = SpecularModel::Phong;
        let phong = shade(Vec3::ZERO, Vec3::Z, &m, &e).r;
        // r is at 45° on the other side of n, so r·v = cos 45°.
        assert!((phong - 45f32.to_radians().cos()).abs() < 1e-6, "{phong}");
    }

    #[test]
    fn facing_term_and_zero_to_the_zero() {
        let m = Material {
            diffuse: Paint::Rgb(Color::BLACK),
            ambient: Paint::Rgb(Color::BLACK),
            specular: Paint::Rgb(Color::WHITE),
            shininess: 0.0,
            ..Material::default()
        };
        // Lit from behind the surface: no specular even with 0^0 = 1.
        let e = env(vec![Light::headlight(Vec3::Z)]);
        assert_eq!(shade(Vec3::ZERO, Vec3::Z, &m, &e), Color::BLACK);
        // Lit from the front with shininess 0: the full specular color.
        let e = env(vec![Light::headlight(-Vec3::X - Vec3::Z)]);
        assert_eq!(shade(Vec3::ZERO, Vec3::Z, &m, &e), Color::WHITE);
    }
}
