//! Baking (paper §3.1, §3.2): a validated surface → the grid texture and the data texture.
//!
//! Done on the CPU: segments are built with their ends decided, each footprint is rasterised
//! exactly into the grid (see [`grid`]), and everything is packed (see [`pack`]).

pub mod grid;
pub mod pack;

use crate::geometry::profile::ProfileShape;
use crate::geometry::segments::{Footprint, Segment, build_segments, footprint};
use crate::scene::{Mesh, Surface};
use grid::{CellLists, GridLayout};
use pack::{PackError, PackedTextures};
use std::time::Instant;

/// A surface baked into textures, ready to upload.
#[derive(Debug, Clone)]
pub struct BakedSurface {
    /// The grid's resolution and placement.
    pub grid: GridLayout,
    /// The segments, numbered as docs/semantics.md says.
    pub segments: Vec<Segment>,
    /// Per profile, its derived shape.
    pub shapes: Vec<ProfileShape>,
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

/// Per cell, the flags of [`pack::cell_flags`]: SPECIAL where any segment's end zone touches the
/// cell (the part of its footprint within the mitre reach of an end line, and its caps),
/// CROSSING where the list holds segments of two or more paths.
fn cell_flags(
    grid: &GridLayout,
    segments: &[Segment],
    shapes: &[ProfileShape],
    footprints: &[Footprint],
    lists: &CellLists,
    epsilon: f64,
) -> Vec<u32> {
    use crate::geometry::segments::{ClipLine, MITRE_LIMIT, clip_polygon};
    let mut flags: Vec<u32> = (0..grid.cell_count())
        .map(|c| {
            let items = lists.cell(c);
            let first = items.first().map(|&k| segments[k as usize].path);
            let mixed = items
                .iter()
                .any(|&k| Some(segments[k as usize].path) != first);
            if mixed { pack::cell_flags::CROSSING } else { 0 }
        })
        .collect();
    let mut cells = Vec::new();
    for (s, f) in segments.iter().zip(footprints) {
        let shape = &shapes[s.profile];
        let r = MITRE_LIMIT * shape.x_min.abs().max(shape.x_max.abs());
        let near_start = ClipLine {
            normal: -s.dir,
            offset: -s.dir.dot(s.a) - r,
        };
        let near_end = ClipLine {
            normal: s.dir,
            offset: s.dir.dot(s.b) - r,
        };
        cells.clear();
        for zone in [
            clip_polygon(&f.polygon, &near_start),
            clip_polygon(&f.polygon, &near_end),
        ] {
            grid.cells_touching(&zone, epsilon, &mut cells);
        }
        for cap in &f.caps {
            grid.cells_touching_cap(cap, epsilon, &mut cells);
        }
        for &c in &cells {
            flags[c as usize] |= pack::cell_flags::SPECIAL;
        }
    }
    flags
}

impl BakedSurface {
    /// Bakes `surface` as applied to `mesh`.
    pub fn bake(surface: &Surface, mesh: &Mesh) -> Result<Self, PackError> {
        let started = Instant::now();
        let extent = mesh.uv_extent();
        let epsilon = 1e-6 * mesh.scale();
        let shapes: Vec<ProfileShape> = surface
            .profiles
            .iter()
            .map(|(_, p)| ProfileShape::new(p))
            .collect();
        let mean_width = (!surface.paths.is_empty()).then(|| {
            surface
                .paths
                .iter()
                .map(|p| shapes[p.profile].width())
                .sum::<f64>()
                / surface.paths.len() as f64
        });
        let grid = GridLayout::resolve(surface.grid, extent, mean_width);
        let strips: Vec<(f64, f64)> = shapes.iter().map(|s| (s.x_min, s.x_max)).collect();
        let segments = build_segments(surface, &strips, epsilon);
        let footprints: Vec<Footprint> = segments
            .iter()
            .map(|s| {
                let shape = &shapes[s.profile];
                footprint(s, shape.x_min, shape.x_max)
            })
            .collect();
        let lists = CellLists::build(&grid, &footprints, epsilon);

        let cell_heights: Vec<(f32, f32)> = (0..grid.cell_count())
            .map(|c| {
                lists.cell(c).iter().fold((0.0f32, 0.0f32), |(hi, lo), &k| {
                    let shape = &shapes[segments[k as usize].profile];
                    (hi.max(shape.y_max as f32), lo.min(shape.y_min as f32))
                })
            })
            .collect();
        let slab = segments.iter().fold((0.0f64, 0.0f64), |(lo, hi), s| {
            let shape = &shapes[s.profile];
            (lo.min(shape.y_min), hi.max(shape.y_max))
        });
        let flags = cell_flags(&grid, &segments, &shapes, &footprints, &lists, epsilon);
        let textures = pack::pack(
            surface,
            &grid,
            &segments,
            &shapes,
            &lists,
            &cell_heights,
            &flags,
            slab,
            epsilon,
        )?;

        let lengths: Vec<usize> = (0..grid.cell_count())
            .map(|c| lists.cell(c).len())
            .filter(|&n| n > 0)
            .collect();
        let stats = BakeStats {
            segments: segments.len(),
            nonempty_cells: lengths.len(),
            longest_list: lengths.iter().copied().max().unwrap_or(0),
            mean_list: if lengths.is_empty() {
                0.0
            } else {
                lengths.iter().sum::<usize>() as f64 / lengths.len() as f64
            },
            seconds: started.elapsed().as_secs_f64(),
        };
        Ok(Self {
            grid,
            segments,
            shapes,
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
