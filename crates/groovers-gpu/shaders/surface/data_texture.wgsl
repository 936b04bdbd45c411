// data_texture.wgsl — the data texture as the exported shader binds it (docs/export.md): an
// rgba32float texture read with textureLoad. The renderer reads the same texels from a storage
// buffer (data_buffer.wgsl).

@group(0) @binding(2) var data_tex: texture_2d<f32>;

// The data texture is always DATA_WIDTH = 2^DATA_WIDTH_LOG2 texels wide (docs/baked-format.md),
// so a texel index becomes coordinates by mask and shift: integer division is slow on some
// targets (lavapipe divides lane by lane).
fn texel(i: u32) -> vec4<f32> {
    let mask = (1u << DATA_WIDTH_LOG2) - 1u;
    return textureLoad(data_tex, vec2<u32>(i & mask, i >> DATA_WIDTH_LOG2), 0);
}
