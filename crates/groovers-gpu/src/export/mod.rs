//! The technique exported for engines that do not use groovers (docs/export.md): a folder with
//! the baked textures' bytes exactly as groovers uploads them (`grid.bin`, `data.bin`), the
//! one-pass renderer as one WGSL module (`groovers.wgsl`, [`module`]) and `manifest.json`
//! ([`manifest`]): versions, checksums, extents, the binding interface as naga reads it from
//! the module ([`interface`]), the draw call and the scene's view. Written atomically
//! ([`mod@write`]).

mod error;
pub mod interface;
mod layout;
pub mod manifest;
pub mod module;
pub mod write;

use groovers_core::BakedSurface;
use groovers_core::scene::View;
use std::path::Path;

pub use error::ExportError;
pub use layout::{DATA_FILE, GRID_FILE, MANIFEST_FILE, MANIFEST_VERSION, SHADER_FILE};
pub use module::module_source;
pub use write::check_target;

/// A file the export wrote: its name in the folder and its size in bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportedFile {
    /// File name inside the export folder.
    pub name: &'static str,
    /// Size in bytes.
    pub bytes: usize,
}

/// Exports `baked`, seen through `view`, as the folder `dir` (atomically; an existing folder
/// must be empty unless `force`, which replaces it). Returns the files written, in the order
/// docs/export.md lists them.
pub fn export(
    baked: &BakedSurface,
    view: &View,
    dir: &Path,
    force: bool,
) -> Result<Vec<ExportedFile>, ExportError> {
    let grid = baked.textures.grid_bytes_le();
    let data = baked.textures.data_bytes_le();
    let shader = module_source();
    let reflected = interface::Reflected::new(&shader).map_err(ExportError::Shader)?;
    let contents = manifest::Contents {
        grid: &grid,
        data: &data,
        shader: &shader,
    };
    let mut manifest =
        serde_json::to_string_pretty(&manifest::manifest(baked, view, &contents, &reflected))
            .expect("a JSON value always serialises");
    manifest.push('\n');
    let files: [(&'static str, &[u8]); 4] = [
        (GRID_FILE, &grid),
        (DATA_FILE, &data),
        (SHADER_FILE, shader.as_bytes()),
        (MANIFEST_FILE, manifest.as_bytes()),
    ];
    write::write_folder(dir, &files, force)?;
    Ok(files
        .iter()
        .map(|(name, bytes)| ExportedFile {
            name,
            bytes: bytes.len(),
        })
        .collect())
}
