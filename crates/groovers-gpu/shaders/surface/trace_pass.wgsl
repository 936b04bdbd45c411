// trace_pass.wgsl — the second pass: the whole tracer (paper §4.1–§4.4) for the pixels the first
// pass could not finish, one compute invocation a queued pixel.
//
// The first pass (first_pass.wgsl) queues a pixel's index when its ray may meet a feature; this
// pass traces the primary ray through the grid (grid_walk.wgsl), the shadow ray towards each
// light (§4.2's hard shadows, through the same data) and shades. Compacting the hard pixels
// into a queue keeps every SIMD lane of an invocation group busy with real work: on a CPU
// rasteriser (lavapipe) a group costs as much as its slowest lane, and in a fragment pass most
// lanes of a group near a feature would be bare base.

// Bindings 0 and 1, the queue, are queued.wgsl's.
@group(1) @binding(2) var color_out: texture_storage_2d<rgba8unorm, write>;

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_trace(@builtin(global_invocation_id) id: vec3<u32>) {
    let q = queued_pixel(id);
    if (!q.taken) {
        return;
    }
    let index = q.index;
    let pixel = q.pixel;
    // The pixel's centre, as the fragment stage's @builtin(position) gives it.
    let colour = shade_pixel(vec2<f32>(pixel) + vec2<f32>(0.5), index);
    textureStore(color_out, pixel, colour);
}
