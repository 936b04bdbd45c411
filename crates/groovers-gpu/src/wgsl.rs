//! The WGSL sources, and the code every shader shares, in one place.
//!
//! [`FRAME`] and [`SHADING`] are the frame uniform, camera ray, AOV output and shading that
//! other renderers' shaders (the comparison baselines) share with the surface shaders
//! ([`crate::shaders`], which hold their own copies: `tests/shaders.rs` keeps them equal);
//! [`assemble`] puts a shader after them and after the limits Rust injects ([`limits`]), which
//! the surface shaders start with too, so no limit is written twice across the two languages.

use crate::uniforms::{MAX_LIGHTS, aov_bits};

/// The `Frame` and `Light` structs (as [`crate::uniforms::FrameUniform`]), the camera ray,
/// sRGB encoding, the proxy's vertex stage and the AOV outputs (bindings 0–4). Needs
/// [`limits`] before it.
pub const FRAME: &str = include_str!("wgsl/frame.wgsl");

/// Blinn-Phong shading from a material table (binding 5), as the surface shader shades. Needs
/// [`FRAME`] before it; the includer defines `shadowed(i, x, n, ls)`.
pub const SHADING: &str = include_str!("wgsl/shading.wgsl");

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

/// A shader: [`limits`] with `extra`, then `parts` in order (e.g. [`FRAME`], [`SHADING`], the
/// includer's own helpers and its entry points).
pub fn assemble(extra: &[(&str, u32)], parts: &[&str]) -> String {
    let mut out = limits(extra);
    for part in parts {
        out.push('\n');
        out += part;
    }
    out
}
