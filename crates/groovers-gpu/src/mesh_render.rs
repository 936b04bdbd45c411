//! A frame of a surface on a mesh (paper §3; `shaders/surface/mesh_pass.wgsl`): three passes
//! over the mesh's shell (the mesh pushed out by the highest protrusion): the shell's exits, its
//! nearest entries, and the tracer at each entry in that fragment's tangent frame.

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::frame::{self, FrameImages, FrameRequest, Targets, layout};
use crate::mesh::{GpuMesh, VERTEX_FLOATS};
use crate::shaders;
use crate::specialization::{Specialization, Specialized};
use crate::surface::{GpuSurface, surface_group, surface_layout};
use crate::uniforms::FrameUniform;
use std::sync::Mutex;

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
const EXIT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
/// What the exit target clears to: `NO_EXIT` of mesh_pass.wgsl.
const NO_EXIT: f64 = 1e30;

/// The mesh passes' pipelines for surfaces of one [`Specialization`] (made once per context).
struct MeshPipeline {
    surface_layout: wgpu::BindGroupLayout,
    /// Group 1 of the shading pass: the entries' depth and the exits' distances.
    shade_layout: wgpu::BindGroupLayout,
    exit: wgpu::RenderPipeline,
    entry: wgpu::RenderPipeline,
    shade: wgpu::RenderPipeline,
    uniform: wgpu::Buffer,
}

impl MeshPipeline {
    fn new(device: &wgpu::Device, specialization: Specialization) -> Result<Self, GpuError> {
        let constants = specialization.constants();
        let surface_layout = surface_layout(device);
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let shade_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("groovers mesh shading"),
            entries: &[
                layout::texture_in(
                    0,
                    fragment,
                    wgpu::TextureSampleType::Depth,
                    wgpu::TextureViewDimension::D2,
                ),
                layout::texture_in(
                    1,
                    fragment,
                    wgpu::TextureSampleType::Float { filterable: false },
                    wgpu::TextureViewDimension::D2,
                ),
                layout::uniform(2, fragment),
            ],
        });
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x2, 4 => Float32x3,
            5 => Float32x3
        ];
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: (VERTEX_FLOATS * 4) as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        })];
        let depth = |write: bool| {
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(write),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            })
        };
        let color = |format| {
            [Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })]
        };
        let source = shaders::mesh_pass();
        frame::build_pipeline(device, "groovers mesh", &source, |module| {
            let only_surface =
                frame::pipeline_layout_of(device, "groovers mesh shell", &[&surface_layout]);
            let shading = frame::pipeline_layout_of(
                device,
                "groovers mesh shading",
                &[&surface_layout, &shade_layout],
            );
            let pipeline =
                |label,
                 layout: &wgpu::PipelineLayout,
                 cull,
                 depth_stencil,
                 fragment: Option<(&str, &[Option<wgpu::ColorTargetState>])>| {
                    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                        label: Some(label),
                        layout: Some(layout),
                        vertex: wgpu::VertexState {
                            module,
                            entry_point: Some("vs_shell"),
                            compilation_options: wgpu::PipelineCompilationOptions {
                                constants: &constants,
                                ..Default::default()
                            },
                            buffers: &buffers,
                        },
                        primitive: wgpu::PrimitiveState {
                            cull_mode: Some(cull),
                            ..Default::default()
                        },
                        depth_stencil,
                        multisample: wgpu::MultisampleState::default(),
                        fragment: fragment.map(|(entry, targets)| wgpu::FragmentState {
                            module,
                            entry_point: Some(entry),
                            compilation_options: wgpu::PipelineCompilationOptions {
                                constants: &constants,
                                ..Default::default()
                            },
                            targets,
                        }),
                        multiview_mask: None,
                        cache: None,
                    })
                };
            let exit_targets = color(EXIT_FORMAT);
            let shade_targets = color(frame::COLOR_FORMAT);
            Self {
                exit: pipeline(
                    "groovers mesh exits",
                    &only_surface,
                    wgpu::Face::Front,
                    depth(true),
                    Some(("fs_shell_exit", &exit_targets)),
                ),
                entry: pipeline(
                    "groovers mesh entries",
                    &only_surface,
                    wgpu::Face::Back,
                    depth(true),
                    None,
                ),
                shade: pipeline(
                    "groovers mesh shading",
                    &shading,
                    wgpu::Face::Back,
                    None,
                    Some(("fs_mesh", &shade_targets)),
                ),
                uniform: frame::uniform_buffer(
                    device,
                    "groovers mesh frame",
                    std::mem::size_of::<FrameUniform>(),
                ),
                surface_layout,
                shade_layout,
            }
        })
    }
}

/// The exit distances and the depth buffer of one image size.
struct MeshTargets {
    size: (u32, u32),
    exit_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl MeshTargets {
    fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let texture = |label, format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                        | wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        Self {
            size: (width, height),
            exit_view: texture("groovers mesh exits", EXIT_FORMAT),
            depth_view: texture("groovers mesh depth", DEPTH_FORMAT),
        }
    }
}

/// The mesh targets of the last image size, shared as the frame's own targets are (only used
/// inside [`frame::run_frames`], which holds those meanwhile).
#[derive(Default)]
struct SharedMeshTargets(Mutex<Option<MeshTargets>>);

/// What every frame of a mesh's [`frame::run_frames`] call binds.
struct MeshBound {
    surface: wgpu::BindGroup,
    shading: wgpu::BindGroup,
    exit_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl GpuContext {
    /// Renders `count` frames of `surface` on `mesh` (see [`GpuContext::render`]).
    pub(crate) fn render_mesh_frames(
        &self,
        surface: &GpuSurface,
        mesh: &GpuMesh,
        request: &FrameRequest,
        count: usize,
        readback: bool,
    ) -> Result<Vec<FrameImages>, GpuError> {
        let pipelines = self.resource(|_| Ok(Specialized::<MeshPipeline>::default()))?;
        let p = pipelines.get(
            surface
                .specialization
                .for_frame(request.aovs, &request.view.lights),
            |s| MeshPipeline::new(self.device(), s),
        )?;
        let shared = self.resource(|_| Ok(SharedMeshTargets::default()))?;
        let uniform = FrameUniform::enclosing(
            request.view,
            &mesh.corners,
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
            |targets: &Targets| {
                self.queue()
                    .write_buffer(&p.uniform, 0, bytemuck::bytes_of(&uniform));
                let mut slot = shared
                    .0
                    .lock()
                    .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
                let size = (targets.width, targets.height);
                if slot.as_ref().is_none_or(|t| t.size != size) {
                    *slot = Some(MeshTargets::new(self.device(), size.0, size.1));
                }
                let t = slot.as_ref().expect("the mesh targets were just made");
                let shading = self.device().create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("groovers mesh shading"),
                    layout: &p.shade_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(&t.depth_view),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(&t.exit_view),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: mesh.wrap.as_entire_binding(),
                        },
                    ],
                });
                Ok(MeshBound {
                    surface: surface_group(
                        self.device(),
                        &p.surface_layout,
                        &p.uniform,
                        surface,
                        targets,
                    ),
                    shading,
                    exit_view: t.exit_view.clone(),
                    depth_view: t.depth_view.clone(),
                })
            },
            |bound, targets, encoder| {
                let depth_attachment = || wgpu::RenderPassDepthStencilAttachment {
                    view: &bound.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                };
                let draw = |pass: &mut wgpu::RenderPass<'_>| {
                    pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                    pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..mesh.index_count, 0, 0..1);
                };
                {
                    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some("groovers mesh exits"),
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view: &bound.exit_view,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Clear(wgpu::Color {
                                    r: NO_EXIT,
                                    g: 0.0,
                                    b: 0.0,
                                    a: 0.0,
                                }),
                                store: wgpu::StoreOp::Store,
                            },
                        })],
                        depth_stencil_attachment: Some(depth_attachment()),
                        timestamp_writes: None,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    pass.set_pipeline(&p.exit);
                    pass.set_bind_group(0, &bound.surface, &[]);
                    draw(&mut pass);
                }
                {
                    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some("groovers mesh entries"),
                        color_attachments: &[],
                        depth_stencil_attachment: Some(depth_attachment()),
                        timestamp_writes: None,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    pass.set_pipeline(&p.entry);
                    pass.set_bind_group(0, &bound.surface, &[]);
                    draw(&mut pass);
                }
                let mut pass = frame::begin_shading_pass(
                    encoder,
                    "groovers mesh shading",
                    targets,
                    uniform.background,
                );
                pass.set_pipeline(&p.shade);
                pass.set_bind_group(0, &bound.surface, &[]);
                pass.set_bind_group(1, &bound.shading, &[]);
                draw(&mut pass);
            },
        )
    }
}
