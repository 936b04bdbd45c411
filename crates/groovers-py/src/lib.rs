//! `groovers._native`: the PyO3 bindings of groovers. No logic of its own: each function
//! converts its arguments, calls groovers-core or groovers-gpu with the GIL released where the
//! work is heavy, and maps errors to the exception types of [`errors`].

#[cfg(feature = "baselines")]
mod baselines;
mod defaults;
mod errors;
mod export;
mod images;
mod maps;
mod mesh;
mod parts;
mod plain;
mod renderer;
mod scene;
mod surface;

use pyo3::prelude::*;

/// Validates a scene v1 JSON text and returns it canonical: every default filled in, direction
/// vectors normalised, consecutive duplicate path points dropped. With `flatten`, every path is
/// written as the polyline it is rendered as (curves given as SVG `d` flattened).
#[pyfunction]
#[pyo3(signature = (scene_json, flatten = false))]
fn normalize_scene(py: Python<'_>, scene_json: &str, flatten: bool) -> PyResult<String> {
    let mut scene =
        groovers_core::parse_scene_json(scene_json).map_err(|e| errors::from_scene(py, &e))?;
    if flatten {
        scene.path_sources.clear();
    }
    Ok(groovers_core::scene_to_json(&scene).to_string())
}

/// Checks an antialiasing mode given on its own (a render call's or the command line's) as the
/// scene file's `render.antialias` takes it: "none", "auto" or a number n of samples per pixel side, 1
/// to `MAX_SUPERSAMPLING`; a SceneError naming `field` otherwise.
#[pyfunction]
fn check_antialias(py: Python<'_>, value: Bound<'_, PyAny>, field: &str) -> PyResult<()> {
    renderer::antialias_mode(py, &value, field).map(|_| ())
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(normalize_scene, m)?)?;
    m.add_function(wrap_pyfunction!(check_antialias, m)?)?;
    m.add_function(wrap_pyfunction!(images::encode_png, m)?)?;
    m.add_function(wrap_pyfunction!(images::write_exr, m)?)?;
    m.add_function(wrap_pyfunction!(images::write_png16, m)?)?;
    maps::register(m)?;
    m.add_function(wrap_pyfunction!(mesh::mesh_triangles, m)?)?;
    m.add_function(wrap_pyfunction!(mesh::tangent_frames, m)?)?;
    m.add_function(wrap_pyfunction!(defaults::defaults, m)?)?;
    m.add_function(wrap_pyfunction!(export::export, m)?)?;
    m.add_function(wrap_pyfunction!(export::check_export_target, m)?)?;
    parts::register(m)?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<scene::Surface>()?;
    m.add_class::<surface::BakedSurface>()?;
    m.add_class::<maps::WorkCounter>()?;
    m.add_class::<renderer::Renderer>()?;
    #[cfg(feature = "baselines")]
    baselines::register(m)?;
    m.add("FORMAT_VERSION", groovers_core::bake::pack::FORMAT_VERSION)?;
    m.add("MAX_SUPERSAMPLING", groovers_core::scene::MAX_SUPERSAMPLING)?;
    m.add("MAX_NESTING", plain::MAX_NESTING)?;
    m.add(
        "AUTO_PATTERN",
        pyo3::types::PyTuple::new(m.py(), groovers_gpu::auto_pattern::AUTO_PATTERN)?,
    )?;
    Ok(())
}
