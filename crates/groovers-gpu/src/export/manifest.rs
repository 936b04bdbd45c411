//! `manifest.json`: what an engine needs to load the export without groovers (docs/export.md).

use super::interface::Reflected;
use super::layout::{DATA_FILE, GRID_FILE, MANIFEST_VERSION, SHADER_FILE};
use super::module::{FRAGMENT_ENTRY, PROXY_VERTICES, VERTEX_ENTRY};
use crate::frame::COLOR_FORMAT;
use crate::specialization::Specialization;
use groovers_core::BakedSurface;
use groovers_core::bake::pack::{DATA_TEXTURE_FORMAT, FORMAT_VERSION, GRID_TEXTURE_FORMAT};
use groovers_core::scene::{View, view_to_json};
use serde_json::{Value, json};
use sha2::{Digest, Sha256};

/// The SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The files' contents the manifest describes.
pub struct Contents<'a> {
    /// `grid.bin`.
    pub grid: &'a [u8],
    /// `data.bin`.
    pub data: &'a [u8],
    /// `groovers.wgsl`.
    pub shader: &'a str,
}

/// The manifest of `baked` seen through `view`, whose files hold `contents` and whose shader
/// `reflected` is.
pub fn manifest(
    baked: &BakedSurface,
    view: &View,
    contents: &Contents<'_>,
    reflected: &Reflected,
) -> Value {
    let t = &baked.textures;
    let texture = |file: &str, format: &str, width: u32, height: u32, bytes: &[u8]| {
        json!({
            "file": file,
            "format": format,
            "width": width,
            "height": height,
            "bytes": bytes.len(),
            "sha256": sha256_hex(bytes),
        })
    };
    // Which file each texture binding reads, by the names common.wgsl gives them.
    let mut bindings = reflected.bindings();
    for b in &mut bindings {
        let texture = match b["name"].as_str() {
            Some("grid_tex") => Some(("grid", GRID_TEXTURE_FORMAT)),
            Some("data_tex") => Some(("data", DATA_TEXTURE_FORMAT)),
            _ => None,
        };
        if let (Some((name, format)), Value::Object(m)) = (texture, &mut *b) {
            m.insert("texture".into(), json!(name));
            m.insert("format".into(), json!(format));
        }
    }
    let mut scene_view = view_to_json(view);
    scene_view.shift_remove("groovers_scene");
    json!({
        "groovers_export": MANIFEST_VERSION,
        "generator": concat!("groovers ", env!("CARGO_PKG_VERSION")),
        "format_version": FORMAT_VERSION,
        "textures": {
            "grid": texture(GRID_FILE, GRID_TEXTURE_FORMAT, baked.grid.nx, baked.grid.ny, contents.grid),
            "data": texture(DATA_FILE, DATA_TEXTURE_FORMAT, t.data_width, t.data_height, contents.data),
        },
        "extents": {
            "mesh": "plane",
            "plane_size": [baked.grid.extent.x, baked.grid.extent.y],
            "h_min": baked.slab.0,
            "h_max": baked.slab.1,
            "h_top": baked.slab.1,
            "epsilon": baked.epsilon,
            "grid": {
                "nx": baked.grid.nx,
                "ny": baked.grid.ny,
                "cell": [baked.grid.cell.x, baked.grid.cell.y],
            },
        },
        "shader": {
            "file": SHADER_FILE,
            "bytes": contents.shader.len(),
            "sha256": sha256_hex(contents.shader.as_bytes()),
            "entry_points": reflected.entry_points(),
            "vertex": {
                "entry_point": VERTEX_ENTRY,
                "vertex_buffers": [],
                "input": "@builtin(vertex_index) only: the proxy's corners are made in the shader",
                "topology": "triangle-list",
                "cull_mode": "none",
                "draw": {"vertices": PROXY_VERTICES, "instances": 1},
            },
            "fragment": {
                "entry_point": FRAGMENT_ENTRY,
                "target_format": wgpu_format_name(COLOR_FORMAT),
                "blend": null,
                "depth_stencil": null,
                "clear": "frame.background (sRGB-encoded RGB, alpha)",
            },
            "bindings": bindings,
            "structs": reflected.uniform_structs(),
            "constants": Value::Object(
                Specialization::needed_by(baked)
                    .constants()
                    .iter()
                    .map(|&(name, value)| (name.to_string(), json!(value != 0.0)))
                    .collect()
            ),
        },
        "view": Value::Object(scene_view),
    })
}

/// WebGPU's name of the colour target's format.
fn wgpu_format_name(format: wgpu::TextureFormat) -> &'static str {
    match format {
        wgpu::TextureFormat::Rgba8Unorm => "rgba8unorm",
        _ => unreachable!("the colour target is rgba8unorm (frame::COLOR_FORMAT)"),
    }
}
