//! One exception hierarchy for the whole library: `GrooversError` and its kinds.
//!
//! The kinds also derive from the matching built-in (`SceneError` is a `ValueError`,
//! `NoAdapterError` and `RenderError` are `RuntimeError`s), which `create_exception!` cannot
//! express, so the types are made at import time by calling `type(name, bases, ns)`.

use groovers_core::SceneError as CoreSceneError;
use groovers_gpu::GpuError;
use groovers_gpu::export::ExportError;
use pyo3::exceptions::{PyException, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

static GROOVERS_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static SCENE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static NO_ADAPTER_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static RENDER_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

fn make_type<'py>(
    py: Python<'py>,
    name: &str,
    doc: &str,
    bases: Vec<Bound<'py, PyType>>,
) -> PyResult<Py<PyType>> {
    let ns = PyDict::new(py);
    ns.set_item("__module__", "groovers")?;
    ns.set_item("__doc__", doc)?;
    let ty = py
        .get_type::<PyType>()
        .call1((name, PyTuple::new(py, bases)?, ns))?;
    Ok(ty.cast_into::<PyType>()?.unbind())
}

fn get<'py>(py: Python<'py>, cell: &'static PyOnceLock<Py<PyType>>) -> Bound<'py, PyType> {
    cell.get(py)
        .expect("exception types are registered when the module is imported")
        .bind(py)
        .clone()
}

/// Creates the exception types and adds them to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let base = make_type(
        py,
        "GrooversError",
        "Base of every error groovers raises.",
        vec![py.get_type::<PyException>()],
    )?;
    let base_ty = base.bind(py).clone();
    let kinds = [
        (
            &SCENE_ERROR,
            "SceneError",
            "A scene that cannot be used; the message starts with the field path.",
            py.get_type::<PyValueError>(),
        ),
        (
            &NO_ADAPTER_ERROR,
            "NoAdapterError",
            "wgpu found no GPU adapter; the message says how to get one.",
            py.get_type::<PyRuntimeError>(),
        ),
        (
            &RENDER_ERROR,
            "RenderError",
            "Rendering failed on the GPU.",
            py.get_type::<PyRuntimeError>(),
        ),
    ];
    m.add("GrooversError", &base_ty)?;
    let _ = GROOVERS_ERROR.set(py, base);
    for (cell, name, doc, builtin) in kinds {
        let ty = make_type(py, name, doc, vec![base_ty.clone(), builtin])?;
        m.add(name, ty.bind(py))?;
        let _ = cell.set(py, ty);
    }
    Ok(())
}

/// A `SceneError` with `message`.
pub fn scene_error(py: Python<'_>, message: impl Into<String>) -> PyErr {
    PyErr::from_type(get(py, &SCENE_ERROR), message.into())
}

/// The Python exception for a core scene error.
pub fn from_scene(py: Python<'_>, e: &CoreSceneError) -> PyErr {
    scene_error(py, e.to_string())
}

/// The Python exception for a GPU error.
pub fn from_gpu(py: Python<'_>, e: &GpuError) -> PyErr {
    let cell = match e {
        GpuError::NoAdapter(_) => &NO_ADAPTER_ERROR,
        _ => &RENDER_ERROR,
    };
    PyErr::from_type(get(py, cell), e.to_string())
}

/// A `GrooversError` with `message` (failures that are neither the scene's nor the GPU's).
pub fn groovers_error(py: Python<'_>, message: impl Into<String>) -> PyErr {
    PyErr::from_type(get(py, &GROOVERS_ERROR), message.into())
}

/// The Python exception for an export error: the OS's kinds for the target folder's
/// problems (`FileExistsError` for a non-empty one, `NotADirectoryError`,
/// `FileNotFoundError`), `OSError` for a failed write, `GrooversError` otherwise.
pub fn from_export(py: Python<'_>, e: &ExportError) -> PyErr {
    use pyo3::exceptions::{
        PyFileExistsError, PyFileNotFoundError, PyNotADirectoryError, PyOSError,
    };
    let message = e.to_string();
    match e {
        ExportError::NotEmpty(_) => PyFileExistsError::new_err(message),
        ExportError::NotAFolder(_) => PyNotADirectoryError::new_err(message),
        ExportError::NoParent(_) => PyFileNotFoundError::new_err(message),
        ExportError::Io { .. } => PyOSError::new_err(message),
        ExportError::Shader(_) => groovers_error(py, message),
    }
}
