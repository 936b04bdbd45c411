//! Texture-space geometry of features: profiles (cross-sections) and path segments with their
//! ends (DESIGN §3).

pub mod polyline;
pub mod profile;
pub mod segments;
