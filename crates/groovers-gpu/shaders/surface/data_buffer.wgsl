// data_buffer.wgsl — the data texture's texels as the renderer binds them: a read-only storage
// buffer holding the texels in order, row after row (docs/baked-format.md), so texel i is
// element i. On lavapipe a buffer element costs a plain load where a texel fetch costs far more
// (frames 10–19 % faster, the same images: docs/performance.md); engines bind the texture
// itself (data_texture.wgsl, the exported shader).

@group(0) @binding(2) var<storage, read> data_texels: array<vec4<f32>>;

fn texel(i: u32) -> vec4<f32> {
    return data_texels[i];
}
