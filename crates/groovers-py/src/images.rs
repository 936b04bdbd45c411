//! PNG and EXR encoding of numpy arrays.

use crate::errors;
use groovers_core::image_io;
use numpy::{PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// Encodes an (H, W, 4) uint8 sRGB image as PNG bytes.
#[pyfunction]
pub fn encode_png<'py>(
    py: Python<'py>,
    rgba: PyReadonlyArray3<'py, u8>,
) -> PyResult<Bound<'py, PyBytes>> {
    let shape = rgba.shape();
    if shape[2] != 4 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "expected an (H, W, 4) uint8 array, got shape {shape:?}"
        )));
    }
    let (h, w) = (shape[0] as u32, shape[1] as u32);
    let pixels: Vec<u8> = rgba.as_array().iter().copied().collect();
    let png = py
        .detach(|| image_io::encode_png_rgba8(&pixels, w, h))
        .map_err(|e| errors::groovers_error(py, e.to_string()))?;
    Ok(PyBytes::new(py, &png))
}

/// Writes an (H, W) uint16 array as a 16-bit grayscale PNG, or an (H, W, 3) one as 16-bit RGB,
/// atomically (Pillow cannot write 16-bit RGB).
#[pyfunction]
pub fn write_png16(
    py: Python<'_>,
    path: std::path::PathBuf,
    array: &Bound<'_, PyAny>,
) -> PyResult<()> {
    let (pixels, h, w, c): (Vec<u16>, usize, usize, usize) =
        if let Ok(a) = array.extract::<PyReadonlyArray2<'_, u16>>() {
            let s = a.shape();
            (a.as_array().iter().copied().collect(), s[0], s[1], 1)
        } else if let Ok(a) = array.extract::<PyReadonlyArray3<'_, u16>>() {
            let s = a.shape();
            (a.as_array().iter().copied().collect(), s[0], s[1], s[2])
        } else {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "expected a uint16 array of shape (H, W) or (H, W, 3)",
            ));
        };
    if c != 1 && c != 3 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "a 16-bit PNG holds 1 (gray) or 3 (RGB) channels, got {c}"
        )));
    }
    if h == 0 || w == 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "cannot write an empty {h}x{w} image"
        )));
    }
    py.detach(|| {
        let bytes = image_io::encode_png16(&pixels, w as u32, h as u32, c as u32)?;
        image_io::write_atomic(&path, &bytes)
    })
    .map_err(|e| match e {
        image_io::ImageError::Io { .. } => pyo3::exceptions::PyOSError::new_err(e.to_string()),
        other => errors::groovers_error(py, other.to_string()),
    })
}

/// Writes an (H, W) or (H, W, C) float32 array (C = 1, 3 or 4) as OpenEXR, atomically.
#[pyfunction]
pub fn write_exr(
    py: Python<'_>,
    path: std::path::PathBuf,
    array: &Bound<'_, PyAny>,
) -> PyResult<()> {
    let (pixels, h, w, c): (Vec<f32>, usize, usize, usize) =
        if let Ok(a) = array.extract::<PyReadonlyArray2<'_, f32>>() {
            let s = a.shape();
            (a.as_array().iter().copied().collect(), s[0], s[1], 1)
        } else if let Ok(a) = array.extract::<PyReadonlyArray3<'_, f32>>() {
            let s = a.shape();
            (a.as_array().iter().copied().collect(), s[0], s[1], s[2])
        } else {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "expected a float32 array of shape (H, W) or (H, W, C)",
            ));
        };
    if ![1, 3, 4].contains(&c) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "an EXR image needs 1, 3 or 4 channels, got {c}"
        )));
    }
    py.detach(|| {
        let bytes = image_io::encode_exr(&pixels, w as u32, h as u32, c as u32)?;
        image_io::write_atomic(&path, &bytes)
    })
    .map_err(|e| match e {
        image_io::ImageError::Io { .. } => pyo3::exceptions::PyOSError::new_err(e.to_string()),
        other => errors::groovers_error(py, other.to_string()),
    })
}
