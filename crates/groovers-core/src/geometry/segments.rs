//! Paths → segments with their ends decided (docs/semantics.md "Segments, joins, ends").
//!
//! Each segment covers the part of its strip between two clip lines. A mitred join gives both
//! segments the bisector line through the shared vertex; an intersected end (T-junction) the
//! centreline line of the segment it runs into; a free end the line through the endpoint
//! perpendicular to the segment, with the path's cap beyond it (paper §4.4, Fig. 5).

use super::buckets::group_by_key;
use super::clip::{CapSector, ClipLine, Polygon, clip_polygon};
use super::strip_index::{Strip, StripIndex};
use crate::scene::{Cap, Surface};
use glam::DVec2;
use rayon::prelude::*;
use smallvec::SmallVec;

/// A mitre whose ratio 1/sin(θ/2) exceeds this becomes two free ends (the SVG default).
pub const MITRE_LIMIT: f64 = 4.0;

/// What bounds a segment at one end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EndKind {
    /// A free end with the path's cap.
    Free(Cap),
    /// A mitred join with the neighbouring segment.
    Mitre,
    /// An intersected end: the segment stops at the centreline line of segment `by`.
    Intersected {
        /// The segment ended against.
        by: usize,
    },
}

/// One end of a segment: its kind and the line that bounds the segment there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct End {
    /// How the end is shaped.
    pub kind: EndKind,
    /// The segment keeps `clip.distance(X) ≥ 0`.
    pub clip: ClipLine,
}

/// A straight piece of a path, numbered in path order then along the path (docs/semantics.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Index of the path in the surface.
    pub path: usize,
    /// Start point (s = 0).
    pub a: DVec2,
    /// End point (s = length).
    pub b: DVec2,
    /// Unit direction a → b.
    pub dir: DVec2,
    /// Unit normal to the left of `dir` (the profile's +x).
    pub left: DVec2,
    /// |b − a|.
    pub length: f64,
    /// Bound at a.
    pub start: End,
    /// Bound at b.
    pub end: End,
    /// Profile index.
    pub profile: usize,
    /// Path material index.
    pub material: usize,
    /// A perturbed path's factors at the two ends (`None`: the profile as it is).
    pub scale: Option<SegmentScale>,
}

/// A perturbed segment's profile factors at its two ends (start, end), relative to its path's
/// largest ones, which its profile is already scaled by (crate::bake::perturbed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentScale {
    /// Width factor at the start and at the end, in [0, 1].
    pub width: [f64; 2],
    /// Depth factor at the start and at the end, in [0, 1].
    pub depth: [f64; 2],
    /// d(width factor)/d(along) at the start and at the end (the true derivative, for normals:
    /// the factors between the ends are a chord of a sine or poly, their slope is not).
    pub width_slope: [f64; 2],
    /// d(depth factor)/d(along) at the start and at the end.
    pub depth_slope: [f64; 2],
}

impl Segment {
    /// The endpoint at `end` (0 start, 1 end).
    pub fn endpoint(&self, end: usize) -> DVec2 {
        if end == 0 { self.a } else { self.b }
    }

    /// The direction pointing into the endpoint `end` (travelling towards it).
    pub fn into_end(&self, end: usize) -> DVec2 {
        if end == 0 { -self.dir } else { self.dir }
    }

    /// The bound at `end` (0 start, 1 end).
    pub fn end_mut(&mut self, end: usize) -> &mut End {
        if end == 0 {
            &mut self.start
        } else {
            &mut self.end
        }
    }

    /// Lateral offset x of a texture-space point (positive to the left).
    pub fn lateral(&self, p: DVec2) -> f64 {
        self.left.dot(p - self.a)
    }

    /// Along-path coordinate s of a texture-space point.
    pub fn along(&self, p: DVec2) -> f64 {
        self.dir.dot(p - self.a)
    }
}

/// The mitre bisector at a vertex with incoming direction `d1` and outgoing `d2`, or `None`
/// when the mitre ratio exceeds [`MITRE_LIMIT`] (θ the interior angle between −d1 and d2).
pub fn mitre_bisector(d1: DVec2, d2: DVec2) -> Option<DVec2> {
    let cos_theta = (-d1).dot(d2).clamp(-1.0, 1.0);
    let sin_half = ((1.0 - cos_theta) * 0.5).sqrt();
    if sin_half * MITRE_LIMIT < 1.0 {
        return None;
    }
    Some((d1 + d2).normalize())
}

/// Splits every path of `surface` into segments and decides their ends in docs/semantics.md's order:
/// joins (interior vertices, closed paths, two coincident path endpoints), then intersected
/// ends, then free ends. `epsilon` is the ε of docs/semantics.md; `strips[p]` the lateral extent
/// (x_min, x_max) of profile p.
pub fn build_segments(surface: &Surface, strips: &[(f64, f64)], epsilon: f64) -> Vec<Segment> {
    // Per path: its segment index range.
    let mut ranges = Vec::with_capacity(surface.paths.len());
    let mut total = 0;
    for path in &surface.paths {
        let n = path.points.len();
        let count = if path.closed { n } else { n - 1 };
        ranges.push(total..total + count);
        total += count;
    }
    // Each segment's path, so that the segments are made straight into the vector in
    // parallel (an indexed collect writes each in its place, where filling a vector of
    // placeholders first would write all of them twice).
    let mut path_of = Vec::with_capacity(total);
    for (p, range) in ranges.iter().enumerate() {
        path_of.extend(std::iter::repeat_n(p as u32, range.len()));
    }
    let mut segs: Vec<Segment> = path_of
        .par_iter()
        .enumerate()
        .map(|(i, &path_index)| {
            let path_index = path_index as usize;
            let path = &surface.paths[path_index];
            let n = path.points.len();
            let k = i - ranges[path_index].start;
            let (a, b) = (path.points[k], path.points[(k + 1) % n]);
            let length = a.distance(b);
            let dir = (b - a) / length;
            let free = EndKind::Free(path.cap);
            Segment {
                path: path_index,
                a,
                b,
                dir,
                left: dir.perp(),
                length,
                start: End {
                    kind: free,
                    clip: ClipLine::through(a, dir),
                },
                end: End {
                    kind: free,
                    clip: ClipLine::through(b, -dir),
                },
                profile: path.profile,
                material: path.material,
                scale: None,
            }
        })
        .collect();
    drop(path_of);
    // Ends that a too-sharp join turned free are "not tested for T-junctions": they never
    // reach `pending` below. `free_points` gathers every path's free points (T-junctions must
    // lie farther than ε from them), in any order: they are only ever searched.

    // Joins at interior vertices, and at every vertex of a closed path: each path's own
    // segments only, so paths are joined in parallel, each on its own slice.
    let mut free_points: Vec<(usize, DVec2)> = per_path(&mut segs, &ranges)
        .into_par_iter()
        .filter(|(p, mine)| mine.len() > 1 || surface.paths[*p].closed)
        .flat_map_iter(|(p, mine)| {
            let closed = surface.paths[p].closed;
            let count = mine.len();
            let joins = if closed { count } else { count - 1 };
            let mut failed = Vec::new();
            for k in 0..joins {
                let (i, o) = (k, (k + 1) % count);
                let vertex = mine[i].b;
                if !join(mine, (i, 1), (o, 0), vertex) {
                    failed.push((mine[i].path, vertex));
                }
            }
            failed
        })
        .collect();

    // Joins where exactly two open-path endpoints coincide within ε.
    let mut endpoints: Vec<(usize, usize)> = Vec::with_capacity(2 * surface.paths.len());
    for (path, range) in surface.paths.iter().zip(&ranges) {
        if !path.closed {
            endpoints.push((range.start, 0));
            endpoints.push((range.end - 1, 1));
        }
    }
    let neighbours = coincident(
        &endpoints
            .par_iter()
            .map(|&(k, e)| segs[k].endpoint(e))
            .collect::<Vec<_>>(),
        epsilon,
    );
    // The other end of endpoint i's join, when it has one.
    let partner = |i: usize| match neighbours[i] {
        Near::One(j) if neighbours[j as usize] == Near::One(i as u32) => Some(j as usize),
        _ => None,
    };
    // Each join once, from its lower end (in order, though no join touches another's ends).
    let joined: Vec<(usize, usize)> = (0..endpoints.len())
        .into_par_iter()
        .filter_map(|i| partner(i).filter(|&j| i < j).map(|j| (i, j)))
        .collect();
    for (i, j) in joined {
        let ((k, e), (kj, ej)) = (endpoints[i], endpoints[j]);
        let p = 0.5 * (segs[k].endpoint(e) + segs[kj].endpoint(ej));
        if !join(&mut segs, (k, e), (kj, ej), p) {
            free_points.push((segs[k].path, p));
            free_points.push((segs[kj].path, p));
        }
    }
    let pending: Vec<(usize, usize)> = (0..endpoints.len())
        .into_par_iter()
        .filter(|&i| partner(i).is_none())
        .map(|i| endpoints[i])
        .collect();
    free_points.par_extend(
        pending
            .par_iter()
            .map(|&(k, e)| (segs[k].path, segs[k].endpoint(e))),
    );

    // Intersected ends (T-junctions): an endpoint within another path's strip.
    // Each new end is worked out by the search, from the strip record it reads anyway (reading
    // the segment it ends on would miss the cache nearly every time), and written where it
    // belongs; no two write the same end, so the order of the writes does not matter.
    for junction in t_junctions(&segs, &pending, strips, &free_points, epsilon) {
        if let Some(clip) = junction.clip {
            let (k, e) = pending[junction.end];
            *segs[k].end_mut(e) = End {
                kind: EndKind::Intersected { by: junction.by },
                clip,
            };
        }
    }
    // Every other end stays free with the path's cap, as made above.
    segs
}

/// Each path's index and its segments, `ranges[path]` of `segs`, as disjoint slices.
fn per_path<'a>(
    segs: &'a mut [Segment],
    ranges: &[std::ops::Range<usize>],
) -> Vec<(usize, &'a mut [Segment])> {
    let mut out = Vec::with_capacity(ranges.len());
    let mut rest = segs;
    for (p, range) in ranges.iter().enumerate() {
        let (mine, r) = std::mem::take(&mut rest).split_at_mut(range.len());
        out.push((p, mine));
        rest = r;
    }
    out
}

/// An end of `pending` that lies within another path's strip: a T-junction.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Junction {
    /// Index into `pending`.
    end: usize,
    /// The segment it ends against.
    by: usize,
    /// The centreline line of `by`, facing back along the ending segment; `None` when the
    /// ending segment runs parallel to it (within 1e-6 of the cosine), and so keeps its free
    /// end.
    clip: Option<ClipLine>,
}

/// For each end in `pending` (segment, end) that lies within another path's strip, the segment
/// it ends against, in no particular order. Nearest by distance to the centreline; ties
/// (within ε) keep the lower index. Ends within ε of one of the other path's free points are
/// not T-junctions with it.
fn t_junctions(
    segs: &[Segment],
    pending: &[(usize, usize)],
    strips: &[(f64, f64)],
    free_points: &[(usize, DVec2)],
    epsilon: f64,
) -> Vec<Junction> {
    if pending.is_empty() {
        return Vec::new();
    }
    let records: Vec<Strip> = segs
        .par_iter()
        .enumerate()
        .map(|(k, s)| {
            let (x_min, x_max) = strips[s.profile];
            Strip {
                a: s.a,
                dir: s.dir,
                length: s.length,
                x_min,
                x_max,
                path: s.path as u32,
                segment: k as u32,
            }
        })
        .collect();
    let index = StripIndex::new(&records, epsilon);
    let free_points = FreePoints::new(&index, free_points);
    // Each end with what the search reads of it (its place in `pending`, path, point and the
    // direction into it), grouped by the cell it falls in, so that consecutive ends read the
    // same strips.
    // A stable counting sort by cell (linear in the ends, where a comparison sort was n log n):
    // within a cell the ends stay in the order of `pending`.
    let by_cell: Vec<(u32, Query)> = pending
        .par_iter()
        .enumerate()
        .filter_map(|(q, &(k, e))| {
            let s = &segs[k];
            let p = s.endpoint(e);
            let cell = index.cell_of(p)? as u32;
            let query = Query {
                point: p,
                into: s.into_end(e),
                cell,
                end: q as u32,
                path: s.path as u32,
            };
            Some((cell, query))
        })
        .collect();
    let (_, queries) = group_by_key(index.cell_count(), &by_cell);
    queries
        .par_iter()
        .filter_map(|query| {
            let (end_point, path) = (query.point, query.path);
            // The other paths with a free point within ε: usually none, so the exclusion
            // below rarely has anything to test.
            let excluded = free_points.paths_near(&index, end_point, path, epsilon);
            let mut best: Option<(&Strip, f64)> = None;
            // Ascending, as the tie rule needs.
            for other in index.candidates(query.cell as usize) {
                let Some(x) = other.lateral_within(end_point, epsilon) else {
                    continue;
                };
                if best.is_some_and(|(_, d)| x.abs() >= d - epsilon) {
                    continue;
                }
                if other.path == path || excluded.contains(&other.path) {
                    continue;
                }
                best = Some((other, x.abs()));
            }
            best.map(|(by, _)| {
                let left = by.left();
                let across = query.into.dot(left);
                // An ending segment parallel to that line gets a free end instead.
                let clip =
                    (across.abs() > 1e-6).then(|| ClipLine::through(by.a, -left * across.signum()));
                Junction {
                    end: query.end as usize,
                    by: by.segment as usize,
                    clip,
                }
            })
        })
        .collect()
}

/// An end asking the T-junction search, with all the search reads of it.
#[derive(Debug, Clone, Copy)]
struct Query {
    /// The endpoint.
    point: DVec2,
    /// The direction pointing into the endpoint.
    into: DVec2,
    /// The index cell holding `point`.
    cell: u32,
    /// Its place in `pending`.
    end: u32,
    /// Its segment's path.
    path: u32,
}

/// The free points (T-junctions must lie farther than ε from those of the path they end
/// on) by the cell of the T-junction index they fall in (clamped to its grid), in
/// compressed-row form: the search visits the cells in order, so it reads them together.
struct FreePoints {
    /// `cells + 1` offsets into `points`.
    offsets: Vec<u32>,
    /// (point, path), grouped by cell.
    points: Vec<(DVec2, u32)>,
}

impl FreePoints {
    /// From (path, point) pairs.
    fn new(index: &StripIndex, pairs: &[(usize, DVec2)]) -> Self {
        // (cell, (point, path)), grouped by cell by a counting sort (linear in the points; the
        // order within a cell is irrelevant, as `paths_near` only collects a set).
        let placed: Vec<(u32, (DVec2, u32))> = pairs
            .par_iter()
            .map(|&(path, p)| (index.clamped_cell(p) as u32, (p, path as u32)))
            .collect();
        let (offsets, points) = group_by_key(index.cell_count(), &placed);
        Self { offsets, points }
    }

    /// The paths other than `own` with a free point within `epsilon` of `p` (the test is
    /// `f.distance(p) <= epsilon`, as ever): every cell that a box well beyond ε around `p`
    /// meets is read, so none is missed.
    fn paths_near(
        &self,
        index: &StripIndex,
        p: DVec2,
        own: u32,
        epsilon: f64,
    ) -> SmallVec<[u32; 4]> {
        let mut out = SmallVec::new();
        // Twice ε, and more than the rounding of p ± it wherever p lies.
        let reach = DVec2::splat(2.0 * epsilon + 1e-12 * p.abs().max_element());
        let (lo, hi) = (
            index.clamped_cell_xy(p - reach),
            index.clamped_cell_xy(p + reach),
        );
        for j in lo.1..=hi.1 {
            let (first, last) = (index.cell_index(lo.0, j), index.cell_index(hi.0, j));
            let points =
                &self.points[self.offsets[first] as usize..self.offsets[last + 1] as usize];
            for &(f, path) in points {
                if path != own && f.distance(p) <= epsilon && !out.contains(&path) {
                    out.push(path);
                }
            }
        }
        out
    }
}

/// Mitres the ends `a` and `b` (segment, end) meeting at `p`; false (both left free) when the
/// mitre ratio exceeds [`MITRE_LIMIT`]. With e1, e2 the directions pointing into p, the
/// incoming direction is d1 = e1 and the outgoing d2 = −e2 (docs/semantics.md "Join").
fn join(segs: &mut [Segment], a: (usize, usize), b: (usize, usize), p: DVec2) -> bool {
    let d1 = segs[a.0].into_end(a.1);
    let d2 = -segs[b.0].into_end(b.1);
    match mitre_bisector(d1, d2) {
        Some(bisector) => {
            *segs[a.0].end_mut(a.1) = End {
                kind: EndKind::Mitre,
                clip: ClipLine::through(p, -bisector),
            };
            *segs[b.0].end_mut(b.1) = End {
                kind: EndKind::Mitre,
                clip: ClipLine::through(p, bisector),
            };
            true
        }
        None => false,
    }
}

/// What lies within ε of an endpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Near {
    /// No other endpoint.
    Nothing,
    /// Exactly one, by index.
    One(u32),
    /// Two or more.
    Several,
}

/// For each point, what other points lie within `epsilon` of it.
fn coincident(points: &[DVec2], epsilon: f64) -> Vec<Near> {
    // Sorted by x with the points beside their indices, so the scan reads them in order. Any
    // order of equal x finds the same pairs: every pair closer than ε in x is tested.
    let mut order: Vec<(f64, u32, DVec2)> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| (p.x, i as u32, p))
        .collect();
    order.par_sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    // The pairs are found in parallel; what each point ends with (none, one, several) does
    // not depend on the order they are added in.
    let pairs: Vec<(u32, u32)> = order
        .par_iter()
        .enumerate()
        .flat_map_iter(|(rank, &(_, i, pi))| {
            order[rank + 1..]
                .iter()
                // Stops where the serial scan broke off (`pj.x - pi.x > epsilon`).
                .take_while(move |&&(_, _, pj)| {
                    let dx = pj.x - pi.x;
                    dx <= epsilon || dx.is_nan()
                })
                .filter(move |&&(_, _, pj)| pi.distance(pj) <= epsilon)
                .map(move |&(_, j, _)| (i, j))
        })
        .collect();
    let mut out = vec![Near::Nothing; points.len()];
    let mut add = |i: u32, j: u32| {
        let n = &mut out[i as usize];
        *n = match *n {
            Near::Nothing => Near::One(j),
            _ => Near::Several,
        };
    };
    for (i, j) in pairs {
        add(i, j);
        add(j, i);
    }
    out
}

/// Everything a segment can classify as other than NONE: its strip [x_min, x_max] between its
/// two end lines (a convex polygon), and beyond each round cap the two quarter discs the
/// revolved half-profiles sweep (radius x_max on the left, −x_min on the right).
#[derive(Debug, Clone, PartialEq)]
pub struct Footprint {
    /// The strip between the end lines.
    pub polygon: Polygon,
    /// Quarter discs beyond round caps (at most two an end).
    pub caps: SmallVec<[CapSector; 4]>,
}

/// The footprint of a segment whose profile spans x ∈ [x_min, x_max].
pub fn footprint(segment: &Segment, x_min: f64, x_max: f64) -> Footprint {
    // Start from a strip rectangle long enough to hold the whole region (each end line meets
    // the strip's edges where computed below; a line nearly parallel to the segment, as a
    // T-clip can be, reaches far), then clip it by both end lines.
    let mut reach: f64 = 1e-9;
    for end in [&segment.start, &segment.end] {
        let along = end.clip.normal.dot(segment.dir);
        if along.abs() > 1e-12 {
            for x in [x_min, x_max] {
                let s =
                    (end.clip.offset - end.clip.normal.dot(segment.a + segment.left * x)) / along;
                reach = reach.max(-s).max(s - segment.length);
            }
        }
    }
    let reach = reach + 1e-9;
    let at = |s: f64, x: f64| segment.a + segment.dir * s + segment.left * x;
    let rect = [
        at(-reach, x_min),
        at(segment.length + reach, x_min),
        at(segment.length + reach, x_max),
        at(-reach, x_max),
    ];
    let polygon = clip_polygon(&clip_polygon(&rect, &segment.start.clip), &segment.end.clip);
    let mut caps = SmallVec::new();
    for (end, e) in [(&segment.start, 0), (&segment.end, 1)] {
        if end.kind == EndKind::Free(Cap::Round) {
            let centre = segment.endpoint(e);
            let past_end = ClipLine::through(centre, segment.into_end(e));
            for (radius, side) in [(x_max, segment.left), (-x_min, -segment.left)] {
                if radius > 0.0 {
                    caps.push(CapSector {
                        centre,
                        radius,
                        past_end,
                        side: ClipLine::through(centre, side),
                    });
                }
            }
        }
    }
    Footprint { polygon, caps }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mitre_limit() {
        let d1 = DVec2::X;
        // A right angle: ratio √2, mitred.
        assert!(mitre_bisector(d1, DVec2::Y).is_some());
        // Turning back by 170°: interior angle 10°, ratio ≈ 11.5 > 4.
        let d2 = DVec2::from_angle(170f64.to_radians()).rotate(d1);
        assert!(mitre_bisector(d1, d2).is_none());
        // Interior angle 30°: ratio 3.86, still mitred; 28° gives 4.13.
        let d2 = DVec2::from_angle(150f64.to_radians()).rotate(d1);
        assert!(mitre_bisector(d1, d2).is_some());
        let d2 = DVec2::from_angle(152f64.to_radians()).rotate(d1);
        assert!(mitre_bisector(d1, d2).is_none());
    }

    #[test]
    fn footprint_of_a_free_segment_is_its_strip() {
        let s = Segment {
            path: 0,
            a: DVec2::ZERO,
            b: DVec2::new(2.0, 0.0),
            dir: DVec2::X,
            left: DVec2::Y,
            length: 2.0,
            start: End {
                kind: EndKind::Free(Cap::Butt),
                clip: ClipLine::through(DVec2::ZERO, DVec2::X),
            },
            end: End {
                kind: EndKind::Free(Cap::Butt),
                clip: ClipLine::through(DVec2::new(2.0, 0.0), -DVec2::X),
            },
            profile: 0,
            material: 0,
            scale: None,
        };
        let f = footprint(&s, -0.5, 0.25).polygon;
        let (lo, hi) = f
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        assert!((lo - DVec2::new(0.0, -0.5)).length() < 1e-12);
        assert!((hi - DVec2::new(2.0, 0.25)).length() < 1e-12);
    }
}

#[cfg(test)]
mod end_tests {
    use super::*;
    use crate::scene::{GridSpec, Material, PathFeature, Perturb, Profile, Surface};
    use glam::DVec3;

    const EPS: f64 = 1e-6;

    fn surface(paths: Vec<(Vec<[f64; 2]>, bool, Cap)>) -> Surface {
        let material = Material {
            diffuse: DVec3::ONE,
            specular: DVec3::ZERO,
            shininess: 1.0,
        };
        Surface {
            base_material: 0,
            materials: vec![("m".into(), material)],
            profiles: vec![(
                "square".into(),
                Profile {
                    points: [[-0.04, 0.0], [-0.04, -0.05], [0.04, -0.05], [0.04, 0.0]]
                        .map(DVec2::from)
                        .to_vec(),
                    facet_materials: vec![None; 3],
                },
            )],
            paths: paths
                .into_iter()
                .map(|(points, closed, cap)| PathFeature {
                    points: points.into_iter().map(DVec2::from).collect(),
                    profile: 0,
                    material: 0,
                    closed,
                    cap,
                    perturb: Perturb::NONE,
                })
                .collect(),
            grid: GridSpec::Auto,
        }
    }

    fn build(paths: Vec<(Vec<[f64; 2]>, bool, Cap)>) -> Vec<Segment> {
        build_segments(&surface(paths), &[(-0.04, 0.04)], EPS)
    }

    #[test]
    fn coincident_endpoints_of_two_paths_are_a_mitred_join() {
        let s = build(vec![
            (vec![[0.1, 0.1], [0.5, 0.1]], false, Cap::Round),
            (vec![[0.5, 0.1 + 0.5e-6], [0.5, 0.6]], false, Cap::Round),
        ]);
        assert_eq!(s[0].end.kind, EndKind::Mitre);
        assert_eq!(s[1].start.kind, EndKind::Mitre);
        // The bisector of +u (in) and +v (out) through the midpoint of the two endpoints.
        let b = DVec2::new(1.0, 1.0).normalize();
        assert!((s[0].end.clip.normal + b).length() < 1e-12);
        assert!((s[1].start.clip.normal - b).length() < 1e-12);
        assert!((s[1].start.clip.offset - b.dot(DVec2::new(0.5, 0.1 + 0.25e-6))).abs() < 1e-12);
        assert_eq!(s[0].start.kind, EndKind::Free(Cap::Round));
    }

    #[test]
    fn the_two_ends_of_one_open_path_close_it() {
        let s = build(vec![(
            vec![[0.1, 0.1], [0.5, 0.1], [0.3, 0.4], [0.1, 0.1]],
            false,
            Cap::Butt,
        )]);
        assert_eq!(s[0].start.kind, EndKind::Mitre);
        assert_eq!(s[2].end.kind, EndKind::Mitre);
    }

    #[test]
    fn three_coincident_endpoints_are_no_join() {
        let s = build(vec![
            (vec![[0.1, 0.5], [0.5, 0.5]], false, Cap::Butt),
            (vec![[0.5, 0.5], [0.9, 0.5]], false, Cap::Butt),
            (vec![[0.5, 0.5], [0.5, 0.9]], false, Cap::Butt),
        ]);
        // Each is tested as a T-junction: the first path's end lies in the second's strip…
        // but within ε of that path's own free endpoint, so it stays free.
        assert_eq!(s[0].end.kind, EndKind::Free(Cap::Butt));
        assert_eq!(s[2].start.kind, EndKind::Free(Cap::Butt));
    }

    #[test]
    fn an_end_inside_another_strip_is_clipped_at_its_centreline() {
        let s = build(vec![
            (vec![[0.1, 0.5], [0.9, 0.5]], false, Cap::Round),
            (vec![[0.4, 0.1], [0.42, 0.53]], false, Cap::Round),
        ]);
        assert_eq!(s[1].end.kind, EndKind::Intersected { by: 0 });
        // Keeps the side it comes from (v < 0.5), up to the centreline v = 0.5.
        assert!((s[1].end.clip.normal - DVec2::new(0.0, -1.0)).length() < 1e-12);
        assert!((s[1].end.clip.offset + 0.5).abs() < 1e-12);
        assert_eq!(s[1].start.kind, EndKind::Free(Cap::Round));
        assert_eq!(s[0].start.kind, EndKind::Free(Cap::Round));
    }

    #[test]
    fn the_nearest_centreline_wins_and_parallel_ends_stay_free() {
        let s = build(vec![
            (vec![[0.1, 0.5], [0.9, 0.5]], false, Cap::Butt),
            (vec![[0.1, 0.55], [0.9, 0.55]], false, Cap::Butt),
            (vec![[0.3, 0.1], [0.3, 0.53]], false, Cap::Butt),
            (vec![[0.5, 0.5], [0.7, 0.51]], false, Cap::Butt),
        ]);
        // v = 0.53 lies in both strips; the second centreline (0.02 away) is nearer.
        assert_eq!(s[2].end.kind, EndKind::Intersected { by: 1 });
        // Nearly parallel to the through grooves (|across| ≈ 0.05 > 1e-6): still clipped, both
        // ends against the first (its centreline is nearer to each).
        assert_eq!(s[3].start.kind, EndKind::Intersected { by: 0 });
        assert_eq!(s[3].end.kind, EndKind::Intersected { by: 0 });
        let p = build(vec![
            (vec![[0.1, 0.5], [0.9, 0.5]], false, Cap::Butt),
            (vec![[0.2, 0.51], [0.6, 0.51]], false, Cap::Butt),
        ]);
        assert_eq!(
            p[1].end.kind,
            EndKind::Free(Cap::Butt),
            "parallel to the line: a free end"
        );
    }

    #[test]
    fn a_too_sharp_join_is_two_free_ends_not_tested_for_t_junctions() {
        let s = build(vec![
            (vec![[0.1, 0.5], [0.8, 0.5], [0.1, 0.55]], false, Cap::Round),
            (vec![[0.0, 0.5], [0.95, 0.5]], false, Cap::Round),
        ]);
        assert_eq!(s[0].end.kind, EndKind::Free(Cap::Round));
        assert_eq!(s[1].start.kind, EndKind::Free(Cap::Round));
    }

    /// The T-junction search tested against every segment, in index order, by docs/semantics.md's
    /// rule as written: on random crossing lines, with every end asking and random free points.
    #[test]
    fn t_junction_search_matches_testing_every_segment() {
        use rand::{Rng, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(11);
        let mut paths = Vec::new();
        for _ in 0..2000 {
            let a = [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)];
            let d = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU))
                * rng.random_range(0.01..0.1);
            paths.push((vec![a, [a[0] + d.x, a[1] + d.y]], false, Cap::Butt));
        }
        // Several parallel tracks: equal distances to centrelines, so that ties happen.
        for k in 0..20 {
            let v = 0.3 + 0.01 * k as f64;
            paths.push((vec![[0.05, v], [0.95, v]], false, Cap::Butt));
        }
        let surface = surface(paths);
        let strips = [(-0.04, 0.04)];
        let segs = build_segments(&surface, &strips, EPS);
        let pending: Vec<(usize, usize)> = (0..segs.len()).flat_map(|k| [(k, 0), (k, 1)]).collect();
        let pairs: Vec<(usize, DVec2)> = pending
            .iter()
            .filter(|_| rng.random_bool(0.3))
            .map(|&(k, e)| (segs[k].path, segs[k].endpoint(e)))
            .collect();
        // Free points of the paths that ends run into, at and about ε from the ends, so that
        // the exclusion decides often.
        let mut pairs = pairs;
        for &(k, e) in &pending {
            let p = segs[k].endpoint(e);
            if !rng.random_bool(0.2) {
                continue;
            }
            let holders: Vec<usize> = (0..segs.len())
                .filter(|&o| {
                    let (s, x) = (segs[o].along(p), segs[o].lateral(p));
                    segs[o].path != segs[k].path
                        && (-EPS..=segs[o].length + EPS).contains(&s)
                        && (strips[0].0 - EPS..=strips[0].1 + EPS).contains(&x)
                })
                .collect();
            if let Some(&o) = holders.get(rng.random_range(0..holders.len().max(1))) {
                let jitter = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                pairs.push((segs[o].path, p + jitter * EPS * rng.random_range(0.0..1.5)));
            }
        }
        let mut got: Vec<(usize, usize)> = t_junctions(&segs, &pending, &strips, &pairs, EPS)
            .iter()
            .map(|j| (j.end, j.by))
            .collect();
        got.sort_unstable();
        let mut expected = Vec::new();
        // Strips that held an end but were excluded by a free point.
        let mut exclusions = 0;
        for (q, &(k, e)) in pending.iter().enumerate() {
            let p = segs[k].endpoint(e);
            let mut best: Option<(usize, f64)> = None;
            for (o, other) in segs.iter().enumerate() {
                let (s, x) = (other.along(p), other.lateral(p));
                let within = s >= -EPS
                    && s <= other.length + EPS
                    && x >= strips[0].0 - EPS
                    && x <= strips[0].1 + EPS;
                if other.path == segs[k].path {
                    continue;
                }
                if pairs
                    .iter()
                    .any(|&(path, f)| path == other.path && f.distance(p) <= EPS)
                {
                    exclusions += within as usize;
                    continue;
                }
                if within && best.is_none_or(|(_, d)| x.abs() < d - EPS) {
                    best = Some((o, x.abs()));
                }
            }
            if let Some((o, _)) = best {
                expected.push((q, o));
            }
        }
        assert!(
            expected.len() > 500,
            "the lines end inside each other often"
        );
        assert!(exclusions > 200, "free points exclude often: {exclusions}");
        assert_eq!(got, expected);
    }
}
