// proxy.wgsl — the proxy geometry both render passes rasterise: the plane's rectangle lifted to
// the highest protrusion h_top (docs/semantics.md "The mesh's extent"), so that every ray that
// can meet the surface enters through it.

@vertex
fn vs_proxy(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    // The plane's proxy: the rectangle [0, sx] × [0, sy] lifted to h_top, as two triangles.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0));
    let c = corners[index] * frame.proxy.xy;
    return frame.view_proj * vec4<f32>(c, frame.proxy.z, 1.0);
}
