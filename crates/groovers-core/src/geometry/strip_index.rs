//! Which segments' strips may hold a point, found without testing them all: the T-junction
//! search of [`super::segments`] (DESIGN §3 "intersected ends") asks it for every free end.
//!
//! A segment's strip rectangle is s ∈ [0, L], x ∈ [x_min, x_max], grown by ε. The rectangles
//! are rasterised exactly into a uniform grid over their bounding box (cells about the mean
//! strip width, as the render grid's), so a point's candidates are its cell's list: a superset
//! of the strips that hold it, ascending.

use super::cell_lists::{self, CellLists};
use super::grid::{GridLayout, MAX_AUTO_CELLS};
use crate::scene::GridSpec;
use glam::DVec2;
use rayon::prelude::*;

/// The grid of strip rectangles.
pub struct StripIndex {
    origin: DVec2,
    grid: GridLayout,
    lists: CellLists,
}

/// A segment's strip, all the search needs of it in one place (a cache line and a bit, where
/// the segment itself takes three).
#[derive(Debug, Clone, Copy)]
pub struct Strip {
    /// Start point.
    pub a: DVec2,
    /// Unit direction.
    pub dir: DVec2,
    /// Unit normal to the left of `dir`.
    pub left: DVec2,
    /// Length.
    pub length: f64,
    /// The profile's lateral extent.
    pub x_min: f64,
    /// The profile's lateral extent.
    pub x_max: f64,
    /// The segment's path.
    pub path: u32,
}

impl Strip {
    /// The corners of the strip rectangle grown by `epsilon`.
    fn rectangle(&self, epsilon: f64) -> [DVec2; 4] {
        let at = |t: f64, x: f64| self.a + self.dir * t + self.left * x;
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
        let (s, x) = (self.dir.dot(p - self.a), self.left.dot(p - self.a));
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
        let mean_width =
            (width / strips.len().max(1) as f64).max(extent.max_element() / MAX_AUTO_CELLS as f64);
        let grid = GridLayout::resolve(GridSpec::Auto, extent, Some(mean_width));
        let (lists, _) = cell_lists::build(&grid, strips.len(), |k, spans| {
            let polygon = rect(&strips[k]).map(|p| p - lo);
            grid.polygon_spans(&polygon, 0.0, |j, a, b| spans.list(k, j, a, b));
        });
        Self {
            origin: lo,
            grid,
            lists,
        }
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

    /// Segments whose strip rectangle may contain a point of cell `c`, ascending.
    pub fn candidates(&self, c: usize) -> &[u32] {
        self.lists.cell(c)
    }
}
