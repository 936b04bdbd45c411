// auto_pass.wgsl — `render.antialias` = "auto" (paper §4.6), the sampled pixels: those
// auto_classify.wgsl queued for samples (their footprint meets more than one feature's prism, an
// end, a shadow a feature may cast from elsewhere, or the plane's outline) supersampled, one compute invocation a sample of a queued pixel (the z
// of the dispatch is the sample), each sample's clamped linear colour added into the pixel's
// accumulator as supersample_pass.wgsl adds it (accumulate.wgsl). The mean is
// auto_resolve.wgsl's.
//
// §4.6's supersampling evaluates "n samples within a parallelogram footprint" and blends them
// with a filter. The footprint parallelogram is the image of the pixel's square in texture
// space, so samples placed in the square are samples in the footprint; placing them in the
// square itself follows the exact (perspective) footprint rather than its linearisation, and the
// box filter is docs/semantics.md's. The samples are AUTO_SAMPLES of the reference's 16 × 16
// positions, four in every row and column (AUTO_PATTERN, crates/groovers-gpu/src/
// auto_pattern.rs): along rows and columns they split an edge's pixel exactly as the reference
// does, and at any angle within 4.3 % of it. A regular grid of as few samples was measured to
// miss the bars where an edge runs along a pixel row (4 × 4 and 8 × 8 leave the plane's near
// edge 10–20 levels off; docs/performance.md "Antialiasing").
//
// The pixels of an isolated feature are line-sampled instead (lines.wgsl, lines_pass.wgsl);
// these are sampled as §4.6 samples the intersections and special cells.
//
// A sample ray that certainly sees bare base (open_base.wgsl: on a surface of grooves only, it
// enters the slab in an empty sub-cell) is shaded by the first pass's shortcut, which gives what
// the tracer would: the queued pixels along the plane's outline, and the bare parts of those
// near a feature, cost a grid lookup a sample instead of a traced ray.
//
// One invocation a sample, not a loop over a pixel's samples in one invocation: on lavapipe a
// loop of 256 calls of the inlined tracer gave wrong, run-to-run different colours in some
// pixels (not understood; the per-sample dispatch, as the supersampling pass uses, is exact).

// Bindings 0 and 1, the queue, are queued.wgsl's.
// Per pixel as supersample_pass.wgsl's: three fixed-point colour sums and a hit count, whose
// bit AUTO_QUEUED auto_classify.wgsl set.
@group(1) @binding(2) var<storage, read_write> accumulator: array<atomic<u32>>;
// The occupancy bits, as first_pass.wgsl reads them (open_base.wgsl).
@group(1) @binding(3) var occupancy_tex: texture_2d<u32>;

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_auto(@builtin(global_invocation_id) id: vec3<u32>) {
    let q = queued_pixel(id);
    if (!q.taken) {
        return;
    }
    let index = q.index;
    let pixel = q.pixel;
    var pattern = AUTO_PATTERN;
    let at = pattern[id.z];
    let offset = (vec2<f32>(f32(at % REFERENCE_SIDE), f32(at / REFERENCE_SIDE)) + 0.5)
        / f32(REFERENCE_SIDE);
    let pos = vec2<f32>(pixel) + offset;
    let r = camera_ray(pos);
    if (!meets_proxy(r)) {
        return;
    }
    let h = load_header();
    let t0 = (frame.proxy.z - r.o.z) / r.d.z;
    var hit = true;
    var color: vec3<f32>;
    if (r.o.z > frame.proxy.z && sees_open_base(h, r, t0)) {
        color = open_base_color(h, r, open_base_point(r, t0));
    } else {
        let s = shade_sample(pos, index, false);
        hit = s.hit;
        color = s.color;
    }
    if (hit) {
        accumulate(index, color);
    }
}
