// relief.wgsl — the relief-mapping baseline (issue 4; docs/baselines.md): the same surface as a height
// map, ray-marched per pixel as Policarpo & Oliveira, "Real-Time Relief Mapping on Arbitrary
// Polygonal Surfaces" (2005) do, and as Bevy's relief method of parallax_mapping.wgsl does: a
// linear search for the first sample below the height field, then a binary refinement between
// the last sample above and the first below. Self-shadows by a second linear march towards
// each light. Shaded exactly as the surface shaders (groovers-gpu's shared lighting.wgsl, through maps/shade.wgsl), written to the same AOVs.
//
// Spaces: on the plane, texture space is world space (u = x, v = y, h = z), so the camera ray
// of docs/scene-format.md ("camera") is marched as it is. The proxy is the plane lifted to h_max (frame.proxy.z).
//
// Steps: N linear steps split the ray's run through the slab [h_min, h_max] into N equal parts
// (equal in height, since h is linear along the ray). Surface detail thinner than one part,
// (h_max − h_min)/N in height or (h_max − h_min)/(N tan α) across at elevation α, can be
// stepped over, so grazing views need larger N; the cost is linear in N. The M binary steps
// then halve the bracket each: the hit is within (h_max − h_min)/(N 2^(M+1)) of the
// (bilinearly interpolated) height field in height, for M extra samples.

struct Relief {
    // x: h_min, y: h_max, z: shadow ray start offset along the normal, w: shadow height
    // tolerance (world units).
    slab: vec4<f32>,
    // x: linear steps N, y: binary steps M, z, w: unused.
    steps: vec4<u32>,
};

@group(0) @binding(8) var<uniform> relief: Relief;
@group(0) @binding(9) var height_tex: texture_2d<f32>;

// The height field at p: the height map filtered bilinearly (maps.wgsl).
fn height_at(p: vec2<f32>) -> f32 {
    let b = bilinear(p, textureDimensions(height_tex));
    let h00 = textureLoad(height_tex, b.lo, 0).x;
    let h10 = textureLoad(height_tex, vec2<i32>(b.hi.x, b.lo.y), 0).x;
    let h01 = textureLoad(height_tex, vec2<i32>(b.lo.x, b.hi.y), 0).x;
    let h11 = textureLoad(height_tex, b.hi, 0).x;
    return mix(mix(h00, h10, b.w.x), mix(h01, h11, b.w.x), b.w.y);
}

fn below_surface(p: vec3<f32>) -> bool {
    return p.z <= height_at(p.xy);
}

// The ray parameter where r, running from t0 (at h_max or the eye) down to t1 (at h_min),
// first meets the height field.
fn intersect(r: Ray, t0: f32, t1: f32) -> f32 {
    let n = max(relief.steps.x, 1u);
    let dt = (t1 - t0) / f32(n);
    // Linear search: [lo, hi] brackets the first crossing. At t1 the ray is at h_min, below
    // every height, so the bracket always closes.
    var lo = t0;
    var hi = t1;
    for (var k = 0u; k <= n; k++) {
        let t = t0 + dt * f32(k);
        if (below_surface(ray_at(r, t))) {
            hi = t;
            break;
        }
        lo = t;
    }
    // Binary refinement.
    for (var m = 0u; m < relief.steps.y; m++) {
        let mid = 0.5 * (lo + hi);
        if (below_surface(ray_at(r, mid))) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    return 0.5 * (lo + hi);
}

// Whether the height field blocks light i from x: N samples along the ray towards the light,
// from just off the surface until the ray leaves the slab upwards (or reaches a point light).
// A light at or below the horizon is always blocked: downwards the ray meets h_min, solid.
fn shadowed(i: u32, x: vec3<f32>, n: vec3<f32>, ls: LightSample) -> bool {
    let l = ls.l;
    if (l.z <= 0.0) {
        return true;
    }
    let o = x + n * relief.slab.z;
    let t_end = min(ls.dist, (relief.slab.y - o.z) / l.z);
    if (t_end <= 0.0) {
        return false;
    }
    let steps = max(relief.steps.x, 1u);
    let dt = t_end / f32(steps);
    for (var k = 1u; k <= steps; k++) {
        let p = o + l * (dt * f32(k));
        if (p.z < height_at(p.xy) - relief.slab.w) {
            return true;
        }
    }
    return false;
}

@fragment
fn fs_relief(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let r = camera_ray(frag.xy);
    let h_min = relief.slab.x;
    let h_max = relief.slab.y;
    // Enter at the proxy (the plane lifted to h_max); an eye inside the slab starts at itself.
    var t0 = 0.0;
    if (r.o.z > h_max) {
        if (r.d.z >= 0.0) {
            return frame.background;
        }
        t0 = (h_max - r.o.z) / r.d.z;
    }
    if (r.d.z >= 0.0) {
        // An eye inside the slab looking up: a height field lies below it.
        return frame.background;
    }
    let t1 = max((h_min - r.o.z) / r.d.z, t0);
    let t = intersect(r, t0, t1);
    let x = ray_at(r, t);
    let n = normal_at(x.xy);
    let material = material_at(x.xy);
    let color = shade(r, x, n, material);
    write_aovs(pixel_index(frag), x, n, t, material);
    return vec4<f32>(srgb_encode(color), 1.0);
}
