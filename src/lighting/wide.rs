//! The lighting equation for eight points at once: the same terms as
//! [`super::shade`], a term per line, on [`F32x8`] lanes. The fast path
//! shades with it; tests hold it to the scalar equation. Lanes are index
//! loops, which the vectorizer handles best.
#![allow(clippy::needless_range_loop)]

use super::{Color, Environment, LightKind, Specular, SpecularModel, Terms, Viewer};
use crate::wide::{F32s, LANES, Vec3s};

/// `N` colors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorS<const N: usize> {
    /// Red, one per lane.
    pub r: F32s<N>,
    /// Green, one per lane.
    pub g: F32s<N>,
    /// Blue, one per lane.
    pub b: F32s<N>,
}

/// Eight colors.
pub type ColorX8 = ColorS<LANES>;

impl<const N: usize> ColorS<N> {
    /// `c` in every lane.
    #[inline(always)]
    pub fn splat(c: Color) -> Self {
        ColorS { r: F32s::<N>::splat(c.r), g: F32s::<N>::splat(c.g), b: F32s::<N>::splat(c.b) }
    }

    /// Lane `i` holds `c[i]`.
    #[inline(always)]
    pub fn from_lanes(c: &[Color; N]) -> Self {
        let (mut r, mut g, mut b) = ([0f32; N], [0f32; N], [0f32; N]);
        for i in 0..N {
            r[i] = c[i].r;
            g[i] = c[i].g;
            b[i] = c[i].b;
        }
        ColorS { r: F32s(r), g: F32s(g), b: F32s(b) }
    }

    /// The color in lane `i`; panics if `i >= N`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Color {
        Color::new(self.r.0[i], self.g.0[i], self.b.0[i])
    }

    #[inline(always)]
    fn scale(self, k: F32s<N>) -> Self {
        ColorS { r: self.r * k, g: self.g * k, b: self.b * k }
    }

    #[inline(always)]
    fn add(self, o: Self) -> Self {
        ColorS { r: self.r + o.r, g: self.g + o.g, b: self.b + o.b }
    }
}

/// `N` materials, one per lane: each lane's [`Terms`].
#[derive(Clone, Copy, Debug)]
pub struct MaterialS<'a, const N: usize> {
    /// Each lane's terms.
    pub terms: [&'a Terms; N],
    /// Each lane's `e + a_m · A_global`.
    pub unlit: ColorS<N>,
    /// Each lane's shininess.
    pub shininess: F32s<N>,
}

/// Eight materials.
pub type MaterialX8<'a> = MaterialS<'a, LANES>;

impl<'a, const N: usize> MaterialS<'a, N> {
    /// Lane `i` has `t[i]`.
    #[inline(always)]
    pub fn from_lanes(t: &[&'a Terms; N]) -> Self {
        // No closures here: they would not inherit a kernel's target features.
        let mut unlit = [Color::BLACK; N];
        let mut shininess = [0f32; N];
        for i in 0..N {
            unlit[i] = t[i].emission + t[i].global;
            shininess[i] = t[i].shininess;
        }
        MaterialS { terms: *t, unlit: ColorS::from_lanes(&unlit), shininess: F32s(shininess) }
    }

    /// `t` in every lane.
    #[inline(always)]
    pub fn splat(t: &'a Terms) -> Self {
        Self::from_lanes(&[t; N])
    }
}

/// What the lighting equation reads of the materials of `N` lanes: each
/// lane's own ([`MaterialS`]), or one for all of them ([`OneMaterial`]),
/// whose values are then splat once, not gathered lane by lane (for most
/// batches of a frame: a mesh of one material).
pub trait MaterialLanes<const N: usize> {
    /// `e + a_m · A_global`.
    fn unlit(&self) -> ColorS<N>;
    /// Light `i`'s ambient and diffuse products, `a_m · a_i` and `d_m · d_i`.
    fn reflected(&self, i: usize) -> [ColorS<N>; 2];
    /// Light `i`'s specular product `w(i) · s_i` at angles of incidence
    /// of cosines `cos_i`.
    fn specular(&self, i: usize, cos_i: F32s<N>) -> ColorS<N>;
    /// The specular cosine `cosine` to the power of the shininess.
    fn highlight(&self, cosine: F32s<N>) -> F32s<N>;
}

/// `s` at each lane's cosine, as [`Specular::at`] gives it.
#[inline(always)]
fn specular_lanes<const N: usize>(s: &Specular, cos_i: F32s<N>) -> ColorS<N> {
    match s {
        Specular::Constant(c) => ColorS::<N>::splat(*c),
        Specular::Schlick { normal, rest } => {
            let m = F32s::<N>::ONE - cos_i;
            let m2 = m * m;
            let f = m2 * m2 * m;
            ColorS {
                r: F32s::<N>::splat(normal.r) + F32s::<N>::splat(rest.r) * f,
                g: F32s::<N>::splat(normal.g) + F32s::<N>::splat(rest.g) * f,
                b: F32s::<N>::splat(normal.b) + F32s::<N>::splat(rest.b) * f,
            }
        }
        Specular::Table(t) => {
            let mut c = [Color::BLACK; N];
            for k in 0..N {
                c[k] = t.at(cos_i.0[k]);
            }
            ColorS::from_lanes(&c)
        }
    }
}

impl<const N: usize> MaterialLanes<N> for MaterialS<'_, N> {
    #[inline(always)]
    fn unlit(&self) -> ColorS<N> {
        self.unlit
    }

    #[inline(always)]
    fn reflected(&self, i: usize) -> [ColorS<N>; 2] {
        let (mut a, mut d) = ([Color::BLACK; N], [Color::BLACK; N]);
        for k in 0..N {
            let l = &self.terms[k].lights[i];
            (a[k], d[k]) = (l.ambient, l.diffuse);
        }
        [ColorS::from_lanes(&a), ColorS::from_lanes(&d)]
    }

    #[inline(always)]
    fn specular(&self, i: usize, cos_i: F32s<N>) -> ColorS<N> {
        let mut c = [Color::BLACK; N];
        for k in 0..N {
            c[k] = self.terms[k].lights[i].specular.at(cos_i.0[k]);
        }
        ColorS::from_lanes(&c)
    }

    #[inline(always)]
    fn highlight(&self, cosine: F32s<N>) -> F32s<N> {
        cosine.pow0(self.shininess)
    }
}

/// One material for every lane: the same values as [`MaterialS`], splat,
/// so the same bits.
#[derive(Clone, Copy, Debug)]
pub struct OneMaterial<'a>(pub &'a Terms);

impl<const N: usize> MaterialLanes<N> for OneMaterial<'_> {
    #[inline(always)]
    fn unlit(&self) -> ColorS<N> {
        ColorS::<N>::splat(self.0.emission + self.0.global)
    }

    #[inline(always)]
    fn reflected(&self, i: usize) -> [ColorS<N>; 2] {
        let l = &self.0.lights[i];
        [ColorS::<N>::splat(l.ambient), ColorS::<N>::splat(l.diffuse)]
    }

    #[inline(always)]
    fn specular(&self, i: usize, cos_i: F32s<N>) -> ColorS<N> {
        specular_lanes(&self.0.lights[i].specular, cos_i)
    }

    #[inline(always)]
    fn highlight(&self, cosine: F32s<N>) -> F32s<N> {
        cosine.pow0_uniform(self.0.shininess)
    }
}

/// Lanes of one or more materials whose ambient and diffuse products are
/// each lane's own (a vertex color's, interpolated): `unlit` and
/// `reflected` per lane, the specular product and shininess from
/// `materials`.
#[derive(Clone, Debug)]
pub struct ColoredLanes<'a, const N: usize> {
    /// Each lane's material, for its specular product and shininess.
    pub materials: MaterialS<'a, N>,
    /// Each lane's `e + a_v · A_global`.
    pub unlit: ColorS<N>,
    /// Per light, each lane's `a_v · a_i` and `d_v · d_i`.
    pub reflected: Vec<[ColorS<N>; 2]>,
}

impl<const N: usize> MaterialLanes<N> for ColoredLanes<'_, N> {
    #[inline(always)]
    fn unlit(&self) -> ColorS<N> {
        self.unlit
    }

    #[inline(always)]
    fn reflected(&self, i: usize) -> [ColorS<N>; 2] {
        self.reflected[i]
    }

    #[inline(always)]
    fn specular(&self, i: usize, cos_i: F32s<N>) -> ColorS<N> {
        self.materials.specular(i, cos_i)
    }

    #[inline(always)]
    fn highlight(&self, cosine: F32s<N>) -> F32s<N> {
        self.materials.highlight(cosine)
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
pub fn shade_x8(p: Vec3s<LANES>, n: Vec3s<LANES>, m: &MaterialX8, env: &Environment) -> ColorX8 {
    shade_lanes(p, n, m, env)
}

/// [`shade_x8`] on `N` lanes.
#[inline(always)]
pub fn shade_lanes<const N: usize>(
    p: Vec3s<N>,
    n: Vec3s<N>,
    m: &impl MaterialLanes<N>,
    env: &Environment,
) -> ColorS<N> {
    let [front, _] = shade_sides::<N, false>(p, n, m, env);
    front
}

/// The two sides of a two-sided surface at once: [`shade_lanes`] with the
/// normal `n` and with `-n`, bit for bit. They share all but the signs of
/// `n·l` and `n·h` (negating a normal negates each dot product exactly, and
/// Phong's reflected `r` is unchanged), and a lane faces at most one
/// light's side, so each light's `pow` is computed once for both.
#[inline(always)]
pub fn shade_both_sides<const N: usize>(
    p: Vec3s<N>,
    n: Vec3s<N>,
    m: &impl MaterialLanes<N>,
    env: &Environment,
) -> [ColorS<N>; 2] {
    shade_sides::<N, true>(p, n, m, env)
}

/// The front (normal `n`) and, if `BACK`, the back (normal `-n`; else the
/// front again) of the lighting equation.
#[inline(always)]
fn shade_sides<const N: usize, const BACK: bool>(
    p: Vec3s<N>,
    n: Vec3s<N>,
    m: &impl MaterialLanes<N>,
    env: &Environment,
) -> [ColorS<N>; 2] {
    let zero = F32s::<N>::ZERO;
    let v = match env.viewer {
        Viewer::Local { eye } => (Vec3s::<N>::splat(eye) - p).normalize_or_zero(),
        Viewer::Infinite { toward_viewer } => Vec3s::<N>::splat(toward_viewer),
    };
    let mut color = m.unlit();
    let mut back = color;
    for (i, light) in env.lights.iter().enumerate() {
        let (l, reach) = match light.kind {
            LightKind::Directional { direction } => (Vec3s::<N>::splat(-direction), F32s::<N>::ONE),
            LightKind::Point { position } | LightKind::Spot { position, .. } => {
                let to_light = Vec3s::<N>::splat(position) - p;
                let d = to_light.length();
                let has_direction = d.gt(zero);
                let inv_d = F32s::<N>::ONE / d;
                let l = to_light * has_direction.select(inv_d, zero);
                let [kc, kl, kq] = light.attenuation;
                let mut att = F32s::<N>::ONE / (F32s::<N>::splat(kc) + d * kl + d * d * kq);
                if env.model.clamp_attenuation {
                    att = att.min(F32s::<N>::ONE);
                }
                if let LightKind::Spot { direction, cos_cutoff, exponent, .. } = light.kind {
                    let c = (-l).dot(Vec3s::<N>::splat(direction));
                    let spot = c.lt(F32s::<N>::splat(cos_cutoff)).select(zero, c.pow0_uniform(exponent));
                    att = att * spot;
                }
                (l, att)
            }
        };
        let n_dot_l = n.dot(l);
        let facing = n_dot_l.gt(zero);
        // The specular cosine of the side the light is on.
        let cosine = match env.model.specular {
            SpecularModel::Blinn => {
                let h = l + v;
                let len = h.length();
                let cosine = len.gt(zero).select(n.dot(h) / len, zero);
                if BACK { facing.select(cosine, -cosine) } else { cosine }
            }
            SpecularModel::Phong => (n * (n_dot_l * 2.0) - l).dot(v),
        };
        let spec = m.highlight(cosine.max(zero));
        let [ambient, diffuse] = m.reflected(i);
        let specular = m.specular(i, n_dot_l.max(zero));
        let term = ambient.add(diffuse.scale(n_dot_l.max(zero))).add(specular.scale(facing.select(spec, zero)));
        color = color.add(term.scale(reach));
        if BACK {
            let n_dot_l = -n_dot_l;
            let facing = n_dot_l.gt(zero);
            let specular = m.specular(i, n_dot_l.max(zero));
            let term = ambient.add(diffuse.scale(n_dot_l.max(zero))).add(specular.scale(facing.select(spec, zero)));
            back = back.add(term.scale(reach));
        }
    }
    let front = ColorS { r: color.r.clamp01(), g: color.g.clamp01(), b: color.b.clamp01() };
    if BACK {
        [front, ColorS { r: back.r.clamp01(), g: back.g.clamp01(), b: back.b.clamp01() }]
    } else {
        [front, front]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::{Fresnel, Light, LightingModel, Material, Paint, Spectra, shade};
    use crate::wide::Vec3x8;
    use glam::Vec3;

    fn lights() -> Vec<Light> {
        let mut point = Light::headlight(Vec3::Z);
        point.kind = LightKind::Point { position: Vec3::new(0.5, 1.0, 2.0) };
        point.attenuation = [0.5, 0.3, 0.1];
        point.ambient = Paint::Rgb(Color::new(0.1, 0.05, 0.0));
        let mut spot = Light::headlight(Vec3::Z);
        spot.kind = LightKind::Spot {
            position: Vec3::new(0.0, 0.0, 2.0),
            direction: -Vec3::Z,
            cos_cutoff: 25f32.to_radians().cos(),
            exponent: 10.0,
        };
        vec![Light::headlight(Vec3::new(-0.3, -0.5, -1.0).normalize()), point, spot]
    }

    /// The test lights, seen from (0, 0, 3) or from infinitely far along +z
    /// as `model` says.
    fn test_env(model: LightingModel) -> Environment {
        let viewer = if model.local_viewer {
            Viewer::Local { eye: Vec3::new(0.0, 0.0, 3.0) }
        } else {
            Viewer::Infinite { toward_viewer: Vec3::Z }
        };
        Environment { model, lights: lights(), viewer }
    }

    /// Every kind of specular reflectance, in turn.
    fn fresnels() -> [Fresnel; 4] {
        [
            Fresnel::Constant,
            Fresnel::Schlick(Paint::Rgb(Color::new(0.9, 0.6, 0.2))),
            Fresnel::Dielectric(1.5),
            Fresnel::Conductor {
                n: std::sync::Arc::new(crate::color::spectrum::Spectrum::Constant(0.2)),
                k: std::sync::Arc::new(crate::color::spectrum::Spectrum::Constant(3.0)),
            },
        ]
    }

    fn terms(m: &Material, env: &Environment) -> Terms {
        Terms::for_env(m, env, &Spectra::default())
    }

    /// Both sides at once are each side alone, bit for bit, for every
    /// specular model and light kind, unit and zero normals.
    #[test]
    fn both_sides_are_each_side_alone() {
        let mut rng = crate::test_rng::XorShift(0xd1b5_4a32_d192_ed03);
        let mut rnd = || rng.below(2_000_001) as f32 / 1_000_000.0 - 1.0;
        for specular in [SpecularModel::Blinn, SpecularModel::Phong] {
            for local_viewer in [false, true] {
                let env =
                    test_env(LightingModel { specular, local_viewer, two_sided: true, ..LightingModel::default() });
                let ts: Vec<Terms> = (0..8)
                    .map(|i| {
                        let m = Material {
                            shininess: [0.0, 1.0, 5.0, 30.0, 77.0, 128.0, 500.0, 1000.0][i],
                            fresnel: fresnels()[i % 4].clone(),
                            ..Material::default()
                        };
                        terms(&m, &env)
                    })
                    .collect();
                for round in 0..500 {
                    let ps: [Vec3; 8] = std::array::from_fn(|_| Vec3::new(rnd(), rnd(), rnd() * 0.5));
                    let ns: [Vec3; 8] = std::array::from_fn(|i| match (i + round) % 8 {
                        0 => Vec3::ZERO,
                        1 => Vec3::Z,
                        _ => Vec3::new(rnd(), rnd(), rnd()).normalize(),
                    });
                    let (p, n) = (Vec3x8::from_lanes(&ps), Vec3x8::from_lanes(&ns));
                    let m = MaterialX8::from_lanes(&std::array::from_fn(|i| &ts[i]));
                    let [front, back] = shade_both_sides(p, n, &m, &env);
                    let bits = |c: ColorX8| [c.r.0, c.g.0, c.b.0].map(|v| v.map(f32::to_bits));
                    assert_eq!(bits(front), bits(shade_lanes(p, n, &m, &env)));
                    assert_eq!(bits(back), bits(shade_lanes(p, -n, &m, &env)));
                }
            }
        }
    }

    /// One material for all lanes gives the bits of that material in each
    /// lane, for every specular model, viewer, side and specular
    /// reflectance, integer and fractional shininess, and a spot's
    /// fractional exponent.
    #[test]
    fn one_material_gives_the_lanes_bits() {
        let mut rng = crate::test_rng::XorShift(0x5eed_0f0e_a7e1_1a1e);
        let mut rnd = || rng.below(2_000_001) as f32 / 1_000_000.0 - 1.0;
        let bits = |c: ColorS<16>| [c.r.0, c.g.0, c.b.0].map(|v| v.map(f32::to_bits));
        for specular in [SpecularModel::Blinn, SpecularModel::Phong] {
            for local_viewer in [false, true] {
                let mut env = test_env(LightingModel {
                    specular,
                    local_viewer,
                    two_sided: true,
                    global_ambient: Paint::Rgb(Color::new(0.2, 0.1, 0.05)),
                    ..LightingModel::default()
                });
                if let LightKind::Spot { exponent, .. } = &mut env.lights[2].kind {
                    *exponent = 10.5;
                }
                for (k, light) in env.lights.iter_mut().enumerate() {
                    let k = k as f32;
                    (light.ambient, light.diffuse, light.specular) = (
                        Paint::Rgb(Color::new(0.1 + k * 0.1, 0.05, 0.2)),
                        Paint::Rgb(Color::new(0.9, 0.7 - k * 0.1, 0.5)),
                        Paint::Rgb(Color::new(0.4, 0.6, 0.8 + k * 0.1)),
                    );
                }
                for (f, shininess) in [0.0, 1.0, 30.0, 77.7, 1000.0].into_iter().enumerate() {
                    let m = Material {
                        shininess,
                        emission: Paint::Rgb(Color::new(0.01, 0.02, 0.03)),
                        ambient: Paint::Rgb(Color::new(0.3, 0.2, 0.1)),
                        diffuse: Paint::Rgb(Color::new(0.7, 0.5, 0.3)),
                        specular: Paint::Rgb(Color::new(0.25, 0.5, 0.75)),
                        fresnel: fresnels()[f % 4].clone(),
                        ..Material::default()
                    };
                    let t = terms(&m, &env);
                    for _ in 0..50 {
                        let p = Vec3s::<16>::from_lanes(&std::array::from_fn(|_| Vec3::new(rnd(), rnd(), rnd() * 0.5)));
                        let n = Vec3s::<16>::from_lanes(&std::array::from_fn(|i| {
                            if i == 5 { Vec3::ZERO } else { Vec3::new(rnd(), rnd(), rnd()).normalize() }
                        }));
                        let (one, lanes) = (OneMaterial(&t), MaterialS::<16>::splat(&t));
                        assert_eq!(bits(shade_lanes(p, n, &one, &env)), bits(shade_lanes(p, n, &lanes, &env)));
                        let [front, back] = shade_both_sides(p, n, &one, &env);
                        let [want_front, want_back] = shade_both_sides(p, n, &lanes, &env);
                        assert_eq!((bits(front), bits(back)), (bits(want_front), bits(want_back)), "{shininess}");
                    }
                }
            }
        }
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
                    let env = test_env(LightingModel {
                        specular,
                        local_viewer,
                        clamp_attenuation,
                        ..LightingModel::default()
                    });
                    let ts: Vec<Terms> = (0..8)
                        .map(|i| {
                            let m = Material {
                                shininess: [0.0, 1.0, 5.0, 30.0, 77.0, 128.0, 500.0, 1000.0][i],
                                emission: Paint::grey(0.02 * i as f32),
                                fresnel: fresnels()[i % 4].clone(),
                                ..Material::default()
                            };
                            terms(&m, &env)
                        })
                        .collect();
                    for _ in 0..200 {
                        let ps: [Vec3; 8] = std::array::from_fn(|_| Vec3::new(rnd(), rnd(), rnd() * 0.5));
                        let ns: [Vec3; 8] = std::array::from_fn(|i| {
                            if i == 7 { Vec3::ZERO } else { Vec3::new(rnd(), rnd(), rnd()).normalize() }
                        });
                        let out = shade_x8(
                            Vec3x8::from_lanes(&ps),
                            Vec3x8::from_lanes(&ns),
                            &MaterialX8::from_lanes(&std::array::from_fn(|i| &ts[i])),
                            &env,
                        );
                        for i in 0..8 {
                            let want = shade(ps[i], ns[i], &ts[i], &env).to_array();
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
