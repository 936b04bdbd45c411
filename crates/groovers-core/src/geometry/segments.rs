//! Paths → segments with their ends decided (DESIGN §3 "Segments, joins, ends").
//!
//! Each segment covers the part of its strip between two clip lines. A mitred join gives both
//! segments the bisector line through the shared vertex; a free end the line through the
//! endpoint perpendicular to the segment. (Joins of two paths' endpoints and T-junctions are
//! detected in a later version; until then such ends are free ends.)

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
}

/// One end of a segment: its kind and the line that bounds the segment there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct End {
    /// How the end is shaped.
    pub kind: EndKind,
    /// The segment keeps `clip.distance(X) ≥ 0`.
    pub clip: ClipLine,
}

/// A straight piece of a path, numbered in path order then along the path (DESIGN §3).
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

/// Splits every path of `surface` into segments and decides their ends.
pub fn build_segments(surface: &Surface) -> Vec<Segment> {
    let mut out = Vec::new();
    for (path_index, path) in surface.paths.iter().enumerate() {
        let n = path.points.len();
        let count = if path.closed { n } else { n - 1 };
        let first = out.len();
        for k in 0..count {
            let (a, b) = (path.points[k], path.points[(k + 1) % n]);
            let length = a.distance(b);
            let dir = (b - a) / length;
            let free = EndKind::Free(path.cap);
            out.push(Segment {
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
        // Joins: each interior vertex, and every vertex of a closed path.
        let joins = if path.closed { count } else { count - 1 };
        for k in 0..joins {
            let (i, o) = (first + k, first + (k + 1) % count);
            if let Some(bisector) = mitre_bisector(out[i].dir, out[o].dir) {
                let vertex = out[i].b;
                out[i].end = End {
                    kind: EndKind::Mitre,
                    clip: ClipLine::through(vertex, -bisector),
                };
                out[o].start = End {
                    kind: EndKind::Mitre,
                    clip: ClipLine::through(vertex, bisector),
                };
            }
        }
    }
    out
}

/// The footprint of a segment: the convex polygon of its strip [x_min, x_max] between its two
/// clip lines, i.e. everything it can classify as other than NONE.
pub fn footprint(segment: &Segment, x_min: f64, x_max: f64) -> Vec<DVec2> {
    // Start from a strip rectangle long enough to hold any mitre (the clip lines meet each strip
    // edge within |x|·cot of the half-angle ≤ MITRE_LIMIT·|x| of the vertex), then clip it.
    let reach = MITRE_LIMIT * x_min.abs().max(x_max.abs()) + 1e-9;
    let s0 = -reach;
    let s1 = segment.length + reach;
    let at = |s: f64, x: f64| segment.a + segment.dir * s + segment.left * x;
    let rect = vec![at(s0, x_min), at(s1, x_min), at(s1, x_max), at(s0, x_max)];
    let clipped = clip_polygon(&rect, &segment.start.clip);
    clip_polygon(&clipped, &segment.end.clip)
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
        let f = footprint(&s, -0.5, 0.25);
        let (lo, hi) = f
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        assert!((lo - DVec2::new(0.0, -0.5)).length() < 1e-12);
        assert!((hi - DVec2::new(2.0, 0.25)).length() < 1e-12);
    }
}
