//! The real-geometry baseline (`shaders/mesh.wgsl`): the surface as an N × N vertex grid,
//! rasterised with a depth buffer, shadowed by a 2048² shadow map per directional light,
//! shaded and written out like the groovers shader.

use crate::baseline::{
    MapTextures, MapsRef, aov_mask, build_pipeline, check_size, color_attachment, frame_entries,
    layout, map_bytes, run_frames, uniform_buffer,
};
use crate::context::GpuContext;
use crate::error::GpuError;
use crate::render::{COLOR_FORMAT, FrameImages, FrameRequest};
use crate::uniforms::{FrameUniform, MAX_LIGHTS, MeshUniform};
use bytemuck::Zeroable;
use glam::{DMat4, DVec2, DVec3, DVec4};
use groovers_core::camera::{CameraFrame, view_projection};
use groovers_core::scene::{Light, Material, Projection, View};
use std::sync::Mutex;
use wgpu::util::DeviceExt;

/// Texels per side of each directional light's shadow map.
pub const SHADOW_MAP_SIDE: u32 = 2048;
/// Bytes of one shadow-map layer (Depth32Float).
pub const SHADOW_MAP_LAYER_BYTES: usize = SHADOW_MAP_SIDE as usize * SHADOW_MAP_SIDE as usize * 4;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// A vertex: its position, three f32.
const VERTEX_BYTES: usize = 12;
/// An index: u32.
const INDEX_BYTES: usize = 4;
/// The largest grid side accepted (indices stay well inside u32, buffers inside the limits of
/// common adapters).
const MAX_VERTICES_PER_SIDE: u32 = 8193;

/// Bytes of the vertex and index buffers of an `n` × `n` vertex grid with its four sides and
/// the base ring around it: n² + 4n + 8 vertices of 12 bytes, 2(n − 1)² + 8(n − 1) + 8
/// triangles of three u32 indices.
pub fn mesh_geometry_bytes(n: u32) -> usize {
    let n = n as usize;
    let cells = n.saturating_sub(1);
    (n * n + 4 * n + 8) * VERTEX_BYTES + (cells * cells + 4 * cells + 4) * 6 * INDEX_BYTES
}

/// How far the flat base around the rectangle reaches, in units of its larger side.
const RING: f64 = 4.0;

/// The heights at the vertices of an `n` × `n` grid over a plane of `size`, filtered
/// bilinearly from `maps` (whose texels hold the heights at their centres; outside the texel
/// centres' rectangle the edge texels continue). An approximation of the exact heights at the
/// vertices, within the bilinear error of the map; give exact ones to [`MeshSurface::upload`]
/// where the caller can evaluate the surface there. Vertex (i, j) (column i, row j, row 0 at
/// the top) is at u = i·sx/(n − 1), v = sy − j·sy/(n − 1).
pub fn resample_vertex_heights(maps: &MapsRef, n: u32, size: DVec2) -> Vec<f32> {
    let (w, h) = (maps.width as usize, maps.height as usize);
    let at = |c: i64, max: usize| c.clamp(0, max as i64 - 1) as usize;
    let step = DVec2::new(size.x, size.y) / (n.max(2) - 1) as f64;
    let mut out = Vec::with_capacity(n as usize * n as usize);
    for j in 0..n {
        for i in 0..n {
            let (u, v) = (i as f64 * step.x, size.y - j as f64 * step.y);
            let fx = u / size.x * w as f64 - 0.5;
            let fy = (size.y - v) / size.y * h as f64 - 0.5;
            let (x0, y0) = (fx.floor(), fy.floor());
            let (wx, wy) = (fx - x0, fy - y0);
            let (x0, y0) = (x0 as i64, y0 as i64);
            let t = |x: i64, y: i64| maps.heights[at(y, h) * w + at(x, w)] as f64;
            let top = t(x0, y0) * (1.0 - wx) + t(x0 + 1, y0) * wx;
            let bottom = t(x0, y0 + 1) * (1.0 - wx) + t(x0 + 1, y0 + 1) * wx;
            out.push((top * (1.0 - wy) + bottom * wy) as f32);
        }
    }
    out
}

/// The exact heights at the vertices of an `n` × `n` grid over `baked`'s rectangle (vertex
/// (i, j) at u = i·sx/(n − 1), v = sy − j·sy/(n − 1), row 0 at the top): the top surface a
/// vertical ray meets there ([`groovers_core::maps::top_surface`], DESIGN §3), rows spread
/// over the machine's cores.
pub fn exact_vertex_heights(
    baked: &groovers_core::BakedSurface,
    surface: &groovers_core::scene::Surface,
    n: u32,
) -> Vec<f32> {
    let n = n.max(2) as usize;
    let size = baked.grid.extent;
    let step = size / (n - 1) as f64;
    let mut out = vec![0.0f32; n * n];
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    let rows_per = n.div_ceil(threads);
    std::thread::scope(|scope| {
        for (chunk, rows) in out.chunks_mut(rows_per * n).enumerate() {
            scope.spawn(move || {
                for (k, h) in rows.iter_mut().enumerate() {
                    let (j, i) = (chunk * rows_per + k / n, k % n);
                    // The last row and column land exactly on the far edges.
                    let u = if i == n - 1 {
                        size.x
                    } else {
                        i as f64 * step.x
                    };
                    let v = if j == n - 1 {
                        0.0
                    } else {
                        size.y - j as f64 * step.y
                    };
                    *h = groovers_core::maps::top_surface(baked, surface, DVec2::new(u, v)).height
                        as f32;
                }
            });
        }
    });
    out
}

/// The vertex positions and triangle indices of the grid (each quad split along the diagonal
/// from its top-left to its bottom-right vertex), and the rectangle's four sides: vertical
/// strips from each edge vertex to the base h = 0. Beyond the rectangle texture space is bare
/// base (docs/semantics.md), so where a groove runs off the edge its end is closed by such a
/// wall, and a ridge's end is one; where the edge lies on the base the strip has no area.
/// Last, that bare base itself: a flat ring at h = 0 around the rectangle, [`RING`] times the
/// plane's larger side wide, which rays entering the proxy (lifted to the highest ridge) may
/// reach beyond the edge. Returns the vertices, the indices, and how many of the indices come
/// before the ring's (the shadow casters).
fn grid_geometry(heights: &[f32], n: u32, size: DVec2) -> (Vec<[f32; 3]>, Vec<u32>, u32) {
    let step = size / (n - 1) as f64;
    let mut vertices = Vec::with_capacity(n as usize * (n as usize + 4));
    for j in 0..n {
        for i in 0..n {
            vertices.push([
                (i as f64 * step.x) as f32,
                (size.y - j as f64 * step.y) as f32,
                heights[(j * n + i) as usize],
            ]);
        }
    }
    let mut indices = Vec::with_capacity(((n as usize - 1).pow(2) + 4 * (n as usize - 1)) * 6);
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let a = j * n + i;
            let (b, c, d) = (a + 1, a + n, a + n + 1);
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    // The sides: top row, bottom row, left column, right column of the grid.
    let sides: [Box<dyn Fn(u32) -> u32>; 4] = [
        Box::new(|k| k),
        Box::new(move |k| (n - 1) * n + k),
        Box::new(move |k| k * n),
        Box::new(move |k| k * n + n - 1),
    ];
    for side in sides {
        let base = vertices.len() as u32;
        for k in 0..n {
            let [x, y, _] = vertices[side(k) as usize];
            vertices.push([x, y, 0.0]);
        }
        for k in 0..n - 1 {
            let (a, b) = (side(k), side(k + 1));
            let (c, d) = (base + k, base + k + 1);
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    let casters = indices.len() as u32;
    let base = vertices.len() as u32;
    let r = RING * size.x.max(size.y);
    for (x, y, dx, dy) in [
        (0.0, 0.0, -r, -r),
        (size.x, 0.0, r, -r),
        (size.x, size.y, r, r),
        (0.0, size.y, -r, r),
    ] {
        vertices.push([x as f32, y as f32, 0.0]);
        vertices.push([(x + dx) as f32, (y + dy) as f32, 0.0]);
    }
    for k in 0..4 {
        let (a, b) = (base + 2 * k, base + 2 * k + 1);
        let (c, d) = (base + (2 * k + 2) % 8, base + (2 * k + 3) % 8);
        indices.extend_from_slice(&[a, b, d, a, d, c]);
    }
    (vertices, indices, casters)
}

/// One shadow-map layer per shadowed directional light, kept by the surface between frames.
struct ShadowMaps {
    layers: u32,
    array_view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
}

/// A surface as a triangle mesh on the GPU, with its normal and material maps.
pub struct MeshSurface {
    maps: MapTextures,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    /// The indices of the shadow casters (the grid and its sides, not the base ring).
    caster_count: u32,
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
        let max_buffer = ctx.limits.max_buffer_size;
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
                let b = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: bytes.len() as u64,
                    usage: usage | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                ctx.queue.write_buffer(&b, 0, bytes);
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
                indices: buffer(
                    "groovers mesh indices",
                    wgpu::BufferUsages::INDEX,
                    bytemuck::cast_slice(&indices),
                ),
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

    /// Vertices per side of the grid.
    pub fn vertices_per_side(&self) -> u32 {
        self.vertices_per_side
    }
}

/// The corners of the box [0, sx] × [0, sy] × [z0, z1].
fn box_corners(size: DVec2, z: (f64, f64)) -> [DVec3; 8] {
    let mut c = [DVec3::ZERO; 8];
    for (k, corner) in c.iter_mut().enumerate() {
        *corner = DVec3::new(
            if k & 1 == 0 { 0.0 } else { size.x },
            if k & 2 == 0 { 0.0 } else { size.y },
            if k & 4 == 0 { z.0 } else { z.1 },
        );
    }
    c
}

/// The camera's world → clip matrix with its depth range fitted to the mesh (the groovers
/// proxy's range is far too loose for a depth buffer): from the nearest corner of its bounding
/// box (everything seen lies beyond the proxy, inside the box) to the farthest of the box and
/// the base ring (`ring`, the ring's outer corners).
fn mesh_view_proj(
    view: &View,
    width: u32,
    height: u32,
    corners: &[DVec3; 8],
    ring: &[DVec3; 4],
) -> DMat4 {
    let frame = CameraFrame::new(&view.camera);
    let depth = |c: &DVec3| (*c - frame.eye).dot(frame.forward);
    let lo = corners.iter().map(depth).fold(f64::INFINITY, f64::min);
    let hi = corners
        .iter()
        .chain(ring)
        .map(depth)
        .fold(f64::NEG_INFINITY, f64::max);
    let pad = 1e-3 * (hi - lo).max(1e-6);
    let (near, far) = match view.camera.projection {
        Projection::Perspective { .. } => {
            let far = (hi + pad).max(1e-3);
            ((lo - pad).max(far * 1e-5), far)
        }
        Projection::Orthographic { .. } => {
            let far = (hi + pad).max(pad);
            ((lo - pad).max(0.0), far)
        }
    };
    view_projection(&view.camera, width, height, near, far)
}

/// An orthographic projection along −`to_light` enclosing `corners`, depth 0 nearest the
/// light, and one texel's world size and the depth range (world units).
fn light_view_proj(to_light: DVec3, corners: &[DVec3; 8]) -> (DMat4, f64, f64) {
    let f = -to_light.normalize();
    let hint = if f.z.abs() < 0.99 { DVec3::Z } else { DVec3::Y };
    let right = f.cross(hint).normalize();
    let up = right.cross(f);
    let range = |axis: DVec3| {
        corners
            .iter()
            .map(|c| c.dot(axis))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            })
    };
    let pad = |(lo, hi): (f64, f64)| {
        let p = 1e-3 * (hi - lo) + 1e-6;
        (lo - p, hi + p)
    };
    let (x0, x1) = pad(range(right));
    let (y0, y1) = pad(range(up));
    let (z0, z1) = pad(range(f));
    let row = |axis: DVec3, scale: f64, offset: f64| {
        DVec4::new(axis.x * scale, axis.y * scale, axis.z * scale, offset)
    };
    let m = DMat4::from_cols(
        row(right, 2.0 / (x1 - x0), -2.0 * x0 / (x1 - x0) - 1.0),
        row(up, 2.0 / (y1 - y0), -2.0 * y0 / (y1 - y0) - 1.0),
        row(f, 1.0 / (z1 - z0), -z0 / (z1 - z0)),
        DVec4::W,
    )
    .transpose();
    let texel = (x1 - x0).max(y1 - y0) / SHADOW_MAP_SIDE as f64;
    (m, texel, z1 - z0)
}

/// The shadow uniform of `view` over `corners`, and how many layers it uses.
fn shadow_uniform(view: &View, corners: &[DVec3; 8]) -> (MeshUniform, u32) {
    let mut u = MeshUniform::zeroed();
    for l in u.layer_of.iter_mut() {
        l[0] = -1;
    }
    let mut layers = 0u32;
    if !view.render.shadows {
        return (u, 0);
    }
    for (i, light) in view.lights.iter().take(MAX_LIGHTS).enumerate() {
        if let Light::Directional { to_light, .. } = light {
            let (m, texel, depth_range) = light_view_proj(*to_light, corners);
            let k = layers as usize;
            u.light_view_proj[k] = m.as_mat4().to_cols_array_2d();
            // One texel of slope bias per unit of tan θ, and one texel constant (depth units).
            let texel_depth = (texel / depth_range) as f32;
            u.bias[k] = [texel_depth, texel_depth, 0.0, 0.0];
            u.layer_of[i][0] = layers as i32;
            layers += 1;
        }
    }
    (u, layers)
}

/// The compiled pipelines of `shaders/mesh.wgsl` (shadow map, depth pre-pass, shading) and
/// their buffers.
pub(crate) struct MeshPipeline {
    vertex_layout: wgpu::BindGroupLayout,
    shade_layout: wgpu::BindGroupLayout,
    shadow_pipeline: wgpu::RenderPipeline,
    prepass_pipeline: wgpu::RenderPipeline,
    shade_pipeline: wgpu::RenderPipeline,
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
    pub(crate) fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
        build_pipeline(device, "mesh", crate::MESH_SHADER, |module| {
            let vertex = wgpu::ShaderStages::VERTEX;
            let vertex_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("groovers mesh depth passes"),
                entries: &[
                    layout::uniform(0, vertex),
                    layout::uniform(8, vertex),
                    layout::uniform(11, vertex),
                ],
            });
            let mut entries = layout::frame_and_aovs().to_vec();
            entries.extend(layout::maps());
            entries.push(layout::uniform(8, wgpu::ShaderStages::FRAGMENT));
            entries.push(layout::texture(
                9,
                wgpu::TextureSampleType::Depth,
                wgpu::TextureViewDimension::D2Array,
            ));
            entries.push(layout::texture(
                10,
                wgpu::TextureSampleType::Depth,
                wgpu::TextureViewDimension::D2,
            ));
            let shade_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("groovers mesh shading"),
                entries: &entries,
            });
            let pipeline_layout = |label, l: &wgpu::BindGroupLayout| {
                device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some(label),
                    bind_group_layouts: &[Some(l)],
                    immediate_size: 0,
                })
            };
            let depth_layout = pipeline_layout("groovers mesh depth passes", &vertex_layout);
            let shade_pipeline_layout = pipeline_layout("groovers mesh shading", &shade_layout);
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
            let shade_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("groovers mesh shading"),
                layout: Some(&shade_pipeline_layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_mesh"),
                    compilation_options: Default::default(),
                    buffers: &buffers,
                },
                primitive,
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_mesh"),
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
                frame: uniform_buffer(
                    device,
                    "groovers mesh frame",
                    std::mem::size_of::<FrameUniform>(),
                ),
                shadows: uniform_buffer(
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

impl GpuContext {
    /// Renders one frame of `surface` as real geometry and reads back the AOVs `request`
    /// asks for (as [`GpuContext::render`] does for the groovers shader).
    pub fn render_mesh(
        &self,
        surface: &MeshSurface,
        request: &FrameRequest,
    ) -> Result<FrameImages, GpuError> {
        self.mesh_frames(surface, request, 1, true)
            .map(|mut v| v.remove(0))
    }

    /// Renders `count` mesh frames (shadow maps, depth pre-pass, shading) without readback;
    /// each one's seconds from submission to completion.
    pub fn time_mesh(
        &self,
        surface: &MeshSurface,
        request: &FrameRequest,
        count: usize,
    ) -> Result<Vec<f64>, GpuError> {
        Ok(self
            .mesh_frames(surface, request, count, false)?
            .into_iter()
            .map(|f| f.gpu_seconds)
            .collect())
    }

    fn mesh_frames(
        &self,
        surface: &MeshSurface,
        request: &FrameRequest,
        count: usize,
        readback: bool,
    ) -> Result<Vec<FrameImages>, GpuError> {
        let p = self.mesh_pipeline()?;
        let corners = box_corners(surface.size, surface.z_range);
        let mut frame = FrameUniform::new(
            request.view,
            surface.size,
            request.width,
            request.height,
            surface.h_top,
            aov_mask(request.aovs),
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
        frame.view_proj =
            mesh_view_proj(request.view, request.width, request.height, &corners, &ring)
                .as_mat4()
                .to_cols_array_2d();
        let (mut shadows, layers) = shadow_uniform(request.view, &corners);
        shadows.base[0] = surface.base_material;
        run_frames(
            self,
            request,
            count,
            readback,
            |targets| {
                self.queue
                    .write_buffer(&p.frame, 0, bytemuck::bytes_of(&frame));
                self.queue
                    .write_buffer(&p.shadows, 0, bytemuck::bytes_of(&shadows));
                let depth_view = p.depth_view(&self.device, request.width, request.height)?;
                let shadow = surface.shadow_views(&self.device, layers)?;
                let (shadow_array, layer_views) = match shadow {
                    Some((a, l)) => (a, l),
                    None => (p.no_shadows.clone(), Vec::new()),
                };
                let depth_passes = p
                    .layer_buffers
                    .iter()
                    .take(layers.max(1) as usize)
                    .map(|layer| {
                        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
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
                let mut entries = frame_entries(&p.frame, targets).to_vec();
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
                let shading = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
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
                    pass.set_index_buffer(surface.indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..count, 0, 0..1);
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
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("groovers mesh shading"),
                    color_attachments: &[Some(color_attachment(targets, &frame))],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&p.shade_pipeline);
                pass.set_bind_group(0, &f.shading, &[]);
                pass.set_vertex_buffer(0, surface.vertices.slice(..));
                pass.set_index_buffer(surface.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..surface.index_count, 0, 0..1);
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_covers_the_plane_row_zero_at_the_top() {
        let heights: Vec<f32> = (0..9).map(|k| k as f32).collect();
        let (v, idx, casters) = grid_geometry(&heights, 3, DVec2::new(2.0, 1.0));
        assert_eq!(v[0], [0.0, 1.0, 0.0]);
        assert_eq!(v[2], [2.0, 1.0, 2.0]);
        assert_eq!(v[8], [2.0, 0.0, 8.0]);
        // The sides' other ends lie on the base: the right side's last one.
        assert_eq!(v[9 + 3 * 3 + 2], [2.0, 0.0, 0.0]);
        assert_eq!(casters as usize, (4 + 4 * 2) * 6);
        // Then the base ring: 8 vertices, 4 quads, 8 units out (4 times the larger side).
        assert_eq!(v.len(), 9 + 4 * 3 + 8);
        assert_eq!(v[9 + 12 + 1], [-8.0, -8.0, 0.0]);
        assert_eq!(idx.len(), casters as usize + 4 * 6);
        assert!(idx.iter().all(|&i| (i as usize) < v.len()));
        assert_eq!(mesh_geometry_bytes(3), v.len() * 12 + idx.len() * 4);
    }

    #[test]
    fn resampling_hits_texel_centres_and_clamps_at_the_edges() {
        // A 2x2 map whose texel centres are at u, v ∈ {0.25, 0.75}; heights 1, 2 / 3, 4.
        let heights = [1.0, 2.0, 3.0, 4.0];
        let maps = MapsRef {
            width: 2,
            height: 2,
            heights: &heights,
            normals: &[[0.0, 0.0, 1.0]; 4],
            materials: &[0; 4],
        };
        // 5 vertices per side: u = 0, 0.25, 0.5, 0.75, 1.
        let h = resample_vertex_heights(&maps, 5, DVec2::ONE);
        // Row 1 (v = 0.75) is the top texel row: columns at 0.25 and 0.75 are texels 1 and 2.
        assert_eq!(h[5 + 1], 1.0);
        assert_eq!(h[5 + 3], 2.0);
        assert_eq!(h[5 + 2], 1.5);
        // Corners clamp to the corner texels.
        assert_eq!(h[0], 1.0);
        assert_eq!(h[24], 4.0);
    }

    #[test]
    fn light_projection_maps_the_box_into_clip_space() {
        let corners = box_corners(DVec2::new(1.0, 2.0), (-0.1, 0.05));
        for to_light in [
            DVec3::Z,
            DVec3::new(0.3, -0.4, 0.85),
            DVec3::new(1.0, 0.0, 0.1),
        ] {
            let (m, texel, range) = light_view_proj(to_light, &corners);
            assert!(texel > 0.0 && range > 0.0);
            for c in corners {
                let p = m * c.extend(1.0);
                assert!(p.x.abs() < 1.0 && p.y.abs() < 1.0, "{p}");
                assert!(p.z > 0.0 && p.z < 1.0, "{p}");
            }
            // Nearer the light means a smaller depth.
            let a = m * DVec4::new(0.5, 0.5, 0.0, 1.0);
            let b = m * (DVec3::new(0.5, 0.5, 0.0) + to_light.normalize() * 0.01).extend(1.0);
            assert!(b.z < a.z);
        }
    }
}
