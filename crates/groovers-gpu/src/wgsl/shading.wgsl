// shading.wgsl — the shading of docs/semantics.md "Shading" for shaders that shade from a
// material table (the relief and real-geometry baselines): the Blinn-Phong lighting of
// the surface shaders (shaders/surface/shading.wgsl).
//
// Assembled after frame.wgsl (`groovers_gpu::wgsl::SHADING`). `Material`, `LightSample`,
// `light_sample` and `light_term` are verbatim copies of the surface shaders' (checked by the test
// `shared_wgsl_matches_the_surface_shaders`); `shade` composes them as their pixel.wgsl does:
// ambient·diffuse, plus light_term for every light with n·l > 0 that is not shadowed. Each
// includer defines `shadowed(i, x, n, ls)`, its own shadow test of light i.
//
// Binding 5 of group 0: the materials, two texels each as in the data texture of groovers
// (docs/baked-format.md): (diffuse, shininess), (specular, 0).

@group(0) @binding(5) var<storage, read> materials: array<vec4<f32>>;

// A material's Blinn-Phong parameters.
struct Material {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    shininess: f32,
};

fn load_baseline_material(m: u32) -> Material {
    let m0 = materials[2u * m];
    let m1 = materials[2u * m + 1u];
    return Material(m0.xyz, m1.xyz, m0.w);
}

// Light i as seen from x: unit vector towards it, 1/d² scale (1 for directional lights) and
// distance (INF for directional lights).
struct LightSample {
    l: vec3<f32>,
    scale: f32,
    dist: f32,
};

fn light_sample(i: u32, x: vec3<f32>) -> LightSample {
    let light = frame.lights[i];
    if (light.kind.x == 1.0) {
        let to = light.vector.xyz - x;
        let dist = length(to);
        return LightSample(to / dist, 1.0 / (dist * dist), dist);
    }
    return LightSample(light.vector.xyz, 1.0, INF);
}

// One light's Blinn-Phong term (docs/semantics.md "Shading"), for n·l > 0.
fn light_term(m: Material, n: vec3<f32>, v: vec3<f32>, ls: LightSample, radiance: vec3<f32>) -> vec3<f32> {
    let half_vec = normalize(ls.l + v);
    let n_dot_h = max(dot(n, half_vec), 0.0);
    // 0^0 = 1 (docs/semantics.md "Shading"); WGSL's pow is undefined at 0.
    var spec = 1.0;
    if (m.shininess > 0.0) {
        spec = select(0.0, pow(n_dot_h, m.shininess), n_dot_h > 0.0);
    }
    return radiance * ls.scale * (m.diffuse * dot(n, ls.l) + m.specular * spec);
}

// Linear RGB seen along r at x (unit normal n, material index `material`).
fn shade(r: Ray, x: vec3<f32>, n: vec3<f32>, material: u32) -> vec3<f32> {
    let m = load_baseline_material(material);
    var color = frame.ambient.xyz * m.diffuse;
    let n_lights = min(frame.flags.x, MAX_LIGHTS);
    for (var i = 0u; i < n_lights; i++) {
        let ls = light_sample(i, x);
        if (dot(n, ls.l) <= 0.0) {
            continue;
        }
        if (frame.flags.y != 0u && shadowed(i, x, n, ls)) {
            continue;
        }
        color += light_term(m, n, -r.d, ls, frame.lights[i].radiance.xyz);
    }
    return color;
}
