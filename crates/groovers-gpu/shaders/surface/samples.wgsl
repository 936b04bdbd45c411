// samples.wgsl — what the antialiasing passes share (supersample_pass.wgsl,
// supersample_resolve.wgsl, auto_pass.wgsl): which sample rays meet the plane, and the box
// filter's mean of a pixel's samples (docs/semantics.md "Antialiasing").

// Whether the ray meets the proxy (the plane lifted to h_top) in front of its origin: the
// pixels the one-pass renderer's rasterised proxy covers (frame.wgsl `vs_proxy`).
fn meets_proxy(r: Ray) -> bool {
    if (r.d.z == 0.0) {
        return false;
    }
    let t = (frame.proxy.z - r.o.z) / r.d.z;
    let p = ray_at(r, t).xy;
    return t > 0.0 && all(p >= vec2<f32>(0.0)) && all(p <= frame.proxy.xy);
}

// The inverse of `srgb_encode` (frame.wgsl): the frame holds the background sRGB-encoded.
fn srgb_decode(c: vec3<f32>) -> vec3<f32> {
    return select(pow((c + 0.055) / 1.055, vec3<f32>(2.4)), c / 12.92, c <= vec3<f32>(0.04045));
}

// A pixel's colour from its `count` samples, of which `hit_count` hit with these summed clamped
// linear RGB `hits`: each miss counts the background's clamped linear colour and alpha, the
// mean is sRGB-encoded. A pixel none of whose samples hit is the background, as point sampling
// gives it.
fn resolve_samples(hits: vec3<f32>, hit_count: f32, count: f32) -> vec4<f32> {
    if (hit_count <= 0.0) {
        return frame.background;
    }
    let misses = count - hit_count;
    let background = clamp(srgb_decode(frame.background.xyz), vec3<f32>(0.0), vec3<f32>(1.0));
    let rgb = (hits + misses * background) / count;
    let alpha = (hit_count + misses * frame.background.w) / count;
    return vec4<f32>(srgb_encode(rgb), alpha);
}
