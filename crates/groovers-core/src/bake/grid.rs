//! The uniform grid over texture space and which segments each cell lists (paper §3.1).
//!
//! A cell lists exactly the segments whose footprint (docs/semantics.md: the strip between the
//! segment's clip lines, everything it can classify as other than NONE) overlaps the cell grown
//! by ε on every side. Growing by ε makes a footprint that ends exactly on a cell line appear in
//! both cells, so rounding in the shader's cell walk can never drop a wall that lies on it.

use crate::geometry::segments::{CapSector, ClipLine, Footprint, clip_polygon};
use crate::scene::GridSpec;
use glam::DVec2;
use rayon::prelude::*;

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

    /// Every cell whose rectangle grown by `eps` overlaps the convex `polygon` (touching
    /// counts), in row-major order.
    ///
    /// Row by row: the polygon clipped to the row's band is convex, so the cells it touches in
    /// that row are exactly those whose x-range meets the clipped polygon's x-range.
    pub fn cells_touching(&self, polygon: &[DVec2], eps: f64, out: &mut Vec<u32>) {
        if polygon.is_empty() {
            return;
        }
        let (lo, hi) = bounds(polygon);
        let row_lo = ((lo.y - eps) / self.cell.y - 1.0).ceil().max(0.0) as i64;
        let row_hi = ((hi.y + eps) / self.cell.y)
            .floor()
            .min(self.ny as f64 - 1.0) as i64;
        for j in row_lo..=row_hi {
            let band_lo = j as f64 * self.cell.y - eps;
            let band_hi = (j + 1) as f64 * self.cell.y + eps;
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
            let col_lo = ((a.x - eps) / self.cell.x - 1.0).ceil().max(0.0) as i64;
            let col_hi = ((b.x + eps) / self.cell.x)
                .floor()
                .min(self.nx as f64 - 1.0) as i64;
            for i in col_lo..=col_hi {
                out.push(self.index(i as u32, j as u32) as u32);
            }
        }
    }
}

impl GridLayout {
    /// Every cell whose rectangle grown by `eps` overlaps the quarter disc `cap` (touching
    /// counts), in row-major order: each cell of the disc's bounding box is clipped by the two
    /// lines and kept when the centre is within the radius of what remains.
    pub fn cells_touching_cap(&self, cap: &CapSector, eps: f64, out: &mut Vec<u32>) {
        let lo = cap.centre - cap.radius;
        let hi = cap.centre + cap.radius;
        let col_lo = ((lo.x - eps) / self.cell.x - 1.0).ceil().max(0.0) as i64;
        let col_hi = ((hi.x + eps) / self.cell.x)
            .floor()
            .min(self.nx as f64 - 1.0) as i64;
        let row_lo = ((lo.y - eps) / self.cell.y - 1.0).ceil().max(0.0) as i64;
        let row_hi = ((hi.y + eps) / self.cell.y)
            .floor()
            .min(self.ny as f64 - 1.0) as i64;
        for j in row_lo..=row_hi {
            for i in col_lo..=col_hi {
                let (a, b) = self.cell_bounds(i as u32, j as u32, eps);
                if sector_meets_rect(cap, a, b) {
                    out.push(self.index(i as u32, j as u32) as u32);
                }
            }
        }
    }

    /// Every cell a footprint touches, ascending and without repeats.
    pub fn cells_touching_footprint(&self, footprint: &Footprint, eps: f64) -> Vec<u32> {
        let mut cells = Vec::new();
        self.cells_touching(&footprint.polygon, eps, &mut cells);
        for cap in &footprint.caps {
            self.cells_touching_cap(cap, eps, &mut cells);
        }
        cells.sort_unstable();
        cells.dedup();
        cells
    }
}

/// Whether the quarter disc `cap` and the closed rectangle [lo, hi] share a point.
pub fn sector_meets_rect(cap: &CapSector, lo: DVec2, hi: DVec2) -> bool {
    let rect = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)];
    let part = clip_polygon(&clip_polygon(&rect, &cap.past_end), &cap.side);
    !part.is_empty() && distance_to_convex(cap.centre, &part) <= cap.radius
}

/// Distance from `p` to a convex polygon (0 inside).
fn distance_to_convex(p: DVec2, polygon: &[DVec2]) -> f64 {
    let n = polygon.len();
    let mut inside = n >= 3;
    let mut best = f64::INFINITY;
    let orientation = (0..n)
        .map(|i| {
            (polygon[(i + 1) % n] - polygon[i])
                .perp_dot(polygon[(i + 2) % n] - polygon[(i + 1) % n])
        })
        .sum::<f64>()
        .signum();
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        let ab = b - a;
        let t = if ab.length_squared() > 0.0 {
            ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        best = best.min(p.distance(a + ab * t));
        if ab.perp_dot(p - a) * orientation < 0.0 {
            inside = false;
        }
    }
    if inside { 0.0 } else { best }
}

/// Axis-aligned bounds of a point set.
pub fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    points
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        })
}

/// Per-cell lists of item indices in compressed-row form: cell c lists
/// `items[offsets[c]..offsets[c + 1]]`, ascending.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CellLists {
    /// `cell_count + 1` offsets into `items`.
    pub offsets: Vec<u32>,
    /// Item indices, grouped by cell.
    pub items: Vec<u32>,
}

impl CellLists {
    /// The items cell `c` lists.
    pub fn cell(&self, c: usize) -> &[u32] {
        &self.items[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }

    /// Builds the lists from each item's footprint (in parallel over items).
    pub fn build(grid: &GridLayout, footprints: &[Footprint], eps: f64) -> Self {
        let per_item: Vec<Vec<u32>> = footprints
            .par_iter()
            .map(|f| grid.cells_touching_footprint(f, eps))
            .collect();
        // Counting sort by cell keeps each cell's items in ascending (segment) order.
        let mut counts = vec![0u32; grid.cell_count() + 1];
        for cells in &per_item {
            for &c in cells {
                counts[c as usize + 1] += 1;
            }
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let offsets = counts.clone();
        let mut cursor = counts;
        let mut items = vec![0u32; *offsets.last().unwrap() as usize];
        for (item, cells) in per_item.iter().enumerate() {
            for &c in cells {
                items[cursor[c as usize] as usize] = item as u32;
                cursor[c as usize] += 1;
            }
        }
        Self { offsets, items }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::segments::{End, EndKind, Segment, footprint, mitre_bisector};
    use crate::scene::Cap;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    /// Brute force: clip the footprint's polygon to each grown cell rectangle, and test each
    /// cap against each cell by dense sampling of the cell's boundary and interior.
    fn brute_force(grid: &GridLayout, f: &Footprint, eps: f64) -> Vec<u32> {
        let poly = &f.polygon;
        let mut out = Vec::new();
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let (lo, hi) = grid.cell_bounds(i, j, eps);
                let mut p = poly.to_vec();
                for line in [
                    ClipLine {
                        normal: DVec2::X,
                        offset: lo.x,
                    },
                    ClipLine {
                        normal: -DVec2::X,
                        offset: -hi.x,
                    },
                    ClipLine {
                        normal: DVec2::Y,
                        offset: lo.y,
                    },
                    ClipLine {
                        normal: -DVec2::Y,
                        offset: -hi.y,
                    },
                ] {
                    p = clip_polygon(&p, &line);
                }
                let caps = f.caps.iter().any(|c| cap_meets_rect_by_sampling(c, lo, hi));
                if !p.is_empty() || caps {
                    out.push(grid.index(i, j) as u32);
                }
            }
        }
        out
    }

    /// Whether any of a dense lattice of points of [lo, hi], or the point of the rectangle
    /// nearest the centre, lies in the sector (an independent check of `sector_meets_rect`).
    fn cap_meets_rect_by_sampling(c: &CapSector, lo: DVec2, hi: DVec2) -> bool {
        let inside = |p: DVec2| {
            p.distance(c.centre) <= c.radius
                && c.past_end.distance(p) >= 0.0
                && c.side.distance(p) >= 0.0
        };
        if inside(c.centre.clamp(lo, hi)) {
            return true;
        }
        let n = 64;
        (0..=n).any(|a| {
            (0..=n).any(|b| {
                inside(lo + (hi - lo) * DVec2::new(a as f64 / n as f64, b as f64 / n as f64))
            })
        })
    }

    /// Whether a fine sampling of the rectangle's boundary comes within `hair` of the sector.
    fn cap_near_rect_boundary(c: &CapSector, lo: DVec2, hi: DVec2, hair: f64) -> bool {
        let corners = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)];
        let n = 4096;
        (0..4).any(|e| {
            let (a, b) = (corners[e], corners[(e + 1) % 4]);
            (0..=n).any(|i| {
                let p = a + (b - a) * (i as f64 / n as f64);
                p.distance(c.centre) <= c.radius + hair
                    && c.past_end.distance(p) >= -hair
                    && c.side.distance(p) >= -hair
            })
        })
    }

    fn random_segment(rng: &mut StdRng) -> Segment {
        let a = DVec2::new(rng.random_range(-0.1..1.1), rng.random_range(-0.1..1.1));
        let dir = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU));
        let length = rng.random_range(0.001..0.4);
        let b = a + dir * length;
        let free = |p: DVec2, n: DVec2| End {
            kind: EndKind::Free(Cap::Butt),
            clip: ClipLine::through(p, n),
        };
        let mut s = Segment {
            path: 0,
            a,
            b,
            dir,
            left: dir.perp(),
            length,
            start: free(a, dir),
            end: free(b, -dir),
            profile: 0,
            material: 0,
        };
        // Half of them get mitred ends against random neighbours.
        if rng.random_bool(0.5) {
            let prev = DVec2::from_angle(rng.random_range(-2.0..2.0)).rotate(dir);
            if let Some(bis) = mitre_bisector(prev, dir) {
                s.start = End {
                    kind: EndKind::Mitre,
                    clip: ClipLine::through(a, bis),
                };
            }
            let next = DVec2::from_angle(rng.random_range(-2.0..2.0)).rotate(dir);
            if let Some(bis) = mitre_bisector(dir, next) {
                s.end = End {
                    kind: EndKind::Mitre,
                    clip: ClipLine::through(b, -bis),
                };
            }
        }
        s
    }

    #[test]
    fn lists_match_brute_force() {
        let mut rng = StdRng::seed_from_u64(7);
        for (nx, ny) in [(1, 1), (7, 5), (23, 31)] {
            let grid = GridLayout::resolve(GridSpec::Fixed { nx, ny }, DVec2::ONE, None);
            let eps = 1e-6;
            let footprints: Vec<Footprint> = (0..300)
                .map(|_| {
                    let s = random_segment(&mut rng);
                    let half = rng.random_range(0.001..0.08);
                    footprint(&s, -half, half * rng.random_range(0.2..1.5))
                })
                .collect();
            let lists = CellLists::build(&grid, &footprints, eps);
            for (k, poly) in footprints.iter().enumerate() {
                let expected = brute_force(&grid, poly, eps);
                if expected
                    .iter()
                    .any(|c| !lists.cell(*c as usize).contains(&(k as u32)))
                {
                    panic!("segment {k} missing from a cell it touches on a {nx}x{ny} grid");
                }
                let got: Vec<u32> = (0..grid.cell_count())
                    .filter(|&c| lists.cell(c).contains(&(k as u32)))
                    .map(|c| c as u32)
                    .collect();
                // Sampling can miss a sliver a cap grazes, never invent one: any cell the exact
                // lists hold beyond it must come within a hair of the cap on a fine sampling.
                for c in got.iter().filter(|c| !expected.contains(c)) {
                    let (lo, hi) = grid.cell_bounds(c % nx, c / nx, eps);
                    let hair = 1e-3 * grid.cell.max_element();
                    assert!(
                        poly.caps
                            .iter()
                            .any(|cap| cap_near_rect_boundary(cap, lo, hi, hair)),
                        "segment {k}: cell {c} listed but not touched"
                    );
                }
            }
        }
    }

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
}
