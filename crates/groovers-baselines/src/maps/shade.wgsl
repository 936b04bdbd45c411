// shade.wgsl — shading from a material table, for the relief and real-geometry baselines:
// binding 5 of group 0 holds the materials, two texels each as in groovers' data texture
// (docs/baked-format.md): (diffuse, shininess), (specular, 0). `shade` composes groovers-gpu's
// shared lighting (wgsl::LIGHTING) as the surface shaders' pixel.wgsl does; each includer
// defines `shadowed(i, x, n, ls)`, its own shadow test of light i.

@group(0) @binding(5) var<storage, read> materials: array<vec4<f32>>;

fn load_baseline_material(m: u32) -> Material {
    let m0 = materials[2u * m];
    let m1 = materials[2u * m + 1u];
    return Material(m0.xyz, m1.xyz, m0.w);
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
