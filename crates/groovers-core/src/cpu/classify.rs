//! Per-point classification of docs/semantics.md on the CPU: where a texture-space point (u, v, h) lies
//! in a segment's cross-section (round caps revolved), how one segment classifies it (ADD, SUB,
//! NONE), and the CSG over a cell's list (any SUB → air; else any ADD → solid; else solid iff
//! h < 0).
//!
//! Mirrors these functions of the surface shaders (`crates/groovers-gpu/shaders/surface/`), loop for loop, in f64:
//!
//! | here                 | WGSL               |
//! |----------------------|--------------------|
//! | [`section_point`]    | `section_point`    |
//! | [`sign_of`]          | `sign_of`          |
//! | [`segment_end`]      | `segment_end`      |
//! | [`classify_section`] | the profile half of `classify` (with `inside_profile`, `in_opening`, here [`ProfileShape::inside`] and [`ProfileShape::in_opening`]) |
//! | [`classify`]         | `classify`         |
//! | [`csg`]              | the loop of `solid_at` |
//! | [`solid_at`]         | `solid_at`         |
//! | [`section_x_axis`]   | `section_x_axis`   |
//! | [`factors_along`]    | `factors_along`    |
//! | [`factor_slopes`]    | `factor_slopes`    |
//! | [`profile_point`]    | the perturbed part of `classify` |
//!
//! A change to one side must be made to the other.

use crate::geometry::profile::{Class, ProfileShape};
use crate::geometry::segments::{EndKind, Segment};
use crate::scene::Cap;
use glam::{DVec2, DVec3};

/// Whether an end is a round cap (WGSL: `line.w == END_ROUND`).
fn is_round(kind: EndKind) -> bool {
    kind == EndKind::Free(Cap::Round)
}

/// +1 on the left of the path (x ≥ 0), −1 on the right: which half-profile a cap revolves.
pub fn sign_of(lateral: f64) -> f64 {
    if lateral >= 0.0 { 1.0 } else { -1.0 }
}

/// The segment's end point (the shader computes `a + dir·length`, as b is not packed).
pub fn segment_end(s: &Segment) -> DVec2 {
    s.b
}

/// The cross-section point (lateral offset, height) of `x` for segment `s`: between the end
/// lines the lateral offset; past a round cap the revolved coordinate (±√(x² + t²), y) of
/// docs/semantics.md "Free end"; `None` where the segment has no say (past any other end).
pub fn section_point(s: &Segment, x: DVec3) -> Option<DVec2> {
    let xy = x.truncate();
    let lateral = (xy - s.a).dot(s.left);
    let past_start = s.start.clip.distance(xy) < 0.0;
    let past_end = s.end.clip.distance(xy) < 0.0;
    if !past_start && !past_end {
        return Some(DVec2::new(lateral, x.z));
    }
    if past_start && !past_end && is_round(s.start.kind) {
        return Some(DVec2::new(sign_of(lateral) * (xy - s.a).length(), x.z));
    }
    if past_end && !past_start && is_round(s.end.kind) {
        return Some(DVec2::new(
            sign_of(lateral) * (xy - segment_end(s)).length(),
            x.z,
        ));
    }
    None
}

/// How a profile classifies the cross-section point `q` (the part of WGSL `classify` after
/// `section_point`).
pub fn classify_section(p: &ProfileShape, q: DVec2) -> Class {
    if q.x < p.x_min || q.x > p.x_max {
        return Class::None;
    }
    let inside = p.inside(q);
    if inside && q.y > 0.0 {
        return Class::Add;
    }
    if (inside && q.y < 0.0) || (q.y >= 0.0 && p.in_opening(q.x)) {
        return Class::Sub;
    }
    Class::None
}

/// How segment `s` (profile `p`) classifies the point `x`.
pub fn classify(s: &Segment, p: &ProfileShape, x: DVec3) -> Class {
    match section_point(s, x).and_then(|q| profile_point(s, x.truncate(), q)) {
        None => Class::None,
        Some(q) => classify_section(p, q),
    }
}

/// A perturbed segment's (width, depth) factors at `along`, the axial coordinate from its start:
/// linear between the ends' values, an end's value past it (paper §4.5;
/// crate::bake::perturbed). (1, 1) when the segment is not perturbed.
pub fn factors_along(s: &Segment, along: f64) -> DVec2 {
    match s.scale {
        None => DVec2::ONE,
        Some(k) => {
            let f = (along / s.length).clamp(0.0, 1.0);
            DVec2::new(
                k.width[0] + (k.width[1] - k.width[0]) * f,
                k.depth[0] + (k.depth[1] - k.depth[0]) * f,
            )
        }
    }
}

/// d(factors)/d(along) at `along`: between the ends the derivative of the true factors
/// (interpolated from the ends'), 0 past them and when the segment is not perturbed.
pub fn factor_slopes(s: &Segment, along: f64) -> DVec2 {
    match s.scale {
        Some(k) if along > 0.0 && along < s.length => {
            // The true derivative at the two ends, interpolated (for normals).
            let f = along / s.length;
            DVec2::new(
                k.width_slope[0] + (k.width_slope[1] - k.width_slope[0]) * f,
                k.depth_slope[0] + (k.depth_slope[1] - k.depth_slope[0]) * f,
            )
        }
        _ => DVec2::ZERO,
    }
}

/// The point of the segment's (unscaled) profile that the section point `q` of the point at
/// `xy` stands for: `q` divided by the factors there; `None` where a factor is 0 (nothing there).
pub fn profile_point(s: &Segment, xy: DVec2, q: DVec2) -> Option<DVec2> {
    if s.scale.is_none() {
        return Some(q);
    }
    let f = factors_along(s, s.along(xy));
    (f.x > 0.0 && f.y > 0.0).then(|| q / f)
}

/// The CSG rule over the classes of every segment covering a point at height `h`: any SUB →
/// air; else any ADD → solid; else solid iff below the base.
pub fn csg(classes: impl IntoIterator<Item = Class>, h: f64) -> bool {
    let mut added = false;
    for c in classes {
        if c == Class::Sub {
            return false;
        }
        added = added || c == Class::Add;
    }
    added || h < 0.0
}

/// Whether `x` is solid, by the CSG over the segments `list` names (a cell's list, or any
/// superset of it: segments farther away classify NONE).
pub fn solid_at(segments: &[Segment], shapes: &[ProfileShape], list: &[u32], x: DVec3) -> bool {
    csg(
        list.iter().map(|&k| {
            let s = &segments[k as usize];
            classify(s, &shapes[s.profile], x)
        }),
        x.z,
    )
}

/// The direction in which the section coordinate x grows at `xy`: `left` between the end lines,
/// sign·(radial direction) past a round cap.
pub fn section_x_axis(s: &Segment, xy: DVec2) -> DVec2 {
    let past_start = s.start.clip.distance(xy) < 0.0;
    let past_end = s.end.clip.distance(xy) < 0.0;
    let centre = if past_start && is_round(s.start.kind) {
        s.a
    } else if past_end && is_round(s.end.kind) {
        segment_end(s)
    } else {
        return s.left;
    };
    let w = xy - centre;
    let rho = w.length();
    if rho < 1e-20 {
        return s.left;
    }
    sign_of((xy - s.a).dot(s.left)) * w / rho
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BakedSurface;

    fn bake(paths: &str) -> BakedSurface {
        let text = format!(
            r#"{{"groovers_scene": 1,
               "camera": {{"eye": [0.5, 0.5, 2], "target": [0.5, 0.5, 0], "up": [0, 1, 0],
                           "projection": "orthographic", "ortho_height": 1}},
               "mesh": {{"type": "plane", "size": [1, 1]}},
               "surface": {{"base_material": "m", "materials": {{"m": {{"diffuse": [1, 1, 1]}}}},
                 "profiles": {{"v": {{"points": [[-0.1, 0], [0, -0.1], [0.1, 0]]}}}},
                 "paths": [{paths}]}}}}"#
        );
        let scene = crate::parse_scene_json(&text).unwrap();
        BakedSurface::bake(&scene.surface, &scene.mesh).unwrap()
    }

    #[test]
    fn section_points_along_the_strip_and_past_caps() {
        let b = bake(r#"{"points": [[0.3, 0.5], [0.7, 0.5]], "profile": "v", "cap": "round"}"#);
        let s = &b.segments[0];
        // Left of +u is +v.
        let q = section_point(s, DVec3::new(0.5, 0.55, -0.01)).unwrap();
        assert!((q - DVec2::new(0.05, -0.01)).length() < 1e-12);
        // Past the start cap, on the right: −√(x² + t²).
        let q = section_point(s, DVec3::new(0.27, 0.46, 0.0)).unwrap();
        assert!((q.x + 0.05).abs() < 1e-12);
        assert_eq!(
            classify(s, &b.shapes[0], DVec3::new(0.27, 0.46, -0.01)),
            Class::Sub
        );
        assert_eq!(
            classify(s, &b.shapes[0], DVec3::new(0.27, 0.46, -0.08)),
            Class::None
        );
        let axis = section_x_axis(s, DVec2::new(0.27, 0.46));
        assert!((axis - DVec2::new(0.6, 0.8)).length() < 1e-12);
        let butt = bake(r#"{"points": [[0.3, 0.5], [0.7, 0.5]], "profile": "v", "cap": "butt"}"#);
        assert_eq!(
            section_point(&butt.segments[0], DVec3::new(0.27, 0.5, 0.0)),
            None
        );
    }

    #[test]
    fn csg_rule() {
        use Class::*;
        assert!(!csg([Add, Sub], 0.1));
        assert!(csg([Add, None], 0.1));
        assert!(csg([None], -0.1));
        assert!(!csg([None], 0.1));
        assert!(!csg([], 0.0));
        assert!(csg([], -1e-9));
    }
}
