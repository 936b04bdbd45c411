//! The surface shader and the shared WGSL parse and validate with naga, so a shader error
//! fails `cargo test` even where no GPU adapter exists; the host's uniform structs match the
//! shaders' layouts as naga computes them; and the surface shader's own copies of the shared
//! code and limits agree with `groovers_gpu::wgsl`. (The baselines' shaders are checked the
//! same way in crates/groovers-baselines/tests/shaders.rs.)

#[path = "support/naga.rs"]
mod naga_support;

use groovers_gpu::uniforms::{FrameUniform, LightUniform, MAX_LIGHTS};
use groovers_gpu::{shaders, wgsl};
use naga_support::{struct_size, validate};

/// The shared code as a shader of its own: limits, frame, shading, and the `shadowed` that
/// shading.wgsl leaves to its includer.
fn shared() -> String {
    wgsl::assemble(
        &[],
        &[
            wgsl::FRAME,
            wgsl::SHADING,
            "fn shadowed(i: u32, x: vec3<f32>, n: vec3<f32>, ls: LightSample) -> bool {\n    return false;\n}\n",
        ],
    )
}

#[test]
fn every_shader_validates() {
    for (what, source) in shaders::all().into_iter().chain([("shared", shared())]) {
        if let Err(e) = validate(&source) {
            panic!("{what} does not validate:\n{e}");
        }
    }
}

#[test]
fn frame_uniform_matches_the_shader_layout() {
    for source in [
        shaders::first_pass(),
        shaders::trace_pass(),
        shaders::full_pass(),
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

/// `source` without its comments and trailing blanks, line by line.
fn code(source: &str) -> String {
    source
        .lines()
        .map(|l| l.split("//").next().unwrap_or("").trim_end())
        .collect::<Vec<_>>()
        .join("\n")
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
    code(&lines[start..=end].join("\n"))
}

/// The surface shaders hold their own copies of the shared frame and shading code (their
/// bindings differ from the baselines'); the copies must not drift from `wgsl::FRAME` and
/// `wgsl::SHADING`. The limits both start with are `wgsl::limits`'s.
#[test]
fn shared_wgsl_matches_the_surface_shaders() {
    // The trace pass holds every shared item but the proxy's vertex stage (first pass).
    let surface = shaders::trace_pass() + &shaders::first_pass();
    let frame = wgsl::FRAME.replace("MAX_LIGHTS>", &format!("{MAX_LIGHTS}>"));
    let surface_frame = surface.replace("MAX_LIGHTS>", &format!("{MAX_LIGHTS}>"));
    for (snippet, kind, name) in [
        (&frame, "struct", "Light"),
        (&frame, "struct", "Frame"),
        (&frame, "struct", "Ray"),
        (&frame, "fn", "ray_at"),
        (&frame, "fn", "camera_ray"),
        (&frame, "fn", "srgb_encode"),
        (&frame, "fn", "vs_proxy"),
        (&wgsl::SHADING.to_string(), "struct", "Material"),
        (&wgsl::SHADING.to_string(), "struct", "LightSample"),
        (&wgsl::SHADING.to_string(), "fn", "light_sample"),
        (&wgsl::SHADING.to_string(), "fn", "light_term"),
    ] {
        assert_eq!(
            item(snippet, kind, name),
            item(&surface_frame, kind, name),
            "{kind} {name} differs from the surface shaders'"
        );
    }
    for (name, source) in shaders::all() {
        assert!(
            source.contains(&wgsl::limits(&[])),
            "the surface module {name} does not start with wgsl::limits"
        );
    }
}
