// full_pass.wgsl — the one-pass renderer: every pixel of the proxy traced whole in the fragment
// stage. Used where features cover most of the view's surface (the first pass would queue
// nearly every pixel, and on a CPU rasteriser the fragment stage traces dense pixels faster
// than the compute queue does: docs/performance.md).

@fragment
fn fs_full(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return shade_pixel(frag.xy, pixel_index(frag));
}
