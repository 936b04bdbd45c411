//! Half-planes, convex polygons clipped by them, and quarter discs: the 2D primitives that the
//! segments' footprints (see [`super::segments`]) and the grid's exact rasterisation (see
//! [`super::grid`]) share.

use glam::DVec2;
use smallvec::SmallVec;

/// A convex polygon, its vertices in order. Footprints have at most six vertices and every clip
/// adds at most one to a convex polygon, so the working polygons of a bake fit inline and are
/// never allocated.
pub type Polygon = SmallVec<[DVec2; 12]>;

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

/// Sutherland–Hodgman clip of a convex polygon to the kept side of `line`.
pub fn clip_polygon(polygon: &[DVec2], line: &ClipLine) -> Polygon {
    let mut out = Polygon::new();
    let Some(&first) = polygon.first() else {
        return out;
    };
    // Edge p → q for each vertex p in order (the last closing the polygon), each vertex's
    // distance computed once.
    let d_first = line.distance(first);
    let mut dp = d_first;
    for (i, &p) in polygon.iter().enumerate() {
        let (q, dq) = match polygon.get(i + 1) {
            Some(&q) => (q, line.distance(q)),
            None => (first, d_first),
        };
        if dp >= 0.0 {
            out.push(p);
        }
        if (dp >= 0.0) != (dq >= 0.0) {
            out.push(p + (q - p) * (dp / (dp - dq)));
        }
        dp = dq;
    }
    out
}

/// Axis-aligned bounds of a point set.
pub fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    points
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        })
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
