// ends.wgsl — the ends of a segment (paper §4.4): round caps revolve the profile about the
// endpoint, as a rotating tool leaves it; mitres, T-junction clips and butt ends are the clip
// lines of feature.wgsl. Here: the cap's events along a ray, and the direction in which the
// cross-section x grows past a cap (for normals).

// Whether x lies past the round end `which` (0 start, 1 end) of s, with tol slack.
fn past_cap(s: Segment, which: u32, xy: vec2<f32>, tol: f32) -> bool {
    if (which == 0u) {
        return dot(s.start.xy, xy) <= s.start.z + tol && dot(s.end.xy, xy) >= s.end.z - tol;
    }
    return dot(s.end.xy, xy) <= s.end.z + tol && dot(s.start.xy, xy) >= s.start.z - tol;
}

// Roots of a·t² + 2·b·t + c = 0 (NaN where there are none); a near zero makes it linear.
fn quadratic_roots(a: f32, b: f32, c: f32) -> vec2<f32> {
    if (abs(a) < 1e-12) {
        if (abs(b) < 1e-20) {
            return vec2<f32>(INF, INF);
        }
        let t = -c / (2.0 * b);
        return vec2<f32>(t, INF);
    }
    let disc = b * b - a * c;
    if (disc < 0.0) {
        return vec2<f32>(INF, INF);
    }
    // The numerically stable pair: q = −(b + sign(b)·√disc), roots q/a and c/q.
    let q = -(b + select(-1.0, 1.0, b >= 0.0) * sqrt(disc));
    var t1 = q / a;
    var t2 = INF;
    if (q != 0.0) {
        t2 = c / q;
    }
    return vec2<f32>(t1, t2);
}

// Events of the round cap at end `which` of s: revolved profile edges (cones, cylinders and
// discs), revolved opening walls (cylinders, y ≥ 0) and the seam where the two half-profiles
// meet (the vertical plane through the endpoint along the path). `scale` is the profile's
// (width, depth) factor at that end (1, 1 unless the segment is perturbed: paper §4.5).
fn cap_events(h: Header, s: Segment, k: u32, p: Profile, which: u32, scale: vec2<f32>, r: Ray,
              t_after: f32, best_in: Event) -> Event {
    var best = best_in;
    let tol = h.epsilon;
    // The loops over two roots and two walls below run to `two`, 2 (every profile has at least
    // 3 points) as a value the shader compiler cannot see: it unrolls a loop of constant count
    // into a copy of its body a turn, and on a CPU rasteriser every copy of this code costs
    // every ray that reaches a cap, run or not (docs/performance.md). Small loops elsewhere are
    // cheaper unrolled.
    let two = min(2u, p.n_points);
    let centre = select(segment_end(s), s.a, which == 0u);
    // Horizontal offset from the axis: w(t) = w0 + t·dxy; ρ(t)² = |w(t)|².
    let w0 = r.o.xy - centre;
    let dxy = r.d.xy;
    let aa = dot(dxy, dxy);
    let bw = dot(w0, dxy);
    let cw = dot(w0, w0);
    var a = profile_point(p, 0u) * scale;
    for (var i = 1u; i < p.n_points; i++) {
        let b = profile_point(p, i) * scale;
        let e = b - a;
        if (abs(e.y) < 1e-12) {
            // A horizontal edge sweeps a flat ring at height a.y.
            if (r.d.z != 0.0) {
                let t = (a.y - r.o.z) / r.d.z;
                let xy = r.o.xy + r.d.xy * t;
                let sigma = sign_of(dot(xy - s.a, s.left)) * length(xy - centre);
                if (t > t_after && t < best.t + tol && sigma >= min(a.x, b.x) - tol
                    && sigma <= max(a.x, b.x) + tol && past_cap(s, which, xy, tol)) {
                    best = earlier(best, Event(t, KIND_EDGE, k, i - 1u), tol);
                }
            }
        } else {
            // Along the edge, the section x as a function of the ray parameter: α + β·t.
            let slope = e.x / e.y;
            let alpha = a.x + (r.o.z - a.y) * slope;
            let beta = r.d.z * slope;
            let roots = quadratic_roots(aa - beta * beta, bw - alpha * beta, cw - alpha * alpha);
            for (var m = 0u; m < two; m++) {
                let t = roots[m];
                if (t > t_after && t < best.t + tol) {
                    let y = r.o.z + r.d.z * t;
                    let xe = alpha + beta * t;
                    let xy = r.o.xy + r.d.xy * t;
                    let side = sign_of(dot(xy - s.a, s.left));
                    // The root must lie on the edge, on the half-profile of its side.
                    if (y >= min(a.y, b.y) - tol && y <= max(a.y, b.y) + tol
                        && xe * side >= -tol && past_cap(s, which, xy, tol)) {
                        best = earlier(best, Event(t, KIND_EDGE, k, i - 1u), tol);
                    }
                }
            }
        }
        a = b;
    }
    // Revolved wedge walls: |w(t)| = |x_o| for y ≥ 0, on the side of x_o's sign.
    for (var i = 0u; i < p.n_opening; i++) {
        let iv = opening_interval(p, i) * scale.x;
        for (var bound = 0u; bound < two; bound++) {
            let xo = iv[bound];
            if (xo == 0.0) {
                continue;
            }
            let roots = quadratic_roots(aa, bw, cw - xo * xo);
            for (var m = 0u; m < two; m++) {
                let t = roots[m];
                if (t > t_after && t < best.t + tol) {
                    let xy = r.o.xy + r.d.xy * t;
                    let side = sign_of(dot(xy - s.a, s.left));
                    if (r.o.z + r.d.z * t >= -tol && xo * side > 0.0 && past_cap(s, which, xy, tol)) {
                        best = earlier(best, Event(t, KIND_WEDGE, k, 0u), tol);
                    }
                }
            }
        }
    }
    // The seam: lateral offset 0 past the end.
    let denom = dot(r.d.xy, s.left);
    if (abs(denom) > 1e-12) {
        let t = -dot(r.o.xy - s.a, s.left) / denom;
        let xy = r.o.xy + r.d.xy * t;
        let rho = length(xy - centre);
        if (t > t_after && t < best.t + tol && past_cap(s, which, xy, tol)
            && rho <= max(p.x_max, -p.x_min) * scale.x + tol) {
            best = earlier(best, Event(t, KIND_CLIP, k, 2u + which), tol);
        }
    }
    return best;
}

fn within_ends_tol(s: Segment, xy: vec2<f32>, tol: f32) -> bool {
    return dot(s.start.xy, xy) >= s.start.z - tol && dot(s.end.xy, xy) >= s.end.z - tol;
}

// The direction in which the section coordinate x grows at xy: `left` between the end lines,
// sign·(radial direction) past a round cap.
fn section_x_axis(s: Segment, xy: vec2<f32>) -> vec2<f32> {
    let past_start = dot(s.start.xy, xy) < s.start.z;
    let past_end = dot(s.end.xy, xy) < s.end.z;
    var centre = s.a;
    if (past_start && is_round(s.start.w)) {
        centre = s.a;
    } else if (past_end && is_round(s.end.w)) {
        centre = segment_end(s);
    } else {
        return s.left;
    }
    let w = xy - centre;
    let rho = length(w);
    if (rho < 1e-20) {
        return s.left;
    }
    return sign_of(dot(xy - s.a, s.left)) * w / rho;
}
