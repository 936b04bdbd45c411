// meeting.wgsl — "auto" antialiasing's line sampling where features meet (paper §4.3, §4.6; the
// paper supersamples these pixels): the lines that cut the square of a pixel whose rays and
// shadow rays see the infinite prisms of several grooves (lines.wgsl `line_members`) beyond
// each one's own (lines.wgsl `cut_by_segment`), so that in each region of the cut square
// (lines.wgsl `regions_of`) every ray sees one facet under one set of lights.
//
// The visible surface of a solid cut by polyhedral prisms changes across the pixel's square only
// where a ray passes an edge of the solid, and the lights only where the shadow of an edge falls
// on a facet. Every edge of the base minus several grooves' prisms lies on a vertex line of one
// prism (a profile point swept along its axis: lines.wgsl's candidates) or on the line where a
// facet of one prism meets a facet of another (or the plane along which an intersected end cuts
// its prism off: a wall where the ending groove is the deeper). Every shadow boundary on a facet
// lies on the line where that facet's plane meets the plane through an edge and the light
// (along a directional light's direction, or through a point light). Each such line, like
// lines.wgsl's, is a straight line across the pixel's square: the side of a 3D line (q, u) the
// ray through p passes, dot(cross(d(p), q − o(p)), u), is linear in p (`camera_ray_linear`: a
// perspective camera's origin and an orthographic one's direction are constant). Such lines may
// cross inside the square, so it is cut into convex regions rather than nested strips, and the
// whole tracer's ray through each region's centroid sees what every ray of the region sees.
//
// The lines are taken whole (infinite), a superset of the edges' and shadows' real extent,
// pruned only where they cannot bound anything in the pixel: a line where two facets meet only
// if the pixel's rays can meet both (`sees_facet`) and it passes through the region the rays
// and shadow rays cross (`near_footprint`), shadows only on facets the rays can meet. A line
// that bounds nothing only splits a region, which costs a ray, not accuracy. Only grooves are
// taken (no profile point above the base): above the base everything is then air, nothing
// shades the base, and a groove's wedge (docs/semantics.md) cuts nothing. Planes that coincide
// within rounding (two grooves' floors at one depth) meet in no new edge: where their claims
// change (the lowest index wins) is where one of them ends, on a vertex line.

// How far past a facet's ends, as a share of its edge, the pixel's rays may meet its plane and
// still count as meeting the facet (rounding of the corner rays' points).
const FACET_MARGIN: f32 = 1e-3;

// Most facets the members of a pixel where features meet may have together.
const MEETING_MAX_FACETS: u32 = 16u;

// How far past the footprint's heights, as a share of their range, a level line still counts
// as within them (`near_footprint`).
const FOOTPRINT_HEIGHT_MARGIN: f32 = 1e-3;

// A line in texture space (u, v, h): a point on it and its direction.
struct Line3 {
    q: vec3<f32>,
    u: vec3<f32>,
};

// A plane: the points x with dot(n, x) = d.
struct Plane {
    n: vec3<f32>,
    d: f32,
};

// The pixel's rays at the corners of its square, (0, 0), (1, 0), (0, 1) and (1, 1) in pixel
// units (lines.wgsl `square_fan`, in texture space).
struct Corners {
    o0: vec3<f32>,
    o1: vec3<f32>,
    o2: vec3<f32>,
    o3: vec3<f32>,
    d0: vec3<f32>,
    d1: vec3<f32>,
    d2: vec3<f32>,
    d3: vec3<f32>,
};

fn square_corners(q: Square) -> Corners {
    let r0 = camera_ray_linear(square_corner(q, 0u));
    let r1 = camera_ray_linear(square_corner(q, 1u));
    let r2 = camera_ray_linear(square_corner(q, 2u));
    let r3 = camera_ray_linear(square_corner(q, 3u));
    return Corners(r0.o, r1.o, r2.o, r3.o, r0.d, r1.d, r2.d, r3.d);
}

// The side of line l each ray of the pixel's square passes, linear over the square (three
// corners give it): its image is the zero line.
fn side_of_line(c: Corners, l: Line3) -> Linear {
    let f0 = dot(cross(c.d0, l.q - c.o0), l.u);
    let f1 = dot(cross(c.d1, l.q - c.o1), l.u);
    let f2 = dot(cross(c.d2, l.q - c.o2), l.u);
    return Linear(f0, vec2<f32>(f1 - f0, f2 - f0));
}

// The plane of segment s's facet from cross-section point a to b (profile points, in order)
// swept along its axis, its normal into the air (lines.wgsl `edge_faces`). A degenerate edge
// gives n = 0, which meets nothing.
fn facet_plane(s: Segment, a: vec2<f32>, b: vec2<f32>) -> Plane {
    // The edge's normal in the cross-section plane, (lateral offset, height).
    let m = vec2<f32>(a.y - b.y, b.x - a.x);
    return Plane(vec3<f32>(m.x * s.left, m.y), m.x * (a.x + dot(s.a, s.left)) + m.y * a.y);
}

// Where along segment s's facet from a to b (0 at a, 1 at b) the ray (o, d) meets the facet's
// plane `plane`, as the ray's point's cross-section point projects onto the edge; `far` (past
// either end) where it meets it nowhere ahead.
fn along_facet(s: Segment, a: vec2<f32>, b: vec2<f32>, plane: Plane, o: vec3<f32>,
               d: vec3<f32>, far: f32) -> f32 {
    let dn = dot(plane.n, d);
    let t = (plane.d - dot(plane.n, o)) / dn;
    if (dn == 0.0 || !(t > 0.0)) {
        return far;
    }
    let ab = b - a;
    return dot(section_point_of(s, o + d * t) - a, ab) / dot(ab, ab);
}

// Whether the pixel's rays can meet segment s's facet from a to b where they meet its plane:
// the points where the corner rays meet the plane bound those of every ray of the square (a
// projective image of it, convex while the plane lies ahead of them all), and the place along
// the edge is linear over the plane, so a square whose four corners meet the plane past one end
// of the facet (by a margin for rounding) meets it nowhere on the facet. A ray that meets the
// plane nowhere ahead counts as meeting it on the facet.
fn sees_facet(c: Corners, s: Segment, a: vec2<f32>, b: vec2<f32>, plane: Plane) -> bool {
    let t = vec4<f32>(along_facet(s, a, b, plane, c.o0, c.d0, 0.5),
                      along_facet(s, a, b, plane, c.o1, c.d1, 0.5),
                      along_facet(s, a, b, plane, c.o2, c.d2, 0.5),
                      along_facet(s, a, b, plane, c.o3, c.d3, 0.5));
    let m = FACET_MARGIN;
    return !(all(t < vec4<f32>(-m)) || all(t > vec4<f32>(1.0 + m)));
}

// Profile point v of segment s swept along its axis.
fn vertex_line(s: Segment, v: vec2<f32>) -> Line3 {
    return Line3(vec3<f32>(s.a + v.x * s.left, v.y), vec3<f32>(s.dir, 0.0));
}

// Where two planes meet: `found` false where they are parallel (coinciding, or meeting only
// more than a million times their distance away, past the surface).
struct Meet {
    line: Line3,
    found: bool,
};

fn planes_meet(a: Plane, b: Plane) -> Meet {
    let u = cross(a.n, b.n);
    let uu = dot(u, u);
    if (uu <= 1e-12 * dot(a.n, a.n) * dot(b.n, b.n)) {
        return Meet(Line3(vec3<f32>(0.0), vec3<f32>(0.0)), false);
    }
    return Meet(Line3((a.d * cross(b.n, u) + b.d * cross(u, a.n)) / uu, u), true);
}

// Adds the shadow boundary that edge line e casts on plane `receiver` under each light of
// `lights` (bit j for light j; shadows on).
fn cut_by_shadows(r: ptr<function, Cuts>, c: Corners, e: Line3, receiver: Plane, lights: u32) {
    let n_lights = min(frame.flags.x, MAX_LIGHTS);
    for (var j = 0u; j < n_lights; j++) {
        if (((lights >> j) & 1u) == 0u) {
            continue;
        }
        let light = frame.lights[j];
        // The plane through e and the light: along its direction, or through its position.
        var toward = light.vector.xyz;
        if (light.kind.x == 1.0) {
            toward = light.vector.xyz - e.q;
        }
        let n = cross(e.u, toward);
        // A light along the edge's own direction casts no boundary from it.
        if (dot(n, n) == 0.0) {
            continue;
        }
        let meet = planes_meet(receiver, Plane(n, dot(n, e.q)));
        if (meet.found) {
            add_cut(r, side_of_line(c, meet.line));
        }
    }
}

// Whether line l passes through the region the pixel's rays and shadow rays cross (the members'
// box, between their heights): no ray of the pixel meets it, and it shades none of their hits,
// elsewhere. Its part between the two heights is tested against the box by its own bounding box
// (a superset); a level line at a height between them, by the box's corners' sides of it.
fn near_footprint(m: Members, l: Line3) -> bool {
    // The heights grown by a margin for rounding: a line on the deepest floor lies at h_min.
    let margin = FOOTPRINT_HEIGHT_MARGIN * (m.heights.y - m.heights.x);
    let bottom = m.heights.x - margin;
    let top = m.heights.y + margin;
    if (l.u.z != 0.0) {
        let a = l.q.xy + l.u.xy * ((bottom - l.q.z) / l.u.z);
        let b = l.q.xy + l.u.xy * ((top - l.q.z) / l.u.z);
        return all(max(a, b) >= m.lit_lo) && all(min(a, b) <= m.lit_hi);
    }
    if (l.q.z < bottom || l.q.z > top) {
        return false;
    }
    let n = vec2<f32>(-l.u.y, l.u.x);
    let f = vec4<f32>(dot(m.lit_lo - l.q.xy, n), dot(vec2<f32>(m.lit_hi.x, m.lit_lo.y) - l.q.xy, n),
                      dot(vec2<f32>(m.lit_lo.x, m.lit_hi.y) - l.q.xy, n), dot(m.lit_hi - l.q.xy, n));
    return !(all(f > vec4<f32>(0.0)) || all(f < vec4<f32>(0.0)));
}

// A member's facet: its plane, which member, whether the pixel's rays may see it
// (`sees_facet`), and the lights it faces (bit j for light j: lines.wgsl `edge_faces`).
struct MemberFacet {
    plane: Plane,
    member: u32,
    seen: bool,
    lit: u32,
};

// Adds every line across square `square` that may bound what the members' facets show, or
// their lights, beyond each member's own (`cut_by_segment`): where a facet of one member meets
// a facet of another, if the pixel's rays may see both (a line on a facet no ray meets bounds
// nothing in the pixel); the shadows that such lines, seen or not, and the members' vertex
// lines cast on the other facets that the rays may see. Only a silhouette casts a shadow
// boundary, and only on a facet that faces the light (lines.wgsl `casts_shadow`,
// `edge_faces`): a line where two grooves' facets meet is convex (the solid lies outside both
// prisms: two half-spaces), so it is one where one of the two faces the light and the other
// does not. The planes of intersected ends count as facets (a wall where the ending groove is
// the deeper), facing every light and casting under every one (which side of them is solid is
// not known here). False, with nothing added, where a member has a profile point above the base
// (see the header) or the members have more than MEETING_MAX_FACETS facets.
fn cut_where_meeting(r: ptr<function, Cuts>, h: Header, m: Members, square: Square) -> bool {
    let c = square_corners(square);
    let n_lights = min(frame.flags.x, MAX_LIGHTS);
    let every_light = (1u << n_lights) - 1u;
    var facets: array<MemberFacet, MEETING_MAX_FACETS>;
    var n_facets = 0u;
    for (var i = 0u; i < m.n; i++) {
        let s = load_segment(h, m.seg[i]);
        let p = load_profile(s.profile);
        // `line_members` takes no member with more than LINE_MAX_POINTS points.
        var q = load_section(p);
        for (var k = 0u; k < q.n; k++) {
            if (q.pts[k].y > 0.0) {
                return false;
            }
        }
        for (var f = 0u; f + 1u < q.n; f++) {
            if (n_facets == MEETING_MAX_FACETS) {
                return false;
            }
            let a = q.pts[f];
            let b = q.pts[f + 1u];
            var lit = 0u;
            for (var j = 0u; j < n_lights; j++) {
                lit |= select(0u, 1u << j, edge_faces(s, a, b, frame.lights[j]));
            }
            let plane = facet_plane(s, a, b);
            facets[n_facets] = MemberFacet(plane, i, sees_facet(c, s, a, b, plane), lit);
            n_facets++;
        }
    }
    // An intersected end's plane (through the other segment's centreline) may be a wall of the
    // ending segment, a butt end's is one, and a side of the plane is one of every groove that
    // runs off it (docs/semantics.md: past it is bare base): each is taken as a facet of its
    // own, of no member, which the rays may see.
    for (var k = 0u; k < m.n_clips; k++) {
        if (n_facets == MEETING_MAX_FACETS) {
            return false;
        }
        let clip = m.clips[k];
        facets[n_facets] = MemberFacet(Plane(vec3<f32>(clip.xy, 0.0), clip.z),
                                       LINE_MAX_MEMBERS + k, true, every_light);
        n_facets++;
    }
    // The facets the rays may see, to receive shadows.
    var receivers: array<u32, MEETING_MAX_FACETS>;
    var n_receivers = 0u;
    for (var k = 0u; k < n_facets; k++) {
        if (facets[k].seen) {
            receivers[n_receivers] = k;
            n_receivers++;
        }
    }
    let shadows = frame.flags.y != 0u;
    for (var a = 0u; a < n_facets; a++) {
        // Only facets of later members (the facets are in order of member): a member's own
        // facets meet on its vertex lines.
        var b = a + 1u;
        while (b < n_facets && facets[b].member == facets[a].member) {
            b++;
        }
        for (; b < n_facets; b++) {
            let meet = planes_meet(facets[a].plane, facets[b].plane);
            if (!meet.found || !near_footprint(m, meet.line)) {
                continue;
            }
            if (facets[a].seen && facets[b].seen) {
                add_cut(r, side_of_line(c, meet.line));
            }
            let clipped = facets[b].member >= LINE_MAX_MEMBERS;
            let casts = select(facets[a].lit ^ facets[b].lit, every_light, clipped);
            for (var k = 0u; shadows && casts != 0u && k < n_receivers; k++) {
                // On facets a and b themselves the line's shadow is the line.
                let to = receivers[k];
                if (to != a && to != b) {
                    cut_by_shadows(r, c, meet.line, facets[to].plane, casts & facets[to].lit);
                }
            }
        }
    }
    // A butt end's plane, and a side of the plane, is a wall of the base beyond it, which it
    // meets at h = 0 in an edge: where the rays stop seeing the base, and a silhouette.
    for (var k = 0u; k < m.n_clips; k++) {
        let clip = m.clips[k];
        if (clip.w != CLIP_OUTLINE && clip.w != END_BUTT) {
            continue;
        }
        let top = Line3(vec3<f32>(clip.xy * (clip.z / dot(clip.xy, clip.xy)), 0.0),
                        vec3<f32>(-clip.y, clip.x, 0.0));
        add_cut(r, side_of_line(c, top));
        for (var j = 0u; shadows && j < n_receivers; j++) {
            let to = receivers[j];
            if (facets[to].member != LINE_MAX_MEMBERS + k) {
                cut_by_shadows(r, c, top, facets[to].plane, facets[to].lit);
            }
        }
    }
    if (shadows) {
        for (var i = 0u; i < m.n; i++) {
            let s = load_segment(h, m.seg[i]);
            var q = load_section(load_profile(s.profile));
            var faced: array<u32, MAX_LIGHTS>;
            for (var j = 0u; j < n_lights; j++) {
                faced[j] = edges_facing(s, &q, frame.lights[j]);
            }
            for (var v = 0u; v < q.n; v++) {
                var casts = 0u;
                for (var j = 0u; j < n_lights; j++) {
                    casts |= select(0u, 1u << j, casts_shadow(&q, v, faced[j]));
                }
                let e = vertex_line(s, q.pts[v]);
                for (var k = 0u; casts != 0u && k < n_receivers; k++) {
                    let to = receivers[k];
                    if (facets[to].member != i) {
                        cut_by_shadows(r, c, e, facets[to].plane, casts & facets[to].lit);
                    }
                }
            }
        }
    }
    return true;
}
