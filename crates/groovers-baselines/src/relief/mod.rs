//! The relief-mapping baseline (`relief.wgsl`): the surface's height map ray-marched per
//! pixel (Policarpo & Oliveira 2005), shaded and written out like the groovers shader.

use crate::maps::{self, MapTextures, MapsRef, check_size, map_bytes};
use bytemuck::{Pod, Zeroable};
use glam::DVec2;
use groovers_core::scene::Material;
use groovers_gpu::frame::{self, FrameImages, FrameRequest, layout, upload_texture};
use groovers_gpu::uniforms::FrameUniform;
use groovers_gpu::{GpuContext, GpuError, wgsl};

/// The relief-mapping parameters, byte for byte as `struct Relief` in `relief.wgsl`
/// (`tests/shaders.rs` checks the size against naga's layout).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct ReliefUniform {
    /// h_min, h_max (the proxy's height), the shadow ray's start offset along the normal, the
    /// height tolerance of the shadow test (world units).
    pub slab: [f32; 4],
    /// Linear search steps N, binary refinement steps M, unused, unused.
    pub steps: [u32; 4],
}

/// The relief shader as compiled: the shared frame and shading, the maps, `relief.wgsl`.
pub fn shader() -> String {
    wgsl::assemble(
        &[],
        &[
            wgsl::FRAME,
            wgsl::FRAME_BINDINGS,
            wgsl::LIGHTING,
            maps::SHADE,
            maps::WGSL,
            include_str!("relief.wgsl"),
        ],
    )
}

/// The step counts of the relief march.
///
/// `linear` steps N split the ray's run through the height slab [h_min, h_max] into N equal
/// parts: detail thinner than (h_max − h_min)/N in height (or that over tan α across, at view
/// elevation α) can be stepped over, so grazing views want a larger N; the cost is linear in
/// N. The `binary` steps M then halve the bracket around the first crossing each: the hit is
/// within (h_max − h_min)/(N·2^(M+1)) of the (bilinear) height field, in height, for M more
/// samples. The self-shadow march towards each light takes N steps as well.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReliefSteps {
    /// Linear search steps N (1 to [`ReliefSteps::MAX_LINEAR`]).
    pub linear: u32,
    /// Binary refinement steps M (0 to [`ReliefSteps::MAX_BINARY`]).
    pub binary: u32,
}

impl Default for ReliefSteps {
    fn default() -> Self {
        Self {
            linear: 64,
            binary: 8,
        }
    }
}

impl ReliefSteps {
    /// The most linear steps accepted.
    pub const MAX_LINEAR: u32 = 4096;
    /// The most binary steps accepted (beyond ~24 an f32 bracket stops shrinking).
    pub const MAX_BINARY: u32 = 32;

    fn check(self) -> Result<(), GpuError> {
        if self.linear == 0 || self.linear > Self::MAX_LINEAR || self.binary > Self::MAX_BINARY {
            return Err(GpuError::InvalidInput(format!(
                "relief steps: linear {} (1 to {}), binary {} (0 to {})",
                self.linear,
                Self::MAX_LINEAR,
                self.binary,
                Self::MAX_BINARY
            )));
        }
        Ok(())
    }

    /// The height error bound of the hit: (h_max − h_min)/(N·2^(M+1)).
    pub fn height_error(self, h_range: (f64, f64)) -> f64 {
        (h_range.1 - h_range.0) / (self.linear as f64 * 2f64.powi(self.binary as i32 + 1))
    }
}

/// A surface's maps on the GPU for relief mapping: height (R32Float), normal (RGBA32Float),
/// material (R16Uint) and the material table.
pub struct ReliefSurface {
    maps: MapTextures,
    height_view: wgpu::TextureView,
    size: DVec2,
    h_range: (f64, f64),
    bytes: usize,
}

/// Bytes a texel of the height map takes (R32Float).
const HEIGHT_TEXEL_BYTES: usize = 4;

impl ReliefSurface {
    /// Uploads `maps` of a plane of `size` with its `materials` (indexed by the material
    /// map). `h_range` is the slab [h_min, h_max] the march spans (the proxy sits at h_max);
    /// it must enclose every height, and is the height map's own range where `None`.
    pub fn upload(
        ctx: &GpuContext,
        maps: &MapsRef,
        materials: &[Material],
        size: DVec2,
        h_range: Option<(f64, f64)>,
    ) -> Result<Self, GpuError> {
        check_size(size)?;
        maps.check(ctx, materials.len())?;
        let h_range = Self::fit_h_range(maps, h_range)?;
        ctx.checked(|| {
            let height = upload_texture(
                ctx,
                "groovers relief height map",
                maps.width,
                maps.height,
                wgpu::TextureFormat::R32Float,
                bytemuck::cast_slice(maps.heights),
            );
            let maps_gpu = MapTextures::upload(ctx, maps, materials);
            let bytes = Self::bytes_for(maps.width, maps.height, materials.len());
            Ok(Self {
                maps: maps_gpu,
                height_view: height.create_view(&Default::default()),
                size,
                h_range,
                bytes,
            })
        })
    }

    /// The slab the march spans for `maps` given `h_range`: the heights' own range where
    /// `None`; else `h_range`, which must enclose every height up to the f32 rounding of the
    /// map (it is widened by that much where needed).
    pub fn fit_h_range(
        maps: &MapsRef,
        h_range: Option<(f64, f64)>,
    ) -> Result<(f64, f64), GpuError> {
        let (lo, hi) = maps.height_range();
        let Some((h0, h1)) = h_range else {
            return Ok((lo, hi));
        };
        let slack = 1e-6 * (1.0 + lo.abs().max(hi.abs()));
        if !(h0.is_finite() && h1.is_finite()) || h0 > lo + slack || h1 < hi - slack {
            return Err(GpuError::InvalidInput(format!(
                "h_range [{h0}, {h1}] must enclose the height map's range [{lo}, {hi}]"
            )));
        }
        Ok((h0.min(lo), h1.max(hi)))
    }

    /// Bytes uploaded: the three maps and the material table.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// What [`ReliefSurface::bytes`] is for maps of `width` × `height` texels and a table of
    /// `materials`: 22 bytes a texel (height 4, normal 16, material 2), 32 a material.
    pub fn bytes_for(width: u32, height: u32, materials: usize) -> usize {
        map_bytes(width, height, materials) + width as usize * height as usize * HEIGHT_TEXEL_BYTES
    }

    /// The slab [h_min, h_max] the march spans.
    pub fn h_range(&self) -> (f64, f64) {
        self.h_range
    }

    /// The plane's size.
    pub fn size(&self) -> DVec2 {
        self.size
    }
}

/// The compiled pipeline of `relief.wgsl` and its uniform buffers.
struct ReliefPipeline {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    frame: wgpu::Buffer,
    params: wgpu::Buffer,
}

impl ReliefPipeline {
    fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
        frame::build_pipeline(device, "relief", &shader(), |module| {
            let mut entries = layout::frame_and_aovs();
            entries.extend(MapTextures::layout());
            entries.push(layout::uniform(8, wgpu::ShaderStages::FRAGMENT));
            entries.push(layout::texture(
                9,
                wgpu::TextureSampleType::Float { filterable: false },
            ));
            let group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("groovers relief"),
                entries: &entries,
            });
            let pipeline_layout = frame::pipeline_layout(device, "groovers relief", &group);
            Self {
                layout: group,
                pipeline: frame::color_pipeline(
                    device,
                    "groovers relief",
                    &pipeline_layout,
                    module,
                    ("vs_proxy", "fs_relief"),
                    &[],
                    &[],
                ),
                frame: frame::uniform_buffer(
                    device,
                    "groovers relief frame",
                    std::mem::size_of::<FrameUniform>(),
                ),
                params: frame::uniform_buffer(
                    device,
                    "groovers relief params",
                    std::mem::size_of::<ReliefUniform>(),
                ),
            }
        })
    }
}

impl ReliefSurface {
    /// Renders one frame by relief mapping on `ctx` and reads back the AOVs `request` asks
    /// for (as `GpuContext::render` does for the groovers shader).
    pub fn render(
        &self,
        ctx: &GpuContext,
        request: &FrameRequest,
        steps: ReliefSteps,
    ) -> Result<FrameImages, GpuError> {
        self.frames(ctx, request, steps, 1, true).map(frame::first)
    }

    /// Renders `count` relief frames without readback; each one's seconds from submission to
    /// completion.
    pub fn time(
        &self,
        ctx: &GpuContext,
        request: &FrameRequest,
        steps: ReliefSteps,
        count: usize,
    ) -> Result<Vec<f64>, GpuError> {
        self.frames(ctx, request, steps, count, false)
            .map(frame::seconds)
    }

    fn frames(
        &self,
        ctx: &GpuContext,
        request: &FrameRequest,
        steps: ReliefSteps,
        count: usize,
        readback: bool,
    ) -> Result<Vec<FrameImages>, GpuError> {
        steps.check()?;
        let surface = self;
        let p = ctx.resource(|ctx| ReliefPipeline::new(ctx.device()))?;
        let (h_min, h_max) = surface.h_range;
        let uniform = FrameUniform::new(
            request.view,
            surface.size,
            request.width,
            request.height,
            h_max,
            frame::aov_mask(request.aovs),
        );
        // The shadow ray leaves the surface by twice the hit's height error (plus groovers'
        // own 10ε), and the shadow test forgives one such error.
        let err = steps.height_error(surface.h_range);
        let eps = 1e-6 * surface.size.x.max(surface.size.y);
        let params = ReliefUniform {
            slab: [
                h_min as f32,
                h_max as f32,
                (2.0 * err + 10.0 * eps) as f32,
                err as f32,
            ],
            steps: [steps.linear, steps.binary, 0, 0],
        };
        frame::run_frames(
            ctx,
            request,
            count,
            readback,
            |targets| {
                ctx.queue()
                    .write_buffer(&p.frame, 0, bytemuck::bytes_of(&uniform));
                ctx.queue()
                    .write_buffer(&p.params, 0, bytemuck::bytes_of(&params));
                let mut entries = targets.frame_entries(&p.frame);
                entries.extend(surface.maps.entries());
                entries.push(wgpu::BindGroupEntry {
                    binding: 8,
                    resource: p.params.as_entire_binding(),
                });
                entries.push(wgpu::BindGroupEntry {
                    binding: 9,
                    resource: wgpu::BindingResource::TextureView(&surface.height_view),
                });
                Ok(ctx.device().create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("groovers relief"),
                    layout: &p.layout,
                    entries: &entries,
                }))
            },
            |bind_group, targets, encoder| {
                frame::draw_quad(
                    encoder,
                    "groovers relief",
                    targets,
                    uniform.background,
                    &p.pipeline,
                    bind_group,
                );
            },
        )
    }
}
