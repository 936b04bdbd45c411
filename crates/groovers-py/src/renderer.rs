//! `Renderer`: a GPU device with its pipeline and the surfaces uploaded to it.

use crate::errors;
use crate::mesh::triangles_from;
use crate::plain;
use crate::scene::Scene;
use crate::surface::BakedSurface;
use groovers_core::mesh::{Triangles, builtin_triangles, tangent_frames};
use groovers_core::scene::{Antialias, Mesh, View};
use groovers_gpu::{Aovs, Backend, FrameImages, FrameRequest, GpuContext, GpuSurface};
use numpy::{AllowTypeChange, PyArrayLike2};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// A file mesh's triangles as the Python package reads them: positions (N, 3), normals (N, 3),
/// texture-space UVs (N, 2) and faces (M, 3).
type MeshArrays<'py> = (
    PyArrayLike2<'py, f64, AllowTypeChange>,
    PyArrayLike2<'py, f64, AllowTypeChange>,
    PyArrayLike2<'py, f64, AllowTypeChange>,
    PyArrayLike2<'py, i64, AllowTypeChange>,
);

/// How many uploaded surfaces a renderer keeps (least recently used go first).
const SURFACE_CACHE: usize = 16;

/// A GPU device for one backend. Surfaces are uploaded on first use and then reused.
#[pyclass(frozen, module = "groovers._native")]
pub struct Renderer {
    /// The device (shared with the bench build's baselines, which render on the same one).
    pub(crate) ctx: Arc<GpuContext>,
    surfaces: Mutex<SurfaceCache>,
}

#[derive(Default)]
struct SurfaceCache {
    by_id: HashMap<u64, (Arc<GpuSurface>, u64)>,
    clock: u64,
    uploads: u64,
}

const AOV_NAMES: [&str; 5] = ["color", "position", "normal", "material", "depth"];

pub(crate) fn parse_aovs(names: &[String]) -> PyResult<Aovs> {
    let mut a = Aovs::default();
    for n in names {
        match n.as_str() {
            "color" => a.color = true,
            "position" => a.position = true,
            "normal" => a.normal = true,
            "material" => a.material = true,
            "depth" => a.depth = true,
            other => {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "unknown AOV {other:?}; expected some of {AOV_NAMES:?}"
                )));
            }
        }
    }
    Ok(a)
}

impl Renderer {
    /// The upload of `surface` to this renderer's device, uploading it on first use.
    ///
    /// The cache's lock is only ever held for a few lines of bookkeeping, never across
    /// `detach` (which hands the GIL back): a thread holding the GIL may block on this lock,
    /// so a holder that waited for the GIL in turn would deadlock with it (issue 14: four
    /// threads rendering cold surfaces hung). Two threads may thus upload one surface at the
    /// same time; the first upload to finish is kept and the other dropped.
    fn gpu_surface(
        &self,
        py: Python<'_>,
        id: u64,
        baked: &Arc<groovers_core::BakedSurface>,
        triangles: impl FnOnce() -> PyResult<Option<(Triangles, Option<(f64, f64)>)>>,
    ) -> PyResult<Arc<GpuSurface>> {
        let poisoned = |py| errors::groovers_error(py, "renderer state poisoned");
        {
            let mut cache = self.surfaces.lock().map_err(|_| poisoned(py))?;
            cache.clock += 1;
            let now = cache.clock;
            if let Some((s, used)) = cache.by_id.get_mut(&id) {
                *used = now;
                return Ok(s.clone());
            }
        }
        let ctx = self.ctx.clone();
        let baked = baked.clone();
        let triangles = triangles()?;
        let uploaded = py
            .detach(|| match &triangles {
                None => GpuSurface::upload(&ctx, &baked),
                Some((t, wrap)) => {
                    GpuSurface::upload_on_mesh(&ctx, &baked, &tangent_frames(t), *wrap)
                }
            })
            .map_err(|e| errors::from_gpu(py, &e))?;
        let mut cache = self.surfaces.lock().map_err(|_| poisoned(py))?;
        cache.clock += 1;
        let now = cache.clock;
        if let Some((s, used)) = cache.by_id.get_mut(&id) {
            // Another thread's upload finished first.
            *used = now;
            return Ok(s.clone());
        }
        let uploaded = Arc::new(uploaded);
        if cache.by_id.len() >= SURFACE_CACHE
            && let Some(oldest) = cache
                .by_id
                .iter()
                .min_by_key(|(_, (_, used))| *used)
                .map(|(k, _)| *k)
        {
            cache.by_id.remove(&oldest);
        }
        cache.by_id.insert(id, (uploaded.clone(), now));
        cache.uploads += 1;
        Ok(uploaded)
    }
}

impl Renderer {
    /// The upload of `scene`'s surface on its mesh, baked and uploaded on first use (a file
    /// mesh's `triangles` are read then). A SceneError for antialiasing on a mesh other than
    /// the plane (`view` is the frame's, with any override), which renders point-sampled only.
    fn scene_surface(
        &self,
        py: Python<'_>,
        scene: &Scene,
        view: &View,
        triangles: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Arc<GpuSurface>> {
        let surface = scene.native_surface();
        let mesh = surface.mesh();
        let plane = matches!(mesh, Mesh::Plane { .. });
        if !plane && view.render.antialias != Antialias::None {
            return Err(errors::scene_error(
                py,
                "render.antialias: only \"none\" renders on meshes other than the plane in this \
                 version (antialiasing is written for the plane)",
            ));
        }
        let baked = surface.bake(py)?;
        self.gpu_surface(py, surface.key(), &baked, || {
            if plane {
                return Ok(None);
            }
            match (builtin_triangles(mesh), &triangles) {
                (Some(t), _) => Ok(Some((t, mesh.uv_wrap()))),
                (None, Some(arrays)) => {
                    // Taken apart only here, on the surface's first upload: a re-render
                    // converts nothing.
                    let (p, n, uv, f): MeshArrays<'_> = arrays.extract()?;
                    Ok(Some((triangles_from(&p, &n, &uv, &f)?, None)))
                }
                (None, None) => Err(errors::scene_error(
                    py,
                    "mesh: a file mesh renders with its triangles (the Python package reads them)",
                )),
            }
        })
    }

    /// Renders `count` colour-only frames of an uploaded surface with `view` (the GIL released)
    /// without readback and returns each one's GPU seconds.
    fn time(
        &self,
        py: Python<'_>,
        gpu_surface: &GpuSurface,
        view: &View,
        width: u32,
        height: u32,
        count: usize,
    ) -> PyResult<Vec<f64>> {
        let ctx = self.ctx.clone();
        let aovs = Aovs {
            color: true,
            ..Default::default()
        };
        let request = FrameRequest {
            view,
            width,
            height,
            aovs,
        };
        py.detach(|| ctx.time_frames(gpu_surface, &request, count))
            .map_err(|e| errors::from_gpu(py, &e))
    }

    /// Renders one frame of an uploaded surface with `view` (the GIL released) and returns
    /// its AOVs as a dict of numpy arrays, plus "gpu_seconds".
    fn frame<'py>(
        &self,
        py: Python<'py>,
        gpu_surface: &GpuSurface,
        view: &View,
        width: u32,
        height: u32,
        aovs: Aovs,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ctx = self.ctx.clone();
        let request = FrameRequest {
            view,
            width,
            height,
            aovs,
        };
        let images = py
            .detach(|| ctx.render(gpu_surface, &request))
            .map_err(|e| errors::from_gpu(py, &e))?;
        images_to_dict(py, images)
    }
}

#[pymethods]
impl Renderer {
    /// Opens a GPU adapter for `backend` ("auto", "vulkan", "metal", "dx12" or "gl").
    #[new]
    #[pyo3(signature = (backend = "auto"))]
    fn new(py: Python<'_>, backend: &str) -> PyResult<Self> {
        let b = Backend::from_name(backend).ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "unknown backend {backend:?}; expected \"auto\", \"vulkan\", \"metal\", \"dx12\" or \"gl\""
            ))
        })?;
        let ctx = py
            .detach(|| GpuContext::new(b))
            .map_err(|e| errors::from_gpu(py, &e))?;
        Ok(Self {
            ctx: Arc::new(ctx),
            surfaces: Mutex::new(SurfaceCache::default()),
        })
    }

    /// The adapter: name, backend, driver, device_type, max_texture_side and
    /// max_image_pixels (the most pixels one frame may have on it).
    fn adapter_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let a = self.ctx.adapter();
        let d = PyDict::new(py);
        d.set_item("name", &a.name)?;
        d.set_item("backend", &a.backend)?;
        d.set_item("driver", &a.driver)?;
        d.set_item("device_type", &a.device_type)?;
        d.set_item("max_texture_side", self.ctx.max_texture_side())?;
        d.set_item("max_image_pixels", self.ctx.max_image_pixels())?;
        Ok(d)
    }

    /// Why the GPU device was lost, or None while it works. A lost renderer fails every
    /// render; `groovers.render` then opens a new one.
    #[getter]
    fn lost(&self) -> Option<String> {
        self.ctx.lost()
    }

    /// Destroys the GPU device, as a driver reset would lose it (for tests of recovery).
    fn _lose_device(&self) {
        self.ctx.lose_device();
    }

    /// How many surfaces this renderer has uploaded so far.
    #[getter]
    fn uploads(&self) -> u64 {
        self.surfaces.lock().map(|c| c.uploads).unwrap_or(0)
    }

    /// Renders `surface` with the camera, lights and settings of `view_json` (a scene document
    /// without `mesh` and `surface`) and returns the AOVs asked for as numpy arrays (docs/semantics.md, "Frames and AOVs"),
    /// plus "gpu_seconds". Releases the GIL while rendering.
    fn render<'py>(
        &self,
        py: Python<'py>,
        surface: &BakedSurface,
        view_json: &str,
        width: u32,
        height: u32,
        aovs: Vec<String>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let aov_set = parse_aovs(&aovs)?;
        let view = groovers_core::scene::parse_view_json(view_json)
            .map_err(|e| errors::from_scene(py, &e))?;
        let gpu_surface = self.gpu_surface(py, surface.key(), &surface.baked, || Ok(None))?;
        self.frame(py, &gpu_surface, &view, width, height, aov_set)
    }

    /// Renders `scene` (a native `Scene`: its surface, baked on first use, and its view) and
    /// returns the AOVs asked for as numpy arrays (docs/semantics.md, "Frames and AOVs"),
    /// plus "gpu_seconds". The surface is uploaded once per renderer, by its id. Releases
    /// the GIL while baking and rendering. `antialias`, when given, replaces the scene's
    /// `render.antialias` (as the file gives it: "none", "auto" or n; a SceneError naming
    /// `antialias` otherwise). A file mesh's `triangles` (positions, normals, texture-space UVs,
    /// faces) come from the Python package, which reads the file; they are read when the
    /// surface is first uploaded.
    #[pyo3(signature = (scene, width, height, aovs, antialias=None, triangles=None))]
    #[allow(clippy::too_many_arguments)] // the Python method's arguments, as the stub lists them
    fn render_scene<'py>(
        &self,
        py: Python<'py>,
        scene: &Scene,
        width: u32,
        height: u32,
        aovs: Vec<String>,
        antialias: Option<Bound<'py, PyAny>>,
        triangles: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let aov_set = parse_aovs(&aovs)?;
        let mut view = scene.view.clone();
        if let Some(value) = antialias {
            Arc::make_mut(&mut view).render.antialias = antialias_mode(py, &value, "antialias")?;
        }
        let gpu_surface = self.scene_surface(py, scene, &view, triangles)?;
        self.frame(py, &gpu_surface, &view, width, height, aov_set)
    }

    /// Renders `count` frames of `scene` (a native `Scene`, on its mesh; `triangles` as for
    /// `render_scene`) at `width` x `height` without readback and returns each one's GPU
    /// seconds (the benches).
    #[pyo3(signature = (scene, width, height, count, triangles=None))]
    fn time_scene_frames(
        &self,
        py: Python<'_>,
        scene: &Scene,
        width: u32,
        height: u32,
        count: usize,
        triangles: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Vec<f64>> {
        let view = scene.view.clone();
        let gpu_surface = self.scene_surface(py, scene, &view, triangles)?;
        self.time(py, &gpu_surface, &view, width, height, count)
    }

    /// Renders `count` frames without readback and returns each one's GPU seconds (benches).
    fn time_frames(
        &self,
        py: Python<'_>,
        surface: &BakedSurface,
        view_json: &str,
        width: u32,
        height: u32,
        count: usize,
    ) -> PyResult<Vec<f64>> {
        let view = groovers_core::scene::parse_view_json(view_json)
            .map_err(|e| errors::from_scene(py, &e))?;
        let gpu_surface = self.gpu_surface(py, surface.key(), &surface.baked, || Ok(None))?;
        self.time(py, &gpu_surface, &view, width, height, count)
    }
}

/// `value` as an antialiasing mode, as the scene file's `render.antialias` takes it ("none" or
/// n), or a SceneError naming `field`.
pub(crate) fn antialias_mode(
    py: Python<'_>,
    value: &Bound<'_, PyAny>,
    field: &str,
) -> PyResult<Antialias> {
    groovers_core::scene::parse_antialias_value(&plain::from_py(value)?, field)
        .map_err(|e| errors::from_scene(py, &e))
}

pub(crate) fn images_to_dict(py: Python<'_>, f: FrameImages) -> PyResult<Bound<'_, PyDict>> {
    let (h, w) = (f.height as usize, f.width as usize);
    let d = PyDict::new(py);
    if let Some(c) = f.color {
        d.set_item("color", c.into_pyarray(py).reshape([h, w, 4])?)?;
    }
    if let Some(p) = f.position {
        d.set_item("position", p.into_pyarray(py).reshape([h, w, 4])?)?;
    }
    if let Some(n) = f.normal {
        d.set_item("normal", n.into_pyarray(py).reshape([h, w, 4])?)?;
    }
    if let Some(m) = f.material {
        d.set_item("material", m.into_pyarray(py).reshape([h, w])?)?;
    }
    if let Some(z) = f.depth {
        d.set_item("depth", z.into_pyarray(py).reshape([h, w])?)?;
    }
    d.set_item("gpu_seconds", f.gpu_seconds)?;
    Ok(d)
}
