//! The textured-plane baseline (`shaders/plane.wgsl`): the plane quad with one RGBA8 texture,
//! sampled per pixel and written out unshaded — a full-screen pass's cost on this adapter.

use crate::baseline::{
    aov_mask, build_pipeline, check_size, color_attachment, frame_entries, layout, run_frames,
    uniform_buffer, upload_texture,
};
use crate::context::GpuContext;
use crate::error::GpuError;
use crate::render::{COLOR_FORMAT, FrameImages, FrameRequest};
use crate::uniforms::FrameUniform;
use glam::DVec2;

/// `AOV_MATERIAL` of the shaders' frame.wgsl: the plane writes its material AOV only then.
const AOV_MATERIAL: u32 = 8;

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

/// The compiled pipeline of `shaders/plane.wgsl`, its sampler and uniform buffer.
pub(crate) struct PlanePipeline {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
    frame: wgpu::Buffer,
}

impl PlanePipeline {
    pub(crate) fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
        build_pipeline(device, "plane", crate::PLANE_SHADER, |module| {
            let mut entries = layout::frame_and_aovs().to_vec();
            entries.push(layout::texture(
                5,
                wgpu::TextureSampleType::Float { filterable: true },
                wgpu::TextureViewDimension::D2,
            ));
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 6,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            });
            let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("groovers plane"),
                entries: &entries,
            });
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("groovers plane"),
                bind_group_layouts: &[Some(&bind_layout)],
                immediate_size: 0,
            });
            let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("groovers plane"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_plane"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState {
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_plane"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            });
            let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("groovers plane"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            });
            Self {
                layout: bind_layout,
                pipeline,
                sampler,
                frame: uniform_buffer(
                    device,
                    "groovers plane frame",
                    std::mem::size_of::<FrameUniform>(),
                ),
            }
        })
    }
}

impl GpuContext {
    /// Renders one frame of the textured plane and reads back the AOVs `request` asks for:
    /// colour = the texture (bilinear), position, normal +z, depth, material 0.
    pub fn render_plane(
        &self,
        plane: &TexturedPlane,
        request: &FrameRequest,
    ) -> Result<FrameImages, GpuError> {
        self.plane_frames(plane, request, 1, true)
            .map(|mut v| v.remove(0))
    }

    /// Renders `count` frames of the textured plane (colour only) without readback; each
    /// one's seconds from submission to completion.
    pub fn time_plane(
        &self,
        plane: &TexturedPlane,
        request: &FrameRequest,
        count: usize,
    ) -> Result<Vec<f64>, GpuError> {
        Ok(self
            .plane_frames(plane, request, count, false)?
            .into_iter()
            .map(|f| f.gpu_seconds)
            .collect())
    }

    fn plane_frames(
        &self,
        plane: &TexturedPlane,
        request: &FrameRequest,
        count: usize,
        readback: bool,
    ) -> Result<Vec<FrameImages>, GpuError> {
        let p = self.plane_pipeline()?;
        let aovs = request.aovs;
        let material = if readback && (aovs.material || aovs.depth) {
            AOV_MATERIAL
        } else {
            0
        };
        let mask = if readback {
            aov_mask(aovs) | material
        } else {
            0
        };
        let frame = FrameUniform::new(
            request.view,
            plane.size,
            request.width,
            request.height,
            0.0,
            mask,
        );
        run_frames(
            self,
            request,
            count,
            readback,
            |targets| {
                self.queue
                    .write_buffer(&p.frame, 0, bytemuck::bytes_of(&frame));
                let mut entries = frame_entries(&p.frame, targets).to_vec();
                entries.push(wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::TextureView(&plane.view),
                });
                entries.push(wgpu::BindGroupEntry {
                    binding: 6,
                    resource: wgpu::BindingResource::Sampler(&p.sampler),
                });
                Ok(self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("groovers plane"),
                    layout: &p.layout,
                    entries: &entries,
                }))
            },
            |bind_group, targets, encoder| {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("groovers plane"),
                    color_attachments: &[Some(color_attachment(targets, &frame))],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&p.pipeline);
                pass.set_bind_group(0, bind_group, &[]);
                pass.draw(0..6, 0..1);
            },
        )
    }
}
