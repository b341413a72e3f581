//! `lumina.color.convert` and `mix` over arrays of triples, by
//! [`lumina::color`]: the conversions and the interpolation of
//! `lumina color convert` and `lumina color mix`, one triple at a time.
//!
//! The Python half broadcasts and flattens the arrays to `(K, 3)` float64
//! (and `t` to `(K,)`) and passes the original shape, so that a message can
//! name the offending element by its index in the caller's array. Inputs
//! are checked as the command line checks them ([`Model::check`]: finite,
//! and within 0..1 where the model is bounded; `t` within 0..1); results
//! are not clamped unless `clamp` is given, which clamps the RGB a result
//! goes through when it lies outside the cube (by more than rounding, as
//! `--clamp` does).

use crate::{error, guarded};
use lumina::color::{HueMethod, Model, Rgb};
use numpy::prelude::*;
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

/// How far a color may stray outside the RGB cube before it counts as
/// outside (rounding in the CIE matrices moves the cube's faces by ~1e-15).
const GAMUT_EPS: f64 = 1e-9;

fn model(name: &str, argument: &str) -> PyResult<Model> {
    name.parse::<Model>().map_err(|e| error(format!("{argument}: {e}")))
}

/// The index in an array of `shape` (its last axis the triple) of flat
/// triple `k`, as Python writes it.
fn index(k: usize, shape: &[usize]) -> String {
    let outer = &shape[..shape.len().saturating_sub(1)];
    if outer.is_empty() {
        return String::new();
    }
    let mut rest = k;
    let mut idx = vec![0; outer.len()];
    for (i, &n) in outer.iter().enumerate().rev() {
        if n > 0 {
            idx[i] = rest % n;
            rest /= n;
        }
    }
    let parts: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
    format!("[{}]", parts.join(", "))
}

fn triples<'a>(a: &'a PyReadonlyArray2<'_, f64>, name: &str) -> PyResult<&'a [f64]> {
    if a.shape()[1] != 3 {
        return Err(error(format!("{name} must hold triples (shape (..., 3)), got {:?}", a.shape())));
    }
    a.as_slice().map_err(|_| error(format!("{name} must be C-contiguous")))
}

fn gamut(rgb: Rgb, clamp: bool) -> Rgb {
    if clamp && !rgb.in_gamut(GAMUT_EPS) { rgb.clamped() } else { rgb }
}

/// Converts `(K, 3)` coordinates of model `from_` to model `to`.
#[pyfunction]
#[pyo3(signature = (colors, from_, to, shape, clamp=false))]
pub fn convert<'py>(
    py: Python<'py>,
    colors: PyReadonlyArray2<'py, f64>,
    from_: &str,
    to: &str,
    shape: Vec<usize>,
    clamp: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (from, to) = (model(from_, "from_")?, model(to, "to")?);
    let flat = triples(&colors, "colors")?;
    let out = py
        .detach(|| {
            guarded(|| {
                let mut out = Vec::with_capacity(flat.len());
                for (k, c) in flat.chunks_exact(3).enumerate() {
                    let c = [c[0], c[1], c[2]];
                    from.check(c).map_err(|e| format!("colors{}: {e}", index(k, &shape)))?;
                    out.extend(to.from_rgb(gamut(from.to_rgb(c), clamp)));
                }
                Ok(out)
            })
        })
        .map_err(error)?;
    Ok(PyArray1::from_vec(py, out))
}

/// Interpolates between RGB colors `a` and `b` at `t` in `model`.
#[pyfunction]
#[pyo3(signature = (a, b, t, model_name, hue, shape, clamp=false))]
#[allow(clippy::too_many_arguments)]
pub fn mix<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    t: PyReadonlyArray1<'py, f64>,
    model_name: &str,
    hue: &str,
    shape: Vec<usize>,
    clamp: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let space = model(model_name, "model")?;
    let hue: HueMethod = hue.parse().map_err(|e| error(format!("hue: {e}")))?;
    let (fa, fb) = (triples(&a, "a")?, triples(&b, "b")?);
    let ft = t.as_slice().map_err(|_| error("t must be C-contiguous"))?;
    if fa.len() != fb.len() || fa.len() != ft.len() * 3 {
        return Err(error("a, b and t must broadcast to one shape"));
    }
    let out = py
        .detach(|| {
            guarded(|| {
                let mut out = Vec::with_capacity(fa.len());
                for (k, ((ca, cb), &t)) in fa.chunks_exact(3).zip(fb.chunks_exact(3)).zip(ft).enumerate() {
                    let (ca, cb) = ([ca[0], ca[1], ca[2]], [cb[0], cb[1], cb[2]]);
                    let at = index(k, &shape);
                    Model::Rgb.check(ca).map_err(|e| format!("a{at}: {e}"))?;
                    Model::Rgb.check(cb).map_err(|e| format!("b{at}: {e}"))?;
                    if !(0.0..=1.0).contains(&t) {
                        return Err(format!("t{at}: {t} is outside 0..1"));
                    }
                    let coords = lumina::color::mix(Rgb::from_array(ca), Rgb::from_array(cb), t, space, hue);
                    let raw = space.to_rgb(coords);
                    let rgb = gamut(raw, clamp);
                    // A clamped result is another color: given in the model too.
                    out.extend(if rgb == raw { coords } else { space.from_rgb(rgb) });
                }
                Ok(out)
            })
        })
        .map_err(error)?;
    Ok(PyArray1::from_vec(py, out))
}
