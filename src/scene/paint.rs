//! Colors of a scene file that may be spectra, and the specular
//! reflectance w(i, λ): read from TOML values, with the file, line and key
//! of every error.
//!
//! A color is an RGB triple `[r, g, b]`, or a spectrum:
//! - a named illuminant, `"D65"` (or `{ illuminant = "A", scale = 0.5 }`);
//! - `{ blackbody = KELVIN }`;
//! - `{ table = [[nm, value], …] }`, linear between its samples, 0 outside;
//! - `{ csv = "file.csv" }`, two columns (nm, value), relative to the scene;
//!
//! each with an optional `scale` (default 1). A light's spectrum is
//! normalized to luminance 1 before its scale; a material's (a reflectance)
//! is not, and an illuminant or blackbody is no reflectance.

use super::SceneError;
use crate::color::spectrum::{CONDUCTORS, Spectrum, conductor};
use crate::lighting::{Color, Fresnel, Paint};
use std::path::Path;
use std::sync::Arc;
use toml::{Spanned, Value};

/// Where a color is used: as light, or as a reflectance.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Use {
    Light,
    Reflectance,
}

/// Reads paints, naming the scene file in messages.
pub(super) struct Reader<'a> {
    /// Errors at a span of the scene file.
    pub fail: &'a dyn Fn(&std::ops::Range<usize>, &str, String) -> SceneError,
    /// The scene's folder, against which CSV files are found.
    pub dir: &'a Path,
}

impl Reader<'_> {
    /// A color key: an RGB triple or a spectrum, as `usage` allows.
    pub fn paint(&self, v: &Spanned<Value>, key: &str, usage: Use) -> Result<Paint, SceneError> {
        let fail = |reason: String| (self.fail)(&v.span(), key, reason);
        match v.get_ref() {
            Value::Array(_) => {
                let c = numbers(v.get_ref())
                    .filter(|c| c.len() == 3 && c.iter().all(|x| x.is_finite()))
                    .ok_or_else(|| fail(format!("must be [r, g, b] or a spectrum, got {}", v.get_ref())))?;
                if c.iter().any(|&x| x < 0.0) {
                    return Err(fail(format!("color components must be >= 0, got {c:?}")));
                }
                Ok(Paint::Rgb(Color::from_f64([c[0], c[1], c[2]])))
            }
            Value::String(name) => Ok(Paint::Spectrum(Arc::new(self.illuminant(name, usage, &fail)?), 1.0)),
            Value::Table(t) => {
                let forms = ["illuminant", "blackbody", "table", "csv"];
                for k in t.keys() {
                    if !forms.contains(&k.as_str()) && k != "scale" {
                        return Err(fail(format!(
                            "unknown key '{k}' in a spectrum (it takes one of illuminant, blackbody, table, csv, and scale)"
                        )));
                    }
                }
                let given: Vec<&str> = forms.iter().copied().filter(|f| t.contains_key(*f)).collect();
                let [form] = given.as_slice() else {
                    return Err(fail(format!(
                        "a spectrum takes exactly one of illuminant, blackbody, table or csv, got {}",
                        if given.is_empty() { "none".to_string() } else { given.join(", ") }
                    )));
                };
                let scale = match t.get("scale") {
                    None => 1.0,
                    Some(s) => number(s)
                        .filter(|s| s.is_finite() && *s >= 0.0)
                        .ok_or_else(|| fail(format!("scale must be a finite number >= 0, got {s}")))?,
                };
                let spectrum = self.form(form, &t[*form], usage, &fail)?;
                Ok(Paint::Spectrum(Arc::new(spectrum), scale))
            }
            other => Err(fail(format!("must be [r, g, b] or a spectrum, got {other}"))),
        }
    }

    /// A spectrum of one form.
    fn form(
        &self,
        form: &str,
        v: &Value,
        usage: Use,
        fail: &dyn Fn(String) -> SceneError,
    ) -> Result<Spectrum, SceneError> {
        match form {
            "illuminant" => match v {
                Value::String(name) => self.illuminant(name, usage, fail),
                _ => Err(fail(format!("illuminant must be a name, got {v}"))),
            },
            "blackbody" => {
                if usage == Use::Reflectance {
                    return Err(fail(not_a_reflectance("a blackbody")));
                }
                match number(v) {
                    Some(k) if k.is_finite() && k > 0.0 => Ok(Spectrum::Blackbody(k)),
                    _ => Err(fail(format!("blackbody must be a temperature > 0 K, got {v}"))),
                }
            }
            "table" => {
                let Value::Array(rows) = v else {
                    return Err(fail(format!("table must be [[nm, value], …], got {v}")));
                };
                let mut samples = Vec::with_capacity(rows.len());
                for (i, row) in rows.iter().enumerate() {
                    match numbers(row).as_deref() {
                        Some(&[nm, value]) => samples.push((nm, value)),
                        _ => return Err(fail(format!("table row {} must be [nm, value], got {row}", i + 1))),
                    }
                }
                Spectrum::table(samples).map_err(|e| fail(e.to_string()))
            }
            _ => {
                let Value::String(file) = v else {
                    return Err(fail(format!("csv must be a path to a CSV file, got {v}")));
                };
                let path = self.dir.join(file);
                let samples = read_csv(&path).map_err(fail)?;
                Spectrum::table(samples).map_err(|e| fail(format!("{}: {e}", path.display())))
            }
        }
    }

    fn illuminant(&self, name: &str, usage: Use, fail: &dyn Fn(String) -> SceneError) -> Result<Spectrum, SceneError> {
        let s = Spectrum::illuminant(name).ok_or_else(|| {
            fail(format!("unknown illuminant '{name}' (expected one of {})", Spectrum::ILLUMINANTS.join(", ")))
        })?;
        if usage == Use::Reflectance {
            return Err(fail(not_a_reflectance("an illuminant")));
        }
        Ok(s)
    }

    /// `specular_reflectance`: `"constant"`, `{ schlick = COLOR }`,
    /// `{ dielectric = IOR }` or `{ conductor = NAME | { n = …, k = … } }`.
    pub fn fresnel(&self, v: &Spanned<Value>, key: &str) -> Result<Fresnel, SceneError> {
        let fail = |reason: String| (self.fail)(&v.span(), key, reason);
        let forms =
            "\"constant\", { schlick = COLOR }, { dielectric = IOR } or { conductor = NAME | { n = …, k = … } }";
        match v.get_ref() {
            Value::String(s) if s == "constant" => Ok(Fresnel::Constant),
            Value::Table(t) if t.len() == 1 => {
                let (kind, value) = t.iter().next().expect("one entry");
                let inner = Spanned::new(v.span(), value.clone());
                match kind.as_str() {
                    "schlick" => {
                        Ok(Fresnel::Schlick(self.paint(&inner, &format!("{key} schlick"), Use::Reflectance)?))
                    }
                    "dielectric" => match number(value) {
                        Some(ior) if ior.is_finite() && ior > 0.0 => Ok(Fresnel::Dielectric(ior)),
                        _ => Err(fail(format!("dielectric must be an index of refraction > 0, got {value}"))),
                    },
                    "conductor" => match value {
                        Value::String(name) => {
                            let (n, k) = conductor(name).ok_or_else(|| {
                                fail(format!("unknown conductor '{name}' (shipped: {})", CONDUCTORS.join(", ")))
                            })?;
                            Ok(Fresnel::Conductor { n: Arc::new(n), k: Arc::new(k) })
                        }
                        Value::Table(nk) => {
                            for k in nk.keys() {
                                if k != "n" && k != "k" {
                                    return Err(fail(format!("unknown key '{k}' in a conductor (it takes n and k)")));
                                }
                            }
                            let part = |name: &str| -> Result<Arc<Spectrum>, SceneError> {
                                let v = nk.get(name).ok_or_else(|| fail(format!("a conductor needs '{name}'")))?;
                                if let Some(x) = number(v).filter(|x| x.is_finite() && *x >= 0.0) {
                                    return Ok(Arc::new(Spectrum::Constant(x)));
                                }
                                let inner = Spanned::new(inner.span(), v.clone());
                                match self.paint(&inner, &format!("{key} conductor {name}"), Use::Reflectance)? {
                                    Paint::Spectrum(s, scale) => Ok(Arc::new((*s).clone().scaled(scale))),
                                    Paint::Rgb(_) => Err(fail(format!(
                                        "conductor {name} must be a number or a spectrum table, not an RGB color"
                                    ))),
                                }
                            };
                            Ok(Fresnel::Conductor { n: part("n")?, k: part("k")? })
                        }
                        _ => Err(fail(format!("conductor must be a name or {{ n = …, k = … }}, got {value}"))),
                    },
                    _ => Err(fail(format!("must be {forms}, got {}", v.get_ref()))),
                }
            }
            other => Err(fail(format!("must be {forms}, got {other}"))),
        }
    }
}

fn not_a_reflectance(what: &str) -> String {
    format!("{what} is a light's spectrum: a material's color takes [r, g, b], {{ table = … }} or {{ csv = … }}")
}

fn number(v: &Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

fn numbers(v: &Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(number).collect()
}

/// A CSV file of two columns, nm and value (commas or spaces between them):
/// `#` comments and blank lines skipped, and a first line that is not
/// numbers taken as a header. Errors name the file and line.
pub(crate) fn read_csv(path: &Path) -> Result<Vec<(f64, f64)>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {}", path.display(), crate::mesh::io_reason(&e)))?;
    let mut samples = Vec::new();
    let mut first = true;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(|c: char| c == ',' || c.is_whitespace()).filter(|f| !f.is_empty()).collect();
        let parsed: Option<Vec<f64>> = fields.iter().map(|f| f.parse().ok()).collect();
        match parsed.as_deref() {
            Some(&[nm, v]) => {
                if let Some(&(last, _)) = samples.last()
                    && nm <= last
                {
                    return Err(format!(
                        "{}:{}: wavelengths must increase: {nm} nm follows {last} nm",
                        path.display(),
                        i + 1
                    ));
                }
                samples.push((nm, v))
            }
            None if first => {}
            _ => return Err(format!("{}:{}: expected two numbers 'nm, value', got '{line}'", path.display(), i + 1)),
        }
        first = false;
    }
    Ok(samples)
}
