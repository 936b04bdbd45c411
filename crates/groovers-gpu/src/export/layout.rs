//! The export folder's layout: its files' names and the manifest's version.

/// Version of the manifest's layout (its `groovers_export` key); bump on any change to it.
pub const MANIFEST_VERSION: u32 = 2;
/// The grid texture's file.
pub const GRID_FILE: &str = "grid.bin";
/// The data texture's file.
pub const DATA_FILE: &str = "data.bin";
/// The shader's file.
pub const SHADER_FILE: &str = "groovers.wgsl";
/// The manifest's file.
pub const MANIFEST_FILE: &str = "manifest.json";
