// lines_pass.wgsl — `render.antialias` = "auto" (paper §4.6), the line-sampled pixels: one
// compute invocation a strip of a queued pixel's square (lines.wgsl), queued by
// auto_classify.wgsl with its area and centroid, each tracing the ray through the centroid with
// the whole tracer and adding its clamped linear colour, weighted by the strip's area, into the
// pixel's accumulator. auto_classify.wgsl marked the pixel AUTO_LINE; auto_resolve.wgsl encodes
// the sum. One invocation a ray, as auto_pass.wgsl traces its samples (a loop of traced rays in
// one invocation gave wrong colours on lavapipe).

// The strips: the pixel's index, then the bits of the strip's area and of its centroid in the
// pixel's square.
@group(1) @binding(0) var<storage, read> line_queue: array<vec4<u32>>;
// [0]: strips queued (which may run past the queue's capacity); [1]: invocations per row of
// the dispatch grid (prepare.wgsl `cs_prepare`).
@group(1) @binding(1) var<storage, read> line_queue_info: array<u32>;
@group(1) @binding(2) var<storage, read_write> accumulator: array<atomic<u32>>;

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_lines(@builtin(global_invocation_id) id: vec3<u32>) {
    // The slot as queued.wgsl numbers a queue's.
    let slot = id.y * line_queue_info[1] + id.x;
    if (slot >= min(line_queue_info[0], arrayLength(&line_queue))) {
        return;
    }
    let entry = line_queue[slot];
    let index = entry.x;
    let part = bitcast<vec3<f32>>(entry.yzw);
    if (part.x == 0.0) {
        return;
    }
    let width = u32(frame.view.x);
    let pixel = vec2<f32>(f32(index % width), f32(index / width));
    let sample = shade_sample(pixel + part.yz, index, false);
    if (sample.hit) {
        accumulate_weighted(index, sample.color, part.x);
    }
}
