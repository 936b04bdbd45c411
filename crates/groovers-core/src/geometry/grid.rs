//! The uniform grid over texture space (paper §3.1) and the exact rasterisation of convex
//! polygons and quarter discs into it, row by row.
//!
//! A shape touches a cell when it overlaps the cell grown by ε on every side. Growing by ε makes
//! a footprint that ends exactly on a cell line appear in both cells, so rounding in the
//! shader's cell walk can never drop a wall that lies on it.

use super::clip::{CapSector, ClipLine, bounds, clipped_x_range, sector_meets_rect};
use crate::scene::GridSpec;
use glam::DVec2;

/// Largest side of an automatically sized grid.
pub const MAX_AUTO_CELLS: u32 = 4096;

/// Resolution and placement of the grid: cell (i, j) covers
/// [i·cell.x, (i+1)·cell.x] × [j·cell.y, (j+1)·cell.y] of the texture-space rectangle
/// [0, extent.x] × [0, extent.y].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridLayout {
    /// Cells along u.
    pub nx: u32,
    /// Cells along v.
    pub ny: u32,
    /// Size of one cell.
    pub cell: DVec2,
    /// The rectangle the grid covers.
    pub extent: DVec2,
}

impl GridLayout {
    /// Chooses the resolution: `Fixed` as given; `Auto` with cells about `mean_width` wide
    /// (the paper's advice), at least one cell and at most [`MAX_AUTO_CELLS`] per side.
    pub fn resolve(spec: GridSpec, extent: DVec2, mean_width: Option<f64>) -> Self {
        let (nx, ny) = match (spec, mean_width) {
            (GridSpec::Fixed { nx, ny }, _) => (nx, ny),
            (GridSpec::Auto, None) => (1, 1),
            (GridSpec::Auto, Some(w)) => {
                let count = |len: f64| ((len / w).ceil() as u32).clamp(1, MAX_AUTO_CELLS);
                (count(extent.x), count(extent.y))
            }
        };
        Self {
            nx,
            ny,
            cell: extent / DVec2::new(nx as f64, ny as f64),
            extent,
        }
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.nx as usize * self.ny as usize
    }

    /// Index of cell (i, j) in row-major order (rows of constant v).
    pub fn index(&self, i: u32, j: u32) -> usize {
        j as usize * self.nx as usize + i as usize
    }

    /// The closed rectangle of cell (i, j) grown by `eps`: (min corner, max corner).
    pub fn cell_bounds(&self, i: u32, j: u32, eps: f64) -> (DVec2, DVec2) {
        let lo = DVec2::new(i as f64, j as f64) * self.cell;
        (lo - eps, lo + self.cell + eps)
    }

    /// The rows a shape with bounds [lo, hi] may touch (empty when none).
    fn rows(&self, lo: DVec2, hi: DVec2, eps: f64) -> std::ops::RangeInclusive<i64> {
        let row_lo = ((lo.y - eps) / self.cell.y - 1.0).ceil().max(0.0) as i64;
        let row_hi = ((hi.y + eps) / self.cell.y)
            .floor()
            .min(self.ny as f64 - 1.0) as i64;
        row_lo..=row_hi
    }

    /// The columns a shape spanning [lo, hi] in u may touch (empty when none).
    fn columns(&self, lo: f64, hi: f64, eps: f64) -> std::ops::RangeInclusive<i64> {
        let col_lo = ((lo - eps) / self.cell.x - 1.0).ceil().max(0.0) as i64;
        let col_hi = ((hi + eps) / self.cell.x).floor().min(self.nx as f64 - 1.0) as i64;
        col_lo..=col_hi
    }

    /// Every run of cells whose rectangles grown by `eps` overlap the convex `polygon`
    /// (touching counts), as `emit(row, first column, last column)`, one run a row, rows
    /// ascending.
    ///
    /// Row by row: the polygon clipped to the row's band is convex, so the cells it touches in
    /// that row are exactly those whose x-range meets the clipped polygon's x-range (found
    /// without building the clipped polygon, see [`clipped_x_range`]).
    pub fn polygon_spans(&self, polygon: &[DVec2], eps: f64, mut emit: impl FnMut(u32, u32, u32)) {
        if polygon.is_empty() {
            return;
        }
        let (lo, hi) = bounds(polygon);
        for j in self.rows(lo, hi, eps) {
            let band_lo = j as f64 * self.cell.y - eps;
            let band_hi = (j + 1) as f64 * self.cell.y + eps;
            let Some((a, b)) = clipped_x_range(
                polygon,
                &ClipLine {
                    normal: DVec2::Y,
                    offset: band_lo,
                },
                &ClipLine {
                    normal: -DVec2::Y,
                    offset: -band_hi,
                },
            ) else {
                continue;
            };
            let columns = self.columns(a, b, eps);
            if !columns.is_empty() {
                emit(j as u32, *columns.start() as u32, *columns.end() as u32);
            }
        }
    }

    /// Every cell whose rectangle grown by `eps` overlaps the convex `polygon` (touching
    /// counts), in row-major order.
    pub fn cells_touching(&self, polygon: &[DVec2], eps: f64, out: &mut Vec<u32>) {
        self.polygon_spans(polygon, eps, |j, lo, hi| {
            out.extend((lo..=hi).map(|i| self.index(i, j) as u32));
        });
    }

    /// Every cell whose rectangle grown by `eps` overlaps the quarter disc `cap` (touching
    /// counts), as `emit(row, column)` in row-major order: each cell of the disc's bounding box
    /// is clipped by the two lines and kept when the centre is within the radius of what
    /// remains.
    pub fn cap_cells(&self, cap: &CapSector, eps: f64, mut emit: impl FnMut(u32, u32)) {
        let lo = cap.centre - cap.radius;
        let hi = cap.centre + cap.radius;
        let columns = self.columns(lo.x, hi.x, eps);
        for j in self.rows(lo, hi, eps) {
            for i in columns.clone() {
                let (a, b) = self.cell_bounds(i as u32, j as u32, eps);
                if sector_meets_rect(cap, a, b) {
                    emit(j as u32, i as u32);
                }
            }
        }
    }

    /// Every cell whose rectangle grown by `eps` overlaps the quarter disc `cap` (touching
    /// counts), in row-major order.
    pub fn cells_touching_cap(&self, cap: &CapSector, eps: f64, out: &mut Vec<u32>) {
        self.cap_cells(cap, eps, |j, i| out.push(self.index(i, j) as u32));
    }
}

#[cfg(test)]
pub(crate) mod reference {
    //! The rasterisation as it was before its clips were streamed, to test against.

    use super::*;
    use crate::geometry::clip::reference::clip_polygon;

    /// [`GridLayout::polygon_spans`] with both clips of each row built as polygons.
    pub fn polygon_spans(
        grid: &GridLayout,
        polygon: &[DVec2],
        eps: f64,
        mut emit: impl FnMut(u32, u32, u32),
    ) {
        if polygon.is_empty() {
            return;
        }
        let (lo, hi) = bounds(polygon);
        for j in grid.rows(lo, hi, eps) {
            let band_lo = j as f64 * grid.cell.y - eps;
            let band_hi = (j + 1) as f64 * grid.cell.y + eps;
            let clipped = clip_polygon(
                polygon,
                &ClipLine {
                    normal: DVec2::Y,
                    offset: band_lo,
                },
            );
            let clipped = clip_polygon(
                &clipped,
                &ClipLine {
                    normal: -DVec2::Y,
                    offset: -band_hi,
                },
            );
            if clipped.is_empty() {
                continue;
            }
            let (a, b) = bounds(&clipped);
            let columns = grid.columns(a.x, b.x, eps);
            if !columns.is_empty() {
                emit(j as u32, *columns.start() as u32, *columns.end() as u32);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprint_ending_on_a_cell_line_is_listed_on_both_sides() {
        let grid = GridLayout::resolve(GridSpec::Fixed { nx: 4, ny: 4 }, DVec2::ONE, None);
        let square = vec![
            DVec2::new(0.1, 0.3),
            DVec2::new(0.5, 0.3),
            DVec2::new(0.5, 0.4),
            DVec2::new(0.1, 0.4),
        ];
        let mut cells = Vec::new();
        grid.cells_touching(&square, 1e-6, &mut cells);
        // x ∈ [0.1, 0.5] touches columns 0, 1 and (at x = 0.5) 2; y ∈ [0.3, 0.4] is row 1.
        assert_eq!(cells, vec![4, 5, 6]);
        cells.clear();
        grid.cells_touching(&square, 0.0, &mut cells);
        assert_eq!(cells, vec![4, 5, 6], "touching counts even without ε");
    }

    #[test]
    fn auto_grid_follows_mean_width() {
        let g = GridLayout::resolve(GridSpec::Auto, DVec2::new(2.0, 1.0), Some(0.1));
        assert_eq!((g.nx, g.ny), (20, 10));
        let g = GridLayout::resolve(GridSpec::Auto, DVec2::new(2.0, 1.0), None);
        assert_eq!((g.nx, g.ny), (1, 1));
    }

    /// The streamed rasterisation gives the built one's runs on random footprints-like
    /// polygons (thin rotated strips, cut by random lines) over random grids, with and without ε.
    #[test]
    fn polygon_spans_match_the_built_clips() {
        use crate::geometry::clip::clip_polygon;
        use rand::{Rng, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(5);
        for round in 0..20_000 {
            let grid = GridLayout::resolve(
                GridSpec::Fixed {
                    nx: rng.random_range(1..60),
                    ny: rng.random_range(1..60),
                },
                DVec2::new(rng.random_range(0.5..2.0), rng.random_range(0.5..2.0)),
                None,
            );
            let a = DVec2::new(rng.random_range(-0.2..2.2), rng.random_range(-0.2..2.2));
            let d = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                .normalize_or(DVec2::X);
            let (l, w) = (rng.random_range(0.0..0.6), rng.random_range(0.0..0.1));
            let mut polygon: crate::geometry::clip::Polygon = [
                a - d.perp() * w,
                a + d * l - d.perp() * w,
                a + d * l + d.perp() * w,
                a + d.perp() * w,
            ]
            .into_iter()
            .collect();
            for _ in 0..rng.random_range(0..3) {
                let n = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                    .normalize_or(DVec2::Y);
                let through = a + d * rng.random_range(-0.1..0.7);
                polygon = clip_polygon(&polygon, &ClipLine::through(through, n));
            }
            // Polygons on cell lines, where ε decides.
            if round % 5 == 0 {
                for p in &mut polygon {
                    *p = (*p / grid.cell).round() * grid.cell;
                }
            }
            let eps = [0.0, 1e-6, 1e-3][round % 3];
            let (mut got, mut expected) = (Vec::new(), Vec::new());
            grid.polygon_spans(&polygon, eps, |j, lo, hi| got.push((j, lo, hi)));
            reference::polygon_spans(&grid, &polygon, eps, |j, lo, hi| expected.push((j, lo, hi)));
            assert_eq!(got, expected, "round {round}");
        }
    }
}
