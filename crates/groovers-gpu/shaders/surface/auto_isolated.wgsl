// auto_isolated.wgsl — `render.antialias` = "auto" (paper §4.6), after auto_tiles.wgsl: how
// each pixel it found to need more than its point sample gets it. A pixel across the plane's
// outline whose footprint on the plane is bare base (marked AUTO_LINE alone by
// auto_classify.wgsl) is one strip, the square's part on the plane (lines.wgsl `proxy_part`),
// whose share the resolve blends with the background. A pixel whose rays see one isolated
// feature's infinite prism (lines.wgsl `line_members`), or those of grooves that meet, end at a
// butt end or run off the plane (meeting.wgsl), is cut into strips or convex regions (those
// past the proxy's sides dropped, their share the background's). Each is queued
// with its area and centroid for lines_pass.wgsl where the queue has room for them, and the
// pixel marked AUTO_QUEUED | AUTO_LINE with the share of its square they cover; a pixel that no
// line cuts keeps its point sample; any other pixel is queued for auto_pass.wgsl's samples and
// marked AUTO_QUEUED. One invocation a candidate pixel (the queue's dispatch, sized by
// prepare.wgsl `cs_prepare`).

// Bindings 0 and 1, the candidate pixels, are queued.wgsl's.
// The queue of pixel indices for auto_pass.wgsl, and [0] its length (atomic).
@group(1) @binding(2) var<storage, read_write> sample_queue: array<u32>;
@group(1) @binding(3) var<storage, read_write> sample_queue_info: array<atomic<u32>>;
// auto_pass.wgsl's accumulator.
@group(1) @binding(4) var<storage, read_write> accumulator: array<u32>;
// The strips' queue (auto_classify.wgsl has its layout) and [0] its length (atomic).
@group(1) @binding(5) var<storage, read_write> line_queue: array<vec4<u32>>;
@group(1) @binding(6) var<storage, read_write> line_queue_info: array<atomic<u32>>;

// Queues pixel `index`'s first `n` strips (area, centroid) for lines_pass.wgsl and marks the
// pixel line-sampled over the share `covered` of its square; false where the queue has no room
// for them all (the slots taken within it are then marked empty: a strip of no area).
fn queue_strips(index: u32, strips: array<vec3<f32>, MAX_LINE_REGIONS>, n: u32,
                covered: f32) -> bool {
    let first = atomicAdd(&line_queue_info[0], n);
    let room = arrayLength(&line_queue);
    if (n > 0u && first + n > room) {
        for (var k = first; k < min(first + n, room); k++) {
            line_queue[k] = vec4<u32>(0u);
        }
        return false;
    }
    for (var k = 0u; k < n; k++) {
        line_queue[first + k] = vec4<u32>(index, bitcast<vec3<u32>>(strips[k]));
    }
    accumulator[4u * index + 3u] = AUTO_QUEUED | AUTO_LINE
        | u32(round(clamp(covered, 0.0, 1.0) * f32(ACCUMULATOR_ONE)));
    return true;
}

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_auto_isolated(@builtin(global_invocation_id) id: vec3<u32>) {
    let q = queued_pixel(id);
    if (!q.taken) {
        return;
    }
    let index = q.index;
    var strips: array<vec3<f32>, MAX_LINE_REGIONS>;
    // Bare base across the outline: one strip, or none where the square is all but off the
    // plane (the pixel is then the background).
    if (accumulator[4u * index + 3u] == AUTO_LINE) {
        let part = proxy_part(pixel_square(q.pixel));
        let centroid = clamp(part.yz / max(part.x, LINE_MIN_AREA), vec2<f32>(0.0), vec2<f32>(1.0));
        strips[0] = vec3<f32>(clamp(part.x, 0.0, 1.0), centroid);
        if (queue_strips(index, strips, select(1u, 0u, part.x < LINE_MIN_AREA), part.x)) {
            return;
        }
    }
    let h = load_header();
    let square = pixel_square(q.pixel);
    let m = line_members(h, square);
    if (m.ok) {
        // The square cut along each member's own lines (lines.wgsl) and, where features meet,
        // along the lines between them (meeting.wgsl).
        // Across the plane's outline the rays past the proxy's sides miss: the regions there
        // are dropped, and the resolve blends the rest of the square with the background.
        var cuts = no_cuts();
        cut_by_members(&cuts, h, m, square);
        let usable = (m.n < 2u && m.n_clips == 0u) || cut_where_meeting(&cuts, h, m, square);
        if (usable && !cuts.overflow) {
            // Uncut, every ray of the pixel sees one facet under one set of lights: the point
            // sample, through the square's centroid, is its one region (and the square lies on
            // the plane: no side of the proxy crosses it).
            if (cuts.n == 0u) {
                return;
            }
            var regions = regions_of(&cuts);
            if (!regions.overflow) {
                var covered = 0.0;
                // The proxy's sides, only where the square may cross them.
                var sides: array<Linear, 4>;
                if (m.outline) {
                    sides = proxy_sides(square);
                }
                for (var k = 0u; k < regions.n; k++) {
                    strips[k] = region_strip(&regions, k);
                    if (m.outline && !on_proxy(sides, strips[k].yz)) {
                        strips[k] = vec3<f32>(0.0);
                    }
                    covered += strips[k].x;
                }
                // The regions of a square on the plane cover it (to rounding).
                if (!m.outline) {
                    covered = 1.0;
                }
                if (queue_strips(index, strips, regions.n, covered)) {
                    return;
                }
            }
        }
    }
    let slot = atomicAdd(&sample_queue_info[0], 1u);
    sample_queue[slot] = index;
    accumulator[4u * index + 3u] = AUTO_QUEUED;
}
