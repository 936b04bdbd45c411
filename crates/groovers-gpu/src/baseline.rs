//! What the three comparison baselines (relief mapping, real geometry, textured plane) share:
//! the maps they are given and their upload, the home of their pipelines in the context, and
//! the frame loop (the same AOV targets, clears, timing and readback as [`GpuContext::render`]).

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::mesh::MeshPipeline;
use crate::plane::PlanePipeline;
use crate::readback::wait_idle;
use crate::relief::ReliefPipeline;
use crate::render::{Aovs, FrameImages, FrameRequest, Targets};
use crate::uniforms::{FrameUniform, aov_bits};
use groovers_core::scene::Material;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// A surface's height, normal and material maps, borrowed, in the layout of
/// `groovers_core::maps::Maps`: `width` × `height` texels, row-major, row 0 at the top of the
/// image; texel (i, j) holds the surface at its centre, u = (i + ½)·sx/width,
/// v = sy − (j + ½)·sy/height.
#[derive(Debug, Clone, Copy)]
pub struct MapsRef<'a> {
    /// Texels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Height h of the surface at each texel centre.
    pub heights: &'a [f32],
    /// Tangent-space unit normal (+x = +u, +y = +v, +z up; on a plane, world space).
    pub normals: &'a [[f32; 3]],
    /// Index of the material seen from above, in the scene's order.
    pub materials: &'a [i32],
}

impl MapsRef<'_> {
    fn texels(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// Checks that the maps fit `ctx` and [`MapsRef::validate`] them.
    pub(crate) fn check(&self, ctx: &GpuContext, material_count: usize) -> Result<(), GpuError> {
        self.validate(material_count)?;
        let max = ctx.max_texture_side();
        let (w, h) = (self.width, self.height);
        if w > max || h > max {
            return Err(GpuError::TooLarge(format!(
                "the maps are {w}x{h} texels, more than this adapter's limit of {max} per side"
            )));
        }
        Ok(())
    }

    /// Checks sizes, lengths, finiteness and the material indices against a table of
    /// `material_count` (without a device: what does not depend on the adapter).
    pub fn validate(&self, material_count: usize) -> Result<(), GpuError> {
        let (w, h) = (self.width, self.height);
        if w == 0 || h == 0 {
            return Err(GpuError::InvalidInput(format!(
                "the maps are {w}x{h} texels"
            )));
        }
        let n = self.texels();
        for (what, len) in [
            ("height", self.heights.len()),
            ("normal", self.normals.len()),
            ("material", self.materials.len()),
        ] {
            if len != n {
                return Err(GpuError::InvalidInput(format!(
                    "the {what} map has {len} texels, expected {w}x{h} = {n}"
                )));
            }
        }
        if self.heights.iter().any(|h| !h.is_finite())
            || self.normals.iter().flatten().any(|c| !c.is_finite())
        {
            return Err(GpuError::InvalidInput(
                "the height and normal maps must be finite".into(),
            ));
        }
        if material_count == 0 || material_count > u16::MAX as usize + 1 {
            return Err(GpuError::InvalidInput(format!(
                "{material_count} materials; expected 1 to {}",
                u16::MAX as usize + 1
            )));
        }
        if let Some(m) = self
            .materials
            .iter()
            .find(|&&m| m < 0 || m as usize >= material_count)
        {
            return Err(GpuError::InvalidInput(format!(
                "the material map holds index {m}, but there are {material_count} materials"
            )));
        }
        Ok(())
    }

    /// The lowest and highest height.
    pub(crate) fn height_range(&self) -> (f64, f64) {
        self.heights
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &h| {
                (lo.min(h as f64), hi.max(h as f64))
            })
    }
}

impl<'a> From<&'a groovers_core::maps::Maps> for MapsRef<'a> {
    fn from(m: &'a groovers_core::maps::Maps) -> Self {
        Self {
            width: m.width,
            height: m.height,
            heights: &m.heights,
            normals: &m.normals,
            materials: &m.materials,
        }
    }
}

/// A material as the baselines' shaders read it: (diffuse, shininess), (specular, 0), as in
/// the data texture of groovers (docs/baked-format.md).
pub fn baseline_material(m: &Material) -> [[f32; 4]; 2] {
    [
        [
            m.diffuse.x as f32,
            m.diffuse.y as f32,
            m.diffuse.z as f32,
            m.shininess as f32,
        ],
        [
            m.specular.x as f32,
            m.specular.y as f32,
            m.specular.z as f32,
            0.0,
        ],
    ]
}

/// The normal and material maps and the material table on the GPU (bindings 5–7 of the relief
/// and mesh shaders).
pub(crate) struct MapTextures {
    pub(crate) normal_view: wgpu::TextureView,
    pub(crate) material_view: wgpu::TextureView,
    pub(crate) materials: wgpu::Buffer,
}

/// Bytes a texel of the normal map takes (RGBA32Float).
pub(crate) const NORMAL_TEXEL_BYTES: usize = 16;
/// Bytes a texel of the material map takes (R16Uint).
pub(crate) const MATERIAL_TEXEL_BYTES: usize = 2;
/// Bytes a material takes in the table.
pub(crate) const MATERIAL_BYTES: usize = 32;

/// Bytes of the normal and material maps of `width` × `height` texels and a table of
/// `materials`.
pub(crate) fn map_bytes(width: u32, height: u32, materials: usize) -> usize {
    width as usize * height as usize * (NORMAL_TEXEL_BYTES + MATERIAL_TEXEL_BYTES)
        + materials * MATERIAL_BYTES
}

impl MapTextures {
    /// Uploads the normal and material maps of `maps` (already checked) and `materials`.
    pub(crate) fn upload(ctx: &GpuContext, maps: &MapsRef, materials: &[Material]) -> Self {
        let (w, h) = (maps.width, maps.height);
        let normals: Vec<[f32; 4]> = maps
            .normals
            .iter()
            .map(|n| [n[0], n[1], n[2], 0.0])
            .collect();
        let normal = upload_texture(
            ctx,
            "groovers baseline normal map",
            w,
            h,
            wgpu::TextureFormat::Rgba32Float,
            bytemuck::cast_slice(&normals),
        );
        let indices: Vec<u16> = maps.materials.iter().map(|&m| m as u16).collect();
        let material = upload_texture(
            ctx,
            "groovers baseline material map",
            w,
            h,
            wgpu::TextureFormat::R16Uint,
            bytemuck::cast_slice(&indices),
        );
        let table: Vec<[[f32; 4]; 2]> = materials.iter().map(baseline_material).collect();
        let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("groovers baseline materials"),
            size: (table.len() * MATERIAL_BYTES) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        ctx.queue
            .write_buffer(&buffer, 0, bytemuck::cast_slice(&table));
        Self {
            normal_view: normal.create_view(&Default::default()),
            material_view: material.create_view(&Default::default()),
            materials: buffer,
        }
    }

    /// Bind group entries 5 (materials), 6 (normal map), 7 (material map).
    pub(crate) fn entries(&self) -> [wgpu::BindGroupEntry<'_>; 3] {
        [
            wgpu::BindGroupEntry {
                binding: 5,
                resource: self.materials.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 6,
                resource: wgpu::BindingResource::TextureView(&self.normal_view),
            },
            wgpu::BindGroupEntry {
                binding: 7,
                resource: wgpu::BindingResource::TextureView(&self.material_view),
            },
        ]
    }
}

/// A 2D texture of `format` filled with `bytes` (tightly packed rows).
pub(crate) fn upload_texture(
    ctx: &GpuContext,
    label: &str,
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
    bytes: &[u8],
) -> wgpu::Texture {
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let texture = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let texel = format
        .block_copy_size(None)
        .expect("colour formats have a block size");
    ctx.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width * texel),
            rows_per_image: Some(height),
        },
        size,
    );
    texture
}

/// A size in texture space that the baselines can use.
pub(crate) fn check_size(size: glam::DVec2) -> Result<(), GpuError> {
    if !(size.x.is_finite() && size.y.is_finite() && size.x > 0.0 && size.y > 0.0) {
        return Err(GpuError::InvalidInput(format!(
            "the plane's size must be positive, got [{}, {}]",
            size.x, size.y
        )));
    }
    Ok(())
}

/// The baselines' pipelines, compiled on first use, and their output targets (one set for all
/// three: a frame holds the lock from its uniforms' upload to its readback).
#[derive(Default)]
pub(crate) struct Baselines {
    relief: Mutex<Option<Arc<ReliefPipeline>>>,
    mesh: Mutex<Option<Arc<MeshPipeline>>>,
    plane: Mutex<Option<Arc<PlanePipeline>>>,
    targets: Mutex<Option<Targets>>,
}

fn lazy<P>(
    slot: &Mutex<Option<Arc<P>>>,
    build: impl FnOnce() -> Result<P, GpuError>,
) -> Result<Arc<P>, GpuError> {
    let mut guard = slot
        .lock()
        .map_err(|_| GpuError::Wgpu("a previous pipeline build failed mid-way".into()))?;
    if let Some(p) = guard.as_ref() {
        return Ok(p.clone());
    }
    let p = Arc::new(build()?);
    *guard = Some(p.clone());
    Ok(p)
}

impl GpuContext {
    pub(crate) fn relief_pipeline(&self) -> Result<Arc<ReliefPipeline>, GpuError> {
        lazy(&self.baselines.relief, || ReliefPipeline::new(&self.device))
    }

    pub(crate) fn mesh_pipeline(&self) -> Result<Arc<MeshPipeline>, GpuError> {
        lazy(&self.baselines.mesh, || MeshPipeline::new(&self.device))
    }

    pub(crate) fn plane_pipeline(&self) -> Result<Arc<PlanePipeline>, GpuError> {
        lazy(&self.baselines.plane, || PlanePipeline::new(&self.device))
    }
}

/// The AOV mask of `aovs` for `frame.flags.z`.
pub(crate) fn aov_mask(aovs: Aovs) -> u32 {
    (aovs.position as u32 * aov_bits::POSITION)
        | (aovs.normal as u32 * aov_bits::NORMAL)
        | (aovs.depth as u32 * aov_bits::DEPTH)
}

/// Renders `count` frames of a baseline: `setup` writes the frame's uniforms and makes what the
/// passes need (bind groups, …) once; `record` records one frame's passes after the AOV
/// buffers are cleared. With `readback` each frame's AOVs are read back as
/// [`GpuContext::render`] does; without, each frame is only submitted and waited for.
pub(crate) fn run_frames<S>(
    ctx: &GpuContext,
    request: &FrameRequest,
    count: usize,
    readback: bool,
    setup: impl FnOnce(&Targets) -> Result<S, GpuError>,
    record: impl Fn(&S, &Targets, &mut wgpu::CommandEncoder),
) -> Result<Vec<FrameImages>, GpuError> {
    let (w, h) = (request.width, request.height);
    let max = ctx.max_texture_side();
    if w == 0 || h == 0 || w > max || h > max {
        return Err(GpuError::TooLarge(format!(
            "a {w}x{h} image does not fit this adapter (1 to {max} pixels per side)"
        )));
    }
    let mut guard = ctx
        .baselines
        .targets
        .lock()
        .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
    ctx.checked(|| {
        if guard.as_ref().is_none_or(|t| t.width != w || t.height != h) {
            *guard = Some(Targets::new(&ctx.device, w, h));
        }
        let targets = guard.as_ref().expect("targets were just created");
        let state = setup(targets)?;
        let aovs = request.aovs;
        let mut frames = Vec::with_capacity(count);
        for _ in 0..count {
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            // Misses keep the cleared values: zeros, "no hit" (material index + 1 = 0).
            for (wanted, buffer) in [
                (aovs.position, &targets.position),
                (aovs.normal, &targets.normal),
                (aovs.depth, &targets.depth),
                (true, &targets.material),
            ] {
                if wanted {
                    encoder.clear_buffer(buffer, 0, None);
                }
            }
            record(&state, targets, &mut encoder);
            let started = Instant::now();
            if !readback {
                ctx.queue.submit([encoder.finish()]);
                wait_idle(ctx)?;
                frames.push(FrameImages {
                    width: w,
                    height: h,
                    gpu_seconds: started.elapsed().as_secs_f64(),
                    ..Default::default()
                });
                continue;
            }
            frames.push(ctx.submit_and_read(encoder, targets, aovs, started)?);
        }
        Ok(frames)
    })
}

/// The colour attachment of a baseline's shading pass: cleared to the background.
pub(crate) fn color_attachment<'a>(
    t: &'a Targets,
    frame: &FrameUniform,
) -> wgpu::RenderPassColorAttachment<'a> {
    let bg = frame.background;
    wgpu::RenderPassColorAttachment {
        view: &t.color_view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Clear(wgpu::Color {
                r: bg[0] as f64,
                g: bg[1] as f64,
                b: bg[2] as f64,
                a: bg[3] as f64,
            }),
            store: wgpu::StoreOp::Store,
        },
    }
}

/// Bind group entries 0 (the frame) and 1–4 (the AOV buffers).
pub(crate) fn frame_entries<'a>(
    frame: &'a wgpu::Buffer,
    t: &'a Targets,
) -> [wgpu::BindGroupEntry<'a>; 5] {
    [
        wgpu::BindGroupEntry {
            binding: 0,
            resource: frame.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 1,
            resource: t.position.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 2,
            resource: t.normal.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 3,
            resource: t.depth.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 4,
            resource: t.material.as_entire_binding(),
        },
    ]
}

/// Layout entries of the bind group layouts.
pub(crate) mod layout {
    /// A uniform buffer.
    pub(crate) fn uniform(
        binding: u32,
        visibility: wgpu::ShaderStages,
    ) -> wgpu::BindGroupLayoutEntry {
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }
    }

    /// A storage buffer seen by the fragment stage.
    pub(crate) fn storage(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }
    }

    /// A texture seen by the fragment stage.
    pub(crate) fn texture(
        binding: u32,
        sample_type: wgpu::TextureSampleType,
        view_dimension: wgpu::TextureViewDimension,
    ) -> wgpu::BindGroupLayoutEntry {
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type,
                view_dimension,
                multisampled: false,
            },
            count: None,
        }
    }

    /// Bindings 0–4: the frame (vertex and fragment) and the four AOV buffers.
    pub(crate) fn frame_and_aovs() -> [wgpu::BindGroupLayoutEntry; 5] {
        [
            uniform(0, wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT),
            storage(1, false),
            storage(2, false),
            storage(3, false),
            storage(4, false),
        ]
    }

    /// Bindings 5–7: the material table, the normal map and the material map.
    pub(crate) fn maps() -> [wgpu::BindGroupLayoutEntry; 3] {
        let d2 = wgpu::TextureViewDimension::D2;
        [
            storage(5, true),
            texture(6, wgpu::TextureSampleType::Float { filterable: false }, d2),
            texture(7, wgpu::TextureSampleType::Uint, d2),
        ]
    }
}

/// A uniform buffer of `size` bytes.
pub(crate) fn uniform_buffer(device: &wgpu::Device, label: &str, size: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Compiles `source` and runs `build` inside a validation error scope.
pub(crate) fn build_pipeline<P>(
    device: &wgpu::Device,
    what: &str,
    source: &'static str,
    build: impl FnOnce(&wgpu::ShaderModule) -> P,
) -> Result<P, GpuError> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(what),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let p = build(&module);
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(GpuError::Wgpu(format!("building the {what} pipeline: {e}")));
    }
    Ok(p)
}
