//! Height, normal, material and ambient-occlusion maps of a baked surface
//! (groovers_core::maps, groovers_core::occlusion), and the map files' encoders (PNGs with
//! colour-space chunks, single-channel EXR).

use crate::errors;
use crate::surface::BakedSurface;
use groovers_core::image_io::{self, ColourSpace, PngSamples};
use groovers_core::occlusion::{AoOptions, bake_occlusion};
use numpy::{
    IntoPyArray, PyArrayMethods, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The largest width or height of a map (groovers.maps.MAX_MAP_SIZE: 2 GiB of arrays).
const MAX_MAP_SIZE: u32 = 8192;

/// The most ambient-occlusion rays a texel (groovers.maps.MAX_AO_SAMPLES).
const MAX_AO_SAMPLES: u32 = 4096;

fn value_error(message: String) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(message)
}

fn check_size(name: &str, n: u32) -> PyResult<()> {
    if !(1..=MAX_MAP_SIZE).contains(&n) {
        return Err(value_error(format!(
            "{name} must be between 1 and {MAX_MAP_SIZE} texels, got {n}"
        )));
    }
    Ok(())
}

/// How much of a long native computation is done, readable from another thread while it runs
/// (the command line's progress bar polls it): a count of finished units out of `total`.
#[pyclass(frozen, module = "groovers._native")]
pub struct WorkCounter {
    done: Arc<AtomicUsize>,
    total: Arc<AtomicUsize>,
}

#[pymethods]
impl WorkCounter {
    /// A counter at 0 of 0.
    #[new]
    fn new() -> Self {
        Self {
            done: Arc::new(AtomicUsize::new(0)),
            total: Arc::new(AtomicUsize::new(0)),
        }
    }

    /// The units finished so far.
    #[getter]
    fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    /// The units the computation has (0 until it has started).
    #[getter]
    fn total(&self) -> usize {
        self.total.load(Ordering::Relaxed)
    }
}

/// Bakes `width × height` maps of `surface`: "height" (H, W) float32, "normal" (H, W, 3)
/// float32 (tangent space, OpenGL: +y = +v), "material" (H, W) int32, "materials" (the names
/// and diffuse colours in index order), "slab" (h_min, h_max) and "seconds"; with
/// `ao_samples` > 0 also "ao" (H, W) float32, "ao_distance" and "ao_seconds". Row 0 is the top
/// (v = sy); the GIL is released while baking. `ao_progress` counts the occlusion's rows.
#[pyfunction]
#[pyo3(signature = (surface, width, height, ao_samples = 0, ao_distance = None, ao_seed = 0, ao_progress = None))]
// The Python signature's parameters, one for one.
#[allow(clippy::too_many_arguments)]
pub fn bake_maps<'py>(
    py: Python<'py>,
    surface: &BakedSurface,
    width: u32,
    height: u32,
    ao_samples: u32,
    ao_distance: Option<f64>,
    ao_seed: u64,
    ao_progress: Option<&WorkCounter>,
) -> PyResult<Bound<'py, PyDict>> {
    check_size("width", width)?;
    check_size("height", height)?;
    if ao_samples > MAX_AO_SAMPLES {
        return Err(value_error(format!(
            "ao_samples must be between 0 and {MAX_AO_SAMPLES}, got {ao_samples}"
        )));
    }
    let (baked, scene_surface) = (surface.baked.clone(), surface.surface.clone());
    let distance = ao_distance.unwrap_or_else(|| AoOptions::default_distance(baked.slab));
    if ao_samples > 0 && !(distance.is_finite() && distance > 0.0) {
        return Err(value_error(format!(
            "ao_distance must be a positive finite number, got {distance}"
        )));
    }
    let rows_done = ao_progress.map_or_else(|| Arc::new(AtomicUsize::new(0)), |c| c.done.clone());
    if let Some(c) = ao_progress {
        c.done.store(0, Ordering::Relaxed);
        c.total.store(
            if ao_samples > 0 { height as usize } else { 0 },
            Ordering::Relaxed,
        );
    }
    let (maps, seconds, ao) = py.detach(|| {
        let started = Instant::now();
        let maps = groovers_core::maps::bake_maps(&baked, &scene_surface, width, height);
        let seconds = started.elapsed().as_secs_f64();
        let ao = (ao_samples > 0).then(|| {
            let started = Instant::now();
            let options = AoOptions {
                samples: ao_samples,
                max_distance: distance,
                seed: ao_seed,
            };
            let ao = bake_occlusion(&baked, &maps, &options, &rows_done);
            (ao, started.elapsed().as_secs_f64())
        });
        let normals: Vec<f32> = maps.normals.iter().flatten().copied().collect();
        ((maps.heights, normals, maps.materials), seconds, ao)
    });
    let (h, w) = (height as usize, width as usize);
    let d = PyDict::new(py);
    d.set_item("height", maps.0.into_pyarray(py).reshape([h, w])?)?;
    d.set_item("normal", maps.1.into_pyarray(py).reshape([h, w, 3])?)?;
    d.set_item("material", maps.2.into_pyarray(py).reshape([h, w])?)?;
    let materials: Vec<(String, (f64, f64, f64))> = scene_surface
        .materials
        .iter()
        .map(|(name, m)| (name.clone(), m.diffuse.into()))
        .collect();
    d.set_item("materials", materials)?;
    d.set_item("slab", (baked.slab.0, baked.slab.1))?;
    d.set_item("seconds", seconds)?;
    if let Some((ao, ao_seconds)) = ao {
        d.set_item("ao", ao.into_pyarray(py).reshape([h, w])?)?;
        d.set_item("ao_distance", distance)?;
        d.set_item("ao_seconds", ao_seconds)?;
    }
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

/// An (H, W) or (H, W, C) array's values and (H, W, C).
fn samples<T: numpy::Element + Copy>(array: &Bound<'_, PyAny>) -> Option<(Vec<T>, [usize; 3])> {
    if let Ok(a) = array.extract::<PyReadonlyArray2<'_, T>>() {
        let s = a.shape();
        return Some((a.as_array().iter().copied().collect(), [s[0], s[1], 1]));
    }
    let a = array.extract::<PyReadonlyArray3<'_, T>>().ok()?;
    let s = a.shape();
    Some((a.as_array().iter().copied().collect(), [s[0], s[1], s[2]]))
}

fn write_error(py: Python<'_>, e: image_io::ImageError) -> PyErr {
    match e {
        image_io::ImageError::Io { .. } => pyo3::exceptions::PyOSError::new_err(e.to_string()),
        other => errors::groovers_error(py, other.to_string()),
    }
}

/// Writes a uint8 or uint16 array, (H, W) gray, (H, W, 3) RGB or (H, W, 4) RGBA, as a PNG
/// tagged `colour_space` ("srgb": an sRGB chunk; "linear": gAMA 1.0), atomically.
#[pyfunction]
pub fn write_map_png(
    py: Python<'_>,
    path: std::path::PathBuf,
    array: &Bound<'_, PyAny>,
    colour_space: &str,
) -> PyResult<()> {
    let space = match colour_space {
        "srgb" => ColourSpace::Srgb,
        "linear" => ColourSpace::Linear,
        other => {
            return Err(value_error(format!(
                "colour_space must be 'srgb' or 'linear', got {other:?}"
            )));
        }
    };
    let (eight, sixteen, [h, w, c]) = if let Some((v, s)) = samples::<u8>(array) {
        (v, Vec::new(), s)
    } else if let Some((v, s)) = samples::<u16>(array) {
        (Vec::new(), v, s)
    } else {
        return Err(value_error(
            "expected a uint8 or uint16 array of shape (H, W) or (H, W, C)".into(),
        ));
    };
    if h == 0 || w == 0 {
        return Err(value_error(format!("cannot write an empty {h}x{w} image")));
    }
    py.detach(|| {
        let data = if sixteen.is_empty() {
            PngSamples::U8(&eight)
        } else {
            PngSamples::U16(&sixteen)
        };
        let bytes = image_io::encode_png_tagged(data, w as u32, h as u32, c as u32, space)?;
        image_io::write_atomic(&path, &bytes)
    })
    .map_err(|e| write_error(py, e))
}

/// Writes an (H, W) float32 array as a single-channel ("Y") OpenEXR file, atomically.
#[pyfunction]
pub fn write_exr_y(
    py: Python<'_>,
    path: std::path::PathBuf,
    array: PyReadonlyArray2<'_, f32>,
) -> PyResult<()> {
    let s = array.shape();
    let (h, w) = (s[0], s[1]);
    if h == 0 || w == 0 {
        return Err(value_error(format!("cannot write an empty {h}x{w} image")));
    }
    let pixels: Vec<f32> = array.as_array().iter().copied().collect();
    py.detach(|| {
        let bytes = image_io::encode_exr_y(&pixels, w as u32, h as u32)?;
        image_io::write_atomic(&path, &bytes)
    })
    .map_err(|e| write_error(py, e))
}

/// Adds this module's functions to `groovers._native`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(bake_maps, m)?)?;
    m.add_function(wrap_pyfunction!(map_resolution, m)?)?;
    m.add_function(wrap_pyfunction!(write_map_png, m)?)?;
    m.add_function(wrap_pyfunction!(write_exr_y, m)?)?;
    Ok(())
}
