//! Per-cell lists of items built from the items' rasterised row spans, in parallel and without
//! a vector per item or per cell.
//!
//! The items are rasterised in chunks of consecutive items, each chunk keeping its spans by
//! row; each row is then filled on its own by a counting sort over its cells, reading the chunks
//! in order, so every list comes out ascending. A listing span may carry a tag (one bit per
//! entry, e.g. "this segment has an end near this cell"), decided by the rasteriser while the
//! item is at hand and kept parallel to the entries.

use super::buckets::group_by_key;
use super::grid::GridLayout;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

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
}

/// Columns `lo..=hi` of one row, listing or marked by `item`, with the entries' tag.
#[derive(Debug, Clone, Copy)]
struct Span {
    item: u32,
    lo: u32,
    hi: u32,
    tag: bool,
}

/// What [`build`] makes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Built {
    /// The per-cell lists.
    pub lists: CellLists,
    /// Per cell, whether any item marked it.
    pub marks: Vec<bool>,
    /// Per entry of `lists.items`, the tag of the span that listed it.
    pub tags: Vec<bool>,
}

/// What a chunk of items reported: while rasterising, every listing span in one vector (one
/// growing vector, where one a row would reallocate thousands of small ones), then grouped by
/// row, in report order within each row, by `RowSpans::by_row`. Marks go straight into the
/// shared per-cell flags: marking is an idempotent "or", so it needs neither order nor grouping.
pub struct RowSpans<'a> {
    /// (row, span) of the cells that list an item, in report order.
    list: Vec<(u32, Span)>,
    /// Per cell, whether any item marked it (shared by every chunk).
    marks: &'a [AtomicBool],
    /// Cells per row.
    nx: usize,
}

/// A chunk's listing spans grouped by row, in compressed-row form.
struct ByRow {
    /// `rows + 1` offsets into `list`.
    list_offsets: Vec<u32>,
    /// The listing spans, grouped by row, in report order within each.
    list: Vec<Span>,
}

impl ByRow {
    fn list(&self, row: usize) -> &[Span] {
        &self.list[self.list_offsets[row] as usize..self.list_offsets[row + 1] as usize]
    }
}

impl<'a> RowSpans<'a> {
    fn new(marks: &'a [AtomicBool], nx: usize) -> Self {
        Self {
            list: Vec::new(),
            marks,
            nx,
        }
    }

    /// Lists `item` in columns `lo..=hi` of `row`. An item's spans must not overlap (each cell
    /// lists an item once), and items must report in ascending order.
    pub fn list(&mut self, item: usize, row: u32, lo: u32, hi: u32) {
        self.list_tagged(item, row, lo, hi, false);
    }

    /// As [`RowSpans::list`], with every entry of the span tagged `tag`.
    pub fn list_tagged(&mut self, item: usize, row: u32, lo: u32, hi: u32, tag: bool) {
        self.list.push((
            row,
            Span {
                item: item as u32,
                lo,
                hi,
                tag,
            },
        ));
    }

    /// Marks columns `lo..=hi` of `row` (overlaps allowed).
    pub fn mark(&mut self, row: u32, lo: u32, hi: u32) {
        let first = row as usize * self.nx;
        for flag in &self.marks[first + lo as usize..=first + hi as usize] {
            flag.store(true, Ordering::Relaxed);
        }
    }

    /// The listing spans grouped by row.
    fn by_row(self, rows: u32) -> ByRow {
        let (list_offsets, list) = group_by_key(rows as usize, &self.list);
        ByRow { list_offsets, list }
    }
}

/// Items per chunk: large enough that the per-row vectors of a chunk are few beside its spans.
const CHUNK: usize = 8192;

/// The lists of `count` items over `grid`, per cell whether any item marked it, and per entry
/// its tag. `rasterise(k, spans)` reports item k's spans; it is called once per item, from
/// several threads.
pub fn build(
    grid: &GridLayout,
    count: usize,
    rasterise: impl Fn(usize, &mut RowSpans) + Sync,
) -> Built {
    let nx = grid.nx as usize;
    let shared_marks: Vec<AtomicBool> = (0..grid.cell_count())
        .into_par_iter()
        .map(|_| AtomicBool::new(false))
        .collect();
    let chunks: Vec<ByRow> = (0..count.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut spans = RowSpans::new(&shared_marks, nx);
            for k in c * CHUNK..((c + 1) * CHUNK).min(count) {
                rasterise(k, &mut spans);
            }
            spans.by_row(grid.ny)
        })
        .collect();

    let row_totals: Vec<usize> = (0..grid.ny as usize)
        .into_par_iter()
        .map(|j| {
            chunks
                .iter()
                .flat_map(|c| c.list(j))
                .map(|s| (s.hi - s.lo + 1) as usize)
                .sum()
        })
        .collect();
    let total: usize = row_totals.iter().sum();

    // Disjoint per-row pieces of the outputs, so that rows fill in parallel.
    let mut items = vec![0u32; total];
    let mut tags = vec![false; total];
    let mut offsets = vec![0u32; grid.cell_count() + 1];
    let mut rows = Vec::with_capacity(grid.ny as usize);
    {
        let (mut items_rest, mut tags_rest, mut ends_rest) =
            (&mut items[..], &mut tags[..], &mut offsets[1..]);
        let mut base = 0usize;
        for (j, &n) in row_totals.iter().enumerate() {
            let (row_items, i_rest) = items_rest.split_at_mut(n);
            let (row_tags, t_rest) = tags_rest.split_at_mut(n);
            let (row_ends, e_rest) = ends_rest.split_at_mut(nx);
            rows.push((j, base, row_items, row_tags, row_ends));
            (items_rest, tags_rest, ends_rest) = (i_rest, t_rest, e_rest);
            base += n;
        }
    }
    rows.into_par_iter()
        .for_each(|(j, base, row_items, row_tags, row_ends)| {
            let mut cursor = vec![0u32; nx];
            for s in chunks.iter().flat_map(|c| c.list(j)) {
                for i in s.lo..=s.hi {
                    cursor[i as usize] += 1;
                }
            }
            let mut start = 0u32;
            for (i, c) in cursor.iter_mut().enumerate() {
                let n = *c;
                *c = start;
                start += n;
                row_ends[i] = (base as u32) + start;
            }
            for s in chunks.iter().flat_map(|c| c.list(j)) {
                for i in s.lo..=s.hi {
                    let at = cursor[i as usize] as usize;
                    row_items[at] = s.item;
                    row_tags[at] = s.tag;
                    cursor[i as usize] += 1;
                }
            }
        });
    let marks = shared_marks
        .into_par_iter()
        .map(AtomicBool::into_inner)
        .collect();
    Built {
        lists: CellLists { offsets, items },
        marks,
        tags,
    }
}
