// feature.wgsl — one feature in its 2D cross-section (paper §4.2).
//
// A straight segment sweeps its profile along its axis, so every question about it is asked in
// the plane across it: a point's class (ADD, SUB or NONE, docs/semantics.md) from its
// cross-section coordinates (lateral offset x, height y), and a ray's events (where its
// cross-section line meets a profile edge, an opening's wedge wall or an end line) from the
// ray mapped into that plane. Round ends (§4.4) are in ends.wgsl.

// ---------------------------------------------------------------------------------------------
// Classification (DESIGN §3)

const CLASS_NONE: u32 = 0u;
const CLASS_ADD: u32 = 1u;
const CLASS_SUB: u32 = 2u;

// Even-odd test of the cross-section point q against R (the profile closed along y = 0).
fn inside_profile(p: Profile, q: vec2<f32>) -> bool {
    var inside = false;
    var a = profile_point(p, p.n_points - 1u);
    for (var i = 0u; i < p.n_points; i++) {
        let b = profile_point(p, i);
        if ((a.y > q.y) != (b.y > q.y)) {
            let x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (q.x < x) {
                inside = !inside;
            }
        }
        a = b;
    }
    return inside;
}

fn in_opening(p: Profile, x: f32) -> bool {
    for (var i = 0u; i < p.n_opening; i++) {
        let iv = opening_interval(p, i);
        if (x > iv.x && x < iv.y) {
            return true;
        }
    }
    return false;
}

// Whether the texture-space point lies between the segment's two end lines.
fn within_ends(s: Segment, xy: vec2<f32>) -> bool {
    return dot(s.start.xy, xy) >= s.start.z && dot(s.end.xy, xy) >= s.end.z;
}

// The cross-section point of x for segment s: (lateral offset, height) between the end lines;
// past a round cap the revolved coordinate (±√(x² + t²), y) of DESIGN §3 "Free end"; w is 0
// where the segment has no say (past any other end).
fn section_point(s: Segment, x: vec3<f32>) -> vec3<f32> {
    let lateral = dot(x.xy - s.a, s.left);
    let past_start = dot(s.start.xy, x.xy) < s.start.z;
    let past_end = dot(s.end.xy, x.xy) < s.end.z;
    if (!past_start && !past_end) {
        return vec3<f32>(lateral, x.z, 1.0);
    }
    if (past_start && !past_end && s.start.w == END_ROUND) {
        return vec3<f32>(sign_of(lateral) * length(x.xy - s.a), x.z, 1.0);
    }
    if (past_end && !past_start && s.end.w == END_ROUND) {
        return vec3<f32>(sign_of(lateral) * length(x.xy - segment_end(s)), x.z, 1.0);
    }
    return vec3<f32>(0.0, 0.0, 0.0);
}

// +1 on the left of the path (x ≥ 0), −1 on the right: which half-profile a cap revolves.
fn sign_of(lateral: f32) -> f32 {
    return select(-1.0, 1.0, lateral >= 0.0);
}

fn segment_end(s: Segment) -> vec2<f32> {
    return s.a + s.dir * s.length;
}

// How segment s classifies the point x (ADD, SUB or NONE). Without `ends` (none of its ends near
// the cell: a plain list entry) x lies between the end lines, and the section point is the
// lateral offset and height.
fn classify(s: Segment, x: vec3<f32>, ends: bool) -> u32 {
    var sp = vec3<f32>(dot(x.xy - s.a, s.left), x.z, 1.0);
    if (ends) {
        sp = section_point(s, x);
    }
    if (sp.z == 0.0) {
        return CLASS_NONE;
    }
    let p = load_profile(s.profile);
    let q = sp.xy;
    if (q.x < p.x_min || q.x > p.x_max) {
        return CLASS_NONE;
    }
    let inside = inside_profile(p, q);
    if (inside && q.y > 0.0) {
        return CLASS_ADD;
    }
    if ((inside && q.y < 0.0) || (q.y >= 0.0 && in_opening(p, q.x))) {
        return CLASS_SUB;
    }
    return CLASS_NONE;
}

// The earliest event of segment s (global index k) strictly after t_after. Without `ends` (none of
// its ends near the cell: a plain list entry) the segment is an infinite prism there: its events
// are the profile edges' and the wedge walls', and every point of them in the cell lies
// between the end lines (crates/groovers-core/src/bake/end_cells.rs).
fn segment_event(h: Header, s: Segment, k: u32, ends: bool, r: Ray, t_after: f32, best_in: Event) -> Event {
    var best = best_in;
    let p = load_profile(s.profile);
    let tol = h.epsilon;
    // The ray in the segment's cross-section: q(t) = q0 + t·qd (x lateral, y height).
    let q0 = vec2<f32>(dot(r.o.xy - s.a, s.left), r.o.z);
    let qd = vec2<f32>(dot(r.d.xy, s.left), r.d.z);

    // Profile edges.
    var a = profile_point(p, 0u);
    for (var i = 1u; i < p.n_points; i++) {
        let b = profile_point(p, i);
        let e = b - a;
        let denom = qd.x * e.y - qd.y * e.x;
        // A ray parallel to the edge's plane never crosses it (it may graze it: no change).
        if (abs(denom) > 1e-12) {
            let w = a - q0;
            let t = (w.x * e.y - w.y * e.x) / denom;
            let u = (w.x * qd.y - w.y * qd.x) / denom;
            if (t > t_after && t < best.t + tol && u >= 0.0 && u <= 1.0
                && (!ends || within_ends_tol(s, ray_at(r, t).xy, tol))) {
                best = earlier(best, Event(t, KIND_EDGE, k, i - 1u), tol);
            }
        }
        a = b;
    }

    // The wedge walls over the opening: vertical planes x = lo, x = hi for y ≥ 0.
    if (abs(qd.x) > 1e-12) {
        for (var i = 0u; i < p.n_opening; i++) {
            let iv = opening_interval(p, i);
            for (var side = 0u; side < 2u; side++) {
                let t = (iv[side] - q0.x) / qd.x;
                if (t > t_after && t < best.t + tol && q0.y + t * qd.y >= -tol
                    && (!ends || within_ends_tol(s, ray_at(r, t).xy, tol))) {
                    best = earlier(best, Event(t, KIND_WEDGE, k, 0u), tol);
                }
            }
        }
    }

    if (!ends) {
        return best;
    }
    // The end lines, where they bound the strip. Not a round end's line: there the straight
    // part and the revolved cap meet without a step, so nothing changes on crossing it.
    for (var side = 0u; side < 2u; side++) {
        let line = select(s.end, s.start, side == 0u);
        let other = select(s.start, s.end, side == 0u);
        if (line.w == END_ROUND) {
            continue;
        }
        let denom = dot(line.xy, r.d.xy);
        if (abs(denom) > 1e-12) {
            let t = (line.z - dot(line.xy, r.o.xy)) / denom;
            let x = q0.x + t * qd.x;
            if (t > t_after && t < best.t + tol && x >= p.x_min - tol && x <= p.x_max + tol
                && dot(other.xy, ray_at(r, t).xy) >= other.z - tol) {
                best = earlier(best, Event(t, KIND_CLIP, k, side), tol);
            }
        }
    }

    // Round caps: the profile revolved about the endpoint (DESIGN §3 "Free end"). One call
    // site, so that the shader compiler inlines the cap code once.
    for (var which = 0u; which < 2u; which++) {
        if (select(s.end.w, s.start.w, which == 0u) == END_ROUND) {
            best = cap_events(h, s, k, p, which, r, t_after, best);
        }
    }
    return best;
}
