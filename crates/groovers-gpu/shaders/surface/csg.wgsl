// csg.wgsl — several features in one cell combined exactly (paper §4.3).
//
// The CSG rule (docs/semantics.md): any SUB → air; else any ADD → solid; else solid iff below the
// base. Along a ray, the classification of every listed segment is constant between "events"
// (feature.wgsl, ends.wgsl, and the base plane). The march steps from event to event in t
// order and classifies the midpoint of each interval; the first solid interval starts at the
// hit, and the event that opened it names the surface hit.

// Bounds on every loop, so no pixel can spin: events per cell march, cells per ray.
const MAX_MARCH_STEPS: u32 = 512u;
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
        let entry = march_entry(list_at, j);
        let s = load_segment(h, entry.seg);
        let c = classify(s, x, entry.ends);
        if (c == CLASS_SUB) {
            return Solidity(false, NO_MATERIAL);
        }
        if (c == CLASS_ADD && add_material == NO_MATERIAL) {
            add_material = s.material;
        }
    }
    return Solidity(add_material != NO_MATERIAL || x.z < 0.0, add_material);
}

// The entries of the cell being marched that its ray can meet (march_cell), in list order and
// as the list stores them (docs/baked-format.md: −(k + 1) for an entry with an end near the cell).
const MAX_KEPT: u32 = 16u;
var<private> kept: array<f32, MAX_KEPT>;
// The `list_at` of a march over the kept entries; any other value is a cell list's start (the
// cell's entries the ray can meet did not fit in `kept`, and the march reads them all).
const KEPT: u32 = 0xffffffffu;

// Entry j of the march's entries: of `kept`, or of the cell list at `list_at`.
fn march_entry(list_at: u32, j: u32) -> Entry {
    var v = kept[min(j, MAX_KEPT - 1u)];
    if (list_at != KEPT) {
        v = packed(list_at, j);
    }
    return entry_of(v);
}

// Keeps the entries of the cell list (list_at, count) whose segment the ray's part [t0, t1] comes
// near: every event of a segment, and every point it classifies other than NONE, lies within
// its profile's reach max(x_max, −x_min) of its axis laterally (its caps too: a revolved point's
// lateral offset is at most its radius; a perturbed profile's factors are at most 1), so a
// segment whose lateral offset along the ray's part stays farther than that has nothing there.
// Returns the entries to march: (count, KEPT) over `kept`, or (count, list_at) over the list.
fn keep_entries(h: Header, list_at: u32, count: u32, r: Ray, t0: f32, t1: f32) -> vec2<u32> {
    let margin = 4.0 * h.epsilon;
    let p0 = ray_at(r, t0).xy;
    let p1 = ray_at(r, t1).xy;
    var n = 0u;
    for (var j = 0u; j < count; j++) {
        let v = packed(list_at, j);
        let s = load_segment(h, entry_of(v).seg);
        let p = load_profile(s.profile);
        let reach = max(p.x_max, -p.x_min) + margin;
        let l0 = dot(p0 - s.a, s.left);
        let l1 = dot(p1 - s.a, s.left);
        if (max(l0, l1) >= -reach && min(l0, l1) <= reach) {
            if (n < MAX_KEPT) {
                kept[n] = v;
            }
            n++;
        }
    }
    if (n > MAX_KEPT) {
        return vec2<u32>(count, list_at);
    }
    return vec2<u32>(n, KEPT);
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

// Each kept entry's own earliest event after the march's point (next_event), kept from one
// search to the next while it lies ahead.
var<private> ahead: array<Event, MAX_KEPT>;

// The earliest event of the cell's segments and the base plane strictly after t_after: each
// entry's own earliest event, then the earliest of these (ties by kind, then list order). The
// march stops at t_until (the cell's far side): a round cap the ray cannot reach before it is
// left out (segment_event), which changes nothing the march does. `first`: the march's first
// search in the cell.
//
// Over the kept entries, an entry's earliest event is searched for again only once the march
// has reached it: at the first search every entry, then almost always just the one whose event
// the march crossed. The others' events still lie ahead, and they are still those entries'
// earliest: an entry's events do not depend on where the search starts, but for lying after it
// (and the round caps left out, which lie past the cell's side from that start on). On a CPU
// rasteriser a loop costs its body each turn whichever lanes need it, so the search's loop
// turns over those entries only: on the 1000 scratches the march searched every kept entry
// again at every step (docs/performance.md).
fn next_event(h: Header, list_at: u32, count: u32, r: Ray, t_after: f32, t_until: f32,
              first: bool) -> Event {
    let tol = h.epsilon;
    let cached = list_at == KEPT;
    // The kept entries to search: those whose event the march has reached.
    var todo = 0u;
    if (cached) {
        for (var j = 0u; j < count; j++) {
            if (first || ahead[j].t <= t_after) {
                todo |= 1u << j;
            }
        }
    }
    var best = no_event();
    if (r.d.z != 0.0) {
        let tz = -r.o.z / r.d.z;
        if (tz > t_after) {
            best = Event(tz, KIND_BASE, 0u, 0u);
        }
    }
    // One call site of segment_event, so that it is inlined once: over the entries in `todo`,
    // or over every entry of a list too long to keep.
    var j = 0u;
    loop {
        if (cached) {
            if (todo == 0u) {
                break;
            }
            j = countTrailingZeros(todo);
            todo &= todo - 1u;
        } else if (j >= count) {
            break;
        }
        let entry = march_entry(list_at, j);
        let e = segment_event(h, load_segment(h, entry.seg), entry.seg, entry.ends, r, t_after,
                              t_until);
        if (cached) {
            ahead[j] = e;
        } else {
            best = earlier(best, e, tol);
            j++;
        }
    }
    if (cached) {
        for (var k = 0u; k < count; k++) {
            best = earlier(best, ahead[k], tol);
        }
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
    // Where the surface is a profile edge: its segment and the edge (from point `edge` to the
    // next); NO_SEGMENT for every other surface.
    segment: u32,
    edge: u32,
};

// `Hit.segment` of a surface that is no profile edge (the base, walls, caps' seams).
const NO_SEGMENT: u32 = 0xffffffffu;

fn no_hit() -> Hit {
    return Hit(false, INF, vec3<f32>(0.0, 0.0, 1.0), 0u, NO_SEGMENT, 0u);
}

fn facing(n: vec3<f32>, d: vec3<f32>) -> vec3<f32> {
    return select(n, -n, dot(n, d) > 0.0);
}

// A groove's wall (wedge, end plane, cap cylinder) that cuts through another feature's ridge
// has the cut feature's material, and this rule comes first (docs/semantics.md): the lowest-index
// segment adding material just past the wall; else `own`, the wall's segment's material.
fn cut_material(inside: Solidity, own: u32) -> u32 {
    return select(own, inside.add_material, inside.add_material != NO_MATERIAL);
}

// The surface named by event e, hit at t; `inside` is the state just past the hit (solid).
fn surface_hit(h: Header, r: Ray, e: Event, t: f32, inside: Solidity) -> Hit {
    var n = vec3<f32>(0.0, 0.0, 1.0);
    var material = h.base_material;
    var segment = NO_SEGMENT;
    switch e.kind {
        case KIND_EDGE: {
            segment = e.seg;
            let s = load_segment(h, e.seg);
            let p = load_profile(s.profile);
            let edge = profile_point(p, e.part + 1u) - profile_point(p, e.part);
            // Cross-section normal (−ey, ex) mapped to world: the section's x axis is `left`
            // on the straight part and the signed radial direction on a round cap.
            let x_axis = section_x_axis(s, ray_at(r, t).xy);
            n = normalize(vec3<f32>(x_axis * -edge.y, edge.x));
            if (s.perturbed) {
                // The gradient of the scaled edge's implicit function
                // e.x·(y/d − a.y) − e.y·(x/w − a.x), the change of w and d along the axis
                // included (paper §4.5).
                let x = ray_at(r, t);
                let along = dot(x.xy - s.a, s.dir);
                let f = max(factors_along(s, along), vec2<f32>(1e-20));
                let df = factor_slopes(s, along);
                let sp = section_point(s, x);
                let g_along = edge.y * sp.x * df.x / (f.x * f.x) - edge.x * sp.y * df.y / (f.y * f.y);
                n = normalize(vec3<f32>(x_axis * (-edge.y / f.x) + s.dir * g_along, edge.x / f.y));
            }
            let facet = packed(p.facets_at, e.part);
            material = select(s.material, u32(facet), facet >= 0.0);
        }
        case KIND_WEDGE: {
            let s = load_segment(h, e.seg);
            n = vec3<f32>(section_x_axis(s, ray_at(r, t).xy), 0.0);
            if (s.perturbed) {
                // The wall x = lo·w(along): its gradient leans along the axis as w changes.
                let x = ray_at(r, t);
                let along = dot(x.xy - s.a, s.dir);
                let f = max(factors_along(s, along), vec2<f32>(1e-20));
                let lo = section_point(s, x).x / f.x;
                n = normalize(vec3<f32>(n.xy - s.dir * lo * factor_slopes(s, along).x, 0.0));
            }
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
    return Hit(true, t, facing(n, r.d), material, segment, e.part);
}

// The first solid interval a cell march found: where it starts, the event that opened it (the
// surface there) and the state just past it; `found` false if the cell holds none.
struct CellHit {
    found: bool,
    t: f32,
    e: Event,
    inside: Solidity,
};

fn no_cell_hit() -> CellHit {
    return CellHit(false, INF, no_event(), Solidity(false, NO_MATERIAL));
}

// March one cell's interval [ta, tb] event by event; the first solid interval is the hit. The
// surface it names is worked out by the caller, once per ray (surface_hit): inside the loops it
// would cost every step on a CPU rasteriser, which runs a branch's code whether a lane takes it
// or not.
fn march_cell(h: Header, list_at: u32, count: u32, r: Ray, ta: f32, tb: f32) -> CellHit {
    let tol = h.epsilon;
    var t_cur = ta;
    var e_cur = no_event();
    // The first search starts tol before ta: an event within tol of ta is the surface there
    // (rounding may put it on either side). One call site, so it is inlined once.
    var after = ta - tol;
    var started = false;
    var found = no_cell_hit();
    // The entries the ray can meet in the cell, from the first search's start to 4ε past the
    // cell's side (an event beyond that is the same to the march as none: segment_event): the
    // others classify NONE all along and have no event there. On a CPU rasteriser every turn of
    // the loops below costs the whole entry's code, whichever lanes need it; the dense scenes
    // list many segments a cell whose band the ray's short run through the slab misses.
    let keep = keep_entries(h, list_at, count, r, ta - tol, tb + 4.0 * tol);
    let n_kept = keep.x;
    let kept_at = keep.y;
    for (var step = 0u; step < MAX_MARCH_STEPS; step++) {
        let e = next_event(h, kept_at, n_kept, r, after, tb, !started);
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
        let inside = solid_at(h, kept_at, n_kept, ray_at(r, 0.5 * (t_cur + t_next)));
        if (inside.solid) {
            found = CellHit(true, t_cur, e_cur, inside);
            break;
        }
        if (e.t >= tb) {
            break;
        }
        t_cur = e.t;
        e_cur = e;
        after = e.t;
    }
    return found;
}
