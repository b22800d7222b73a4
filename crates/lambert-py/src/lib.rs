//! Python bindings of the Lambert CPU rendering engine: the module `lambert._lambert`, which
//! the pure-Python package `lambert` (`python/lambert/`) re-exports.
//!
//! Thin glue, one file per concept: [`scene`] (loading, dicts, building in code, the
//! prepared scene), [`camera`], [`render`] (settings, the render), [`result`] (its outputs as numpy arrays), [`errors`]
//! (Rust errors and panics as Python exceptions) and [`convert`] (Python values as the
//! engine's inputs). Nothing here renders: every algorithm is the engine's.

mod camera;
mod convert;
mod errors;
mod pickle;
mod render;
mod result;
mod scene;

use pyo3::prelude::*;

/// The engine's module.
#[pymodule]
fn _lambert(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scene::PyScene>()?;
    m.add_class::<camera::PyCamera>()?;
    m.add_class::<result::PyRenderResult>()?;
    m.add_function(wrap_pyfunction!(scene::load, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_function(wrap_pyfunction!(settings, m)?)?;
    m.add_function(wrap_pyfunction!(parse_setting, m)?)?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    m.add("NO_ID", lambert::NO_ID)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// Every render setting as ``(key, default, values, meaning)``, as ``lambert settings`` lists
/// them: the keys of ``render(**settings)``, the scene file's ``[render]`` table and
/// ``lambert render --set``.
///
/// >>> [k for k, *_ in lambert.settings()][:3]
/// ['renderer', 'width', 'height']
#[pyfunction]
fn settings() -> Vec<(String, String, String, String)> {
    lambert::KEYS
        .iter()
        .map(|k| (k.name.to_string(), k.default_value().to_string(), k.values.to_string(), k.help.to_string()))
        .collect()
}

/// A setting's value from its text as ``--set key=value`` writes it: a TOML literal
/// (``4``, ``true``, ``"phong"``, ``["depth"]``) or else the text itself as a string, as the
/// CLI reads it.
///
/// >>> lambert.parse_setting("4"), lambert.parse_setting("phong"), lambert.parse_setting("[0, 0, 8, 8]")
/// (4, 'phong', [0, 0, 8, 8])
#[pyfunction]
fn parse_setting<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    convert::from_setting(py, &lambert::Value::parse(text))
}

/// Panics inside the engine's guard, as an engine bug would (for the tests of how panics
/// reach Python: a ``RuntimeError``, never a crashed interpreter).
#[pyfunction]
fn _panic(message: &str) -> PyResult<()> {
    errors::guarded(|| -> PyResult<()> { panic!("{message}") })
}
