//! The GPU part: a device, the two textures and the uniform buffer, the module compiled and
//! its pipeline laid out from the manifest's binding interface, one draw, the image read back.

use crate::export_dir::Export;
use serde_json::Value;

/// Renders `export` with the frame uniform `uniform` into a `width` × `height` RGBA8 image
/// (rows from the top, tightly packed).
pub fn render(export: &Export, uniform: &[u8], width: u32, height: u32) -> Result<Vec<u8>, String> {
    let (device, queue) = device()?;
    let shader_info = &export.manifest["shader"];
    let bindings = shader_info["bindings"]
        .as_array()
        .ok_or("manifest.json: shader.bindings is missing")?;

    // The resources each binding gets, by kind. The AOV storage buffers get one element
    // each: with the AOV mask 0 the shader writes only the material index there, and
    // WebGPU keeps writes past a binding's end inside it.
    let uniform_buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("frame"),
        size: uniform.len() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    queue.write_buffer(&uniform_buffer, 0, uniform);
    let mut views = Vec::new();
    let mut buffers = Vec::new();
    for b in bindings {
        match b["kind"].as_str() {
            Some("texture") => {
                let texture = &export.manifest["textures"][b["texture"].as_str().unwrap_or("")];
                let bytes = if b["texture"] == "grid" {
                    &export.grid
                } else {
                    &export.data
                };
                views.push(upload(&device, &queue, texture, bytes)?);
            }
            Some("storage") => buffers.push(device.create_buffer(&wgpu::BufferDescriptor {
                label: b["name"].as_str(),
                size: b["stride"].as_u64().unwrap_or(16),
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            })),
            _ => {}
        }
    }
    let (mut next_view, mut next_buffer) = (views.iter(), buffers.iter());
    let mut layout_entries = Vec::new();
    let mut group_entries = Vec::new();
    for b in bindings {
        let binding = b["binding"].as_u64().ok_or("a binding without a number")? as u32;
        let visibility = stages(&b["stages"]);
        let (ty, resource) = match b["kind"].as_str() {
            Some("uniform") => (
                wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                uniform_buffer.as_entire_binding(),
            ),
            Some("storage") => (
                wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage {
                        read_only: b["access"] == "read",
                    },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                next_buffer
                    .next()
                    .ok_or("more storage bindings than buffers")?
                    .as_entire_binding(),
            ),
            Some("texture") => (
                wgpu::BindingType::Texture {
                    sample_type: match b["sample_type"].as_str() {
                        Some("u32") => wgpu::TextureSampleType::Uint,
                        Some("i32") => wgpu::TextureSampleType::Sint,
                        // Rgba32Float is not filterable everywhere; textureLoad needs no filter.
                        _ => wgpu::TextureSampleType::Float { filterable: false },
                    },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                wgpu::BindingResource::TextureView(
                    next_view
                        .next()
                        .ok_or("more texture bindings than textures")?,
                ),
            ),
            other => return Err(format!("manifest.json: unknown binding kind {other:?}")),
        };
        layout_entries.push(wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty,
            count: None,
        });
        group_entries.push(wgpu::BindGroupEntry { binding, resource });
    }
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("groovers group 0"),
        entries: &layout_entries,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("groovers group 0"),
        layout: &layout,
        entries: &group_entries,
    });

    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("groovers.wgsl"),
        source: wgpu::ShaderSource::Wgsl(export.shader.as_str().into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("groovers"),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let vertex = &shader_info["vertex"];
    let fragment = &shader_info["fragment"];
    if fragment["target_format"] != "rgba8unorm" {
        return Err(format!(
            "manifest.json: shader.fragment.target_format is {}, this viewer writes rgba8unorm",
            fragment["target_format"]
        ));
    }
    let format = wgpu::TextureFormat::Rgba8Unorm;
    // The shader's pipeline-overridable constants, as the bake needs them: false drops code
    // (round caps, perturbations) no feature of the surface uses.
    let constants: Vec<(&str, f64)> = shader_info["constants"]
        .as_object()
        .ok_or("manifest.json: shader.constants is missing")?
        .iter()
        .map(|(name, on)| (name.as_str(), if on == true { 1.0 } else { 0.0 }))
        .collect();
    let compilation_options = || wgpu::PipelineCompilationOptions {
        constants: &constants,
        ..Default::default()
    };
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("groovers"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: vertex["entry_point"].as_str(),
            compilation_options: compilation_options(),
            // The proxy's corners come from @builtin(vertex_index).
            buffers: &[],
        },
        // A triangle list, nothing culled: the plane may be seen from below.
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: fragment["entry_point"].as_str(),
            compilation_options: compilation_options(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(format!("building the pipeline: {e}"));
    }

    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("colour"),
        size: extent(width, height),
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let target_view = target.create_view(&Default::default());
    // Pixels off the plane show the background: the target is cleared to the uniform's
    // (sRGB-encoded) background, read back from the bytes just written.
    let bg_at = uniform_offset(shader_info, "background")?;
    let bg: Vec<f64> = (0..4)
        .map(|k| {
            let at = bg_at + 4 * k;
            f32::from_le_bytes(uniform[at..at + 4].try_into().expect("4 bytes")) as f64
        })
        .collect();
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("groovers"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: bg[0],
                        g: bg[1],
                        b: bg[2],
                        a: bg[3],
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        let vertices = vertex["draw"]["vertices"].as_u64().unwrap_or(6) as u32;
        pass.draw(0..vertices, 0..1);
    }
    read_back(&device, &queue, encoder, &target, width, height)
}

fn device() -> Result<(wgpu::Device, wgpu::Queue), String> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .map_err(|e| format!("no GPU adapter: {e}"))?;
    // The adapter's own limits: the data texture may be taller than wgpu's default 8192.
    pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("wgpu-viewer"),
        required_features: wgpu::Features::empty(),
        required_limits: adapter.limits(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .map_err(|e| format!("no device: {e}"))
}

fn extent(width: u32, height: u32) -> wgpu::Extent3d {
    wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    }
}

/// The byte offset of `field` in the Frame struct.
fn uniform_offset(shader: &Value, field: &str) -> Result<usize, String> {
    shader["structs"]["Frame"]["fields"]
        .as_array()
        .and_then(|f| f.iter().find(|f| f["name"] == field))
        .and_then(|f| f["offset"].as_u64())
        .map(|o| o as usize)
        .ok_or(format!("manifest.json: Frame has no field {field}"))
}

/// The stages a binding is visible to: those the manifest lists (the entry points that use it).
fn stages(list: &Value) -> wgpu::ShaderStages {
    let mut s = wgpu::ShaderStages::empty();
    for stage in list.as_array().into_iter().flatten() {
        s |= match stage.as_str() {
            Some("vertex") => wgpu::ShaderStages::VERTEX,
            Some("fragment") => wgpu::ShaderStages::FRAGMENT,
            Some("compute") => wgpu::ShaderStages::COMPUTE,
            _ => wgpu::ShaderStages::empty(),
        };
    }
    s
}

/// A texture as the manifest describes it (`format`, `width`, `height`) filled with `bytes`.
fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &Value,
    bytes: &[u8],
) -> Result<wgpu::TextureView, String> {
    let format = match texture["format"].as_str() {
        Some("rgba32uint") => wgpu::TextureFormat::Rgba32Uint,
        Some("rgba32float") => wgpu::TextureFormat::Rgba32Float,
        other => return Err(format!("manifest.json: unknown texture format {other:?}")),
    };
    let dim = |k: &str| texture[k].as_u64().map(|n| n as u32);
    let (width, height) = dim("width")
        .zip(dim("height"))
        .ok_or("manifest.json: a texture without width and height")?;
    let t = device.create_texture(&wgpu::TextureDescriptor {
        label: texture["file"].as_str(),
        size: extent(width, height),
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    // Both formats are 16 bytes a texel; the files hold tightly packed rows.
    queue.write_texture(
        t.as_image_copy(),
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width * 16),
            rows_per_image: Some(height),
        },
        extent(width, height),
    );
    Ok(t.create_view(&Default::default()))
}

/// Submits `encoder` with a copy of `target` into a buffer (rows padded to 256 bytes, as
/// wgpu requires) and returns the image with the padding dropped.
fn read_back(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mut encoder: wgpu::CommandEncoder,
    target: &wgpu::Texture,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, String> {
    let row = width * 4;
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        target.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &staging,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        extent(width, height),
    );
    queue.submit([encoder.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    staging
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |r| drop(tx.send(r)));
    device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .map_err(|e| format!("waiting for the GPU: {e}"))?;
    rx.recv()
        .map_err(|e| e.to_string())?
        .map_err(|e| format!("mapping the readback buffer: {e}"))?;
    let mapped = staging.get_mapped_range(..).map_err(|e| e.to_string())?;
    let mut rgba = Vec::with_capacity((row * height) as usize);
    for r in 0..height as usize {
        let start = r * padded as usize;
        rgba.extend_from_slice(&mapped[start..start + row as usize]);
    }
    Ok(rgba)
}
