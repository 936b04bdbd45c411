//! The output targets of one image size: the colour texture and the AOV storage buffers.

use super::pipeline::COLOR_FORMAT;
use crate::context::GpuContext;

/// Output targets of one image size, kept between frames.
pub struct Targets {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// The colour target (RGBA8, sRGB-encoded by the shaders).
    pub color: wgpu::Texture,
    /// A view of [`Targets::color`], the render pass's attachment.
    pub color_view: wgpu::TextureView,
    /// 4 floats a pixel.
    pub position: wgpu::Buffer,
    /// 4 floats a pixel.
    pub normal: wgpu::Buffer,
    /// 1 float a pixel.
    pub depth: wgpu::Buffer,
    /// 1 i32 a pixel: material index + 1, so that a cleared buffer means "miss".
    pub material: wgpu::Buffer,
}

/// Bytes a pixel takes in the widest AOV buffer (position and normal: four f32s), which
/// bounds a frame's size by the device's buffer limits
/// ([`GpuContext::max_image_pixels`]).
pub const WIDEST_AOV_BYTES: u64 = 16;

impl GpuContext {
    /// The most pixels one frame may have on this device: the widest AOV buffer
    /// ([`WIDEST_AOV_BYTES`] a pixel) must fit both the largest buffer and the
    /// largest storage-buffer binding the device allows, and each side a texture.
    pub fn max_image_pixels(&self) -> u64 {
        let limits = self.limits();
        let bytes = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        let side = u64::from(self.max_texture_side());
        (bytes / WIDEST_AOV_BYTES).min(side * side)
    }
}

fn aov_buffer(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    super::pipeline::storage_buffer(
        device,
        label,
        bytes,
        wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
    )
}

impl Targets {
    /// Targets for `width` × `height` pixels.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("groovers colour"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            // A render pass's attachment; also storage, which the surface's trace pass
            // (a compute pass) writes.
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let pixels = width as u64 * height as u64;
        Self {
            width,
            height,
            color_view: color.create_view(&Default::default()),
            color,
            position: aov_buffer(device, "groovers position", pixels * WIDEST_AOV_BYTES),
            normal: aov_buffer(device, "groovers normal", pixels * WIDEST_AOV_BYTES),
            depth: aov_buffer(device, "groovers depth", pixels * 4),
            material: aov_buffer(device, "groovers material", pixels * 4),
        }
    }

    /// Bind-group entries 0 (`frame`, the frame uniform) and 1–4 (the AOV buffers): the
    /// bindings frame.wgsl declares.
    pub fn frame_entries<'a>(&'a self, frame: &'a wgpu::Buffer) -> Vec<wgpu::BindGroupEntry<'a>> {
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: frame.as_entire_binding(),
        }];
        entries.extend(self.aov_entries(1));
        entries
    }

    /// Bind-group entries of the AOV buffers at bindings `first` to `first + 3` (position,
    /// normal, depth, material), as [`crate::frame::layout::aovs`] lays them out.
    pub fn aov_entries(&self, first: u32) -> [wgpu::BindGroupEntry<'_>; 4] {
        let buffers = [&self.position, &self.normal, &self.depth, &self.material];
        [0, 1, 2, 3].map(|k| wgpu::BindGroupEntry {
            binding: first + k,
            resource: buffers[k as usize].as_entire_binding(),
        })
    }
}
