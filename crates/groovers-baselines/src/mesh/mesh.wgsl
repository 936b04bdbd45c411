// mesh.wgsl — the real-geometry baseline (issue 4; docs/baselines.md): the surface as a triangle mesh
// (an N × N vertex grid over the plane, z the height at each vertex: vs_mesh, fs_mesh; or a
// triangle list of the solid itself, such as the exact mesh, with a normal and a material per
// triangle: vs_exact, fs_exact), rasterised with a depth buffer. Shaded exactly as the surface
// shaders (groovers-gpu's shared lighting.wgsl, through maps/shade.wgsl), written to the same AOVs.
//
// Normals are per fragment, from the normal map filtered bilinearly: the map holds the exact
// normals of the features (flat per profile edge, sharp at the creases), which per-vertex
// normals of the grid would smear across a triangle on each side of every crease; so the mesh
// is shaded with the same normals as the relief baseline and the two differ only in where
// the surface is. Materials from the material map (nearest texel).
//
// Passes of a frame: one depth-only pass per shadowed directional light into its layer of a
// 2048² shadow map (vs_shadow), a depth pre-pass from the camera (vs_mesh, no fragment stage),
// then the shading pass (vs_mesh + fs_mesh) without a depth attachment, in which a fragment
// shades and writes its AOVs only where its depth is the pre-pass's: storage writes are side
// effects that a late depth test would not stop, so the visibility test is made in the shader.
//
// Shadows: directional lights by their shadow map, compared in fs_mesh with a slope-scaled
// bias; point lights are shaded unshadowed (a cube shadow map per point light is not worth
// it for a baseline; the bench's scenes shadow with directional lights).
//
// The mesh's extent follows docs/semantics.md as the surface shaders do: beyond the
// rectangle lies bare base, so the grid is closed by vertical strips on the rectangle's sides,
// from the edge vertices to h = 0 (the wall that ends a groove running off the edge), walls
// of the base material with the side's axis as normal, and surrounded by a flat ring of base
// at h = 0 (which rays that enter the proxy above a ridge near the edge can reach; it casts
// no shadow); and a pixel whose ray does not cross the proxy (the plane lifted to h_top)
// misses.

struct Mesh {
    // World → light clip space of each shadow-map layer (orthographic; depth 0 nearest the
    // light).
    light_view_proj: array<mat4x4<f32>, MAX_LIGHTS>,
    // Per light: x = its shadow-map layer, −1 for none (a point light, or shadows off).
    layer_of: array<vec4<i32>, MAX_LIGHTS>,
    // Per layer: x: depth bias per unit of tan θ, y: constant depth bias (the layer's depth
    // units: one shadow-map texel's world size over the depth range), z, w: unused.
    bias: array<vec4<f32>, MAX_LIGHTS>,
    // x: the base material (the sides'), y, z, w: unused.
    base: vec4<u32>,
};

@group(0) @binding(8) var<uniform> params: Mesh;
@group(0) @binding(9) var shadow_tex: texture_depth_2d_array;
@group(0) @binding(10) var prepass_depth: texture_depth_2d;

// The shadow-map pass's layer (x), one small buffer per layer.
struct ShadowLayer {
    index: vec4<u32>,
};

@group(0) @binding(11) var<uniform> shadow_layer: ShadowLayer;

// Depths (in [0, 1]) within this of the pre-pass's count as the visible surface.
const DEPTH_TOLERANCE: f32 = 1e-6;
// tan θ is clamped to this in the slope bias, so grazing light cannot push it far.
const MAX_BIAS_SLOPE: f32 = 10.0;

struct MeshVertex {
    // The same vertex shader in the pre-pass and the shading pass, and invariant, so that a
    // fragment's depth in the shading pass is exactly the one in the pre-pass's depth buffer.
    @invariant @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

@vertex
fn vs_mesh(@location(0) position: vec3<f32>) -> MeshVertex {
    return MeshVertex(frame.view_proj * vec4<f32>(position, 1.0), position);
}

// The shadow-map pass of layer shadow_layer.index.x.
@vertex
fn vs_shadow(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return params.light_view_proj[shadow_layer.index.x] * vec4<f32>(position, 1.0);
}

// The geometric (triangle) normal of the fragment being shaded, for the slope bias.
var<private> triangle_normal: vec3<f32>;

// On the rectangle's sides, farther than this from the plane's edge is not a side.
const SIDE_TOLERANCE: f32 = 1e-5;

// Whether the ray crosses the proxy, the rectangle [0, sx] × [0, sy] at h_top (an eye inside
// the slab: always).
fn crosses_proxy(r: Ray) -> bool {
    let h_top = frame.proxy.z;
    if (r.o.z <= h_top) {
        return true;
    }
    if (r.d.z >= 0.0) {
        return false;
    }
    let p = ray_at(r, (h_top - r.o.z) / r.d.z).xy;
    let slack = SIDE_TOLERANCE * max(frame.proxy.x, frame.proxy.y);
    return all(p >= vec2<f32>(-slack)) && all(p <= frame.proxy.xy + slack);
}

// Whether light i is blocked from x by the mesh: its shadow map holds a nearer surface
// (directional lights; point lights are never shadowed here).
fn shadowed(i: u32, x: vec3<f32>, n: vec3<f32>, ls: LightSample) -> bool {
    let layer = params.layer_of[i].x;
    if (layer < 0) {
        return false;
    }
    let c = params.light_view_proj[layer] * vec4<f32>(x, 1.0);
    let dims = textureDimensions(shadow_tex);
    let texel = vec2<f32>(0.5 * c.x + 0.5, 0.5 - 0.5 * c.y) * vec2<f32>(dims);
    // The light's box encloses the mesh, so this is a guard only.
    if (any(texel < vec2<f32>(0.0)) || any(texel >= vec2<f32>(dims))) {
        return false;
    }
    let stored = textureLoad(shadow_tex, vec2<i32>(texel), layer, 0);
    let cos_t = clamp(abs(dot(triangle_normal, ls.l)), 1e-3, 1.0);
    let tan_t = min(sqrt(1.0 - cos_t * cos_t) / cos_t, MAX_BIAS_SLOPE);
    let b = params.bias[layer];
    return c.z - (b.y + b.x * tan_t) > stored;
}

@fragment
fn fs_mesh(v: MeshVertex) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow.
    let g = cross(dpdx(v.world), dpdy(v.world));
    triangle_normal = select(vec3<f32>(0.0, 0.0, 1.0), normalize(g), dot(g, g) > 0.0);
    if (v.clip.z > textureLoad(prepass_depth, vec2<i32>(v.clip.xy), 0) + DEPTH_TOLERANCE) {
        discard;
    }
    let r = camera_ray(v.clip.xy);
    if (!crosses_proxy(r)) {
        discard;
    }
    let x = v.world;
    var n = normal_at(x.xy);
    var material = material_at(x.xy);
    // The rectangle's sides (vertical triangles on its edges) and the base ring beyond.
    let slack = SIDE_TOLERANCE * max(frame.proxy.x, frame.proxy.y);
    let to_side = vec4<f32>(x.x, frame.proxy.x - x.x, x.y, frame.proxy.y - x.y);
    if (any(to_side < vec4<f32>(-slack))) {
        n = vec3<f32>(0.0, 0.0, 1.0);
        material = params.base.x;
    } else if (abs(triangle_normal.z) < 1e-3 && any(to_side <= vec4<f32>(slack))) {
        n = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0),
                   min(to_side.x, to_side.y) <= slack);
        // Facing the viewer, as the surface shaders' walls.
        n = select(n, -n, dot(n, r.d) > 0.0);
        material = params.base.x;
    }
    let color = shade(r, x, n, material);
    // x lies on the pixel's ray, so this is the distance along it (docs/semantics.md, AOV "depth").
    write_aovs(pixel_index(v.clip), x, n, dot(x - r.o, r.d), material);
    return vec4<f32>(srgb_encode(color), 1.0);
}

// A triangle list's vertex: its triangle's normal and material ride along, flat (the same at
// the three vertices of a triangle, which are its own).
struct ExactVertex {
    // Invariant and computed as in vs_mesh, whose depth pre-pass this pass is tested against.
    @invariant @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) @interpolate(flat) normal: vec3<f32>,
    @location(2) @interpolate(flat) material: u32,
};

@vertex
fn vs_exact(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) material: u32,
) -> ExactVertex {
    return ExactVertex(frame.view_proj * vec4<f32>(position, 1.0), position, normal, material);
}

// The shading pass of a triangle list: as fs_mesh, with the triangle's own normal and material
// instead of the maps' (the mesh has its walls, the border walls and the base ring in it).
@fragment
fn fs_exact(v: ExactVertex) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow.
    let g = cross(dpdx(v.world), dpdy(v.world));
    triangle_normal = select(vec3<f32>(0.0, 0.0, 1.0), normalize(g), dot(g, g) > 0.0);
    if (v.clip.z > textureLoad(prepass_depth, vec2<i32>(v.clip.xy), 0) + DEPTH_TOLERANCE) {
        discard;
    }
    let r = camera_ray(v.clip.xy);
    if (!crosses_proxy(r)) {
        discard;
    }
    let x = v.world;
    let color = shade(r, x, v.normal, v.material);
    write_aovs(pixel_index(v.clip), x, v.normal, dot(x - r.o, r.d), v.material);
    return vec4<f32>(srgb_encode(color), 1.0);
}
