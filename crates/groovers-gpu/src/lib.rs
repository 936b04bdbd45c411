//! groovers-gpu: renders baked path features with wgpu.
//!
//! [`GpuContext`] owns the adapter and device; [`GpuSurface`] is a baked surface uploaded once
//! and reused by every frame; [`GpuContext::render`] draws the proxy geometry, lets the
//! fragment shader ray-trace the features per pixel (paper §4) and reads the requested AOVs
//! back. [`frame`] is what every pipeline's frame is built from (layouts, pipelines, targets,
//! the frame loop, readback), [`shaders`] the surface renderer's WGSL, [`wgsl`] the WGSL every
//! shader shares, [`export`] the technique written out for other engines; the comparison baselines (crate `groovers-baselines`) are built on both.

pub mod auto_pattern;
mod context;
mod error;
pub mod export;
pub mod frame;
mod mesh;
mod mesh_render;
mod render;
pub mod shaders;
pub mod specialization;
mod surface;
pub mod uniforms;
pub mod wgsl;

pub use context::{AdapterSummary, Backend, GpuContext};
pub use error::GpuError;
pub use frame::{Aovs, FrameImages, FrameRequest};
pub use mesh::GpuMesh;
pub use surface::{GpuSurface, Passes, TWO_PASS_MAX_OCCUPANCY};
