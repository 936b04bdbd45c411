// supersample_pass.wgsl — antialiasing by brute force (`render.antialias` = n), pass 1 of 2:
// every ray of every pixel's n × n stratified samples, one compute invocation a ray (the z of
// the dispatch is the sample), each sample's clamped linear colour added into the pixel's
// accumulator. The mean, and its encoding, are supersample_resolve.wgsl's.
//
// The reference of docs/semantics.md "Antialiasing": sample (a, b) of pixel (i, j) lies at
// (i + (a + ½)/n, j + (b + ½)/n) in pixel units and is clamped to [0, 1] in linear RGB before
// the box filter's mean. The pass covers the whole image, not the proxy's rasterisation: a pixel
// whose centre misses the proxy may still have samples on it, so each sample asks `meets_proxy` (pixel.wgsl).
// The AOVs stay point-sampled at the centre: for odd n the centre is a sample; for even n one
// more z slice traces the centre for them alone.

// Per pixel: the sum of its hit samples' clamped linear RGB in fixed point (× ACCUMULATOR_ONE),
// and how many samples hit. Integer sums, so the order of the atomic adds cannot change them.
@group(1) @binding(0) var<storage, read_write> accumulator: array<atomic<u32>>;

@compute @workgroup_size(SUPERSAMPLE_GROUP_SIDE, SUPERSAMPLE_GROUP_SIDE, 1)
fn cs_supersample(@builtin(global_invocation_id) id: vec3<u32>) {
    let width = u32(frame.view.x);
    if (id.x >= width || id.y >= u32(frame.view.y)) {
        return;
    }
    let index = id.y * width + id.x;
    let n = max(frame.flags.w, 1u);
    let count = n * n;
    let k = id.z;
    // Which slice writes the AOVs: the centre sample for odd n, slice n² for even n.
    let centre_at = select(count, count / 2u, (n & 1u) == 1u);
    var offset = vec2<f32>(0.5);
    if (k < count) {
        offset = (vec2<f32>(f32(k % n), f32(k / n)) + 0.5) / f32(n);
    }
    let pos = vec2<f32>(id.xy) + offset;
    if (!meets_proxy(camera_ray(pos))) {
        return;
    }
    let s = shade_sample(pos, index, k == centre_at);
    if (k < count && s.hit) {
        accumulate(index, s.color);
    }
}
