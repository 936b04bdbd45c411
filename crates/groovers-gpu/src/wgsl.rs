//! The WGSL every shader shares, written once: the surface shaders ([`crate::shaders`]) and
//! the comparison baselines (crate `groovers-baselines`) include these.
//!
//! [`FRAME`] is the frame uniform's type, the camera ray, sRGB encoding, the proxy's vertex
//! stage and the AOV outputs; [`LIGHTING`] the Blinn-Phong lighting; [`FRAME_BINDINGS`] the
//! bindings of the frame module's standard layout, for shaders that use it (the surface shaders
//! bind the same resources at numbers of their own). [`limits`] writes the constants the
//! shaders share with Rust, so no limit is written twice across the two languages, and
//! [`assemble`] puts a shader together after them.

use crate::uniforms::{MAX_LIGHTS, aov_bits};

/// The `Frame` and `Light` structs (as [`crate::uniforms::FrameUniform`]), the ray, the camera
/// ray, sRGB encoding, the proxy's vertex stage, a fragment's pixel index and the AOV writes.
/// Needs [`limits`], and bindings named `frame`, `out_position`, `out_normal`, `out_depth`
/// and `out_material` (as [`FRAME_BINDINGS`] declares them).
pub const FRAME: &str = include_str!("wgsl/frame.wgsl");

/// Group 0's bindings 0 (the frame uniform) and 1–4 (the AOV buffers), as
/// [`crate::frame::layout::frame_and_aovs`] lays them out and
/// [`crate::frame::Targets::frame_entries`] binds them.
pub const FRAME_BINDINGS: &str = include_str!("wgsl/frame_bindings.wgsl");

/// `Material`, `LightSample`, `light_sample` and `light_term`: the Blinn-Phong lighting of
/// docs/semantics.md "Shading". Needs [`FRAME`].
pub const LIGHTING: &str = include_str!("wgsl/lighting.wgsl");

/// The constants the shaders share with Rust, as WGSL: `MAX_LIGHTS` (the light array's
/// length) and the AOV mask bits of the frame's `flags.z`, plus `extra` (name, value) pairs of
/// the includer's own.
pub fn limits(extra: &[(&str, u32)]) -> String {
    let mut out = String::from("// Injected from Rust (groovers_gpu::wgsl::limits).\n");
    for (name, value) in [
        ("MAX_LIGHTS", MAX_LIGHTS as u32),
        ("AOV_POSITION", aov_bits::POSITION),
        ("AOV_NORMAL", aov_bits::NORMAL),
        ("AOV_DEPTH", aov_bits::DEPTH),
    ]
    .into_iter()
    .chain(extra.iter().copied())
    {
        out += &format!("const {name}: u32 = {value}u;\n");
    }
    out
}

/// A shader: [`limits`] with `extra`, then `parts` in order (e.g. [`FRAME`], [`LIGHTING`], the
/// includer's own helpers and its entry points).
pub fn assemble(extra: &[(&str, u32)], parts: &[&str]) -> String {
    let mut out = limits(extra);
    for part in parts {
        out.push('\n');
        out += part;
    }
    out
}
