//! groovers-baselines: the renderers groovers is compared with in the benches (the paper's
//! Fig. 8 and Table 1; docs/baselines.md), built on groovers-gpu's frame module and shared
//! WGSL so that they render the same surface with the same camera, lights, shading and AOVs.
//! Not part of the product: only the bench build of the bindings enables them.
//!
//! One folder a method, host code beside its shader: [`relief`] (relief mapping of the height
//! map), [`mesh`] (real geometry: a vertex grid with shadow maps), [`plane`] (a textured plane,
//! the cost floor of a full-screen pass). [`maps`] holds what the shading ones read.

pub mod maps;
pub mod mesh;
pub mod plane;
pub mod relief;

pub use maps::{MapsRef, baseline_material};
pub use mesh::MeshSurface;
pub use plane::TexturedPlane;
pub use relief::{ReliefSteps, ReliefSurface};
