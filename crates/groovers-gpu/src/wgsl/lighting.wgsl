// lighting.wgsl — the Blinn-Phong lighting of docs/semantics.md "Shading", shared by every
// renderer: a material's parameters, a light as seen from a point, and one light's term. Each
// includer composes them (ambient·diffuse, plus light_term for every light with n·l > 0 that
// is not shadowed) with its own materials and shadow test. Needs frame.wgsl.

// A material's Blinn-Phong parameters.
struct Material {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    shininess: f32,
};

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
