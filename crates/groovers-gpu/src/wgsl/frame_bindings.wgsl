// frame_bindings.wgsl — the group-0 bindings of the frame module's standard layout
// (`groovers_gpu::frame::layout::frame_and_aovs`): 0 the frame uniform, 1–4 the AOV storage
// buffers, as frame.wgsl names them. The surface shaders bind the same buffers at other
// numbers (shaders/surface/common.wgsl).

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<storage, read_write> out_position: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> out_normal: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> out_depth: array<f32>;
// Material index + 1 (0 = miss, so a cleared buffer reads as all misses).
@group(0) @binding(4) var<storage, read_write> out_material: array<i32>;
