// maps.wgsl — reading the maps that groovers_core::maps::bake_maps bakes (normal and
// material; relief.wgsl adds the height map): texel (i, j) of a W × H map holds the surface at
// its centre, u = (i + ½)·sx/W, v = sy − (j + ½)·sy/H (row 0 at the top of the image).
//
// Assembled after groovers-gpu's shared frame.wgsl and lighting.wgsl (it reads the plane's size from frame.proxy.xy). The
// maps are 32-bit float textures, which are not filterable everywhere, so they are read with
// textureLoad and filtered here: bilinearly from the 4 nearest texel centres (heights,
// normals), or nearest (materials). Outside the texel centres' rectangle the edge texels
// continue (clamp to edge).
//
// Bindings of group 0: 6 the normal map (xyz: tangent-space unit normal; on the plane, world
// space), 7 the material map (material index).

@group(0) @binding(6) var normal_tex: texture_2d<f32>;
@group(0) @binding(7) var material_tex: texture_2d<u32>;

// Continuous texel coordinates of texture-space point p on a map of `dims` texels: texel
// (i, j) spans [i, i + 1] × [j, j + 1], its centre at (i + ½, j + ½).
fn map_coords(p: vec2<f32>, dims: vec2<u32>) -> vec2<f32> {
    let d = vec2<f32>(dims);
    let c = vec2<f32>(p.x / frame.proxy.x * d.x, (frame.proxy.y - p.y) / frame.proxy.y * d.y);
    // Far outside the map every texel index clamps to the edge anyway; keep the float to int
    // conversions below in range.
    return clamp(c, vec2<f32>(-1.0), d + 1.0);
}

// The four texels around p and the weights between them.
struct Bilinear {
    lo: vec2<i32>,
    hi: vec2<i32>,
    w: vec2<f32>,
};

fn bilinear(p: vec2<f32>, dims: vec2<u32>) -> Bilinear {
    let f = map_coords(p, dims) - 0.5;
    let f0 = floor(f);
    let last = vec2<i32>(dims) - 1;
    let i0 = vec2<i32>(f0);
    return Bilinear(clamp(i0, vec2<i32>(0), last), clamp(i0 + 1, vec2<i32>(0), last), f - f0);
}

// The texel holding p (nearest).
fn nearest(p: vec2<f32>, dims: vec2<u32>) -> vec2<i32> {
    return clamp(vec2<i32>(floor(map_coords(p, dims))), vec2<i32>(0), vec2<i32>(dims) - 1);
}

// The unit normal at p: the normal map filtered bilinearly, renormalised (where the four
// texels' normals cancel out, the nearest texel's).
fn normal_at(p: vec2<f32>) -> vec3<f32> {
    let dims = textureDimensions(normal_tex);
    let b = bilinear(p, dims);
    let n00 = textureLoad(normal_tex, b.lo, 0).xyz;
    let n10 = textureLoad(normal_tex, vec2<i32>(b.hi.x, b.lo.y), 0).xyz;
    let n01 = textureLoad(normal_tex, vec2<i32>(b.lo.x, b.hi.y), 0).xyz;
    let n11 = textureLoad(normal_tex, b.hi, 0).xyz;
    let n = mix(mix(n00, n10, b.w.x), mix(n01, n11, b.w.x), b.w.y);
    if (dot(n, n) < 1e-12) {
        return normalize(textureLoad(normal_tex, nearest(p, dims), 0).xyz);
    }
    return normalize(n);
}

// The material index at p (nearest texel).
fn material_at(p: vec2<f32>) -> u32 {
    return textureLoad(material_tex, nearest(p, textureDimensions(material_tex)), 0).x;
}
