// common.wgsl — what every stage of the surface tracer shares: the frame uniform, the baked
// textures (paper §3.1: a grid of cells pointing into a data texture), the AOV buffers, the
// packed records' loaders. The Frame type, the ray and the camera come from the shared
// wgsl::FRAME, the lighting from wgsl::LIGHTING (crates/groovers-gpu/src/wgsl/).
//
// Spaces: on a plane mesh texture space (u, v, h) *is* world space (x, y, z), so every vector
// here is in both at once. A later mesh type adds the tangent-frame change around `trace`.
//
// The packed layout read here is documented in docs/baked-format.md and written by
// crates/groovers-core/src/bake/pack.rs; the `Frame` uniform mirrors
// crates/groovers-gpu/src/uniforms.rs (through the shared frame.wgsl). Keep them in sync. `MAX_LIGHTS`, the AOV mask bits
// (`AOV_POSITION`, …), `DATA_WIDTH_LOG2`, and the grid texel's `COUNT_MASK` (its count channel
// carries flags above bit 24) come from Rust (the prelude
// crates/groovers-gpu/src/shaders.rs writes before this file).

// ---------------------------------------------------------------------------------------------
// Bindings

@group(0) @binding(0) var<uniform> frame: Frame;
// Per cell: [list texel offset, count | flags << 24, bits(h_max), bits(h_min)].
@group(0) @binding(1) var grid_tex: texture_2d<u32>;
// Binding 2, the data texture's texels (header, profiles, materials, segments and cell lists:
// docs/baked-format.md), and `fn texel`, which reads them: data_buffer.wgsl (the renderer) or
// data_texture.wgsl (the exported shader), whichever the module is assembled with
// (crates/groovers-gpu/src/shaders.rs).
@group(0) @binding(3) var<storage, read_write> out_position: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> out_normal: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> out_depth: array<f32>;
// Material index + 1 (0 = miss, so a cleared buffer reads as all misses).
@group(0) @binding(6) var<storage, read_write> out_material: array<i32>;

// Texels per segment record, and where the header keeps things (docs/baked-format.md).
const SEGMENT_TEXELS: u32 = 4u;
// End kinds (w of a segment's clip texels; bake/pack.rs `end_kind`, injected as the
// END_KIND_* integers).
const END_BUTT: f32 = f32(END_KIND_BUTT);
const END_ROUND: f32 = f32(END_KIND_ROUND);
const END_MITRE: f32 = f32(END_KIND_MITRE);
const END_INTERSECTED: f32 = f32(END_KIND_INTERSECTED);

// Specialisation (crates/groovers-gpu/src/specialization.rs): a surface's pipelines are made
// with these false where none of its segments has a round end, or is perturbed, so that the
// code for them is compiled out. On a CPU rasteriser every invocation runs an inlined branch's
// code with its lanes masked off, taken or not, so dead code costs as much as live code. The
// defaults (true) are the general pipeline, right for every surface.
override ROUND_ENDS: bool = true;
override PERTURBED: bool = true;
// False for frames that read back no AOV but colour: the AOV writes are compiled out.
override AOVS: bool = true;
// False for frames lit by exactly one light, a directional one (a sun): the light loop runs
// once over frame.lights[0], with no test of the light's kind, instead of over the frame's
// count of lights of either kind.
override ANY_LIGHTS: bool = true;

// How many of frame.lights a frame shades with.
fn frame_light_count() -> u32 {
    if (!ANY_LIGHTS) {
        return 1u;
    }
    return min(frame.flags.x, MAX_LIGHTS);
}

// Light i (below frame_light_count()) as seen from x: light_sample's result.
fn frame_light(i: u32, x: vec3<f32>) -> LightSample {
    if (!ANY_LIGHTS) {
        return LightSample(frame.lights[0].vector.xyz, 1.0, INF);
    }
    return light_sample(i, x);
}

// The 2D cross product: positive where b turns counterclockwise from a (the cross-section's
// solves in pixel.wgsl and lines.wgsl).
fn cross2(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.y - a.y * b.x;
}

// Whether an end of kind `kind` (a clip texel's w) is a round cap.
fn is_round(kind: f32) -> bool {
    return ROUND_ENDS && kind == END_ROUND;
}

// Event kinds, in the order that wins ties between coincident surfaces (docs/semantics.md "Which
// surface is seen": the wedge-cut wall first, then profile edges, the base, other walls).
const KIND_WEDGE: u32 = 0u;
const KIND_EDGE: u32 = 1u;
const KIND_BASE: u32 = 2u;
const KIND_CLIP: u32 = 3u;
const KIND_NONE: u32 = 4u;

// ---------------------------------------------------------------------------------------------
// Data texture access (`fn texel`: data_buffer.wgsl or data_texture.wgsl)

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
    // ε of docs/semantics.md "Precision" (1e-6 × surface size): the tie tolerance between events, in world units.
    epsilon: f32,
    // Where the segments' profile factors start (perturbed surfaces; 0: none is perturbed).
    scales_at: u32,
};

fn load_header() -> Header {
    let t1 = texel(1u);
    let t2 = texel(2u);
    let t3 = texel(3u);
    let t4 = texel(4u);
    return Header(u32(t1.x), u32(t1.z), u32(t2.x), u32(t2.y), t2.zw, t3.xy, t3.z, t3.w,
                  u32(t4.x), t4.y, u32(t4.z));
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
    // A perturbed segment's profile factors (paper §4.5) relative to its scaled profile: width
    // at the start, at the end, depth at the start, at the end (all 1 when not perturbed).
    scale: vec4<f32>,
    // Their derivatives along the axis at the two ends, in the same order (for normals).
    slopes: vec4<f32>,
    perturbed: bool,
};

fn load_segment(h: Header, k: u32) -> Segment {
    let base = h.segments_at + k * SEGMENT_TEXELS;
    let t0 = texel(base);
    let t1 = texel(base + 1u);
    var scale = vec4<f32>(1.0);
    var slopes = vec4<f32>(0.0);
    if (PERTURBED && h.scales_at != 0u) {
        scale = texel(h.scales_at + 2u * k);
        slopes = texel(h.scales_at + 2u * k + 1u);
    }
    return Segment(t0.xy, t0.zw, t1.x, vec2<f32>(-t0.w, t0.z), u32(t1.y), u32(t1.z),
                   texel(base + 2u), texel(base + 3u), scale, slopes,
                   PERTURBED && any(scale != vec4<f32>(1.0)));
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

// Entry j of a cell list: a segment, and whether one of its ends is near the cell (stored as
// −(k + 1), docs/baked-format.md). Without `ends` the segment is an infinite prism in the cell.
struct Entry {
    seg: u32,
    ends: bool,
};

// The entry a cell list stores as `v`: k, or −(k + 1) with an end near the cell.
fn entry_of(v: f32) -> Entry {
    let ends = v < 0.0;
    return Entry(u32(abs(v)) - select(0u, 1u, ends), ends);
}

// Entry j of the cell list starting at texel `at`.
fn list_entry(at: u32, j: u32) -> Entry {
    return entry_of(packed(at, j));
}

// A material of the data texture (docs/baked-format.md): (diffuse, shininess), (specular, 0).
fn load_material(h: Header, m: u32) -> Material {
    let m0 = texel(h.materials_at + 2u * m);
    let m1 = texel(h.materials_at + 2u * m + 1u);
    return Material(m0.xyz, m1.xyz, m0.w);
}
