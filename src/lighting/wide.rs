//! The lighting equation for eight points at once: the same terms as
//! [`super::shade`], a term per line, on [`F32x8`] lanes. The fast path
//! shades with it; tests hold it to the scalar equation.

use super::{Color, Environment, LightKind, Material, SpecularModel, Viewer};
use crate::wide::{F32x8, LANES, Vec3x8};

/// Eight colors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorX8 {
    pub r: F32x8,
    pub g: F32x8,
    pub b: F32x8,
}

impl ColorX8 {
    #[inline(always)]
    pub fn splat(c: Color) -> Self {
        ColorX8 { r: F32x8::splat(c.r), g: F32x8::splat(c.g), b: F32x8::splat(c.b) }
    }

    #[inline(always)]
    pub fn from_lanes(c: &[Color; LANES]) -> Self {
        let (mut r, mut g, mut b) = ([0f32; LANES], [0f32; LANES], [0f32; LANES]);
        for i in 0..LANES {
            r[i] = c[i].r;
            g[i] = c[i].g;
            b[i] = c[i].b;
        }
        ColorX8 { r: F32x8(r), g: F32x8(g), b: F32x8(b) }
    }

    #[inline(always)]
    pub fn lane(&self, i: usize) -> Color {
        Color::new(self.r.0[i], self.g.0[i], self.b.0[i])
    }

    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        ColorX8 { r: self.r * o.r, g: self.g * o.g, b: self.b * o.b }
    }

    #[inline(always)]
    fn scale(self, k: F32x8) -> Self {
        ColorX8 { r: self.r * k, g: self.g * k, b: self.b * k }
    }

    #[inline(always)]
    fn add(self, o: Self) -> Self {
        ColorX8 { r: self.r + o.r, g: self.g + o.g, b: self.b + o.b }
    }
}

/// Eight materials, one per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialX8 {
    pub emission: ColorX8,
    pub ambient: ColorX8,
    pub diffuse: ColorX8,
    pub specular: ColorX8,
    pub shininess: F32x8,
}

impl MaterialX8 {
    #[inline(always)]
    pub fn splat(m: &Material) -> Self {
        MaterialX8 {
            emission: ColorX8::splat(m.emission),
            ambient: ColorX8::splat(m.ambient),
            diffuse: ColorX8::splat(m.diffuse),
            specular: ColorX8::splat(m.specular),
            shininess: F32x8::splat(m.shininess),
        }
    }

    #[inline(always)]
    pub fn from_lanes(m: &[&Material; LANES]) -> Self {
        let mut shininess = [0f32; LANES];
        for i in 0..LANES {
            shininess[i] = m[i].shininess;
        }
        MaterialX8 {
            emission: ColorX8::from_lanes(&m.map(|m| m.emission)),
            ambient: ColorX8::from_lanes(&m.map(|m| m.ambient)),
            diffuse: ColorX8::from_lanes(&m.map(|m| m.diffuse)),
            specular: ColorX8::from_lanes(&m.map(|m| m.specular)),
            shininess: F32x8(shininess),
        }
    }
}

/// [`super::shade`] for eight points `p` with unit normals `n`:
///
/// ```text
/// color = e + a_m * A_global
///        + sum_i att_i * spot_i * ( a_m * a_i
///                                 + max(n·l_i, 0) * d_m * d_i
///                                 + f_i * spec_i * s_m * s_i )
/// ```
#[inline(always)]
pub fn shade_x8(p: Vec3x8, n: Vec3x8, m: &MaterialX8, env: &Environment) -> ColorX8 {
    let zero = F32x8::ZERO;
    let v = match env.viewer {
        Viewer::Local { eye } => (Vec3x8::splat(eye) - p).normalize_or_zero(),
        Viewer::Infinite { toward_viewer } => Vec3x8::splat(toward_viewer),
    };
    let mut color = m.emission.add(m.ambient.mul(ColorX8::splat(env.model.global_ambient)));
    for light in &env.lights {
        let (l, reach) = match light.kind {
            LightKind::Directional { direction } => (Vec3x8::splat(-direction), F32x8::ONE),
            LightKind::Point { position } | LightKind::Spot { position, .. } => {
                let to_light = Vec3x8::splat(position) - p;
                let d = to_light.length();
                let has_direction = d.gt(zero);
                let inv_d = F32x8::ONE / d;
                let l = to_light * has_direction.select(inv_d, zero);
                let [kc, kl, kq] = light.attenuation;
                let mut att = F32x8::ONE / (F32x8::splat(kc) + d * kl + d * d * kq);
                if env.model.clamp_attenuation {
                    att = att.min(F32x8::ONE);
                }
                if let LightKind::Spot { direction, cos_cutoff, exponent, .. } = light.kind {
                    let c = (-l).dot(Vec3x8::splat(direction));
                    let spot = c.lt(F32x8::splat(cos_cutoff)).select(zero, c.pow0(F32x8::splat(exponent)));
                    att = att * spot;
                }
                (l, att)
            }
        };
        let n_dot_l = n.dot(l);
        let facing = n_dot_l.gt(zero);
        let cosine = match env.model.specular {
            SpecularModel::Blinn => {
                let h = l + v;
                let len = h.length();
                len.gt(zero).select(n.dot(h) / len, zero)
            }
            SpecularModel::Phong => (n * (n_dot_l * 2.0) - l).dot(v),
        };
        let spec = facing.select(cosine.max(zero).pow0(m.shininess), zero);
        let term = m
            .ambient
            .mul(ColorX8::splat(light.ambient))
            .add(m.diffuse.mul(ColorX8::splat(light.diffuse)).scale(n_dot_l.max(zero)))
            .add(m.specular.mul(ColorX8::splat(light.specular)).scale(spec));
        color = color.add(term.scale(reach));
    }
    ColorX8 { r: color.r.clamp01(), g: color.g.clamp01(), b: color.b.clamp01() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::{Light, LightingModel, shade};
    use glam::Vec3;

    fn lights() -> Vec<Light> {
        let mut point = Light::headlight(Vec3::Z);
        point.kind = LightKind::Point { position: Vec3::new(0.5, 1.0, 2.0) };
        point.attenuation = [0.5, 0.3, 0.1];
        point.ambient = Color::new(0.1, 0.05, 0.0);
        let mut spot = Light::headlight(Vec3::Z);
        spot.kind = LightKind::Spot {
            position: Vec3::new(0.0, 0.0, 2.0),
            direction: -Vec3::Z,
            cos_cutoff: 25f32.to_radians().cos(),
            exponent: 10.0,
        };
        vec![Light::headlight(Vec3::new(-0.3, -0.5, -1.0).normalize()), point, spot]
    }

    #[test]
    fn lanes_agree_with_the_scalar_equation() {
        let mut seed = 99u32;
        let mut rnd = || {
            seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
            (seed >> 8) as f32 / (1 << 24) as f32 * 2.0 - 1.0
        };
        for specular in [SpecularModel::Blinn, SpecularModel::Phong] {
            for local_viewer in [false, true] {
                for clamp_attenuation in [false, true] {
                    let env = Environment {
                        model: LightingModel { specular, local_viewer, clamp_attenuation, ..LightingModel::default() },
                        lights: lights(),
                        viewer: if local_viewer {
                            Viewer::Local { eye: Vec3::new(0.0, 0.0, 3.0) }
                        } else {
                            Viewer::Infinite { toward_viewer: Vec3::Z }
                        },
                    };
                    for _ in 0..200 {
                        let ps: [Vec3; 8] = std::array::from_fn(|_| Vec3::new(rnd(), rnd(), rnd() * 0.5));
                        let ns: [Vec3; 8] = std::array::from_fn(|i| {
                            if i == 7 { Vec3::ZERO } else { Vec3::new(rnd(), rnd(), rnd()).normalize() }
                        });
                        let mats: [Material; 8] = std::array::from_fn(|i| Material {
                            shininess: [0.0, 1.0, 5.0, 30.0, 77.0, 128.0, 500.0, 1000.0][i],
                            emission: Color::splat(0.02 * i as f32),
                            ..Material::default()
                        });
                        let out = shade_x8(
                            Vec3x8::from_lanes(&ps),
                            Vec3x8::from_lanes(&ns),
                            &MaterialX8::from_lanes(&std::array::from_fn(|i| &mats[i])),
                            &env,
                        );
                        for i in 0..8 {
                            let want = shade(ps[i], ns[i], &mats[i], &env).to_array();
                            let got = out.lane(i).to_array();
                            for c in 0..3 {
                                assert!((want[c] - got[c]).abs() < 2e-5, "lane {i}: {got:?} vs {want:?}");
                            }
                        }
                    }
                }
            }
        }
    }
}
