// supersample_resolve.wgsl — antialiasing by brute force, pass 2 of 2: each pixel's mean over its
// n × n samples (supersample_pass.wgsl summed the hits; every miss counts the background's
// clamped linear colour and alpha), sRGB-encoded into the colour target (`resolve_samples`,
// samples.wgsl).

@group(1) @binding(0) var<storage, read_write> accumulator: array<u32>;
@group(1) @binding(1) var color_out: texture_storage_2d<rgba8unorm, write>;

@compute @workgroup_size(SUPERSAMPLE_GROUP_SIDE, SUPERSAMPLE_GROUP_SIDE, 1)
fn cs_resolve(@builtin(global_invocation_id) id: vec3<u32>) {
    let width = u32(frame.view.x);
    if (id.x >= width || id.y >= u32(frame.view.y)) {
        return;
    }
    let index = id.y * width + id.x;
    let n = max(frame.flags.w, 1u);
    let count = f32(n * n);
    let hit_count = accumulator[4u * index + 3u];
    let sums = vec3<u32>(accumulator[4u * index], accumulator[4u * index + 1u],
                         accumulator[4u * index + 2u]);
    let hits = vec3<f32>(sums) / f32(ACCUMULATOR_ONE);
    textureStore(color_out, id.xy, resolve_samples(hits, f32(hit_count), count));
}
