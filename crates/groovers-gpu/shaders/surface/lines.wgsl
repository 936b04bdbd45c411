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
// profile, and every point where a silhouette vertex's shadow line (from the vertex, away from
// the light) meets a profile edge that faces the light, or the base line. Only a silhouette
// casts a shadow boundary (a vertex where the solid is convex and one of its two faces faces
// the light: `casts_shadow`), and a facet facing away from a light is dark under it on both
// sides of any boundary (`edges_facing`). A point that bounds nothing only splits a strip in
// two, which costs a ray, not accuracy.
//
// Where the rays see the prisms of several grooves (up to LINE_MAX_MEMBERS: where features
// meet, beyond the paper, which samples such pixels), each one's lines are found as above and
// meeting.wgsl adds the lines between them; these may cross inside the square, so the square is
// cut along all of them into convex regions (`regions_of`), each traced through its centroid
// and weighted by its area, as the strips are. A mitred join is no end here: its plane is
// never a wall, and the two segments' facets meet on it in lines meeting.wgsl finds.

// Most profile points a line-sampled feature may have: its candidates number n + lights · n².
const LINE_MAX_POINTS: u32 = 8u;
// Most cells a line-sampled pixel's footprint, grown along its shadow rays, may touch (bounding
// the loops; each cell's list is read whole, however long: its entries beside the footprint are
// not members, and a dense cell, the 1000 scratches' up to 12, mostly lists such entries).
const LINE_MAX_CELLS: u32 = 16u;
// Most segments whose prisms a line-sampled pixel may see (meeting.wgsl tests more than one),
// and most segments with something in the region down to h_min, before those the rays cannot
// reach are left out (`reachable`).
const LINE_MAX_MEMBERS: u32 = 5u;
const LINE_MAX_CANDIDATES: u32 = 8u;
// Most planes that may cut the members of such a pixel off: intersected and butt ends'
// and the plane's sides where its footprint crosses the outline.
const LINE_MAX_CLIPS: u32 = 4u;
// The kind of clip line a side of the plane is (`Members`): not an end kind (bake/pack.rs
// `end_kind`: those are whole numbers from 0).
const CLIP_OUTLINE: f32 = -1.0;
// A strip with less than this share of the pixel is skipped: its two lines lie within rounding
// of each other (the same point twice, or a shadow line through a vertex), so its centroid is
// noise, and its weight at most this.
const LINE_MIN_AREA: f32 = 1e-6;
// How far the footprint grows, as a fraction of a cell (auto_classify.wgsl's margin).
const LINE_MARGIN: f32 = 1e-3;

// A texture-space point in segment s's cross-section plane: (lateral offset, height).
fn section_point_of(s: Segment, x: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(dot(x.xy - s.a, s.left), x.z);
}

// A direction in s's cross-section plane.
fn section_direction(s: Segment, d: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(dot(d.xy, s.left), d.z);
}

// A square of the image, in pixel units from the image's top-left corner: a pixel's (side 1),
// or a tile's of several pixels, whose lines are asked of all its pixels at once
// (auto_classify.wgsl). Every linear function over a square (`Linear`) is taken over the unit
// square, (0, 0) at `origin` and (1, 1) at the opposite corner.
struct Square {
    origin: vec2<f32>,
    side: f32,
};

fn pixel_square(pixel: vec2<u32>) -> Square {
    return Square(vec2<f32>(pixel), 1.0);
}

// Corner c of square q: bit 0 for the far side in x, bit 1 in y.
fn square_corner(q: Square, c: u32) -> vec2<f32> {
    return q.origin + q.side * vec2<f32>(f32(c & 1u), f32(c >> 1u));
}

// The rays of square q in s's cross-section plane at three of its corners: (0, 0), (1, 0) and
// (0, 1). Origins and directions are linear in the pixel position (`camera_ray_linear`), so
// these three give the fan across the square.
struct Fan {
    o0: vec2<f32>,
    o1: vec2<f32>,
    o2: vec2<f32>,
    d0: vec2<f32>,
    d1: vec2<f32>,
    d2: vec2<f32>,
};

fn square_fan(s: Segment, q: Square) -> Fan {
    let r0 = camera_ray_linear(square_corner(q, 0u));
    let r1 = camera_ray_linear(square_corner(q, 1u));
    let r2 = camera_ray_linear(square_corner(q, 2u));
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

// Most vertices of a polygon of the square's cut: the square's four sides and one a line that
// cut it (at most MAX_LINE_REGIONS − 1 lines cut it, and `proxy_part` clips it by four).
const POLYGON_MAX: u32 = 4u + MAX_LINE_REGIONS - 1u;

// A convex polygon in the pixel's square.
struct Polygon {
    v: array<vec2<f32>, POLYGON_MAX>,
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

// Polygons are read and written only at constant indices: a vertex count or a region's number
// that differs between invocations is compared with each slot in a loop of constant length
// (which the shader compiler can unroll), never used as an index, and a turn over a polygon's
// vertices reads each at slot 0 and moves the rest down (`without_first`). A CPU rasteriser
// (lavapipe) seems to read and write a private array at a run-time index lane by lane: with
// the indices constant, `regions_of` and with it an "auto" frame of the brick wall far took
// about 90 ms less (docs/performance.md, the same images bit for bit).

// Polygon q with p written at slot k (q's own vertices elsewhere).
fn with_vertex_at(q: Polygon, k: u32, p: vec2<f32>) -> Polygon {
    var out = q;
    for (var j = 0u; j < POLYGON_MAX; j++) {
        if (j == k) {
            out.v[j] = p;
        }
    }
    return out;
}

// Polygon q's vertices moved down one slot, the first dropped: the vertex a turn over them
// reads next is always at slot 0.
fn without_first(q: Polygon) -> Polygon {
    var out = q;
    for (var j = 0u; j + 1u < POLYGON_MAX; j++) {
        out.v[j] = q.v[j + 1u];
    }
    return out;
}

// The part of polygon q where l > 0 (Sutherland–Hodgman).
fn clip(q: Polygon, l: Linear) -> Polygon {
    var out: Polygon;
    out.n = 0u;
    var rest = q;
    for (var i = 0u; i < q.n; i++) {
        let a = rest.v[0];
        let b = select(q.v[0], rest.v[1], i + 1u < q.n);
        rest = without_first(rest);
        let fa = l.c + dot(l.g, a);
        let fb = l.c + dot(l.g, b);
        if (fa > 0.0 && out.n < POLYGON_MAX) {
            out = with_vertex_at(out, out.n, a);
            out.n++;
        }
        if ((fa > 0.0) != (fb > 0.0) && out.n < POLYGON_MAX) {
            out = with_vertex_at(out, out.n, a + (b - a) * (fa / (fa - fb)));
            out.n++;
        }
    }
    return out;
}

// A polygon's area and first moments (area × centroid).
fn moments(q: Polygon) -> vec3<f32> {
    var twice_area = 0.0;
    var m = vec2<f32>(0.0);
    var rest = q;
    for (var i = 0u; i < q.n; i++) {
        let a = rest.v[0];
        let b = select(q.v[0], rest.v[1], i + 1u < q.n);
        rest = without_first(rest);
        let c = cross2(a, b);
        twice_area += c;
        m += (a + b) * c;
    }
    return vec3<f32>(0.5 * twice_area, m / 6.0);
}

// The sides of the plane's proxy (the rectangle [0, sx] × [0, sy] lifted to h_top, samples.wgsl
// `meets_proxy`) across square `q`, for an eye above it and rays that all look
// down: each positive where the rays meet the proxy's plane on the rectangle's side of it. A
// ray meets the proxy's plane at a coordinate X ≥ 0 where o·d.z + d·(h_top − o.z) ≤ 0 in that
// coordinate (d.z < 0), and at X ≤ S where (o − S)·d.z + d·(h_top − o.z) ≥ 0: linear in the
// pixel position (`camera_ray_linear`), so each side is a straight line across the square.
fn proxy_sides(q: Square) -> array<Linear, 4> {
    let r0 = camera_ray_linear(square_corner(q, 0u));
    let r1 = camera_ray_linear(square_corner(q, 1u));
    let r2 = camera_ray_linear(square_corner(q, 2u));
    let h = frame.proxy.z;
    var sides: array<Linear, 4>;
    for (var k = 0u; k < 4u; k++) {
        let axis = k & 1u;
        let upper = k >= 2u;
        let bound = select(0.0, frame.proxy[axis], upper);
        let sign = select(-1.0, 1.0, upper);
        let f0 = sign * ((r0.o[axis] - bound) * r0.d.z + r0.d[axis] * (h - r0.o.z));
        let f1 = sign * ((r1.o[axis] - bound) * r1.d.z + r1.d[axis] * (h - r1.o.z));
        let f2 = sign * ((r2.o[axis] - bound) * r2.d.z + r2.d[axis] * (h - r2.o.z));
        sides[k] = Linear(f0, vec2<f32>(f1 - f0, f2 - f0));
    }
    return sides;
}

// Whether the ray through point p of the square meets the proxy (`proxy_sides`, its sides).
fn on_proxy(sides: array<Linear, 4>, p: vec2<f32>) -> bool {
    var inside = true;
    for (var k = 0u; k < 4u; k++) {
        inside = inside && sides[k].c + dot(sides[k].g, p) > 0.0;
    }
    return inside;
}

// The part of square `square` whose rays meet the plane's proxy (`proxy_sides`): its area and
// first moments, over the unit square.
fn proxy_part(square: Square) -> vec3<f32> {
    let sides = proxy_sides(square);
    var q = unit_square();
    for (var k = 0u; k < 4u; k++) {
        q = clip(q, sides[k]);
    }
    return moments(q);
}

// The lines found to cross a pixel's square (each as its Linear's c, g), in the order found;
// `overflow` where more than MAX_LINE_REGIONS − 1 do (the pixel is then sampled). Collected
// first and cut along once (`regions_of`): the cutting is the costly code, and on a CPU
// rasteriser (lavapipe) each place it were inlined would cost every invocation.
struct Cuts {
    line: array<vec3<f32>, MAX_LINE_REGIONS>,
    n: u32,
    overflow: bool,
};

fn no_cuts() -> Cuts {
    var c: Cuts;
    c.n = 0u;
    c.overflow = false;
    return c;
}

// Adds line l (its zero line) if it crosses the inside of the square and is not already there
// (the same line found twice, to rounding).
fn add_cut(c: ptr<function, Cuts>, l: Linear) {
    if ((*c).overflow || !crosses_square(l)) {
        return;
    }
    let k = vec3<f32>(l.c, l.g) / max(abs(l.g.x), abs(l.g.y));
    for (var i = 0u; i < (*c).n; i++) {
        let o = (*c).line[i];
        let d = o / max(abs(o.y), abs(o.z));
        if (all(abs(d - k) < vec3<f32>(1e-5)) || all(abs(d + k) < vec3<f32>(1e-5))) {
            return;
        }
    }
    if ((*c).n + 1u == MAX_LINE_REGIONS) {
        (*c).overflow = true;
        return;
    }
    (*c).line[(*c).n] = vec3<f32>(l.c, l.g);
    (*c).n++;
}

// The pixel's square cut along lines into convex regions, in each of which (the lines being
// complete) every ray sees one facet under one set of lights; `overflow` where that takes more
// than MAX_LINE_REGIONS (the pixel is then sampled).
struct Regions {
    part: array<Polygon, MAX_LINE_REGIONS>,
    // Each part's area and first moments (`moments`), worked out as it is cut.
    moments: array<vec3<f32>, MAX_LINE_REGIONS>,
    n: u32,
    overflow: bool,
};

// Which of c's regions line `line` passes through (bit r for region r): those with vertices on
// both sides of it.
fn regions_crossed(c: ptr<function, Regions>, line: vec3<f32>) -> u32 {
    var crossed = 0u;
    for (var r = 0u; r < MAX_LINE_REGIONS; r++) {
        var lo = INF;
        var hi = -INF;
        for (var i = 0u; i < POLYGON_MAX; i++) {
            let f = line.x + dot(line.yz, (*c).part[r].v[i]);
            if (i < (*c).part[r].n) {
                lo = min(lo, f);
                hi = max(hi, f);
            }
        }
        if (r < (*c).n && lo < 0.0 && hi > 0.0) {
            crossed |= 1u << r;
        }
    }
    return crossed;
}

// Cuts every region that each line passes through in two. A cut that would leave a part of less
// than LINE_MIN_AREA is not made: the line passes within rounding of the region's side (a
// shadow line through a vertex), and the part's rays go with the rest, at most that share of
// the pixel. The lines are taken in order, and for each the regions there were when it was
// reached (a cut changes only the region it cuts and appends the other half, so which of them
// the line crosses is known when it is reached). An invocation's next region to cut is
// searched for in a loop of its own, and the cutting, the costly code, follows it once a cut:
// on a CPU rasteriser (lavapipe) a group runs a loop's body as long as any of its invocations
// needs it, so with the cutting inside the loop over the regions, inside the loop over the
// lines, it ran once for every (line, region) pair that any invocation cut.
fn regions_of(cuts: ptr<function, Cuts>) -> Regions {
    var c: Regions;
    c.part[0] = unit_square();
    c.moments[0] = moments(c.part[0]);
    c.n = 1u;
    c.overflow = (*cuts).overflow;
    if (c.overflow || (*cuts).n == 0u) {
        return c;
    }
    // The line being cut along, and the regions it crosses that are still to cut.
    var k = 0u;
    var pending = regions_crossed(&c, (*cuts).line[0]);
    loop {
        while (pending == 0u && k + 1u < (*cuts).n) {
            k++;
            pending = regions_crossed(&c, (*cuts).line[k]);
        }
        if (pending == 0u) {
            break;
        }
        let r = firstTrailingBit(pending);
        pending &= pending - 1u;
        var part = c.part[0];
        for (var j = 1u; j < MAX_LINE_REGIONS; j++) {
            if (j == r) {
                part = c.part[j];
            }
        }
        let line = (*cuts).line[k];
        let l = Linear(line.x, line.yz);
        let above = clip(part, l);
        let below = clip(part, Linear(-l.c, -l.g));
        let m_above = moments(above);
        let m_below = moments(below);
        if (m_above.x < LINE_MIN_AREA || m_below.x < LINE_MIN_AREA) {
            continue;
        }
        if (c.n == MAX_LINE_REGIONS) {
            c.overflow = true;
            break;
        }
        for (var j = 0u; j < MAX_LINE_REGIONS; j++) {
            if (j == r) {
                c.part[j] = above;
                c.moments[j] = m_above;
            }
            if (j == c.n) {
                c.part[j] = below;
                c.moments[j] = m_below;
            }
        }
        c.n++;
    }
    return c;
}

// Adds the line of cross-section point q of the fan's segment.
fn cut_at_point(c: ptr<function, Cuts>, f: Fan, q: vec2<f32>) {
    add_cut(c, side_of(f, q));
}

// Adds the sides of the plane's proxy that cross square `q` (`proxy_sides`): past them its
// rays miss the plane.
fn cut_by_outline(c: ptr<function, Cuts>, q: Square) {
    let sides = proxy_sides(q);
    for (var k = 0u; k < 4u; k++) {
        add_cut(c, sides[k]);
    }
}

// A profile's points, read from the data texture once (at most LINE_MAX_POINTS: `line_members`
// takes no member with more).
struct Section {
    pts: array<vec2<f32>, LINE_MAX_POINTS>,
    n: u32,
};

fn load_section(p: Profile) -> Section {
    var q: Section;
    q.n = min(p.n_points, LINE_MAX_POINTS);
    for (var i = 0u; i < q.n; i++) {
        q.pts[i] = profile_point(p, i);
    }
    return q;
}

// Whether the edge from cross-section point a to b of segment s faces `light`: its normal into
// the air points towards it. A profile runs from x_first to x_last (docs/semantics.md), over a
// groove's floor or a ridge's top, so the air lies to the left of each edge: the normal is
// (a.y − b.y, b.x − a.x). A facet facing away from a light gets nothing from it (lighting.wgsl:
// only n·l > 0 counts), so none of that light's shadow boundaries on it bounds anything.
fn edge_faces(s: Segment, a: vec2<f32>, b: vec2<f32>, light: Light) -> bool {
    var toward = section_direction(s, light.vector.xyz);
    if (light.kind.x == 1.0) {
        toward = section_point_of(s, light.vector.xyz) - a;
    }
    return dot(vec2<f32>(a.y - b.y, b.x - a.x), toward) > 0.0;
}

// The edges of segment s's cross-section `q` that face `light` (`edge_faces`): bit e for the
// edge from point e to point e + 1.
fn edges_facing(s: Segment, q: ptr<function, Section>, light: Light) -> u32 {
    var bits = 0u;
    for (var e = 0u; e + 1u < (*q).n; e++) {
        bits |= select(0u, 1u << e, edge_faces(s, (*q).pts[e], (*q).pts[e + 1u], light));
    }
    return bits;
}

// Whether the vertex line of point i of cross-section `q` can cast a shadow boundary under a
// light that the edges `faced` face (`edges_facing`): only a silhouette edge does, one whose
// solid is convex there and of whose two faces one faces the light and the other does not. The
// air lying to the left of the profile's run, the solid is convex where the run turns right.
// Beside the strip the base (along +x, facing up) is the neighbouring face: it faces every
// light `line_members` lets through (all above the base).
fn casts_shadow(q: ptr<function, Section>, i: u32, faced: u32) -> bool {
    let v = (*q).pts[i];
    var before = vec2<f32>(1.0, 0.0);
    var after = vec2<f32>(1.0, 0.0);
    var lit_before = true;
    var lit_after = true;
    if (i > 0u) {
        before = v - (*q).pts[i - 1u];
        lit_before = ((faced >> (i - 1u)) & 1u) != 0u;
    }
    if (i + 1u < (*q).n) {
        after = (*q).pts[i + 1u] - v;
        lit_after = ((faced >> i) & 1u) != 0u;
    }
    return cross2(before, after) < 0.0 && lit_before != lit_after;
}

// Adds the lines of segment s's prism (profile p) alone that cross square `square`: its
// vertex lines and the shadows its silhouette vertex lines cast on the facets that face the
// light and on the base (see the header). Over an isolated feature they do not cross inside the
// square and the regions are nested strips.
fn cut_by_segment(c: ptr<function, Cuts>, s: Segment, p: Profile, square: Square) {
    let f = square_fan(s, square);
    var q = load_section(p);
    for (var i = 0u; i < q.n; i++) {
        cut_at_point(c, f, q.pts[i]);
    }
    if (frame.flags.y != 0u) {
        let n_lights = min(frame.flags.x, MAX_LIGHTS);
        for (var j = 0u; j < n_lights; j++) {
            let light = frame.lights[j];
            let faced = edges_facing(s, &q, light);
            for (var i = 0u; i < q.n; i++) {
                if (!casts_shadow(&q, i, faced)) {
                    continue;
                }
                let v = q.pts[i];
                // Along the light's ray through v, away from the light.
                var away = -section_direction(s, light.vector.xyz);
                if (light.kind.x == 1.0) {
                    away = v - section_point_of(s, light.vector.xyz);
                }
                if (away.y != 0.0) {
                    let t = -v.y / away.y;
                    if (t > 0.0) {
                        cut_at_point(c, f, v + away * t);
                    }
                }
                for (var e = 0u; e + 1u < q.n; e++) {
                    // The edges from and to v meet its line at v itself; an edge facing away
                    // from the light is dark on both sides of the shadow.
                    if (e == i || e + 1u == i || ((faced >> e) & 1u) == 0u) {
                        continue;
                    }
                    let a = q.pts[e];
                    let ab = q.pts[e + 1u] - a;
                    let den = cross2(away, ab);
                    if (den != 0.0) {
                        let w = a - v;
                        let t = cross2(w, ab) / den;
                        let u = cross2(w, away) / den;
                        if (t > 0.0 && u >= 0.0 && u <= 1.0) {
                            cut_at_point(c, f, v + away * t);
                        }
                    }
                }
            }
        }
    }
}

// Region k of a pixel's square: its area, and its centroid in the square (0 where its area is
// below LINE_MIN_AREA).
fn region_strip(c: ptr<function, Regions>, k: u32) -> vec3<f32> {
    let m = (*c).moments[k];
    if (m.x < LINE_MIN_AREA) {
        return vec3<f32>(0.0);
    }
    return vec3<f32>(m.x, clamp(m.yz / m.x, vec2<f32>(0.0), vec2<f32>(1.0)));
}

// The region a pixel's rays and their shadow rays cross in the slab (see `line_members`): the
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

// The region of square q's rays from where they enter the slab (h = top) down to `bottom`,
// and of their shadow rays from there back up (every corner ray looks down into the slab, and
// every light is above it: `line_members` asks).
fn footprint_to(q: Square, top: f32, bottom: f32) -> Footprint {
    var f: Footprint;
    f.top = top;
    f.bottom = bottom;
    for (var c = 0u; c < 4u; c++) {
        let r = camera_ray(square_corner(q, c));
        f.points[2u * c] = ray_at(r, (frame.proxy.z - r.o.z) / r.d.z).xy;
        f.points[2u * c + 1u] = ray_at(r, (bottom - r.o.z) / r.d.z).xy;
    }
    return f;
}

// The texture-space box of footprint f's region: the box of its points swept along each
// light's direction (scaled about a point light's foot), as auto_classify.wgsl grows it.
fn lit_box(f: Footprint) -> Rect {
    var lo = vec2<f32>(INF);
    var hi = vec2<f32>(-INF);
    for (var i = 0u; i < 8u; i++) {
        lo = min(lo, f.points[i]);
        hi = max(hi, f.points[i]);
    }
    var lit = Rect(lo, hi);
    if (frame.flags.y != 0u) {
        let n_lights = min(frame.flags.x, MAX_LIGHTS);
        for (var i = 0u; i < n_lights; i++) {
            let light = frame.lights[i];
            let v = light.vector.xyz;
            if (light.kind.x == 1.0) {
                let k = (v.z - f.top) / (v.z - f.bottom);
                lit.lo = min(lit.lo, v.xy + (lo - v.xy) * k);
                lit.hi = max(lit.hi, v.xy + (hi - v.xy) * k);
            } else {
                let shift = v.xy * ((f.top - f.bottom) / v.z);
                lit.lo = min(lit.lo, lo + shift);
                lit.hi = max(lit.hi, hi + shift);
            }
        }
    }
    return lit;
}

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

// The least and greatest of dot(xy, X) over the rectangle's corners, for clip line `clip`
// (X, z): the rectangle's extent across the line.
fn across_clip(clip: vec4<f32>, r: Rect) -> vec2<f32> {
    var range = vec2<f32>(INF, -INF);
    for (var c = 0u; c < 4u; c++) {
        let x = vec2<f32>(select(r.lo.x, r.hi.x, (c & 1u) != 0u), select(r.lo.y, r.hi.y, c >= 2u));
        let f = dot(clip.xy, x);
        range = vec2<f32>(min(range.x, f), max(range.y, f));
    }
    return range;
}

// Whether the rectangle lies on the kept side of clip line `clip` (dot(xy, X) ≥ z) by m.
fn inside_clip(clip: vec4<f32>, r: Rect, m: f32) -> bool {
    return across_clip(clip, r).x >= clip.z + m * length(clip.xy);
}

// Whether the rectangle lies on the removed side of clip line `clip` by m.
fn outside_clip(clip: vec4<f32>, r: Rect, m: f32) -> bool {
    return across_clip(clip, r).y < clip.z - m * length(clip.xy);
}

// Whether an end of this kind only cuts a segment off along its clip line's plane: a mitred
// join, whose plane is never a wall (bake/pack.rs `end_kind`: the two segments' facets meet on
// it, in lines meeting.wgsl finds, since on the bisector a point's cross-section point is the
// same in both), an intersected end (T-junction), whose plane through the other segment's
// centreline may be a wall, or a butt end, whose plane is a wall of the base up to h = 0
// (meeting.wgsl adds the lines of both). Not a round cap, which is curved.
fn plane_end(kind: f32) -> bool {
    return kind == END_MITRE || kind == END_INTERSECTED || kind == END_BUTT;
}

// Adds the plane of clip line `clip` (an intersected or butt end's: a mitre's is never a wall)
// to the members' unless it is there.
fn add_clip(m: ptr<function, Members>, clip: vec4<f32>) -> bool {
    if (clip.w == END_MITRE) {
        return true;
    }
    for (var k = 0u; k < (*m).n_clips; k++) {
        if (all((*m).clips[k] == clip)) {
            return true;
        }
    }
    if ((*m).n_clips == LINE_MAX_CLIPS) {
        return false;
    }
    (*m).clips[(*m).n_clips] = clip;
    (*m).n_clips++;
    return true;
}

// Whether the end rules of segment s's end `e` (0 its start, 1 its end) act nowhere on the
// plane: the end is free (a round cap or a butt end, whose end line crosses the axis square at
// the end point; a mitre's and an intersected end's lines are slanted), and the half-strip past
// its end line, where the rules act (docs/semantics.md; a round cap lies in it), lies beyond
// one of the plane's sides, reaching at most `margin` onto the plane. On the plane the segment
// is then its infinite prism, cut off by that side. The rays that pass the side are those of
// the members' outline clips (CLIP_OUTLINE, `line_members`). Every joint of the brick wall ends
// so, in a round cap on the plane's edge.
fn end_off_plane(s: Segment, e: u32, margin: f32) -> bool {
    let kind = select(s.start.w, s.end.w, e == 1u);
    if (kind != END_ROUND && kind != END_BUTT) {
        return false;
    }
    let p = load_profile(s.profile);
    let reach = max(p.x_max, -p.x_min);
    let at = select(s.a, s.a + s.dir * s.length, e == 1u);
    // Into the segment: the half-strip is at − t·d + x·left, t ≥ 0, x_min ≤ x ≤ x_max.
    let d = select(s.dir, -s.dir, e == 1u);
    var off = false;
    for (var axis = 0u; axis < 2u; axis++) {
        // How far the half-strip reaches across the end point along this axis (left's part).
        let across = reach * abs(d[1u - axis]);
        off = off || (d[axis] > 0.0 && at[axis] + across <= margin)
            || (d[axis] < 0.0 && at[axis] - across >= frame.proxy[axis] - margin);
    }
    return off;
}

// Whether segment s is its infinite prism over the rectangle, but for ends that cut it along a
// plane (`plane_end`): the rectangle lies between s's two end lines by 16 ε (docs/semantics.md:
// the end rules act only past those lines), or past one of them only where that end is such
// an end, whose plane (an intersected or butt end's) is added to the members', or one whose
// rules act only off the plane (`end_off_plane`); false also where the members have no room
// for a plane.
fn prism_but_plane_ends(m: ptr<function, Members>, h: Header, s: Segment, r: Rect) -> bool {
    let margin = 16.0 * h.epsilon;
    let start = inside_clip(s.start, r, margin) || (plane_end(s.start.w) && add_clip(m, s.start))
        || end_off_plane(s, 0u, margin);
    return start && (inside_clip(s.end, r, margin) || (plane_end(s.end.w) && add_clip(m, s.end))
        || end_off_plane(s, 1u, margin));
}

// Whether the rectangle lies wholly past one of segment s's ends that cuts it along a plane
// (by 16 ε), where s is nothing: the boundary there is that plane (`prism_but_plane_ends`),
// added to the members' where it is an intersected or butt end's (false where there is no
// room).
fn past_plane_end(m: ptr<function, Members>, h: Header, s: Segment, r: Rect) -> bool {
    let margin = 16.0 * h.epsilon;
    return (plane_end(s.start.w) && outside_clip(s.start, r, margin) && add_clip(m, s.start))
        || (plane_end(s.end.w) && outside_clip(s.end, r, margin) && add_clip(m, s.end));
}

// Which of the `n` candidates (bit k for candidates[k]) square q's rays and shadow rays can
// meet, and their footprint `f` brought up to the deepest point they can reach. Below the base
// a ray runs only through air, which lies inside the prisms of the segments whose profiles
// reach that deep (docs/semantics.md: below h = 0 only SUB is air), so it cannot go below the
// deepest profile of the segments its region down to that depth meets. From the region down
// to h = 0, each turn takes the candidates the region meets and goes down to their deepest
// profile, until that adds none: a ray that went deeper would pass that depth inside the
// region, where only those candidates are. Most candidates of a pixel lie only beside the
// region down to h_min, a depth the rays that meet the shallower grooves never reach.
fn reachable(h: Header, q: Square, f: ptr<function, Footprint>,
             candidates: array<u32, LINE_MAX_CANDIDATES>, n: u32) -> u32 {
    var bottom = 0.0;
    for (var turn = 0u; turn <= n; turn++) {
        let g = footprint_to(q, (*f).top, bottom);
        var kept = 0u;
        var deepest = bottom;
        for (var k = 0u; k < n; k++) {
            let s = load_segment(h, candidates[k]);
            let range = strip_range(h, load_profile(s.profile), true);
            let x = lateral_range(g, s);
            if (x.x <= range.y && x.y >= range.x) {
                kept |= 1u << k;
                // The profile's y_min (docs/baked-format.md).
                deepest = min(deepest, texel(s.profile + 1u).x);
            }
        }
        if (deepest >= bottom) {
            *f = g;
            return kept;
        }
        bottom = deepest;
    }
    return (1u << n) - 1u;
}

// The segments a pixel's rays and shadow rays can meet (see `line_members`), by index, `n` of
// them, and the clip lines of their intersected and butt ends near the footprint and of the
// plane's sides the footprint crosses (`n_clips`), whose planes cut them off; `ok` false where
// the pixel must be sampled. With no member, every ray
// of the pixel sees bare base that nothing shades.
struct Members {
    seg: array<u32, LINE_MAX_MEMBERS>,
    n: u32,
    clips: array<vec4<f32>, LINE_MAX_CLIPS>,
    n_clips: u32,
    // Whether the footprint crosses the plane's outline: the sides it crosses are among the
    // clips (kind CLIP_OUTLINE).
    outline: bool,
    // The texture-space box the pixel's rays and shadow rays cross, and the heights they
    // cross it between (the footprint's bottom and top).
    lit_lo: vec2<f32>,
    lit_hi: vec2<f32>,
    heights: vec2<f32>,
    ok: bool,
};

// Whether the pixel's rays, and the shadow rays from wherever they hit, can meet nothing but the
// infinite prisms of at most LINE_MAX_MEMBERS segments (see the header): those segments, or none
// where they can meet more, or an end (the pixel is then sampled). One member is an isolated
// feature; several are features that meet, which meeting.wgsl tests further.
fn line_members(h: Header, q: Square) -> Members {
    var m: Members;
    m.n = 0u;
    m.n_clips = 0u;
    m.outline = false;
    m.ok = false;
    let top = max(h.h_max, 0.0);
    // Every corner ray must look down into the slab, and every light lie above it.
    for (var c = 0u; c < 4u; c++) {
        let r = camera_ray(square_corner(q, c));
        if (r.o.z <= frame.proxy.z || r.d.z >= 0.0) {
            return m;
        }
    }
    if (frame.flags.y != 0u) {
        let n_lights = min(frame.flags.x, MAX_LIGHTS);
        for (var i = 0u; i < n_lights; i++) {
            let light = frame.lights[i];
            let v = light.vector.xyz;
            if ((light.kind.x == 1.0 && v.z <= top) || (light.kind.x != 1.0 && v.z <= 0.0)) {
                return m;
            }
        }
    }
    // The rays from where they enter the slab down to h_min, below which all is solid, and the
    // shadow rays from there up to the highest geometry.
    var f = footprint_to(q, top, h.h_min);
    let grow = LINE_MARGIN * h.cell;
    let lit = lit_box(f);
    let lit_lo = lit.lo - grow;
    let lit_hi = lit.hi + grow;
    // Past the plane's outline texture space is bare base (docs/semantics.md): a groove that
    // runs off the plane ends there in a wall, the rectangle's side, which is taken as a plane
    // that cuts every member off (meeting.wgsl), and the rays past the proxy's sides miss.
    for (var axis = 0u; axis < 2u; axis++) {
        let x = select(vec2<f32>(0.0, 1.0), vec2<f32>(1.0, 0.0), axis == 0u);
        for (var upper = 0u; upper < 2u; upper++) {
            let crossed = select(lit_lo[axis] <= 0.0, lit_hi[axis] >= frame.proxy[axis],
                                 upper == 1u);
            if (!crossed) {
                continue;
            }
            if (m.n_clips == LINE_MAX_CLIPS) {
                return m;
            }
            // The kept side, dot(xy, X) ≥ z: u ≥ 0, or −u ≥ −sx.
            let sign = select(1.0, -1.0, upper == 1u);
            m.clips[m.n_clips] = vec4<f32>(sign * x, sign * select(0.0, frame.proxy[axis],
                                                                    upper == 1u), CLIP_OUTLINE);
            m.n_clips++;
            m.outline = true;
        }
    }
    // The box's part on the plane, which the cells' tests below are asked of: nothing past the
    // outline is seen (a path's end beyond it, say).
    let on_lo = max(lit_lo, vec2<f32>(0.0));
    let on_hi = min(lit_hi, frame.proxy.xy);
    let last = vec2<f32>(f32(h.nx) - 1.0, f32(h.ny) - 1.0);
    let c_lo = vec2<u32>(clamp(floor(lit_lo / h.cell), vec2<f32>(0.0), last));
    let c_hi = vec2<u32>(clamp(floor(lit_hi / h.cell), vec2<f32>(0.0), last));
    let span = c_hi - c_lo + vec2<u32>(1u);
    if (span.x * span.y > LINE_MAX_CELLS) {
        return m;
    }
    // Per cell, every listed segment but the members must have nothing in the footprint's part
    // of the cell: that part, or the whole region, lies beside its strip (widened where an end
    // is near), where it is NONE. Where an end of a member is near the cell
    // (bake/end_cells.rs) the part must lie between its end lines, or past them only at an end
    // that cuts it along a plane (`prism_but_plane_ends`); elsewhere it is an infinite prism
    // there. (The cells' SPECIAL flag is coarser: it marks a whole end zone, which for a mitre
    // reaches far along the segment.)
    // The candidates: the listed segments with something in the footprint. Per candidate, bit
    // i where the i-th cell of the box (row by row) lists it so, and where it lists it near an
    // end, so that the checks below need not read the lists again.
    var candidates: array<u32, LINE_MAX_CANDIDATES>;
    var listed_in: array<u32, LINE_MAX_CANDIDATES>;
    var ends_in: array<u32, LINE_MAX_CANDIDATES>;
    var n_candidates = 0u;
    var cell_bit = 1u;
    for (var cy = c_lo.y; cy <= c_hi.y; cy++) {
        for (var cx = c_lo.x; cx <= c_hi.x; cx++) {
            let t = textureLoad(grid_tex, vec2<u32>(cx, cy), 0);
            let count = t.y & COUNT_MASK;
            let r = cell_part(h, vec2<u32>(cx, cy), on_lo, on_hi);
            for (var j = 0u; j < count; j++) {
                let e = list_entry(t.x, j);
                let other = load_segment(h, e.seg);
                // A perturbed segment's strip varies along it (paper §4.5).
                if (other.perturbed) {
                    return m;
                }
                if (nothing_of(h, f, other, load_profile(other.profile), r, e.ends)) {
                    continue;
                }
                var k = n_candidates;
                for (var i = 0u; i < n_candidates; i++) {
                    k = select(k, i, candidates[i] == e.seg);
                }
                if (k == n_candidates) {
                    if (n_candidates == LINE_MAX_CANDIDATES) {
                        return m;
                    }
                    candidates[k] = e.seg;
                    listed_in[k] = 0u;
                    ends_in[k] = 0u;
                    n_candidates++;
                }
                listed_in[k] |= cell_bit;
                ends_in[k] |= select(0u, cell_bit, e.ends);
            }
            cell_bit <<= 1u;
        }
    }
    let kept = reachable(h, q, &f, candidates, n_candidates);
    // The members: the candidates the rays can reach. Where an end of one is near a cell, the
    // footprint's part of that cell must lie between its end lines, or past them only at an
    // end that cuts it along a plane (`prism_but_plane_ends`).
    var n = 0u;
    var member_listed_in: array<u32, LINE_MAX_MEMBERS>;
    for (var k = 0u; k < n_candidates; k++) {
        if ((kept & (1u << k)) == 0u) {
            continue;
        }
        if (n == LINE_MAX_MEMBERS) {
            return m;
        }
        let s = load_segment(h, candidates[k]);
        if (ends_in[k] != 0u) {
            cell_bit = 1u;
            for (var cy = c_lo.y; cy <= c_hi.y; cy++) {
                for (var cx = c_lo.x; cx <= c_hi.x; cx++) {
                    let r = cell_part(h, vec2<u32>(cx, cy), on_lo, on_hi);
                    if ((ends_in[k] & cell_bit) != 0u && !prism_but_plane_ends(&m, h, s, r)) {
                        return m;
                    }
                    cell_bit <<= 1u;
                }
            }
        }
        m.seg[n] = candidates[k];
        member_listed_in[n] = listed_in[k];
        n++;
    }
    // A cell that does not list a member holds none of it: the prism must be nothing there
    // either, so the footprint's part of it lies wholly beside the member's strip, or wholly
    // past one of its ends that cuts it along a plane (`past_plane_end`).
    for (var k = 0u; k < n; k++) {
        let s = load_segment(h, m.seg[k]);
        let p = load_profile(s.profile);
        if (p.n_points > LINE_MAX_POINTS) {
            return m;
        }
        let range = strip_range(h, p, false);
        cell_bit = 1u;
        for (var cy = c_lo.y; cy <= c_hi.y; cy++) {
            for (var cx = c_lo.x; cx <= c_hi.x; cx++) {
                let bit = cell_bit;
                cell_bit <<= 1u;
                if ((member_listed_in[k] & bit) != 0u) {
                    continue;
                }
                let r = cell_part(h, vec2<u32>(cx, cy), on_lo, on_hi);
                if (beside(rect_lateral(s, r), range)) {
                    continue;
                }
                // Listed there with nothing in the footprint (skipped above).
                let t = textureLoad(grid_tex, vec2<u32>(cx, cy), 0);
                let count = t.y & COUNT_MASK;
                var listed = false;
                for (var j = 0u; j < count; j++) {
                    listed = listed || list_entry(t.x, j).seg == m.seg[k];
                }
                if (!listed && !past_plane_end(&m, h, s, r)) {
                    return m;
                }
            }
        }
    }
    // The region the rays can reach (`reachable`), which meeting.wgsl prunes its lines by.
    m.n = n;
    let reached = lit_box(f);
    m.lit_lo = reached.lo - grow;
    m.lit_hi = reached.hi + grow;
    m.heights = vec2<f32>(f.bottom, f.top);
    m.ok = true;
    return m;
}

// Cuts square q along the lines of the members' own prisms (`cut_by_segment`) and, where their
// region crosses the plane's outline, along the proxy's sides (`cut_by_outline`): past those
// the rays miss.
fn cut_by_members(c: ptr<function, Cuts>, h: Header, m: Members, q: Square) {
    if (m.outline) {
        cut_by_outline(c, q);
    }
    for (var k = 0u; k < m.n; k++) {
        let s = load_segment(h, m.seg[k]);
        cut_by_segment(c, s, load_profile(s.profile), q);
    }
}
