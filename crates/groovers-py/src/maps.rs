//! Height, normal and material maps of a baked surface (groovers_core::maps).

use crate::surface::BakedSurface;
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::time::Instant;

/// The largest width or height of a map (groovers.maps.MAX_MAP_SIZE: 2 GiB of arrays).
const MAX_MAP_SIZE: u32 = 8192;

fn check_size(name: &str, n: u32) -> PyResult<()> {
    if !(1..=MAX_MAP_SIZE).contains(&n) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{name} must be between 1 and {MAX_MAP_SIZE} texels, got {n}"
        )));
    }
    Ok(())
}

/// Bakes `width × height` maps of `surface`: "height" (H, W) float32, "normal" (H, W, 3)
/// float32 (tangent space, OpenGL: +y = +v), "material" (H, W) int32, and "slab" (h_min,
/// h_max) and "seconds". Row 0 is the top (v = sy); the GIL is released while baking.
#[pyfunction]
pub fn bake_maps<'py>(
    py: Python<'py>,
    surface: &BakedSurface,
    width: u32,
    height: u32,
) -> PyResult<Bound<'py, PyDict>> {
    check_size("width", width)?;
    check_size("height", height)?;
    let (baked, scene_surface) = (surface.baked.clone(), surface.surface.clone());
    let (maps, seconds) = py.detach(|| {
        let started = Instant::now();
        let maps = groovers_core::maps::bake_maps(&baked, &scene_surface, width, height);
        let normals: Vec<f32> = maps.normals.iter().flatten().copied().collect();
        (
            (maps.heights, normals, maps.materials),
            started.elapsed().as_secs_f64(),
        )
    });
    let (h, w) = (height as usize, width as usize);
    let d = PyDict::new(py);
    d.set_item("height", maps.0.into_pyarray(py).reshape([h, w])?)?;
    d.set_item("normal", maps.1.into_pyarray(py).reshape([h, w, 3])?)?;
    d.set_item("material", maps.2.into_pyarray(py).reshape([h, w])?)?;
    d.set_item("slab", (baked.slab.0, baked.slab.1))?;
    d.set_item("seconds", seconds)?;
    Ok(d)
}

/// The map size for `surface` whose longer side gets `longest_side` texels, the other in
/// proportion (at least 1): (width, height).
#[pyfunction]
pub fn map_resolution(surface: &BakedSurface, longest_side: u32) -> PyResult<(u32, u32)> {
    check_size("resolution", longest_side)?;
    Ok(groovers_core::maps::resolution_for(
        surface.baked.grid.extent,
        longest_side,
    ))
}
