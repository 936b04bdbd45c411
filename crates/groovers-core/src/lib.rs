//! groovers-core: the pure-Rust part of groovers, a renderer of path-based surface detail after
//! Bosch & Patow, "Real-Time Path-Based Surface Detail".
//!
//! The scene model and its parser ([`scene`]), whole scenes loaded and validated ([`load`]),
//! the texture-space geometry of features ([`geometry`]), the meshes' triangles and tangent
//! frames ([`mesh`]), baking into the grid and data
//! textures ([`bake`]), the camera model shared with the GPU renderer ([`camera`]), the CPU
//! counterparts of the shader's stages ([`cpu`]), height and normal map baking ([`maps`]), the ambient-occlusion map ([`occlusion`]),
//! image output ([`image_io`]) and the resource limits checked before a bake ([`limits`]). No
//! GPU and no Python here.

pub mod bake;
pub mod camera;
pub mod cpu;
pub mod error;
pub mod geometry;
pub mod image_io;
pub mod limits;
pub mod load;
pub mod maps;
pub mod mesh;
pub mod occlusion;
pub mod scene;

pub use bake::BakedSurface;
pub use error::{SceneError, SceneResult};
pub use load::{parse_scene_json, parse_scene_value, parse_surface_value};
pub use scene::{Scene, scene_to_json};
