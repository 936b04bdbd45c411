//! An export folder read and checked: the manifest, and each file's bytes after their size and
//! SHA-256 match what the manifest says.

use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::Path;

/// The manifest layout this viewer reads (`groovers_export`).
const MANIFEST_VERSION: u64 = 2;

/// A loaded export.
pub struct Export {
    /// manifest.json, parsed.
    pub manifest: Value,
    /// grid.bin: the grid texture's texels.
    pub grid: Vec<u8>,
    /// data.bin: the data texture's texels.
    pub data: Vec<u8>,
    /// groovers.wgsl.
    pub shader: String,
}

impl Export {
    /// Reads `dir`'s manifest and the files it names, checking each.
    pub fn load(dir: &Path) -> Result<Self, String> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let manifest: Value = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not JSON: {e}", path.display()))?;
        if manifest["groovers_export"].as_u64() != Some(MANIFEST_VERSION) {
            return Err(format!(
                "{}: groovers_export is {}, this viewer reads version {MANIFEST_VERSION}",
                path.display(),
                manifest["groovers_export"]
            ));
        }
        let grid = checked_file(dir, &manifest["textures"]["grid"], "textures.grid")?;
        let data = checked_file(dir, &manifest["textures"]["data"], "textures.data")?;
        let shader = checked_file(dir, &manifest["shader"], "shader")?;
        let shader =
            String::from_utf8(shader).map_err(|_| "the shader is not UTF-8 text".to_string())?;
        Ok(Self {
            manifest,
            grid,
            data,
            shader,
        })
    }
}

/// The file `entry` (`file`, `bytes`, `sha256`) names, read and checked.
fn checked_file(dir: &Path, entry: &Value, field: &str) -> Result<Vec<u8>, String> {
    let name = entry["file"]
        .as_str()
        .ok_or(format!("manifest.json: {field}.file is missing"))?;
    let path = dir.join(name);
    let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if entry["bytes"].as_u64() != Some(bytes.len() as u64) {
        return Err(format!(
            "{}: {} bytes, the manifest says {}",
            path.display(),
            bytes.len(),
            entry["bytes"]
        ));
    }
    let digest: String = Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    if entry["sha256"].as_str() != Some(digest.as_str()) {
        return Err(format!(
            "{}: its SHA-256 is {digest}, the manifest says {} (the file is damaged or \
             does not belong to this export)",
            path.display(),
            entry["sha256"]
        ));
    }
    Ok(bytes)
}
