//! Exact-enough 2D predicates on polyline edges.

use glam::DVec2;

/// Twice the signed area of triangle (a, b, c): > 0 when c is left of a→b.
pub fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

fn on_segment(a: DVec2, b: DVec2, p: DVec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether closed segments a–b and c–d share any point (touching counts).
pub fn segments_cross(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
}

/// Whether the consecutive edges a→b and b→c fold back onto each other (collinear, opposite
/// directions), which makes them overlap.
pub fn strictly_collinear_reversal(a: DVec2, b: DVec2, c: DVec2) -> bool {
    orient(a, b, c) == 0.0 && (b - a).dot(c - b) < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_and_touching() {
        let p = |x, y| DVec2::new(x, y);
        assert!(segments_cross(p(0., 0.), p(2., 2.), p(0., 2.), p(2., 0.)));
        assert!(segments_cross(p(0., 0.), p(2., 0.), p(1., 0.), p(1., 1.)));
        assert!(!segments_cross(p(0., 0.), p(1., 0.), p(2., 0.), p(3., 1.)));
        assert!(strictly_collinear_reversal(p(0., 0.), p(2., 0.), p(1., 0.)));
        assert!(!strictly_collinear_reversal(
            p(0., 0.),
            p(1., 0.),
            p(2., 0.)
        ));
    }
}
