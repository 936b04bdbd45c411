//! Paths → segments with their ends decided (docs/semantics.md "Segments, joins, ends").
//!
//! Each segment covers the part of its strip between two clip lines. A mitred join gives both
//! segments the bisector line through the shared vertex; an intersected end (T-junction) the
//! centreline line of the segment it runs into; a free end the line through the endpoint
//! perpendicular to the segment, with the path's cap beyond it (paper §4.4, Fig. 5).

use crate::scene::{Cap, Surface};
use glam::DVec2;

/// A mitre whose ratio 1/sin(θ/2) exceeds this becomes two free ends (the SVG default).
pub const MITRE_LIMIT: f64 = 4.0;

/// A half-plane `normal · X ≥ offset` in texture space: the side a segment keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClipLine {
    /// Unit normal pointing into the kept side.
    pub normal: DVec2,
    /// `normal · X` on the line.
    pub offset: f64,
}

impl ClipLine {
    /// The line through `point` keeping the side `normal` points to.
    pub fn through(point: DVec2, normal: DVec2) -> Self {
        Self {
            normal,
            offset: normal.dot(point),
        }
    }

    /// Signed distance of `p` into the kept side.
    pub fn distance(&self, p: DVec2) -> f64 {
        self.normal.dot(p) - self.offset
    }
}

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
    let mut segs = Vec::new();
    // Per path: its segment index range.
    let mut ranges = Vec::with_capacity(surface.paths.len());
    for (path_index, path) in surface.paths.iter().enumerate() {
        let n = path.points.len();
        let count = if path.closed { n } else { n - 1 };
        let first = segs.len();
        for k in 0..count {
            let (a, b) = (path.points[k], path.points[(k + 1) % n]);
            let length = a.distance(b);
            let dir = (b - a) / length;
            let free = EndKind::Free(path.cap);
            segs.push(Segment {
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
            });
        }
        ranges.push(first..segs.len());
    }
    // Ends that a too-sharp join turned free are "not tested for T-junctions": they never
    // reach `pending` below.
    // Per path, its free endpoints (T-junctions must lie farther than ε from them).
    let mut free_points: Vec<Vec<DVec2>> = vec![Vec::new(); surface.paths.len()];

    // Joins at interior vertices, and at every vertex of a closed path.
    for (path, range) in surface.paths.iter().zip(&ranges) {
        let count = range.len();
        let joins = if path.closed { count } else { count - 1 };
        for k in 0..joins {
            let (i, o) = (range.start + k, range.start + (k + 1) % count);
            let vertex = segs[i].b;
            if !join(&mut segs, (i, 1), (o, 0), vertex) {
                free_points[segs[i].path].push(vertex);
            }
        }
    }

    // Joins where exactly two open-path endpoints coincide within ε.
    let mut endpoints: Vec<(usize, usize)> = Vec::new();
    for (path, range) in surface.paths.iter().zip(&ranges) {
        if !path.closed {
            endpoints.push((range.start, 0));
            endpoints.push((range.end - 1, 1));
        }
    }
    let neighbours = coincident(
        &endpoints
            .iter()
            .map(|&(k, e)| segs[k].endpoint(e))
            .collect::<Vec<_>>(),
        epsilon,
    );
    let mut pending = Vec::new();
    for (i, near) in neighbours.iter().enumerate() {
        let (k, e) = endpoints[i];
        if let [j] = near[..]
            && neighbours[j] == [i]
        {
            if i < j {
                let (kj, ej) = endpoints[j];
                let p = 0.5 * (segs[k].endpoint(e) + segs[kj].endpoint(ej));
                if !join(&mut segs, (k, e), (kj, ej), p) {
                    free_points[segs[k].path].push(p);
                    free_points[segs[kj].path].push(p);
                }
            }
            continue;
        }
        free_points[segs[k].path].push(segs[k].endpoint(e));
        pending.push((k, e));
    }

    // Intersected ends (T-junctions): an endpoint within another path's strip.
    let index = StripIndex::new(&segs, strips, epsilon);
    for (k, e) in pending {
        let end_point = segs[k].endpoint(e);
        let mut best: Option<(usize, f64)> = None;
        for o in index.candidates(end_point) {
            let other = &segs[o];
            if other.path == segs[k].path
                || free_points[other.path]
                    .iter()
                    .any(|f| f.distance(end_point) <= epsilon)
            {
                continue;
            }
            let (s, x) = (other.along(end_point), other.lateral(end_point));
            let (x_min, x_max) = strips[other.profile];
            let within = s >= -epsilon
                && s <= other.length + epsilon
                && x >= x_min - epsilon
                && x <= x_max + epsilon;
            // Nearest by distance to the centreline; ties (within ε) keep the lower index.
            if within && best.is_none_or(|(_, d)| x.abs() < d - epsilon) {
                best = Some((o, x.abs()));
            }
        }
        if let Some((o, _)) = best {
            let across = segs[k].into_end(e).dot(segs[o].left);
            // An ending segment parallel to that line gets a free end instead.
            if across.abs() > 1e-6 {
                let normal = -segs[o].left * across.signum();
                let clip = ClipLine::through(segs[o].a, normal);
                *segs[k].end_mut(e) = End {
                    kind: EndKind::Intersected { by: o },
                    clip,
                };
            }
        }
    }
    // Every other end stays free with the path's cap, as made above.
    segs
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

/// For each point, the indices of the other points within `epsilon` of it.
fn coincident(points: &[DVec2], epsilon: f64) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&i, &j| points[i].x.total_cmp(&points[j].x));
    let mut out = vec![Vec::new(); points.len()];
    for (rank, &i) in order.iter().enumerate() {
        for &j in &order[rank + 1..] {
            if points[j].x - points[i].x > epsilon {
                break;
            }
            if points[i].distance(points[j]) <= epsilon {
                out[i].push(j);
                out[j].push(i);
            }
        }
    }
    for v in &mut out {
        v.sort_unstable();
    }
    out
}

/// The segments whose strip rectangle (s ∈ [0, L], x ∈ [x_min, x_max], grown by ε) may hold a
/// point, found without testing them all: the rectangles rasterised exactly into a uniform grid
/// over their bounding box (cells about the mean strip width, as the render grid's), so a
/// point's candidates are its cell's list.
struct StripIndex {
    origin: DVec2,
    grid: crate::bake::grid::GridLayout,
    lists: crate::bake::grid::CellLists,
}

impl StripIndex {
    fn new(segs: &[Segment], strips: &[(f64, f64)], epsilon: f64) -> Self {
        use crate::bake::grid::{CellLists, GridLayout, MAX_AUTO_CELLS};
        use crate::scene::GridSpec;
        let rects: Vec<[DVec2; 4]> = segs
            .iter()
            .map(|s| {
                let (x_min, x_max) = strips[s.profile];
                let at = |t: f64, x: f64| s.a + s.dir * t + s.left * x;
                let (lo, hi) = (-epsilon, s.length + epsilon);
                [
                    at(lo, x_min - epsilon),
                    at(hi, x_min - epsilon),
                    at(hi, x_max + epsilon),
                    at(lo, x_max + epsilon),
                ]
            })
            .collect();
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        let mut width = 0.0;
        for (s, r) in segs.iter().zip(&rects) {
            for p in r {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
            let (x_min, x_max) = strips[s.profile];
            width += x_max - x_min;
        }
        if rects.is_empty() {
            lo = DVec2::ZERO;
            hi = DVec2::ONE;
        }
        let extent = (hi - lo).max(DVec2::splat(epsilon));
        let mean_width =
            (width / rects.len().max(1) as f64).max(extent.max_element() / MAX_AUTO_CELLS as f64);
        let grid = GridLayout::resolve(GridSpec::Auto, extent, Some(mean_width));
        let footprints: Vec<Footprint> = rects
            .iter()
            .map(|r| Footprint {
                polygon: r.iter().map(|p| *p - lo).collect(),
                caps: Vec::new(),
            })
            .collect();
        let lists = CellLists::build(&grid, &footprints, 0.0);
        Self {
            origin: lo,
            grid,
            lists,
        }
    }

    /// Segments whose strip rectangle may contain `p`, ascending.
    fn candidates(&self, p: DVec2) -> impl Iterator<Item = usize> + '_ {
        let q = (p - self.origin) / self.grid.cell;
        let inside =
            q.x >= 0.0 && q.y >= 0.0 && q.x <= self.grid.nx as f64 && q.y <= self.grid.ny as f64;
        let list: &[u32] = if inside {
            let i = (q.x as u32).min(self.grid.nx - 1);
            let j = (q.y as u32).min(self.grid.ny - 1);
            self.lists.cell(self.grid.index(i, j))
        } else {
            &[]
        };
        list.iter().map(|&k| k as usize)
    }
}

/// A quarter disc beyond a round cap: the points within `radius` of `centre` on the kept sides
/// of both lines (past the end line, and on one side of the path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapSector {
    /// The endpoint the profile is revolved about.
    pub centre: DVec2,
    /// The revolved half-profile's reach on this side.
    pub radius: f64,
    /// Keeps the points past the end.
    pub past_end: ClipLine,
    /// Keeps one side of the path.
    pub side: ClipLine,
}

/// Everything a segment can classify as other than NONE: its strip [x_min, x_max] between its
/// two end lines (a convex polygon), and beyond each round cap the two quarter discs the
/// revolved half-profiles sweep (radius x_max on the left, −x_min on the right).
#[derive(Debug, Clone, PartialEq)]
pub struct Footprint {
    /// The strip between the end lines.
    pub polygon: Vec<DVec2>,
    /// Quarter discs beyond round caps.
    pub caps: Vec<CapSector>,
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
    let rect = vec![
        at(-reach, x_min),
        at(segment.length + reach, x_min),
        at(segment.length + reach, x_max),
        at(-reach, x_max),
    ];
    let polygon = clip_polygon(&clip_polygon(&rect, &segment.start.clip), &segment.end.clip);
    let mut caps = Vec::new();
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

/// Sutherland–Hodgman clip of a convex polygon to the kept side of `line`.
pub fn clip_polygon(polygon: &[DVec2], line: &ClipLine) -> Vec<DVec2> {
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for i in 0..polygon.len() {
        let (p, q) = (polygon[i], polygon[(i + 1) % polygon.len()]);
        let (dp, dq) = (line.distance(p), line.distance(q));
        if dp >= 0.0 {
            out.push(p);
        }
        if (dp >= 0.0) != (dq >= 0.0) {
            out.push(p + (q - p) * (dp / (dp - dq)));
        }
    }
    out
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
    use crate::scene::{GridSpec, Material, PathFeature, Profile, Surface};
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
}
