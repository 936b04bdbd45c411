//! `export`: a scene's bake, shader and manifest written as a folder for other engines
//! (groovers_gpu::export, docs/export.md).

use crate::errors;
use crate::scene::Scene;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::time::Instant;

/// Checks that `directory` can receive an export (as `export` does before its bake): raises
/// FileExistsError for a non-empty folder unless `force`, NotADirectoryError for a file,
/// FileNotFoundError where its parent folder is missing.
#[pyfunction]
#[pyo3(signature = (directory, force = false))]
pub fn check_export_target(py: Python<'_>, directory: PathBuf, force: bool) -> PyResult<()> {
    groovers_gpu::export::check_target(&directory, force).map_err(|e| errors::from_export(py, &e))
}

/// Writes `scene`'s export into the folder `directory` (atomically; an existing folder must be
/// empty unless `force`, which replaces it). The target is checked before the bake. Returns
/// `{"files": [(name, bytes), ...], "seconds": s}`, `seconds` covering the bake (when it was
/// not made yet) and the writing. Releases the GIL while baking and writing.
#[pyfunction]
#[pyo3(signature = (scene, directory, force = false))]
pub fn export<'py>(
    py: Python<'py>,
    scene: &Scene,
    directory: PathBuf,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let started = Instant::now();
    // The exported shader draws the plane.
    let surface = scene.plane_surface(py, "export")?;
    groovers_gpu::export::check_target(&directory, force)
        .map_err(|e| errors::from_export(py, &e))?;
    let baked = surface.bake(py)?;
    let view = scene.view.clone();
    let files = py
        .detach(|| groovers_gpu::export::export(&baked, &view, &directory, force))
        .map_err(|e| errors::from_export(py, &e))?;
    let d = PyDict::new(py);
    let files: Vec<(&str, usize)> = files.iter().map(|f| (f.name, f.bytes)).collect();
    d.set_item("files", files)?;
    d.set_item("seconds", started.elapsed().as_secs_f64())?;
    Ok(d)
}
