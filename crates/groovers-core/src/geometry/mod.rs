//! Texture-space geometry of features: profiles (cross-sections), path segments with their
//! ends (docs/semantics.md), curved paths (SVG path data and its flattening into polylines), and
//! the uniform grid that footprints and strips are rasterised into.

pub mod buckets;
pub mod cell_lists;
pub mod clip;
pub mod curves;
pub mod grid;
pub mod polyline;
pub mod profile;
pub mod segments;
pub mod strip_index;
pub mod svg;
