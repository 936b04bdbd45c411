//! The maps every shading baseline renders from (`maps.wgsl`): a surface's height, normal
//! and material maps as `groovers_core::maps::bake_maps` lays them out, their checks, and the
//! normal map, material map and material table on the GPU (bindings 5–7).

use groovers_core::scene::Material;
use groovers_gpu::frame::{layout, upload_texture};
use groovers_gpu::{GpuContext, GpuError};

/// `maps.wgsl`: reading the normal and material maps (after the shared frame and shading).
pub(crate) const WGSL: &str = include_str!("maps.wgsl");

/// Shading from a material table (binding 5): `load_baseline_material` and `shade`, over
/// groovers-gpu's shared lighting ([`groovers_gpu::wgsl::LIGHTING`]); the includer defines
/// `shadowed(i, x, n, ls)`.
pub(crate) const SHADE: &str = include_str!("shade.wgsl");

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
        let buffer = ctx.device().create_buffer(&wgpu::BufferDescriptor {
            label: Some("groovers baseline materials"),
            size: (table.len() * MATERIAL_BYTES) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        ctx.queue()
            .write_buffer(&buffer, 0, bytemuck::cast_slice(&table));
        Self {
            normal_view: normal.create_view(&Default::default()),
            material_view: material.create_view(&Default::default()),
            materials: buffer,
        }
    }

    /// Bind-group layout entries 5 (materials), 6 (normal map), 7 (material map).
    pub(crate) fn layout() -> [wgpu::BindGroupLayoutEntry; 3] {
        [
            layout::storage(5, true),
            layout::texture(6, wgpu::TextureSampleType::Float { filterable: false }),
            layout::texture(7, wgpu::TextureSampleType::Uint),
        ]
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
