// trace_pass.wgsl — the second pass: the whole tracer (paper §4.1–§4.4) for the pixels the first
// pass could not finish, one compute invocation a queued pixel.
//
// The first pass (first_pass.wgsl) queues a pixel's index when its ray may meet a feature; this
// pass traces the primary ray through the grid (grid_walk.wgsl), the shadow ray towards each
// light (§4.2's hard shadows, through the same data) and shades. Compacting the hard pixels
// into a queue keeps every SIMD lane of an invocation group busy with real work: on a CPU
// rasteriser (lavapipe) a group costs as much as its slowest lane, and in a fragment pass most
// lanes of a group near a feature would be bare base.

@group(1) @binding(0) var<storage, read> queue: array<u32>;
// [0]: queued pixels; [1]: invocations per row of the dispatch grid (first_pass.wgsl).
@group(1) @binding(1) var<storage, read> queue_info: array<u32>;
@group(1) @binding(2) var color_out: texture_storage_2d<rgba8unorm, write>;

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_trace(@builtin(global_invocation_id) id: vec3<u32>) {
    let slot = id.y * queue_info[1] + id.x;
    if (slot >= queue_info[0]) {
        return;
    }
    let index = queue[slot];
    let width = u32(frame.view.x);
    let pixel = vec2<u32>(index % width, index / width);
    // The pixel's centre, as the fragment stage's @builtin(position) gives it.
    let colour = shade_pixel(vec2<f32>(pixel) + vec2<f32>(0.5), index);
    textureStore(color_out, pixel, colour);
}
