// feature.wgsl — one feature in its 2D cross-section (paper §4.2).
//
// A straight segment sweeps its profile along its axis, so every question about it is asked in
// the plane across it: a point's class (ADD, SUB or NONE, docs/semantics.md) from its
// cross-section coordinates (lateral offset x, height y), and a ray's events (where its
// cross-section line meets a profile edge, an opening's wedge wall or an end line) from the
// ray mapped into that plane. Round ends (§4.4) are in ends.wgsl.

// ---------------------------------------------------------------------------------------------
// Classification (docs/semantics.md "The surface")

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
// past a round cap the revolved coordinate (±√(x² + t²), y) of docs/semantics.md "Free end"; w is 0
// where the segment has no say (past any other end).
fn section_point(s: Segment, x: vec3<f32>) -> vec3<f32> {
    let lateral = dot(x.xy - s.a, s.left);
    let past_start = dot(s.start.xy, x.xy) < s.start.z;
    let past_end = dot(s.end.xy, x.xy) < s.end.z;
    if (!past_start && !past_end) {
        return vec3<f32>(lateral, x.z, 1.0);
    }
    if (past_start && !past_end && is_round(s.start.w)) {
        return vec3<f32>(sign_of(lateral) * length(x.xy - s.a), x.z, 1.0);
    }
    if (past_end && !past_start && is_round(s.end.w)) {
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
    var q = sp.xy;
    if (s.perturbed) {
        // The profile scaled at the point (paper §4.5); where a factor is 0 there is nothing.
        let f = factors_along(s, dot(x.xy - s.a, s.dir));
        if (f.x <= 0.0 || f.y <= 0.0) {
            return CLASS_NONE;
        }
        q = q / f;
    }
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
fn segment_event(h: Header, s: Segment, k: u32, ends: bool, r: Ray, t_after: f32, t_until: f32)
    -> Event {
    var best = no_event();
    let p = load_profile(s.profile);
    let tol = h.epsilon;
    // The ray in the segment's cross-section: q(t) = q0 + t·qd (x lateral, y height).
    let q0 = vec2<f32>(dot(r.o.xy - s.a, s.left), r.o.z);
    let qd = vec2<f32>(dot(r.d.xy, s.left), r.d.z);

    if (s.perturbed) {
        best = perturbed_section_events(h, s, k, p, ends, r, q0, qd, t_after, best);
    } else {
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
    }

    if (!ends) {
        return best;
    }
    // The round caps the ray can meet before the march stops looking (t_until, the cell's far
    // side). A cap's events lie past its end line (past_cap, with ε of slack), and the ray's
    // points from t_after to 2ε past t_until lie on a line segment, within 2ε of the one from p0
    // to p1: if both of these are more than 4ε inside the line (2ε for that run, ε of slack, ε
    // for rounding), the cap has no event there. An event past that, or none, is the same to the
    // march (it stops at the cell's side either way), but for ties within ε: only a chain of
    // coincident surfaces of several segments, each within ε of the next, reaching from the
    // cell's side over 2ε further, could be told apart, and such chains are one surface
    // (docs/semantics.md "Ties between coincident surfaces"). The loop below runs over these
    // caps only: on a CPU rasteriser a loop costs its body once per turn however many lanes
    // take it, so turns over both ends with the unneeded one skipped inside paid for both (and
    // with its constant count of two the compiler could unroll it into two copies of the cap
    // code, which cost whether they run or not: docs/performance.md).
    let reach = 4.0 * tol;
    let p0 = ray_at(r, t_after).xy;
    let p1 = ray_at(r, t_until).xy;
    var caps = 0u;
    for (var side = 0u; side < 2u; side++) {
        let line = select(s.end, s.start, side == 0u);
        let scale = select(s.scale.yw, s.scale.xz, side == 0u);
        // A perturbed end revolves the profile scaled at it; at a factor 0 there is no cap.
        if (is_round(line.w) && min(dot(line.xy, p0), dot(line.xy, p1)) - line.z <= reach
            && all(scale > vec2<f32>(0.0))) {
            caps |= 1u << side;
        }
    }
    // The end lines, where they bound the strip. Not a round end's line: there the straight
    // part and the revolved cap meet without a step, so nothing changes on crossing it.
    for (var side = 0u; side < 2u; side++) {
        let line = select(s.end, s.start, side == 0u);
        let other = select(s.start, s.end, side == 0u);
        if (is_round(line.w)) {
            continue;
        }
        // The strip there: the profile's, scaled by the end's width factor.
        let width = select(s.scale.y, s.scale.x, side == 0u);
        let denom = dot(line.xy, r.d.xy);
        if (abs(denom) > 1e-12) {
            let t = (line.z - dot(line.xy, r.o.xy)) / denom;
            let x = q0.x + t * qd.x;
            if (t > t_after && t < best.t + tol && x >= p.x_min * width - tol
                && x <= p.x_max * width + tol
                && dot(other.xy, ray_at(r, t).xy) >= other.z - tol) {
                best = earlier(best, Event(t, KIND_CLIP, k, side), tol);
            }
        }
    }

    // Round caps: the profile revolved about the endpoint (docs/semantics.md "Free end"). One call
    // site, so that the shader compiler inlines the cap code once. ROUND_ENDS in the condition
    // too: without it the compiler kept the loop (a turn of the cap code on every entry) in
    // pipelines with no round end, though `caps` is then always 0.
    while (ROUND_ENDS && caps != 0u) {
        let which = countTrailingZeros(caps);
        caps &= caps - 1u;
        let scale = select(s.scale.yw, s.scale.xz, which == 0u);
        best = cap_events(h, s, k, p, which, scale, r, t_after, best);
    }
    return best;
}

// ---------------------------------------------------------------------------------------------
// Perturbations (paper §4.5; crates/groovers-core/src/bake/perturbed.rs)
//
// A perturbed segment's profile is scaled by (width, depth) factors that change linearly along
// its axis from the start's values to the end's, and keep an end's values past it. The record's
// profile is already scaled by the path's largest factors, so these lie in [0, 1]. A point's
// section coordinates (x, y) classify as the profile's point (x / width, y / depth).

// The factors at `along`, the axial coordinate from the segment's start.
fn factors_along(s: Segment, along: f32) -> vec2<f32> {
    let f = clamp(along / s.length, 0.0, 1.0);
    return vec2<f32>(mix(s.scale.x, s.scale.y, f), mix(s.scale.z, s.scale.w, f));
}

// d(factors)/d(along) at `along`, for normals: between the ends the true factors' derivative
// (interpolated from the ends': a sine or poly comes cut into chords, whose slope is not the
// curve's), 0 past them.
fn factor_slopes(s: Segment, along: f32) -> vec2<f32> {
    if (along <= 0.0 || along >= s.length) {
        return vec2<f32>(0.0);
    }
    let f = along / s.length;
    return vec2<f32>(mix(s.slopes.x, s.slopes.y, f), mix(s.slopes.z, s.slopes.w, f));
}

// The events of a perturbed segment's profile edges and wedge walls. Along the ray the factors
// are linear in t on each of up to three pieces (before the start's plane across the axis,
// between the planes, past the end's; without `ends` the cell lies between them). On a piece
// the ray meets the surface of edge a → b (e = b − a) where (x/w, y/d) lies on the edge's line:
// times w·d, e.x·y·w − e.y·x·d + (e.y·a.x − e.x·a.y)·w·d = 0, a quadratic in t; and a wedge
// wall x = lo·w where a linear equation holds. `q0`, `qd`: the ray's section coordinates.
fn perturbed_section_events(h: Header, s: Segment, k: u32, p: Profile, ends: bool, r: Ray,
                            q0: vec2<f32>, qd: vec2<f32>, t_after: f32, best_in: Event) -> Event {
    var best = best_in;
    let tol = h.epsilon;
    let a0 = dot(r.o.xy - s.a, s.dir);
    let ad = dot(r.d.xy, s.dir);
    // The piece boundaries in t: where the ray's axial coordinate is 0 and L.
    var cuts = vec2<f32>(INF, INF);
    if (ends && abs(ad) > 1e-12) {
        let ta = -a0 / ad;
        let tb = (s.length - a0) / ad;
        cuts = vec2<f32>(min(ta, tb), max(ta, tb));
    }
    let slope = vec2<f32>(s.scale.y - s.scale.x, s.scale.w - s.scale.z) / s.length;
    for (var piece = 0u; piece < 3u; piece++) {
        var lo = -INF;
        var hi = INF;
        var inside_t = 0.0;
        if (cuts.x < INF) {
            lo = select(select(cuts.y, cuts.x, piece == 1u), -INF, piece == 0u);
            hi = select(select(INF, cuts.y, piece == 1u), cuts.x, piece == 0u);
            inside_t = select(select(cuts.y + 1.0, 0.5 * (cuts.x + cuts.y), piece == 1u),
                              cuts.x - 1.0, piece == 0u);
        } else if (piece > 0u) {
            break;
        }
        // The factors on this piece: f(t) = fc + ft·t (constant past an end).
        var fc = factors_along(s, a0 + ad * inside_t);
        var ft = vec2<f32>(0.0);
        let along_in = a0 + ad * inside_t;
        if (!ends || (along_in > 0.0 && along_in < s.length)) {
            fc = s.scale.xz + slope * a0;
            ft = slope * ad;
        }
        if (hi < t_after || lo > best.t + tol) {
            continue;
        }
        var a = profile_point(p, 0u);
        for (var i = 1u; i < p.n_points; i++) {
            let b = profile_point(p, i);
            let e = b - a;
            let c = e.y * a.x - e.x * a.y;
            // e.x·y·w − e.y·x·d + c·w·d, with x, y, w, d linear in t.
            let qa = e.x * qd.y * ft.x - e.y * qd.x * ft.y + c * ft.x * ft.y;
            let qb = e.x * (q0.y * ft.x + qd.y * fc.x) - e.y * (q0.x * ft.y + qd.x * fc.y)
                + c * (fc.x * ft.y + ft.x * fc.y);
            let qc = e.x * q0.y * fc.x - e.y * q0.x * fc.y + c * fc.x * fc.y;
            let roots = quadratic_roots(qa, 0.5 * qb, qc);
            for (var m = 0u; m < 2u; m++) {
                let t = roots[m];
                let f = fc + ft * t;
                if (t > t_after && t < best.t + tol && t >= lo - tol && t <= hi + tol
                    && f.x > 0.0 && f.y > 0.0) {
                    // Where along the edge, with ε of slack: the division by the factors
                    // rounds, and a ray through a vertex must meet one of its two edges.
                    let q = (q0 + qd * t) / f;
                    let u = dot(q - a, e) / dot(e, e);
                    let slack = tol / length(e);
                    if (u >= -slack && u <= 1.0 + slack
                        && (!ends || within_ends_tol(s, ray_at(r, t).xy, tol))) {
                        best = earlier(best, Event(t, KIND_EDGE, k, i - 1u), tol);
                    }
                }
            }
            a = b;
        }
        // The wedge walls over the opening: x = lo·w(t) for y ≥ 0.
        for (var i = 0u; i < p.n_opening; i++) {
            let iv = opening_interval(p, i);
            for (var side = 0u; side < 2u; side++) {
                let denom = qd.x - iv[side] * ft.x;
                if (abs(denom) > 1e-12) {
                    let t = (iv[side] * fc.x - q0.x) / denom;
                    if (t > t_after && t < best.t + tol && t >= lo - tol && t <= hi + tol
                        && fc.x + ft.x * t > 0.0 && q0.y + t * qd.y >= -tol
                        && (!ends || within_ends_tol(s, ray_at(r, t).xy, tol))) {
                        best = earlier(best, Event(t, KIND_WEDGE, k, 0u), tol);
                    }
                }
            }
        }
    }
    return best;
}
