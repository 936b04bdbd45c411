//! The one rasterisation of the segments' footprints (paper §3.1): per cell, the segments it
//! lists, its flags and its height range.
//!
//! A cell lists exactly the segments whose footprint (docs/semantics.md "The surface": the strip between the
//! segment's clip lines and its round caps' quarter discs, everything it can classify as other
//! than NONE) overlaps the cell grown by ε. The same pass marks the cells an end zone touches
//! (the part of a footprint within the mitre reach of an end line, and the caps), which are
//! SPECIAL.

use super::end_cells;
use super::pack::cell_flags;
use crate::geometry::cell_lists::{self, CellLists};
use crate::geometry::clip::{ClipLine, clip_polygon};
use crate::geometry::grid::GridLayout;
use crate::geometry::profile::ProfileShape;
use crate::geometry::segments::{Footprint, MITRE_LIMIT, Segment, footprint};
use rayon::prelude::*;
use smallvec::SmallVec;

/// What the grid texture holds per cell, before packing.
#[derive(Debug, Clone, PartialEq)]
pub struct Cells {
    /// Per cell, the segments it lists, ascending.
    pub lists: CellLists,
    /// Per cell, [`cell_flags`] SPECIAL and CROSSING.
    pub flags: Vec<u32>,
    /// Per cell, the highest and lowest profile height of its segments (0 when none is above
    /// or below the base).
    pub heights: Vec<(f32, f32)>,
    /// Per entry of `lists.items`, whether its segment has an end near the cell
    /// ([`end_cells`]).
    pub near_ends: Vec<bool>,
}

/// Runs of cells (row, first column, last column): a footprint's strip has one a row, rarely
/// more than a few dozen, so inline.
type Runs = SmallVec<[(u32, u32, u32); 32]>;

/// Cells of a footprint's caps, (row, column): few, so inline.
type CapCells = SmallVec<[(u32, u32); 32]>;

/// What [`list_footprint`] found: the runs of the strip polygon, and the cells of the caps.
pub struct Touched {
    /// The polygon's runs, one a row.
    pub polygon: Runs,
    /// The caps' cells.
    pub caps: CapCells,
}

/// Reports, as disjoint runs `list(row, first column, last column)` in ascending order, every
/// cell the footprint `f` touches (grown by `eps`), and returns the cells touched, by part.
pub fn list_footprint(
    grid: &GridLayout,
    f: &Footprint,
    eps: f64,
    mut list: impl FnMut(u32, u32, u32),
) -> Touched {
    let mut touched = Touched {
        polygon: Runs::new(),
        caps: CapCells::new(),
    };
    grid.polygon_spans(&f.polygon, eps, |j, lo, hi| {
        touched.polygon.push((j, lo, hi))
    });
    for cap in &f.caps {
        grid.cap_cells(cap, eps, |j, i| touched.caps.push((j, i)));
    }
    if touched.caps.is_empty() {
        // One run a row, rows ascending: nothing to merge.
        for &(j, lo, hi) in &touched.polygon {
            list(j, lo, hi);
        }
        return touched;
    }
    // The caps overlap the strip and each other: merge into disjoint runs.
    let mut cells: SmallVec<[(u32, u32); 64]> = touched.caps.iter().copied().collect();
    for &(j, lo, hi) in &touched.polygon {
        cells.extend((lo..=hi).map(|i| (j, i)));
    }
    cells.sort_unstable();
    cells.dedup();
    let mut run: Option<(u32, u32, u32)> = None;
    for &(j, i) in &cells {
        run = match run {
            Some((rj, lo, hi)) if rj == j && hi + 1 == i => Some((rj, lo, i)),
            Some((rj, lo, hi)) => {
                list(rj, lo, hi);
                Some((j, i, i))
            }
            None => Some((j, i, i)),
        };
    }
    if let Some((j, lo, hi)) = run {
        list(j, lo, hi);
    }
    touched
}

/// Rasterises every segment's footprint once: lists, flags and height ranges of all cells, and
/// which entries have their segment's end near the cell (decided here, with the segment at
/// hand, rather than by a pass over the finished lists that reads a segment per entry).
pub fn rasterise(
    grid: &GridLayout,
    segments: &[Segment],
    shapes: &[ProfileShape],
    eps: f64,
) -> Cells {
    let margin = end_cells::MARGIN_EPSILONS * eps;
    let built = cell_lists::build(grid, segments.len(), |k, spans| {
        let s = &segments[k];
        let shape = &shapes[s.profile];
        let f = footprint(s, shape.x_min, shape.x_max);
        let ends = end_cells::NearEnds::new(s, shape, margin);
        let touched = list_footprint(grid, &f, eps, |j, lo, hi| {
            end_cells::split_by_nearness(grid, &ends, j, lo, hi, |a, b, near| {
                spans.list_tagged(k, j, a, b, near)
            })
        });
        // The end zones: the footprint within the mitre reach r of each end line.
        let r = MITRE_LIMIT * shape.x_min.abs().max(shape.x_max.abs());
        let near_start = ClipLine {
            normal: -s.dir,
            offset: -s.dir.dot(s.a) - r,
        };
        let near_end = ClipLine {
            normal: s.dir,
            offset: s.dir.dot(s.b) - r,
        };
        for line in [near_start, near_end] {
            if f.polygon.iter().all(|&p| line.distance(p) >= 0.0) {
                // The clip would return the polygon itself, vertex for vertex: its runs are
                // the strip's own.
                for &(j, lo, hi) in &touched.polygon {
                    spans.mark(j, lo, hi);
                }
                continue;
            }
            let zone = clip_polygon(&f.polygon, &line);
            grid.polygon_spans(&zone, eps, |j, lo, hi| spans.mark(j, lo, hi));
        }
        for &(j, i) in &touched.caps {
            spans.mark(j, i, i);
        }
    });

    // Per segment what the per-cell figures need, together, so that a cell reads one array:
    // its path and profile in 8 bytes (each entry reads its segment's at random, so the array
    // should stay small enough for the cache), the heights from the profiles' (a few).
    let per_segment: Vec<(u32, u32)> = segments
        .par_iter()
        .map(|s| (s.path as u32, s.profile as u32))
        .collect();
    let heights_of: Vec<(f32, f32)> = shapes
        .iter()
        .map(|shape| (shape.y_max as f32, shape.y_min as f32))
        .collect();
    let (lists, special) = (built.lists, built.marks);
    let (flags, heights) = (0..grid.cell_count())
        .into_par_iter()
        .map(|c| {
            let items = lists.cell(c);
            let first = items.first().map(|&k| per_segment[k as usize].0);
            // One read of each entry's segment for both figures; the heights folded in list
            // order from (0, 0), as they always were.
            let (mut mixed, mut range) = (false, (0.0f32, 0.0f32));
            for &k in items {
                let (path, profile) = per_segment[k as usize];
                mixed |= Some(path) != first;
                let (y_max, y_min) = heights_of[profile as usize];
                range = (range.0.max(y_max), range.1.min(y_min));
            }
            let mut flag = if mixed { cell_flags::CROSSING } else { 0 };
            if special[c] {
                flag |= cell_flags::SPECIAL;
            }
            (flag, range)
        })
        .unzip();
    Cells {
        lists,
        flags,
        heights,
        near_ends: built.tags,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::clip::CapSector;
    use crate::geometry::segments::{End, EndKind, mitre_bisector};
    use crate::scene::{Cap, GridSpec, Perturb};
    use glam::DVec2;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    /// Brute force: clip the footprint's polygon to each grown cell rectangle, and test each
    /// cap against each cell by dense sampling of the cell's boundary and interior.
    fn brute_force(grid: &GridLayout, f: &Footprint, eps: f64) -> Vec<u32> {
        let poly = &f.polygon;
        let mut out = Vec::new();
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let (lo, hi) = grid.cell_bounds(i, j, eps);
                let mut p = poly.clone();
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
            scale: None,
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
            let lists = cell_lists::build(&grid, footprints.len(), |k, spans| {
                list_footprint(&grid, &footprints[k], eps, |j, lo, hi| {
                    spans.list(k, j, lo, hi)
                });
            })
            .lists;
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

    /// A surface of random polylines (joins, closed paths, both caps, ends on other paths'
    /// endpoints and inside their strips) over the unit square and a little beyond.
    pub(crate) fn random_surface(paths: usize, seed: u64, grid: GridSpec) -> crate::scene::Surface {
        use crate::scene::{Material, PathFeature, Profile, Surface};
        let mut rng = StdRng::seed_from_u64(seed);
        let mut out: Vec<PathFeature> = Vec::new();
        for _ in 0..paths {
            let mut p = if !out.is_empty() && rng.random_bool(0.3) {
                let o = &out[rng.random_range(0..out.len())];
                let q = if rng.random_bool(0.5) {
                    o.points[0]
                } else {
                    o.points[o.points.len() - 1]
                };
                let jitter = if rng.random_bool(0.5) { 1e-7 } else { 1e-2 };
                q + DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)) * jitter
            } else {
                DVec2::new(rng.random_range(-0.1..1.1), rng.random_range(-0.1..1.1))
            };
            let mut points = vec![p];
            for _ in 1..rng.random_range(2..6) {
                p += DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU))
                    * rng.random_range(0.01..0.2);
                points.push(p);
            }
            out.push(PathFeature {
                points,
                profile: rng.random_range(0..3),
                material: 0,
                closed: rng.random_bool(0.15),
                cap: if rng.random_bool(0.5) {
                    Cap::Round
                } else {
                    Cap::Butt
                },
                perturb: Perturb::NONE,
            });
        }
        let material = Material {
            diffuse: glam::DVec3::ONE,
            specular: glam::DVec3::ZERO,
            shininess: 1.0,
        };
        let profile = |points: &[[f64; 2]]| Profile {
            points: points.iter().map(|&p| DVec2::from(p)).collect(),
            facet_materials: vec![None; points.len() - 1],
        };
        Surface {
            base_material: 0,
            materials: vec![("m".into(), material)],
            profiles: vec![
                (
                    "v".into(),
                    profile(&[[-0.01, 0.0], [0.0, -0.01], [0.01, 0.0]]),
                ),
                (
                    "ridge".into(),
                    profile(&[[-0.004, 0.0], [0.0, 0.003], [0.006, 0.0]]),
                ),
                (
                    "mixed".into(),
                    profile(&[[-0.02, 0.0], [-0.01, 0.005], [0.0, -0.004], [0.015, 0.0]]),
                ),
            ],
            paths: out,
            grid,
        }
    }

    /// Per cell: the segments it lists, its flags, its height range.
    type PerCell = (Vec<Vec<u32>>, Vec<u32>, Vec<(f32, f32)>);

    /// The straightforward bake of the cells: each footprint's cells collected, sorted and
    /// pushed onto per-cell vectors in segment order; each end zone and cap marked on its own.
    fn reference(
        grid: &GridLayout,
        segments: &[Segment],
        shapes: &[ProfileShape],
        eps: f64,
    ) -> PerCell {
        let mut lists = vec![Vec::new(); grid.cell_count()];
        let mut flags = vec![0u32; grid.cell_count()];
        for (k, s) in segments.iter().enumerate() {
            let shape = &shapes[s.profile];
            let f = footprint(s, shape.x_min, shape.x_max);
            let mut cells = Vec::new();
            grid.cells_touching(&f.polygon, eps, &mut cells);
            for cap in &f.caps {
                grid.cells_touching_cap(cap, eps, &mut cells);
            }
            cells.sort_unstable();
            cells.dedup();
            for c in cells {
                lists[c as usize].push(k as u32);
            }
            let r = MITRE_LIMIT * shape.x_min.abs().max(shape.x_max.abs());
            let mut special = Vec::new();
            for line in [
                ClipLine {
                    normal: -s.dir,
                    offset: -s.dir.dot(s.a) - r,
                },
                ClipLine {
                    normal: s.dir,
                    offset: s.dir.dot(s.b) - r,
                },
            ] {
                grid.cells_touching(&clip_polygon(&f.polygon, &line), eps, &mut special);
            }
            for cap in &f.caps {
                grid.cells_touching_cap(cap, eps, &mut special);
            }
            for c in special {
                flags[c as usize] |= cell_flags::SPECIAL;
            }
        }
        let mut heights = Vec::new();
        for (c, items) in lists.iter().enumerate() {
            let paths: Vec<usize> = items.iter().map(|&k| segments[k as usize].path).collect();
            if paths.iter().any(|&p| p != paths[0]) {
                flags[c] |= cell_flags::CROSSING;
            }
            let (mut hi, mut lo) = (0.0f32, 0.0f32);
            for &k in items {
                let shape = &shapes[segments[k as usize].profile];
                hi = hi.max(shape.y_max as f32);
                lo = lo.min(shape.y_min as f32);
            }
            heights.push((hi, lo));
        }
        (lists, flags, heights)
    }

    #[test]
    fn one_pass_matches_the_straightforward_bake() {
        use crate::geometry::segments::build_segments;
        let cases = [
            (40, GridSpec::Fixed { nx: 1, ny: 1 }),
            (300, GridSpec::Fixed { nx: 7, ny: 5 }),
            (300, GridSpec::Auto),
            // More segments than a chunk holds, so that rows merge several chunks.
            (3000, GridSpec::Fixed { nx: 60, ny: 40 }),
        ];
        for (seed, (paths, spec)) in cases.into_iter().enumerate() {
            let surface = random_surface(paths, seed as u64, spec);
            let shapes: Vec<ProfileShape> = surface
                .profiles
                .iter()
                .map(|(_, p)| ProfileShape::new(p))
                .collect();
            let strips: Vec<(f64, f64)> = shapes.iter().map(|s| (s.x_min, s.x_max)).collect();
            let eps = 1e-6;
            let segments = build_segments(&surface, &strips, eps);
            let grid = GridLayout::resolve(spec, DVec2::ONE, Some(0.02));
            let got = rasterise(&grid, &segments, &shapes, eps);
            let (lists, flags, heights) = reference(&grid, &segments, &shapes, eps);
            for (c, list) in lists.iter().enumerate() {
                assert_eq!(
                    got.lists.cell(c),
                    &list[..],
                    "case {seed}: list of cell {c}"
                );
            }
            assert_eq!(got.flags, flags, "case {seed}: flags");
            assert_eq!(got.heights, heights, "case {seed}: heights");
            assert!(
                flags.iter().any(|f| f & cell_flags::SPECIAL != 0)
                    && (paths < 300 || flags.iter().any(|f| f & cell_flags::CROSSING != 0)),
                "case {seed}: the surface exercises the flags"
            );
        }
    }
}
