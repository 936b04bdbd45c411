//! `BakedSurface`: a scene's surface baked into the grid and data textures.

use crate::errors;
use groovers_core::bake::pack;
use numpy::{IntoPyArray, PyArrayMethods};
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

    /// The resolved geometry of the bake, for exact meshes (groovers.mesh_export): the
    /// segments with their ends decided (docs/semantics.md "Segments, joins, ends") as numpy
    /// arrays, the baked profiles with their openings and facet materials, the materials, the
    /// slab, ε and the surface's extent. Read from the bake itself, so that no end rule is
    /// decided twice.
    fn geometry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        use groovers_core::geometry::segments::{End, EndKind};
        use groovers_core::scene::Cap;
        let b = &self.baked;
        let n = b.segments.len();
        let flat2 = |f: &dyn Fn(&groovers_core::geometry::segments::Segment) -> [f64; 2]| {
            b.segments.iter().flat_map(f).collect::<Vec<f64>>()
        };
        // Kinds: 0 free round, 1 free butt, 2 mitre, 3 intersected (its segment in `*_by`).
        let kind = |e: &End| match e.kind {
            EndKind::Free(Cap::Round) => (0i32, -1i64),
            EndKind::Free(Cap::Butt) => (1, -1),
            EndKind::Mitre => (2, -1),
            EndKind::Intersected { by } => (3, by as i64),
        };
        let clip = |e: &End| [e.clip.normal.x, e.clip.normal.y, e.clip.offset];
        let segments = PyDict::new(py);
        segments.set_item(
            "a",
            flat2(&|s| s.a.into()).into_pyarray(py).reshape([n, 2])?,
        )?;
        segments.set_item(
            "b",
            flat2(&|s| s.b.into()).into_pyarray(py).reshape([n, 2])?,
        )?;
        segments.set_item(
            "dir",
            flat2(&|s| s.dir.into()).into_pyarray(py).reshape([n, 2])?,
        )?;
        segments.set_item(
            "left",
            flat2(&|s| s.left.into()).into_pyarray(py).reshape([n, 2])?,
        )?;
        let column = |f: &dyn Fn(&groovers_core::geometry::segments::Segment) -> i64| {
            b.segments.iter().map(f).collect::<Vec<i64>>()
        };
        segments.set_item(
            "length",
            b.segments
                .iter()
                .map(|s| s.length)
                .collect::<Vec<f64>>()
                .into_pyarray(py),
        )?;
        segments.set_item("path", column(&|s| s.path as i64).into_pyarray(py))?;
        segments.set_item("profile", column(&|s| s.profile as i64).into_pyarray(py))?;
        segments.set_item("material", column(&|s| s.material as i64).into_pyarray(py))?;
        for (name, end) in [("start", 0usize), ("end", 1usize)] {
            let pick = |s: &groovers_core::geometry::segments::Segment| {
                if end == 0 { s.start } else { s.end }
            };
            let kinds: Vec<(i32, i64)> = b.segments.iter().map(|s| kind(&pick(s))).collect();
            segments.set_item(
                format!("{name}_kind"),
                kinds
                    .iter()
                    .map(|k| k.0)
                    .collect::<Vec<i32>>()
                    .into_pyarray(py),
            )?;
            segments.set_item(
                format!("{name}_by"),
                kinds
                    .iter()
                    .map(|k| k.1)
                    .collect::<Vec<i64>>()
                    .into_pyarray(py),
            )?;
            let clips: Vec<f64> = b.segments.iter().flat_map(|s| clip(&pick(s))).collect();
            segments.set_item(
                format!("{name}_clip"),
                clips.into_pyarray(py).reshape([n, 3])?,
            )?;
        }
        // Perturbed segments' factors (width at start, end; depth at start, end), NaN where
        // the segment is not perturbed.
        let scales: Vec<f64> = b
            .segments
            .iter()
            .flat_map(|s| match s.scale {
                Some(k) => [k.width[0], k.width[1], k.depth[0], k.depth[1]],
                None => [f64::NAN; 4],
            })
            .collect();
        segments.set_item("scale", scales.into_pyarray(py).reshape([n, 4])?)?;
        let profiles = pyo3::types::PyList::empty(py);
        for (shape, facets) in b.shapes.iter().zip(&b.facet_materials) {
            let p = PyDict::new(py);
            let k = shape.points.len();
            let points: Vec<f64> = shape.points.iter().flat_map(|q| [q.x, q.y]).collect();
            p.set_item("points", points.into_pyarray(py).reshape([k, 2])?)?;
            p.set_item("opening", shape.opening.clone())?;
            p.set_item("facet_materials", facets.clone())?;
            profiles.append(p)?;
        }
        let s = &self.surface;
        let materials: Vec<(String, (f64, f64, f64))> = s
            .materials
            .iter()
            .map(|(name, m)| (name.clone(), m.diffuse.into()))
            .collect();
        let d = PyDict::new(py);
        d.set_item("segments", segments)?;
        d.set_item("profiles", profiles)?;
        d.set_item("materials", materials)?;
        d.set_item("base_material", s.base_material)?;
        d.set_item("slab", (b.slab.0, b.slab.1))?;
        d.set_item("epsilon", b.epsilon)?;
        d.set_item("extent", (b.grid.extent.x, b.grid.extent.y))?;
        Ok(d)
    }
}
