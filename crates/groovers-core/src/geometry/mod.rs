//! Texture-space geometry of features: profiles (cross-sections), path segments with their
//! ends (docs/semantics.md), and curved paths: SVG path data and its flattening into polylines.

pub mod curves;
pub mod polyline;
pub mod profile;
pub mod segments;
pub mod svg;
