//! The cell-list entries whose segment has an end near the cell (docs/baked-format.md: such an
//! entry is stored negated).
//!
//! Between its two end lines a straight segment is an infinite prism: a point's class depends on
//! its cross-section coordinates alone, and a ray's events are the profile edges' and the
//! opening walls' (paper §4.2). Only near an end do the end lines, the round caps (§4.4) and the
//! "past the end" tests come in. A segment whose ends are all far from a cell is traced there by
//! that cheaper form of the tests (`feature.wgsl`), which gives the same answers in the cell.
//!
//! What makes it exact: a cell (grown by a margin) lists segment s, and its part inside s's
//! lateral strip is convex. If that part had points on both sides of one of s's end lines, it
//! would cross the line's chord across the strip; if it lay wholly past an end line it could not
//! meet the footprint (which lies inside both lines). So in a cell that no end chord and no round
//! cap of s touches, every point of s's strip lies between both end lines, by at least the
//! margin. What is tested, per entry: whether the cell, grown by the margin, touches an end's
//! chord across the strip (the strip grown laterally by the margin, the chord `margin` thick) or,
//! at a round end, the square around the disc its cap revolves in, grown by the margin. A cheap
//! test first: the cell must overlap, along s's axis, the span of an end (the chord's and the
//! square's extent along the axis), which touching needs. A marked entry that need not be (a
//! rounding at the margin's edge) is safe: it takes the full tests.

use crate::geometry::grid::GridLayout;
use crate::geometry::profile::ProfileShape;
use crate::geometry::segments::{EndKind, Segment};
use crate::scene::Cap;
use glam::DVec2;

/// How far beyond an end a cell still counts as near it, as a multiple of ε: far more than the
/// tracer's ε-sized tolerances and its rounding (a few ulps of the surface's size).
pub const MARGIN_EPSILONS: f64 = 16.0;

/// Splits the run of columns `lo..=hi` of row `j`, cells that list the segment `ends` was made
/// for, into maximal sub-runs of cells equally near one of its ends: `emit(first, last, near)`
/// in ascending order.
pub fn split_by_nearness(
    grid: &GridLayout,
    ends: &NearEnds,
    j: u32,
    lo: u32,
    hi: u32,
    mut emit: impl FnMut(u32, u32, bool),
) {
    let near = |i: u32| {
        let (clo, chi) = grid.cell_bounds(i, j, ends.margin);
        // The spans along the axis reject most cells at the cost of a dot product; the few
        // left are tested against the chords and squares themselves.
        ends.meet(clo, chi) && ends.touches(clo, chi)
    };
    let mut first = lo;
    let mut state = near(lo);
    for i in lo + 1..=hi {
        let n = near(i);
        if n != state {
            emit(first, i - 1, state);
            (first, state) = (i, n);
        }
    }
    emit(first, hi, state);
}

/// What the per-cell tests of one segment read of its ends (see the module's text), worked out
/// once per segment: every cell of its runs is tested against the same chords and squares.
#[derive(Debug, Clone, Copy)]
pub struct NearEnds {
    /// The segment's start point and direction (its axis).
    a: DVec2,
    dir: DVec2,
    /// Along the axis (`dir · (p − a)`), the span near each end: [lo, hi].
    spans: [(f64, f64); 2],
    /// Per end, what [`NearEnds::touches`] tests.
    ends: [EndTest; 2],
    /// How far beyond an end a cell still counts as near it.
    margin: f64,
}

/// One end's shapes for [`NearEnds::touches`].
#[derive(Debug, Clone, Copy)]
struct EndTest {
    /// A round cap: the centre and half side of the square around its disc, grown by the
    /// margin.
    cap: Option<(DVec2, f64)>,
    /// The end line's chord across the strip; `None` when the line runs (nearly) along the
    /// segment, which then bounds it everywhere.
    chord: Option<Chord>,
}

/// The chord p–q of an end line across the strip grown by the margin, `margin` thick.
#[derive(Debug, Clone, Copy)]
struct Chord {
    /// The end line's normal and offset (`normal · X = offset` on it).
    normal: DVec2,
    offset: f64,
    /// The line's direction, `normal.perp()`, and the range of p and q along it.
    tangent: DVec2,
    t_min: f64,
    t_max: f64,
    /// p–q's bounding box grown by |normal| · margin.
    box_lo: DVec2,
    box_hi: DVec2,
}

impl NearEnds {
    /// The ends of `s`, whose profile is `shape`, grown by `margin`.
    pub fn new(s: &Segment, shape: &ProfileShape, margin: f64) -> Self {
        let along = |p: DVec2| s.dir.dot(p - s.a);
        let mut spans = [(f64::INFINITY, f64::NEG_INFINITY); 2];
        let radius = shape.x_min.abs().max(shape.x_max.abs()) + margin;
        let mut ends = [EndTest {
            cap: None,
            chord: None,
        }; 2];
        for (which, end) in [(0, &s.start), (1, &s.end)] {
            let span = &mut spans[which];
            let mut cover = |t: f64| *span = (span.0.min(t), span.1.max(t));
            let n = end.clip.normal;
            match chord(s, n, end.clip.offset, shape, margin) {
                Some(quad) => quad.iter().for_each(|&p| cover(along(p))),
                // A line (nearly) along the segment bounds it everywhere.
                None => {
                    cover(f64::NEG_INFINITY);
                    cover(f64::INFINITY);
                }
            }
            let round = end.kind == EndKind::Free(Cap::Round);
            if round {
                let c = along(s.endpoint(which));
                let e = radius * (s.dir.x.abs() + s.dir.y.abs());
                cover(c - e);
                cover(c + e);
            }
            *span = (span.0 - margin, span.1 + margin);
            let chord = chord_ends(s, n, end.clip.offset, shape, margin).map(|(p, q)| {
                let t = n.perp();
                let (tp, tq) = (t.dot(p), t.dot(q));
                let grow = n.abs() * margin;
                Chord {
                    normal: n,
                    offset: end.clip.offset,
                    tangent: t,
                    t_min: tp.min(tq),
                    t_max: tp.max(tq),
                    box_lo: p.min(q) - grow,
                    box_hi: p.max(q) + grow,
                }
            });
            ends[which] = EndTest {
                cap: round.then(|| (s.endpoint(which), radius)),
                chord,
            };
        }
        Self {
            a: s.a,
            dir: s.dir,
            spans,
            ends,
            margin,
        }
    }

    /// Whether the rectangle [lo, hi] overlaps, along the segment's axis, the span of either
    /// end.
    pub fn meet(&self, lo: DVec2, hi: DVec2) -> bool {
        let centre = self.dir.dot(0.5 * (lo + hi) - self.a);
        let half = 0.5 * (hi - lo);
        let reach = self.dir.x.abs() * half.x + self.dir.y.abs() * half.y;
        self.spans
            .iter()
            .any(|&(a, b)| centre + reach >= a && centre - reach <= b)
    }

    /// Whether the rectangle [lo, hi] touches one of the end chords (grown by the margin) or,
    /// at a round end, the square around its cap's disc: the separating-axis test of two
    /// convex shapes (the rectangle's axes, and the chord's normal and direction).
    pub fn touches(&self, lo: DVec2, hi: DVec2) -> bool {
        let centre = 0.5 * (lo + hi);
        let half = 0.5 * (hi - lo);
        let reach = |axis: DVec2| axis.x.abs() * half.x + axis.y.abs() * half.y;
        for end in &self.ends {
            if let Some((c, r)) = end.cap {
                let d = (c - centre).abs();
                if d.x <= half.x + r && d.y <= half.y + r {
                    return true;
                }
            }
            // On its normal the chord spans offset ± margin, along the line p to q, and its
            // box is p–q's grown by |n| · margin.
            let Some(chord) = &end.chord else {
                return true;
            };
            let n = chord.normal;
            if (n.dot(centre) - chord.offset).abs() > reach(n) + self.margin {
                continue;
            }
            let (t, tc) = (chord.tangent, chord.tangent.dot(centre));
            if chord.t_max < tc - reach(t) || chord.t_min > tc + reach(t) {
                continue;
            }
            if chord.box_hi.cmplt(lo).any() || chord.box_lo.cmpgt(hi).any() {
                continue;
            }
            return true;
        }
        false
    }
}

/// The chord of the end line `normal · p = offset` across s's lateral strip grown by `margin`,
/// as a thin quad (convex, `margin` thick); `None` when the line runs (nearly) along the
/// segment, so that the chord has no bounded length.
fn chord(
    s: &Segment,
    normal: DVec2,
    offset: f64,
    shape: &ProfileShape,
    margin: f64,
) -> Option<[DVec2; 4]> {
    let (p, q) = chord_ends(s, normal, offset, shape, margin)?;
    let n = normal * margin;
    Some([p - n, q - n, q + n, p + n])
}

/// The ends p (at x_min − margin) and q (at x_max + margin) of the end line's chord across s's
/// strip; `None` when the line runs (nearly) along the segment.
fn chord_ends(
    s: &Segment,
    normal: DVec2,
    offset: f64,
    shape: &ProfileShape,
    margin: f64,
) -> Option<(DVec2, DVec2)> {
    let along = normal.dot(s.dir);
    if along.abs() < 1e-9 {
        return None;
    }
    let on_line = |x: f64| {
        let p = s.a + s.left * x;
        p + s.dir * ((offset - normal.dot(p)) / along)
    };
    Some((on_line(shape.x_min - margin), on_line(shape.x_max + margin)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::cells;
    use crate::geometry::cell_lists::CellLists;
    use crate::geometry::clip::ClipLine;
    use crate::geometry::segments::End;
    use crate::scene::GridSpec;

    /// The per-cell test as it was first written, kept as the reference [`NearEnds::touches`]
    /// is checked against: the chords worked out again for every cell.
    fn touches_an_end(
        s: &Segment,
        shape: &ProfileShape,
        margin: f64,
        lo: DVec2,
        hi: DVec2,
    ) -> bool {
        let centre = 0.5 * (lo + hi);
        let half = 0.5 * (hi - lo);
        for (which, end) in [(0, &s.start), (1, &s.end)] {
            if end.kind == EndKind::Free(Cap::Round) {
                let r = shape.x_min.abs().max(shape.x_max.abs()) + margin;
                let d = (s.endpoint(which) - centre).abs();
                if d.x <= half.x + r && d.y <= half.y + r {
                    return true;
                }
            }
            let n = end.clip.normal;
            let Some((p, q)) = chord_ends(s, n, end.clip.offset, shape, margin) else {
                return true;
            };
            let reach = |axis: DVec2| axis.x.abs() * half.x + axis.y.abs() * half.y;
            if (n.dot(centre) - end.clip.offset).abs() > reach(n) + margin {
                continue;
            }
            let t = n.perp();
            let (tp, tq) = (t.dot(p), t.dot(q));
            if tp.max(tq) < t.dot(centre) - reach(t) || tp.min(tq) > t.dot(centre) + reach(t) {
                continue;
            }
            let grow = n.abs() * margin;
            if (p.max(q) + grow).cmplt(lo).any() || (p.min(q) - grow).cmpgt(hi).any() {
                continue;
            }
            return true;
        }
        false
    }

    /// Per cell, whether it lists `s` (its footprint or caps come within ε) and is marked near
    /// an end of `s`.
    fn flags(grid: &GridLayout, s: &Segment, shape: &ProfileShape, eps: f64) -> Vec<bool> {
        let f = crate::geometry::segments::footprint(s, shape.x_min, shape.x_max);
        let mut listing = Vec::new();
        grid.cells_touching(&f.polygon, eps, &mut listing);
        for cap in &f.caps {
            grid.cells_touching_cap(cap, eps, &mut listing);
        }
        let ends = NearEnds::new(s, shape, MARGIN_EPSILONS * eps);
        let mut near = vec![false; grid.cell_count()];
        for c in listing {
            let (i, j) = (c % grid.nx, c / grid.nx);
            let (lo, hi) = grid.cell_bounds(i, j, MARGIN_EPSILONS * eps);
            near[c as usize] = ends.meet(lo, hi) && ends.touches(lo, hi);
        }
        near
    }

    fn shape() -> ProfileShape {
        ProfileShape::new(&crate::scene::Profile {
            points: vec![
                DVec2::new(-0.01, 0.0),
                DVec2::new(0.0, -0.01),
                DVec2::new(0.01, 0.0),
            ],
            facet_materials: vec![None, None],
        })
    }

    fn segment(a: DVec2, b: DVec2, start: EndKind, end: EndKind) -> Segment {
        let dir = (b - a).normalize();
        Segment {
            path: 0,
            a,
            b,
            dir,
            left: dir.perp(),
            length: (b - a).length(),
            start: End {
                kind: start,
                clip: ClipLine::through(a, dir),
            },
            end: End {
                kind: end,
                clip: ClipLine::through(b, -dir),
            },
            profile: 0,
            material: 0,
            scale: None,
        }
    }

    /// Brute force over a dense sampling of each cell: a cell must be flagged where it holds a
    /// point of the footprint (so that it lists the segment) and a point of the strip within
    /// the margin of being past an end line, or a point within the cap radius of a round end.
    fn near_an_end(grid: &GridLayout, s: &Segment, shape: &ProfileShape, margin: f64) -> Vec<bool> {
        let r = shape.x_min.abs().max(shape.x_max.abs());
        let in_cap = |p: DVec2| {
            [(0, &s.start), (1, &s.end)].iter().any(|(w, e)| {
                e.kind == EndKind::Free(Cap::Round) && (p - s.endpoint(*w)).length() <= r
            })
        };
        let in_strip = |p: DVec2| {
            let x = s.lateral(p);
            x >= shape.x_min - margin && x <= shape.x_max + margin
        };
        let inside = |p: DVec2| s.start.clip.distance(p) >= 0.0 && s.end.clip.distance(p) >= 0.0;
        let mut near = vec![false; grid.cell_count()];
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let (lo, hi) = grid.cell_bounds(i, j, 0.0);
                let samples = (0..=24)
                    .flat_map(|a| (0..=24).map(move |b| DVec2::new(a as f64, b as f64) / 24.0))
                    .map(|f| lo + (hi - lo) * f);
                let (mut listed, mut by_an_end) = (false, false);
                for p in samples {
                    listed |= in_cap(p) || (in_strip(p) && inside(p));
                    by_an_end |= in_cap(p)
                        || (in_strip(p)
                            && (s.start.clip.distance(p) < margin
                                || s.end.clip.distance(p) < margin));
                }
                near[grid.index(i, j)] = listed && by_an_end;
            }
        }
        near
    }

    #[test]
    fn every_cell_near_an_end_is_flagged() {
        // Cells smaller than the profile's width, so that a cap's disc reaches past the cells
        // of its end's chord.
        let grid = GridLayout::resolve(GridSpec::Fixed { nx: 64, ny: 64 }, DVec2::ONE, None);
        let shapes = [shape()];
        let eps = 1e-6;
        for (k, (a, b, cap)) in [
            (DVec2::new(0.1, 0.2), DVec2::new(0.9, 0.75), Cap::Round),
            (DVec2::new(0.5, 0.05), DVec2::new(0.5, 0.95), Cap::Butt),
            (DVec2::new(0.93, 0.11), DVec2::new(0.07, 0.4), Cap::Butt),
        ]
        .into_iter()
        .enumerate()
        {
            let s = segment(a, b, EndKind::Free(cap), EndKind::Free(cap));
            check(&grid, &s, &shapes[0], eps, k, 32);
        }
    }

    /// Every cell near an end of `s` is flagged, and at most `most` are.
    fn check(
        grid: &GridLayout,
        s: &Segment,
        shape: &ProfileShape,
        eps: f64,
        k: usize,
        most: usize,
    ) {
        {
            let flags = flags(grid, s, shape, eps);
            let near = near_an_end(grid, s, shape, MARGIN_EPSILONS * eps);
            for c in 0..grid.cell_count() {
                if near[c] {
                    assert!(flags[c], "case {k}: cell {c} is near an end");
                }
            }
            // And the flag stays local: most of the segment's cells are not near an end.
            let flagged = flags.iter().filter(|&&f| f).count();
            assert!(flagged <= most, "case {k}: {flagged} cells flagged");
        }
    }

    #[test]
    fn slanted_end_lines_flag_every_cell_their_chord_crosses() {
        let grid = GridLayout::resolve(GridSpec::Fixed { nx: 16, ny: 16 }, DVec2::ONE, None);
        let shape = shape();
        // A mitre-like line at 40° from the perpendicular, and T-clips 4° and 0.5° off the axis,
        // whose chords across the strip are about 14 and 115 strip widths long.
        for (k, degrees) in [(0, 40.0f64), (1, 86.0), (2, 89.5)] {
            let (a, b) = (DVec2::new(0.2, 0.3), DVec2::new(0.85, 0.62));
            let mut s = segment(a, b, EndKind::Mitre, EndKind::Intersected { by: 0 });
            let turn = DVec2::from_angle(degrees.to_radians());
            s.start.clip = ClipLine::through(a, turn.rotate(s.dir));
            s.end.clip = ClipLine::through(b, turn.rotate(-s.dir));
            check(&grid, &s, &shape, 1e-6, k, 256);
        }
    }

    #[test]
    fn a_line_along_the_segment_flags_its_whole_footprint() {
        let grid = GridLayout::resolve(GridSpec::Fixed { nx: 8, ny: 8 }, DVec2::ONE, None);
        let shapes = [shape()];
        let mut s = segment(
            DVec2::new(0.1, 0.5),
            DVec2::new(0.9, 0.5),
            EndKind::Mitre,
            EndKind::Mitre,
        );
        s.start.clip = ClipLine::through(s.a, s.left);
        let flags = flags(&grid, &s, &shapes[0], 1e-6);
        let row: Vec<bool> = (1..7).map(|i| flags[grid.index(i, 4)]).collect();
        assert!(row.iter().all(|&f| f), "{row:?}");
    }

    #[test]
    fn the_packed_list_negates_exactly_the_entries_near_an_end() {
        let json = r#"{"groovers_scene": 1, "camera": {"eye": [0.5, -0.5, 2], "target": [0.5, 0.5, 0], "projection": "perspective", "fov_y_deg": 40},
           "mesh": {"type": "plane", "size": [1, 1]},
           "surface": {"base_material": "m", "materials": {"m": {"diffuse": [1, 1, 1]}},
             "profiles": {"v": {"points": [[-0.01, 0], [0, -0.01], [0.01, 0]]}},
             "paths": [{"points": [[0.15, 0.55], [0.85, 0.55]], "profile": "v", "cap": "round"}],
             "grid": [10, 10]}}"#;
        let scene = crate::parse_scene_json(json).expect("a valid scene");
        let mesh = crate::scene::Mesh::Plane { size: DVec2::ONE };
        let b = crate::BakedSurface::bake(&scene.surface, &mesh).expect("bakes");
        let t = &b.textures;
        // The one segment runs along row 5 from column 1 to column 8; its round caps' discs
        // (radius 0.01) stay in columns 1 and 8.
        for i in 0..10u32 {
            let [at, count, _, _] = t.grid_texels[b.grid.index(i, 5)];
            let count = count & super::super::pack::cell_flags::COUNT_MASK;
            if !(1..=8).contains(&i) {
                assert_eq!(count, 0, "column {i}");
                continue;
            }
            assert_eq!(count, 1, "column {i}");
            let stored = t.data_texels[at as usize][0];
            let expected = if i == 1 || i == 8 { -1.0 } else { 0.0 };
            assert_eq!(stored, expected, "column {i}");
        }
    }

    /// The pass this module's flags were first made by, kept as the reference: per entry of
    /// the finished lists, the segment read back and tested against the entry's cell.
    fn per_entry(
        grid: &GridLayout,
        segments: &[Segment],
        shapes: &[ProfileShape],
        lists: &CellLists,
        eps: f64,
    ) -> Vec<bool> {
        let margin = MARGIN_EPSILONS * eps;
        let mut near = Vec::with_capacity(lists.items.len());
        for c in 0..grid.cell_count() {
            let (i, j) = ((c % grid.nx as usize) as u32, (c / grid.nx as usize) as u32);
            let (lo, hi) = grid.cell_bounds(i, j, margin);
            for &k in lists.cell(c) {
                let s = &segments[k as usize];
                let shape = &shapes[s.profile];
                near.push(
                    NearEnds::new(s, shape, margin).meet(lo, hi)
                        && touches_an_end(s, shape, margin, lo, hi),
                );
            }
        }
        near
    }

    #[test]
    fn the_rasterisations_flags_are_the_per_entry_passs() {
        use crate::bake::golden::{brick_wall, polylines, scratches, surface};
        let mesh = crate::scene::Mesh::Plane { size: DVec2::ONE };
        for s in [
            surface(scratches(5000, 21, 1.0), GridSpec::Auto),
            surface(polylines(1500, 22), GridSpec::Fixed { nx: 97, ny: 61 }),
            surface(polylines(300, 23), GridSpec::Fixed { nx: 400, ny: 400 }),
            surface(brick_wall(10, 10), GridSpec::Auto),
        ] {
            let b = crate::BakedSurface::bake(&s, &mesh).expect("bakes");
            let c = cells::rasterise(&b.grid, &b.segments, &b.shapes, b.epsilon);
            let expected = per_entry(&b.grid, &b.segments, &b.shapes, &c.lists, b.epsilon);
            assert_eq!(c.near_ends.len(), expected.len());
            assert!(expected.iter().any(|&n| n) && expected.iter().any(|&n| !n));
            assert!(c.near_ends == expected, "flags differ");
        }
    }
}
