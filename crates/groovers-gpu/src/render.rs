//! The surface pipeline and one frame: proxy rasterised, fragments ray-traced, AOVs read back.

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::readback::{padded_row_bytes, read_buffers, staging_buffer, wait_idle};
use crate::surface::GpuSurface;
use crate::uniforms::{FrameUniform, aov_bits};
use groovers_core::scene::View;
use std::sync::Mutex;
use std::time::Instant;

/// Which AOVs (DESIGN §4) to read back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Aovs {
    /// sRGB colour, RGBA8.
    pub color: bool,
    /// Texture-space hit and hit flag.
    pub position: bool,
    /// World normal and hit flag.
    pub normal: bool,
    /// Material index, −1 on a miss.
    pub material: bool,
    /// Distance along the ray, +inf on a miss.
    pub depth: bool,
}

/// What to render.
#[derive(Debug, Clone, Copy)]
pub struct FrameRequest<'a> {
    /// Camera, lights, ambient, background and shadows.
    pub view: &'a View,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// AOVs to read back.
    pub aovs: Aovs,
}

/// A frame's AOVs, row 0 at the top, row-major; `None` for those not asked for.
#[derive(Debug, Clone, Default)]
pub struct FrameImages {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// RGBA8, sRGB.
    pub color: Option<Vec<u8>>,
    /// 4 floats a pixel.
    pub position: Option<Vec<f32>>,
    /// 4 floats a pixel.
    pub normal: Option<Vec<f32>>,
    /// Material index a pixel, −1 on a miss.
    pub material: Option<Vec<i32>>,
    /// World distance a pixel, +inf on a miss.
    pub depth: Option<Vec<f32>>,
    /// Seconds from submitting the frame to the GPU finishing it (readback included).
    pub gpu_seconds: f64,
}

/// Output targets of one image size, kept between frames (also the baselines' targets).
pub(crate) struct Targets {
    pub(crate) width: u32,
    pub(crate) height: u32,
    color: wgpu::Texture,
    pub(crate) color_view: wgpu::TextureView,
    pub(crate) position: wgpu::Buffer,
    pub(crate) normal: wgpu::Buffer,
    pub(crate) depth: wgpu::Buffer,
    pub(crate) material: wgpu::Buffer,
}

/// The compiled pipeline of `shaders/groovers.wgsl` and its reusable buffers.
pub(crate) struct SurfacePipeline {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    uniform: wgpu::Buffer,
    targets: Mutex<Option<Targets>>,
}

pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl SurfacePipeline {
    pub(crate) fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("groovers.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::SURFACE_SHADER.into()),
        });
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let storage = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: fragment,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: false },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let texture = |binding, sample_type| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: fragment,
            ty: wgpu::BindingType::Texture {
                sample_type,
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("groovers surface"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX | fragment,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                texture(1, wgpu::TextureSampleType::Uint),
                texture(2, wgpu::TextureSampleType::Float { filterable: false }),
                storage(3),
                storage(4),
                storage(5),
                storage(6),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("groovers surface"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("groovers surface"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_proxy"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            // The proxy may be seen from either side; never cull it.
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_surface"),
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
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("groovers frame"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Wgpu(format!(
                "building the surface pipeline: {e}"
            )));
        }
        Ok(Self {
            layout,
            pipeline,
            uniform,
            targets: Mutex::new(None),
        })
    }
}

fn aov_buffer(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes,
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

impl Targets {
    pub(crate) fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("groovers colour"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let pixels = width as u64 * height as u64;
        Self {
            width,
            height,
            color_view: color.create_view(&Default::default()),
            color,
            position: aov_buffer(device, "groovers position", pixels * 16),
            normal: aov_buffer(device, "groovers normal", pixels * 16),
            depth: aov_buffer(device, "groovers depth", pixels * 4),
            material: aov_buffer(device, "groovers material", pixels * 4),
        }
    }
}

impl GpuContext {
    /// Renders one frame of `surface` and reads back the AOVs `request` asks for.
    pub fn render(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
    ) -> Result<FrameImages, GpuError> {
        self.render_frames(surface, request, 1, true)
            .map(|mut v| v.remove(0))
    }

    /// Renders `count` frames without reading anything back and returns each one's seconds
    /// from submission to completion (for the benches).
    pub fn time_frames(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
        count: usize,
    ) -> Result<Vec<f64>, GpuError> {
        Ok(self
            .render_frames(surface, request, count, false)?
            .into_iter()
            .map(|f| f.gpu_seconds)
            .collect())
    }

    fn render_frames(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
        count: usize,
        readback: bool,
    ) -> Result<Vec<FrameImages>, GpuError> {
        let (w, h) = (request.width, request.height);
        let max = self.max_texture_side();
        if w == 0 || h == 0 || w > max || h > max {
            return Err(GpuError::TooLarge(format!(
                "a {w}x{h} image does not fit this adapter (1 to {max} pixels per side)"
            )));
        }
        let p = &self.pipeline;
        let mut guard = p
            .targets
            .lock()
            .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
        self.checked(|| {
            if guard.as_ref().is_none_or(|t| t.width != w || t.height != h) {
                *guard = Some(Targets::new(&self.device, w, h));
            }
            let targets = guard.as_ref().expect("targets were just created");
            let aovs = request.aovs;
            let mask = (aovs.position as u32 * aov_bits::POSITION)
                | (aovs.normal as u32 * aov_bits::NORMAL)
                | (aovs.depth as u32 * aov_bits::DEPTH);
            let uniform =
                FrameUniform::new(request.view, surface.extent, w, h, surface.h_top, mask);
            self.queue
                .write_buffer(&p.uniform, 0, bytemuck::bytes_of(&uniform));
            let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("groovers surface"),
                layout: &p.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: p.uniform.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&surface.grid_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::TextureView(&surface.data_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: targets.position.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 4,
                        resource: targets.normal.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 5,
                        resource: targets.depth.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 6,
                        resource: targets.material.as_entire_binding(),
                    },
                ],
            });
            let bg = uniform.background;
            let mut frames = Vec::with_capacity(count);
            for _ in 0..count {
                let mut encoder = self.device.create_command_encoder(&Default::default());
                // Misses keep the cleared values: zeros, which the shader's encoding reads as
                // "no hit" (material index + 1 = 0).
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
                {
                    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some("groovers surface"),
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view: &targets.color_view,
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
                        })],
                        depth_stencil_attachment: None,
                        timestamp_writes: None,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    pass.set_pipeline(&p.pipeline);
                    pass.set_bind_group(0, &bind_group, &[]);
                    pass.draw(0..6, 0..1);
                }
                let started = Instant::now();
                if !readback {
                    self.queue.submit([encoder.finish()]);
                    wait_idle(self)?;
                    frames.push(FrameImages {
                        width: w,
                        height: h,
                        gpu_seconds: started.elapsed().as_secs_f64(),
                        ..Default::default()
                    });
                    continue;
                }
                frames.push(self.submit_and_read(encoder, targets, aovs, started)?);
            }
            Ok(frames)
        })
    }

    /// Submits `encoder` (the frame's passes), copies the AOVs `aovs` asks for out of `t` and
    /// reads them back; `started` is when the frame's timing began.
    pub(crate) fn submit_and_read(
        &self,
        mut encoder: wgpu::CommandEncoder,
        t: &Targets,
        aovs: Aovs,
        started: Instant,
    ) -> Result<FrameImages, GpuError> {
        let (w, h) = (t.width, t.height);
        let pixels = w as u64 * h as u64;
        let color_row = padded_row_bytes(w * 4);
        let color_stage = aovs.color.then(|| {
            let b = staging_buffer(self, color_row as u64 * h as u64);
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture: &t.color,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer: &b,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(color_row),
                        rows_per_image: Some(h),
                    },
                },
                wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
            );
            b
        });
        let mut copy = |wanted: bool, src: &wgpu::Buffer, bytes: u64| {
            wanted.then(|| {
                let b = staging_buffer(self, bytes);
                encoder.copy_buffer_to_buffer(src, 0, &b, 0, bytes);
                b
            })
        };
        let position = copy(aovs.position, &t.position, pixels * 16);
        let normal = copy(aovs.normal, &t.normal, pixels * 16);
        let depth = copy(aovs.depth, &t.depth, pixels * 4);
        let material = copy(aovs.material || aovs.depth, &t.material, pixels * 4);
        self.queue.submit([encoder.finish()]);

        let mut list: Vec<(&wgpu::Buffer, Option<(u32, u32, u32)>)> = Vec::new();
        if let Some(b) = &color_stage {
            list.push((b, Some((color_row, w * 4, h))));
        }
        for b in [&position, &normal, &depth, &material]
            .into_iter()
            .flatten()
        {
            list.push((b, None));
        }
        let mut bytes = read_buffers(self, &list)?.into_iter();
        let gpu_seconds = started.elapsed().as_secs_f64();
        let color = color_stage.map(|_| bytes.next().expect("colour bytes"));
        let floats = |v: Vec<u8>| bytemuck::cast_slice::<u8, f32>(&v).to_vec();
        let position = position.map(|_| floats(bytes.next().expect("position bytes")));
        let normal = normal.map(|_| floats(bytes.next().expect("normal bytes")));
        let depth_raw = depth.map(|_| floats(bytes.next().expect("depth bytes")));
        // The shader stores material + 1 so that a cleared buffer means "miss".
        let material_raw: Option<Vec<i32>> = material.map(|_| {
            bytemuck::cast_slice::<u8, i32>(&bytes.next().expect("material bytes"))
                .iter()
                .map(|m| m - 1)
                .collect()
        });
        let depth = depth_raw.map(|d| {
            let m = material_raw.as_ref().expect("material is read with depth");
            d.iter()
                .zip(m)
                .map(|(&d, &m)| if m < 0 { f32::INFINITY } else { d })
                .collect()
        });
        Ok(FrameImages {
            width: w,
            height: h,
            color,
            position,
            normal,
            depth,
            material: if aovs.material { material_raw } else { None },
            gpu_seconds,
        })
    }
}
