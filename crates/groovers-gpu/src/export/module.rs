//! The exported shader: the one-pass renderer ([`crate::shaders::full_pass_on_textures`]) as one
//! self-contained WGSL module, its prelude constants included, after a header that tells an
//! engine what to bind and set (the same facts the manifest lists, docs/export.md).

use crate::shaders;

/// The vertex entry point: the plane's proxy, six vertices from `@builtin(vertex_index)`.
pub const VERTEX_ENTRY: &str = "vs_proxy";
/// The fragment entry point: one pixel traced whole, its colour sRGB-encoded.
pub const FRAGMENT_ENTRY: &str = "fs_full";
/// Vertices of the draw call: the proxy's two triangles (a triangle list, no vertex buffer).
pub const PROXY_VERTICES: u32 = 6;

const HEADER: &str = "\
// groovers.wgsl — path-based surface detail (Bosch & Patow, \"Real-Time Path-Based Surface
// Detail\"), exported by `groovers export`: the one-pass renderer, every pixel of the plane's
// proxy ray-traced whole in the fragment stage. Self-contained: the constants below the header
// are the values the baked textures were made for. manifest.json beside this file lists the
// same interface with byte offsets (docs/export.md).
//
// Bind, all in group 0:
//   0 frame         uniform Frame (below): camera, lights, image size, proxy, flags
//   1 grid_tex      texture_2d<u32>, rgba32uint, grid.bin (one texel a cell)
//   2 data_tex      texture_2d<f32>, rgba32float, data.bin, read with textureLoad (no sampler,
//                   not filterable)
//   3 out_position  storage read_write array<vec4<f32>>  one element a pixel, row-major
//   4 out_normal    storage read_write array<vec4<f32>>  (AOVs: written only where
//   5 out_depth     storage read_write array<f32>         frame.flags.z asks; out_material
//   6 out_material  storage read_write array<i32>         always, as material index + 1)
// Colour only: set frame.flags.z = 0 and bind buffers of one element each; WebGPU keeps the
// writes past their end inside them.
//
// Set: frame.view = (width, height, tan(fov_y/2) or ortho_height/2, 0 perspective | 1
// orthographic); eye, forward, right, up = the camera frame of docs/scene-format.md;
// view_proj = the matrix that puts each pixel's ray on its pixel centre (wgpu depth 0..1);
// proxy = (plane width, plane height, h_top, 0); flags = (light count, shadows 0|1, AOV mask,
// 1); background = sRGB-encoded RGB and alpha; ambient and light radiance linear.
//
// Draw: vs_proxy, 6 vertices, 1 instance, triangle list, no vertex buffers, no culling;
// fs_full into an rgba8unorm target (not *-srgb: the shader encodes), no blending, no depth,
// the target cleared to frame.background first (pixels off the plane keep it).
//
// Specialise (optional): the pipeline-overridable constants ROUND_ENDS, PERTURBED, AOVS and
// ANY_LIGHTS are true by default, which is right for any bake; set them to manifest.json's
// shader.constants (false where no feature has a round cap, or none is perturbed) and the
// compiler drops that code. AOVS false drops the AOV writes, for an engine that never reads the
// AOV buffers; ANY_LIGHTS false shades with frame.lights[0] alone, taken as directional, for
// an engine that lights the surface with one directional light (a sun) and nothing else.

";

/// The exported module: the `HEADER` notes, then the one-pass renderer's WGSL.
pub fn module_source() -> String {
    format!("{HEADER}{}", shaders::full_pass_on_textures())
}
