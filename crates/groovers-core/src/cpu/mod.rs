//! CPU counterparts of the shader's stages (STYLE: "CPU mirrors named stage for stage"): the
//! per-point classification of docs/semantics.md ([`classify`]), used by the map baker
//! ([`crate::maps`]) and as a test oracle, and the exact first hit of a ray of any direction
//! ([`ray`]), used by the ambient-occlusion map ([`crate::occlusion`]).

pub mod classify;
pub mod ray;
