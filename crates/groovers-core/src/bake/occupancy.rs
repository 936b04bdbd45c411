//! Which parts of each grid cell hold anything: 8 × 8 sub-cells a cell, one bit each.
//!
//! The renderer's first pass finishes a pixel at once when its ray enters the slab over bare
//! base (docs/performance.md). A whole empty cell says so for every point in it; the sub-cell
//! bits say it for the parts of a non-empty cell that no footprint comes near, which on a sparse
//! surface is most of the area around each feature. A sub-cell's bit is set when any
//! segment's footprint comes within [`PAD_EPSILONS`] ε of it, so a clear bit promises that
//! every point of the sub-cell is farther than the tracer's event tolerance (ε) from every
//! feature, with room for the shader's f32 rounding of which sub-cell a point is in.

use super::BakedSurface;
use crate::geometry::grid::GridLayout;
use crate::geometry::segments::footprint;

/// Sub-cells per cell side.
pub const SUB_CELLS: u32 = 8;

/// How far, in ε, a footprint reaches into the sub-cells around it.
pub const PAD_EPSILONS: f64 = 4.0;

/// Per cell (row-major, as the grid texture), its 64 sub-cell bits: bit `8·j + i` of the pair
/// (low word first) is sub-cell (i, j), i along u, j along v.
pub fn occupancy(baked: &BakedSurface) -> Vec<[u32; 2]> {
    let grid = &baked.grid;
    let fine = GridLayout {
        nx: grid.nx * SUB_CELLS,
        ny: grid.ny * SUB_CELLS,
        cell: grid.cell / SUB_CELLS as f64,
        extent: grid.extent,
    };
    let mut bits = vec![[0u32; 2]; grid.cell_count()];
    let pad = PAD_EPSILONS * baked.epsilon;
    for s in &baked.segments {
        let shape = &baked.shapes[s.profile];
        let f = footprint(s, shape.x_min, shape.x_max);
        let mut set = |fj: u32, fi: u32| {
            let cell = grid.index(fi / SUB_CELLS, fj / SUB_CELLS);
            let bit = (fj % SUB_CELLS) * SUB_CELLS + fi % SUB_CELLS;
            bits[cell][(bit / 32) as usize] |= 1 << (bit % 32);
        };
        fine.polygon_spans(&f.polygon, pad, |fj, first, last| {
            for fi in first..=last {
                set(fj, fi);
            }
        });
        for cap in &f.caps {
            fine.cap_cells(cap, pad, &mut set);
        }
    }
    bits
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_scene_json;
    use crate::scene::Mesh;

    fn baked(paths: &str) -> BakedSurface {
        let json = format!(
            r#"{{"groovers_scene": 1, "camera": {{"eye": [0.5, -0.5, 2], "target": [0.5, 0.5, 0], "projection": "perspective", "fov_y_deg": 40}},
               "mesh": {{"type": "plane", "size": [1, 1]}},
               "surface": {{"base_material": "m", "materials": {{"m": {{"diffuse": [1, 1, 1]}}}},
                 "profiles": {{"v": {{"points": [[-0.01, 0], [0, -0.01], [0.01, 0]]}}}},
                 "paths": [{paths}], "grid": [10, 10]}}}}"#
        );
        let scene = parse_scene_json(&json).expect("a valid scene");
        BakedSurface::bake(
            &scene.surface,
            &Mesh::Plane {
                size: glam::DVec2::ONE,
            },
        )
        .expect("bakes")
    }

    #[test]
    fn a_bare_surface_is_empty_everywhere() {
        assert!(occupancy(&baked("")).iter().all(|b| *b == [0, 0]));
    }

    #[test]
    fn bits_cover_the_strip_and_only_near_it() {
        // A horizontal groove at v = 0.55, |x| ≤ 0.01: sub-cells are 0.0125 tall, so the strip
        // [0.54, 0.56] touches sub-rows 3 (0.5375–0.55) and 4 (0.55–0.5625) of cell row 5.
        let b = baked(r#"{"points": [[0.2, 0.55], [0.8, 0.55]], "profile": "v", "cap": "butt"}"#);
        let cell = b.grid.index(5, 5);
        let row = |bits: [u32; 2], j: u32| (bits[(j / 4) as usize] >> ((j % 4) * 8)) & 0xff;
        for j in 0..8 {
            let expected = if j == 3 || j == 4 { 0xff } else { 0 };
            assert_eq!(row(occupancy(&b)[cell], j), expected, "sub-row {j}");
        }
        // Cells the groove does not reach have no bits.
        assert_eq!(occupancy(&b)[b.grid.index(5, 2)], [0, 0]);
    }
}
