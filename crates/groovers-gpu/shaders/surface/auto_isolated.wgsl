// auto_isolated.wgsl — `render.antialias` = "auto" (paper §4.6), after auto_classify.wgsl: how
// each pixel it found to need more than its point sample gets it. A pixel across the plane's
// outline whose footprint on the plane is bare base (marked AUTO_LINE alone by
// auto_classify.wgsl) is one strip, the square's part on the plane (lines.wgsl `proxy_part`),
// whose share the resolve blends with the background. A pixel whose rays see one isolated
// feature's infinite prism (lines.wgsl `line_segment`) is cut into strips. Each strip is queued
// with its area and centroid for lines_pass.wgsl where the queue has room for them, and the
// pixel marked AUTO_QUEUED | AUTO_LINE with the share of its square they cover; any other pixel
// is queued for auto_pass.wgsl's samples and marked AUTO_QUEUED. One invocation a candidate
// pixel (the queue's dispatch, sized by prepare.wgsl `cs_prepare`).

// Bindings 0 and 1, the candidate pixels, are queued.wgsl's.
// The queue of pixel indices for auto_pass.wgsl, and [0] its length (atomic).
@group(1) @binding(2) var<storage, read_write> sample_queue: array<u32>;
@group(1) @binding(3) var<storage, read_write> sample_queue_info: array<atomic<u32>>;
// auto_pass.wgsl's accumulator.
@group(1) @binding(4) var<storage, read_write> accumulator: array<u32>;
// The strips' queue (auto_classify.wgsl has its layout) and [0] its length (atomic).
@group(1) @binding(5) var<storage, read_write> line_queue: array<vec4<u32>>;
@group(1) @binding(6) var<storage, read_write> line_queue_info: array<atomic<u32>>;

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_auto_isolated(@builtin(global_invocation_id) id: vec3<u32>) {
    let q = queued_pixel(id);
    if (!q.taken) {
        return;
    }
    let index = q.index;
    if (accumulator[4u * index + 3u] == AUTO_LINE) {
        let part = proxy_part(q.pixel);
        let covered = clamp(part.x, 0.0, 1.0);
        let mark = AUTO_QUEUED | AUTO_LINE | u32(round(covered * f32(ACCUMULATOR_ONE)));
        if (part.x < LINE_MIN_AREA) {
            accumulator[4u * index + 3u] = mark;
            return;
        }
        let slot = atomicAdd(&line_queue_info[0], 1u);
        if (slot < arrayLength(&line_queue)) {
            let centroid = clamp(part.yz / part.x, vec2<f32>(0.0), vec2<f32>(1.0));
            line_queue[slot] = vec4<u32>(index, bitcast<u32>(covered), bitcast<vec2<u32>>(centroid));
            accumulator[4u * index + 3u] = mark;
            return;
        }
    }
    let h = load_header();
    let seg = line_segment(h, q.pixel);
    if (seg != 0u) {
        let s = load_segment(h, seg - 1u);
        let crossings = pixel_crossings(s, load_profile(s.profile), q.pixel);
        if (!crossings.overflow) {
            let strips = crossings.count + 1u;
            let first = atomicAdd(&line_queue_info[0], strips);
            let room = arrayLength(&line_queue);
            if (first + strips <= room) {
                for (var k = 0u; k < strips; k++) {
                    let part = strip(crossings, k);
                    line_queue[first + k] = vec4<u32>(index, bitcast<vec3<u32>>(part));
                }
                accumulator[4u * index + 3u] = AUTO_QUEUED | AUTO_LINE | ACCUMULATOR_ONE;
                return;
            }
            // No room: the slots taken within the queue are marked empty (a strip of no area),
            // and the pixel is sampled.
            for (var k = first; k < min(first + strips, room); k++) {
                line_queue[k] = vec4<u32>(0u);
            }
        }
    }
    let slot = atomicAdd(&sample_queue_info[0], 1u);
    sample_queue[slot] = index;
    accumulator[4u * index + 3u] = AUTO_QUEUED;
}
