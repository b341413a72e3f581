//! Spectra: light and reflectance as functions of wavelength, the CIE 1931
//! observer that reduces them to color, RGB upsampled to spectra, and the
//! Fresnel reflectances of dielectrics and conductors.
//!
//! - A [`Spectrum`] is a table (linear between its samples, 0 outside
//!   them), a constant, a blackbody (Planck's law), or Jakob and Hanika's
//!   sigmoid of a quadratic, scaled or multiplied.
//! - An [`Observer`] samples spectra on a grid of wavelengths and sums them
//!   against the CIE 1931 2° color matching functions (the rectangle rule:
//!   each sample times the step). Its [`Observer::rgb`] takes XYZ to linear
//!   sRGB by the matrix of docs/COLOR.md, then balances the three channels
//!   so that D65, as the grid sums it, is exactly (1, 1, 1): the grid's
//!   sums stray from the standard D65 white by about 1e-4.
//! - A light is normalized to luminance Y = 1 ([`Observer::normalized`]),
//!   so that a white reflectance under it has Y = 1, and D65 is white.
//! - [`Observer::upsample`] finds the reflectance of Jakob & Hanika (2019,
//!   "A Low-Dimensional Function Space for Efficient Spectral Upsampling"):
//!   `S(c₀t² + c₁t + c₂)` with `S(x) = ½ + x / (2√(1 + x²))` and t the
//!   wavelength scaled to 0..1 over 360–830 nm, its three coefficients
//!   solved by Newton's method so that its color under D65 is the given
//!   linear sRGB color (a grey is the constant spectrum, exactly).
//!
//! The CIE tables are data files of the repository (`data/cie/`, CC BY-SA
//! 4.0), as are the metals' refractive indices (`data/metals/`, from pbrt-v4,
//! Apache 2.0); `data/README.md` gives their sources.

use super::{LinearRgb, Xyz};
use std::sync::{Arc, LazyLock};

/// A spectrum: a value per wavelength, in nm.
#[derive(Clone, Debug, PartialEq)]
pub enum Spectrum {
    /// The same value at every wavelength.
    Constant(f64),
    /// Samples `(nm, value)`, wavelengths increasing: linear between them,
    /// 0 outside them.
    Table(Arc<[(f64, f64)]>),
    /// Planck's law at this temperature in kelvin (in W·sr⁻¹·m⁻³, scaled
    /// to 1 at 560 nm, as the CIE's illuminant A is written).
    Blackbody(f64),
    /// Jakob and Hanika's sigmoid of a quadratic in t = (λ − 360) / 470.
    Sigmoid([f64; 3]),
    /// A spectrum times a factor.
    Scaled(Arc<Spectrum>, f64),
    /// The product of two spectra.
    Product(Arc<Spectrum>, Arc<Spectrum>),
}

/// Why a table is not a spectrum.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    /// Fewer than two samples.
    #[error("a spectrum table needs at least two samples, got {0}")]
    TooShort(usize),
    /// A wavelength not greater than the one before it.
    #[error("wavelengths must increase: {0} nm follows {1} nm")]
    NotIncreasing(f64, f64),
    /// A wavelength or value that is negative or not finite.
    #[error("sample {0} ({1} nm, {2}): wavelengths and values must be finite and >= 0")]
    Bad(usize, f64, f64),
}

impl Spectrum {
    /// A table from samples `(nm, value)`: at least two, wavelengths
    /// increasing, everything finite and non-negative.
    pub fn table(samples: Vec<(f64, f64)>) -> Result<Spectrum, SpectrumError> {
        if samples.len() < 2 {
            return Err(SpectrumError::TooShort(samples.len()));
        }
        for (i, &(nm, v)) in samples.iter().enumerate() {
            if !(nm.is_finite() && v.is_finite() && nm >= 0.0 && v >= 0.0) {
                return Err(SpectrumError::Bad(i + 1, nm, v));
            }
            if i > 0 && nm <= samples[i - 1].0 {
                return Err(SpectrumError::NotIncreasing(nm, samples[i - 1].0));
            }
        }
        Ok(Spectrum::Table(samples.into()))
    }

    /// This spectrum times `k` (itself where `k` is 1).
    #[must_use]
    pub fn scaled(self, k: f64) -> Spectrum {
        if k == 1.0 { self } else { Spectrum::Scaled(Arc::new(self), k) }
    }

    /// The value at `nm`.
    pub fn at(&self, nm: f64) -> f64 {
        match self {
            Spectrum::Constant(v) => *v,
            Spectrum::Table(t) => table_at(t, nm),
            Spectrum::Blackbody(kelvin) => planck(nm, *kelvin) / planck(560.0, *kelvin),
            Spectrum::Sigmoid(c) => {
                let t = (nm - 360.0) / 470.0;
                sigmoid(c[0] * t * t + c[1] * t + c[2])
            }
            Spectrum::Scaled(s, k) => s.at(nm) * k,
            Spectrum::Product(a, b) => a.at(nm) * b.at(nm),
        }
    }

    /// A named CIE illuminant: `D65`, `D50`, `A`, `E`, `F2`, `F7` or `F11`.
    pub fn illuminant(name: &str) -> Option<Spectrum> {
        let text = match name {
            "D65" => include_str!("../../data/cie/illuminant_D65.csv"),
            "D50" => include_str!("../../data/cie/illuminant_D50.csv"),
            "A" => include_str!("../../data/cie/illuminant_A.csv"),
            "E" => include_str!("../../data/cie/illuminant_E.csv"),
            "F2" => include_str!("../../data/cie/illuminant_F2.csv"),
            "F7" => include_str!("../../data/cie/illuminant_F7.csv"),
            "F11" => include_str!("../../data/cie/illuminant_F11.csv"),
            _ => return None,
        };
        Some(Spectrum::Table(csv_rows(text).map(|r| (r[0], r[1])).collect::<Vec<_>>().into()))
    }

    /// The names [`Spectrum::illuminant`] knows.
    pub const ILLUMINANTS: [&'static str; 7] = ["D65", "D50", "A", "E", "F2", "F7", "F11"];
}

/// Linear interpolation in a table, 0 outside it.
fn table_at(t: &[(f64, f64)], nm: f64) -> f64 {
    let (first, last) = (t[0].0, t[t.len() - 1].0);
    if !(first..=last).contains(&nm) {
        return 0.0;
    }
    let i = t.partition_point(|&(w, _)| w <= nm).clamp(1, t.len() - 1);
    let ((x0, y0), (x1, y1)) = (t[i - 1], t[i]);
    y0 + (y1 - y0) * (nm - x0) / (x1 - x0)
}

/// Planck's law: spectral radiance at `nm` of a blackbody at `kelvin`,
/// with c₂ = 1.4388e-2 m·K (the CODATA value colour-science uses).
fn planck(nm: f64, kelvin: f64) -> f64 {
    const C1: f64 = 3.741_771_852e-16; // 2πhc², W·m²
    const C2: f64 = 1.438_776_877e-2; // hc/k, m·K
    let l = nm * 1e-9;
    C1 / (l.powi(5) * ((C2 / (l * kelvin)).exp() - 1.0))
}

/// `½ + x / (2√(1 + x²))`, the sigmoid of Jakob and Hanika, with its
/// limits at ±∞.
fn sigmoid(x: f64) -> f64 {
    if x.is_infinite() {
        return if x > 0.0 { 1.0 } else { 0.0 };
    }
    0.5 + x / (2.0 * (1.0 + x * x).sqrt())
}

/// The rows of numbers of a CSV file of the repository, past its comment
/// and header lines.
fn csv_rows(text: &str) -> impl Iterator<Item = Vec<f64>> + '_ {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("wavelength") && !l.trim().is_empty())
        .map(|l| l.split(',').map(|w| w.trim().parse().expect("the repository's data parses")).collect())
}

/// The CIE 1931 2° observer at 1 nm, 360–830 nm.
static CMF: LazyLock<Vec<[f64; 4]>> = LazyLock::new(|| {
    csv_rows(include_str!("../../data/cie/cie1931_2deg.csv")).map(|r| [r[0], r[1], r[2], r[3]]).collect()
});

/// The color matching functions at `nm`, linear between the table's 1 nm
/// samples, 0 outside 360–830 nm.
fn cmf_at(nm: f64) -> [f64; 3] {
    let t = &*CMF;
    if !(360.0..=830.0).contains(&nm) {
        return [0.0; 3];
    }
    let i = ((nm - 360.0).floor() as usize).min(t.len() - 2);
    let f = nm - t[i][0];
    std::array::from_fn(|k| t[i][k + 1] + (t[i + 1][k + 1] - t[i][k + 1]) * f)
}

/// The wavelengths a spectral render samples, and the observer there.
#[derive(Clone, Debug, PartialEq)]
pub struct Observer {
    /// The wavelengths, nm: `start, start + step, …` up to `end`.
    pub wavelengths: Vec<f64>,
    /// The step between them, nm.
    pub step: f64,
    /// x̄, ȳ, z̄ at each wavelength.
    cmf: Vec<[f64; 3]>,
    /// D65, normalized, at each wavelength.
    d65: Vec<f64>,
    /// Per channel, the factor that takes the grid's D65 to 1.
    balance: [f64; 3],
}

impl Observer {
    /// The grid `start..=end` by `step` nm (`end` included where the steps
    /// land on it).
    pub fn new(start: f64, end: f64, step: f64) -> Observer {
        let count = ((end - start) / step + 1e-9).floor() as usize + 1;
        let wavelengths: Vec<f64> = (0..count).map(|i| start + step * i as f64).collect();
        let cmf = wavelengths.iter().map(|&w| cmf_at(w)).collect();
        let mut o = Observer { wavelengths, step, cmf, d65: Vec::new(), balance: [1.0; 3] };
        let d65 = o.normalized(&Spectrum::illuminant("D65").expect("shipped"));
        o.balance = o.linear_rgb(o.xyz_of(&d65)).map(|c| 1.0 / c);
        o.d65 = d65;
        o
    }

    /// The default grid: 360–830 nm by 5 nm.
    pub fn standard() -> Observer {
        Observer::new(360.0, 830.0, 5.0)
    }

    /// `s` at each wavelength.
    pub fn sample(&self, s: &Spectrum) -> Vec<f64> {
        self.wavelengths.iter().map(|&w| s.at(w)).collect()
    }

    /// The XYZ of samples (one per wavelength): Σ v · cmf · step.
    pub fn xyz_of(&self, v: &[f64]) -> [f64; 3] {
        let mut xyz = [0.0; 3];
        for (v, c) in v.iter().zip(&self.cmf) {
            for k in 0..3 {
                xyz[k] += v * c[k] * self.step;
            }
        }
        xyz
    }

    /// XYZ to linear sRGB, unbalanced.
    fn linear_rgb(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        let LinearRgb { r, g, b } = LinearRgb::from(Xyz { x, y, z });
        [r, g, b]
    }

    /// XYZ to linear sRGB, balanced so that the grid's D65 is (1, 1, 1).
    pub fn rgb(&self, xyz: [f64; 3]) -> [f64; 3] {
        let c = self.linear_rgb(xyz);
        std::array::from_fn(|k| c[k] * self.balance[k])
    }

    /// The linear sRGB of samples.
    pub fn rgb_of(&self, v: &[f64]) -> [f64; 3] {
        self.rgb(self.xyz_of(v))
    }

    /// A light's samples scaled to luminance Y = 1 (all zero if it has
    /// none).
    pub fn normalized(&self, light: &Spectrum) -> Vec<f64> {
        let v = self.sample(light);
        let y = self.xyz_of(&v)[1];
        if y > 0.0 { v.iter().map(|x| x / y).collect() } else { vec![0.0; v.len()] }
    }

    /// x̄, ȳ, z̄ at each wavelength.
    pub fn cmf(&self) -> &[[f64; 3]] {
        &self.cmf
    }

    /// D65 normalized, at each wavelength.
    pub fn d65(&self) -> &[f64] {
        &self.d65
    }

    /// The linear sRGB of a reflectance under D65: what a reflectance
    /// spectrum is in rgb mode.
    pub fn reflectance_rgb(&self, r: &[f64]) -> [f64; 3] {
        let lit: Vec<f64> = r.iter().zip(&self.d65).map(|(r, l)| r * l).collect();
        self.rgb_of(&lit)
    }

    /// The reflectance whose color under D65 is the linear sRGB `rgb`
    /// (components ≥ 0): a grey is a constant; a color with a component
    /// over 1 is the upsampling of it divided by its largest, times that;
    /// any other is Jakob and Hanika's sigmoid, fitted.
    pub fn upsample(&self, rgb: [f64; 3]) -> Spectrum {
        if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
            return Spectrum::Constant(rgb[0]);
        }
        let m = rgb[0].max(rgb[1]).max(rgb[2]);
        if m > 1.0 {
            return self.upsample(rgb.map(|c| c / m)).scaled(m);
        }
        Spectrum::Sigmoid(self.fit(rgb))
    }

    /// A light of linear sRGB color `rgb`: D65 times the reflectance of
    /// `rgb` (as Mitsuba 3 upsamples emitters), so a grey light is D65.
    pub fn upsample_light(&self, rgb: [f64; 3]) -> Spectrum {
        let d65 = Spectrum::illuminant("D65").expect("shipped");
        Spectrum::Product(Arc::new(d65), Arc::new(self.upsample(rgb)))
    }

    /// Jakob and Hanika's coefficients for a color inside the unit cube, by
    /// Newton's method from the grey of the same mean, in steps toward the
    /// color (each step starts from the last one's answer).
    fn fit(&self, target: [f64; 3]) -> [f64; 3] {
        let t: Vec<f64> = self.wavelengths.iter().map(|w| (w - 360.0) / 470.0).collect();
        // The color of coefficients c, and its derivatives by each.
        let eval = |c: [f64; 3]| -> ([f64; 3], [[f64; 3]; 3]) {
            let mut value = vec![0.0; t.len()];
            let mut slope = [vec![0.0; t.len()], vec![0.0; t.len()], vec![0.0; t.len()]];
            for (i, &t) in t.iter().enumerate() {
                let x = c[0] * t * t + c[1] * t + c[2];
                let s = (1.0 + x * x).sqrt();
                value[i] = sigmoid(x) * self.d65[i];
                let ds = 0.5 / (s * s * s) * self.d65[i];
                slope[0][i] = ds * t * t;
                slope[1][i] = ds * t;
                slope[2][i] = ds;
            }
            let d = [self.rgb_of(&slope[0]), self.rgb_of(&slope[1]), self.rgb_of(&slope[2])];
            (
                self.rgb_of(&value),
                [[d[0][0], d[1][0], d[2][0]], [d[0][1], d[1][1], d[2][1]], [d[0][2], d[1][2], d[2][2]]],
            )
        };
        let mean = (target[0] + target[1] + target[2]) / 3.0;
        let g = (2.0 * mean - 1.0).clamp(-0.999_999, 0.999_999);
        let mut c = [0.0, 0.0, g / (1.0 - g * g).sqrt()];
        let grey = [mean; 3];
        let start = c;
        // Straight to the color, and where that stalls, in steps toward it.
        for steps in [1usize, 8] {
            c = start;
            let mut converged = true;
            for step in 1..=steps {
                converged = newton_with(
                    &eval,
                    &mut c,
                    std::array::from_fn(|k| grey[k] + (target[k] - grey[k]) * step as f64 / steps as f64),
                );
            }
            if converged {
                break;
            }
        }
        c
    }
}

/// Newton's method, damped, for the coefficients `c` whose color is
/// `goal`; whether it converged (to 1e-12).
fn newton_with(eval: &impl Fn([f64; 3]) -> ([f64; 3], [[f64; 3]; 3]), c: &mut [f64; 3], goal: [f64; 3]) -> bool {
    let residual = |rgb: [f64; 3]| (0..3).map(|k| (rgb[k] - goal[k]).powi(2)).sum::<f64>();
    for _ in 0..30 {
        let (rgb, jac) = eval(*c);
        let err = residual(rgb);
        if err < 1e-24 {
            return true;
        }
        let r: [f64; 3] = std::array::from_fn(|k| rgb[k] - goal[k]);
        let Some(dc) = solve3(jac, r) else { return false };
        // Damped: halve the step until the residual falls.
        let mut scale = 1.0;
        let mut improved = false;
        for _ in 0..20 {
            let trial: [f64; 3] = std::array::from_fn(|k| c[k] - dc[k] * scale);
            if trial.iter().all(|x| x.is_finite()) && residual(eval(trial).0) < err {
                *c = trial;
                improved = true;
                break;
            }
            scale *= 0.5;
        }
        if !improved {
            return err < 1e-20;
        }
    }
    residual(eval(*c).0) < 1e-20
}

/// Solves `a x = b` for 3×3 `a` (Cramer's rule); `None` if singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if d.abs() < 1e-300 || !d.is_finite() {
        return None;
    }
    Some(std::array::from_fn(|k| {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = b[r];
        }
        det(m) / d
    }))
}

/// The exact Fresnel reflectance of unpolarized light at a dielectric of
/// index of refraction `ior` (the outside's index 1), for the cosine of the
/// angle of incidence `cos_i` in 0..=1: 1 at total internal reflection.
pub fn fresnel_dielectric(cos_i: f64, ior: f64) -> f64 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let sin2_t = (1.0 - cos_i * cos_i) / (ior * ior);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i - ior * cos_t) / (cos_i + ior * cos_t);
    let rp = (ior * cos_i - cos_t) / (ior * cos_i + cos_t);
    (rs * rs + rp * rp) / 2.0
}

/// The exact Fresnel reflectance of unpolarized light at a conductor of
/// complex index `n + ik`, for the cosine of the angle of incidence.
pub fn fresnel_conductor(cos_i: f64, n: f64, k: f64) -> f64 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let eta = C(n, k);
    let sin2_i = 1.0 - cos_i * cos_i;
    // cos t = sqrt(1 − sin² i / η²), complex.
    let cos_t = C(1.0, 0.0).sub(C(sin2_i, 0.0).div(eta.mul(eta))).sqrt();
    let ci = C(cos_i, 0.0);
    let r_parallel = eta.mul(ci).sub(cos_t).div(eta.mul(ci).add(cos_t));
    let r_perpendicular = ci.sub(eta.mul(cos_t)).div(ci.add(eta.mul(cos_t)));
    (r_parallel.norm2() + r_perpendicular.norm2()) / 2.0
}

/// Schlick's approximation: `F0 + (1 − F0)(1 − cos i)⁵`.
pub fn schlick(cos_i: f64, f0: f64) -> f64 {
    f0 + (1.0 - f0) * (1.0 - cos_i.clamp(0.0, 1.0)).powi(5)
}

/// A complex number, for the conductor's Fresnel equations.
#[derive(Clone, Copy)]
struct C(f64, f64);

impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C((self.0 * o.0 + self.1 * o.1) / d, (self.1 * o.0 - self.0 * o.1) / d)
    }
    fn norm2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }
    /// The principal square root.
    fn sqrt(self) -> C {
        let r = self.norm2().sqrt();
        let re = ((r + self.0) / 2.0).max(0.0).sqrt();
        let im = ((r - self.0) / 2.0).max(0.0).sqrt();
        C(re, if self.1 < 0.0 { -im } else { im })
    }
}

/// The conductors shipped: `gold`, `copper`, `silver`.
pub const CONDUCTORS: [&str; 3] = ["gold", "copper", "silver"];

/// A shipped conductor's complex index: its n and k spectra.
pub fn conductor(name: &str) -> Option<(Spectrum, Spectrum)> {
    let text = match name {
        "gold" => include_str!("../../data/metals/au.csv"),
        "copper" => include_str!("../../data/metals/cu.csv"),
        "silver" => include_str!("../../data/metals/ag.csv"),
        _ => return None,
    };
    let rows: Vec<Vec<f64>> = csv_rows(text).collect();
    let n = Spectrum::Table(rows.iter().map(|r| (r[0], r[1])).collect::<Vec<_>>().into());
    let k = Spectrum::Table(rows.iter().map(|r| (r[0], r[2])).collect::<Vec<_>>().into());
    Some((n, k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_is_white_and_a_is_warm() {
        let o = Observer::standard();
        let white = o.rgb_of(&o.normalized(&Spectrum::illuminant("D65").unwrap()));
        assert!(white.iter().all(|c| (c - 1.0).abs() < 1e-12), "{white:?}");
        let a = o.rgb_of(&o.normalized(&Spectrum::illuminant("A").unwrap()));
        // colour-science: (1.845, 0.826, 0.233) for A at Y = 1.
        for (got, want) in a.iter().zip([1.845, 0.826, 0.233]) {
            assert!((got - want).abs() < 5e-3, "{a:?}");
        }
    }

    #[test]
    fn tables_interpolate_and_vanish_outside() {
        let s = Spectrum::table(vec![(400.0, 0.0), (500.0, 1.0), (600.0, 0.5)]).unwrap();
        assert_eq!((s.at(450.0), s.at(550.0), s.at(399.0), s.at(601.0)), (0.5, 0.75, 0.0, 0.0));
        assert_eq!(Spectrum::table(vec![(400.0, 1.0)]), Err(SpectrumError::TooShort(1)));
        assert_eq!(Spectrum::table(vec![(500.0, 1.0), (500.0, 1.0)]), Err(SpectrumError::NotIncreasing(500.0, 500.0)));
        assert!(matches!(Spectrum::table(vec![(400.0, 1.0), (500.0, -1.0)]), Err(SpectrumError::Bad(2, ..))));
    }

    #[test]
    fn upsampled_colors_come_back() {
        let o = Observer::standard();
        for rgb in [[0.8, 0.3, 0.2], [0.2, 0.7, 0.3], [0.1, 0.2, 0.9], [0.5, 0.5, 0.2], [0.95, 0.9, 0.05]] {
            let r = o.upsample(rgb);
            let back = o.reflectance_rgb(&o.sample(&r));
            for k in 0..3 {
                assert!((back[k] - rgb[k]).abs() < 1e-6, "{rgb:?} came back as {back:?}");
            }
            assert!(o.sample(&r).iter().all(|&v| (0.0..=1.0).contains(&v)));
        }
        // A grey is a constant, and a light of it is D65 times it.
        assert_eq!(o.upsample([0.4; 3]), Spectrum::Constant(0.4));
        let light = o.rgb_of(&o.normalized(&o.upsample_light([0.5, 0.5, 0.5])));
        assert!(light.iter().all(|c| (c - 1.0).abs() < 1e-12), "{light:?}");
    }

    #[test]
    fn fresnel_limits() {
        // Normal incidence: ((n − 1)² + k²) / ((n + 1)² + k²).
        for (n, k) in [(1.5, 0.0), (0.2, 3.0), (1.1, 1.9)] {
            let f0 = ((n - 1.0) * (n - 1.0) + k * k) / ((n + 1.0) * (n + 1.0) + k * k);
            assert!((fresnel_conductor(1.0, n, k) - f0).abs() < 1e-12);
            assert!((fresnel_conductor(1e-9, n, k) - 1.0).abs() < 1e-6);
        }
        assert!((fresnel_dielectric(1.0, 1.5) - 0.04).abs() < 1e-12);
        assert!((fresnel_dielectric(0.0, 1.5) - 1.0).abs() < 1e-12);
        // A conductor with k = 0 is a dielectric.
        for c in [0.1, 0.5, 0.9] {
            assert!((fresnel_conductor(c, 1.5, 0.0) - fresnel_dielectric(c, 1.5)).abs() < 1e-12);
        }
        assert_eq!(schlick(1.0, 0.3), 0.3);
        assert_eq!(schlick(0.0, 0.3), 1.0);
    }

    #[test]
    fn metals_at_normal_incidence() {
        // data/README.md's F0 at 550 nm: gold 0.848, copper 0.634, silver 0.960.
        for (name, want) in [("gold", 0.848), ("copper", 0.634), ("silver", 0.960)] {
            let (n, k) = conductor(name).unwrap();
            let f0 = fresnel_conductor(1.0, n.at(550.0), k.at(550.0));
            assert!((f0 - want).abs() < 2e-3, "{name}: {f0}");
        }
    }
}
