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
    let mut stage = ClipStage::new(*line);
    for &p in polygon {
        stage.push(p, &mut |v| out.push(v));
    }
    stage.finish(&mut |v| out.push(v));
    out
}

/// The x-range (least, greatest x) of `clip_polygon(&clip_polygon(polygon, first), second)`,
/// or `None` when that is empty: the same vertices, computed with the same arithmetic, but
/// streamed from one clip into the next with neither polygon built. The grid's rasterisation
/// clips every footprint to every row band it crosses, so this is the bake's innermost loop.
pub fn clipped_x_range(
    polygon: &[DVec2],
    first: &ClipLine,
    second: &ClipLine,
) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut any = false;
    // As `bounds` folds (glam's min and max, which differ from f64's on NaN and signed zeros).
    let mut sink = |v: DVec2| {
        lo = if lo < v.x { lo } else { v.x };
        hi = if hi > v.x { hi } else { v.x };
        any = true;
    };
    let mut one = ClipStage::new(*first);
    let mut two = ClipStage::new(*second);
    for &p in polygon {
        one.push(p, &mut |v| two.push(v, &mut sink));
    }
    one.finish(&mut |v| two.push(v, &mut sink));
    two.finish(&mut sink);
    any.then_some((lo, hi))
}

/// One Sutherland–Hodgman clip, fed a closed polygon's vertices one at a time: it emits the
/// clipped polygon's vertices in order, each input vertex's distance computed once.
struct ClipStage {
    line: ClipLine,
    /// The first vertex and its distance (the closing edge returns to it).
    first: Option<(DVec2, f64)>,
    /// The latest vertex and its distance.
    last: (DVec2, f64),
}

impl ClipStage {
    fn new(line: ClipLine) -> Self {
        Self {
            line,
            first: None,
            last: (DVec2::ZERO, 0.0),
        }
    }

    /// Takes the next vertex: emits what the edge from the previous one contributes.
    #[inline(always)]
    fn push(&mut self, q: DVec2, emit: &mut impl FnMut(DVec2)) {
        let dq = self.line.distance(q);
        if self.first.is_none() {
            self.first = Some((q, dq));
        } else {
            Self::edge(self.last, (q, dq), emit);
        }
        self.last = (q, dq);
    }

    /// Closes the polygon: emits what the edge back to the first vertex contributes.
    #[inline(always)]
    fn finish(&mut self, emit: &mut impl FnMut(DVec2)) {
        if let Some(first) = self.first {
            Self::edge(self.last, first, emit);
        }
    }

    /// Edge p → q keeps p when p is on the kept side, and adds the crossing when it crosses.
    #[inline(always)]
    fn edge((p, dp): (DVec2, f64), (q, dq): (DVec2, f64), emit: &mut impl FnMut(DVec2)) {
        if dp >= 0.0 {
            emit(p);
        }
        if (dp >= 0.0) != (dq >= 0.0) {
            emit(p + (q - p) * (dp / (dp - dq)));
        }
    }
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

#[cfg(test)]
pub(crate) mod reference {
    //! The clip as it was before it was streamed, to test the streamed one against.

    use super::*;

    /// Sutherland–Hodgman clip of a convex polygon to the kept side of `line`, built in place.
    pub fn clip_polygon(polygon: &[DVec2], line: &ClipLine) -> Polygon {
        let mut out = Polygon::new();
        let Some(&first) = polygon.first() else {
            return out;
        };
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    fn bits(p: &[DVec2]) -> Vec<(u64, u64)> {
        p.iter().map(|v| (v.x.to_bits(), v.y.to_bits())).collect()
    }

    /// The streamed clips give the built ones' vertices bit for bit, and their x-ranges, on
    /// random convex polygons (and degenerate ones: a point, a segment) and random lines,
    /// including lines through vertices.
    #[test]
    fn streamed_clips_match_the_built_ones() {
        let mut rng = StdRng::seed_from_u64(3);
        for round in 0..20_000 {
            let n = [1, 2, 3, 4, 5, 6, 8][round % 7];
            let centre = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let mut angles: Vec<f64> = (0..n)
                .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
                .collect();
            angles.sort_by(f64::total_cmp);
            let r = rng.random_range(0.001..0.5);
            let polygon: Vec<DVec2> = angles
                .iter()
                .map(|&a| centre + DVec2::new(a.cos(), a.sin()) * r)
                .collect();
            let line = |rng: &mut StdRng| {
                let normal = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                    .normalize_or(DVec2::Y);
                let through = if rng.random_bool(0.3) {
                    polygon[rng.random_range(0..n)]
                } else {
                    centre
                        + DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)) * r
                };
                ClipLine::through(through, normal)
            };
            let (a, b) = (line(&mut rng), line(&mut rng));
            let once = reference::clip_polygon(&polygon, &a);
            assert_eq!(bits(&clip_polygon(&polygon, &a)), bits(&once));
            let twice = reference::clip_polygon(&once, &b);
            let expected = (!twice.is_empty()).then(|| {
                let (lo, hi) = bounds(&twice);
                (lo.x.to_bits(), hi.x.to_bits())
            });
            let got =
                clipped_x_range(&polygon, &a, &b).map(|(lo, hi)| (lo.to_bits(), hi.to_bits()));
            assert_eq!(got, expected, "round {round}");
        }
    }
}
