//! Resource limits of a bake, checked when a scene is validated, before anything is allocated.
//!
//! A bake's size follows from the grid and from how many cells each feature covers. Both are
//! bounded here against what the packed format can address ([`MAX_FLOAT_INDEX`] data texels)
//! and against a memory budget, so that a scene too large to bake is refused at once with a
//! [`SceneError`] naming the field, instead of allocating gigabytes first (issue 14:
//! `surface.grid: [16384, 16384]` peaked at 8.7 GiB before failing). The adapter's own texture
//! limit is checked again at upload (`groovers-gpu`), where the adapter is known.
//!
//! The cell lists' size is bounded cheaply first (each segment's footprint box in cells); only
//! when that bound is over a limit are the footprints counted exactly, one segment at a time.

use crate::bake::layout_for;
use crate::bake::pack::{HEADER_TEXELS, MAX_FLOAT_INDEX, SEGMENT_TEXELS};
use crate::bake::perturbed;
use crate::error::{SceneError, SceneResult};
use crate::geometry::grid::GridLayout;
use crate::geometry::profile::ProfileShape;
use crate::geometry::segments::{MITRE_LIMIT, build_segments, footprint};
use crate::scene::{GridSpec, Mesh, Surface};

/// Most grid cells a bake may have: 2^24, a 4096 × 4096 grid (the largest "auto" grid).
pub const MAX_GRID_CELLS: u64 = 1 << 24;

/// Most data texels a bake may have: float channels index exactly up to 2^24.
pub const MAX_DATA_TEXELS: u64 = MAX_FLOAT_INDEX as u64;

/// Memory a bake may take, in bytes (its peak, estimated from cells and list entries).
pub const BAKE_MEMORY_BUDGET: u64 = 2 << 30;

/// Bytes a bake holds per grid cell at its peak: the grid texel (16), list offsets and their
/// cursor (8), cell heights (8), flags (4) and list length (8), rounded up.
const BYTES_PER_CELL: u64 = 48;

/// Bytes a bake holds per cell-list entry at its peak: the per-segment cell lists and the
/// sorted items (4 + 4), and the packed index (4).
const BYTES_PER_ENTRY: u64 = 12;

/// What a bake of `surface` on `mesh` will need, as far as the limits go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BakeSize {
    /// Grid cells.
    pub cells: u64,
    /// Cell-list entries (an upper bound unless `exact`).
    pub entries: u64,
    /// Data texels (an upper bound unless `exact`).
    pub texels: u64,
    /// Whether `entries` and `texels` were counted exactly.
    pub exact: bool,
}

impl BakeSize {
    /// The bake's estimated peak memory in bytes.
    pub fn memory(&self) -> u64 {
        self.cells * BYTES_PER_CELL + self.entries * BYTES_PER_ENTRY + self.texels * 16
    }

    fn fits(&self) -> bool {
        self.texels < MAX_DATA_TEXELS && self.memory() <= BAKE_MEMORY_BUDGET
    }
}

/// Checks that `surface` on `mesh` can be baked: grid cells, data texels and memory within
/// the limits above. The error names `surface.grid` (too many cells) or `surface.paths` (the
/// features cover too many cells for the format or the memory budget).
pub fn check_bake(surface: &Surface, mesh: &Mesh) -> SceneResult<BakeSize> {
    let grid = layout_for(surface, mesh);
    let epsilon = 1e-6 * mesh.scale();
    for (i, path) in surface.paths.iter().enumerate() {
        if !path.perturb.is_none() {
            perturbed::check(path, &surface.profiles[path.profile].1, epsilon)
                .map_err(|m| SceneError::new(format!("surface.paths[{i}].perturb"), m))?;
        }
    }
    // The limits are those of the surface the bake makes of it (perturbed paths cut, with
    // scaled profiles).
    let prepared = perturbed::prepare(surface);
    let surface: &Surface = &prepared.surface;
    let cells = grid.cell_count() as u64;
    if cells > MAX_GRID_CELLS {
        return Err(SceneError::new(
            "surface.grid",
            format!(
                "{} x {} = {cells} cells, more than the {MAX_GRID_CELLS} (2^24) a bake may have",
                grid.nx, grid.ny
            ),
        ));
    }
    let shapes: Vec<ProfileShape> = surface
        .profiles
        .iter()
        .map(|(_, p)| ProfileShape::new(p))
        .collect();
    let fixed = HEADER_TEXELS as u64
        + 2 * surface.materials.len() as u64
        + shapes
            .iter()
            .map(|s| 5 + 2 * s.points.len() as u64)
            .sum::<u64>();
    let (segments, bound) = entry_bound(surface, &shapes, &grid, epsilon);
    // A perturbed surface adds two texels of profile factors per segment (bake::pack).
    let perturbed = prepared.scales.iter().any(Option::is_some);
    let segment_texels = (SEGMENT_TEXELS as u64 + 2 * u64::from(perturbed)) * segments;
    let mut size = BakeSize {
        cells,
        entries: bound,
        texels: fixed + segment_texels + list_texel_bound(bound, cells),
        exact: false,
    };
    if !size.fits() {
        let base = fixed + segment_texels;
        let over = |entries: u64, texels: u64| {
            let partial = BakeSize {
                cells,
                entries,
                texels: base + texels,
                exact: true,
            };
            !partial.fits()
        };
        let (entries, list_texels) = exact_lists(surface, &shapes, &grid, epsilon, over);
        size = BakeSize {
            cells,
            entries,
            texels: fixed + segment_texels + list_texels,
            exact: true,
        };
    }
    if size.texels >= MAX_DATA_TEXELS {
        return Err(SceneError::new(
            "surface.paths",
            format!(
                "the bake would need {} data texels, more than the {MAX_DATA_TEXELS} (2^24) the \
                 format can address: use fewer or narrower features, or a coarser surface.grid",
                size.texels
            ),
        ));
    }
    if size.memory() > BAKE_MEMORY_BUDGET {
        return Err(SceneError::new(
            if matches!(surface.grid, GridSpec::Fixed { .. })
                && size.cells * BYTES_PER_CELL > BAKE_MEMORY_BUDGET / 2
            {
                "surface.grid"
            } else {
                "surface.paths"
            },
            format!(
                "the bake would take about {} MiB ({cells} cells, {} cell-list entries), more \
                 than the budget of {} MiB: use a coarser surface.grid or fewer features",
                size.memory() >> 20,
                size.entries,
                BAKE_MEMORY_BUDGET >> 20
            ),
        ));
    }
    Ok(size)
}

/// An upper bound of the list texels of `entries` cell-list entries over `cells` cells: a
/// list of n entries takes ceil(n / 4) ≤ (n + 3) / 4 texels, and at most min(cells, entries)
/// lists are not empty; the sum is a whole number, so the floor of the bound holds.
/// (Bounding them by `entries` alone, as before, sent dense scenes of short scratches to the
/// exact count, which took as long as their bake: issue 8.)
fn list_texel_bound(entries: u64, cells: u64) -> u64 {
    (entries + 3 * cells.min(entries)) / 4
}

/// (segments, an upper bound of the cell-list entries): per segment, the cells of its
/// footprint's bounding box (the segment grown by the mitre reach of its widest profile side,
/// which also holds its caps), clamped to the grid.
fn entry_bound(
    surface: &Surface,
    shapes: &[ProfileShape],
    grid: &GridLayout,
    eps: f64,
) -> (u64, u64) {
    let mut segments = 0u64;
    let mut entries = 0u64;
    for path in &surface.paths {
        let shape = &shapes[path.profile];
        let reach = MITRE_LIMIT * shape.x_min.abs().max(shape.x_max.abs()) + 2.0 * eps;
        let n = path.points.len();
        let count = if path.closed { n } else { n.saturating_sub(1) };
        for k in 0..count {
            let (a, b) = (path.points[k], path.points[(k + 1) % n]);
            let lo = a.min(b) - reach;
            let hi = a.max(b) + reach;
            let span = |lo: f64, hi: f64, cell: f64, n: u32| -> u64 {
                let first = (lo / cell).floor().clamp(0.0, n as f64 - 1.0);
                let last = (hi / cell).floor().clamp(0.0, n as f64 - 1.0);
                (last - first) as u64 + 1
            };
            entries +=
                span(lo.x, hi.x, grid.cell.x, grid.nx) * span(lo.y, hi.y, grid.cell.y, grid.ny);
            segments += 1;
        }
    }
    (segments, entries)
}

/// (cell-list entries, list texels), counted exactly as the bake will rasterise the
/// footprints, one segment at a time (memory: a count per cell, at most 64 MiB). Stops early,
/// with the counts so far, once `over(entries, texels)` says the bake cannot fit anyway.
fn exact_lists(
    surface: &Surface,
    shapes: &[ProfileShape],
    grid: &GridLayout,
    eps: f64,
    over: impl Fn(u64, u64) -> bool,
) -> (u64, u64) {
    let strips: Vec<(f64, f64)> = shapes.iter().map(|s| (s.x_min, s.x_max)).collect();
    let mut counts = vec![0u32; grid.cell_count()];
    let (mut entries, mut texels) = (0u64, 0u64);
    for s in build_segments(surface, &strips, eps) {
        let shape = &shapes[s.profile];
        let f = footprint(&s, shape.x_min, shape.x_max);
        let mut cells = Vec::new();
        grid.cells_touching(&f.polygon, eps, &mut cells);
        for cap in &f.caps {
            grid.cells_touching_cap(cap, eps, &mut cells);
        }
        cells.sort_unstable();
        cells.dedup();
        for c in cells {
            let n = &mut counts[c as usize];
            // A list of n entries takes ceil(n / 4) texels: one more at 1, 5, 9, ...
            if n.is_multiple_of(4) {
                texels += 1;
            }
            *n += 1;
            entries += 1;
        }
        if over(entries, texels) {
            break;
        }
    }
    (entries, texels)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_scene_json;

    fn scene(grid: &str, paths: &str, width: f64) -> String {
        format!(
            r#"{{"groovers_scene": 1,
               "camera": {{"eye": [0.5, -1, 1], "target": [0.5, 0.5, 0], "projection": "perspective", "fov_y_deg": 40}},
               "mesh": {{"type": "plane"}},
               "surface": {{"base_material": "m", "materials": {{"m": {{"diffuse": [1, 1, 1]}}}},
                            "profiles": {{"v": {{"points": [[{}, 0], [0, -0.01], [{}, 0]]}}}},
                            "paths": [{paths}], "grid": {grid}}}}}"#,
            -width / 2.0,
            width / 2.0
        )
    }

    #[test]
    fn too_many_cells_are_refused_naming_the_grid() {
        let e = parse_scene_json(&scene("[16384, 16384]", "", 0.02)).unwrap_err();
        assert_eq!(e.path, "surface.grid");
        assert!(e.message.contains("2^24"), "{e}");
        assert!(parse_scene_json(&scene("[4096, 4096]", "", 0.02)).is_ok());
    }

    // Refusing features that cover too many cells takes at least 2^24 cell visits (a debug
    // build spends minutes on that): tests/test_limits.py does it in a release build.

    #[test]
    fn the_exact_count_stops_once_over() {
        let paths = r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v"},
                       {"points": [[0.5, 0.1], [0.5, 0.9]], "profile": "v"}"#;
        let s = parse_scene_json(&scene("[32, 32]", paths, 0.05)).unwrap();
        let shapes: Vec<ProfileShape> = s
            .surface
            .profiles
            .iter()
            .map(|(_, p)| ProfileShape::new(p))
            .collect();
        let grid = layout_for(&s.surface, &s.mesh);
        let all = exact_lists(&s.surface, &shapes, &grid, 1e-6, |_, _| false);
        let first = exact_lists(&s.surface, &shapes, &grid, 1e-6, |entries, _| entries > 0);
        assert!(0 < first.0 && first.0 < all.0, "{first:?} {all:?}");
    }

    #[test]
    fn the_bound_holds_what_the_bake_packs() {
        let paths = r#"{"points": [[0.1, 0.1], [0.9, 0.5], [0.2, 0.9]], "profile": "v"},
                       {"points": [[0.5, 0.05], [0.5, 0.95]], "profile": "v", "cap": "butt"}"#;
        let s = parse_scene_json(&scene("[64, 48]", paths, 0.05)).unwrap();
        let size = check_bake(&s.surface, &s.mesh).unwrap();
        let baked = crate::BakedSurface::bake(&s.surface, &s.mesh).unwrap();
        assert!(size.entries >= baked.lists.items.len() as u64);
        let width = u64::from(crate::bake::pack::DATA_TEXTURE_WIDTH);
        assert!(size.texels.div_ceil(width) * width >= baked.textures.data_texels.len() as u64);
        let shapes: Vec<ProfileShape> = s
            .surface
            .profiles
            .iter()
            .map(|(_, p)| ProfileShape::new(p))
            .collect();
        let exact = exact_lists(&s.surface, &shapes, &baked.grid, baked.epsilon, |_, _| {
            false
        });
        assert_eq!(exact.0, baked.lists.items.len() as u64);
        assert!(list_texel_bound(size.entries, size.cells) >= exact.1);
        assert!(list_texel_bound(exact.0, size.cells) >= exact.1);
    }

    #[test]
    fn the_list_texel_bound_is_reached_by_its_worst_case() {
        // One entry in each of `cells` lists: one texel each; four in one list: one texel.
        assert_eq!(list_texel_bound(10, 10), 10);
        assert_eq!(list_texel_bound(4, 1), 1);
        assert_eq!(list_texel_bound(5, 2), 2);
        assert_eq!(list_texel_bound(0, 100), 0);
    }

    #[test]
    fn long_diagonals_are_bounded_without_the_exact_count() {
        // Each diagonal's box is the whole 1000 x 1000 grid: 20 of them bound more entries
        // than the format has texels, but their lists' texels (a quarter of that, plus one a
        // cell) fit, so no exact count is needed.
        let paths: Vec<String> = (0..20)
            .map(|i| {
                let d = 0.001 * f64::from(i);
                format!(
                    r#"{{"points": [[0.01, {}], [0.99, {}]], "profile": "v"}}"#,
                    0.01 + d,
                    0.99 - d
                )
            })
            .collect();
        let s = parse_scene_json(&scene("[1000, 1000]", &paths.join(","), 0.002)).unwrap();
        let size = check_bake(&s.surface, &s.mesh).unwrap();
        assert!(!size.exact && size.entries > MAX_DATA_TEXELS, "{size:?}");
    }
}
