//! `groovers._native._baselines`, only in the bench build (cargo feature `baselines`): the
//! comparison baselines of docs/baselines.md. `ReliefSurface`, `MeshSurface` and
//! `TexturedPlane` take numpy maps and are uploaded to a renderer's device on first use;
//! `BaselineRenderer` renders them on a `Renderer`'s device, with the same view, AOVs and
//! results as `Renderer.render` and `Renderer.time_frames`.

use crate::errors;
use crate::renderer::{Renderer, images_to_dict, parse_aovs};
use crate::surface::BakedSurface;
use glam::{DVec2, DVec3};
use groovers_baselines::mesh::SHADOW_MAP_LAYER_BYTES;
use groovers_baselines::{MapsRef, ReliefSteps};
use groovers_core::scene::Material;
use groovers_gpu::{Aovs, FrameRequest, GpuContext, GpuError};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArrayLike2, PyArrayLike3, PyArrayMethods, PyReadonlyArray3,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Arc, Mutex, Weak};

/// A GPU error as a Python exception: bad input is a ValueError, the rest as `Renderer.render`.
fn gpu_error(py: Python<'_>, e: &GpuError) -> PyErr {
    match e {
        GpuError::InvalidInput(m) => PyValueError::new_err(m.clone()),
        other => errors::from_gpu(py, other),
    }
}

/// The maps, copied out of numpy.
struct MapsData {
    width: u32,
    height: u32,
    heights: Vec<f32>,
    normals: Vec<[f32; 3]>,
    materials: Vec<i32>,
}

impl MapsData {
    fn new(
        height: PyArrayLike2<'_, f32, AllowTypeChange>,
        normal: PyArrayLike3<'_, f32, AllowTypeChange>,
        material: PyArrayLike2<'_, i32, AllowTypeChange>,
    ) -> PyResult<Self> {
        let shape = height.shape().to_vec();
        let (h, w) = (shape[0], shape[1]);
        if normal.shape() != [h, w, 3] {
            return Err(PyValueError::new_err(format!(
                "normal: expected shape ({h}, {w}, 3) to match height, got {:?}",
                normal.shape()
            )));
        }
        if material.shape() != [h, w] {
            return Err(PyValueError::new_err(format!(
                "material: expected shape ({h}, {w}) to match height, got {:?}",
                material.shape()
            )));
        }
        let too_big =
            |n: usize| u32::try_from(n).map_err(|_| PyValueError::new_err("maps too large"));
        let flat: Vec<f32> = normal.as_array().iter().copied().collect();
        Ok(Self {
            width: too_big(w)?,
            height: too_big(h)?,
            heights: height.as_array().iter().copied().collect(),
            normals: flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            materials: material.as_array().iter().copied().collect(),
        })
    }

    fn view(&self) -> MapsRef<'_> {
        MapsRef {
            width: self.width,
            height: self.height,
            heights: &self.heights,
            normals: &self.normals,
            materials: &self.materials,
        }
    }
}

/// The material table and the base material: a BakedSurface's, an (M, 7) array of rows
/// [diffuse r, g, b, specular r, g, b, shininess] and material 0, or (None) a neutral grey
/// for every index up to `highest` (the highest the map or mesh uses) and material 0.
fn materials_of(obj: Option<&Bound<'_, PyAny>>, highest: i32) -> PyResult<(Vec<Material>, u32)> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        let count = highest.max(0) as usize + 1;
        let grey = Material {
            diffuse: DVec3::splat(0.5),
            specular: DVec3::ZERO,
            shininess: 1.0,
        };
        return Ok((vec![grey; count], 0));
    };
    if let Ok(baked) = obj.cast::<BakedSurface>() {
        let surface = &baked.get().surface;
        let table = surface.materials.iter().map(|(_, m)| m.clone()).collect();
        return Ok((table, surface.base_material as u32));
    }
    let table: PyArrayLike2<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        PyValueError::new_err(
            "materials: expected a BakedSurface or an (M, 7) array of [diffuse rgb, specular \
             rgb, shininess] rows",
        )
    })?;
    if table.shape()[1] != 7 {
        return Err(PyValueError::new_err(format!(
            "materials: expected an (M, 7) array, got shape {:?}",
            table.shape()
        )));
    }
    let rows = table
        .as_array()
        .rows()
        .into_iter()
        .map(|r| Material {
            diffuse: DVec3::new(r[0], r[1], r[2]),
            specular: DVec3::new(r[3], r[4], r[5]),
            shininess: r[6],
        })
        .collect();
    Ok((rows, 0))
}

/// A surface's upload to one renderer's device: the last renderer's is kept.
struct Upload<T> {
    slot: Mutex<Option<(Weak<GpuContext>, Arc<T>)>>,
}

impl<T> Default for Upload<T> {
    fn default() -> Self {
        Self {
            slot: Mutex::new(None),
        }
    }
}

impl<T> Upload<T> {
    fn get(
        &self,
        ctx: &Arc<GpuContext>,
        make: impl FnOnce() -> Result<T, GpuError>,
    ) -> Result<Arc<T>, GpuError> {
        let mut slot = self
            .slot
            .lock()
            .map_err(|_| GpuError::Wgpu("a previous upload failed mid-way".into()))?;
        if let Some((owner, uploaded)) = slot.as_ref()
            && std::ptr::eq(owner.as_ptr(), Arc::as_ptr(ctx))
            && owner.strong_count() > 0
        {
            return Ok(uploaded.clone());
        }
        let uploaded = Arc::new(make()?);
        *slot = Some((Arc::downgrade(ctx), uploaded.clone()));
        Ok(uploaded)
    }

    fn current(&self) -> Option<Arc<T>> {
        self.slot.lock().ok()?.as_ref().map(|(_, u)| u.clone())
    }
}

fn size_of(size: (f64, f64)) -> DVec2 {
    DVec2::new(size.0, size.1)
}

/// A surface's height, normal and material maps, for relief mapping.
#[pyclass(frozen, module = "groovers._native._baselines")]
pub struct ReliefSurface {
    maps: MapsData,
    materials: Vec<Material>,
    size: DVec2,
    h_range: (f64, f64),
    upload: Upload<groovers_baselines::ReliefSurface>,
}

#[pymethods]
impl ReliefSurface {
    /// Maps as `groovers.bake_maps` returns them: `height` (H, W), `normal` (H, W, 3),
    /// `material` (H, W), row 0 at the top (v = sy); `size` the plane's (sx, sy); `h_range`
    /// the slab (h_min, h_max) the march spans (default: the height map's range).
    #[new]
    #[pyo3(signature = (height, normal, material, size, h_range = None, *, materials = None))]
    fn new(
        height: PyArrayLike2<'_, f32, AllowTypeChange>,
        normal: PyArrayLike3<'_, f32, AllowTypeChange>,
        material: PyArrayLike2<'_, i32, AllowTypeChange>,
        size: (f64, f64),
        h_range: Option<(f64, f64)>,
        materials: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let maps = MapsData::new(height, normal, material)?;
        let highest = maps.materials.iter().copied().max().unwrap_or(0);
        let (materials, _) = materials_of(materials, highest)?;
        maps.view()
            .validate(materials.len())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let h_range = groovers_baselines::ReliefSurface::fit_h_range(&maps.view(), h_range)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self {
            maps,
            materials,
            size: size_of(size),
            h_range,
            upload: Upload::default(),
        })
    }

    /// Bytes on the GPU: height (4), normal (16) and material (2) per texel, 32 per material.
    #[getter]
    fn bytes(&self) -> usize {
        groovers_baselines::ReliefSurface::bytes_for(
            self.maps.width,
            self.maps.height,
            self.materials.len(),
        )
    }

    /// The slab (h_min, h_max) the relief march spans.
    #[getter]
    fn h_range(&self) -> (f64, f64) {
        self.h_range
    }
}

impl ReliefSurface {
    fn gpu(
        &self,
        ctx: &Arc<GpuContext>,
    ) -> Result<Arc<groovers_baselines::ReliefSurface>, GpuError> {
        self.upload.get(ctx, || {
            groovers_baselines::ReliefSurface::upload(
                ctx,
                &self.maps.view(),
                &self.materials,
                self.size,
                Some(self.h_range),
            )
        })
    }
}

/// What a `MeshSurface` is made of: a vertex grid shaded from maps, or triangles of the solid
/// with their own materials.
enum MeshGeometry {
    /// An N × N grid with its heights, and the maps it is shaded from.
    Grid {
        maps: MapsData,
        vertex_heights: Vec<f32>,
        n: u32,
    },
    /// A triangle mesh of the solid (texture space), its lowest point `bottom`.
    Triangles {
        vertices: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
        materials: Vec<u32>,
        bottom: f64,
    },
}

/// A surface as a triangle mesh: an N × N vertex grid with its normal and material maps, or
/// (`MeshSurface.from_triangles`) a mesh of the solid, such as `groovers.exact_mesh`'s.
#[pyclass(frozen, module = "groovers._native._baselines")]
pub struct MeshSurface {
    geometry: MeshGeometry,
    materials: Vec<Material>,
    base_material: u32,
    size: DVec2,
    upload: Upload<groovers_baselines::MeshSurface>,
}

/// The base material asked for, else `default`, checked against a table of `count`.
fn base_of(asked: Option<u32>, default: u32, count: usize) -> PyResult<u32> {
    let base_material = asked.unwrap_or(default);
    if base_material as usize >= count {
        return Err(PyValueError::new_err(format!(
            "base_material {base_material}, but there are {count} materials"
        )));
    }
    Ok(base_material)
}

#[pymethods]
impl MeshSurface {
    /// Maps as for `ReliefSurface`; the mesh is a `vertices_per_side`² grid whose vertex
    /// (row j, column i) is at u = i·sx/(N − 1), v = sy − j·sy/(N − 1) with the height
    /// `vertex_heights[j, i]` (an (N, N) array: exact heights, e.g. from
    /// `MeshSurface.exact_vertex_heights`), or, where None, `height` filtered bilinearly there.
    /// The rectangle's sides are walls of `base_material` (default: the BakedSurface's given as
    /// `materials`, else 0).
    #[new]
    #[pyo3(signature = (height, normal, material, size, vertices_per_side, *, materials = None,
                        vertex_heights = None, base_material = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        height: PyArrayLike2<'_, f32, AllowTypeChange>,
        normal: PyArrayLike3<'_, f32, AllowTypeChange>,
        material: PyArrayLike2<'_, i32, AllowTypeChange>,
        size: (f64, f64),
        vertices_per_side: u32,
        materials: Option<&Bound<'_, PyAny>>,
        vertex_heights: Option<PyArrayLike2<'_, f32, AllowTypeChange>>,
        base_material: Option<u32>,
    ) -> PyResult<Self> {
        let maps = MapsData::new(height, normal, material)?;
        let highest = maps.materials.iter().copied().max().unwrap_or(0);
        let (materials, base) = materials_of(materials, highest)?;
        maps.view()
            .validate(materials.len())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let base_material = base_of(base_material, base, materials.len())?;
        let n = vertices_per_side;
        if n < 2 {
            return Err(PyValueError::new_err(format!(
                "vertices_per_side must be at least 2, got {n}"
            )));
        }
        let size = size_of(size);
        let vertex_heights = match vertex_heights {
            Some(v) => {
                if v.shape() != [n as usize, n as usize] {
                    return Err(PyValueError::new_err(format!(
                        "vertex_heights: expected shape ({n}, {n}), got {:?}",
                        v.shape()
                    )));
                }
                v.as_array().iter().copied().collect()
            }
            None => groovers_baselines::mesh::resample_vertex_heights(&maps.view(), n, size),
        };
        Ok(Self {
            geometry: MeshGeometry::Grid {
                maps,
                vertex_heights,
                n,
            },
            materials,
            base_material,
            size,
            upload: Upload::default(),
        })
    }

    /// A mesh of the solid itself: `vertices` (V, 3) in texture space (u, v, h), `faces` (T, 3)
    /// vertex indices counter-clockwise from outside, `face_material` (T,) material indices,
    /// over a plane of `size` — `groovers.exact_mesh(scene)`'s `vertices`, `faces` and
    /// `face_material`, which hold undercuts that no height field can. Each triangle is shaded
    /// with its own normal and material; beyond the rectangle lies bare base of `base_material`
    /// (default: the BakedSurface's given as `materials`, else 0), walls on its sides down to
    /// the mesh's lowest point and the base ring at h = 0.
    #[staticmethod]
    #[pyo3(signature = (vertices, faces, face_material, size, *, materials = None,
                        base_material = None))]
    fn from_triangles(
        vertices: PyArrayLike2<'_, f64, AllowTypeChange>,
        faces: PyArrayLike2<'_, i64, AllowTypeChange>,
        face_material: numpy::PyArrayLike1<'_, i64, AllowTypeChange>,
        size: (f64, f64),
        materials: Option<&Bound<'_, PyAny>>,
        base_material: Option<u32>,
    ) -> PyResult<Self> {
        if vertices.shape()[1] != 3 || faces.shape()[1] != 3 {
            return Err(PyValueError::new_err(format!(
                "vertices and faces: expected (V, 3) and (T, 3) arrays, got shapes {:?} and {:?}",
                vertices.shape(),
                faces.shape()
            )));
        }
        let index = |i: i64| {
            u32::try_from(i).map_err(|_| PyValueError::new_err(format!("faces: bad index {i}")))
        };
        let flat: Vec<f64> = vertices.as_array().iter().copied().collect();
        let vertices: Vec<[f64; 3]> = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let flat = faces
            .as_array()
            .iter()
            .map(|&i| index(i))
            .collect::<PyResult<Vec<u32>>>()?;
        let triangles: Vec<[u32; 3]> = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        if let Some(&i) = flat.iter().find(|&&i| i as usize >= vertices.len()) {
            return Err(PyValueError::new_err(format!(
                "faces: index {i}, but there are {} vertices",
                vertices.len()
            )));
        }
        let face_materials = face_material
            .as_array()
            .iter()
            .map(|&m| index(m))
            .collect::<PyResult<Vec<u32>>>()?;
        if face_materials.len() != triangles.len() {
            return Err(PyValueError::new_err(format!(
                "face_material: {} entries for {} faces",
                face_materials.len(),
                triangles.len()
            )));
        }
        let highest = face_materials.iter().copied().max().unwrap_or(0) as i32;
        let (materials, base) = materials_of(materials, highest)?;
        let base_material = base_of(base_material, base, materials.len())?;
        let bottom = vertices.iter().map(|v| v[2]).fold(0.0, f64::min);
        if !bottom.is_finite() {
            return Err(PyValueError::new_err("vertices: must be finite"));
        }
        Ok(Self {
            geometry: MeshGeometry::Triangles {
                vertices,
                triangles,
                materials: face_materials,
                bottom,
            },
            materials,
            base_material,
            size: size_of(size),
            upload: Upload::default(),
        })
    }

    /// The exact heights at the vertices of a `vertices_per_side`² grid over `surface`'s plane
    /// (what a vertical ray from above meets there), as an (N, N) float32 array, row 0 at the
    /// top. Releases the GIL.
    #[staticmethod]
    fn exact_vertex_heights<'py>(
        py: Python<'py>,
        surface: &BakedSurface,
        vertices_per_side: u32,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = vertices_per_side;
        if !(2..=8193).contains(&n) {
            return Err(PyValueError::new_err(format!(
                "vertices_per_side must be 2 to 8193, got {n}"
            )));
        }
        let (baked, scene_surface) = (surface.baked.clone(), surface.surface.clone());
        let heights =
            py.detach(|| groovers_baselines::mesh::exact_vertex_heights(&baked, &scene_surface, n));
        Ok(heights
            .into_pyarray(py)
            .reshape([n as usize, n as usize])?
            .into_any())
    }

    /// Bytes on the GPU. A grid: vertices (12 each; N² + 4N + 8 with the sides and the base
    /// ring), indices (6 of 4 bytes per quad; (N − 1)² + 4(N − 1) + 4 quads), normal and
    /// material maps (18 per texel), 32 per material. Triangles: 3 vertices of 28 bytes (position
    /// 12, normal and material 16) a triangle, the mesh's and 16 more (border walls and base
    /// ring), 18 for the placeholder maps, 32 per material. Both: the shadow maps the last
    /// renderer allocated (2048² × 4 bytes per shadowed directional light; none before a render).
    #[getter]
    fn bytes(&self) -> usize {
        let layers = self.upload.current().map_or(0, |m| m.shadow_map_layers());
        let fixed = match &self.geometry {
            MeshGeometry::Grid { maps, n, .. } => groovers_baselines::MeshSurface::fixed_bytes_for(
                *n,
                maps.width,
                maps.height,
                self.materials.len(),
            ),
            MeshGeometry::Triangles { triangles, .. } => {
                groovers_baselines::MeshSurface::triangle_bytes_for(
                    triangles.len(),
                    self.materials.len(),
                )
            }
        };
        fixed + layers as usize * SHADOW_MAP_LAYER_BYTES
    }

    /// Vertices per side of the grid; None for a triangle mesh.
    #[getter]
    fn vertices_per_side(&self) -> Option<u32> {
        match &self.geometry {
            MeshGeometry::Grid { n, .. } => Some(*n),
            MeshGeometry::Triangles { .. } => None,
        }
    }

    /// The triangle mesh's triangles (without the border walls and base ring); None for a
    /// grid.
    #[getter]
    fn triangles(&self) -> Option<usize> {
        match &self.geometry {
            MeshGeometry::Grid { .. } => None,
            MeshGeometry::Triangles { triangles, .. } => Some(triangles.len()),
        }
    }
}

impl MeshSurface {
    fn gpu(&self, ctx: &Arc<GpuContext>) -> Result<Arc<groovers_baselines::MeshSurface>, GpuError> {
        self.upload.get(ctx, || match &self.geometry {
            MeshGeometry::Grid {
                maps,
                vertex_heights,
                n,
            } => groovers_baselines::MeshSurface::upload(
                ctx,
                &maps.view(),
                vertex_heights,
                *n,
                &self.materials,
                self.base_material,
                self.size,
            ),
            MeshGeometry::Triangles {
                vertices,
                triangles,
                materials,
                bottom,
            } => groovers_baselines::MeshSurface::upload_triangles(
                ctx,
                &groovers_baselines::mesh::TrianglesRef {
                    vertices,
                    triangles,
                    materials,
                },
                &self.materials,
                self.base_material,
                self.size,
                *bottom,
            ),
        })
    }
}

/// An RGBA8 texture on the plane, shown unshaded: a full-screen pass's cost.
#[pyclass(frozen, module = "groovers._native._baselines")]
pub struct TexturedPlane {
    rgba: Vec<u8>,
    width: u32,
    height: u32,
    size: DVec2,
    upload: Upload<groovers_baselines::TexturedPlane>,
}

#[pymethods]
impl TexturedPlane {
    /// `rgba` an (H, W, 4) uint8 array, row 0 at the top of the plane (v = sy), shown as it
    /// is; `size` the plane's (sx, sy).
    #[new]
    fn new(rgba: PyReadonlyArray3<'_, u8>, size: (f64, f64)) -> PyResult<Self> {
        let shape = rgba.shape();
        if shape[2] != 4 || shape[0] == 0 || shape[1] == 0 {
            return Err(PyValueError::new_err(format!(
                "rgba: expected an (H, W, 4) uint8 array, got shape {shape:?}"
            )));
        }
        let (h, w) = (shape[0], shape[1]);
        let side = |n: usize| u32::try_from(n).map_err(|_| PyValueError::new_err("rgba too large"));
        Ok(Self {
            width: side(w)?,
            height: side(h)?,
            rgba: rgba.as_array().iter().copied().collect(),
            size: size_of(size),
            upload: Upload::default(),
        })
    }

    /// Bytes on the GPU: the texture, 4 per texel.
    #[getter]
    fn bytes(&self) -> usize {
        self.rgba.len()
    }
}

impl TexturedPlane {
    fn gpu(
        &self,
        ctx: &Arc<GpuContext>,
    ) -> Result<Arc<groovers_baselines::TexturedPlane>, GpuError> {
        self.upload.get(ctx, || {
            groovers_baselines::TexturedPlane::upload(
                ctx,
                &self.rgba,
                self.width,
                self.height,
                self.size,
            )
        })
    }
}

/// Which baseline a `BaselineRenderer` method renders.
enum Baseline<'a> {
    /// Relief mapping with these steps.
    Relief(&'a ReliefSurface, ReliefSteps),
    /// Real geometry.
    Mesh(&'a MeshSurface),
    /// The textured plane.
    Plane(&'a TexturedPlane),
}

/// Uploads (once per renderer) and renders `count` frames of `which`; with `aovs`, one frame
/// read back.
fn frames(
    ctx: &Arc<GpuContext>,
    which: &Baseline<'_>,
    request: &FrameRequest,
    count: usize,
    readback: bool,
) -> Result<Vec<groovers_gpu::FrameImages>, GpuError> {
    if readback {
        let f = match which {
            Baseline::Relief(s, steps) => s.gpu(ctx)?.render(ctx, request, *steps),
            Baseline::Mesh(s) => s.gpu(ctx)?.render(ctx, request),
            Baseline::Plane(s) => s.gpu(ctx)?.render(ctx, request),
        }?;
        return Ok(vec![f]);
    }
    let times = match which {
        Baseline::Relief(s, steps) => s.gpu(ctx)?.time(ctx, request, *steps, count),
        Baseline::Mesh(s) => s.gpu(ctx)?.time(ctx, request, count),
        Baseline::Plane(s) => s.gpu(ctx)?.time(ctx, request, count),
    }?;
    Ok(times
        .into_iter()
        .map(|gpu_seconds| groovers_gpu::FrameImages {
            gpu_seconds,
            ..Default::default()
        })
        .collect())
}

/// `BaselineRenderer.render_relief` / `render_mesh` / `render_plane`: as `Renderer.render`.
fn render<'py>(
    py: Python<'py>,
    ctx: &Arc<GpuContext>,
    which: Baseline<'_>,
    view_json: &str,
    size: (u32, u32),
    aovs: &[String],
) -> PyResult<Bound<'py, PyDict>> {
    let aovs = parse_aovs(aovs)?;
    let view =
        groovers_core::scene::parse_view_json(view_json).map_err(|e| errors::from_scene(py, &e))?;
    let request = FrameRequest {
        view: &view,
        width: size.0,
        height: size.1,
        aovs,
    };
    let mut images = py
        .detach(|| frames(ctx, &which, &request, 1, true))
        .map_err(|e| gpu_error(py, &e))?;
    images_to_dict(py, images.remove(0))
}

/// `BaselineRenderer.time_relief` / `time_mesh` / `time_plane`: as `Renderer.time_frames`.
fn time(
    py: Python<'_>,
    ctx: &Arc<GpuContext>,
    which: Baseline<'_>,
    view_json: &str,
    size: (u32, u32),
    count: usize,
) -> PyResult<Vec<f64>> {
    let view =
        groovers_core::scene::parse_view_json(view_json).map_err(|e| errors::from_scene(py, &e))?;
    let request = FrameRequest {
        view: &view,
        width: size.0,
        height: size.1,
        aovs: Aovs {
            color: true,
            ..Default::default()
        },
    };
    let frames = py
        .detach(|| frames(ctx, &which, &request, count, false))
        .map_err(|e| gpu_error(py, &e))?;
    Ok(frames.into_iter().map(|f| f.gpu_seconds).collect())
}

/// The baselines' renderer: a `Renderer`'s device (so that the baselines and groovers are timed
/// on the same one), with the baselines' pipelines built there on first use.
#[pyclass(frozen, module = "groovers._native._baselines")]
pub struct BaselineRenderer {
    ctx: Arc<GpuContext>,
}

#[pymethods]
impl BaselineRenderer {
    /// Renders on `renderer`'s device.
    #[new]
    fn new(renderer: &Renderer) -> Self {
        Self {
            ctx: renderer.ctx.clone(),
        }
    }

    /// Renders `surface` by relief mapping (`linear_steps` N, `binary_steps` M) and returns
    /// the AOVs asked for, as `Renderer.render` does.
    #[pyo3(signature = (surface, view_json, width, height, aovs, linear_steps = 64, binary_steps = 8))]
    #[allow(clippy::too_many_arguments)]
    fn render_relief<'py>(
        &self,
        py: Python<'py>,
        surface: &ReliefSurface,
        view_json: &str,
        width: u32,
        height: u32,
        aovs: Vec<String>,
        linear_steps: u32,
        binary_steps: u32,
    ) -> PyResult<Bound<'py, PyDict>> {
        let steps = ReliefSteps {
            linear: linear_steps,
            binary: binary_steps,
        };
        let which = Baseline::Relief(surface, steps);
        render(py, &self.ctx, which, view_json, (width, height), &aovs)
    }

    /// Renders `count` relief-mapping frames without readback; each one's GPU seconds.
    #[pyo3(signature = (surface, view_json, width, height, count, linear_steps = 64, binary_steps = 8))]
    #[allow(clippy::too_many_arguments)]
    fn time_relief(
        &self,
        py: Python<'_>,
        surface: &ReliefSurface,
        view_json: &str,
        width: u32,
        height: u32,
        count: usize,
        linear_steps: u32,
        binary_steps: u32,
    ) -> PyResult<Vec<f64>> {
        let steps = ReliefSteps {
            linear: linear_steps,
            binary: binary_steps,
        };
        let which = Baseline::Relief(surface, steps);
        time(py, &self.ctx, which, view_json, (width, height), count)
    }

    /// Renders `surface` as real geometry and returns the AOVs asked for, as `Renderer.render`
    /// does.
    fn render_mesh<'py>(
        &self,
        py: Python<'py>,
        surface: &MeshSurface,
        view_json: &str,
        width: u32,
        height: u32,
        aovs: Vec<String>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let which = Baseline::Mesh(surface);
        render(py, &self.ctx, which, view_json, (width, height), &aovs)
    }

    /// Renders `count` real-geometry frames without readback; each one's GPU seconds.
    fn time_mesh(
        &self,
        py: Python<'_>,
        surface: &MeshSurface,
        view_json: &str,
        width: u32,
        height: u32,
        count: usize,
    ) -> PyResult<Vec<f64>> {
        let which = Baseline::Mesh(surface);
        time(py, &self.ctx, which, view_json, (width, height), count)
    }

    /// Renders the textured plane and returns the AOVs asked for, as `Renderer.render` does.
    fn render_plane<'py>(
        &self,
        py: Python<'py>,
        plane: &TexturedPlane,
        view_json: &str,
        width: u32,
        height: u32,
        aovs: Vec<String>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let which = Baseline::Plane(plane);
        render(py, &self.ctx, which, view_json, (width, height), &aovs)
    }

    /// Renders `count` textured-plane frames without readback; each one's GPU seconds.
    fn time_plane(
        &self,
        py: Python<'_>,
        plane: &TexturedPlane,
        view_json: &str,
        width: u32,
        height: u32,
        count: usize,
    ) -> PyResult<Vec<f64>> {
        let which = Baseline::Plane(plane);
        time(py, &self.ctx, which, view_json, (width, height), count)
    }
}

/// Sets the submodule `_baselines` on `m`, as a private attribute outside `m.__all__` (the
/// stubs of `groovers._native`, checked by stubtest, describe the product only).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let sub = PyModule::new(m.py(), "_baselines")?;
    sub.add_class::<ReliefSurface>()?;
    sub.add_class::<MeshSurface>()?;
    sub.add_class::<TexturedPlane>()?;
    sub.add_class::<BaselineRenderer>()?;
    m.setattr("_baselines", sub)
}
