//! The real-geometry baseline (`mesh.wgsl`): the surface as triangles — an N × N vertex grid
//! of the height field (`geometry`), or a mesh of the solid itself, such as the exact mesh of
//! `groovers.exact_mesh`, which also holds undercuts (`triangles`) — rasterised with a depth
//! buffer, shadowed by a 2048² shadow map per directional light, shaded and written out like
//! the groovers shader.

mod geometry;
mod triangles;
mod view;

pub use geometry::{exact_vertex_heights, mesh_geometry_bytes, resample_vertex_heights};
pub use triangles::{TrianglesRef, VertexAttributes, triangle_geometry_bytes};
pub use view::{MeshUniform, SHADOW_MAP_LAYER_BYTES, SHADOW_MAP_SIDE};

use crate::maps::{self, MapTextures, MapsRef, check_size, map_bytes};
use geometry::{INDEX_BYTES, RING, VERTEX_BYTES, grid_geometry};
use glam::{DVec2, DVec3};
use groovers_core::scene::Material;
use groovers_gpu::frame::{self, FrameImages, FrameRequest, layout};
use groovers_gpu::uniforms::{FrameUniform, MAX_LIGHTS};
use groovers_gpu::{GpuContext, GpuError, wgsl};
use std::sync::Mutex;
use triangles::{ATTRIBUTE_BYTES, triangle_geometry};
use view::{box_corners, mesh_view_proj, shadow_uniform};
use wgpu::util::DeviceExt;

/// The mesh shader as compiled: the shared frame and shading, the maps, `mesh.wgsl`.
pub fn shader() -> String {
    wgsl::assemble(
        &[],
        &[
            wgsl::FRAME,
            wgsl::FRAME_BINDINGS,
            wgsl::LIGHTING,
            maps::SHADE,
            maps::WGSL,
            include_str!("mesh.wgsl"),
        ],
    )
}

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The largest grid side accepted (indices stay well inside u32, buffers inside the limits of
/// common adapters).
const MAX_VERTICES_PER_SIDE: u32 = 8193;

/// One shadow-map layer per shadowed directional light, kept by the surface between frames.
struct ShadowMaps {
    layers: u32,
    array_view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
}

/// A surface as a triangle mesh on the GPU: a vertex grid with the normal and material maps it
/// is shaded from, or a triangle list that carries its own normals and materials.
pub struct MeshSurface {
    maps: MapTextures,
    vertices: wgpu::Buffer,
    /// The grid's triangles; None for a triangle list (drawn in order, three vertices a
    /// triangle).
    indices: Option<wgpu::Buffer>,
    /// A triangle list's normals and materials ([`VertexAttributes`], one a vertex); None for
    /// the grid, which is shaded from the maps.
    attributes: Option<wgpu::Buffer>,
    /// Indices (the grid) or vertices (a triangle list) drawn.
    index_count: u32,
    /// The indices or vertices of the shadow casters (all but the base ring).
    caster_count: u32,
    /// Vertices per side of the grid; 0 for a triangle list.
    vertices_per_side: u32,
    size: DVec2,
    z_range: (f64, f64),
    /// The proxy's height: the highest vertex or height-map texel.
    h_top: f64,
    base_material: u32,
    fixed_bytes: usize,
    shadow: Mutex<Option<ShadowMaps>>,
}

impl MeshSurface {
    /// Uploads the `vertices_per_side`² grid over a plane of `size` whose vertex (i, j)
    /// (column i, row j, row 0 at the top) is at u = i·sx/(n − 1), v = sy − j·sy/(n − 1),
    /// h = `vertex_heights[j·n + i]` (the exact heights there, or
    /// [`resample_vertex_heights`]), with the normal and material maps of `maps` and the
    /// `materials` they index; the rectangle's sides are walls of `base_material`.
    pub fn upload(
        ctx: &GpuContext,
        maps: &MapsRef,
        vertex_heights: &[f32],
        vertices_per_side: u32,
        materials: &[Material],
        base_material: u32,
        size: DVec2,
    ) -> Result<Self, GpuError> {
        check_size(size)?;
        maps.check(ctx, materials.len())?;
        if base_material as usize >= materials.len() {
            return Err(GpuError::InvalidInput(format!(
                "base material {base_material}, but there are {} materials",
                materials.len()
            )));
        }
        let n = vertices_per_side;
        if !(2..=MAX_VERTICES_PER_SIDE).contains(&n) {
            return Err(GpuError::InvalidInput(format!(
                "vertices_per_side must be 2 to {MAX_VERTICES_PER_SIDE}, got {n}"
            )));
        }
        if vertex_heights.len() != n as usize * n as usize {
            return Err(GpuError::InvalidInput(format!(
                "{} vertex heights for a {n}x{n} grid",
                vertex_heights.len()
            )));
        }
        if vertex_heights.iter().any(|h| !h.is_finite()) {
            return Err(GpuError::InvalidInput(
                "the vertex heights must be finite".into(),
            ));
        }
        let (vertices, indices, caster_count) = grid_geometry(vertex_heights, n, size);
        let max_buffer = ctx.limits().max_buffer_size;
        let index_bytes = (indices.len() * INDEX_BYTES) as u64;
        if index_bytes > max_buffer {
            return Err(GpuError::TooLarge(format!(
                "a {n}x{n} grid needs a {index_bytes}-byte index buffer, more than this \
                 adapter's {max_buffer}"
            )));
        }
        let z_range = vertex_heights
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &h| {
                (lo.min(h as f64), hi.max(h as f64))
            });
        ctx.checked(|| {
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
            let maps_gpu = MapTextures::upload(ctx, maps, materials);
            let fixed_bytes = Self::fixed_bytes_for(n, maps.width, maps.height, materials.len());
            Ok(Self {
                maps: maps_gpu,
                vertices: buffer(
                    "groovers mesh vertices",
                    wgpu::BufferUsages::VERTEX,
                    bytemuck::cast_slice(&vertices),
                ),
                indices: Some(buffer(
                    "groovers mesh indices",
                    wgpu::BufferUsages::INDEX,
                    bytemuck::cast_slice(&indices),
                )),
                attributes: None,
                index_count: indices.len() as u32,
                caster_count,
                vertices_per_side: n,
                size,
                z_range,
                h_top: z_range.1.max(maps.height_range().1),
                base_material,
                fixed_bytes,
                shadow: Mutex::new(None),
            })
        })
    }

    /// Uploads a triangle mesh of the solid over a plane of `size` — positions in texture
    /// space (u, v, h), triangles counter-clockwise from outside, a material per triangle, such
    /// as `groovers.exact_mesh` builds — whose lowest point is `bottom`; each triangle is shaded
    /// with its own normal and material (no maps). Beyond the rectangle lies bare base of
    /// `base_material`: walls on its sides, from `bottom` to h = 0, and the base ring.
    pub fn upload_triangles(
        ctx: &GpuContext,
        mesh: &TrianglesRef,
        materials: &[Material],
        base_material: u32,
        size: DVec2,
        bottom: f64,
    ) -> Result<Self, GpuError> {
        check_size(size)?;
        triangles::validate(mesh, materials.len()).map_err(GpuError::InvalidInput)?;
        if base_material as usize >= materials.len() {
            return Err(GpuError::InvalidInput(format!(
                "base material {base_material}, but there are {} materials",
                materials.len()
            )));
        }
        if !bottom.is_finite() || bottom > 0.0 {
            return Err(GpuError::InvalidInput(format!(
                "bottom must be finite and at most 0, got {bottom}"
            )));
        }
        let (positions, attributes, caster_count) =
            triangle_geometry(mesh, size, bottom, base_material);
        let max_buffer = ctx.limits().max_buffer_size;
        let bytes = (attributes.len() * ATTRIBUTE_BYTES) as u64;
        if bytes > max_buffer || positions.len() > u32::MAX as usize {
            return Err(GpuError::TooLarge(format!(
                "{} triangles need a {bytes}-byte vertex buffer, more than this adapter's \
                 {max_buffer}",
                mesh.triangles.len()
            )));
        }
        let z_range = positions.iter().fold((bottom, 0.0f64), |(lo, hi), p| {
            (lo.min(p[2] as f64), hi.max(p[2] as f64))
        });
        // The maps are not read: a 1 × 1 placeholder fills their bindings.
        let placeholder = MapsRef {
            width: 1,
            height: 1,
            heights: &[0.0],
            normals: &[[0.0, 0.0, 1.0]],
            materials: &[0],
        };
        ctx.checked(|| {
            let buffer = |label, bytes: &[u8]| {
                ctx.device()
                    .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(label),
                        contents: bytes,
                        usage: wgpu::BufferUsages::VERTEX,
                    })
            };
            Ok(Self {
                maps: MapTextures::upload(ctx, &placeholder, materials),
                vertices: buffer("groovers mesh vertices", bytemuck::cast_slice(&positions)),
                indices: None,
                attributes: Some(buffer(
                    "groovers mesh vertex attributes",
                    bytemuck::cast_slice(&attributes),
                )),
                index_count: positions.len() as u32,
                caster_count,
                vertices_per_side: 0,
                size,
                z_range,
                h_top: z_range.1,
                base_material,
                fixed_bytes: Self::triangle_bytes_for(mesh.triangles.len(), materials.len()),
                shadow: Mutex::new(None),
            })
        })
    }

    /// What [`MeshSurface::bytes`] is for a triangle mesh of `triangles` triangles and a
    /// table of `materials`, before any shadow map: its vertex buffers
    /// ([`triangle_geometry_bytes`]), the 1 × 1 placeholder maps (18 bytes) and the table (32
    /// bytes a material).
    pub fn triangle_bytes_for(triangles: usize, materials: usize) -> usize {
        triangle_geometry_bytes(triangles) + map_bytes(1, 1, materials)
    }

    /// Bytes on the GPU: vertex and index buffers, normal and material maps, material table,
    /// and the shadow maps allocated so far (one 2048² Depth32Float layer per directional
    /// light of the last shadowed frame; none before the first).
    pub fn bytes(&self) -> usize {
        self.fixed_bytes + self.shadow_map_layers() as usize * SHADOW_MAP_LAYER_BYTES
    }

    /// What [`MeshSurface::bytes`] is before any shadow map: the geometry of an `n` × `n`
    /// grid ([`mesh_geometry_bytes`]), normal and material maps of `width` × `height` texels
    /// (18 bytes a texel) and a table of `materials` (32 bytes each). Each shadow-map layer
    /// adds [`SHADOW_MAP_LAYER_BYTES`].
    pub fn fixed_bytes_for(n: u32, width: u32, height: u32, materials: usize) -> usize {
        mesh_geometry_bytes(n) + map_bytes(width, height, materials)
    }

    /// How many shadow-map layers the surface holds now.
    pub fn shadow_map_layers(&self) -> u32 {
        self.shadow
            .lock()
            .map(|s| s.as_ref().map_or(0, |s| s.layers))
            .unwrap_or(0)
    }

    /// Vertices per side of the grid; 0 for a triangle list.
    pub fn vertices_per_side(&self) -> u32 {
        self.vertices_per_side
    }
}

/// The compiled pipelines of `mesh.wgsl` (shadow map, depth pre-pass, shading) and their
/// buffers.
struct MeshPipeline {
    vertex_layout: wgpu::BindGroupLayout,
    shade_layout: wgpu::BindGroupLayout,
    shadow_pipeline: wgpu::RenderPipeline,
    prepass_pipeline: wgpu::RenderPipeline,
    shade_pipeline: wgpu::RenderPipeline,
    /// The shading pass of a triangle list (`vs_exact`, `fs_exact`: its own normals and
    /// materials, from a second vertex buffer).
    shade_exact_pipeline: wgpu::RenderPipeline,
    frame: wgpu::Buffer,
    shadows: wgpu::Buffer,
    /// Buffer k holds layer index k (`ShadowLayer` in the shader).
    layer_buffers: Vec<wgpu::Buffer>,
    /// Bound where a frame has no shadow maps.
    no_shadows: wgpu::TextureView,
    /// The depth pre-pass target, of the last image size.
    depth: Mutex<Option<(u32, u32, wgpu::TextureView)>>,
}

fn depth_texture(
    device: &wgpu::Device,
    label: &str,
    width: u32,
    height: u32,
    layers: u32,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: DEPTH_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    })
}

fn array_view(texture: &wgpu::Texture) -> wgpu::TextureView {
    texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    })
}

impl MeshPipeline {
    fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
        frame::build_pipeline(device, "mesh", &shader(), |module| {
            let vertex = wgpu::ShaderStages::VERTEX;
            let vertex_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("groovers mesh depth passes"),
                entries: &[
                    layout::uniform(0, vertex),
                    layout::uniform(8, vertex),
                    layout::uniform(11, vertex),
                ],
            });
            let mut entries = layout::frame_and_aovs();
            entries.extend(MapTextures::layout());
            entries.push(layout::uniform(8, wgpu::ShaderStages::FRAGMENT));
            entries.push(layout::texture_of(
                9,
                wgpu::TextureSampleType::Depth,
                wgpu::TextureViewDimension::D2Array,
            ));
            entries.push(layout::texture(10, wgpu::TextureSampleType::Depth));
            let shade_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("groovers mesh shading"),
                entries: &entries,
            });
            let depth_layout =
                frame::pipeline_layout(device, "groovers mesh depth passes", &vertex_layout);
            let shade_pipeline_layout =
                frame::pipeline_layout(device, "groovers mesh shading", &shade_layout);
            let attributes = [wgpu::VertexAttribute {
                format: wgpu::VertexFormat::Float32x3,
                offset: 0,
                shader_location: 0,
            }];
            let buffers = [Some(wgpu::VertexBufferLayout {
                array_stride: VERTEX_BYTES as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })];
            let primitive = wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            };
            let depth_only = |label, entry| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&depth_layout),
                    vertex: wgpu::VertexState {
                        module,
                        entry_point: Some(entry),
                        compilation_options: Default::default(),
                        buffers: &buffers,
                    },
                    primitive,
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(true),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: wgpu::MultisampleState::default(),
                    fragment: None,
                    multiview_mask: None,
                    cache: None,
                })
            };
            let shadow_pipeline = depth_only("groovers mesh shadow map", "vs_shadow");
            let prepass_pipeline = depth_only("groovers mesh depth pre-pass", "vs_mesh");
            let shade_pipeline = frame::color_pipeline(
                device,
                "groovers mesh shading",
                &shade_pipeline_layout,
                module,
                ("vs_mesh", "fs_mesh"),
                &buffers,
                &[],
            );
            let exact_attributes = [
                wgpu::VertexAttribute {
                    format: wgpu::VertexFormat::Float32x3,
                    offset: 0,
                    shader_location: 1,
                },
                wgpu::VertexAttribute {
                    format: wgpu::VertexFormat::Uint32,
                    offset: 12,
                    shader_location: 2,
                },
            ];
            let exact_buffers = [
                buffers[0].clone(),
                Some(wgpu::VertexBufferLayout {
                    array_stride: ATTRIBUTE_BYTES as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &exact_attributes,
                }),
            ];
            let shade_exact_pipeline = frame::color_pipeline(
                device,
                "groovers mesh shading (triangles)",
                &shade_pipeline_layout,
                module,
                ("vs_exact", "fs_exact"),
                &exact_buffers,
                &[],
            );
            let layer_buffers = (0..MAX_LIGHTS as u32)
                .map(|k| {
                    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("groovers mesh shadow layer"),
                        contents: bytemuck::bytes_of(&[k, 0u32, 0, 0]),
                        usage: wgpu::BufferUsages::UNIFORM,
                    })
                })
                .collect();
            Self {
                vertex_layout,
                shade_layout,
                shadow_pipeline,
                prepass_pipeline,
                shade_pipeline,
                shade_exact_pipeline,
                frame: frame::uniform_buffer(
                    device,
                    "groovers mesh frame",
                    std::mem::size_of::<FrameUniform>(),
                ),
                shadows: frame::uniform_buffer(
                    device,
                    "groovers mesh shadows",
                    std::mem::size_of::<MeshUniform>(),
                ),
                layer_buffers,
                no_shadows: array_view(&depth_texture(device, "groovers no shadows", 1, 1, 1)),
                depth: Mutex::new(None),
            }
        })
    }

    /// The depth pre-pass target for `width` × `height`, made anew when the size changes.
    fn depth_view(
        &self,
        device: &wgpu::Device,
        width: u32,
        height: u32,
    ) -> Result<wgpu::TextureView, GpuError> {
        let mut guard = self
            .depth
            .lock()
            .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
        if let Some((w, h, v)) = guard.as_ref()
            && (*w, *h) == (width, height)
        {
            return Ok(v.clone());
        }
        let view = depth_texture(device, "groovers mesh depth", width, height, 1)
            .create_view(&Default::default());
        *guard = Some((width, height, view.clone()));
        Ok(view)
    }
}

impl MeshSurface {
    /// The shadow maps for `layers` layers (views of the array and of each layer), made anew
    /// when the count changes.
    fn shadow_views(
        &self,
        device: &wgpu::Device,
        layers: u32,
    ) -> Result<Option<(wgpu::TextureView, Vec<wgpu::TextureView>)>, GpuError> {
        if layers == 0 {
            return Ok(None);
        }
        let mut guard = self
            .shadow
            .lock()
            .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
        if guard.as_ref().is_none_or(|s| s.layers != layers) {
            let texture = depth_texture(
                device,
                "groovers mesh shadow maps",
                SHADOW_MAP_SIDE,
                SHADOW_MAP_SIDE,
                layers,
            );
            let layer_views = (0..layers)
                .map(|k| {
                    texture.create_view(&wgpu::TextureViewDescriptor {
                        dimension: Some(wgpu::TextureViewDimension::D2),
                        base_array_layer: k,
                        array_layer_count: Some(1),
                        ..Default::default()
                    })
                })
                .collect();
            *guard = Some(ShadowMaps {
                layers,
                array_view: array_view(&texture),
                layer_views,
            });
        }
        let s = guard.as_ref().expect("shadow maps were just made");
        Ok(Some((s.array_view.clone(), s.layer_views.clone())))
    }
}

/// What a mesh frame's passes need.
struct MeshFrame {
    depth_passes: Vec<wgpu::BindGroup>,
    shading: wgpu::BindGroup,
    depth_view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
}

impl MeshSurface {
    /// Renders one frame as real geometry on `ctx` and reads back the AOVs `request` asks for
    /// (as `GpuContext::render` does for the groovers shader).
    pub fn render(
        &self,
        ctx: &GpuContext,
        request: &FrameRequest,
    ) -> Result<FrameImages, GpuError> {
        self.frames(ctx, request, 1, true).map(frame::first)
    }

    /// Renders `count` mesh frames (shadow maps, depth pre-pass, shading) without readback;
    /// each one's seconds from submission to completion.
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
        let surface = self;
        let p = ctx.resource(|ctx| MeshPipeline::new(ctx.device()))?;
        let corners = box_corners(surface.size, surface.z_range);
        let mut uniform = FrameUniform::new(
            request.view,
            surface.size,
            request.width,
            request.height,
            surface.h_top,
            frame::aov_mask(request.aovs),
        );
        let r = RING * surface.size.x.max(surface.size.y);
        let ring = [(-r, -r), (surface.size.x + r, -r), (-r, surface.size.y + r)]
            .map(|(x, y)| DVec3::new(x, y, 0.0));
        let ring = [
            ring[0],
            ring[1],
            ring[2],
            DVec3::new(ring[1].x, ring[2].y, 0.0),
        ];
        uniform.view_proj =
            mesh_view_proj(request.view, request.width, request.height, &corners, &ring)
                .as_mat4()
                .to_cols_array_2d();
        let (mut shadows, layers) = shadow_uniform(request.view, &corners);
        shadows.base[0] = surface.base_material;
        frame::run_frames(
            ctx,
            request,
            count,
            readback,
            |targets| {
                ctx.queue()
                    .write_buffer(&p.frame, 0, bytemuck::bytes_of(&uniform));
                ctx.queue()
                    .write_buffer(&p.shadows, 0, bytemuck::bytes_of(&shadows));
                let depth_view = p.depth_view(ctx.device(), request.width, request.height)?;
                let shadow = surface.shadow_views(ctx.device(), layers)?;
                let (shadow_array, layer_views) = match shadow {
                    Some((a, l)) => (a, l),
                    None => (p.no_shadows.clone(), Vec::new()),
                };
                let depth_passes = p
                    .layer_buffers
                    .iter()
                    .take(layers.max(1) as usize)
                    .map(|layer| {
                        ctx.device().create_bind_group(&wgpu::BindGroupDescriptor {
                            label: Some("groovers mesh depth passes"),
                            layout: &p.vertex_layout,
                            entries: &[
                                wgpu::BindGroupEntry {
                                    binding: 0,
                                    resource: p.frame.as_entire_binding(),
                                },
                                wgpu::BindGroupEntry {
                                    binding: 8,
                                    resource: p.shadows.as_entire_binding(),
                                },
                                wgpu::BindGroupEntry {
                                    binding: 11,
                                    resource: layer.as_entire_binding(),
                                },
                            ],
                        })
                    })
                    .collect();
                let mut entries = targets.frame_entries(&p.frame);
                entries.extend(surface.maps.entries());
                entries.push(wgpu::BindGroupEntry {
                    binding: 8,
                    resource: p.shadows.as_entire_binding(),
                });
                entries.push(wgpu::BindGroupEntry {
                    binding: 9,
                    resource: wgpu::BindingResource::TextureView(&shadow_array),
                });
                entries.push(wgpu::BindGroupEntry {
                    binding: 10,
                    resource: wgpu::BindingResource::TextureView(&depth_view),
                });
                let shading = ctx.device().create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("groovers mesh shading"),
                    layout: &p.shade_layout,
                    entries: &entries,
                });
                Ok(MeshFrame {
                    depth_passes,
                    shading,
                    depth_view,
                    layer_views,
                })
            },
            |f: &MeshFrame, targets, encoder| {
                let depth_pass = |encoder: &mut wgpu::CommandEncoder,
                                  label,
                                  view: &wgpu::TextureView,
                                  pipeline: &wgpu::RenderPipeline,
                                  bind_group: &wgpu::BindGroup,
                                  count: u32| {
                    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some(label),
                        color_attachments: &[],
                        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                            view,
                            depth_ops: Some(wgpu::Operations {
                                load: wgpu::LoadOp::Clear(1.0),
                                store: wgpu::StoreOp::Store,
                            }),
                            stencil_ops: None,
                        }),
                        timestamp_writes: None,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(0, bind_group, &[]);
                    pass.set_vertex_buffer(0, surface.vertices.slice(..));
                    surface.draw(&mut pass, count);
                };
                for (view, bind_group) in f.layer_views.iter().zip(&f.depth_passes) {
                    depth_pass(
                        encoder,
                        "groovers mesh shadow map",
                        view,
                        &p.shadow_pipeline,
                        bind_group,
                        surface.caster_count,
                    );
                }
                depth_pass(
                    encoder,
                    "groovers mesh depth pre-pass",
                    &f.depth_view,
                    &p.prepass_pipeline,
                    &f.depth_passes[0],
                    surface.index_count,
                );
                let mut pass = frame::begin_shading_pass(
                    encoder,
                    "groovers mesh shading",
                    targets,
                    uniform.background,
                );
                match &surface.attributes {
                    Some(attributes) => {
                        pass.set_pipeline(&p.shade_exact_pipeline);
                        pass.set_vertex_buffer(1, attributes.slice(..));
                    }
                    None => pass.set_pipeline(&p.shade_pipeline),
                }
                pass.set_bind_group(0, &f.shading, &[]);
                pass.set_vertex_buffer(0, surface.vertices.slice(..));
                surface.draw(&mut pass, surface.index_count);
            },
        )
    }

    /// Draws the first `count` indices (the grid) or vertices (a triangle list).
    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, count: u32) {
        match &self.indices {
            Some(indices) => {
                pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..count, 0, 0..1);
            }
            None => pass.draw(0..count, 0..1),
        }
    }
}
