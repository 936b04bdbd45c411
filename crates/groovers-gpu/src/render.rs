//! The surface pipeline and one frame: proxy rasterised, fragments ray-traced, AOVs read back.

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::readback::{padded_row_bytes, read_buffers, staging_buffer, wait_idle};
use crate::shaders;
use crate::surface::{GpuSurface, Passes};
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
    /// The pixels the first pass leaves to the trace pass: one index each.
    queue: wgpu::Buffer,
    /// [0]: the queue's length (counted by the first pass); [1]: invocations per dispatch row.
    queue_info: wgpu::Buffer,
    /// The trace pass's indirect dispatch arguments.
    dispatch: wgpu::Buffer,
}

/// The compiled pipelines of the surface renderer (`shaders/surface/`, see [`crate::shaders`])
/// and their reusable buffers.
///
/// A frame is one pass or two ([`Passes`], chosen per surface). Two: the first rasterises the proxy and finishes every pixel whose ray
/// certainly sees bare base, queueing the others; the second traces the queued pixels, one
/// compute invocation each, after a one-invocation pass that sizes its dispatch from the queue.
pub(crate) struct SurfacePipeline {
    /// Group 0 of both passes: frame uniform, grid and data textures, AOV buffers.
    layout: wgpu::BindGroupLayout,
    /// Group 1 of the first pass: the queue and its length.
    first_layout: wgpu::BindGroupLayout,
    /// The sizing pass's only group: the queue's length and the dispatch arguments.
    prepare_layout: wgpu::BindGroupLayout,
    /// Group 1 of the trace pass: the queue, its length and the colour target.
    trace_layout: wgpu::BindGroupLayout,
    first: wgpu::RenderPipeline,
    /// The one-pass renderer (see [`Passes`]).
    full: wgpu::RenderPipeline,
    prepare: wgpu::ComputePipeline,
    trace: wgpu::ComputePipeline,
    uniform: wgpu::Buffer,
    targets: Mutex<Option<Targets>>,
}

pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

fn storage_entry(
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

fn shader_module(device: &wgpu::Device, label: &str, source: String) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

fn compute_pipeline(
    device: &wgpu::Device,
    label: &str,
    layouts: &[&wgpu::BindGroupLayout],
    module: &wgpu::ShaderModule,
    entry_point: &str,
) -> wgpu::ComputePipeline {
    let layouts: Vec<Option<&wgpu::BindGroupLayout>> = layouts.iter().map(|l| Some(*l)).collect();
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &layouts,
        immediate_size: 0,
    });
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(label),
        layout: Some(&layout),
        module,
        entry_point: Some(entry_point),
        compilation_options: Default::default(),
        cache: None,
    })
}

/// A render pipeline that rasterises the proxy (`vs_proxy`) and runs `fragment_entry` on it.
fn proxy_pipeline(
    device: &wgpu::Device,
    label: &str,
    layouts: &[&wgpu::BindGroupLayout],
    module: &wgpu::ShaderModule,
    fragment_entry: &str,
) -> wgpu::RenderPipeline {
    let layouts: Vec<Option<&wgpu::BindGroupLayout>> = layouts.iter().map(|l| Some(*l)).collect();
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &layouts,
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module,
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
            module,
            entry_point: Some(fragment_entry),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl SurfacePipeline {
    pub(crate) fn new(device: &wgpu::Device) -> Result<Self, GpuError> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let shaded = wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE;
        let compute = wgpu::ShaderStages::COMPUTE;
        let texture = |binding, sample_type| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: shaded,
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
                    visibility: wgpu::ShaderStages::VERTEX | shaded,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                texture(1, wgpu::TextureSampleType::Uint),
                texture(2, wgpu::TextureSampleType::Float { filterable: false }),
                storage_entry(3, shaded, false),
                storage_entry(4, shaded, false),
                storage_entry(5, shaded, false),
                storage_entry(6, shaded, false),
            ],
        });
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let first_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("groovers first pass"),
            entries: &[
                storage_entry(0, fragment, false),
                storage_entry(1, fragment, false),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: fragment,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Uint,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
            ],
        });
        let prepare_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("groovers prepare"),
            entries: &[
                storage_entry(0, compute, false),
                storage_entry(1, compute, false),
            ],
        });
        let trace_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("groovers trace pass"),
            entries: &[
                storage_entry(0, compute, true),
                storage_entry(1, compute, true),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: compute,
                    ty: wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: COLOR_FORMAT,
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                    count: None,
                },
            ],
        });

        let first_module = shader_module(device, "groovers first pass", shaders::first_pass());
        let first = proxy_pipeline(
            device,
            "groovers first pass",
            &[&layout, &first_layout],
            &first_module,
            "fs_first",
        );
        let full_module = shader_module(device, "groovers one pass", shaders::full_pass());
        let full = proxy_pipeline(
            device,
            "groovers one pass",
            &[&layout],
            &full_module,
            "fs_full",
        );
        let prepare_module = shader_module(device, "groovers prepare", shaders::prepare());
        let prepare = compute_pipeline(
            device,
            "groovers prepare",
            &[&prepare_layout],
            &prepare_module,
            "cs_prepare",
        );
        let trace_module = shader_module(device, "groovers trace pass", shaders::trace_pass());
        let trace = compute_pipeline(
            device,
            "groovers trace pass",
            &[&layout, &trace_layout],
            &trace_module,
            "cs_trace",
        );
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
            first_layout,
            prepare_layout,
            trace_layout,
            first,
            full,
            prepare,
            trace,
            uniform,
            targets: Mutex::new(None),
        })
    }
}

/// Bytes a pixel takes in the widest AOV buffer (position and normal: four f32s), which
/// bounds a frame's size by the device's buffer limits ([`GpuContext::max_image_pixels`]).
pub(crate) const WIDEST_AOV_BYTES: u64 = 16;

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
            // Written by the first pass as its attachment and by the trace pass as storage.
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let pixels = width as u64 * height as u64;
        Self {
            width,
            height,
            color_view: color.create_view(&Default::default()),
            color,
            position: aov_buffer(device, "groovers position", pixels * WIDEST_AOV_BYTES),
            normal: aov_buffer(device, "groovers normal", pixels * WIDEST_AOV_BYTES),
            depth: aov_buffer(device, "groovers depth", pixels * 4),
            material: aov_buffer(device, "groovers material", pixels * 4),
            queue: aov_buffer(device, "groovers queue", pixels * 4),
            queue_info: aov_buffer(device, "groovers queue info", 8),
            dispatch: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("groovers trace dispatch"),
                size: 12,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::INDIRECT,
                mapped_at_creation: false,
            }),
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
        let pixels = u64::from(w) * u64::from(h);
        let most = self.max_image_pixels();
        if pixels > most {
            return Err(GpuError::TooLarge(format!(
                "a {w}x{h} image ({pixels} pixels) does not fit this adapter's buffers: it \
                 allows at most {most} pixels a frame ({WIDEST_AOV_BYTES} bytes a pixel in the \
                 position and normal AOVs)"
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
            let group = |layout: &wgpu::BindGroupLayout, resources: &[wgpu::BindingResource]| {
                let entries: Vec<wgpu::BindGroupEntry> = resources
                    .iter()
                    .enumerate()
                    .map(|(i, r)| wgpu::BindGroupEntry {
                        binding: i as u32,
                        resource: r.clone(),
                    })
                    .collect();
                self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("groovers surface pass"),
                    layout,
                    entries: &entries,
                })
            };
            let first_group = group(
                &p.first_layout,
                &[
                    targets.queue.as_entire_binding(),
                    targets.queue_info.as_entire_binding(),
                    wgpu::BindingResource::TextureView(&surface.occupancy_view),
                ],
            );
            let prepare_group = group(
                &p.prepare_layout,
                &[
                    targets.queue_info.as_entire_binding(),
                    targets.dispatch.as_entire_binding(),
                ],
            );
            let trace_group = group(
                &p.trace_layout,
                &[
                    targets.queue.as_entire_binding(),
                    targets.queue_info.as_entire_binding(),
                    wgpu::BindingResource::TextureView(&targets.color_view),
                ],
            );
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
                    (true, &targets.queue_info),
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
                    let two = surface.passes == Passes::Two;
                    pass.set_pipeline(if two { &p.first } else { &p.full });
                    pass.set_bind_group(0, &bind_group, &[]);
                    if two {
                        pass.set_bind_group(1, &first_group, &[]);
                    }
                    pass.draw(0..6, 0..1);
                }
                if surface.passes == Passes::Two {
                    let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("groovers trace"),
                        timestamp_writes: None,
                    });
                    pass.set_pipeline(&p.prepare);
                    pass.set_bind_group(0, &prepare_group, &[]);
                    pass.dispatch_workgroups(1, 1, 1);
                    pass.set_pipeline(&p.trace);
                    pass.set_bind_group(0, &bind_group, &[]);
                    pass.set_bind_group(1, &trace_group, &[]);
                    pass.dispatch_workgroups_indirect(&targets.dispatch, 0);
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
