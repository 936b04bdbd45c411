//! `BakedSurface`: a scene's surface baked into the grid and data textures.

use crate::errors;
use groovers_core::bake::pack;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// A new surface id, unique in the process (a bake's, or a native surface's, which its bake
/// shares), so that a renderer can key its uploads by it.
pub(crate) fn next_id() -> u64 {
    NEXT_ID.fetch_add(1, Ordering::Relaxed)
}

/// A surface baked once; render it with any camera through `Renderer.render`.
#[pyclass(frozen, module = "groovers._native")]
pub struct BakedSurface {
    pub(crate) baked: Arc<groovers_core::BakedSurface>,
    /// The scene's surface the bake was made from (materials, facet materials: map baking
    /// needs them beside the textures).
    pub(crate) surface: Arc<groovers_core::scene::Surface>,
    id: u64,
}

impl BakedSurface {
    /// The id, for Rust callers (the getter is a Python method).
    pub(crate) fn key(&self) -> u64 {
        self.id
    }

    /// The bake of a native `Surface`, under that surface's id (so that a renderer uploads
    /// the two as one).
    pub(crate) fn from_parts(
        baked: Arc<groovers_core::BakedSurface>,
        surface: Arc<groovers_core::scene::Surface>,
        id: u64,
    ) -> Self {
        Self { baked, surface, id }
    }
}

#[pymethods]
impl BakedSurface {
    /// Validates `scene_json` and bakes its surface.
    #[new]
    fn new(py: Python<'_>, scene_json: &str) -> PyResult<Self> {
        let scene =
            groovers_core::parse_scene_json(scene_json).map_err(|e| errors::from_scene(py, &e))?;
        let baked = py
            .detach(|| groovers_core::BakedSurface::bake(&scene.surface, &scene.mesh))
            .map_err(|e| errors::groovers_error(py, e.to_string()))?;
        Ok(Self {
            baked: Arc::new(baked),
            surface: Arc::new(scene.surface),
            id: next_id(),
        })
    }

    /// Unique per bake: equal ids mean the same textures.
    #[getter]
    fn id(&self) -> u64 {
        self.id
    }

    /// Seconds the bake took.
    #[getter]
    fn bake_seconds(&self) -> f64 {
        self.baked.stats.seconds
    }

    /// Figures about the bake: grid, segments, cell lists, texture sizes and bytes.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let b = &self.baked;
        let d = PyDict::new(py);
        d.set_item("grid", [b.grid.nx, b.grid.ny])?;
        d.set_item("cell_size", [b.grid.cell.x, b.grid.cell.y])?;
        d.set_item("segments", b.stats.segments)?;
        d.set_item("nonempty_cells", b.stats.nonempty_cells)?;
        d.set_item("longest_list", b.stats.longest_list)?;
        d.set_item("mean_list", b.stats.mean_list)?;
        let texture =
            |w: u32, h: u32, format: &str, bytes: usize| -> PyResult<Bound<'py, PyDict>> {
                let t = PyDict::new(py);
                t.set_item("width", w)?;
                t.set_item("height", h)?;
                t.set_item("format", format)?;
                t.set_item("bytes", bytes)?;
                Ok(t)
            };
        d.set_item(
            "grid_texture",
            texture(
                b.grid.nx,
                b.grid.ny,
                pack::GRID_TEXTURE_FORMAT,
                b.grid_bytes(),
            )?,
        )?;
        d.set_item(
            "data_texture",
            texture(
                b.textures.data_width,
                b.textures.data_height,
                pack::DATA_TEXTURE_FORMAT,
                b.data_bytes(),
            )?,
        )?;
        d.set_item("format_version", pack::FORMAT_VERSION)?;
        d.set_item("bake_seconds", b.stats.seconds)?;
        d.set_item("slab", [b.slab.0, b.slab.1])?;
        Ok(d)
    }
}
