// shading.wgsl — the camera ray of a pixel and Blinn-Phong shading (docs/semantics.md
// "Shading"), shared by both passes.

// ---------------------------------------------------------------------------------------------
// Camera, shading, output

// The ray through a pixel centre, exactly as DESIGN §2 defines it.
fn camera_ray(pixel: vec2<f32>) -> Ray {
    let size = frame.view.xy;
    let ndc = vec2<f32>(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
    let aspect = size.x / size.y;
    let k = frame.view.z;
    if (frame.view.w == 0.0) {
        let d = frame.forward.xyz + frame.right.xyz * (ndc.x * aspect * k) + frame.up.xyz * (ndc.y * k);
        return Ray(frame.eye.xyz, normalize(d));
    }
    let o = frame.eye.xyz + frame.right.xyz * (ndc.x * aspect * k) + frame.up.xyz * (ndc.y * k);
    return Ray(o, frame.forward.xyz);
}

fn srgb_encode(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    return select(1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - 0.055, 12.92 * x, x <= vec3<f32>(0.0031308));
}

// A material's Blinn-Phong parameters.
struct Material {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    shininess: f32,
};

fn load_material(h: Header, m: u32) -> Material {
    let m0 = texel(h.materials_at + 2u * m);
    let m1 = texel(h.materials_at + 2u * m + 1u);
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

// One light's Blinn-Phong term (DESIGN §3 "Shading"), for n·l > 0.
fn light_term(m: Material, n: vec3<f32>, v: vec3<f32>, ls: LightSample, radiance: vec3<f32>) -> vec3<f32> {
    let half_vec = normalize(ls.l + v);
    let n_dot_h = max(dot(n, half_vec), 0.0);
    // 0^0 = 1 (DESIGN §2); WGSL's pow is undefined at 0.
    var spec = 1.0;
    if (m.shininess > 0.0) {
        spec = select(0.0, pow(n_dot_h, m.shininess), n_dot_h > 0.0);
    }
    return radiance * ls.scale * (m.diffuse * dot(n, ls.l) + m.specular * spec);
}
