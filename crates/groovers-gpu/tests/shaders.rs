//! Every WGSL file in `shaders/` parses and validates with naga, so a shader error fails
//! `cargo test` even where no GPU adapter exists; and the host's uniform struct matches the
//! shader's layout as naga computes it.

use groovers_gpu::uniforms::{FrameUniform, LightUniform};
use std::path::PathBuf;

fn shader_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shaders")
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
            let source = std::fs::read_to_string(&path).unwrap();
            if let Err(e) = validate(&source) {
                panic!("{} does not validate:\n{e}", path.display());
            }
            count += 1;
        }
    }
    assert!(count >= 1, "no shaders found in {}", shader_dir().display());
}

#[test]
fn frame_uniform_matches_the_shader_layout() {
    let (module, _) = validate(groovers_gpu::SURFACE_SHADER).unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let size_of = |name: &str| {
        let (handle, _) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("struct {name} not in the shader"));
        layouter[handle].size as usize
    };
    assert_eq!(size_of("Frame"), std::mem::size_of::<FrameUniform>());
    assert_eq!(size_of("Light"), std::mem::size_of::<LightUniform>());
}

#[test]
fn shader_data_width_matches_the_packer() {
    let (module, _) = validate(groovers_gpu::SURFACE_SHADER).unwrap();
    let (_, c) = module
        .constants
        .iter()
        .find(|(_, c)| c.name.as_deref() == Some("DATA_WIDTH_LOG2"))
        .expect("DATA_WIDTH_LOG2 in the shader");
    let log2 = match module.global_expressions[c.init] {
        naga::Expression::Literal(naga::Literal::U32(v)) => v,
        ref other => panic!("DATA_WIDTH_LOG2 is {other:?}"),
    };
    assert_eq!(1u32 << log2, groovers_core::bake::pack::DATA_TEXTURE_WIDTH);
}
