//! Baking (paper §3.1, §3.2): a validated surface → the grid texture and the data texture.
//!
//! Done on the CPU: segments are built with their ends decided, each footprint is rasterised
//! exactly into the grid once (see [`cells`]), and everything is packed (see [`pack`]).

pub mod cells;
pub mod end_cells;
pub mod occupancy;
pub mod pack;
pub mod perturbed;

#[cfg(test)]
mod golden;

use crate::geometry::cell_lists::CellLists;
use crate::geometry::grid::GridLayout;
use crate::geometry::profile::ProfileShape;
use crate::geometry::segments::{Segment, build_segments};
use crate::scene::{Mesh, Surface};
use pack::{PackError, PackedTextures};
use rayon::prelude::*;
use std::time::Instant;

/// A surface baked into textures, ready to upload.
#[derive(Debug, Clone)]
pub struct BakedSurface {
    /// The grid's resolution and placement.
    pub grid: GridLayout,
    /// The segments, numbered as docs/semantics.md says.
    pub segments: Vec<Segment>,
    /// Per profile, its derived shape (the baked profiles: the surface's, then the scaled ones
    /// of perturbed paths, [`perturbed`]).
    pub shapes: Vec<ProfileShape>,
    /// Per baked profile, each edge's material (`None`: the path's).
    pub facet_materials: Vec<Vec<Option<usize>>>,
    /// Per cell, the segments it lists.
    pub lists: CellLists,
    /// The two textures.
    pub textures: PackedTextures,
    /// Lowest and highest feature height over the surface (h_min ≤ 0 ≤ h_max): the slab rays
    /// are traced through, and `h_max` is where the proxy geometry sits.
    pub slab: (f64, f64),
    /// ε of docs/semantics.md: 1e-6 times the surface's size.
    pub epsilon: f64,
    /// Figures about the bake.
    pub stats: BakeStats,
}

/// Figures about a bake, for `groovers info` and the benches.
#[derive(Debug, Clone, PartialEq)]
pub struct BakeStats {
    /// Number of segments.
    pub segments: usize,
    /// Cells whose list is not empty.
    pub nonempty_cells: usize,
    /// Longest cell list.
    pub longest_list: usize,
    /// Mean length of the non-empty lists.
    pub mean_list: f64,
    /// Wall-clock seconds the bake took.
    pub seconds: f64,
}

/// The grid a bake of `surface` on `mesh` uses: `surface.grid` as given, or for "auto" cells
/// about the mean feature width (shared with [`crate::limits`], which checks it first).
pub fn layout_for(surface: &Surface, mesh: &Mesh) -> GridLayout {
    // Each profile's width derived once, then summed per path in path order, as the mean
    // has always been (so the grid does not move).
    let widths: Vec<f64> = surface
        .profiles
        .iter()
        .map(|(_, p)| ProfileShape::new(p).width())
        .collect();
    let mean_width = (!surface.paths.is_empty()).then(|| {
        surface.paths.iter().map(|p| widths[p.profile]).sum::<f64>() / surface.paths.len() as f64
    });
    GridLayout::resolve(surface.grid, mesh.uv_extent(), mean_width)
}

impl BakedSurface {
    /// Bakes `surface` as applied to `mesh`.
    pub fn bake(surface: &Surface, mesh: &Mesh) -> Result<Self, PackError> {
        let started = Instant::now();
        let epsilon = 1e-6 * mesh.scale();
        // The grid follows the surface as given; everything else bakes the prepared one.
        let grid = layout_for(surface, mesh);
        let prepared = perturbed::prepare(surface);
        let surface: &Surface = &prepared.surface;
        let shapes: Vec<ProfileShape> = surface
            .profiles
            .iter()
            .map(|(_, p)| ProfileShape::new(p))
            .collect();
        let strips: Vec<(f64, f64)> = shapes.iter().map(|s| (s.x_min, s.x_max)).collect();
        let mut segments = build_segments(surface, &strips, epsilon);
        perturbed::assign_scales(&mut segments, &prepared.scales);
        let cells::Cells {
            lists,
            flags,
            heights: cell_heights,
            near_ends,
        } = cells::rasterise(&grid, &segments, &shapes, epsilon);
        let slab = segments.iter().fold((0.0f64, 0.0f64), |(lo, hi), s| {
            let shape = &shapes[s.profile];
            (lo.min(shape.y_min), hi.max(shape.y_max))
        });
        let textures = pack::pack(
            surface,
            &grid,
            &segments,
            &shapes,
            &lists,
            &near_ends,
            &cell_heights,
            &flags,
            slab,
            epsilon,
        )?;

        // (non-empty cells, longest list, entries): integer counts, so any order sums alike.
        let (nonempty, longest, entries) = (0..grid.cell_count())
            .into_par_iter()
            .map(|c| lists.cell(c).len())
            .filter(|&n| n > 0)
            .fold(
                || (0usize, 0usize, 0usize),
                |(k, m, t), n| (k + 1, m.max(n), t + n),
            )
            .reduce(
                || (0, 0, 0),
                |(k, m, t), (k2, m2, t2)| (k + k2, m.max(m2), t + t2),
            );
        let stats = BakeStats {
            segments: segments.len(),
            nonempty_cells: nonempty,
            longest_list: longest,
            mean_list: if nonempty == 0 {
                0.0
            } else {
                entries as f64 / nonempty as f64
            },
            seconds: started.elapsed().as_secs_f64(),
        };
        let facet_materials = surface
            .profiles
            .iter()
            .map(|(_, p)| p.facet_materials.clone())
            .collect();
        Ok(Self {
            grid,
            segments,
            shapes,
            facet_materials,
            lists,
            textures,
            slab,
            epsilon,
            stats,
        })
    }

    /// Bytes of the grid texture (16 per cell).
    pub fn grid_bytes(&self) -> usize {
        self.textures.grid_texels.len() * 16
    }

    /// Bytes of the data texture (16 per texel).
    pub fn data_bytes(&self) -> usize {
        self.textures.data_texels.len() * 16
    }
}
