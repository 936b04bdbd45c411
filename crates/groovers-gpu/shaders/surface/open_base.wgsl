// open_base.wgsl — the shortcut the two-pass renderer (first_pass.wgsl) and "auto"
// antialiasing (auto_pass.wgsl) take for a ray that certainly sees bare base, with the result
// the tracer would give: the same hit point, normal, material and shading, computed by the same
// functions.
//
// On a surface of grooves only (nothing above the base, so the proxy is the base plane itself),
// a ray that enters the slab where no feature comes near (an empty cell, or an empty sub-cell of
// a non-empty one) hits the base there: nothing lies above it, and a shadow ray from the base
// goes up and leaves the slab at once. Such a ray costs one grid lookup.
//
// The including pass declares `occupancy_tex`: per cell, 8 × 8 sub-cell bits (bit 8·j + i, low
// word first), set where a feature's footprint comes near (crates/groovers-core/src/bake/
// occupancy.rs).

// How far inside its cell (as a fraction of the cell) the entry point must lie for the shortcut
// to take it: on a cell line the tracer may start in the neighbour, so such rays go to it.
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

// The point where ray r, for which `sees_open_base(h, r, t0)` holds, hits the base: exactly the
// point the tracer finds (pixel.wgsl restarts the ray at the proxy, h = 0).
fn open_base_point(r: Ray, t0: f32) -> vec3<f32> {
    return vec3<f32>(ray_at(r, t0).xy, frame.proxy.z);
}

// The linear colour (before clamping) of ray r's hit at `x` on open base, as pixel.wgsl's
// `shade_sample` shades it: ambient, and every light that faces the base (no shadow ray, as
// there it leaves the slab at once).
fn open_base_color(h: Header, r: Ray, x: vec3<f32>) -> vec3<f32> {
    let n = vec3<f32>(0.0, 0.0, 1.0);
    let m = load_material(h, h.base_material);
    var color = frame.ambient.xyz * m.diffuse;
    let n_lights = frame_light_count();
    for (var i = 0u; i < n_lights; i++) {
        let ls = frame_light(i, x);
        if (dot(n, ls.l) > 0.0) {
            color += light_term(m, n, -r.d, ls, frame.lights[i].radiance.xyz);
        }
    }
    return color;
}
