// lines.wgsl — "auto" antialiasing's line sampling of an isolated feature (paper §4.2, §4.6):
// which queued pixels it takes and the strips of their square (auto_classify.wgsl), which
// lines_pass.wgsl traces, one ray each.
//
// Where every ray of a pixel, and every shadow ray from where it hits, stays in cells that list
// one segment s as a plain entry (no end near it: an infinite prism there, docs/performance.md)
// or in empty cells that s's strip does not reach, what the pixel shows is s's infinite prism:
// its cross-section (the profile polygon R and the base line, docs/semantics.md) swept along
// s's axis. In the plane across the axis the pixel's rays are a fan of 2D rays (from the eye's
// point for a perspective camera, parallel for an orthographic one), and what a ray sees
// changes only where it passes through a vertex of the cross-section (its visible facet
// changes: §4.2's visible parts of each facet) or through a point where a shadow boundary meets
// a facet: where a light's ray grazing a vertex lands (§4.6.1). Each such point is a line
// parallel to the axis in 3D (for a point light too: the plane through the light and a vertex's
// line contains the axis), and the pixel positions whose rays meet it form a straight line
// across the pixel's square, since the side of the point a ray passes, cross(d(p), q − o(p)) in
// the cross-section plane, is linear in the pixel position p (`camera_ray_linear`). Every ray
// looks down, so these sides are thresholds of one quantity (the ray's angle, or its offset when
// the rays are parallel): the lines do not cross inside the square, and sorted by the area on
// their positive side they cut it into nested strips. In each strip every ray sees the same
// facet, lit by the same lights. The pixel's box-filtered colour is the sum over the strips of
// the strip's area times the colour of the ray through its centroid, traced by the whole
// tracer: exact coverage, with the shading inside a strip (which varies only smoothly, as a
// highlight or a point light's distance does) taken at its centroid. That is this method's
// approximation.
//
// The candidate points are a superset of those that bound anything: every vertex of the
// profile, and every point where a vertex's shadow line (from the vertex, away from the light)
// meets a profile edge or the base line. A point that bounds nothing only splits a strip in
// two, which costs a ray, not accuracy.

// Most profile points a line-sampled feature may have: its candidates number n + lights · n².
const LINE_MAX_POINTS: u32 = 8u;
// Most cells a line-sampled pixel's footprint, grown along its shadow rays, may touch, and
// most entries each of them may list (bounding the loops).
const LINE_MAX_CELLS: u32 = 16u;
const LINE_MAX_ENTRIES: u32 = 4u;
// A strip with less than this share of the pixel is skipped: its two lines lie within rounding
// of each other (the same point twice, or a shadow line through a vertex), so its centroid is
// noise, and its weight at most this.
const LINE_MIN_AREA: f32 = 1e-6;
// How far the footprint grows, as a fraction of a cell (auto_classify.wgsl's margin).
const LINE_MARGIN: f32 = 1e-3;

fn cross2(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.y - a.y * b.x;
}

// A texture-space point in segment s's cross-section plane: (lateral offset, height).
fn section_point_of(s: Segment, x: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(dot(x.xy - s.a, s.left), x.z);
}

// A direction in s's cross-section plane.
fn section_direction(s: Segment, d: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(dot(d.xy, s.left), d.z);
}

// The pixel's rays in s's cross-section plane at three corners of its square: (0, 0), (1, 0)
// and (0, 1) in pixel units from the pixel's top-left corner. Origins and directions are linear
// in the pixel position (`camera_ray_linear`), so these three give the fan across the square.
struct Fan {
    o0: vec2<f32>,
    o1: vec2<f32>,
    o2: vec2<f32>,
    d0: vec2<f32>,
    d1: vec2<f32>,
    d2: vec2<f32>,
};

fn pixel_fan(s: Segment, pixel: vec2<u32>) -> Fan {
    let p = vec2<f32>(pixel);
    let r0 = camera_ray_linear(p);
    let r1 = camera_ray_linear(p + vec2<f32>(1.0, 0.0));
    let r2 = camera_ray_linear(p + vec2<f32>(0.0, 1.0));
    return Fan(section_point_of(s, r0.o), section_point_of(s, r1.o), section_point_of(s, r2.o),
               section_direction(s, r0.d), section_direction(s, r1.d),
               section_direction(s, r2.d));
}

// A function linear over the pixel's square (p in [0, 1]²): c + g·p.
struct Linear {
    c: f32,
    g: vec2<f32>,
};

// Which side of cross-section point q the ray through p passes: positive where q lies
// counterclockwise of the ray's direction.
fn side_of(f: Fan, q: vec2<f32>) -> Linear {
    let f0 = cross2(f.d0, q - f.o0);
    let f1 = cross2(f.d1, q - f.o1);
    let f2 = cross2(f.d2, q - f.o2);
    return Linear(f0, vec2<f32>(f1 - f0, f2 - f0));
}

// Whether l's zero line passes through the inside of the square.
fn crosses_square(l: Linear) -> bool {
    let f = vec4<f32>(l.c, l.c + l.g.x, l.c + l.g.y, l.c + l.g.x + l.g.y);
    return min(min(f.x, f.y), min(f.z, f.w)) < 0.0 && max(max(f.x, f.y), max(f.z, f.w)) > 0.0;
}

// A convex polygon in the pixel's square (at most 8 vertices: the square clipped by up to four
// lines).
struct Polygon {
    v: array<vec2<f32>, 8>,
    n: u32,
};

fn unit_square() -> Polygon {
    var q: Polygon;
    q.v[0] = vec2<f32>(0.0, 0.0);
    q.v[1] = vec2<f32>(1.0, 0.0);
    q.v[2] = vec2<f32>(1.0, 1.0);
    q.v[3] = vec2<f32>(0.0, 1.0);
    q.n = 4u;
    return q;
}

// The part of polygon q where l > 0 (Sutherland–Hodgman).
fn clip(q: Polygon, l: Linear) -> Polygon {
    var out: Polygon;
    out.n = 0u;
    for (var i = 0u; i < q.n; i++) {
        let a = q.v[i];
        let b = q.v[(i + 1u) % q.n];
        let fa = l.c + dot(l.g, a);
        let fb = l.c + dot(l.g, b);
        if (fa > 0.0 && out.n < 8u) {
            out.v[out.n] = a;
            out.n++;
        }
        if ((fa > 0.0) != (fb > 0.0) && out.n < 8u) {
            out.v[out.n] = a + (b - a) * (fa / (fa - fb));
            out.n++;
        }
    }
    return out;
}

// A polygon's area and first moments (area × centroid).
fn moments(q: Polygon) -> vec3<f32> {
    var twice_area = 0.0;
    var m = vec2<f32>(0.0);
    for (var i = 0u; i < q.n; i++) {
        let a = q.v[i];
        let b = q.v[(i + 1u) % q.n];
        let c = cross2(a, b);
        twice_area += c;
        m += (a + b) * c;
    }
    return vec3<f32>(0.5 * twice_area, m / 6.0);
}

// The part of the square where l > 0: its area and its first moments (area × centroid).
fn positive_part(l: Linear) -> vec3<f32> {
    return moments(clip(unit_square(), l));
}

// The part of pixel `pixel`'s square whose rays meet the plane's proxy (the rectangle
// [0, sx] × [0, sy] lifted to h_top, samples.wgsl `meets_proxy`), for an eye above it and rays
// that all look down: its area and first moments. A ray meets the proxy's plane at a coordinate
// X ≥ 0 where o·d.z + d·(h_top − o.z) ≤ 0 in that coordinate (d.z < 0), and at X ≤ S where
// (o − S)·d.z + d·(h_top − o.z) ≥ 0: linear in the pixel position (`camera_ray_linear`), so
// each side of the rectangle is a straight line across the square.
fn proxy_part(pixel: vec2<u32>) -> vec3<f32> {
    let p = vec2<f32>(pixel);
    let r0 = camera_ray_linear(p);
    let r1 = camera_ray_linear(p + vec2<f32>(1.0, 0.0));
    let r2 = camera_ray_linear(p + vec2<f32>(0.0, 1.0));
    let h = frame.proxy.z;
    var q = unit_square();
    for (var k = 0u; k < 4u; k++) {
        let axis = k & 1u;
        let upper = k >= 2u;
        let bound = select(0.0, frame.proxy[axis], upper);
        let sign = select(-1.0, 1.0, upper);
        let f0 = sign * ((r0.o[axis] - bound) * r0.d.z + r0.d[axis] * (h - r0.o.z));
        let f1 = sign * ((r1.o[axis] - bound) * r1.d.z + r1.d[axis] * (h - r1.o.z));
        let f2 = sign * ((r2.o[axis] - bound) * r2.d.z + r2.d[axis] * (h - r2.o.z));
        q = clip(q, Linear(f0, vec2<f32>(f1 - f0, f2 - f0)));
    }
    return moments(q);
}

// The candidate lines that cross a pixel's square: each one's positive part, in the order
// found; `overflow` where more than MAX_LINE_REGIONS − 1 cross it (the pixel is then sampled).
struct Crossings {
    parts: array<vec3<f32>, MAX_LINE_REGIONS>,
    count: u32,
    overflow: bool,
};

fn add_candidate(c: ptr<function, Crossings>, f: Fan, q: vec2<f32>) {
    let l = side_of(f, q);
    if (!crosses_square(l)) {
        return;
    }
    // A line already found (the same point reached twice) cuts nothing more.
    let part = positive_part(l);
    for (var i = 0u; i < (*c).count; i++) {
        if (abs((*c).parts[i].x - part.x) < LINE_MIN_AREA) {
            return;
        }
    }
    if ((*c).count + 1u >= MAX_LINE_REGIONS) {
        (*c).overflow = true;
        return;
    }
    (*c).parts[(*c).count] = part;
    (*c).count++;
}

// The lines that cut pixel `pixel`'s square into strips over segment s (profile p), sorted by
// the area on their positive side (see the header).
fn pixel_crossings(s: Segment, p: Profile, pixel: vec2<u32>) -> Crossings {
    let f = pixel_fan(s, pixel);
    var c: Crossings;
    c.count = 0u;
    c.overflow = false;
    for (var i = 0u; i < p.n_points; i++) {
        add_candidate(&c, f, profile_point(p, i));
    }
    if (frame.flags.y != 0u) {
        let n_lights = min(frame.flags.x, MAX_LIGHTS);
        for (var j = 0u; j < n_lights; j++) {
            let light = frame.lights[j];
            for (var i = 0u; i < p.n_points; i++) {
                let v = profile_point(p, i);
                // Along the light's ray through v, away from the light.
                var away = -section_direction(s, light.vector.xyz);
                if (light.kind.x == 1.0) {
                    away = v - section_point_of(s, light.vector.xyz);
                }
                if (away.y != 0.0) {
                    let t = -v.y / away.y;
                    if (t > 0.0) {
                        add_candidate(&c, f, v + away * t);
                    }
                }
                for (var e = 0u; e + 1u < p.n_points; e++) {
                    // The edges from and to v meet its line at v itself.
                    if (e == i || e + 1u == i) {
                        continue;
                    }
                    let a = profile_point(p, e);
                    let ab = profile_point(p, e + 1u) - a;
                    let den = cross2(away, ab);
                    if (den != 0.0) {
                        let w = a - v;
                        let t = cross2(w, ab) / den;
                        let u = cross2(w, away) / den;
                        if (t > 0.0 && u >= 0.0 && u <= 1.0) {
                            add_candidate(&c, f, v + away * t);
                        }
                    }
                }
            }
        }
    }
    // Insertion sort by area: the positive parts are nested, so this is their order of inclusion.
    for (var i = 1u; i < c.count; i++) {
        let x = c.parts[i];
        var j = i;
        while (j > 0u && c.parts[j - 1u].x > x.x) {
            c.parts[j] = c.parts[j - 1u];
            j--;
        }
        c.parts[j] = x;
    }
    return c;
}

// Strip k of a pixel's square (0 ≤ k ≤ c.count): its area, and its centroid in the square.
fn strip(c: Crossings, k: u32) -> vec3<f32> {
    var lo = vec3<f32>(0.0);
    var hi = vec3<f32>(1.0, 0.5, 0.5);
    if (k > 0u) {
        lo = c.parts[k - 1u];
    }
    if (k < c.count) {
        hi = c.parts[k];
    }
    let area = hi.x - lo.x;
    if (area < LINE_MIN_AREA) {
        return vec3<f32>(0.0);
    }
    return vec3<f32>(area, clamp((hi.yz - lo.yz) / area, vec2<f32>(0.0), vec2<f32>(1.0)));
}

// The region a pixel's rays and their shadow rays cross in the slab (see `line_segment`): the
// corner rays' points where they enter the slab and at h_min, whose convex hull holds every
// ray of the pixel down to its hit; with shadows, each light's image of those points bounds
// the shadow rays from there up to the highest geometry, `top`.
struct Footprint {
    points: array<vec2<f32>, 8>,
    top: f32,
    bottom: f32,
};

// The range of segment s's lateral offset over the footprint's region. The offset is linear,
// so over a directional light's shifted copy it shifts by the shift's offset, and over a point
// light's copy (scaled by k about the light's foot) it scales about the foot's offset.
fn lateral_range(f: Footprint, s: Segment) -> vec2<f32> {
    var lo = INF;
    var hi = -INF;
    for (var i = 0u; i < 8u; i++) {
        let x = dot(f.points[i] - s.a, s.left);
        lo = min(lo, x);
        hi = max(hi, x);
    }
    var range = vec2<f32>(lo, hi);
    if (frame.flags.y != 0u) {
        let n_lights = min(frame.flags.x, MAX_LIGHTS);
        for (var i = 0u; i < n_lights; i++) {
            let light = frame.lights[i];
            let v = light.vector.xyz;
            if (light.kind.x == 1.0) {
                let k = (v.z - f.top) / (v.z - f.bottom);
                let foot = dot(v.xy - s.a, s.left);
                range = vec2<f32>(min(range.x, foot + (lo - foot) * k),
                                  max(range.y, foot + (hi - foot) * k));
            } else {
                let shift = dot(v.xy, s.left) * ((f.top - f.bottom) / v.z);
                range = vec2<f32>(min(range.x, lo + shift), max(range.y, hi + shift));
            }
        }
    }
    return range;
}

// The part of cell `cell` inside the box [lo, hi]: its low and high corners.
struct Rect {
    lo: vec2<f32>,
    hi: vec2<f32>,
};

fn cell_part(h: Header, cell: vec2<u32>, lo: vec2<f32>, hi: vec2<f32>) -> Rect {
    let c = vec2<f32>(cell);
    return Rect(max(lo, c * h.cell), min(hi, (c + 1.0) * h.cell));
}

// Segment s's strip (profile p) as a range of lateral offsets, grown by a margin of 16 ε. With
// `ends` (an end of s is near the cell) it is widened to [−w, w], w the profile's widest
// offset: an end only clips the strip, and a round cap, the profile revolved about the
// endpoint, reaches no farther from the axis's line than w. Outside it s is NONE
// (docs/semantics.md: outside R and the opening).
fn strip_range(h: Header, p: Profile, ends: bool) -> vec2<f32> {
    let m = 16.0 * h.epsilon;
    let w = max(abs(p.x_min), abs(p.x_max));
    return vec2<f32>(select(p.x_min, -w, ends) - m, select(p.x_max, w, ends) + m);
}

// Whether the lateral offsets `x` all lie on one side of the strip `range`.
fn beside(x: vec4<f32>, range: vec2<f32>) -> bool {
    return all(x > vec4<f32>(range.y)) || all(x < vec4<f32>(range.x));
}

// The lateral offsets from segment s of the rectangle's corners.
fn rect_lateral(s: Segment, r: Rect) -> vec4<f32> {
    return vec4<f32>(dot(r.lo - s.a, s.left), dot(vec2<f32>(r.hi.x, r.lo.y) - s.a, s.left),
                     dot(vec2<f32>(r.lo.x, r.hi.y) - s.a, s.left), dot(r.hi - s.a, s.left));
}

// Whether segment s (profile p) has nothing in the footprint's part `r` of a cell that lists
// it: that part, or the whole region, lies beside its strip.
fn nothing_of(h: Header, f: Footprint, s: Segment, p: Profile, r: Rect, ends: bool) -> bool {
    let range = strip_range(h, p, ends);
    let whole = lateral_range(f, s);
    return beside(rect_lateral(s, r), range) || whole.x > range.y || whole.y < range.x;
}

// Whether the rectangle lies between segment s's two end lines by 16 ε: there s is its
// infinite prism even in a cell near one of its ends (docs/semantics.md: the end rules act
// only past those lines).
fn between_ends(h: Header, s: Segment, r: Rect) -> bool {
    let m = 16.0 * h.epsilon;
    var inside = true;
    for (var c = 0u; c < 4u; c++) {
        let x = vec2<f32>(select(r.lo.x, r.hi.x, (c & 1u) != 0u), select(r.lo.y, r.hi.y, c >= 2u));
        inside = inside && dot(s.start.xy, x) >= s.start.z + m * length(s.start.xy)
            && dot(s.end.xy, x) >= s.end.z + m * length(s.end.xy);
    }
    return inside;
}

// Whether the pixel's rays, and the shadow rays from wherever they hit, can meet nothing but one
// segment's infinite prism (see the header): that segment's index + 1, or 0 where they can meet
// more (the pixel is then sampled).
fn line_segment(h: Header, pixel: vec2<u32>) -> u32 {
    var f: Footprint;
    f.top = max(h.h_max, 0.0);
    f.bottom = h.h_min;
    // The rays from where they enter the slab down to h_min, below which all is solid.
    var lo = vec2<f32>(INF);
    var hi = vec2<f32>(-INF);
    for (var c = 0u; c < 4u; c++) {
        let r = camera_ray(vec2<f32>(pixel) + vec2<f32>(f32(c & 1u), f32(c >> 1u)));
        if (r.o.z <= frame.proxy.z || r.d.z >= 0.0) {
            return 0u;
        }
        f.points[2u * c] = ray_at(r, (frame.proxy.z - r.o.z) / r.d.z).xy;
        f.points[2u * c + 1u] = ray_at(r, (h.h_min - r.o.z) / r.d.z).xy;
        lo = min(lo, min(f.points[2u * c], f.points[2u * c + 1u]));
        hi = max(hi, max(f.points[2u * c], f.points[2u * c + 1u]));
    }
    // The shadow rays from there up to the highest geometry: the footprint swept along each
    // light's direction (scaled about a point light's foot), as auto_classify.wgsl grows it.
    var lit_lo = lo;
    var lit_hi = hi;
    if (frame.flags.y != 0u) {
        let n_lights = min(frame.flags.x, MAX_LIGHTS);
        for (var i = 0u; i < n_lights; i++) {
            let light = frame.lights[i];
            if (light.kind.x == 1.0) {
                let p = light.vector.xyz;
                if (p.z <= f.top) {
                    return 0u;
                }
                let k = (p.z - f.top) / (p.z - f.bottom);
                lit_lo = min(lit_lo, p.xy + (lo - p.xy) * k);
                lit_hi = max(lit_hi, p.xy + (hi - p.xy) * k);
            } else {
                let l = light.vector.xyz;
                if (l.z <= 0.0) {
                    return 0u;
                }
                let shift = l.xy * ((f.top - f.bottom) / l.z);
                lit_lo = min(lit_lo, lo + shift);
                lit_hi = max(lit_hi, hi + shift);
            }
        }
    }
    let grow = LINE_MARGIN * h.cell;
    lit_lo -= grow;
    lit_hi += grow;
    // Inside the plane: past its outline there is no prism (docs/semantics.md: bare base).
    if (any(lit_lo <= vec2<f32>(0.0)) || any(lit_hi >= frame.proxy.xy)) {
        return 0u;
    }
    let last = vec2<f32>(f32(h.nx) - 1.0, f32(h.ny) - 1.0);
    let c_lo = vec2<u32>(clamp(floor(lit_lo / h.cell), vec2<f32>(0.0), last));
    let c_hi = vec2<u32>(clamp(floor(lit_hi / h.cell), vec2<f32>(0.0), last));
    let span = c_hi - c_lo + vec2<u32>(1u);
    if (span.x * span.y > LINE_MAX_CELLS) {
        return 0u;
    }
    // Per cell, every listed segment but one, s, must have nothing in the footprint's part of
    // the cell: that part, or the whole region, lies beside its strip (widened where an end is
    // near), where it is NONE. Where an end of s is near the cell (bake/end_cells.rs) the part
    // must lie between s's end lines; elsewhere s is an infinite prism there. (The cells'
    // SPECIAL flag is coarser: it marks a whole end zone, which for a mitre reaches far along
    // the segment.)
    var seg = 0u;
    for (var cy = c_lo.y; cy <= c_hi.y; cy++) {
        for (var cx = c_lo.x; cx <= c_hi.x; cx++) {
            let t = textureLoad(grid_tex, vec2<u32>(cx, cy), 0);
            let count = t.y & COUNT_MASK;
            if (count > LINE_MAX_ENTRIES) {
                return 0u;
            }
            let r = cell_part(h, vec2<u32>(cx, cy), lit_lo, lit_hi);
            for (var j = 0u; j < count; j++) {
                let e = list_entry(t.x, j);
                let other = load_segment(h, e.seg);
                // A perturbed segment's strip varies along it (paper §4.5).
                if (other.perturbed) {
                    return 0u;
                }
                if (nothing_of(h, f, other, load_profile(other.profile), r, e.ends)) {
                    continue;
                }
                if ((seg != 0u && seg != e.seg + 1u) || (e.ends && !between_ends(h, other, r))) {
                    return 0u;
                }
                seg = e.seg + 1u;
            }
        }
    }
    if (seg == 0u) {
        return 0u;
    }
    let s = load_segment(h, seg - 1u);
    let p = load_profile(s.profile);
    if (p.n_points > LINE_MAX_POINTS) {
        return 0u;
    }
    // A cell that does not list s holds none of it: the prism must be nothing there either, so
    // the footprint's part of it lies wholly beside s's strip (not past one of s's ends, inside
    // its width).
    let range = strip_range(h, p, false);
    for (var cy = c_lo.y; cy <= c_hi.y; cy++) {
        for (var cx = c_lo.x; cx <= c_hi.x; cx++) {
            let t = textureLoad(grid_tex, vec2<u32>(cx, cy), 0);
            let count = t.y & COUNT_MASK;
            var listed = false;
            for (var j = 0u; j < count; j++) {
                listed = listed || list_entry(t.x, j).seg + 1u == seg;
            }
            let r = cell_part(h, vec2<u32>(cx, cy), lit_lo, lit_hi);
            if (!listed && !beside(rect_lateral(s, r), range)) {
                return 0u;
            }
        }
    }
    return seg;
}
