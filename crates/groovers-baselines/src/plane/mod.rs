//! The textured-plane baseline (`plane.wgsl`): the plane quad with one RGBA8 texture,
//! sampled per pixel and written out unshaded — a full-screen pass's cost on this adapter.

use crate::maps::check_size;
use glam::DVec2;
use groovers_gpu::frame::{self, FrameImages, FrameRequest, layout, upload_texture};
use groovers_gpu::uniforms::FrameUniform;
use groovers_gpu::{GpuContext, GpuError, wgsl};

/// The mask bit (frame `flags.z`, injected into the shader as `AOV_MATERIAL`) that makes the
/// plane write its material AOV. The other renderers always write it, so that their frame
/// times pay for the same outputs as groovers'; the plane writes only what is asked.
const AOV_MATERIAL: u32 = 8;

/// The plane shader as compiled: the shared frame, then `plane.wgsl`.
pub fn shader() -> String {
    wgsl::assemble(
        &[("AOV_MATERIAL", AOV_MATERIAL)],
        &[
            wgsl::FRAME,
            wgsl::FRAME_BINDINGS,
            include_str!("plane.wgsl"),
        ],
    )
}

/// An RGBA8 texture over a plane of `size`, on the GPU.
pub struct TexturedPlane {
    view: wgpu::TextureView,
    size: DVec2,
    bytes: usize,
}

impl TexturedPlane {
    /// Uploads `rgba` (`width` × `height` texels of 4 bytes, row-major, row 0 at the top of the
    /// plane, v = sy), which the plane shows as it is (sRGB-encoded bytes go out unchanged).
    pub fn upload(
        ctx: &GpuContext,
        rgba: &[u8],
        width: u32,
        height: u32,
        size: DVec2,
    ) -> Result<Self, GpuError> {
        check_size(size)?;
        let max = ctx.max_texture_side();
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GpuError::TooLarge(format!(
                "a {width}x{height} texture does not fit this adapter (1 to {max} texels per side)"
            )));
        }
        let bytes = width as usize * height as usize * 4;
        if rgba.len() != bytes {
            return Err(GpuError::InvalidInput(format!(
                "{} bytes for a {width}x{height} RGBA8 texture (expected {bytes})",
                rgba.len()
            )));
        }
        ctx.checked(|| {
            let texture = upload_texture(
                ctx,
                "groovers plane texture",
                width,
                height,
                wgpu::TextureFormat::Rgba8Unorm,
                rgba,
            );
            Ok(Self {
                view: texture.create_view(&Default::default()),
                size,
                bytes,
            })
        })
    }

    /// Bytes uploaded: the texture.
    pub fn bytes(&self) -> usize {
        self.bytes
    }
}

/// The compiled pipeline of `plane.wgsl`, its sampler and uniform buffer.
struct PlanePipeline {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
    frame: wgpu::Buffer,
}

impl PlanePipeline {
    fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
        frame::build_pipeline(device, "plane", &shader(), |module| {
            let mut entries = layout::frame_and_aovs();
            entries.push(layout::texture(
                5,
                wgpu::TextureSampleType::Float { filterable: true },
            ));
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 6,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            });
            let group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("groovers plane"),
                entries: &entries,
            });
            let pipeline_layout = frame::pipeline_layout(device, "groovers plane", &group);
            let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("groovers plane"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            });
            Self {
                layout: group,
                pipeline: frame::color_pipeline(
                    device,
                    "groovers plane",
                    &pipeline_layout,
                    module,
                    ("vs_plane", "fs_plane"),
                    &[],
                    &[],
                ),
                sampler,
                frame: frame::uniform_buffer(
                    device,
                    "groovers plane frame",
                    std::mem::size_of::<FrameUniform>(),
                ),
            }
        })
    }
}

impl TexturedPlane {
    /// Renders one frame of the textured plane on `ctx` and reads back the AOVs `request`
    /// asks for: colour = the texture (bilinear), position, normal +z, depth, material 0.
    pub fn render(
        &self,
        ctx: &GpuContext,
        request: &FrameRequest,
    ) -> Result<FrameImages, GpuError> {
        self.frames(ctx, request, 1, true).map(frame::first)
    }

    /// Renders `count` frames of the textured plane (colour only) without readback; each
    /// one's seconds from submission to completion.
    pub fn time(
        &self,
        ctx: &GpuContext,
        request: &FrameRequest,
        count: usize,
    ) -> Result<Vec<f64>, GpuError> {
        self.frames(ctx, request, count, false).map(frame::seconds)
    }

    fn frames(
        &self,
        ctx: &GpuContext,
        request: &FrameRequest,
        count: usize,
        readback: bool,
    ) -> Result<Vec<FrameImages>, GpuError> {
        let plane = self;
        let p = ctx.resource(|ctx| PlanePipeline::new(ctx.device()))?;
        let aovs = request.aovs;
        let material = if readback && (aovs.material || aovs.depth) {
            AOV_MATERIAL
        } else {
            0
        };
        let mask = if readback {
            frame::aov_mask(aovs) | material
        } else {
            0
        };
        let uniform = FrameUniform::new(
            request.view,
            plane.size,
            request.width,
            request.height,
            0.0,
            mask,
        );
        frame::run_frames(
            ctx,
            request,
            count,
            readback,
            |targets| {
                ctx.queue()
                    .write_buffer(&p.frame, 0, bytemuck::bytes_of(&uniform));
                let mut entries = targets.frame_entries(&p.frame);
                entries.push(wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::TextureView(&plane.view),
                });
                entries.push(wgpu::BindGroupEntry {
                    binding: 6,
                    resource: wgpu::BindingResource::Sampler(&p.sampler),
                });
                Ok(ctx.device().create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("groovers plane"),
                    layout: &p.layout,
                    entries: &entries,
                }))
            },
            |bind_group, targets, encoder| {
                frame::draw_quad(
                    encoder,
                    "groovers plane",
                    targets,
                    uniform.background,
                    &p.pipeline,
                    bind_group,
                );
            },
        )
    }
}
