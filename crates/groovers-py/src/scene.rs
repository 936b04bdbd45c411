//! The native scene: `Scene` (a validated view and a `Surface`) and `Surface` (a validated
//! mesh and surface that owns its bake), which `groovers.Scene` and `groovers.Surface` hold.
//!
//! A scene is validated once, when it is made: its surface (with its mesh) once per `Surface`
//! object, its view (camera, lights, ambient, background, render settings) once per `Scene`.
//! A camera-only change makes a new `Scene` around the same `Surface`, so nothing about the
//! paths is checked, hashed or baked again; the bake is made on first use and kept by the
//! surface, and each renderer keeps its upload by the surface's id.

use crate::errors;
use crate::parts::{self, Material, Part, Path, Plain, Profile};
use crate::plain::{from_py, strict_json, to_py};
use crate::surface::{BakedSurface, next_id};
use groovers_core::scene::{Mesh, PathSource, Surface as CoreSurface, View};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;
use serde_json::Value;
use std::sync::{Arc, Mutex, OnceLock};

/// A validated mesh and surface, baked on first use (the bake is kept).
#[pyclass(frozen, module = "groovers._native")]
pub struct Surface {
    mesh: Mesh,
    surface: Arc<CoreSurface>,
    sources: Vec<PathSource>,
    id: u64,
    /// Held (with the GIL released) while baking, so that threads wanting the same bake wait
    /// for it instead of baking it twice.
    bake_lock: Mutex<()>,
    baked: OnceLock<Arc<groovers_core::BakedSurface>>,
    /// The bake as the Python object handed out, made once so that it is always the same one.
    baked_py: PyOnceLock<Py<BakedSurface>>,
}

impl Surface {
    fn new(mesh: Mesh, surface: CoreSurface, sources: Vec<PathSource>) -> Self {
        Self {
            mesh,
            surface: Arc::new(surface),
            sources,
            id: next_id(),
            bake_lock: Mutex::new(()),
            baked: OnceLock::new(),
            baked_py: PyOnceLock::new(),
        }
    }

    /// The bake, made now if it was not yet (the GIL released meanwhile).
    pub(crate) fn bake(&self, py: Python<'_>) -> PyResult<Arc<groovers_core::BakedSurface>> {
        if let Some(b) = self.baked.get() {
            return Ok(b.clone());
        }
        // Both the wait for the lock and the bake run without the GIL: a thread that held the
        // GIL while waiting would block the baker when it takes the GIL back (issue 14).
        let result = py.detach(|| {
            let _guard = self
                .bake_lock
                .lock()
                .map_err(|_| "bake state poisoned".to_string())?;
            if let Some(b) = self.baked.get() {
                return Ok(b.clone());
            }
            let b = groovers_core::BakedSurface::bake(&self.surface, &self.mesh)
                .map_err(|e| e.to_string())?;
            let b = Arc::new(b);
            let _ = self.baked.set(b.clone());
            Ok(b)
        });
        result.map_err(|e: String| errors::groovers_error(py, e))
    }

    /// The mesh the surface was validated with.
    pub(crate) fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The unique id of this surface (its renderer uploads are kept by it).
    pub(crate) fn key(&self) -> u64 {
        self.id
    }
}

#[pymethods]
impl Surface {
    /// Validates `doc`, plain data (dicts, lists, strings, numbers, bools, None) holding a
    /// scene's "mesh" and "surface", limits included; errors name the scene's field paths.
    #[new]
    fn py_new(py: Python<'_>, doc: &Bound<'_, PyAny>) -> PyResult<Self> {
        let value = from_py(doc)?;
        let (mesh, surface, sources) = py
            .detach(|| groovers_core::parse_surface_value(&value))
            .map_err(|e| errors::from_scene(py, &e))?;
        Ok(Self::new(mesh, surface, sources))
    }

    /// Validates a surface made of parts on `mesh` (plain data): the document the parts
    /// write (`groovers.Surface.to_dict`'s) is checked as `Surface(doc)` checks it. A
    /// `TypeError` where a part holds what is not plain data (a NaN, say), for the caller to
    /// name the field by walking the document in Python.
    #[staticmethod]
    fn from_parts(
        py: Python<'_>,
        mesh: &Bound<'_, PyAny>,
        base_material: &str,
        materials: Vec<(String, Bound<'_, Material>)>,
        profiles: Vec<(String, Bound<'_, Profile>)>,
        paths: Vec<Bound<'_, Path>>,
        grid: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let named = |parts: Vec<(String, Plain)>| -> PyResult<Value> {
            let mut map = serde_json::Map::new();
            for (name, part) in parts {
                map.insert(name, part.into_value(py)?);
            }
            Ok(Value::Object(map))
        };
        let materials = named(
            materials
                .into_iter()
                .map(|(k, m)| (k, m.get().plain(py)))
                .collect(),
        )?;
        let profiles = named(
            profiles
                .into_iter()
                .map(|(k, p)| (k, p.get().plain(py)))
                .collect(),
        )?;
        let paths = paths
            .iter()
            .map(|p| p.get().plain_on(py, Some(base_material)).into_value(py))
            .collect::<PyResult<Vec<Value>>>()?;
        // Built by moving the parts in (`json!` would copy them: a surface's paths are many).
        let mut surface = serde_json::Map::with_capacity(5);
        surface.insert("base_material".into(), base_material.into());
        surface.insert("materials".into(), materials);
        surface.insert("profiles".into(), profiles);
        surface.insert("paths".into(), Value::Array(paths));
        surface.insert("grid".into(), from_py(grid)?);
        let mut doc = serde_json::Map::with_capacity(2);
        doc.insert("mesh".into(), from_py(mesh)?);
        doc.insert("surface".into(), Value::Object(surface));
        let doc = Value::Object(doc);
        let (mesh, surface, sources) = py
            .detach(|| groovers_core::parse_surface_value(&doc))
            .map_err(|e| errors::from_scene(py, &e))?;
        Ok(Self::new(mesh, surface, sources))
    }

    /// Unique per surface: equal ids mean the same validated surface and the same bake.
    #[getter]
    fn id(&self) -> u64 {
        self.id
    }

    /// How many paths the surface has.
    #[getter]
    fn path_count(&self) -> usize {
        self.surface.paths.len()
    }

    /// The canonical {"mesh": ..., "surface": ...} (defaults written out); with
    /// `paths=False`, the surface without its "paths".
    #[pyo3(signature = (paths = true))]
    fn to_dict<'py>(&self, py: Python<'py>, paths: bool) -> PyResult<Bound<'py, PyDict>> {
        let (mesh, mut surface) = if paths {
            groovers_core::scene::surface_to_json(&self.mesh, &self.surface, &self.sources)
        } else {
            // Without the paths, which may be many (this is for the surface's head only).
            let s = &self.surface;
            let head = CoreSurface {
                base_material: s.base_material,
                materials: s.materials.clone(),
                profiles: s.profiles.clone(),
                paths: Vec::new(),
                grid: s.grid,
            };
            groovers_core::scene::surface_to_json(&self.mesh, &head, &[])
        };
        if !paths && let Value::Object(m) = &mut surface {
            m.shift_remove("paths");
        }
        let d = PyDict::new(py);
        d.set_item("mesh", to_py(py, &mesh)?)?;
        d.set_item("surface", to_py(py, &surface)?)?;
        Ok(d)
    }

    /// The canonical paths as native parts (valid: nothing is checked again).
    fn path_parts(&self, py: Python<'_>) -> PyResult<Vec<Py<Path>>> {
        let (_, surface) =
            groovers_core::scene::surface_to_json(&self.mesh, &self.surface, &self.sources);
        let empty = Vec::new();
        let paths = surface["paths"].as_array().unwrap_or(&empty);
        paths
            .iter()
            .map(|p| Py::new(py, Path::from_canonical(p)))
            .collect()
    }

    /// The bake of this surface, made on first use and then always the same object.
    fn baked(&self, py: Python<'_>) -> PyResult<Py<BakedSurface>> {
        self.baked_py
            .get_or_try_init(py, || {
                let baked = self.bake(py)?;
                Py::new(
                    py,
                    BakedSurface::from_parts(baked, self.surface.clone(), self.id),
                )
            })
            .map(|b| b.clone_ref(py))
    }
}

/// A validated scene: its view and its `Surface`.
#[pyclass(frozen, module = "groovers._native")]
pub struct Scene {
    pub(crate) view: Arc<View>,
    surface: Py<Surface>,
}

impl Scene {
    /// The scene's surface.
    pub(crate) fn native_surface(&self) -> &Surface {
        self.surface.get()
    }

    /// The scene's surface, where it lies on a plane: `work` ("export") is written for the
    /// plane only (the exported shader draws the plane's proxy), so it refuses other meshes
    /// with a SceneError naming `mesh.type` rather than draw a plane where the scene asks for
    /// a sphere.
    pub(crate) fn plane_surface(&self, py: Python<'_>, work: &str) -> PyResult<&Surface> {
        let surface = self.native_surface();
        if !matches!(surface.mesh(), groovers_core::scene::Mesh::Plane { .. }) {
            return Err(errors::scene_error(
                py,
                format!(
                    "mesh.type: only plane meshes {work} in this version (the exported shader \
                     draws a plane; render draws every mesh)"
                ),
            ));
        }
        Ok(surface)
    }

    fn from_core(py: Python<'_>, scene: groovers_core::Scene) -> PyResult<Self> {
        let view = scene.view();
        let surface = Py::new(
            py,
            Surface::new(scene.mesh, scene.surface, scene.path_sources),
        )?;
        Ok(Self {
            view: Arc::new(view),
            surface,
        })
    }
}

#[pymethods]
impl Scene {
    /// Validates `view`, plain data holding a scene's "camera" and optionally "lights",
    /// "ambient", "background" and "render" (no version: this is scene v1), and makes the
    /// scene of it and `surface`. Errors name the scene's field paths.
    #[new]
    fn py_new(py: Python<'_>, surface: Py<Surface>, view: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mut value = from_py(view)?;
        if let Value::Object(m) = &mut value {
            m.insert(
                "groovers_scene".into(),
                groovers_core::scene::SCENE_VERSION.into(),
            );
        }
        let view = groovers_core::scene::parse_view_value(&value)
            .map_err(|e| errors::from_scene(py, &e))?;
        Ok(Self {
            view: Arc::new(view),
            surface,
        })
    }

    /// Validates the view made of parts (`camera` a native Camera, `lights` native lights;
    /// `ambient`, `background` and `render` plain data) and makes the scene of it and
    /// `surface`, as `Scene(surface, view)` does. A `TypeError` where a part holds what is not
    /// plain data, for the caller to name the field.
    #[staticmethod]
    fn from_parts(
        py: Python<'_>,
        surface: Py<Surface>,
        camera: &Bound<'_, parts::Camera>,
        lights: Vec<Bound<'_, PyAny>>,
        ambient: &Bound<'_, PyAny>,
        background: &Bound<'_, PyAny>,
        render: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let value = view_value(py, camera, &lights, ambient, background, Some(render))?;
        let view = groovers_core::scene::parse_view_value(&value)
            .map_err(|e| errors::from_scene(py, &e))?;
        Ok(Self {
            view: Arc::new(view),
            surface,
        })
    }

    /// Checks that the view's parts hold plain data only (a `TypeError` where not), as
    /// `from_parts` would find them, but nothing else: for a caller that must report the
    /// view's plain-data errors before its surface's.
    #[staticmethod]
    fn check_plain_view(
        py: Python<'_>,
        camera: &Bound<'_, parts::Camera>,
        lights: Vec<Bound<'_, PyAny>>,
        ambient: &Bound<'_, PyAny>,
        background: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        view_value(py, camera, &lights, ambient, background, None).map(|_| ())
    }

    /// Validates a whole scene document given as plain data (as `Scene.from_dict` makes it).
    #[staticmethod]
    fn from_plain(py: Python<'_>, doc: &Bound<'_, PyAny>) -> PyResult<Self> {
        let value = from_py(doc)?;
        let scene = py
            .detach(|| groovers_core::parse_scene_value(&value))
            .map_err(|e| errors::from_scene(py, &e))?;
        Self::from_core(py, scene)
    }

    /// Validates scene JSON text, or returns None where the text is not plain JSON data as
    /// the Python reader would take it (a syntax error, a duplicate key, a non-finite or
    /// out-of-range number, a lone surrogate, nesting deeper than `max_depth`, a document
    /// that is not an object): the Python reader then reports that in its own words.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str, max_depth: usize) -> PyResult<Option<Self>> {
        let parsed = py.detach(|| {
            let value = strict_json(text, max_depth)?;
            Some(groovers_core::parse_scene_value(&value))
        });
        match parsed {
            None => Ok(None),
            Some(Ok(scene)) => Self::from_core(py, scene).map(Some),
            Some(Err(e)) => Err(errors::from_scene(py, &e)),
        }
    }

    /// The surface.
    #[getter]
    fn surface(&self, py: Python<'_>) -> Py<Surface> {
        self.surface.clone_ref(py)
    }

    /// The canonical view: "camera", "lights", "ambient", "background" and "render", every
    /// default written out and directions normalised.
    fn view_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut doc = groovers_core::scene::view_to_json(&self.view);
        doc.shift_remove("groovers_scene");
        to_py(py, &Value::Object(doc))
    }
}

/// The view document of parts, as `Scene(surface, view)` reads it (the version added), or a
/// `TypeError` where something is not plain data.
fn view_value(
    py: Python<'_>,
    camera: &Bound<'_, parts::Camera>,
    lights: &[Bound<'_, PyAny>],
    ambient: &Bound<'_, PyAny>,
    background: &Bound<'_, PyAny>,
    render: Option<&Bound<'_, PyAny>>,
) -> PyResult<Value> {
    let lights = lights
        .iter()
        .map(|l| parts::light_plain(l)?.into_value(py))
        .collect::<PyResult<Vec<Value>>>()?;
    let mut doc = serde_json::Map::new();
    doc.insert(
        "groovers_scene".into(),
        groovers_core::scene::SCENE_VERSION.into(),
    );
    doc.insert("camera".into(), camera.get().plain(py).into_value(py)?);
    doc.insert("lights".into(), Value::Array(lights));
    doc.insert("ambient".into(), from_py(ambient)?);
    doc.insert("background".into(), from_py(background)?);
    if let Some(render) = render {
        doc.insert("render".into(), from_py(render)?);
    }
    Ok(Value::Object(doc))
}
