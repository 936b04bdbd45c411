//! Which segments' strips may hold a point, found without testing them all: the T-junction
//! search of [`super::segments`] (docs/semantics.md "Intersected end") asks it for every free end.
//!
//! A segment's strip rectangle is s ∈ [0, L], x ∈ [x_min, x_max], grown by ε. The rectangles
//! are rasterised exactly into a uniform grid over their bounding box (cells about the mean
//! strip width, as the render grid's), so a point's candidates are its cell's list: a superset
//! of the strips that hold it, ascending.
//!
//! The index keeps its own copy of the strips, ordered by the cell of their midpoints, and the
//! lists name strips by their place in that copy (still in ascending order of segment): a
//! search that visits the cells in order then reads strips that lie together in memory, where
//! reading them in segment order would miss the cache on nearly every candidate.

use super::buckets::group_by_key;
use super::cell_lists::{self, CellLists};
use super::grid::{GridLayout, MAX_AUTO_CELLS};
use crate::scene::GridSpec;
use glam::DVec2;
use rayon::prelude::*;

/// The most index cells per strip, on average: more only add empty cells to walk.
const CELLS_PER_STRIP: f64 = 4.0;

/// The grid of strip rectangles.
pub struct StripIndex {
    origin: DVec2,
    grid: GridLayout,
    /// Per cell, places in `ordered`.
    lists: CellLists,
    /// The strips, ordered by the cell of their midpoints.
    ordered: Vec<Strip>,
}

/// A segment's strip, all the search needs of it in one place: 64 bytes, one cache line (the
/// segment itself takes four), so its normal is not stored but derived.
#[derive(Debug, Clone, Copy)]
#[repr(align(64))]
pub struct Strip {
    /// Start point.
    pub a: DVec2,
    /// Unit direction.
    pub dir: DVec2,
    /// Length.
    pub length: f64,
    /// The profile's lateral extent.
    pub x_min: f64,
    /// The profile's lateral extent.
    pub x_max: f64,
    /// The segment's path.
    pub path: u32,
    /// The segment's index.
    pub segment: u32,
}

impl Strip {
    /// The unit normal to the left of `dir`: the segment's own `left`, which is `dir.perp()`
    /// (an exact swap and negation, so the same bits).
    pub fn left(&self) -> DVec2 {
        self.dir.perp()
    }

    /// The corners of the strip rectangle grown by `epsilon`.
    fn rectangle(&self, epsilon: f64) -> [DVec2; 4] {
        let at = |t: f64, x: f64| self.a + self.dir * t + self.left() * x;
        let (lo, hi) = (-epsilon, self.length + epsilon);
        [
            at(lo, self.x_min - epsilon),
            at(hi, self.x_min - epsilon),
            at(hi, self.x_max + epsilon),
            at(lo, self.x_max + epsilon),
        ]
    }

    /// The lateral offset x of `p` when `p` lies in the strip rectangle grown by `epsilon`
    /// (s ∈ [−ε, L + ε], x ∈ [x_min − ε, x_max + ε]).
    pub fn lateral_within(&self, p: DVec2, epsilon: f64) -> Option<f64> {
        let (s, x) = (self.dir.dot(p - self.a), self.left().dot(p - self.a));
        let within = s >= -epsilon
            && s <= self.length + epsilon
            && x >= self.x_min - epsilon
            && x <= self.x_max + epsilon;
        within.then_some(x)
    }
}

impl StripIndex {
    /// Indexes `strips`, each grown by `epsilon`.
    pub fn new(strips: &[Strip], epsilon: f64) -> Self {
        let rect = |s: &Strip| s.rectangle(epsilon);
        let (mut lo, mut hi) = strips
            .par_iter()
            .map(|s| {
                rect(s).iter().fold(
                    (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                    |(lo, hi), p| (lo.min(*p), hi.max(*p)),
                )
            })
            .reduce(
                || (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(a, b), (c, d)| (a.min(c), b.max(d)),
            );
        // Summed in segment order: the mean decides the grid, so it must not depend on threads.
        let mut width = 0.0;
        for s in strips {
            width += s.x_max - s.x_min;
        }
        if strips.is_empty() {
            lo = DVec2::ZERO;
            hi = DVec2::ONE;
        }
        let extent = (hi - lo).max(DVec2::splat(epsilon));
        // Cells about the mean strip width, but no more than CELLS_PER_STRIP per strip: a few
        // narrow strips (or none) would otherwise ask for up to 4096 x 4096 cells, whose
        // offsets alone cost a bare plane's bake most of a second. Cells only bound the
        // candidates; the search's answer does not depend on them.
        let fewest_cells_side =
            (extent.x * extent.y / (CELLS_PER_STRIP * strips.len().max(1) as f64)).sqrt();
        let mean_width = (width / strips.len().max(1) as f64)
            .max(extent.max_element() / MAX_AUTO_CELLS as f64)
            .max(fewest_cells_side);
        let grid = GridLayout::resolve(GridSpec::Auto, extent, Some(mean_width));
        let lists = cell_lists::build(&grid, strips.len(), |k, spans| {
            let polygon = rect(&strips[k]).map(|p| p - lo);
            grid.polygon_spans(&polygon, 0.0, |j, a, b| spans.list(k, j, a, b));
        })
        .lists;
        let mut index = Self {
            origin: lo,
            grid,
            lists,
            ordered: Vec::new(),
        };
        // (cell of the midpoint, segment), grouped by cell: the order of the copy. The counting
        // sort is stable, so within a cell the segments stay ascending, as sorting by (cell,
        // segment) orders them, in time linear in the strips (a comparison sort was n log n).
        let cells: Vec<(u32, u32)> = strips
            .par_iter()
            .enumerate()
            .map(|(k, s)| {
                let mid = s.a + s.dir * (0.5 * s.length);
                (index.cell_of(mid).unwrap_or(0) as u32, k as u32)
            })
            .collect();
        let (_, order) = group_by_key(index.cell_count(), &cells);
        let mut place = vec![0u32; strips.len()];
        for (p, &k) in order.iter().enumerate() {
            place[k as usize] = p as u32;
        }
        index.ordered = order.par_iter().map(|&k| strips[k as usize]).collect();
        index
            .lists
            .items
            .par_iter_mut()
            .for_each(|k| *k = place[*k as usize]);
        index
    }

    /// The cell of the index holding `p`, or `None` when `p` lies outside every strip's
    /// bounding box.
    pub fn cell_of(&self, p: DVec2) -> Option<usize> {
        let q = (p - self.origin) / self.grid.cell;
        let inside =
            q.x >= 0.0 && q.y >= 0.0 && q.x <= self.grid.nx as f64 && q.y <= self.grid.ny as f64;
        inside.then(|| {
            let i = (q.x as u32).min(self.grid.nx - 1);
            let j = (q.y as u32).min(self.grid.ny - 1);
            self.grid.index(i, j)
        })
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.grid.cell_count()
    }

    /// Index of cell (i, j).
    pub fn cell_index(&self, i: u32, j: u32) -> usize {
        self.grid.index(i, j)
    }

    /// The cell (i, j) holding `p`, or the nearest one when `p` lies outside the grid:
    /// non-decreasing in each coordinate of `p`, so the cells of a box's corners bound those
    /// of every point in it.
    pub fn clamped_cell_xy(&self, p: DVec2) -> (u32, u32) {
        let q = (p - self.origin) / self.grid.cell;
        (
            (q.x.max(0.0) as u32).min(self.grid.nx - 1),
            (q.y.max(0.0) as u32).min(self.grid.ny - 1),
        )
    }

    /// The index of [`Self::clamped_cell_xy`].
    pub fn clamped_cell(&self, p: DVec2) -> usize {
        let (i, j) = self.clamped_cell_xy(p);
        self.grid.index(i, j)
    }

    /// The strips whose rectangle may contain a point of cell `c`, in ascending order of
    /// segment.
    pub fn candidates(&self, c: usize) -> impl Iterator<Item = &Strip> {
        self.lists
            .cell(c)
            .iter()
            .map(|&p| &self.ordered[p as usize])
    }
}
