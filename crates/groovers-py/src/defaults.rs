//! `defaults()`: the scene v1 defaults of `groovers_core::scene::defaults` as a Python dict,
//! so that the Python builders use the core's values instead of restating them.

use groovers_core::scene::defaults as d;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyTuple};

/// The defaults of scene file v1 by object ("camera", "light", "material", "scene", "plane",
/// "box", "sphere", "cylinder", "file", "path", "surface", "render") and field; vectors as
/// tuples.
#[pyfunction]
pub fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let float = |x: f64| x.into_pyobject(py).map(|v| v.into_any());
    let int = |x: u32| x.into_pyobject(py).map(|v| v.into_any());
    let text = |x: &str| x.into_pyobject(py).map(|v| v.into_any());
    let boolean = |x: bool| PyBool::new(py, x).to_owned().into_any();
    let tuple = |xs: &[f64]| PyTuple::new(py, xs).map(|v| v.into_any());
    let out = PyDict::new(py);
    let table = |name: &str, items: Vec<(&str, Bound<'_, PyAny>)>| -> PyResult<()> {
        let t = PyDict::new(py);
        for (k, v) in items {
            t.set_item(k, v)?;
        }
        out.set_item(name, t)
    };
    table(
        "camera",
        vec![
            ("up", tuple(&d::CAMERA_UP)?),
            ("projection", text(d::CAMERA_PROJECTION)?),
            ("fov_y_deg", float(d::CAMERA_FOV_Y_DEG)?),
        ],
    )?;
    table(
        "light",
        vec![
            ("color", tuple(&d::LIGHT_COLOR)?),
            ("intensity", float(d::LIGHT_INTENSITY)?),
        ],
    )?;
    table(
        "material",
        vec![
            ("specular", tuple(&d::MATERIAL_SPECULAR)?),
            ("shininess", float(d::MATERIAL_SHININESS)?),
        ],
    )?;
    table(
        "scene",
        vec![
            ("ambient", tuple(&d::AMBIENT)?),
            ("background", tuple(&d::BACKGROUND)?),
        ],
    )?;
    table("plane", vec![("size", tuple(&d::PLANE_SIZE)?)])?;
    let ints = |xs: &[u32]| PyTuple::new(py, xs).map(|v| v.into_any());
    table("box", vec![("size", tuple(&d::BOX_SIZE)?)])?;
    table(
        "sphere",
        vec![
            ("radius", float(d::RADIUS)?),
            ("segments", ints(&d::SPHERE_SEGMENTS)?),
        ],
    )?;
    table(
        "cylinder",
        vec![
            ("radius", float(d::RADIUS)?),
            ("height", float(d::CYLINDER_HEIGHT)?),
            ("segments", ints(&d::CYLINDER_SEGMENTS)?),
        ],
    )?;
    table("file", vec![("uv_scale", tuple(&d::FILE_UV_SCALE)?)])?;
    table(
        "path",
        vec![
            ("closed", boolean(d::PATH_CLOSED)),
            ("cap", text(d::PATH_CAP)?),
        ],
    )?;
    table("surface", vec![("grid", text(d::SURFACE_GRID)?)])?;
    table(
        "render",
        vec![
            ("width", int(d::RENDER.width)?),
            ("height", int(d::RENDER.height)?),
            ("shadows", boolean(d::RENDER.shadows)),
            ("antialias", text(d::ANTIALIAS)?),
        ],
    )?;
    Ok(out)
}
