//! The baselines' shaders, as this crate assembles them, parse and validate with naga (so a
//! shader error fails `cargo test` where no GPU adapter exists), and the host's uniform structs
//! match the shaders' layouts as naga computes them.

#[path = "../../groovers-gpu/tests/support/naga.rs"]
mod naga_support;

use groovers_baselines::mesh::MeshUniform;
use groovers_baselines::relief::ReliefUniform;
use groovers_baselines::{mesh, plane, relief};
use groovers_gpu::uniforms::{FrameUniform, LightUniform};
use naga_support::{struct_size, validate};

fn shaders() -> [(&'static str, String); 3] {
    [
        ("relief", relief::shader()),
        ("mesh", mesh::shader()),
        ("plane", plane::shader()),
    ]
}

#[test]
fn every_shader_validates() {
    for (what, source) in shaders() {
        if let Err(e) = validate(&source) {
            panic!("the {what} shader does not validate:\n{e}");
        }
    }
}

#[test]
fn frame_uniform_matches_the_shader_layouts() {
    for (_, source) in shaders() {
        assert_eq!(
            struct_size(&source, "Frame"),
            std::mem::size_of::<FrameUniform>()
        );
        assert_eq!(
            struct_size(&source, "Light"),
            std::mem::size_of::<LightUniform>()
        );
    }
}

#[test]
fn baseline_uniforms_match_the_shader_layouts() {
    assert_eq!(
        struct_size(&relief::shader(), "Relief"),
        std::mem::size_of::<ReliefUniform>()
    );
    assert_eq!(
        struct_size(&mesh::shader(), "Mesh"),
        std::mem::size_of::<MeshUniform>()
    );
    assert_eq!(struct_size(&mesh::shader(), "ShadowLayer"), 16);
}
