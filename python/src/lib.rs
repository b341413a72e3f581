//! `lumina._lumina`: the native half of the `lumina` Python package.
//!
//! The package is a thin binding of the `lumina` crate (a path dependency,
//! the same code the command line runs): nothing is drawn, parsed or
//! converted here that the crate does not already do. The pure-Python half
//! (`python/lumina/`) checks argument types and NumPy dtypes and shapes,
//! then calls the functions below.
//!
//! - [`mesh`]: `Mesh`, from NumPy arrays (checked here, value by value:
//!   finite coordinates, face indices in range, colors non-negative) or
//!   loaded from a file by `lumina::mesh::load`.
//! - [`scene`]: `Scene`. A scene given as a dict (or built by
//!   `lumina.Scene(...)`) is turned into a TOML document and parsed by
//!   `lumina::scene::parse_scene`, the function that reads scene files: so a
//!   dict has exactly the keys, defaults, ranges and messages of a file,
//!   with no second validator to drift from the first. In-memory meshes
//!   stand in the document under names of their own (`<lumina.Mesh #1>`),
//!   and are put in the [`lumina::mesh::Meshes`] map under the paths the
//!   parsed objects give those names.
//! - [`render`]: `render`, with the command line's overrides (size,
//!   shading, samples, threads).
//! - [`color`]: `convert` and `mix` over arrays of triples, by
//!   `lumina::color`.
//!
//! Rendering, loading meshes and parsing scenes run with the GIL released
//! ([`Python::detach`]): Python threads render in parallel, each frame also
//! on lumina's own worker threads. Every call into the crate runs inside
//! [`guarded`], which turns a panic into a `LuminaError` instead of letting
//! it unwind into the interpreter; lumina's own errors become `LuminaError`
//! (a `ValueError`) carrying lumina's message.

use pyo3::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};

mod color;
mod mesh;
mod render;
mod scene;

pyo3::create_exception!(
    lumina,
    LuminaError,
    pyo3::exceptions::PyValueError,
    "An input lumina cannot render or convert: the message says what, where and why."
);

/// The error of a failed call: lumina's message, as a `LuminaError`.
pub(crate) fn error(message: impl Into<String>) -> PyErr {
    LuminaError::new_err(message.into())
}

/// Runs `f`, turning a panic into an error: no panic unwinds into Python.
pub(crate) fn guarded<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(result) => result,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".to_string());
            Err(format!("internal error in lumina (please report it): {what}"))
        }
    }
}

/// The module `lumina._lumina`.
#[pymodule]
fn _lumina(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("LuminaError", m.py().get_type::<LuminaError>())?;
    m.add_class::<mesh::PyMesh>()?;
    m.add_class::<scene::PyScene>()?;
    m.add_function(wrap_pyfunction!(scene::load_scene, m)?)?;
    m.add_function(wrap_pyfunction!(scene::scene_from_dict, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_function(wrap_pyfunction!(color::convert, m)?)?;
    m.add_function(wrap_pyfunction!(color::mix, m)?)?;
    m.add("MAX_SIZE", lumina::scene::MAX_SIZE)?;
    m.add("MAX_SAMPLES", lumina::scene::MAX_SAMPLES)?;
    m.add("OUTPUTS", render::OUTPUTS.to_vec())?;
    Ok(())
}
