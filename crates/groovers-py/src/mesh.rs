//! `mesh_triangles` and `tangent_frames`: the core's built-in meshes and MikkTSpace frames
//! (groovers_core::mesh) as numpy arrays, for the Python package (file meshes, tests).

use crate::errors;
use crate::plain::from_py;
use glam::{DVec2, DVec3};
use groovers_core::mesh::{Triangles, builtin_triangles, tangent_frames as core_frames};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Flattens `rows` of N numbers into a (len, N) numpy array.
fn rows<'py, const N: usize>(py: Python<'py>, rows: &[[f64; N]]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Ok(flat.into_pyarray(py).reshape([rows.len(), N])?.into_any())
}

/// "positions", "normals", "uvs" (float64) and "faces" (uint32) as numpy arrays in a dict.
fn triangle_dict<'py>(
    py: Python<'py>,
    positions: &[DVec3],
    normals: &[DVec3],
    uvs: &[DVec2],
    indices: &[[u32; 3]],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let xyz = |v: &[DVec3]| v.iter().map(|p| p.to_array()).collect::<Vec<_>>();
    d.set_item("positions", rows(py, &xyz(positions))?)?;
    d.set_item("normals", rows(py, &xyz(normals))?)?;
    let uv: Vec<[f64; 2]> = uvs.iter().map(|p| p.to_array()).collect();
    d.set_item("uvs", rows(py, &uv)?)?;
    let flat: Vec<u32> = indices.iter().flatten().copied().collect();
    let faces = flat.into_pyarray(py).reshape([indices.len(), 3])?;
    d.set_item("faces", faces)?;
    Ok(d)
}

/// The triangles of a built-in mesh (or a plane), given as a scene's `mesh` value: a dict of
/// "positions" (N, 3), "normals" (N, 3), "uvs" (N, 2, texture space) as float64 and "faces"
/// (M, 3) uint32. A SceneError naming `mesh.…` for an invalid value; a ValueError for a
/// `file` mesh, whose triangles the Python package reads.
#[pyfunction]
pub fn mesh_triangles<'py>(
    py: Python<'py>,
    mesh: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let value = from_py(mesh)?;
    let mesh =
        groovers_core::scene::parse_mesh_value(&value).map_err(|e| errors::from_scene(py, &e))?;
    let t = py
        .detach(|| builtin_triangles(&mesh))
        .ok_or_else(|| PyValueError::new_err("mesh: a file mesh's triangles are in its file"))?;
    triangle_dict(py, &t.positions, &t.normals, &t.uvs, &t.indices)
}

fn vectors<const N: usize>(
    name: &str,
    a: &PyArrayLike2<'_, f64, AllowTypeChange>,
    len: Option<usize>,
) -> PyResult<Vec<[f64; N]>> {
    let shape = a.shape();
    if shape[1] != N || len.is_some_and(|n| n != shape[0]) {
        return Err(PyValueError::new_err(format!(
            "{name}: expected an ({}, {N}) array, got shape {shape:?}",
            len.map_or("N".to_string(), |n| n.to_string())
        )));
    }
    let flat: Vec<f64> = a.as_array().iter().copied().collect();
    if flat.iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!("{name}: not all finite")));
    }
    Ok(flat
        .chunks_exact(N)
        .map(|c| std::array::from_fn(|i| c[i]))
        .collect())
}

/// MikkTSpace tangent frames of an indexed triangle mesh (groovers_core::mesh::tangent_frames):
/// a dict of "positions", "normals", "uvs", "tangents" (N, 4: xyz and the bitangent's sign),
/// "height_scale" (N,: world length of a texture unit of height) and "faces" (M, 3), vertices
/// split where a vertex has more than one frame. ValueError naming the argument for arrays of
/// the wrong shape, non-finite numbers or out-of-range indices.
/// An indexed triangle mesh from numpy arrays: ValueError naming the argument for arrays of
/// the wrong shape, non-finite numbers or out-of-range indices.
pub(crate) fn triangles_from(
    positions: &PyArrayLike2<'_, f64, AllowTypeChange>,
    normals: &PyArrayLike2<'_, f64, AllowTypeChange>,
    uvs: &PyArrayLike2<'_, f64, AllowTypeChange>,
    faces_in: &PyArrayLike2<'_, i64, AllowTypeChange>,
) -> PyResult<Triangles> {
    let p = vectors::<3>("positions", positions, None)?;
    let n = vectors::<3>("normals", normals, Some(p.len()))?;
    let uv = vectors::<2>("uvs", uvs, Some(p.len()))?;
    if faces_in.shape()[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "faces: expected an (M, 3) array, got shape {:?}",
            faces_in.shape()
        )));
    }
    let flat = faces_in
        .as_array()
        .iter()
        .map(|&i| {
            u32::try_from(i)
                .ok()
                .filter(|&i| (i as usize) < p.len())
                .ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "faces: index {i}, but there are {} vertices",
                        p.len()
                    ))
                })
        })
        .collect::<PyResult<Vec<u32>>>()?;
    Ok(Triangles {
        positions: p.into_iter().map(DVec3::from).collect(),
        normals: n
            .into_iter()
            .map(|v| DVec3::from(v).normalize_or_zero())
            .collect(),
        uvs: uv.into_iter().map(DVec2::from).collect(),
        indices: flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
    })
}

/// MikkTSpace tangent frames of an indexed triangle mesh (groovers_core::mesh::tangent_frames):
/// a dict of "positions", "normals", "uvs", "tangents" (N, 4: xyz and the bitangent's sign),
/// "height_scale" (N,: world length of a texture unit of height) and "faces" (M, 3), vertices
/// split where a vertex has more than one frame. ValueError naming the argument for arrays of
/// the wrong shape, non-finite numbers or out-of-range indices.
#[pyfunction]
pub fn tangent_frames<'py>(
    py: Python<'py>,
    positions: PyArrayLike2<'py, f64, AllowTypeChange>,
    normals: PyArrayLike2<'py, f64, AllowTypeChange>,
    uvs: PyArrayLike2<'py, f64, AllowTypeChange>,
    faces_in: PyArrayLike2<'py, i64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyDict>> {
    let mesh = triangles_from(&positions, &normals, &uvs, &faces_in)?;
    let f = py.detach(|| core_frames(&mesh));
    let d = triangle_dict(py, &f.positions, &f.normals, &f.uvs, &f.indices)?;
    d.set_item("tangents", rows(py, &f.tangents)?)?;
    d.set_item("height_scale", f.height_scale.into_pyarray(py))?;
    Ok(d)
}
