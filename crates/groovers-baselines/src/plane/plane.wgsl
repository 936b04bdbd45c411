// plane.wgsl — the textured-plane baseline (issue 4; docs/baselines.md): the plane quad with one RGBA8
// texture sampled per pixel and written out unshaded: what a full-screen pass with one
// texture fetch costs on this adapter, the limit any surface shader is measured against.
// The texture holds sRGB-encoded colour and goes to the colour target as it is. The AOVs are
// written only where asked (mask bits of frame.flags.z, AOV_MATERIAL included): material 0.

@group(0) @binding(5) var color_tex: texture_2d<f32>;
@group(0) @binding(6) var color_sampler: sampler;

struct PlaneVertex {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

@vertex
fn vs_plane(@builtin(vertex_index) index: u32) -> PlaneVertex {
    // The rectangle [0, sx] × [0, sy] at h = 0 (frame.proxy.z), as two triangles.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0));
    let p = vec3<f32>(corners[index] * frame.proxy.xy, frame.proxy.z);
    return PlaneVertex(frame.view_proj * vec4<f32>(p, 1.0), p);
}

@fragment
fn fs_plane(v: PlaneVertex) -> @location(0) vec4<f32> {
    // Row 0 of the texture is the top of the plane (v = sy), as in the maps.
    let uv = vec2<f32>(v.world.x / frame.proxy.x, 1.0 - v.world.y / frame.proxy.y);
    let c = textureSample(color_tex, color_sampler, uv);
    let mask = frame.flags.z;
    if (mask != 0u) {
        let index = pixel_index(v.clip);
        if ((mask & AOV_POSITION) != 0u) {
            out_position[index] = vec4<f32>(v.world, 1.0);
        }
        if ((mask & AOV_NORMAL) != 0u) {
            out_normal[index] = vec4<f32>(0.0, 0.0, 1.0, 1.0);
        }
        if ((mask & AOV_DEPTH) != 0u) {
            let r = camera_ray(v.clip.xy);
            out_depth[index] = dot(v.world - r.o, r.d);
        }
        if ((mask & AOV_MATERIAL) != 0u) {
            out_material[index] = 1;
        }
    }
    return c;
}
