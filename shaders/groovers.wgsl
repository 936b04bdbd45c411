// groovers.wgsl — ray-traces baked path features per pixel.
//
// Implements Bosch & Patow, "Real-Time Path-Based Surface Detail": §4.1 (walk the grid cells
// under the ray's 2D projection, skip cells the ray passes above), §4.2 (a feature evaluated in
// its 2D cross-section), §4.3 (several features combined by the CSG rule of DESIGN §3: any SUB →
// air, else any ADD → solid, else solid iff h < 0) and the hard shadows of §4.2, traced towards
// each light through the same data.
//
// Spaces: on a plane mesh texture space (u, v, h) *is* world space (x, y, z), so every vector
// here is in both at once. A later mesh type adds the tangent-frame change around `trace`.
//
// The packed layout read here is documented in docs/baked-format.md and written by
// crates/groovers-core/src/bake/pack.rs; the `Frame` uniform mirrors
// crates/groovers-gpu/src/uniforms.rs. Keep the three in sync.
//
// Method of one cell (the CSG of §4.3 done exactly): along the ray, the classification of every
// listed segment is constant between "events" — where the ray's cross-section line meets a
// profile edge, an opening's wedge wall, an end's clip line, or the base plane. The march steps
// from event to event in t order and classifies the midpoint of each interval; the first solid
// interval starts at the hit, and the event that opened it names the surface hit.

// ---------------------------------------------------------------------------------------------
// Bindings

struct Light {
    // x: 0 directional, 1 point.
    kind: vec4<f32>,
    // Directional: unit vector towards the light. Point: world position.
    vector: vec4<f32>,
    // Linear RGB colour × intensity.
    radiance: vec4<f32>,
};

struct Frame {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    forward: vec4<f32>,
    right: vec4<f32>,
    up: vec4<f32>,
    // Linear RGB ambient light.
    ambient: vec4<f32>,
    // Linear RGBA background (already sRGB-encoded in xyz for the colour target).
    background: vec4<f32>,
    // x: width, y: height, z: tan(fov/2) (perspective) or ortho_height/2, w: 0 persp, 1 ortho.
    view: vec4<f32>,
    // Proxy plane: x: size u, y: size v, z: h_top (the proxy's height), w: unused.
    proxy: vec4<f32>,
    // x: light count, y: shadows on, z: AOV mask (1 position, 2 normal, 4 depth), w: unused.
    flags: vec4<u32>,
    lights: array<Light, 8>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
// Per cell: [list texel offset, count | flags << 24, bits(h_max), bits(h_min)].
@group(0) @binding(1) var grid_tex: texture_2d<u32>;
// Header, profiles, materials, segments and cell lists (docs/baked-format.md).
@group(0) @binding(2) var data_tex: texture_2d<f32>;
@group(0) @binding(3) var<storage, read_write> out_position: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> out_normal: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> out_depth: array<f32>;
// Material index + 1 (0 = miss, so a cleared buffer reads as all misses).
@group(0) @binding(6) var<storage, read_write> out_material: array<i32>;

const MAX_LIGHTS: u32 = 8u;
const AOV_POSITION: u32 = 1u;
const AOV_NORMAL: u32 = 2u;
const AOV_DEPTH: u32 = 4u;

// Texels per segment record, and where the header keeps things (docs/baked-format.md).
const SEGMENT_TEXELS: u32 = 4u;
// End kinds (w of a segment's clip texels): 0 butt, 1 round, 2 mitre, 3 intersected.
const END_ROUND: f32 = 1.0;
// The count channel of a grid texel carries flags above bit 24.
const COUNT_MASK: u32 = 0xffffffu;

// Event kinds, in the order that wins ties between coincident surfaces (DESIGN §3 "Which
// surface is seen": the wedge-cut wall first, then profile edges, the base, other walls).
const KIND_WEDGE: u32 = 0u;
const KIND_EDGE: u32 = 1u;
const KIND_BASE: u32 = 2u;
const KIND_CLIP: u32 = 3u;
const KIND_NONE: u32 = 4u;

const INF: f32 = 3.4e38;

// Bounds on every loop, so no pixel can spin: events per cell march, cells per ray.
const MAX_MARCH_STEPS: u32 = 512u;
const MAX_CELL_STEPS: u32 = 32768u;

// ---------------------------------------------------------------------------------------------
// Data texture access

// The data texture is always DATA_WIDTH = 2^DATA_WIDTH_LOG2 texels wide (docs/baked-format.md),
// so a texel index becomes coordinates by mask and shift: integer division is slow on some
// targets (lavapipe divides lane by lane).
const DATA_WIDTH_LOG2: u32 = 12u;

fn texel(i: u32) -> vec4<f32> {
    let mask = (1u << DATA_WIDTH_LOG2) - 1u;
    return textureLoad(data_tex, vec2<u32>(i & mask, i >> DATA_WIDTH_LOG2), 0);
}

// One float of a run of values packed four to a texel from texel `base`.
fn packed(base: u32, i: u32) -> f32 {
    return texel(base + i / 4u)[i % 4u];
}

struct Header {
    segments_at: u32,
    materials_at: u32,
    nx: u32,
    ny: u32,
    cell: vec2<f32>,
    extent: vec2<f32>,
    h_min: f32,
    h_max: f32,
    base_material: u32,
    // ε of DESIGN §3 (1e-6 × surface size): the tie tolerance between events, in world units.
    epsilon: f32,
};

fn load_header() -> Header {
    let t1 = texel(1u);
    let t2 = texel(2u);
    let t3 = texel(3u);
    let t4 = texel(4u);
    return Header(u32(t1.x), u32(t1.z), u32(t2.x), u32(t2.y), t2.zw, t3.xy, t3.z, t3.w,
                  u32(t4.x), t4.y);
}

struct Segment {
    a: vec2<f32>,
    dir: vec2<f32>,
    length: f32,
    // Unit normal to the left of dir: the profile's +x.
    left: vec2<f32>,
    profile: u32,
    material: u32,
    // Clip lines: the segment keeps dot(xy, X) ≥ z; w is the end kind.
    start: vec4<f32>,
    end: vec4<f32>,
};

fn load_segment(h: Header, k: u32) -> Segment {
    let base = h.segments_at + k * SEGMENT_TEXELS;
    let t0 = texel(base);
    let t1 = texel(base + 1u);
    return Segment(t0.xy, t0.zw, t1.x, vec2<f32>(-t0.w, t0.z), u32(t1.y), u32(t1.z),
                   texel(base + 2u), texel(base + 3u));
}

struct Profile {
    n_points: u32,
    n_opening: u32,
    x_min: f32,
    x_max: f32,
    points_at: u32,
    opening_at: u32,
    facets_at: u32,
};

fn load_profile(at: u32) -> Profile {
    let t0 = texel(at);
    let n = u32(t0.x);
    let n_open = u32(t0.y);
    let points_at = at + 2u;
    let opening_at = points_at + (n + 1u) / 2u;
    let facets_at = opening_at + (n_open + 1u) / 2u;
    return Profile(n, n_open, t0.z, t0.w, points_at, opening_at, facets_at);
}

fn profile_point(p: Profile, i: u32) -> vec2<f32> {
    let t = texel(p.points_at + i / 2u);
    return select(t.zw, t.xy, (i & 1u) == 0u);
}

// Opening interval i as (lo, hi).
fn opening_interval(p: Profile, i: u32) -> vec2<f32> {
    let t = texel(p.opening_at + i / 2u);
    return select(t.zw, t.xy, (i & 1u) == 0u);
}

// Segment index j of a cell list starting at texel `at`.
fn list_entry(at: u32, j: u32) -> u32 {
    return u32(packed(at, j));
}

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

// How segment s classifies the point x (ADD, SUB or NONE).
fn classify(s: Segment, x: vec3<f32>) -> u32 {
    let sp = section_point(s, x);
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

// The state of a point: solid or air, and which segment first adds material there.
struct Solidity {
    solid: bool,
    // Material of the lowest-index segment classifying the point ADD; NO_MATERIAL if none.
    add_material: u32,
};

const NO_MATERIAL: u32 = 0xffffffffu;

// CSG over a cell's list: any SUB → air; else any ADD → solid; else solid iff below the base.
fn solid_at(h: Header, list_at: u32, count: u32, x: vec3<f32>) -> Solidity {
    var add_material = NO_MATERIAL;
    for (var j = 0u; j < count; j++) {
        let s = load_segment(h, list_entry(list_at, j));
        let c = classify(s, x);
        if (c == CLASS_SUB) {
            return Solidity(false, NO_MATERIAL);
        }
        if (c == CLASS_ADD && add_material == NO_MATERIAL) {
            add_material = s.material;
        }
    }
    return Solidity(add_material != NO_MATERIAL || x.z < 0.0, add_material);
}

// ---------------------------------------------------------------------------------------------
// Events along a ray

struct Event {
    t: f32,
    kind: u32,
    // Global segment index (for KIND_BASE: unused).
    seg: u32,
    // KIND_EDGE: the profile edge; KIND_CLIP: 0 start, 1 end; KIND_WEDGE: unused.
    part: u32,
};

fn no_event() -> Event {
    return Event(INF, KIND_NONE, 0u, 0u);
}

// Keeps the earlier of two events; within `tol` of each other they are one surface, and the
// kind (then the lower segment index, which came first) decides which one it is.
fn earlier(best: Event, e: Event, tol: f32) -> Event {
    if (e.t < best.t - tol) {
        return e;
    }
    if (abs(e.t - best.t) <= tol && e.kind < best.kind) {
        return e;
    }
    return best;
}

struct Ray {
    o: vec3<f32>,
    d: vec3<f32>,
};

fn ray_at(r: Ray, t: f32) -> vec3<f32> {
    return r.o + r.d * t;
}

// The earliest event of segment s (global index k) strictly after t_after.
fn segment_event(h: Header, s: Segment, k: u32, r: Ray, t_after: f32, best_in: Event) -> Event {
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
                && within_ends_tol(s, ray_at(r, t).xy, tol)) {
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
                    && within_ends_tol(s, ray_at(r, t).xy, tol)) {
                    best = earlier(best, Event(t, KIND_WEDGE, k, 0u), tol);
                }
            }
        }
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
// meet (the vertical plane through the endpoint along the path).
fn cap_events(h: Header, s: Segment, k: u32, p: Profile, which: u32, r: Ray, t_after: f32,
              best_in: Event) -> Event {
    var best = best_in;
    let tol = h.epsilon;
    let centre = select(segment_end(s), s.a, which == 0u);
    // Horizontal offset from the axis: w(t) = w0 + t·dxy; ρ(t)² = |w(t)|².
    let w0 = r.o.xy - centre;
    let dxy = r.d.xy;
    let aa = dot(dxy, dxy);
    let bw = dot(w0, dxy);
    let cw = dot(w0, w0);
    var a = profile_point(p, 0u);
    for (var i = 1u; i < p.n_points; i++) {
        let b = profile_point(p, i);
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
            for (var m = 0u; m < 2u; m++) {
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
        let iv = opening_interval(p, i);
        for (var bound = 0u; bound < 2u; bound++) {
            let xo = iv[bound];
            if (xo == 0.0) {
                continue;
            }
            let roots = quadratic_roots(aa, bw, cw - xo * xo);
            for (var m = 0u; m < 2u; m++) {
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
            && rho <= max(p.x_max, -p.x_min) + tol) {
            best = earlier(best, Event(t, KIND_CLIP, k, 2u + which), tol);
        }
    }
    return best;
}

fn within_ends_tol(s: Segment, xy: vec2<f32>, tol: f32) -> bool {
    return dot(s.start.xy, xy) >= s.start.z - tol && dot(s.end.xy, xy) >= s.end.z - tol;
}

// The earliest event of the cell's segments and the base plane strictly after t_after.
fn next_event(h: Header, list_at: u32, count: u32, r: Ray, t_after: f32) -> Event {
    var best = no_event();
    if (r.d.z != 0.0) {
        let tz = -r.o.z / r.d.z;
        if (tz > t_after) {
            best = Event(tz, KIND_BASE, 0u, 0u);
        }
    }
    for (var j = 0u; j < count; j++) {
        let k = list_entry(list_at, j);
        best = segment_event(h, load_segment(h, k), k, r, t_after, best);
    }
    return best;
}

// ---------------------------------------------------------------------------------------------
// Hits

struct Hit {
    found: bool,
    t: f32,
    // Unit normal of the surface hit, facing the ray.
    normal: vec3<f32>,
    material: u32,
};

fn no_hit() -> Hit {
    return Hit(false, INF, vec3<f32>(0.0, 0.0, 1.0), 0u);
}

fn facing(n: vec3<f32>, d: vec3<f32>) -> vec3<f32> {
    return select(n, -n, dot(n, d) > 0.0);
}

// The direction in which the section coordinate x grows at xy: `left` between the end lines,
// sign·(radial direction) past a round cap.
fn section_x_axis(s: Segment, xy: vec2<f32>) -> vec2<f32> {
    let past_start = dot(s.start.xy, xy) < s.start.z;
    let past_end = dot(s.end.xy, xy) < s.end.z;
    var centre = s.a;
    if (past_start && s.start.w == END_ROUND) {
        centre = s.a;
    } else if (past_end && s.end.w == END_ROUND) {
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

// A groove's wall (wedge, end plane, cap cylinder) that cuts through another feature's ridge
// has the cut feature's material, and this rule comes first (DESIGN §3): the lowest-index
// segment adding material just past the wall; else `own`, the wall's segment's material.
fn cut_material(inside: Solidity, own: u32) -> u32 {
    return select(own, inside.add_material, inside.add_material != NO_MATERIAL);
}

// The surface named by event e, hit at t; `inside` is the state just past the hit (solid).
fn surface_hit(h: Header, r: Ray, e: Event, t: f32, inside: Solidity) -> Hit {
    var n = vec3<f32>(0.0, 0.0, 1.0);
    var material = h.base_material;
    switch e.kind {
        case KIND_EDGE: {
            let s = load_segment(h, e.seg);
            let p = load_profile(s.profile);
            let edge = profile_point(p, e.part + 1u) - profile_point(p, e.part);
            // Cross-section normal (−ey, ex) mapped to world: the section's x axis is `left`
            // on the straight part and the signed radial direction on a round cap.
            let x_axis = section_x_axis(s, ray_at(r, t).xy);
            n = normalize(vec3<f32>(x_axis * -edge.y, edge.x));
            let facet = packed(p.facets_at, e.part);
            material = select(s.material, u32(facet), facet >= 0.0);
        }
        case KIND_WEDGE: {
            let s = load_segment(h, e.seg);
            n = vec3<f32>(section_x_axis(s, ray_at(r, t).xy), 0.0);
            material = cut_material(inside, s.material);
        }
        case KIND_CLIP: {
            // An end wall (butt, mitre, T-clip: parts 0, 1) or a round cap's seam (2, 3).
            let s = load_segment(h, e.seg);
            let line = select(s.end, s.start, e.part == 0u);
            n = select(vec3<f32>(line.xy, 0.0), vec3<f32>(s.left, 0.0), e.part >= 2u);
            material = cut_material(inside, s.material);
        }
        default: {
            // KIND_BASE, and KIND_NONE: a solid interval that opens exactly where the march
            // began (the ray crossed into solid on a cell line through rounding); the base is the
            // only surface every cell shares.
        }
    }
    return Hit(true, t, facing(n, r.d), material);
}

// March one cell's interval [ta, tb] event by event; the first solid interval is the hit.
fn march_cell(h: Header, list_at: u32, count: u32, r: Ray, ta: f32, tb: f32) -> Hit {
    let tol = h.epsilon;
    var t_cur = ta;
    var e_cur = no_event();
    // The first search starts tol before ta: an event within tol of ta is the surface there
    // (rounding may put it on either side). One call site, so it is inlined once.
    var after = ta - tol;
    var started = false;
    for (var step = 0u; step < MAX_MARCH_STEPS; step++) {
        let e = next_event(h, list_at, count, r, after);
        if (!started) {
            started = true;
            if (e.t <= ta + tol) {
                e_cur = e;
                t_cur = max(ta, e.t);
                after = t_cur;
                continue;
            }
        }
        let t_next = min(e.t, tb);
        let inside = solid_at(h, list_at, count, ray_at(r, 0.5 * (t_cur + t_next)));
        if (inside.solid) {
            return surface_hit(h, r, e_cur, t_cur, inside);
        }
        if (e.t >= tb) {
            break;
        }
        t_cur = e.t;
        e_cur = e;
        after = e.t;
    }
    return no_hit();
}

// Solid beyond the grid: no features there, so solid iff below the base (DESIGN §3 is silent;
// docs/semantics.md). The first solid point of [t0, t1] outside the grid, if any.
fn outside_hit(h: Header, r: Ray, t0: f32, t1: f32) -> Hit {
    let base_material = h.base_material;
    if (t1 < t0) {
        return no_hit();
    }
    let x0 = ray_at(r, t0);
    if (x0.z < 0.0) {
        // Already below the base where the grid ends: the rectangle's side is a wall of base
        // material, facing along the axis of the side crossed.
        let d = vec4<f32>(abs(x0.x), abs(x0.x - h.extent.x), abs(x0.y), abs(x0.y - h.extent.y));
        var n = vec3<f32>(1.0, 0.0, 0.0);
        if (min(d.z, d.w) < min(d.x, d.y)) {
            n = vec3<f32>(0.0, 1.0, 0.0);
        }
        return Hit(true, t0, facing(n, r.d), base_material);
    }
    if (r.d.z < 0.0) {
        let tz = -r.o.z / r.d.z;
        if (tz >= t0 && tz <= t1) {
            return Hit(true, tz, vec3<f32>(0.0, 0.0, 1.0), base_material);
        }
    }
    return no_hit();
}

// A ray parameter step that takes the ray ε below a plane it crosses going down.
fn past_floor(h: Header, r: Ray) -> f32 {
    return h.epsilon / max(-r.d.z, 1e-6);
}

// The first point in [t_start, t_end] where the ray passes from air into solid (§4.1: cells
// under the ray's 2D projection, in order; cells the ray passes above are skipped).
fn trace(h: Header, r: Ray, t_start: f32, t_end: f32) -> Hit {
    // The ray's parameter range over the grid's rectangle [0, extent] (slab test).
    var t_gin = t_start;
    var t_gout = t_end;
    for (var axis = 0u; axis < 2u; axis++) {
        if (r.d[axis] != 0.0) {
            let ta = (0.0 - r.o[axis]) / r.d[axis];
            let tb = (h.extent[axis] - r.o[axis]) / r.d[axis];
            t_gin = max(t_gin, min(ta, tb));
            t_gout = min(t_gout, max(ta, tb));
        } else if (r.o[axis] < 0.0 || r.o[axis] > h.extent[axis]) {
            t_gout = -INF;
        }
    }
    if (t_gin > t_gout) {
        return outside_hit(h, r, t_start, t_end);
    }
    if (t_gin > t_start) {
        let before = outside_hit(h, r, t_start, t_gin);
        if (before.found) {
            return before;
        }
    }

    // 2D DDA over the cells (Amanatides & Woo), starting in the cell holding the entry point.
    let p0 = ray_at(r, t_gin).xy;
    var cell = vec2<i32>(clamp(vec2<i32>(floor(p0 / h.cell)), vec2<i32>(0),
                               vec2<i32>(i32(h.nx) - 1, i32(h.ny) - 1)));
    let step_dir = vec2<i32>(select(-1, 1, r.d.x >= 0.0), select(-1, 1, r.d.y >= 0.0));
    var t_in = t_gin;
    for (var n = 0u; n < MAX_CELL_STEPS; n++) {
        // Where the ray leaves this cell.
        var t_out = t_gout;
        for (var axis = 0u; axis < 2u; axis++) {
            if (r.d[axis] != 0.0) {
                let edge = f32(cell[axis] + select(0, 1, step_dir[axis] > 0)) * h.cell[axis];
                t_out = min(t_out, (edge - r.o[axis]) / r.d[axis]);
            }
        }
        t_out = max(t_out, t_in);

        let g = textureLoad(grid_tex, vec2<u32>(cell), 0);
        let count = g.y & COUNT_MASK;
        let h_max = bitcast<f32>(g.z);
        let h_min = bitcast<f32>(g.w);
        // The part of [t_in, t_out] inside the cell's height slab [h_min, h_max]; below the
        // slab everything is solid (below every listed profile, and h < 0).
        // Past the slab's floor (going down) the march runs on by a hair, so that its last
        // interval lies in that solid and the floor itself is found as a hit.
        var ta = t_in;
        var tb = t_out;
        if (r.d.z < 0.0) {
            ta = max(ta, (h_max - r.o.z) / r.d.z);
            tb = min(tb, (h_min - r.o.z) / r.d.z + past_floor(h, r));
        } else if (r.d.z > 0.0) {
            tb = min(tb, (h_max - r.o.z) / r.d.z);
        }
        let z_in = r.o.z + r.d.z * t_in;
        if (z_in < h_min) {
            // Entered the cell below everything it holds: the wall is on the cell line.
            ta = t_in;
            tb = t_in;
        }
        if (ta <= tb) {
            let hit = march_cell(h, g.x, count, r, ta, tb);
            if (hit.found) {
                return hit;
            }
        }
        if (t_out >= t_gout) {
            break;
        }
        // Step into the neighbour across the nearer cell line.
        var axis_next = 0u;
        var t_x = INF;
        var t_y = INF;
        if (r.d.x != 0.0) {
            t_x = (f32(cell.x + select(0, 1, step_dir.x > 0)) * h.cell.x - r.o.x) / r.d.x;
        }
        if (r.d.y != 0.0) {
            t_y = (f32(cell.y + select(0, 1, step_dir.y > 0)) * h.cell.y - r.o.y) / r.d.y;
        }
        if (t_y < t_x) {
            axis_next = 1u;
        }
        cell[axis_next] += step_dir[axis_next];
        if (cell.x < 0 || cell.y < 0 || cell.x >= i32(h.nx) || cell.y >= i32(h.ny)) {
            break;
        }
        t_in = t_out;
    }
    if (t_gout < t_end) {
        return outside_hit(h, r, t_gout, t_end);
    }
    return no_hit();
}

// ---------------------------------------------------------------------------------------------
// Camera, shading, output

// The ray through a pixel centre, exactly as DESIGN §2 defines it.
fn camera_ray(pixel: vec2<f32>) -> Ray {
    let size = frame.view.xy;
    let ndc = vec2<f32>(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
    let aspect = size.x / size.y;
    let k = frame.view.z;
    if (frame.view.w == 0.0) {
        let d = frame.forward.xyz + frame.right.xyz * (ndc.x * aspect * k) + frame.up.xyz * (ndc.y * k);
        return Ray(frame.eye.xyz, normalize(d));
    }
    let o = frame.eye.xyz + frame.right.xyz * (ndc.x * aspect * k) + frame.up.xyz * (ndc.y * k);
    return Ray(o, frame.forward.xyz);
}

fn srgb_encode(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    return select(1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - 0.055, 12.92 * x, x <= vec3<f32>(0.0031308));
}

// A material's Blinn-Phong parameters.
struct Material {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    shininess: f32,
};

fn load_material(h: Header, m: u32) -> Material {
    let m0 = texel(h.materials_at + 2u * m);
    let m1 = texel(h.materials_at + 2u * m + 1u);
    return Material(m0.xyz, m1.xyz, m0.w);
}

// Light i as seen from x: unit vector towards it, 1/d² scale (1 for directional lights) and
// distance (INF for directional lights).
struct LightSample {
    l: vec3<f32>,
    scale: f32,
    dist: f32,
};

fn light_sample(i: u32, x: vec3<f32>) -> LightSample {
    let light = frame.lights[i];
    if (light.kind.x == 1.0) {
        let to = light.vector.xyz - x;
        let dist = length(to);
        return LightSample(to / dist, 1.0 / (dist * dist), dist);
    }
    return LightSample(light.vector.xyz, 1.0, INF);
}

// One light's Blinn-Phong term (DESIGN §3 "Shading"), for n·l > 0.
fn light_term(m: Material, n: vec3<f32>, v: vec3<f32>, ls: LightSample, radiance: vec3<f32>) -> vec3<f32> {
    let half_vec = normalize(ls.l + v);
    let n_dot_h = max(dot(n, half_vec), 0.0);
    // 0^0 = 1 (DESIGN §2); WGSL's pow is undefined at 0.
    var spec = 1.0;
    if (m.shininess > 0.0) {
        spec = select(0.0, pow(n_dot_h, m.shininess), n_dot_h > 0.0);
    }
    return radiance * ls.scale * (m.diffuse * dot(n, ls.l) + m.specular * spec);
}

@vertex
fn vs_proxy(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    // The plane's proxy: the rectangle [0, sx] × [0, sy] lifted to h_top, as two triangles.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0));
    let c = corners[index] * frame.proxy.xy;
    return frame.view_proj * vec4<f32>(c, frame.proxy.z, 1.0);
}

@fragment
fn fs_surface(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let h = load_header();
    let eye_ray = camera_ray(frag.xy);
    let pixel = vec2<u32>(frag.xy);
    let index = pixel.y * u32(frame.view.x) + pixel.x;

    // Enter at the proxy (the plane lifted to h_top); an eye inside the slab starts at itself.
    var t0 = 0.0;
    var r = eye_ray;
    if (eye_ray.o.z > frame.proxy.z) {
        if (eye_ray.d.z >= 0.0) {
            return frame.background;
        }
        t0 = (frame.proxy.z - eye_ray.o.z) / eye_ray.d.z;
        // Trace from the entry point, not from the eye: in f32, z = o.z + d.z·t near the slab
        // keeps only ulp(o.z) of precision, and with the eye far above the slab (2 units over
        // a 0.8-unit plane: ulp 2.4e-7) that swallows the ε-sized step past the floor that
        // makes the base plane a hit (`past_floor`), so the last interval's midpoint read
        // h = 0, "air", and the pixel missed (pin-holes along arcs). From the entry point,
        // whose z is h_top exactly, z is exact to ulp(h_top − h_min), far below ε.
        r = Ray(vec3<f32>(ray_at(eye_ray, t0).xy, frame.proxy.z), eye_ray.d);
    }
    // Below h_min everything is solid, so the hit comes at the latest there.
    var t_end = INF;
    if (r.d.z < 0.0) {
        t_end = (h.h_min - r.o.z) / r.d.z + 2.0 * past_floor(h, r);
    }
    // Ray 0 is the primary ray; ray i + 1 the shadow ray towards light i (§4.2). One call
    // site of `trace`, so that the shader compiler inlines the tracer once, not once per ray
    // kind: on a CPU rasteriser (lavapipe) the cost follows the code's size.
    var surface = no_hit();
    var x = vec3<f32>(0.0);
    var m = Material(vec3<f32>(0.0), vec3<f32>(0.0), 0.0);
    var color = vec3<f32>(0.0);
    var ray = r;
    var t_start = 0.0;
    var t_stop = t_end;
    let n_lights = min(frame.flags.x, MAX_LIGHTS);
    for (var ray_index = 0u; ray_index <= n_lights; ray_index++) {
        var ls = LightSample(vec3<f32>(0.0, 0.0, 1.0), 1.0, INF);
        var traced = true;
        if (ray_index > 0u) {
            ls = light_sample(ray_index - 1u, x);
            if (dot(surface.normal, ls.l) <= 0.0) {
                continue;
            }
            traced = frame.flags.y != 0u;
            // Leave the surface by a hair along its normal, so the shadow ray starts in air;
            // it runs until it leaves the feature slab upwards (or reaches the light), and
            // downwards it meets solid at the latest at h_min.
            let offset = 10.0 * h.epsilon;
            ray = Ray(x + surface.normal * offset, ls.l);
            t_start = 0.0;
            t_stop = ls.dist;
            if (ls.l.z > 0.0) {
                t_stop = min(t_stop, (h.h_max - ray.o.z) / ls.l.z + offset);
            }
        }
        var hit = no_hit();
        if (traced) {
            hit = trace(h, ray, t_start, t_stop);
        }
        if (ray_index == 0u) {
            if (!hit.found) {
                return frame.background;
            }
            surface = hit;
            x = ray_at(r, hit.t);
            m = load_material(h, hit.material);
            color = frame.ambient.xyz * m.diffuse;
        } else if (!hit.found) {
            color += light_term(m, surface.normal, -r.d, ls, frame.lights[ray_index - 1u].radiance.xyz);
        }
    }
    let hit = surface;

    let mask = frame.flags.z;
    if ((mask & AOV_POSITION) != 0u) {
        out_position[index] = vec4<f32>(x, 1.0);
    }
    if ((mask & AOV_NORMAL) != 0u) {
        out_normal[index] = vec4<f32>(hit.normal, 1.0);
    }
    if ((mask & AOV_DEPTH) != 0u) {
        // From the eye (or the image plane), as DESIGN §4 defines depth.
        out_depth[index] = t0 + hit.t;
    }
    out_material[index] = i32(hit.material) + 1;
    return vec4<f32>(srgb_encode(color), 1.0);
}
