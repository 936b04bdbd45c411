//! groovers-gpu: renders baked path features with wgpu.
//!
//! [`GpuContext`] owns the adapter, device and the compiled pipeline of
//! `shaders/groovers.wgsl`; [`GpuSurface`] is a baked surface uploaded once and reused by every
//! frame; [`GpuContext::render`] draws the proxy geometry, lets the fragment shader ray-trace the
//! features per pixel (paper §4) and reads the requested AOVs back.

mod context;
mod error;
mod readback;
mod render;
mod surface;
pub mod uniforms;

pub use context::{AdapterSummary, Backend, GpuContext};
pub use error::GpuError;
pub use render::{Aovs, FrameImages, FrameRequest};
pub use surface::GpuSurface;

/// The WGSL source of the surface shader (paper §4.1–§4.3).
pub const SURFACE_SHADER: &str = include_str!("../../../shaders/groovers.wgsl");
