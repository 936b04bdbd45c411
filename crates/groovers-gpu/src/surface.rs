//! A baked surface uploaded to the GPU: the grid texture and the data texture (paper §3.1).

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::frame::upload_texture;
use groovers_core::BakedSurface;

/// The two textures of a baked surface on one device, and what the frame uniform needs of it.
pub struct GpuSurface {
    pub(crate) grid_view: wgpu::TextureView,
    pub(crate) data_view: wgpu::TextureView,
    /// Height of the proxy geometry: the highest protrusion (docs/semantics.md, "The mesh's extent").
    pub h_top: f64,
    /// Bytes uploaded (both textures).
    pub bytes: usize,
    /// The texture-space rectangle the surface covers (the plane's size).
    pub extent: glam::DVec2,
}

impl GpuSurface {
    /// Uploads `baked` to the device of `ctx`.
    pub fn upload(ctx: &GpuContext, baked: &BakedSurface) -> Result<Self, GpuError> {
        let max = ctx.max_texture_side();
        let t = &baked.textures;
        for (what, w, h) in [
            ("grid texture", baked.grid.nx, baked.grid.ny),
            ("data texture", t.data_width, t.data_height),
        ] {
            if w > max || h > max {
                return Err(GpuError::TooLarge(format!(
                    "the {what} is {w}x{h} texels, more than this adapter's limit of {max} per side"
                )));
            }
        }
        ctx.checked(|| {
            let grid = upload_texture(
                ctx,
                "groovers grid",
                baked.grid.nx,
                baked.grid.ny,
                wgpu::TextureFormat::Rgba32Uint,
                bytemuck::cast_slice(&t.grid_texels),
            );
            let data = upload_texture(
                ctx,
                "groovers data",
                t.data_width,
                t.data_height,
                wgpu::TextureFormat::Rgba32Float,
                bytemuck::cast_slice(&t.data_texels),
            );
            Ok(Self {
                grid_view: grid.create_view(&Default::default()),
                data_view: data.create_view(&Default::default()),
                h_top: baked.slab.1,
                bytes: baked.grid_bytes() + baked.data_bytes(),
                extent: baked.grid.extent,
            })
        })
    }
}
