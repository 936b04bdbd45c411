//! Every WGSL file in `shaders/` parses and validates with naga, so a shader error fails
//! `cargo test` even where no GPU adapter exists; and the host's uniform structs match the
//! shaders' layouts as naga computes them.
//!
//! A shader whose first lines are `// #include "include/NAME.wgsl"` is validated after those
//! snippets (in order), as the crate concatenates it; the snippets themselves are not shaders.

use groovers_gpu::uniforms::{FrameUniform, LightUniform, MeshUniform, ReliefUniform};
use std::path::{Path, PathBuf};

fn shader_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shaders")
}

/// The source of a shader file with its `// #include` lines resolved.
fn assembled(path: &Path) -> String {
    let source = std::fs::read_to_string(path).unwrap();
    let mut out = String::new();
    for line in source.lines() {
        let Some(rest) = line.strip_prefix("// #include ") else {
            break;
        };
        let name = rest.trim().trim_matches('"');
        out += &std::fs::read_to_string(shader_dir().join(name))
            .unwrap_or_else(|e| panic!("{} includes {name}: {e}", path.display()));
    }
    out + &source
}

fn validate(source: &str) -> Result<(naga::Module, naga::valid::ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok((module, info))
}

#[test]
fn every_shader_validates() {
    let mut count = 0;
    for entry in std::fs::read_dir(shader_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "wgsl") {
            let source = assembled(&path);
            if let Err(e) = validate(&source) {
                panic!("{} does not validate:\n{e}", path.display());
            }
            count += 1;
        }
    }
    assert!(
        count >= 3,
        "expected relief, mesh and plane in {}",
        shader_dir().display()
    );
}

#[test]
fn every_surface_module_validates() {
    for (name, source) in groovers_gpu::shaders::all() {
        if let Err(e) = validate(&source) {
            panic!("the surface module {name} does not validate:\n{e}");
        }
    }
}

#[test]
fn the_crate_compiles_the_shaders_as_assembled_here() {
    for (file, source) in [
        ("relief.wgsl", groovers_gpu::RELIEF_SHADER),
        ("mesh.wgsl", groovers_gpu::MESH_SHADER),
        ("plane.wgsl", groovers_gpu::PLANE_SHADER),
    ] {
        assert_eq!(assembled(&shader_dir().join(file)), source, "{file}");
    }
}

/// The byte size naga lays struct `name` of `source` out with.
fn struct_size(source: &str, name: &str) -> usize {
    let (module, _) = validate(source).unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let (handle, _) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("struct {name} not in the shader"));
    layouter[handle].size as usize
}

#[test]
fn frame_uniform_matches_the_shader_layout() {
    for source in [
        &groovers_gpu::shaders::first_pass(),
        &groovers_gpu::shaders::trace_pass(),
        groovers_gpu::RELIEF_SHADER,
        groovers_gpu::MESH_SHADER,
        groovers_gpu::PLANE_SHADER,
    ] {
        assert_eq!(
            struct_size(source, "Frame"),
            std::mem::size_of::<FrameUniform>()
        );
        assert_eq!(
            struct_size(source, "Light"),
            std::mem::size_of::<LightUniform>()
        );
    }
}

#[test]
fn baseline_uniforms_match_the_shader_layouts() {
    assert_eq!(
        struct_size(groovers_gpu::RELIEF_SHADER, "Relief"),
        std::mem::size_of::<ReliefUniform>()
    );
    assert_eq!(
        struct_size(groovers_gpu::MESH_SHADER, "Mesh"),
        std::mem::size_of::<MeshUniform>()
    );
    assert_eq!(struct_size(groovers_gpu::MESH_SHADER, "ShadowLayer"), 16);
}

/// The text of the top-level item `fn NAME(` or `struct NAME {` of `source`: from its first
/// line to the first line that closes it at column 0.
fn item(source: &str, kind: &str, name: &str) -> String {
    let head = match kind {
        "fn" => format!("fn {name}("),
        _ => format!("struct {name} {{"),
    };
    let lines: Vec<&str> = source.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with(&head))
        .unwrap_or_else(|| panic!("{kind} {name} not found"));
    // A vertex entry point keeps its attribute line.
    let start = if start > 0 && lines[start - 1].starts_with('@') {
        start - 1
    } else {
        start
    };
    let end = start
        + lines[start..]
            .iter()
            .position(|l| *l == "}" || *l == "};")
            .unwrap_or_else(|| panic!("{kind} {name} not closed"));
    lines[start..=end].join("\n")
}

#[test]
fn baseline_snippets_match_groovers() {
    // The trace pass holds every shared item but the proxy's vertex stage (first pass).
    let groovers = groovers_gpu::shaders::trace_pass() + &groovers_gpu::shaders::first_pass();
    let frame = std::fs::read_to_string(shader_dir().join("include/frame.wgsl")).unwrap();
    let shading = std::fs::read_to_string(shader_dir().join("include/shading.wgsl")).unwrap();
    for (snippet, kind, name) in [
        (&frame, "struct", "Light"),
        (&frame, "struct", "Frame"),
        (&frame, "struct", "Ray"),
        (&frame, "fn", "ray_at"),
        (&frame, "fn", "camera_ray"),
        (&frame, "fn", "srgb_encode"),
        (&frame, "fn", "vs_proxy"),
        (&shading, "struct", "Material"),
        (&shading, "struct", "LightSample"),
        (&shading, "fn", "light_sample"),
        (&shading, "fn", "light_term"),
    ] {
        assert_eq!(
            item(snippet, kind, name),
            item(&groovers, kind, name),
            "{kind} {name} differs from the surface shader's"
        );
    }
}
