// pixel.wgsl — one pixel, whole: the primary ray traced through the grid (grid_walk.wgsl), a
// shadow ray towards each light (§4.2's hard shadows, through the same data; not traced where
// nothing can block it: from bare base with nothing above, or out of one groove through its
// mouth, `leaves_groove_unblocked`), Blinn-Phong shading and the AOVs. The trace pass
// (trace_pass.wgsl) and the one-pass renderer (full_pass.wgsl) both call `shade_pixel`, each
// from one call site; the supersampling pass (supersample_pass.wgsl) and the "auto" pass
// (auto_pass.wgsl) call `shade_sample` from one each.

// What one ray through the image shows: whether it hits, and the hit's linear RGB colour
// (before clamping).
struct Sample {
    hit: bool,
    color: vec3<f32>,
};

// The whole tracer for the pixel whose centre is `centre` (pixel units) and whose AOVs sit at
// `index`: its colour, sRGB-encoded, and its AOVs written.
fn shade_pixel(centre: vec2<f32>, index: u32) -> vec4<f32> {
    let s = shade_sample(centre, index, true);
    if (!s.hit) {
        return frame.background;
    }
    return vec4<f32>(srgb_encode(s.color), 1.0);
}

// How texture space sits in the world where a ray enters it (the paper's §3 local-planarity
// assumption): texture point x lies at `world` + M (x − `tex`), M = [T·lu, B·lv, N·s] from the
// unit frame (t, b, n) and `scale` = (lu, lv, s): the world lengths of a texture unit along u,
// along v and of height. On the plane M is the identity, and `identity` skips every transform,
// so that the plane's arithmetic, and its images, are what they were bit for bit. `wrap` is the
// band whose u wraps around the mesh (see `trace_wrapping`).
struct Local {
    identity: bool,
    world: vec3<f32>,
    tex: vec3<f32>,
    t: vec3<f32>,
    b: vec3<f32>,
    n: vec3<f32>,
    scale: vec3<f32>,
    wrap: vec2<f32>,
};

// Texture space on the plane: the world itself, and nothing wraps.
fn plane_local() -> Local {
    let z = vec3<f32>(0.0);
    return Local(true, z, z, z, z, z, vec3<f32>(1.0), vec2<f32>(0.0));
}

// A world direction in texture space (M⁻¹ w; not unit).
fn texture_direction(l: Local, w: vec3<f32>) -> vec3<f32> {
    if (l.identity) {
        return w;
    }
    return vec3<f32>(dot(w, l.t), dot(w, l.b), dot(w, l.n)) / l.scale;
}

// The world point of texture point x.
fn world_point(l: Local, x: vec3<f32>) -> vec3<f32> {
    if (l.identity) {
        return x;
    }
    let d = (x - l.tex) * l.scale;
    return l.world + l.t * d.x + l.b * d.y + l.n * d.z;
}

// A texture-space normal in the world (M⁻ᵀ n, normalised).
fn world_normal(l: Local, n: vec3<f32>) -> vec3<f32> {
    if (l.identity) {
        return n;
    }
    let m = n / l.scale;
    return normalize(l.t * m.x + l.b * m.y + l.n * m.z);
}

// Whether texture point x lies in the band [0, wrap.x] × [0, wrap.y] whose u wraps with period
// wrap.x (Mesh::uv_wrap; wrap.x = 0: nothing wraps). Asked of a ray's start: beyond it in u lie
// other parts of the layout (a box's top, a cylinder's caps).
fn in_wrap_band(x: vec3<f32>, wrap: vec2<f32>) -> bool {
    return wrap.x > 0.0 && x.x >= 0.0 && x.x <= wrap.x && x.y >= 0.0 && x.y <= wrap.y;
}

// Texture point x, reached by a ray that started in the wrapping band, with its u brought back
// into [0, wrap.x).
fn wrapped(x: vec3<f32>, wrap: vec2<f32>) -> vec3<f32> {
    return vec3<f32>(x.x - floor(x.x / wrap.x) * wrap.x, x.y, x.z);
}

// Most pieces `trace_wrapping` cuts a ray into: a ray within the slab crosses the seam rarely
// more than once.
const MAX_WRAP_PIECES: u32 = 4u;

// `trace` where texture space wraps (a mesh's sides: Mesh::uv_wrap): the ray is traced a piece
// at a time, each within one period in u, and taken back by a period where it crosses the seam,
// so that a feature crossing the seam goes on across it instead of ending in the grid's edge.
// With nothing to wrap (the plane) this is one call of `trace` with the same arguments. The
// one call site of `trace` stays one (see shade_ray).
fn trace_wrapping(h: Header, r: Ray, t_start: f32, t_end: f32, wrap: vec2<f32>) -> Hit {
    var ray = r;
    // A ray that starts in the band starts within one period; each later piece is moved back
    // by a whole period as it crosses the seam.
    let in_band = in_wrap_band(ray_at(r, t_start), wrap);
    var a = t_start;
    var hit = no_hit();
    for (var piece = 0u; piece < MAX_WRAP_PIECES; piece++) {
        var b = t_end;
        var shift = 0.0;
        if (in_band && ray.d.x != 0.0) {
            let edge = select(0.0, wrap.x, ray.d.x > 0.0);
            let t_edge = max((edge - ray.o.x) / ray.d.x, a);
            if (t_edge < b) {
                b = t_edge;
                shift = select(wrap.x, -wrap.x, ray.d.x > 0.0);
            }
        }
        hit = trace(h, ray, a, b, in_band);
        if (hit.found || shift == 0.0) {
            break;
        }
        ray.o.x += shift;
        a = b;
    }
    return hit;
}

// The whole tracer for the ray through `pos` (pixel units) of the pixel whose AOVs sit at
// `index`: its linear colour, and with `aovs` its AOVs written.
fn shade_sample(pos: vec2<f32>, index: u32, aovs: bool) -> Sample {
    let miss = Sample(false, vec3<f32>(0.0));
    let h = load_header();
    let eye_ray = camera_ray(pos);

    // Enter at the proxy (the plane lifted to h_top); an eye inside the slab starts at itself.
    var t0 = 0.0;
    var r = eye_ray;
    if (eye_ray.o.z > frame.proxy.z) {
        if (eye_ray.d.z >= 0.0) {
            return miss;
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
    return shade_ray(h, eye_ray.d, r, t0, 1.0, t_end, plane_local(), index, aovs);
}

// ---------------------------------------------------------------------------------------------
// Shadow rays that leave a groove through its mouth (§4.2's 2D solve, in the profile's plane)

// The distance from point p to segment ab.
fn point_segment_distance(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>) -> f32 {
    let ab = b - a;
    let t = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-30), 0.0, 1.0);
    return length(p - (a + ab * t));
}

// Whether segments ab and cd cross or come within m of each other.
fn segments_near(a: vec2<f32>, b: vec2<f32>, c: vec2<f32>, d: vec2<f32>, m: f32) -> bool {
    let ab = b - a;
    let cd = d - c;
    // Each one's ends on opposite sides of the other's line (or on it): they cross.
    let sides_cd = cross2(ab, c - a) * cross2(ab, d - a);
    let sides_ab = cross2(cd, a - c) * cross2(cd, b - c);
    if (sides_cd <= 0.0 && sides_ab <= 0.0) {
        return true;
    }
    return min(min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)),
               min(point_segment_distance(a, c, d), point_segment_distance(b, c, d))) < m;
}

// Whether the shadow ray from `x` (texture space) on the profile edge `hit` names, towards
// unit direction `l`, certainly meets no solid: on a surface of grooves only (nothing above the
// base), a ray inside one segment's groove, R below y = 0 between its end lines, is in air
// whatever else lies there (other grooves only take material away, docs/semantics.md), and
// above the base all is air. So where the straight path from x up to the base, in the
// segment's cross-section, stays inside R (it crosses no other edge of the profile and reaches
// y = 0 inside its mouth) and between the segment's end lines and within the grid's rectangle
// at both ends, the ray is not traced: tracing it would find nothing. Every test keeps a margin
// (`m` below), so that only rays well clear of every edge, end line and the rectangle's sides are
// not traced; the rest are traced as before.
fn leaves_groove_unblocked(h: Header, hit: Hit, x: vec3<f32>, l: vec3<f32>) -> bool {
    if (hit.segment == NO_SEGMENT || h.h_max > 0.0 || l.z <= 0.0 || x.z >= 0.0) {
        return false;
    }
    let s = load_segment(h, hit.segment);
    if (s.perturbed) {
        return false;
    }
    let p = load_profile(s.profile);
    let first = profile_point(p, 0u);
    let last = profile_point(p, p.n_points - 1u);
    // A thousandth of the width, and never within the tracer's own tolerances (ε, and the
    // shadow ray's 10 ε start) nor the rounding of f32 coordinates far from the origin.
    let m = max(1e-3 * (last.x - first.x), 16.0 * h.epsilon);
    // Where the path reaches the base, in texture space; both ends must lie between the end
    // lines (past them a cap or another segment's end, traced) and inside the rectangle.
    let top = x.xy + l.xy * (-x.z / l.z);
    for (var k = 0u; k < 2u; k++) {
        let q = select(top, x.xy, k == 0u);
        if (dot(s.start.xy, q) < s.start.z + m || dot(s.end.xy, q) < s.end.z + m
            || any(q < vec2<f32>(m)) || any(q > h.extent - vec2<f32>(m))) {
            return false;
        }
    }
    // The path in the cross-section: from the hit up to y = 0, which it must reach inside the
    // mouth, and crossing no edge but the one it starts on.
    let a = vec2<f32>(dot(x.xy - s.a, s.left), x.z);
    let b = vec2<f32>(dot(top - s.a, s.left), 0.0);
    if (b.x <= first.x + m || b.x >= last.x - m) {
        return false;
    }
    for (var i = 0u; i + 1u < p.n_points; i++) {
        if (i != hit.edge
            && segments_near(a, b, profile_point(p, i), profile_point(p, i + 1u), m)) {
            return false;
        }
    }
    return true;
}

// The whole tracer for the texture-space ray `r` (unit direction), which the eye's ray (unit
// world direction `view`) reaches at world distance `t0`; `world_per_texture` turns a length
// along `r` into one along the eye's ray. The primary hit is looked for up to `t_end`; `local`
// places texture space in the world, for the lights and the normal. Its linear colour, and
// with `aovs` its AOVs written at `index`.
fn shade_ray(h: Header, view: vec3<f32>, r: Ray, t0: f32, world_per_texture: f32, t_end: f32,
             local: Local, index: u32, aovs: bool) -> Sample {
    let miss = Sample(false, vec3<f32>(0.0));
    // Ray 0 is the primary ray; ray i + 1 the shadow ray towards light i (§4.2). One call
    // site of `trace`, so that the shader compiler inlines the tracer once, not once per ray
    // kind: on a CPU rasteriser (lavapipe) the cost follows the code's size.
    var surface = no_hit();
    var x = vec3<f32>(0.0);
    var x_tex = vec3<f32>(0.0);
    var n_world = vec3<f32>(0.0);
    var m = Material(vec3<f32>(0.0), vec3<f32>(0.0), 0.0);
    var color = vec3<f32>(0.0);
    var ray = r;
    var t_start = 0.0;
    var t_stop = t_end;
    var ls = LightSample(vec3<f32>(0.0, 0.0, 1.0), 1.0, INF);
    let n_lights = frame_light_count();
    var ray_index = 0u;
    // One turn a traced ray: after each, the lights up to the next one whose shadow ray must be
    // traced are shaded at once, and the loop ends when none is left. So a pixel none of whose
    // shadow rays needs tracing (bare base lit from above the slab) runs the tracer once:
    // on a CPU rasteriser a loop's turn costs its code whichever lanes take it.
    for (var turn = 0u; turn <= n_lights; turn++) {
        let hit = trace_wrapping(h, ray, t_start, t_stop, local.wrap);
        if (ray_index == 0u) {
            if (!hit.found) {
                return miss;
            }
            surface = hit;
            x = ray_at(r, hit.t);
            // In the wrapping band the hit may lie a period off (beyond the seam): its texture
            // point is brought back; the world point stays where the ray went.
            x_tex = x;
            if (in_wrap_band(r.o, local.wrap)) {
                x_tex = wrapped(x, local.wrap);
            }
            n_world = world_normal(local, hit.normal);
            m = load_material(h, hit.material);
            color = frame.ambient.xyz * m.diffuse;
        } else if (!hit.found) {
            color += light_term(m, n_world, -view, ls, frame.lights[ray_index - 1u].radiance.xyz);
        }
        // The next light whose shadow ray is traced; those before it that face the surface
        // and whose ray has nothing to cross are lit here.
        var trace_next = false;
        for (ray_index++; ray_index <= n_lights; ray_index++) {
            ls = frame_light(ray_index - 1u, world_point(local, x));
            // The light's direction and distance in texture space.
            var l = ls.l;
            var dist = ls.dist;
            if (!local.identity) {
                let d = texture_direction(local, ls.l);
                let k = length(d);
                l = d / k;
                dist = select(ls.dist * k, INF, ls.dist >= INF);
            }
            if (dot(surface.normal, l) <= 0.0) {
                continue;
            }
            // Leave the surface by a hair along its normal, so the shadow ray starts in air;
            // it runs until it leaves the feature slab upwards (or reaches the light), and
            // downwards it meets solid at the latest at h_min.
            let offset = 10.0 * h.epsilon;
            ray = Ray(x_tex + surface.normal * offset, l);
            t_start = 0.0;
            t_stop = dist;
            if (l.z > 0.0) {
                t_stop = min(t_stop, (h.h_max - ray.o.z) / l.z + offset);
            }
            // A shadow ray that starts at or above the slab's top has nothing to cross (a hit
            // on the base of a surface with nothing above it, the commonest hit of all): it is
            // not traced, which is what tracing it would find.
            // Nor does one that leaves a groove through its mouth with nothing in its way.
            if (frame.flags.y != 0u && t_stop > t_start
                && !leaves_groove_unblocked(h, surface, x_tex, l)) {
                trace_next = true;
                break;
            }
            color += light_term(m, n_world, -view, ls, frame.lights[ray_index - 1u].radiance.xyz);
        }
        if (!trace_next) {
            break;
        }
    }
    let hit = surface;

    // Depth from the eye (or the image plane), as docs/semantics.md defines it.
    if (AOVS && aovs) {
        write_aovs(index, x_tex, n_world, t0 + hit.t * world_per_texture, hit.material);
    }
    return Sample(true, color);
}
