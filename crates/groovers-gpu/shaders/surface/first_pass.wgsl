// first_pass.wgsl — the first pass: the proxy rasterised, and every pixel whose ray certainly
// sees bare base finished at once; the others are queued for the tracer (trace_pass.wgsl).
//
// On a surface of grooves only (nothing above the base, so the proxy is the base plane itself),
// a ray that enters the slab where no feature comes near (an empty cell, or an empty sub-cell of
// a non-empty one) hits the base there: nothing lies above it, and a shadow ray from the base goes up and leaves the slab at once. Such a pixel
// costs one grid lookup, and its result is the one the tracer would give: the same hit point,
// normal, material and shading, computed by the same functions.

// The queue of pixel indices for the second pass, and [0] its length (atomic).
@group(1) @binding(0) var<storage, read_write> queue: array<u32>;
@group(1) @binding(1) var<storage, read_write> queue_info: array<atomic<u32>>;
// Per cell, 8 × 8 sub-cell bits (bit 8·j + i, low word first): set where a feature's footprint
// comes near (crates/groovers-core/src/bake/occupancy.rs).
@group(1) @binding(2) var occupancy_tex: texture_2d<u32>;

// How far inside its cell (as a fraction of the cell) the entry point must lie for the first
// pass to take it: on a cell line the tracer may start in the neighbour, so such points go to it.
const CELL_MARGIN: f32 = 1e-3;

// Whether ray r, coming down from above onto a surface of grooves only, enters the slab (the
// base plane) inside the grid in a cell with no features: then it hits the base at t0.
fn sees_open_base(h: Header, r: Ray, t0: f32) -> bool {
    if (frame.proxy.z != 0.0 || h.h_max > 0.0 || r.d.z >= 0.0) {
        return false;
    }
    let p = ray_at(r, t0).xy;
    let g = p / h.cell;
    let cell = floor(g);
    let inner = g - cell;
    if (any(cell < vec2<f32>(0.0)) || cell.x >= f32(h.nx) || cell.y >= f32(h.ny)
        || any(inner < vec2<f32>(CELL_MARGIN)) || any(inner > vec2<f32>(1.0 - CELL_MARGIN))) {
        return false;
    }
    // A clear bit says that no feature comes within a few ε of the sub-cell: the tracer would
    // find the base at t0 (and an empty cell has no bits).
    let sub = vec2<u32>(clamp(inner * f32(SUB_CELLS), vec2<f32>(0.0), vec2<f32>(f32(SUB_CELLS) - 1.0)));
    let bit = sub.y * SUB_CELLS + sub.x;
    let words = textureLoad(occupancy_tex, vec2<u32>(cell), 0);
    return ((words[bit / 32u] >> (bit % 32u)) & 1u) == 0u;
}

@fragment
fn fs_first(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let r = camera_ray(frag.xy);
    let pixel = vec2<u32>(frag.xy);
    let index = pixel.y * u32(frame.view.x) + pixel.x;
    if (r.o.z > frame.proxy.z && r.d.z >= 0.0) {
        return frame.background;
    }
    let h = load_header();
    // Where the ray meets the proxy: the base plane, on a surface of grooves only.
    let t0 = (frame.proxy.z - r.o.z) / r.d.z;
    if (r.o.z <= frame.proxy.z || !sees_open_base(h, r, t0)) {
        let slot = atomicAdd(&queue_info[0], 1u);
        queue[slot] = index;
        // The trace pass writes this pixel's colour.
        return vec4<f32>(0.0);
    }
    // Exactly the point the tracer finds (pixel.wgsl restarts the ray at the proxy, h = 0).
    let x = vec3<f32>(ray_at(r, t0).xy, frame.proxy.z);
    let n = vec3<f32>(0.0, 0.0, 1.0);
    let m = load_material(h, h.base_material);
    var color = frame.ambient.xyz * m.diffuse;
    let n_lights = min(frame.flags.x, MAX_LIGHTS);
    for (var i = 0u; i < n_lights; i++) {
        let ls = light_sample(i, x);
        if (dot(n, ls.l) > 0.0) {
            color += light_term(m, n, -r.d, ls, frame.lights[i].radiance.xyz);
        }
    }
    write_aovs(index, x, n, t0, h.base_material);
    return vec4<f32>(srgb_encode(color), 1.0);
}
