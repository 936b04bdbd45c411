//! Surfaces larger than the device allows are refused before anything is uploaded, with an
//! error that names the size and the limit (`GpuSurface::upload`): reached with a device whose
//! limits are set below the adapter's (`GpuContext::with_limits`), so a small surface stands for
//! one too large for a real GPU.

use groovers_core::{BakedSurface, parse_scene_json};
use groovers_gpu::{Backend, GpuContext, GpuError, GpuSurface};

#[path = "support/adapter.rs"]
mod adapter;

/// The brick wall example, baked: a few hundred segments on an "auto" grid.
fn brick_wall() -> BakedSurface {
    let text = include_str!("../../../examples/brick-wall.json");
    let scene = parse_scene_json(text).expect("the example loads");
    BakedSurface::bake(&scene.surface, &scene.mesh).expect("the example bakes")
}

/// A device whose limits `limits` makes from the adapter's, or None where there is no adapter
/// (and GROOVERS_REQUIRE_GPU is not set).
fn context(limits: impl FnOnce(wgpu::Limits) -> wgpu::Limits) -> Option<GpuContext> {
    adapter::or_skip(GpuContext::with_limits(Backend::Auto, limits))
}

/// The message of the `TooLarge` error that uploading `baked` to a device with the limits
/// `limits` makes must fail with, or None where there is no adapter.
fn refusal(
    baked: &BakedSurface,
    limits: impl FnOnce(wgpu::Limits) -> wgpu::Limits,
) -> Option<String> {
    let ctx = context(limits)?;
    match GpuSurface::upload(&ctx, baked) {
        Err(GpuError::TooLarge(message)) => Some(message),
        Err(e) => panic!("expected TooLarge, got {e}"),
        Ok(_) => panic!("a surface over the device's limits was uploaded"),
    }
}

#[test]
fn data_larger_than_one_storage_buffer_binding_is_refused_with_both_sizes() {
    let baked = brick_wall();
    let bytes = baked.data_bytes() as u64;
    let Some(message) = refusal(&baked, |l| wgpu::Limits {
        max_storage_buffer_binding_size: bytes - 16,
        ..l
    }) else {
        return;
    };
    assert!(message.contains(&format!("{bytes} bytes")), "{message}");
    let limit = format!("{} bytes", bytes - 16);
    assert!(message.contains(&limit), "{message}");
    // The limit is inclusive: data of exactly the largest binding uploads.
    let exact = context(|l| wgpu::Limits {
        max_storage_buffer_binding_size: bytes,
        ..l
    })
    .expect("the adapter opened above opens again");
    GpuSurface::upload(&exact, &baked).expect("data of exactly the limit uploads");
}

#[test]
fn data_larger_than_the_largest_buffer_is_refused() {
    let baked = brick_wall();
    let bytes = baked.data_bytes() as u64;
    let Some(message) = refusal(&baked, |l| wgpu::Limits {
        max_buffer_size: bytes - 16,
        ..l
    }) else {
        return;
    };
    let limit = format!("{} bytes", bytes - 16);
    assert!(message.contains(&limit), "{message}");
}

#[test]
fn a_grid_wider_than_the_largest_texture_is_refused_with_its_size() {
    let baked = brick_wall();
    let (nx, ny) = (baked.grid.nx, baked.grid.ny);
    let side = nx.max(ny) - 1;
    let Some(message) = refusal(&baked, |l| wgpu::Limits {
        max_texture_dimension_2d: side,
        ..l
    }) else {
        return;
    };
    assert!(message.contains(&format!("{nx}x{ny} texels")), "{message}");
    assert!(message.contains(&format!("limit of {side}")), "{message}");
}

#[test]
fn limits_above_the_adapters_are_refused() {
    let Some(adapter) = context(|l| l) else {
        return;
    };
    let above = adapter.limits().max_texture_dimension_2d + 1;
    match GpuContext::with_limits(Backend::Auto, |l| wgpu::Limits {
        max_texture_dimension_2d: above,
        ..l
    }) {
        Err(GpuError::Device(_)) => {}
        Err(e) => panic!("expected Device, got {e}"),
        Ok(_) => panic!("a device above the adapter's limits was opened"),
    }
}
