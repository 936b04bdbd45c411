//! groovers-gpu: renders baked path features with wgpu.
//!
//! [`GpuContext`] owns the adapter, device and the compiled pipeline of
//! the surface shaders ([`shaders`]); [`GpuSurface`] is a baked surface uploaded once and reused by every
//! frame; [`GpuContext::render`] draws the proxy geometry, lets the fragment shader ray-trace the
//! features per pixel (paper §4) and reads the requested AOVs back.
//!
//! The comparison baselines of DESIGN §6 render the same surface from its height, normal and
//! material maps, with the same camera, lights, shading and AOVs: relief mapping
//! ([`ReliefSurface`], [`GpuContext::render_relief`]), real geometry ([`MeshSurface`],
//! [`GpuContext::render_mesh`]) and a plain textured plane ([`TexturedPlane`],
//! [`GpuContext::render_plane`]).

mod baseline;
mod context;
mod error;
mod mesh;
mod plane;
mod readback;
mod relief;
mod render;
pub mod shaders;
mod surface;
pub mod uniforms;

pub use baseline::{MapsRef, baseline_material};
pub use context::{AdapterSummary, Backend, GpuContext};
pub use error::GpuError;
pub use mesh::{
    MeshSurface, SHADOW_MAP_LAYER_BYTES, SHADOW_MAP_SIDE, exact_vertex_heights,
    mesh_geometry_bytes, resample_vertex_heights,
};
pub use plane::TexturedPlane;
pub use relief::{ReliefSteps, ReliefSurface};
pub use render::{Aovs, FrameImages, FrameRequest};
pub use surface::{GpuSurface, Passes, TWO_PASS_MAX_OCCUPANCY};

/// The relief-mapping baseline: `shaders/relief.wgsl` after the snippets its `// #include`
/// lines name (`shaders/include/`), in that order.
pub const RELIEF_SHADER: &str = concat!(
    include_str!("../../../shaders/include/frame.wgsl"),
    include_str!("../../../shaders/include/shading.wgsl"),
    include_str!("../../../shaders/include/maps.wgsl"),
    include_str!("../../../shaders/relief.wgsl"),
);

/// The real-geometry baseline: `shaders/mesh.wgsl` after its `// #include` snippets.
pub const MESH_SHADER: &str = concat!(
    include_str!("../../../shaders/include/frame.wgsl"),
    include_str!("../../../shaders/include/shading.wgsl"),
    include_str!("../../../shaders/include/maps.wgsl"),
    include_str!("../../../shaders/mesh.wgsl"),
);

/// The textured-plane baseline: `shaders/plane.wgsl` after its `// #include` snippet.
pub const PLANE_SHADER: &str = concat!(
    include_str!("../../../shaders/include/frame.wgsl"),
    include_str!("../../../shaders/plane.wgsl"),
);
