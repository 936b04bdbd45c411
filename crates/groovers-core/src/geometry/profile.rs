//! A profile's cross-section polygon R, its opening and the ADD/SUB/NONE classification of
//! docs/semantics.md ("Profile", "Classification").

use crate::scene::Profile;
use glam::DVec2;

/// How one feature classifies a point of its cross-section (docs/semantics.md "Classification").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// Material added above the base (inside R, y > 0).
    Add,
    /// Material removed: inside R below the base, or in the upward wedge over the opening.
    Sub,
    /// The feature has no say here.
    None,
}

/// The derived geometry of a profile, shared by baking and the CPU reference code.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileShape {
    /// The profile polyline (R is closed along y = 0 from the last point to the first).
    pub points: Vec<DVec2>,
    /// Lateral extent of the strip: the smallest x of any point.
    pub x_min: f64,
    /// Lateral extent of the strip: the largest x of any point.
    pub x_max: f64,
    /// Lowest point (≤ 0).
    pub y_min: f64,
    /// Highest point (≥ 0).
    pub y_max: f64,
    /// The opening as sorted, disjoint open intervals of x.
    pub opening: Vec<(f64, f64)>,
}

impl ProfileShape {
    /// Derives the shape of a validated profile.
    pub fn new(profile: &Profile) -> Self {
        let points = profile.points.clone();
        let fold = |f: fn(f64, f64) -> f64, init: f64, g: fn(&DVec2) -> f64| {
            points.iter().map(g).fold(init, f)
        };
        Self {
            x_min: fold(f64::min, f64::INFINITY, |p| p.x),
            x_max: fold(f64::max, f64::NEG_INFINITY, |p| p.x),
            y_min: fold(f64::min, 0.0, |p| p.y),
            y_max: fold(f64::max, 0.0, |p| p.y),
            opening: opening_intervals(&points),
            points,
        }
    }

    /// Width of the strip, x_max − x_min.
    pub fn width(&self) -> f64 {
        self.x_max - self.x_min
    }

    /// The edges of R: the profile's own edges, then the closing edge along y = 0.
    fn polygon_edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let n = self.points.len();
        (0..n).map(move |i| (self.points[i], self.points[(i + 1) % n]))
    }

    /// Even-odd inside test of R.
    pub fn inside(&self, p: DVec2) -> bool {
        let mut inside = false;
        for (a, b) in self.polygon_edges() {
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// Whether x lies in the opening (the point just below y = 0 is inside R).
    pub fn in_opening(&self, x: f64) -> bool {
        self.opening.iter().any(|&(lo, hi)| x > lo && x < hi)
    }

    /// docs/semantics.md classification of the cross-section point (x, y).
    pub fn classify(&self, p: DVec2) -> Class {
        let inside = self.inside(p);
        if inside && p.y > 0.0 {
            Class::Add
        } else if (inside && p.y < 0.0) || (p.y >= 0.0 && self.in_opening(p.x)) {
            Class::Sub
        } else {
            Class::None
        }
    }
}

/// The x intervals where the point just below y = 0 is inside R.
///
/// The set can only change where an edge meets y = 0, so each interval between two such x is
/// tested at its midpoint by counting the edges strictly below it (a downward ray from y = 0⁻).
fn opening_intervals(points: &[DVec2]) -> Vec<(f64, f64)> {
    let mut xs: Vec<f64> = Vec::new();
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a.y == 0.0 {
            xs.push(a.x);
        }
        if (a.y < 0.0 && b.y > 0.0) || (a.y > 0.0 && b.y < 0.0) {
            xs.push(a.x + (0.0 - a.y) * (b.x - a.x) / (b.y - a.y));
        }
    }
    xs.push(points[points.len() - 1].x);
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let below_count = |m: f64| {
        points
            .windows(2)
            .filter(|w| {
                let (a, b) = (w[0], w[1]);
                (a.x <= m) != (b.x <= m) && a.y + (m - a.x) * (b.y - a.y) / (b.x - a.x) < 0.0
            })
            .count()
    };
    let mut out: Vec<(f64, f64)> = Vec::new();
    for w in xs.windows(2) {
        if below_count(0.5 * (w[0] + w[1])) % 2 == 1 {
            match out.last_mut() {
                Some(last) if last.1 == w[0] => last.1 = w[1],
                _ => out.push((w[0], w[1])),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(points: &[[f64; 2]]) -> ProfileShape {
        let points: Vec<DVec2> = points.iter().map(|&p| DVec2::from(p)).collect();
        let n = points.len();
        ProfileShape::new(&Profile {
            points,
            facet_materials: vec![None; n - 1],
        })
    }

    #[test]
    fn v_groove() {
        let s = shape(&[[-1., 0.], [0., -1.], [1., 0.]]);
        assert_eq!(s.opening, vec![(-1., 1.)]);
        assert_eq!(s.classify(DVec2::new(0., -0.5)), Class::Sub);
        assert_eq!(s.classify(DVec2::new(0.9, -0.5)), Class::None);
        assert_eq!(
            s.classify(DVec2::new(0.5, 3.0)),
            Class::Sub,
            "the wedge extends upward"
        );
        assert_eq!(s.classify(DVec2::new(1.5, 0.5)), Class::None);
    }

    #[test]
    fn ridge_has_no_opening() {
        let s = shape(&[[-1., 0.], [0., 1.], [1., 0.]]);
        assert!(s.opening.is_empty());
        assert_eq!(s.classify(DVec2::new(0., 0.5)), Class::Add);
        assert_eq!(s.classify(DVec2::new(0., -0.5)), Class::None);
    }

    #[test]
    fn dovetail_opening_is_the_mouth() {
        let s = shape(&[[-1., 0.], [-2., -1.], [2., -1.], [1., 0.]]);
        assert_eq!(s.opening, vec![(-1., 1.)]);
        assert_eq!(
            s.classify(DVec2::new(1.8, -0.9)),
            Class::Sub,
            "under the overhang"
        );
        assert_eq!(
            s.classify(DVec2::new(1.5, -0.1)),
            Class::None,
            "in the overhang"
        );
        assert_eq!((s.x_min, s.x_max, s.y_min, s.y_max), (-2., 2., -1., 0.));
    }

    #[test]
    fn groove_with_a_raised_rim() {
        // Rims above the base on both sides, a groove in the middle.
        let s = shape(&[
            [-2., 0.],
            [-1.5, 0.5],
            [-1., 0.],
            [0., -1.],
            [1., 0.],
            [1.5, 0.5],
            [2., 0.],
        ]);
        assert_eq!(s.opening, vec![(-1., 1.)]);
        assert_eq!(s.classify(DVec2::new(-1.5, 0.2)), Class::Add);
        assert_eq!(s.classify(DVec2::new(0., 0.2)), Class::Sub);
    }
}
