//! A baked surface uploaded to the GPU: the grid texture and the data texture (paper §3.1), the
//! latter as a storage buffer of its texels.

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::frame::{Targets, layout, upload_texture};
use crate::mesh::GpuMesh;
use crate::specialization::Specialization;
use groovers_core::BakedSurface;
use groovers_core::bake::occupancy::occupancy;
use groovers_core::mesh::TangentFrames;

/// How a surface's frames are rendered (docs/performance.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Passes {
    /// Every pixel of the proxy traced whole in the fragment stage.
    One,
    /// A cheap first pass finishes the pixels that see bare base and queues the rest for a
    /// compute pass running the whole tracer.
    Two,
}

/// The largest share of occupied sub-cells for which [`Passes::Two`] is chosen: denser surfaces
/// would queue nearly every pixel, and there the one-pass renderer is faster.
pub const TWO_PASS_MAX_OCCUPANCY: f64 = 0.5;

impl Passes {
    /// The renderer for a surface of `h_top` whose sub-cells are `occupied` (a share, 0 to 1):
    /// two passes where the first can finish pixels (grooves only, so the proxy is the base)
    /// and features leave most of the surface bare. `GROOVERS_PASSES=one|two` in the
    /// environment overrides the choice, for tests and benches.
    pub fn choose(h_top: f64, occupied: f64) -> Self {
        match std::env::var("GROOVERS_PASSES").as_deref() {
            Ok("one") => return Passes::One,
            Ok("two") => return Passes::Two,
            _ => {}
        }
        if h_top == 0.0 && occupied <= TWO_PASS_MAX_OCCUPANCY {
            Passes::Two
        } else {
            Passes::One
        }
    }
}

/// The textures of a baked surface on one device, and what the frame uniform needs of it.
pub struct GpuSurface {
    pub(crate) grid_view: wgpu::TextureView,
    /// The data texture's texels in a storage buffer (`shaders/surface/data_buffer.wgsl`).
    pub(crate) data: wgpu::Buffer,
    /// Per cell, its 8 × 8 sub-cell occupancy bits (the first pass's bare-base test).
    pub(crate) occupancy_view: wgpu::TextureView,
    /// Height of the proxy geometry: the highest protrusion (docs/semantics.md, "The mesh's extent").
    pub h_top: f64,
    /// One pass or two.
    pub passes: Passes,
    /// What of the tracer's code its pipelines keep (round caps, perturbations; the AOV writes
    /// are kept or dropped per frame, `Specialization::for_frame`).
    pub specialization: Specialization,
    /// Bytes uploaded (the textures and the data buffer).
    pub bytes: usize,
    /// The texture-space rectangle the surface covers (the plane's size).
    pub extent: glam::DVec2,
    /// The mesh the surface lies on, where it is not the plane (whose proxy the shaders make).
    pub mesh: Option<GpuMesh>,
}

impl GpuSurface {
    /// Uploads `baked` to the device of `ctx`.
    pub fn upload(ctx: &GpuContext, baked: &BakedSurface) -> Result<Self, GpuError> {
        let max = ctx.max_texture_side();
        let t = &baked.textures;
        let (w, h) = (baked.grid.nx, baked.grid.ny);
        if w > max || h > max {
            return Err(GpuError::TooLarge(format!(
                "the grid texture is {w}x{h} texels, more than this adapter's limit of {max} per side"
            )));
        }
        let data_bytes = std::mem::size_of_val(t.data_texels.as_slice()) as u64;
        let limits = ctx.limits();
        let max_data = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        if data_bytes > max_data {
            return Err(GpuError::TooLarge(format!(
                "the data texture is {data_bytes} bytes, more than the {max_data} bytes this \
                 adapter binds as one storage buffer"
            )));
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
            // Created unmapped and written through the queue: `create_buffer_init` maps the
            // buffer at creation, which panics on a lost device instead of failing the upload.
            let data = ctx.device().create_buffer(&wgpu::BufferDescriptor {
                label: Some("groovers data"),
                size: data_bytes,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            ctx.queue()
                .write_buffer(&data, 0, bytemuck::cast_slice(&t.data_texels));
            let occupancy_bits = occupancy(baked);
            let occupancy = upload_texture(
                ctx,
                "groovers occupancy",
                baked.grid.nx,
                baked.grid.ny,
                wgpu::TextureFormat::Rg32Uint,
                bytemuck::cast_slice(&occupancy_bits),
            );
            let set: u32 = occupancy_bits
                .iter()
                .map(|b| b[0].count_ones() + b[1].count_ones())
                .sum();
            let sub_cells = occupancy_bits.len() as f64 * 64.0;
            Ok(Self {
                passes: Passes::choose(baked.slab.1, set as f64 / sub_cells.max(1.0)),
                specialization: Specialization::of(baked),
                grid_view: grid.create_view(&Default::default()),
                occupancy_view: occupancy.create_view(&Default::default()),
                data,
                h_top: baked.slab.1,
                bytes: baked.grid_bytes() + baked.data_bytes() + occupancy_bits.len() * 8,
                extent: baked.grid.extent,
                mesh: None,
            })
        })
    }

    /// Uploads `baked` lying on the mesh of `frames` (its triangles and tangent frames) to the
    /// device of `ctx`: its frames are drawn by the mesh passes (`crate::mesh`). `wrap` is the
    /// band of texture space whose u wraps around the mesh (`Mesh::uv_wrap`).
    pub fn upload_on_mesh(
        ctx: &GpuContext,
        baked: &BakedSurface,
        frames: &TangentFrames,
        wrap: Option<(f64, f64)>,
    ) -> Result<Self, GpuError> {
        let mut surface = Self::upload(ctx, baked)?;
        surface.mesh = Some(GpuMesh::upload(ctx, frames, surface.h_top, wrap)?);
        Ok(surface)
    }
}

/// Group 0 of every surface pass, the mesh's too: frame uniform, grid texture, the data
/// texture's texels (a storage buffer), AOV buffers.
pub(crate) fn surface_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let shaded = wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE;
    let texture = |binding, sample_type| {
        layout::texture_in(binding, shaded, sample_type, wgpu::TextureViewDimension::D2)
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("groovers surface"),
        entries: &[
            layout::uniform(0, wgpu::ShaderStages::VERTEX | shaded),
            texture(1, wgpu::TextureSampleType::Uint),
            layout::storage_in(2, shaded, true),
            layout::storage_in(3, shaded, false),
            layout::storage_in(4, shaded, false),
            layout::storage_in(5, shaded, false),
            layout::storage_in(6, shaded, false),
        ],
    })
}

/// Group 0 of a frame of `surface` into `targets` (layout [`surface_layout`]).
pub(crate) fn surface_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniform: &wgpu::Buffer,
    surface: &GpuSurface,
    targets: &Targets,
) -> wgpu::BindGroup {
    let mut entries = vec![
        wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 1,
            resource: wgpu::BindingResource::TextureView(&surface.grid_view),
        },
        wgpu::BindGroupEntry {
            binding: 2,
            resource: surface.data.as_entire_binding(),
        },
    ];
    entries.extend(targets.aov_entries(3));
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("groovers surface"),
        layout,
        entries: &entries,
    })
}
