//! The surface pipeline and one frame: proxy rasterised, fragments ray-traced, AOVs read back.

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::frame::{self, FrameImages, FrameRequest, layout};
use crate::surface::GpuSurface;
use crate::uniforms::FrameUniform;

/// The compiled pipeline of `shaders/groovers.wgsl` and its uniform buffer.
struct SurfacePipeline {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    uniform: wgpu::Buffer,
}

impl SurfacePipeline {
    fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
        frame::build_pipeline(device, "surface", crate::wgsl::SURFACE, |module| {
            let [position, normal, depth, material] = layout::aovs(3);
            let group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("groovers surface"),
                entries: &[
                    layout::frame(),
                    layout::texture(1, wgpu::TextureSampleType::Uint),
                    layout::texture(2, wgpu::TextureSampleType::Float { filterable: false }),
                    position,
                    normal,
                    depth,
                    material,
                ],
            });
            let pipeline_layout = frame::pipeline_layout(device, "groovers surface", &group);
            let pipeline = frame::color_pipeline(
                device,
                "groovers surface",
                &pipeline_layout,
                module,
                ("vs_proxy", "fs_surface"),
                &[],
            );
            Self {
                layout: group,
                pipeline,
                uniform: frame::uniform_buffer(
                    device,
                    "groovers frame",
                    std::mem::size_of::<FrameUniform>(),
                ),
            }
        })
    }
}

impl GpuContext {
    /// Renders one frame of `surface` and reads back the AOVs `request` asks for.
    pub fn render(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
    ) -> Result<FrameImages, GpuError> {
        self.render_frames(surface, request, 1, true)
            .map(frame::first)
    }

    /// Renders `count` frames without reading anything back and returns each one's seconds
    /// from submission to completion (for the benches).
    pub fn time_frames(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
        count: usize,
    ) -> Result<Vec<f64>, GpuError> {
        self.render_frames(surface, request, count, false)
            .map(frame::seconds)
    }

    fn render_frames(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
        count: usize,
        readback: bool,
    ) -> Result<Vec<FrameImages>, GpuError> {
        let p = self.resource(|ctx| SurfacePipeline::new(ctx.device()))?;
        let uniform = FrameUniform::new(
            request.view,
            surface.extent,
            request.width,
            request.height,
            surface.h_top,
            frame::aov_mask(request.aovs),
        );
        frame::run_frames(
            self,
            request,
            count,
            readback,
            |targets| {
                self.queue()
                    .write_buffer(&p.uniform, 0, bytemuck::bytes_of(&uniform));
                let mut entries = vec![
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: p.uniform.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&surface.grid_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::TextureView(&surface.data_view),
                    },
                ];
                entries.extend(targets.aov_entries(3));
                Ok(self.device().create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("groovers surface"),
                    layout: &p.layout,
                    entries: &entries,
                }))
            },
            |bind_group, targets, encoder| {
                frame::draw_quad(
                    encoder,
                    "groovers surface",
                    targets,
                    uniform.background,
                    &p.pipeline,
                    bind_group,
                );
            },
        )
    }
}
