//! Bind-group layout entries, by kind. Every pipeline's group 0 starts with its frame uniform
//! (binding 0, seen by both stages) and holds the four AOV storage buffers
//! ([`aovs`], bound by [`crate::frame::Targets::aov_entries`]).

/// A uniform buffer.
pub fn uniform(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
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

/// The frame uniform at binding 0, seen by the vertex stage (the proxy's projection) and the
/// fragment stage (the camera ray, the lights).
pub fn frame() -> wgpu::BindGroupLayoutEntry {
    uniform(0, wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT)
}

/// A storage buffer seen by the fragment stage.
pub fn storage(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    storage_in(binding, wgpu::ShaderStages::FRAGMENT, read_only)
}

/// A storage buffer seen by the stages `visibility`.
pub fn storage_in(
    binding: u32,
    visibility: wgpu::ShaderStages,
    read_only: bool,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A 2D texture seen by the fragment stage.
pub fn texture(binding: u32, sample_type: wgpu::TextureSampleType) -> wgpu::BindGroupLayoutEntry {
    texture_of(binding, sample_type, wgpu::TextureViewDimension::D2)
}

/// A texture of any view dimension seen by the fragment stage.
pub fn texture_of(
    binding: u32,
    sample_type: wgpu::TextureSampleType,
    view_dimension: wgpu::TextureViewDimension,
) -> wgpu::BindGroupLayoutEntry {
    texture_in(
        binding,
        wgpu::ShaderStages::FRAGMENT,
        sample_type,
        view_dimension,
    )
}

/// A texture seen by the stages `visibility`.
pub fn texture_in(
    binding: u32,
    visibility: wgpu::ShaderStages,
    sample_type: wgpu::TextureSampleType,
    view_dimension: wgpu::TextureViewDimension,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension,
            multisampled: false,
        },
        count: None,
    }
}

/// A write-only 2D storage texture of `format` seen by the stages `visibility`.
pub fn storage_texture(
    binding: u32,
    visibility: wgpu::ShaderStages,
    format: wgpu::TextureFormat,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::StorageTexture {
            access: wgpu::StorageTextureAccess::WriteOnly,
            format,
            view_dimension: wgpu::TextureViewDimension::D2,
        },
        count: None,
    }
}

/// The four AOV storage buffers (position, normal, depth, material) at bindings `first` to
/// `first + 3`, written by the fragment stage.
pub fn aovs(first: u32) -> [wgpu::BindGroupLayoutEntry; 4] {
    [0, 1, 2, 3].map(|k| storage(first + k, false))
}

/// Bindings 0 (the frame) and 1–4 (the AOV buffers): the group 0 that frame.wgsl declares, to
/// which an includer adds its own bindings.
pub fn frame_and_aovs() -> Vec<wgpu::BindGroupLayoutEntry> {
    let mut entries = vec![frame()];
    entries.extend(aovs(1));
    entries
}
