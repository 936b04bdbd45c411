//! The surface shader modules and the shared WGSL parse and validate with naga, so a shader
//! error fails `cargo test` even where no GPU adapter exists; the host's uniform structs match
//! the shaders' layouts as naga computes them; and the surface shaders include the shared WGSL
//! instead of copying it. (The baselines' shaders are checked the same way in
//! crates/groovers-baselines/tests/shaders.rs.)

#[path = "support/naga.rs"]
mod naga_support;

use groovers_gpu::specialization::Specialization;
use groovers_gpu::uniforms::{FrameUniform, LightUniform};
use groovers_gpu::{export, shaders, wgsl};
use naga_support::{struct_size, validate};

/// The shared code as a shader of its own: limits, frame and its standard bindings, lighting.
fn shared() -> String {
    wgsl::assemble(&[], &[wgsl::FRAME, wgsl::FRAME_BINDINGS, wgsl::LIGHTING])
}

#[test]
fn every_shader_validates() {
    let exported = ("exported groovers.wgsl", export::module_source());
    for (what, source) in shaders::all()
        .into_iter()
        .chain([("shared", shared()), exported])
    {
        if let Err(e) = validate(&source) {
            panic!("{what} does not validate:\n{e}");
        }
    }
}

/// Every module that holds the specialisation's constants (`common.wgsl`) compiles to SPIR-V,
/// as wgpu does for Vulkan, at every specialisation of every entry point: naga replaces the
/// overrides by their values first, so a guard that only validates with the defaults fails here.
#[test]
fn every_specialization_compiles() {
    use naga::back::{PipelineConstants, spv};
    let variants: Vec<Specialization> = (0..Specialization::COUNT)
        .map(|i| Specialization {
            round_ends: i & 1 != 0,
            perturbed: i & 2 != 0,
            aovs: i & 4 != 0,
            any_lights: i & 8 != 0,
        })
        .collect();
    assert_eq!(variants.len(), Specialization::COUNT);
    let mut specialised = 0;
    for (what, source) in shaders::all() {
        let (module, info) = validate(&source).unwrap_or_else(|e| panic!("{what}: {e}"));
        if module.overrides.is_empty() {
            continue;
        }
        specialised += 1;
        for s in &variants {
            let constants: PipelineConstants = s
                .constants()
                .iter()
                .map(|&(name, value)| (name.to_string(), value))
                .collect();
            for entry in &module.entry_points {
                let options = spv::PipelineOptions {
                    shader_stage: entry.stage,
                    entry_point: entry.name.clone(),
                };
                let (processed, processed_info) =
                    naga::back::pipeline_constants::process_overrides(
                        &module,
                        &info,
                        Some((entry.stage, &entry.name)),
                        &constants,
                    )
                    .unwrap_or_else(|e| panic!("{what} {} at {s:?}: {e}", entry.name));
                spv::write_vec(
                    &processed,
                    &processed_info,
                    &Default::default(),
                    Some(&options),
                )
                .unwrap_or_else(|e| panic!("{what} {} at {s:?}: {e}", entry.name));
            }
        }
    }
    assert!(
        specialised >= 8,
        "only {specialised} modules hold the constants"
    );
}

#[test]
fn frame_uniform_matches_the_shader_layout() {
    for source in [
        shaders::first_pass(),
        shaders::trace_pass(),
        shaders::full_pass(),
        export::module_source(),
        shared(),
    ] {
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

/// The surface shaders include the shared code rather than copies of it: each module holds
/// `wgsl::FRAME` and `wgsl::LIGHTING` verbatim, and its prelude is `wgsl::limits`.
#[test]
fn the_surface_shaders_include_the_shared_wgsl() {
    for (name, source) in shaders::all() {
        if name == "prepare" {
            continue;
        }
        for (part, text) in [("FRAME", wgsl::FRAME), ("LIGHTING", wgsl::LIGHTING)] {
            assert!(
                source.contains(text),
                "the surface module {name} lacks wgsl::{part}"
            );
        }
        assert!(
            source.contains(&wgsl::limits(&[])),
            "the surface module {name} does not start with wgsl::limits"
        );
    }
    // Only the shared files define the shared items: no surface stage repeats one.
    let stages = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/surface"))
        .expect("the surface stages' folder");
    for entry in stages {
        let path = entry.expect("a stage file").path();
        let text = std::fs::read_to_string(&path).expect("a stage's text");
        for item in [
            "struct Frame ",
            "struct Light ",
            "struct Ray ",
            "struct Material ",
            "struct LightSample ",
            "fn camera_ray(",
            "fn srgb_encode(",
            "fn light_sample(",
            "fn light_term(",
            "fn vs_proxy(",
            "fn write_aovs(",
        ] {
            assert!(
                !text.lines().any(|l| l.starts_with(item)),
                "{} defines `{item}` again",
                path.display()
            );
        }
    }
}
