// lines_pass.wgsl — `render.antialias` = "auto" (paper §4.6), the line-sampled pixels: one
// compute invocation a strip of a queued pixel's square (the z of the dispatch is the strip,
// lines.wgsl), each tracing the ray through its strip's centroid with the whole tracer and
// adding its clamped linear colour, weighted by the strip's area, into the pixel's accumulator.
// auto_classify.wgsl queued the pixel and marked it AUTO_LINE; auto_resolve.wgsl encodes the
// sum. One invocation a ray, as auto_pass.wgsl traces its samples (a loop of traced rays in one
// invocation gave wrong colours on lavapipe).

// Bindings 0 and 1, the queue of line-sampled pixels, are queued.wgsl's.
@group(1) @binding(2) var<storage, read_write> accumulator: array<atomic<u32>>;
// Per slot of the queue, the segment whose prism the pixel sees (auto_classify.wgsl).
@group(1) @binding(3) var<storage, read> line_segments: array<u32>;

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_lines(@builtin(global_invocation_id) id: vec3<u32>) {
    let q = queued_pixel(id);
    if (!q.taken) {
        return;
    }
    let h = load_header();
    let s = load_segment(h, line_segments[q.slot]);
    let crossings = pixel_crossings(s, load_profile(s.profile), q.pixel);
    if (id.z > crossings.count) {
        return;
    }
    let part = strip(crossings, id.z);
    if (part.x == 0.0) {
        return;
    }
    let sample = shade_sample(vec2<f32>(q.pixel) + part.yz, q.index, false);
    if (sample.hit) {
        accumulate_weighted(q.index, sample.color, part.x);
    }
}
