//! Exact first hit of a ray of any direction with the surface's solid (docs/semantics.md), on the
//! CPU: the occlusion rays of the ambient-occlusion map ([`crate::occlusion`]).
//!
//! Method (the same idea as [`crate::maps`] for vertical rays, and the shader's event march of
//! paper §4.1): along a ray the CSG classification of docs/semantics.md can only change where
//! the ray crosses one of a few surfaces of some segment — an end line, the line lateral = 0 (a
//! round cap revolves the other half-profile past it), the vertical line through a profile
//! vertex (the strip's edges and the opening's ends), the line of a profile edge, or the plane
//! h = 0. Between the end lines the cross-section point is linear in the ray parameter t, so
//! those crossings are linear equations; past a round cap the section's x is ±|xy − centre|,
//! and squaring turns each crossing into a quadratic. Every root is an *event*; extra events
//! only split an interval that has one class, so the set is taken generously (both roots, the
//! cap equations for every round-capped segment wherever the ray is). The interval between two
//! events is classified at its midpoint with [`crate::cpu::classify`] over the segments its
//! grid cell lists (the events come from every segment listed in the cells under the ray); the
//! first solid one is the hit.
//!
//! Outside the surface's rectangle there is nothing: a ray that leaves it escapes. Below the
//! slab (the lowest profile point) everything is solid, above it everything is air.

use crate::bake::BakedSurface;
use crate::cpu::classify::solid_at;
use crate::geometry::profile::ProfileShape;
use crate::geometry::segments::EndKind;
use crate::geometry::segments::Segment;
use crate::scene::Cap;
use glam::{DVec2, DVec3};

/// Per-thread working memory of [`first_hit`] (reused from ray to ray).
#[derive(Debug, Default)]
pub struct RayScratch {
    /// The segments of every cell under the ray, sorted, without repeats.
    segments: Vec<u32>,
    /// Event parameters along the ray.
    events: Vec<f64>,
}

/// The ray's parameter range `(t0, t1)` inside the box `lo ≤ p ≤ hi` (slab method), if any.
fn clip_to_box(
    o: DVec3,
    d: DVec3,
    lo: DVec3,
    hi: DVec3,
    mut t0: f64,
    mut t1: f64,
) -> Option<(f64, f64)> {
    for axis in 0..3 {
        let (oa, da) = (o[axis], d[axis]);
        if da == 0.0 {
            if oa < lo[axis] || oa > hi[axis] {
                return None;
            }
            continue;
        }
        let (a, b) = ((lo[axis] - oa) / da, (hi[axis] - oa) / da);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t0 < t1).then_some((t0, t1))
}

/// Pushes the roots in `(t0, t1)` of `a·t² + b·t + c = 0` (a linear equation when a ≈ 0).
fn push_quadratic(events: &mut Vec<f64>, a: f64, b: f64, c: f64, t0: f64, t1: f64) {
    let mut push = |t: f64| {
        if t > t0 && t < t1 {
            events.push(t);
        }
    };
    // Relative to the other coefficients: a tiny `a` is a line (a ray parallel to the cone's
    // generator), where the quadratic formula would lose every digit.
    let scale = a.abs().max(b.abs()).max(c.abs());
    if a.abs() <= 1e-12 * scale {
        if b != 0.0 {
            push(-c / b);
        }
        return;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return;
    }
    // The numerically stable pair of roots.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    push(q / a);
    if q != 0.0 {
        push(c / q);
    }
}

fn is_round(kind: EndKind) -> bool {
    kind == EndKind::Free(Cap::Round)
}

/// The events of segment `s` (profile `p`) along `o + t·d`, t in `(t0, t1)`.
fn segment_events(
    s: &Segment,
    p: &ProfileShape,
    o: DVec3,
    d: DVec3,
    t0: f64,
    t1: f64,
    events: &mut Vec<f64>,
) {
    let (oxy, dxy) = (o.truncate(), d.truncate());
    let (x0, x1) = ((oxy - s.a).dot(s.left), dxy.dot(s.left));
    // A segment without round caps has a say only inside its strip x_min ≤ lateral ≤ x_max: a
    // ray that stays outside it over (t0, t1) meets nothing of it (lateral is linear in t).
    if !is_round(s.start.kind) && !is_round(s.end.kind) {
        let (l0, l1) = (x0 + x1 * t0, x0 + x1 * t1);
        if l0.max(l1) < p.x_min || l0.min(l1) > p.x_max {
            return;
        }
    }
    // End lines: a linear crossing each.
    for clip in [&s.start.clip, &s.end.clip] {
        push_quadratic(
            events,
            0.0,
            clip.normal.dot(dxy),
            clip.distance(oxy),
            t0,
            t1,
        );
    }
    // Between the end lines: x(t) = lateral, linear.
    push_quadratic(events, 0.0, x1, x0, t0, t1); // lateral = 0
    // The profile's factors along the ray, w(t) = wc + wt·t and d(t) = dc + dt·t: (1, 1) when
    // not perturbed; a perturbed segment's are linear between the planes across its axis at
    // its two ends and constant past them, and each of the three is taken over the whole ray
    // (extra events only split an interval), with the planes themselves as events.
    let mut regimes: [(DVec2, DVec2); 3] = [(DVec2::ONE, DVec2::ZERO); 3];
    let count = if let Some(k) = s.scale {
        let (a0, a1) = ((oxy - s.a).dot(s.dir), dxy.dot(s.dir));
        push_quadratic(events, 0.0, a1, a0, t0, t1);
        push_quadratic(events, 0.0, a1, a0 - s.length, t0, t1);
        let start = DVec2::new(k.width[0], k.depth[0]);
        let end = DVec2::new(k.width[1], k.depth[1]);
        let slope = (end - start) / s.length;
        regimes = [
            (start + slope * a0, slope * a1),
            (start, DVec2::ZERO),
            (end, DVec2::ZERO),
        ];
        3
    } else {
        1
    };
    for &(fc, ft) in &regimes[..count] {
        for v in &p.points {
            // x = v.x·w(t)
            push_quadratic(events, 0.0, x1 - v.x * ft.x, x0 - v.x * fc.x, t0, t1);
        }
        for w in p.points.windows(2) {
            // The edge's line n·(x / w, y / d) = k, times w·d: n.x·x·d + n.y·y·w − k·w·d = 0,
            // with x = x0 + x1·t and y = o.z + d.z·t.
            let n = DVec2::new(-(w[1].y - w[0].y), w[1].x - w[0].x);
            let k = n.dot(w[0]);
            push_quadratic(
                events,
                n.x * x1 * ft.y + n.y * d.z * ft.x - k * ft.x * ft.y,
                n.x * (x0 * ft.y + x1 * fc.y) + n.y * (o.z * ft.x + d.z * fc.x)
                    - k * (fc.x * ft.y + ft.x * fc.y),
                n.x * x0 * fc.y + n.y * o.z * fc.x - k * fc.x * fc.y,
                t0,
                t1,
            );
        }
    }
    // Past a round cap: x(t) = ±ρ(t), ρ = |xy(t) − c|; crossings squared into quadratics. A
    // perturbed cap revolves the profile scaled at its end.
    for (which, (kind, c)) in [(s.start.kind, s.a), (s.end.kind, s.b)]
        .into_iter()
        .enumerate()
    {
        if !is_round(kind) {
            continue;
        }
        let scale = s
            .scale
            .map_or(DVec2::ONE, |k| DVec2::new(k.width[which], k.depth[which]));
        if scale.x <= 0.0 || scale.y <= 0.0 {
            continue;
        }
        let scaled: Vec<DVec2>;
        let points: &[DVec2] = if scale == DVec2::ONE {
            &p.points
        } else {
            scaled = p.points.iter().map(|&v| v * scale).collect();
            &scaled
        };
        let w = oxy - c;
        let (ee, we, ww) = (dxy.dot(dxy), w.dot(dxy), w.dot(w));
        for v in points {
            push_quadratic(events, ee, 2.0 * we, ww - v.x * v.x, t0, t1);
        }
        for e in points.windows(2) {
            let n = DVec2::new(-(e[1].y - e[0].y), e[1].x - e[0].x);
            let k = n.dot(e[0]);
            if n.x == 0.0 {
                continue; // a horizontal edge: y = const, the linear event above
            }
            // ±ρ = q0 + q1·t with q = (k − n.y·y(t)) / n.x; squared: ρ² = q².
            let (q0, q1) = ((k - n.y * o.z) / n.x, -n.y * d.z / n.x);
            push_quadratic(
                events,
                ee - q1 * q1,
                2.0 * (we - q0 * q1),
                ww - q0 * q0,
                t0,
                t1,
            );
        }
    }
}

/// The first `t` in `(t_min, t_max)` where `o + t·d` (texture space; `d` need not be unit) is
/// inside the solid, or `None` where the ray stays in air (or leaves the surface's rectangle
/// first). Intervals shorter than the bake's ε are skipped: their class is a rounding artefact
/// of two events that coincide.
pub fn first_hit(
    baked: &BakedSurface,
    o: DVec3,
    d: DVec3,
    t_min: f64,
    t_max: f64,
    scratch: &mut RayScratch,
) -> Option<f64> {
    let extent = baked.grid.extent;
    let (h_min, h_max) = baked.slab;
    // Through the rectangle, below the top of the slab (above it all is air); the bottom is
    // left open and handled after the march (below it all is solid).
    let (t0, t1) = clip_to_box(
        o,
        d,
        DVec3::new(0.0, 0.0, f64::NEG_INFINITY),
        extent.extend(h_max),
        t_min,
        t_max,
    )?;
    // Where the ray goes below the slab: solid from there on.
    let t_floor = if d.z < 0.0 {
        (h_min - o.z) / d.z
    } else {
        f64::INFINITY
    };
    let t1_march = t1.min(t_floor);

    // The cells under the ray's footprint (its bounding box: a superset is harmless).
    let RayScratch { segments, events } = scratch;
    segments.clear();
    events.clear();
    let g = &baked.grid;
    let (pa, pb) = (
        (o + d * t0).truncate(),
        (o + d * t1_march.max(t0)).truncate(),
    );
    let cell = |x: f64, size: f64, n: u32| ((x / size).floor().max(0.0) as u32).min(n - 1);
    let (i0, i1) = (
        cell(pa.x.min(pb.x), g.cell.x, g.nx),
        cell(pa.x.max(pb.x), g.cell.x, g.nx),
    );
    let (j0, j1) = (
        cell(pa.y.min(pb.y), g.cell.y, g.ny),
        cell(pa.y.max(pb.y), g.cell.y, g.ny),
    );
    for j in j0..=j1 {
        for i in i0..=i1 {
            segments.extend_from_slice(baked.lists.cell(g.index(i, j)));
        }
    }
    segments.sort_unstable();
    segments.dedup();

    if t1_march > t0 {
        events.push(t0);
        push_quadratic(events, 0.0, d.z, o.z, t0, t1_march); // the base, h = 0
        for &k in segments.iter() {
            let s = &baked.segments[k as usize];
            segment_events(s, &baked.shapes[s.profile], o, d, t0, t1_march, events);
        }
        events.push(t1_march);
        events.sort_unstable_by(f64::total_cmp);
        for w in events.windows(2) {
            if w[1] - w[0] <= baked.epsilon {
                continue;
            }
            let mid = o + d * (0.5 * (w[0] + w[1]));
            // The midpoint's own cell list is enough (it names every segment whose footprint
            // overlaps the cell; the others classify NONE there) and much shorter than the
            // union under the whole ray.
            let (i, j) = (cell(mid.x, g.cell.x, g.nx), cell(mid.y, g.cell.y, g.ny));
            let list = baked.lists.cell(g.index(i, j));
            if solid_at(&baked.segments, &baked.shapes, list, mid) {
                return Some(w[0]);
            }
        }
    }
    (t_floor < t1).then_some(t_floor.max(t0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bake(paths: &str) -> BakedSurface {
        let text = format!(
            r#"{{"groovers_scene": 1,
               "camera": {{"eye": [0.5, 0.5, 2], "target": [0.5, 0.5, 0], "up": [0, 1, 0],
                           "projection": "orthographic", "ortho_height": 1}},
               "mesh": {{"type": "plane", "size": [1, 1]}},
               "surface": {{"base_material": "m", "materials": {{"m": {{"diffuse": [1, 1, 1]}}}},
                 "profiles": {{"v": {{"points": [[-0.1, 0], [0, -0.1], [0.1, 0]]}},
                               "ridge": {{"points": [[-0.05, 0], [0, 0.05], [0.05, 0]]}}}},
                 "paths": [{paths}]}}}}"#
        );
        let scene = crate::parse_scene_json(&text).unwrap();
        BakedSurface::bake(&scene.surface, &scene.mesh).unwrap()
    }

    #[test]
    fn hits_the_far_wall_of_a_v_groove() {
        // A V along u at v = 0.5; from its bottom a ray towards +v meets the facet y = x − 0.1.
        let b = bake(r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v"}"#);
        let mut s = RayScratch::default();
        let o = DVec3::new(0.5, 0.45, -0.05 + 1e-9); // on the −v facet (y = −x − 0.1)
        let d = DVec3::new(0.0, 1.0, 0.2);
        // o + t·d on y = x − 0.1: −0.05 + 0.2t = (−0.05 + t) − 0.1 → t = 0.125.
        let t = first_hit(&b, o, d, 1e-9, 10.0, &mut s).unwrap();
        assert!((t - 0.125).abs() < 1e-7, "{t}");
        // Straight up: out of the groove.
        assert_eq!(first_hit(&b, o, DVec3::Z, 1e-9, 10.0, &mut s), None);
        // Down: into the solid below the facet at once.
        assert!(first_hit(&b, o, -DVec3::Z, 1e-9, 10.0, &mut s).unwrap() < 1e-6);
    }

    #[test]
    fn hits_a_round_cap_and_a_ridge() {
        // A ridge ending in a cone at (0.5, 0.5): a horizontal ray at h = 0.025 meets the cone
        // where ρ = 0.025 (the ridge's half-width at that height).
        let b = bake(r#"{"points": [[0.1, 0.5], [0.5, 0.5]], "profile": "ridge", "cap": "round"}"#);
        let mut s = RayScratch::default();
        let o = DVec3::new(0.7, 0.5, 0.025);
        let t = first_hit(&b, o, DVec3::new(-1.0, 0.0, 0.0), 0.0, 10.0, &mut s).unwrap();
        assert!((t - 0.175).abs() < 1e-9, "{t}");
        // Off the axis by 0.02: ρ² = 0.025² → x offset √(0.025² − 0.02²) = 0.015.
        let o = DVec3::new(0.7, 0.52, 0.025);
        let t = first_hit(&b, o, DVec3::new(-1.0, 0.0, 0.0), 0.0, 10.0, &mut s).unwrap();
        assert!((t - 0.185).abs() < 1e-9, "{t}");
        // Over the ridge: air; out of the rectangle: escapes.
        assert_eq!(
            first_hit(
                &b,
                DVec3::new(0.7, 0.5, 0.06),
                DVec3::new(-1.0, 0.0, 0.0),
                0.0,
                10.0,
                &mut s
            ),
            None
        );
        assert_eq!(
            first_hit(&b, o, DVec3::new(1.0, 0.0, 0.0), 0.0, 10.0, &mut s),
            None
        );
        // The base, from above at a slant.
        let t = first_hit(
            &b,
            DVec3::new(0.8, 0.2, 0.01),
            DVec3::new(0.0, 0.0, -1.0),
            0.0,
            10.0,
            &mut s,
        );
        assert!((t.unwrap() - 0.01).abs() < 1e-9);
    }

    /// Against dense sampling of the same classification along random rays.
    #[test]
    fn agrees_with_dense_sampling() {
        use rand::{Rng, SeedableRng, rngs::StdRng};
        let b = bake(
            r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v", "cap": "round"},
               {"points": [[0.5, 0.1], [0.5, 0.9], [0.8, 0.7]], "profile": "ridge", "cap": "round"},
               {"points": [[0.2, 0.2], [0.3, 0.8]], "profile": "v", "cap": "butt"}"#,
        );
        let all: Vec<u32> = (0..b.segments.len() as u32).collect();
        let mut rng = StdRng::seed_from_u64(5);
        let mut s = RayScratch::default();
        let mut hits = 0;
        for _ in 0..400 {
            let o = DVec3::new(
                rng.random_range(0.05..0.95),
                rng.random_range(0.05..0.95),
                rng.random_range(-0.09..0.06),
            );
            if solid_at(&b.segments, &b.shapes, &all, o) {
                continue;
            }
            let d = DVec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-0.5..0.5),
            );
            let t_max = 0.3;
            let hit = first_hit(&b, o, d, 0.0, t_max, &mut s);
            let n = 3000;
            let first = (1..=n).map(|k| t_max * k as f64 / n as f64).find(|&t| {
                let p = o + d * t;
                p.x > 0.0
                    && p.x < 1.0
                    && p.y > 0.0
                    && p.y < 1.0
                    && solid_at(&b.segments, &b.shapes, &all, p)
            });
            match (hit, first) {
                (Some(t), Some(f)) => {
                    assert!(
                        t <= f + 1e-9 && t >= f - t_max / n as f64 - 1e-9,
                        "{o} {d}: {t} vs {f}"
                    );
                    hits += 1;
                }
                (None, None) => {}
                (Some(t), None) => assert!(
                    t > t_max * (1.0 - 1.0 / n as f64),
                    "{o} {d}: hit {t}, sampled none"
                ),
                (None, Some(f)) => panic!("{o} {d}: no hit, sampled one at {f}"),
            }
        }
        assert!(hits > 50, "{hits}");
    }
}
