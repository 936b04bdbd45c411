// auto_pass.wgsl — `render.antialias` = "auto" (paper §4.6), pass 2 of 3: the pixels
// auto_classify.wgsl queued (their footprint meets a feature, a shadow a feature may cast, or
// the plane's outline) supersampled, one compute invocation a sample of a queued pixel (the z
// of the dispatch is the sample), each sample's clamped linear colour added into the pixel's
// accumulator as supersample_pass.wgsl adds it. The mean is auto_resolve.wgsl's.
//
// §4.6's supersampling evaluates "n samples within a parallelogram footprint" and blends them
// with a filter. The footprint parallelogram is the image of the pixel's square in texture
// space, so samples stratified over the square are samples in the footprint; placing them in the
// square itself follows the exact (perspective) footprint rather than its linearisation, and the
// box filter is docs/semantics.md's. The samples are AUTO_SIDE × AUTO_SIDE at the reference's
// own positions: fewer were measured to miss the bars where an edge runs along a pixel row (4 ×
// 4 and 8 × 8 leave the plane's near edge 10–20 levels off; docs/performance.md
// "Antialiasing").
//
// §4.2's line sampling (an isolated feature's visible facets solved in 2D, weighted by their
// projected length) is not built: every queued pixel is sampled as §4.6 samples the
// intersections and special cells.
//
// One invocation a sample, not a loop over a pixel's samples in one invocation: on lavapipe a
// loop of 256 calls of the inlined tracer gave wrong, run-to-run different colours in some
// pixels (not understood; the per-sample dispatch, as the supersampling pass uses, is exact).

@group(1) @binding(0) var<storage, read> queue: array<u32>;
// [0]: queued pixels; [1]: invocations per row of the dispatch grid (prepare.wgsl).
@group(1) @binding(1) var<storage, read> queue_info: array<u32>;
// Per pixel as supersample_pass.wgsl's: three fixed-point colour sums and a hit count, whose
// bit AUTO_QUEUED auto_classify.wgsl set.
@group(1) @binding(2) var<storage, read_write> accumulator: array<atomic<u32>>;

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_auto(@builtin(global_invocation_id) id: vec3<u32>) {
    let slot = id.y * queue_info[1] + id.x;
    if (slot >= queue_info[0]) {
        return;
    }
    let index = queue[slot];
    let width = u32(frame.view.x);
    let pixel = vec2<u32>(index % width, index / width);
    let k = id.z;
    let offset = (vec2<f32>(f32(k % AUTO_SIDE), f32(k / AUTO_SIDE)) + 0.5) / f32(AUTO_SIDE);
    let pos = vec2<f32>(pixel) + offset;
    if (!meets_proxy(camera_ray(pos))) {
        return;
    }
    let s = shade_sample(pos, index, false);
    if (s.hit) {
        let c = clamp(s.color, vec3<f32>(0.0), vec3<f32>(1.0));
        let fixed = vec3<u32>(round(c * f32(ACCUMULATOR_ONE)));
        atomicAdd(&accumulator[4u * index], fixed.x);
        atomicAdd(&accumulator[4u * index + 1u], fixed.y);
        atomicAdd(&accumulator[4u * index + 2u], fixed.z);
        atomicAdd(&accumulator[4u * index + 3u], 1u);
    }
}
