// frame.wgsl — what every renderer's shader shares, the surface shaders and the comparison
// baselines alike: the Frame uniform's type, the camera ray (docs/scene-format.md "camera"),
// the sRGB output of the shading (docs/semantics.md "Shading"), the proxy's vertex stage and the
// AOV outputs.
//
// Not a shader on its own: it comes after the limits that Rust injects (`MAX_LIGHTS`, the AOV
// mask bits: `groovers_gpu::wgsl::limits`), and its includer declares the bindings it names:
// `frame` (the uniform) and `out_position`, `out_normal`, `out_depth`, `out_material` (the AOV
// storage buffers), at the binding numbers of its own layout (`wgsl::FRAME_BINDINGS` holds the
// frame module's standard ones). tests/shaders.rs validates each assembled shader.

struct Light {
    // x: 0 directional, 1 point.
    kind: vec4<f32>,
    // Directional: unit vector towards the light. Point: world position.
    vector: vec4<f32>,
    // Linear RGB colour × intensity.
    radiance: vec4<f32>,
};

struct Frame {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    forward: vec4<f32>,
    right: vec4<f32>,
    up: vec4<f32>,
    // Linear RGB ambient light.
    ambient: vec4<f32>,
    // Linear RGBA background (already sRGB-encoded in xyz for the colour target).
    background: vec4<f32>,
    // x: width, y: height, z: tan(fov/2) (perspective) or ortho_height/2, w: 0 persp, 1 ortho.
    view: vec4<f32>,
    // Proxy plane: x: size u, y: size v, z: h_top (the proxy's height), w: unused.
    proxy: vec4<f32>,
    // x: light count, y: shadows on, z: AOV mask (1 position, 2 normal, 4 depth), w: samples per
    // pixel side (render.antialias; the supersampling pass reads it).
    flags: vec4<u32>,
    lights: array<Light, MAX_LIGHTS>,
};

const INF: f32 = 3.4e38;

struct Ray {
    o: vec3<f32>,
    d: vec3<f32>,
};

fn ray_at(r: Ray, t: f32) -> vec3<f32> {
    return r.o + r.d * t;
}

// The ray through a pixel centre, exactly as docs/scene-format.md ("camera") defines it.
fn camera_ray(pixel: vec2<f32>) -> Ray {
    let r = camera_ray_linear(pixel);
    if (frame.view.w == 0.0) {
        return Ray(r.o, normalize(r.d));
    }
    return r;
}

// `camera_ray` before its direction is normalised: its origin and direction are each linear
// (affine) in the pixel position, which "auto" antialiasing's line sampling relies on
// (lines.wgsl). A perspective camera's origin is the eye, an orthographic one's direction is
// `forward` (a unit vector).
fn camera_ray_linear(pixel: vec2<f32>) -> Ray {
    let size = frame.view.xy;
    let ndc = vec2<f32>(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
    let aspect = size.x / size.y;
    let k = frame.view.z;
    if (frame.view.w == 0.0) {
        let d = frame.forward.xyz + frame.right.xyz * (ndc.x * aspect * k) + frame.up.xyz * (ndc.y * k);
        return Ray(frame.eye.xyz, d);
    }
    let o = frame.eye.xyz + frame.right.xyz * (ndc.x * aspect * k) + frame.up.xyz * (ndc.y * k);
    return Ray(o, frame.forward.xyz);
}

fn srgb_encode(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    return select(1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - 0.055, 12.92 * x, x <= vec3<f32>(0.0031308));
}

@vertex
fn vs_proxy(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    // The plane's proxy: the rectangle [0, sx] × [0, sy] lifted to h_top, as two triangles.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0));
    let c = corners[index] * frame.proxy.xy;
    return frame.view_proj * vec4<f32>(c, frame.proxy.z, 1.0);
}

// The index of a fragment's pixel in the AOV buffers (row-major, row 0 at the top).
fn pixel_index(frag: vec4<f32>) -> u32 {
    let pixel = vec2<u32>(frag.xy);
    return pixel.y * u32(frame.view.x) + pixel.x;
}

// Writes a hit's AOVs (docs/semantics.md "Frames and AOVs"): texture-space position (on the
// plane world space) and 1, world normal and 1, distance from the eye, material index + 1.
fn write_aovs(index: u32, x: vec3<f32>, n: vec3<f32>, t: f32, material: u32) {
    let mask = frame.flags.z;
    if ((mask & AOV_POSITION) != 0u) {
        out_position[index] = vec4<f32>(x, 1.0);
    }
    if ((mask & AOV_NORMAL) != 0u) {
        out_normal[index] = vec4<f32>(n, 1.0);
    }
    if ((mask & AOV_DEPTH) != 0u) {
        out_depth[index] = t;
    }
    out_material[index] = i32(material) + 1;
}
