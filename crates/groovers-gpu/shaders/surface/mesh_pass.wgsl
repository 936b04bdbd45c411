// mesh_pass.wgsl — features on a mesh with UVs (paper §3): the proxy is the mesh's shell, the
// mesh pushed out by the highest protrusion, and each of its fragments traces texture space as
// on a plane, in the fragment's tangent frame (the paper's local-planarity assumption).
//
// Three passes over the shell (crates/groovers-gpu/src/mesh_render.rs):
// 1. its back faces (`fs_shell_exit`): the distance along each pixel's ray to where the ray
//    leaves the shell, nearest first;
// 2. its front faces, depth only: the nearest entry of each pixel;
// 3. its front faces again (`fs_mesh`): the nearest entry of each pixel traces. A ray that
//    leaves the shell before it meets the surface is discarded (beyond the paper, which has
//    no silhouettes): protrusions stand out of the outline and grooves notch it.

@group(1) @binding(0) var entry_depth: texture_depth_2d;
@group(1) @binding(1) var exit_distance: texture_2d<f32>;
// xy: the band whose u wraps around the mesh, (period, v_max) (Mesh::uv_wrap; 0: none).
@group(1) @binding(2) var<uniform> mesh_wrap: vec4<f32>;

// A shell fragment whose depth lies farther than this behind its pixel's nearest entry is not
// that entry. Both passes compute the position alike (`@invariant`), so this is a guard only.
const ENTRY_DEPTH_TOLERANCE: f32 = 1e-7;
// What the exit pass clears to: no back face behind the pixel (an open mesh seen from its
// front), so nothing bounds the ray but the slab.
const NO_EXIT: f32 = 1e30;

struct ShellVertex {
    @invariant @builtin(position) clip: vec4<f32>,
    // World position on the shell.
    @location(0) world: vec3<f32>,
    // World unit normal of the mesh.
    @location(1) normal: vec3<f32>,
    // MikkTSpace tangent along +u and the bitangent's sign: B = w·(N × T).
    @location(2) tangent: vec4<f32>,
    // Texture coordinates of the surface point below this shell point.
    @location(3) uv: vec2<f32>,
    // |∂P/∂u|, |∂P/∂v| and the height scale (their mean) at the vertex.
    @location(4) scale: vec3<f32>,
};

@vertex
fn vs_shell(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) scale: vec3<f32>,
    // The shell's direction at the vertex: one height unit of offset along it moves every face
    // that meets here by one unit along its own normal (so the shell has no cracks at edges).
    @location(5) push: vec3<f32>,
) -> ShellVertex {
    let lift = scale.z * frame.proxy.z;
    let world = position + push * lift;
    // Where `push` leans off the normal (a box's corner), the shell's vertex lies beside the
    // point above the mesh's: its texture coordinates move by the lean, so that each shell
    // point keeps the (u, v) of the surface point below it.
    let bitangent = select(-1.0, 1.0, tangent.w >= 0.0) * cross(normal, tangent.xyz);
    let shell_uv = uv + lift * vec2<f32>(dot(push, tangent.xyz), dot(push, bitangent)) / scale.xy;
    return ShellVertex(frame.view_proj * vec4<f32>(world, 1.0), world, normal, tangent, shell_uv,
                       scale);
}

// Pass 1: the distance along the pixel's ray to this back face.
@fragment
fn fs_shell_exit(v: ShellVertex) -> @location(0) vec4<f32> {
    let r = camera_ray(v.clip.xy);
    return vec4<f32>(dot(v.world - r.o, r.d), 0.0, 0.0, 0.0);
}

// Pass 3: the pixel's nearest entry into the shell, traced.
@fragment
fn fs_mesh(v: ShellVertex) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(v.clip.xy);
    if (v.clip.z > textureLoad(entry_depth, pixel, 0) + ENTRY_DEPTH_TOLERANCE) {
        discard;
    }
    let eye_ray = camera_ray(v.clip.xy);
    // The interpolated frame, orthonormal again.
    let n = normalize(v.normal);
    let t = normalize(v.tangent.xyz - n * dot(n, v.tangent.xyz));
    let b = select(-1.0, 1.0, v.tangent.w >= 0.0) * cross(n, t);
    let local = Local(false, v.world, vec3<f32>(v.uv, frame.proxy.z), t, b, n, v.scale,
                      mesh_wrap.xy);
    let d = texture_direction(local, eye_ray.d);
    let k = length(d);
    let r = Ray(local.tex, d / k);
    if (r.d.z >= 0.0) {
        // Grazing the shell outwards (interpolated normals): nothing below to meet.
        discard;
    }
    let h = load_header();
    let t0 = dot(v.world - eye_ray.o, eye_ray.d);
    // Below h_min everything is solid; the ray leaves the shell at its exit.
    let exit = textureLoad(exit_distance, pixel, 0).x;
    let t_end = min((h.h_min - r.o.z) / r.d.z + 2.0 * past_floor(h, r), (exit - t0) * k);
    let s = shade_ray(h, eye_ray.d, r, t0, 1.0 / k, t_end, local, pixel_index(v.clip), true);
    if (!s.hit) {
        discard;
    }
    return vec4<f32>(srgb_encode(s.color), 1.0);
}
