// auto_resolve.wgsl — `render.antialias` = "auto", the last pass: each queued pixel's mean over
// its AUTO_SAMPLES samples (auto_pass.wgsl summed the hits), or over its strips (lines_pass.wgsl
// summed them weighted), sRGB-encoded into the colour target (`resolve_samples`, samples.wgsl).
// The pixels auto_classify.wgsl did not queue keep the point-sampled colour the first pass gave
// them. One workgroup a block of pixels `cs_auto_blocks` listed: no pixel of the others is
// queued.

@group(1) @binding(0) var<storage, read_write> accumulator: array<u32>;
@group(1) @binding(1) var color_out: texture_storage_2d<rgba8unorm, write>;
// The listed blocks and [0] their count, [1] workgroups a row of the dispatch
// (auto_classify.wgsl has their layout).
@group(1) @binding(2) var<storage, read> blocks: array<u32>;
@group(1) @binding(3) var<storage, read> blocks_info: array<u32>;

@compute @workgroup_size(SUPERSAMPLE_GROUP_SIDE, SUPERSAMPLE_GROUP_SIDE, 1)
fn cs_auto_resolve(@builtin(workgroup_id) group: vec3<u32>,
                   @builtin(local_invocation_id) local: vec3<u32>) {
    let block = blocks[group.y * blocks_info[1] + group.x];
    let id = block_pixel(block, local.xy);
    let width = u32(frame.view.x);
    if (id.x >= width || id.y >= u32(frame.view.y)) {
        return;
    }
    let index = id.y * width + id.x;
    let counted = accumulator[4u * index + 3u];
    if ((counted & AUTO_QUEUED) == 0u) {
        return;
    }
    let sums = vec3<u32>(accumulator[4u * index], accumulator[4u * index + 1u],
                         accumulator[4u * index + 2u]);
    let hits = vec3<f32>(sums) / f32(ACCUMULATOR_ONE);
    // A line-sampled pixel's sums are already its strips' weighted sum, over the share of its
    // square on the plane that auto_classify.wgsl kept below the flags (all of it, but across
    // the outline); the rest is background, as a sample's miss is.
    if ((counted & AUTO_LINE) != 0u) {
        let covered = f32(counted & ~(AUTO_QUEUED | AUTO_LINE)) / f32(ACCUMULATOR_ONE);
        textureStore(color_out, id.xy, resolve_samples(hits, covered, 1.0));
        return;
    }
    let hit_count = f32(counted & ~AUTO_QUEUED);
    textureStore(color_out, id.xy, resolve_samples(hits, hit_count, f32(AUTO_SAMPLES)));
}
