// first_pass.wgsl — the first pass: the proxy rasterised, and every pixel whose ray certainly
// sees bare base finished at once by open_base.wgsl's shortcut; the others are queued for the
// tracer (trace_pass.wgsl).

// The queue of pixel indices for the second pass, and [0] its length (atomic).
@group(1) @binding(0) var<storage, read_write> queue: array<u32>;
@group(1) @binding(1) var<storage, read_write> queue_info: array<atomic<u32>>;
// Per cell, 8 × 8 sub-cell bits (bit 8·j + i, low word first): set where a feature's footprint
// comes near (crates/groovers-core/src/bake/occupancy.rs).
@group(1) @binding(2) var occupancy_tex: texture_2d<u32>;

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
    let x = open_base_point(r, t0);
    let color = open_base_color(h, r, x);
    if (AOVS) {
        write_aovs(index, x, vec3<f32>(0.0, 0.0, 1.0), t0, h.base_material);
    }
    return vec4<f32>(srgb_encode(color), 1.0);
}
