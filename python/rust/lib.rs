//! `proctex._proctex`: the native half of the `proctex` Python package.
//!
//! What crosses the boundary: description text (parsed here into a
//! checked [`Graph`]), NumPy arrays of points (float64, C-contiguous: the
//! Python layer converts anything else first), and NumPy float32 arrays
//! that this module allocates and fills in place (no copy after
//! evaluation). Every evaluation runs with the GIL released on a rayon pool
//! whose size `set_threads` (or a call's `threads=`) chooses; results do
//! not depend on it. Description problems become
//! `proctex.DescriptionError` (a `ValueError`) carrying every problem's
//! file, line and column; bad arguments `ValueError`; a panic inside the
//! library (a bug) is caught and raised as `RuntimeError`, never unwound
//! into Python.
// proctex_graph::GraphError is large and returned on the cold error path
// only (see proctex-graph's crate root).
#![allow(clippy::result_large_err)]

mod noise;
mod pool;
mod texture;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::panic::{catch_unwind, AssertUnwindSafe};

pyo3::create_exception!(
    proctex,
    DescriptionError,
    pyo3::exceptions::PyValueError,
    "A description file (or a preset with --set overrides) has problems: \
     `problems` lists each with its file, line and column; `report` is the \
     annotated report the proctex CLI prints."
);

/// Runs `f` (library evaluation) and turns a panic into `RuntimeError`.
pub(crate) fn guarded<T>(f: impl FnOnce() -> T) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|e| {
        let msg = e
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| e.downcast_ref::<&str>().map(|s| (*s).to_owned()))
            .unwrap_or_else(|| "unknown panic".into());
        pyo3::exceptions::PyRuntimeError::new_err(format!("proctex internal error: {msg}"))
    })
}

/// Allocates an uninitialised float32 NumPy array of `shape` through
/// `numpy.empty` (so an impossible size raises `MemoryError` / `ValueError`
/// in Python instead of failing here).
pub(crate) fn empty_f32<'py>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<Bound<'py, numpy::PyArrayDyn<f32>>> {
    let np = py.import("numpy")?;
    let arr = np
        .getattr("empty")?
        .call1((shape.to_vec(), np.getattr("float32")?))?;
    Ok(arr.cast_into::<numpy::PyArrayDyn<f32>>()?)
}

/// The built-in presets: `(name, summary, scale)` in catalogue order.
#[pyfunction]
fn presets() -> Vec<(String, String, f64)> {
    proctex_presets::all()
        .into_iter()
        .map(|p| (p.name.to_owned(), p.summary.to_owned(), p.scale))
        .collect()
}

/// A preset's canonical name and description file.
#[pyfunction]
fn preset_source(name: &str) -> PyResult<(String, String)> {
    let p = proctex_presets::find(name)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    let src = proctex_presets::source(p.name).ok_or_else(|| {
        pyo3::exceptions::PyValueError::new_err(format!(
            "preset '{}' has no description file",
            p.name
        ))
    })?;
    Ok((p.name.to_owned(), src.to_owned()))
}

/// Every node type of the description format with its parameters, as
/// dicts (see `proctex.nodes`).
#[pyfunction]
fn nodes(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    use proctex_graph::spec::{DefaultValue as Default, ParamKind};
    let out = PyList::empty(py);
    for spec in proctex_graph::registry::all() {
        let d = PyDict::new(py);
        d.set_item("name", spec.name)?;
        d.set_item("category", spec.category)?;
        d.set_item("summary", spec.summary)?;
        d.set_item("output", spec.output.to_string())?;
        d.set_item(
            "tiling",
            match spec.tiling {
                proctex_graph::spec::Tiling::Transparent => "transparent",
                proctex_graph::spec::Tiling::Variant => "variant",
                proctex_graph::spec::Tiling::Never => "never",
            },
        )?;
        let params = PyList::empty(py);
        for p in spec.params {
            let q = PyDict::new(py);
            q.set_item("name", p.name)?;
            q.set_item("doc", p.doc)?;
            let kind = match p.kind {
                ParamKind::Number { range, varying } => {
                    q.set_item("min", range.min)?;
                    q.set_item("max", range.max)?;
                    q.set_item("min_open", range.min_end == proctex::param::End::Open)?;
                    q.set_item("max_open", range.max_end == proctex::param::End::Open)?;
                    q.set_item("varying", varying)?;
                    "number"
                }
                ParamKind::Int { min, max } => {
                    q.set_item("min", min)?;
                    q.set_item("max", max)?;
                    "int"
                }
                ParamKind::Bool => "bool",
                ParamKind::Choice(c) => {
                    q.set_item("choices", c.to_vec())?;
                    "choice"
                }
                ParamKind::Text => "text",
                ParamKind::Color => "color",
                ParamKind::Vec3 => "vec3",
                ParamKind::Mat3 => "mat3",
                ParamKind::Stops => "stops",
                ParamKind::Input(t) => {
                    q.set_item("input", t.to_string())?;
                    "input"
                }
            };
            q.set_item("kind", kind)?;
            q.set_item("required", matches!(p.default, Default::Required))?;
            match p.default {
                Default::Required | Default::Absent => q.set_item("default", py.None())?,
                Default::Num(x) => q.set_item("default", x)?,
                Default::Int(x) => q.set_item("default", x)?,
                Default::Bool(b) => q.set_item("default", b)?,
                Default::Text(s) => q.set_item("default", s)?,
                Default::Color(c) => q.set_item("default", c.to_vec())?,
                Default::Vec3(v) => q.set_item("default", v.to_vec())?,
                Default::Coordinates => q.set_item("default", "coordinates")?,
            }
            params.append(q)?;
        }
        d.set_item("params", params)?;
        out.append(d)?;
    }
    Ok(out)
}

/// The native module.
#[pymodule]
fn _proctex(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DescriptionError", m.py().get_type::<DescriptionError>())?;
    m.add_class::<texture::Problem>()?;
    m.add_class::<texture::NativeTexture>()?;
    m.add_class::<noise::NativeNoise>()?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(preset_source, m)?)?;
    m.add_function(wrap_pyfunction!(nodes, m)?)?;
    m.add_function(wrap_pyfunction!(pool::set_threads, m)?)?;
    m.add_function(wrap_pyfunction!(pool::get_threads, m)?)?;
    m.add_function(wrap_pyfunction!(texture::cache_info, m)?)?;
    m.add_function(wrap_pyfunction!(texture::clear_cache, m)?)?;
    m.add("FD_STEP", proctex::field::FD_STEP)?;
    Ok(())
}
