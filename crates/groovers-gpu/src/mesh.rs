//! Features on a mesh with UVs (paper §3; `shaders/surface/mesh_pass.wgsl`): the mesh's tangent
//! frames uploaded as a vertex buffer, and a frame of it in three passes over its shell (the
//! mesh pushed out by the highest protrusion): the shell's exits, its nearest entries, and the
//! tracer at each entry in that fragment's tangent frame.

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::frame::{self, FrameImages, FrameRequest, Targets, layout};
use crate::render::{surface_group, surface_layout};
use crate::shaders;
use crate::surface::GpuSurface;
use crate::uniforms::FrameUniform;
use glam::{DVec3, Vec3};
use groovers_core::mesh::TangentFrames;
use std::collections::HashMap;
use std::sync::Mutex;

/// Floats a vertex: position 3, normal 3, tangent 4, uv 2, scale 3, push 3 (`vs_shell`).
const VERTEX_FLOATS: usize = 18;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
const EXIT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
/// What the exit target clears to: `NO_EXIT` of mesh_pass.wgsl.
const NO_EXIT: f64 = 1e30;

/// A mesh's triangles and tangent frames on the device.
pub struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    /// The corners of the shell's bounding box (the frame's depth range encloses them).
    corners: [DVec3; 8],
    /// `mesh_wrap` of mesh_pass.wgsl: the band whose u wraps around the mesh.
    wrap: wgpu::Buffer,
}

/// Per vertex, the shell's direction: one unit of offset along it moves each face meeting at
/// the vertex's position by one unit along that face's normal. With `a` the mean of the unit
/// normals of every vertex at that position, it is `a / |a|²`: `n` on a smooth mesh, and on a
/// box's corner the corner's diagonal, so the faces pushed out still meet (no cracks along
/// edges where the vertices are split).
fn shell_directions(frames: &TangentFrames) -> Vec<DVec3> {
    let key = |p: DVec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    let mut sums: HashMap<[u64; 3], (DVec3, Vec<DVec3>)> = HashMap::new();
    for (p, n) in frames.positions.iter().zip(&frames.normals) {
        let entry = sums.entry(key(*p)).or_default();
        // Each distinct normal once: a vertex split by UVs alone must not weigh twice.
        if !entry.1.iter().any(|m| (*m - *n).length_squared() < 1e-18) {
            entry.1.push(*n);
            entry.0 += *n;
        }
    }
    frames
        .positions
        .iter()
        .zip(&frames.normals)
        .map(|(p, n)| {
            let (sum, normals) = &sums[&key(*p)];
            let a = *sum / normals.len() as f64;
            // Opposite normals (a sheet's two sides) cancel: push along the vertex's own.
            if a.length_squared() < 1e-6 {
                *n
            } else {
                a / a.length_squared()
            }
        })
        .collect()
}

impl GpuMesh {
    /// Uploads `frames` to the device of `ctx`, its shell pushed out by `h_top` height units;
    /// `wrap` is the band of texture space whose u wraps around the mesh, (period, v_max)
    /// (`groovers_core::scene::Mesh::uv_wrap`).
    pub fn upload(
        ctx: &GpuContext,
        frames: &TangentFrames,
        h_top: f64,
        wrap: Option<(f64, f64)>,
    ) -> Result<Self, GpuError> {
        if frames.indices.is_empty() {
            return Err(GpuError::Wgpu("the mesh has no triangles".into()));
        }
        let push = shell_directions(frames);
        let mut data = Vec::with_capacity(frames.positions.len() * VERTEX_FLOATS);
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for i in 0..frames.positions.len() {
            let p = frames.positions[i];
            let scale = frames.height_scale[i];
            let shell = p + push[i] * (scale * h_top);
            lo = lo.min(shell).min(p);
            hi = hi.max(shell).max(p);
            let [lu, lv] = frames.uv_lengths[i];
            let v3 = |v: DVec3| v.as_vec3().to_array();
            data.extend(v3(p));
            data.extend(v3(frames.normals[i]));
            data.extend(frames.tangents[i].map(|x| x as f32));
            data.extend(frames.uvs[i].as_vec2().to_array());
            data.extend(Vec3::new(lu as f32, lv as f32, scale as f32).to_array());
            data.extend(v3(push[i]));
        }
        let indices: Vec<u32> = frames.indices.iter().flatten().copied().collect();
        let (period, v_max) = wrap.unwrap_or((0.0, 0.0));
        let buffer = |label, usage, bytes: &[u8]| {
            let b = ctx.device().create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes.len() as u64,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            ctx.queue().write_buffer(&b, 0, bytes);
            b
        };
        let corners = [0, 1, 2, 3, 4, 5, 6, 7].map(|k| {
            DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            )
        });
        ctx.checked(|| {
            Ok(Self {
                vertices: buffer(
                    "groovers mesh vertices",
                    wgpu::BufferUsages::VERTEX,
                    bytemuck::cast_slice(&data),
                ),
                indices: buffer(
                    "groovers mesh indices",
                    wgpu::BufferUsages::INDEX,
                    bytemuck::cast_slice(&indices),
                ),
                index_count: indices.len() as u32,
                corners,
                wrap: buffer(
                    "groovers mesh wrap",
                    wgpu::BufferUsages::UNIFORM,
                    bytemuck::cast_slice(&[period as f32, v_max as f32, 0.0, 0.0]),
                ),
            })
        })
    }
}

/// The mesh passes' pipelines (made once per context).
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
    fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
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
                            compilation_options: Default::default(),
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
                            compilation_options: Default::default(),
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
        let p = self.resource(|ctx| MeshPipeline::new(ctx.device()))?;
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
