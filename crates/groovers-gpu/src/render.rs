//! The surface renderer's pipelines and one frame of it, in one pass or two ([`Passes`]): the
//! proxy rasterised, its pixels ray-traced (paper §4), the AOVs read back by [`crate::frame`].

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::frame::{self, FrameImages, FrameRequest, Targets, layout};
use crate::shaders;
use crate::specialization::{Specialization, Specialized, made_once};
use crate::surface::{GpuSurface, Passes, surface_group, surface_layout};
use crate::uniforms::FrameUniform;
use groovers_core::scene::Antialias;
use std::sync::{Mutex, OnceLock};

/// The compiled pipelines of the surface renderer (`shaders/surface/`, see [`crate::shaders`])
/// for surfaces of one [`Specialization`], and their uniform buffer.
///
/// A frame is one pass or two ([`Passes`], chosen per surface). Two: the first rasterises the
/// proxy and finishes every pixel whose ray certainly sees bare base, queueing the others; the
/// second traces the queued pixels, one compute invocation each, after a one-invocation pass
/// that sizes its dispatch from the queue. A supersampled frame (`render.antialias` = n) is one
/// compute pass over every pixel instead, n × n rays each. An "auto" frame is the point-sampled
/// frame, then compute passes that list the blocks of pixels whose footprint is not bare, queue
/// their pixels whose footprint needs more, line-sample or supersample the queued pixels and
/// resolve them (`auto_classify.wgsl`, `auto_tiles.wgsl`, `auto_isolated.wgsl`,
/// `auto_pass.wgsl`, `lines_pass.wgsl`, `auto_resolve.wgsl`; paper §4.6).
struct SurfacePipeline {
    /// Group 0 of both passes: frame uniform, grid texture, data buffer, AOV buffers.
    layout: wgpu::BindGroupLayout,
    /// Group 1 of the first pass: the queue, its length and the occupancy bits.
    first_layout: wgpu::BindGroupLayout,
    /// The sizing pass's only group: the queue's length and the dispatch arguments.
    prepare_layout: wgpu::BindGroupLayout,
    /// Group 1 of the trace pass: the queue, its length and the colour target.
    trace_layout: wgpu::BindGroupLayout,
    /// Group 1 of both supersampling passes: the accumulator and the colour target.
    supersample_layout: wgpu::BindGroupLayout,
    /// Group 1 of the "auto" classifying passes (blocks, then pixels): the queue, its length,
    /// the occupancy bits, the accumulator, the candidate pixels for the isolated-feature pass
    /// and their count, the tiles for the tile pass and their count, and the listed blocks and
    /// their count.
    classify_layout: wgpu::BindGroupLayout,
    /// Group 1 of the "auto" tile pass: the tiles and their count, the candidate pixels and
    /// their count.
    tiles_layout: wgpu::BindGroupLayout,
    /// Group 1 of the "auto" isolated-feature pass: the candidates and their count, the queue
    /// and its length, the accumulator, the strips' queue and its length.
    isolated_layout: wgpu::BindGroupLayout,
    /// Group 1 of the "auto" sample pass: the queue, its length, the accumulator and the
    /// occupancy bits.
    auto_layout: wgpu::BindGroupLayout,
    /// Group 1 of the "auto" line pass: the strips' queue, its length and the accumulator.
    lines_layout: wgpu::BindGroupLayout,
    /// Group 1 of the "auto" resolve: the accumulator, the colour target, the listed blocks
    /// and their count.
    resolve_layout: wgpu::BindGroupLayout,
    first: wgpu::RenderPipeline,
    /// The one-pass renderer (see [`Passes`]), made when a frame first asks for it (as
    /// `supersampling`).
    full: OnceLock<wgpu::RenderPipeline>,
    prepare: wgpu::ComputePipeline,
    /// The two-pass renderer's second pass, made when a frame first asks for it.
    trace: OnceLock<wgpu::ComputePipeline>,
    /// The supersampling passes, made when a frame first asks for them: each holds a copy of
    /// the tracer, whose compilation a renderer should pay for only when it uses it.
    supersampling: OnceLock<SupersamplePipelines>,
    /// The "auto" passes, made when a frame first asks for them (as `supersampling`).
    auto: OnceLock<AutoPipelines>,
    uniform: wgpu::Buffer,
    /// What the tracer's pipelines keep of its code.
    specialization: Specialization,
}

/// Whether "auto" line-samples the pixels of isolated features (lines.wgsl): yes unless
/// `GROOVERS_AUTO_LINES=off` (for the tests and benches, which compare it with sampling).
fn auto_lines() -> bool {
    std::env::var("GROOVERS_AUTO_LINES").as_deref() != Ok("off")
}

/// Whether "auto" asks the line-sampling test of tiles first (auto_tiles.wgsl): yes unless
/// `GROOVERS_AUTO_TILES=off` (for the test that the tiles change no pixel).
fn auto_tiles() -> bool {
    std::env::var("GROOVERS_AUTO_TILES").as_deref() != Ok("off")
}

/// Whether "auto" classifies only the pixels of blocks whose footprint is not bare
/// (auto_classify.wgsl `cs_auto_blocks`): yes unless `GROOVERS_AUTO_BLOCKS=off` (for the test
/// that the blocks change no pixel).
fn auto_blocks() -> bool {
    std::env::var("GROOVERS_AUTO_BLOCKS").as_deref() != Ok("off")
}

/// The passes of a supersampled frame (`render.antialias` = n).
struct SupersamplePipelines {
    supersample: wgpu::ComputePipeline,
    resolve: wgpu::ComputePipeline,
}

/// The passes that follow the point-sampled frame of an "auto" frame.
struct AutoPipelines {
    /// The blocks of pixels whose footprint is not bare, listed for `classify` and `resolve`.
    blocks: wgpu::ComputePipeline,
    /// `classify`'s and `resolve`'s dispatch size, one workgroup a listed block
    /// (`cs_prepare_blocks`).
    prepare_blocks: wgpu::ComputePipeline,
    classify: wgpu::ComputePipeline,
    /// The tiles of the classifying pass, whose pixels some line cuts queued as candidates (its
    /// dispatch sized by the trace pass's `cs_prepare`).
    tiles: wgpu::ComputePipeline,
    /// The candidates of the classifying pass, line-sampled or queued for samples (its
    /// dispatch sized by the trace pass's `cs_prepare`).
    isolated: wgpu::ComputePipeline,
    /// The sample pass's dispatch size (`cs_prepare_auto`, beside `cs_prepare`).
    prepare: wgpu::ComputePipeline,
    sample: wgpu::ComputePipeline,
    /// The line-sampled pixels' strips (`lines_pass.wgsl`), sized by the trace pass's
    /// `cs_prepare`.
    lines: wgpu::ComputePipeline,
    resolve: wgpu::ComputePipeline,
}

/// A compute pipeline of `source`'s `entry`, over bind groups of `groups`, its overridable
/// constants set to `constants` (a module holding `common.wgsl` declares the specialisation's;
/// `prepare` declares none).
fn compute_pass(
    device: &wgpu::Device,
    label: &str,
    source: String,
    constants: &[(&str, f64)],
    groups: &[&wgpu::BindGroupLayout],
    entry: &str,
) -> Result<wgpu::ComputePipeline, GpuError> {
    frame::build_pipeline(device, label, &source, |module| {
        let pipeline_layout = frame::pipeline_layout_of(device, label, groups);
        frame::compute_pipeline(device, label, &pipeline_layout, module, entry, constants)
    })
}

/// A pipeline of `source` drawing the proxy (`vs_proxy`) with fragment entry `entry`, over bind
/// groups of `groups`, specialised to `s`.
fn proxy_pass(
    device: &wgpu::Device,
    label: &str,
    source: String,
    s: Specialization,
    groups: &[&wgpu::BindGroupLayout],
    entry: &str,
) -> Result<wgpu::RenderPipeline, GpuError> {
    frame::build_pipeline(device, label, &source, |module| {
        let pipeline_layout = frame::pipeline_layout_of(device, label, groups);
        frame::color_pipeline(
            device,
            label,
            &pipeline_layout,
            module,
            ("vs_proxy", entry),
            &[],
            &s.constants(),
        )
    })
}

impl SurfacePipeline {
    fn new(device: &wgpu::Device, specialization: Specialization) -> Result<Self, GpuError> {
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let compute = wgpu::ShaderStages::COMPUTE;
        let group = |label: &str, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let texture = |binding, visibility, sample_type| {
            layout::texture_in(
                binding,
                visibility,
                sample_type,
                wgpu::TextureViewDimension::D2,
            )
        };
        let uint = wgpu::TextureSampleType::Uint;
        let group0 = surface_layout(device);
        let first_layout = group(
            "groovers first pass",
            &[
                layout::storage_in(0, fragment, false),
                layout::storage_in(1, fragment, false),
                texture(2, fragment, uint),
            ],
        );
        let prepare_layout = group(
            "groovers prepare",
            &[
                layout::storage_in(0, compute, false),
                layout::storage_in(1, compute, false),
            ],
        );
        let trace_layout = group(
            "groovers trace pass",
            &[
                layout::storage_in(0, compute, true),
                layout::storage_in(1, compute, true),
                layout::storage_texture(2, compute, frame::COLOR_FORMAT),
            ],
        );
        let supersample_layout = group(
            "groovers supersample pass",
            &[
                layout::storage_in(0, compute, false),
                layout::storage_texture(1, compute, frame::COLOR_FORMAT),
            ],
        );
        let classify_layout = group(
            "groovers auto classify",
            &[
                layout::storage_in(0, compute, false),
                layout::storage_in(1, compute, false),
                texture(2, compute, uint),
                layout::storage_in(3, compute, false),
                layout::storage_in(4, compute, false),
                layout::storage_in(5, compute, false),
                layout::storage_in(6, compute, false),
                layout::storage_in(7, compute, false),
                layout::storage_in(8, compute, false),
                layout::storage_in(9, compute, false),
            ],
        );
        let tiles_layout = group(
            "groovers auto tiles",
            &[
                layout::storage_in(0, compute, true),
                layout::storage_in(1, compute, true),
                layout::storage_in(2, compute, false),
                layout::storage_in(3, compute, false),
            ],
        );
        let isolated_layout = group(
            "groovers auto isolated",
            &[
                layout::storage_in(0, compute, true),
                layout::storage_in(1, compute, true),
                layout::storage_in(2, compute, false),
                layout::storage_in(3, compute, false),
                layout::storage_in(4, compute, false),
                layout::storage_in(5, compute, false),
                layout::storage_in(6, compute, false),
            ],
        );
        let auto_layout = group(
            "groovers auto pass",
            &[
                layout::storage_in(0, compute, true),
                layout::storage_in(1, compute, true),
                layout::storage_in(2, compute, false),
                texture(3, compute, uint),
            ],
        );
        let lines_layout = group(
            "groovers auto lines",
            &[
                layout::storage_in(0, compute, true),
                layout::storage_in(1, compute, true),
                layout::storage_in(2, compute, false),
            ],
        );
        let resolve_layout = group(
            "groovers auto resolve",
            &[
                layout::storage_in(0, compute, false),
                layout::storage_texture(1, compute, frame::COLOR_FORMAT),
                layout::storage_in(2, compute, true),
                layout::storage_in(3, compute, true),
            ],
        );
        Ok(Self {
            first: proxy_pass(
                device,
                "groovers first pass",
                shaders::first_pass(),
                specialization,
                &[&group0, &first_layout],
                "fs_first",
            )?,
            full: OnceLock::new(),
            prepare: compute_pass(
                device,
                "groovers prepare",
                shaders::prepare(),
                &[],
                &[&prepare_layout],
                "cs_prepare",
            )?,
            trace: OnceLock::new(),
            supersampling: OnceLock::new(),
            auto: OnceLock::new(),
            layout: group0,
            first_layout,
            prepare_layout,
            trace_layout,
            supersample_layout,
            classify_layout,
            tiles_layout,
            isolated_layout,
            auto_layout,
            lines_layout,
            resolve_layout,
            uniform: frame::uniform_buffer(
                device,
                "groovers frame",
                std::mem::size_of::<FrameUniform>(),
            ),
            specialization,
        })
    }
}

impl SurfacePipeline {
    /// The one-pass renderer's pipeline, made on first use.
    fn full(&self, device: &wgpu::Device) -> Result<&wgpu::RenderPipeline, GpuError> {
        made_once(&self.full, || {
            proxy_pass(
                device,
                "groovers one pass",
                shaders::full_pass(),
                self.specialization,
                &[&self.layout],
                "fs_full",
            )
        })
    }

    /// The two-pass renderer's trace pass, made on first use.
    fn trace(&self, device: &wgpu::Device) -> Result<&wgpu::ComputePipeline, GpuError> {
        made_once(&self.trace, || {
            compute_pass(
                device,
                "groovers trace pass",
                shaders::trace_pass(),
                &self.specialization.constants(),
                &[&self.layout, &self.trace_layout],
                "cs_trace",
            )
        })
    }

    /// The supersampling passes, made on first use.
    fn supersampling(&self, device: &wgpu::Device) -> Result<&SupersamplePipelines, GpuError> {
        made_once(&self.supersampling, || {
            let groups = [&self.layout, &self.supersample_layout];
            Ok(SupersamplePipelines {
                supersample: compute_pass(
                    device,
                    "groovers supersample pass",
                    shaders::supersample_pass(),
                    &self.specialization.constants(),
                    &groups,
                    "cs_supersample",
                )?,
                resolve: compute_pass(
                    device,
                    "groovers supersample resolve",
                    shaders::supersample_resolve(),
                    &self.specialization.constants(),
                    &groups,
                    "cs_resolve",
                )?,
            })
        })
    }

    /// The "auto" passes, made on first use.
    fn auto_passes(&self, device: &wgpu::Device) -> Result<&AutoPipelines, GpuError> {
        made_once(&self.auto, || {
            Ok(AutoPipelines {
                blocks: compute_pass(
                    device,
                    "groovers auto blocks",
                    shaders::auto_classify(),
                    &self.specialization.constants(),
                    &[&self.layout, &self.classify_layout],
                    "cs_auto_blocks",
                )?,
                prepare_blocks: compute_pass(
                    device,
                    "groovers prepare blocks",
                    shaders::prepare(),
                    &[],
                    &[&self.prepare_layout],
                    "cs_prepare_blocks",
                )?,
                classify: compute_pass(
                    device,
                    "groovers auto classify",
                    shaders::auto_classify(),
                    &self.specialization.constants(),
                    &[&self.layout, &self.classify_layout],
                    "cs_auto_classify",
                )?,
                tiles: compute_pass(
                    device,
                    "groovers auto tiles",
                    shaders::auto_tiles(),
                    &self.specialization.constants(),
                    &[&self.layout, &self.tiles_layout],
                    "cs_auto_tiles",
                )?,
                isolated: compute_pass(
                    device,
                    "groovers auto isolated",
                    shaders::auto_isolated(),
                    &self.specialization.constants(),
                    &[&self.layout, &self.isolated_layout],
                    "cs_auto_isolated",
                )?,
                prepare: compute_pass(
                    device,
                    "groovers prepare auto",
                    shaders::prepare(),
                    &[],
                    &[&self.prepare_layout],
                    "cs_prepare_auto",
                )?,
                sample: compute_pass(
                    device,
                    "groovers auto pass",
                    shaders::auto_pass(),
                    &self.specialization.constants(),
                    &[&self.layout, &self.auto_layout],
                    "cs_auto",
                )?,
                lines: compute_pass(
                    device,
                    "groovers auto lines",
                    shaders::lines_pass(),
                    &self.specialization.constants(),
                    &[&self.layout, &self.lines_layout],
                    "cs_lines",
                )?,
                resolve: compute_pass(
                    device,
                    "groovers auto resolve",
                    shaders::auto_resolve(),
                    &self.specialization.constants(),
                    &[&self.layout, &self.resolve_layout],
                    "cs_auto_resolve",
                )?,
            })
        })
    }
}

/// The buffers of the two-pass renderer's queue, for one image size.
struct TraceQueue {
    pixels: u64,
    /// The pixels the first pass leaves to the trace pass: one index each.
    queue: wgpu::Buffer,
    /// [0]: the queue's length (counted by the first pass); [1]: invocations per dispatch row.
    queue_info: wgpu::Buffer,
    /// The trace pass's indirect dispatch arguments.
    dispatch: wgpu::Buffer,
}

impl TraceQueue {
    fn new(device: &wgpu::Device, pixels: u64) -> Self {
        Self::sized(device, pixels, 4)
    }

    /// A queue of `bytes` a pixel of the image (an index is 4).
    fn sized(device: &wgpu::Device, pixels: u64, bytes: u64) -> Self {
        Self {
            pixels,
            queue: frame::storage_buffer(
                device,
                "groovers queue",
                pixels * bytes,
                wgpu::BufferUsages::empty(),
            ),
            queue_info: frame::storage_buffer(
                device,
                "groovers queue info",
                8,
                wgpu::BufferUsages::COPY_DST,
            ),
            dispatch: frame::storage_buffer(
                device,
                "groovers trace dispatch",
                12,
                wgpu::BufferUsages::INDIRECT,
            ),
        }
    }
}

/// The queue of the last image size. Only used inside [`frame::run_frames`], which holds the
/// shared targets' lock meanwhile, so frames never share it.
#[derive(Default)]
struct SharedQueue(Mutex<Option<TraceQueue>>);

/// The "auto" line-sampled pixels' strips of one image size (lines_pass.wgsl): 16 bytes a
/// strip, room for [`LINE_STRIPS_PER_PIXEL`] a pixel of the image (a pixel they do not fit is
/// sampled instead).
struct LineQueue {
    pixels: u64,
    /// The blocks of pixels the block pass lists (one index each).
    blocks: TraceQueue,
    /// The tiles the classifying pass leaves to the tile pass (8 bytes each).
    tiles: TraceQueue,
    /// The pixels the classifying and tile passes leave to the isolated-feature pass.
    candidates: TraceQueue,
    /// The strips, counted by the isolated-feature pass.
    strips: TraceQueue,
}

/// Room in the line queue, in strips a pixel of the image: the line-sampled pixels are a part
/// of the image, cut into a few strips each.
const LINE_STRIPS_PER_PIXEL: u64 = 1;

impl LineQueue {
    fn new(device: &wgpu::Device, pixels: u64) -> Self {
        // An image of w × h pixels has ⌈w / t⌉ · ⌈h / t⌉ tiles of side t, never more than
        // w · h / t + 1 (a thin image's partial tiles hold few pixels each).
        // Blocks (of side SUPERSAMPLE_GROUP_SIDE, a multiple of the tiles' side) are never
        // more than tiles.
        let tile_pixels = u64::from(shaders::AUTO_TILE);
        Self {
            pixels,
            blocks: TraceQueue::sized(device, pixels.div_ceil(tile_pixels) + 1, 4),
            tiles: TraceQueue::sized(device, pixels.div_ceil(tile_pixels) + 1, 8),
            candidates: TraceQueue::new(device, pixels),
            strips: TraceQueue::sized(device, pixels, LINE_STRIPS_PER_PIXEL * 16),
        }
    }
}

/// The line queue of the last image size, shared as [`SharedQueue`] is.
#[derive(Default)]
struct SharedLineQueue(Mutex<Option<LineQueue>>);

/// What the two-pass frame, and the "auto" passes, bind beyond group 0 (the queue's groups).
struct TwoPass {
    first: wgpu::BindGroup,
    prepare: wgpu::BindGroup,
    trace: wgpu::BindGroup,
    queue: wgpu::Buffer,
    queue_info: wgpu::Buffer,
    dispatch: wgpu::Buffer,
}

/// What the "auto" passes bind beyond group 0 (and the queue's groups).
struct AutoPass {
    /// The classifying passes' group 1: the queue, its length, the occupancy, the accumulator,
    /// the candidates, the tiles and the blocks.
    classify: wgpu::BindGroup,
    /// The per-pixel classifying pass's and the resolve's sizing group (the blocks' count and
    /// dispatch).
    prepare_blocks: wgpu::BindGroup,
    blocks_info: wgpu::Buffer,
    blocks_dispatch: wgpu::Buffer,
    /// The tile pass's sizing group (the tiles' count and dispatch) and its group 1.
    prepare_tiles: wgpu::BindGroup,
    tiles: wgpu::BindGroup,
    tiles_info: wgpu::Buffer,
    tiles_dispatch: wgpu::Buffer,
    /// The isolated-feature pass's sizing group (the candidates' count and dispatch) and its
    /// group 1.
    prepare_isolated: wgpu::BindGroup,
    isolated: wgpu::BindGroup,
    candidates_info: wgpu::Buffer,
    candidates_dispatch: wgpu::Buffer,
    /// The sample pass's group 1: the queue, its length, the accumulator.
    sample: wgpu::BindGroup,
    /// The line pass's sizing group: the line queue's length and its dispatch arguments.
    prepare_lines: wgpu::BindGroup,
    /// The line pass's group 1: the strips' queue, its length, the accumulator.
    lines: wgpu::BindGroup,
    line_queue_info: wgpu::Buffer,
    line_dispatch: wgpu::Buffer,
    /// The resolve's group 1: the accumulator, the colour target and the blocks.
    resolve: wgpu::BindGroup,
}

/// What every frame of a [`frame::run_frames`] call binds.
struct Bound {
    surface: wgpu::BindGroup,
    /// The queue's groups, when the frame has two passes or is "auto".
    two: Option<TwoPass>,
    /// Whether the point-sampled frame takes two passes ([`Passes::Two`]).
    two_pass: bool,
    /// The "auto" passes' groups, when they follow the point-sampled frame.
    auto: Option<AutoPass>,
    /// The supersampling passes' group 1 and accumulator, when the frame is supersampled (it
    /// then has no other pass).
    supersample: Option<(wgpu::BindGroup, wgpu::Buffer)>,
}

/// The supersampling accumulator of the last image size (16 bytes a pixel: three colour sums
/// and a hit count), shared as [`SharedQueue`] is.
#[derive(Default)]
struct SharedAccumulator(Mutex<Option<(u64, wgpu::Buffer)>>);

impl GpuContext {
    /// Renders one frame of `surface` and reads back the AOVs `request` asks for.
    pub fn render(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
    ) -> Result<FrameImages, GpuError> {
        self.render_frames(surface, request, 1, true)
            .map(frame::first)
    }

    /// Renders `count` frames without reading anything back and returns each one's seconds
    /// from submission to completion (for the benches).
    pub fn time_frames(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
        count: usize,
    ) -> Result<Vec<f64>, GpuError> {
        self.render_frames(surface, request, count, false)
            .map(frame::seconds)
    }

    fn render_frames(
        &self,
        surface: &GpuSurface,
        request: &FrameRequest,
        count: usize,
        readback: bool,
    ) -> Result<Vec<FrameImages>, GpuError> {
        if let Some(mesh) = &surface.mesh {
            return self.render_mesh_frames(surface, mesh, request, count, readback);
        }
        let pipelines = self.resource(|_| Ok(Specialized::<SurfacePipeline>::default()))?;
        let p = pipelines.get(
            surface
                .specialization
                .for_frame(request.aovs, &request.view.lights),
            |s| SurfacePipeline::new(self.device(), s),
        )?;
        let queues = self.resource(|_| Ok(SharedQueue::default()))?;
        let accumulators = self.resource(|_| Ok(SharedAccumulator::default()))?;
        let line_queues = self.resource(|_| Ok(SharedLineQueue::default()))?;
        let mut uniform = FrameUniform::new(
            request.view,
            surface.extent,
            request.width,
            request.height,
            surface.h_top,
            frame::aov_mask(request.aovs),
        );
        if request.view.render.antialias == Antialias::Auto && !auto_lines() {
            uniform.flags[3] |= shaders::AUTO_LINES_OFF;
        }
        if request.view.render.antialias == Antialias::Auto && !auto_tiles() {
            uniform.flags[3] |= shaders::AUTO_TILES_OFF;
        }
        if request.view.render.antialias == Antialias::Auto && !auto_blocks() {
            uniform.flags[3] |= shaders::AUTO_BLOCKS_OFF;
        }
        frame::run_frames(
            self,
            request,
            count,
            readback,
            |targets| {
                self.queue()
                    .write_buffer(&p.uniform, 0, bytemuck::bytes_of(&uniform));
                // One sample a side is the pixel centre: point sampling, as "none".
                let supersample = if request.view.render.antialias.samples_per_side() > 1 {
                    p.supersampling(self.device())?;
                    Some(self.supersample_group(p, &accumulators, targets)?)
                } else {
                    None
                };
                let is_auto = request.view.render.antialias == Antialias::Auto;
                if is_auto {
                    p.auto_passes(self.device())?;
                }
                let two_pass = surface.passes == Passes::Two && supersample.is_none();
                if two_pass {
                    p.trace(self.device())?;
                } else if supersample.is_none() {
                    p.full(self.device())?;
                }
                let two = if two_pass || is_auto {
                    Some(self.two_pass_groups(p, &queues, surface, targets)?)
                } else {
                    None
                };
                let auto = match &two {
                    Some(two) if is_auto => Some(self.auto_groups(
                        p,
                        &accumulators,
                        &line_queues,
                        two,
                        surface,
                        targets,
                    )?),
                    _ => None,
                };
                let surface = surface_group(self.device(), &p.layout, &p.uniform, surface, targets);
                Ok(Bound {
                    surface,
                    two,
                    two_pass,
                    auto,
                    supersample,
                })
            },
            |bound, targets, encoder| {
                if let Some((group, accumulator)) = &bound.supersample {
                    encoder.clear_buffer(accumulator, 0, None);
                    let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("groovers supersample"),
                        timestamp_writes: None,
                    });
                    let side = shaders::SUPERSAMPLE_GROUP_SIDE;
                    let (gx, gy) = (targets.width.div_ceil(side), targets.height.div_ceil(side));
                    // One z slice a sample, and one more for the centre's AOVs when n is even
                    // (supersample_pass.wgsl).
                    let n = request.view.render.antialias.samples_per_side();
                    let slices = n * n + u32::from(n.is_multiple_of(2));
                    pass.set_bind_group(0, &bound.surface, &[]);
                    pass.set_bind_group(1, group, &[]);
                    let passes = p
                        .supersampling
                        .get()
                        .expect("made when the frame was bound");
                    pass.set_pipeline(&passes.supersample);
                    pass.dispatch_workgroups(gx, gy, slices);
                    pass.set_pipeline(&passes.resolve);
                    pass.dispatch_workgroups(gx, gy, 1);
                    return;
                }
                let point_two = bound.two.as_ref().filter(|_| bound.two_pass);
                if let Some(two) = point_two {
                    encoder.clear_buffer(&two.queue_info, 0, None);
                }
                {
                    let mut pass = frame::begin_shading_pass(
                        encoder,
                        "groovers surface",
                        targets,
                        uniform.background,
                    );
                    pass.set_pipeline(if point_two.is_some() {
                        &p.first
                    } else {
                        p.full.get().expect("made when the frame was bound")
                    });
                    pass.set_bind_group(0, &bound.surface, &[]);
                    if let Some(two) = point_two {
                        pass.set_bind_group(1, &two.first, &[]);
                    }
                    pass.draw(0..6, 0..1);
                }
                if let Some(two) = point_two {
                    let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("groovers trace"),
                        timestamp_writes: None,
                    });
                    pass.set_pipeline(&p.prepare);
                    pass.set_bind_group(0, &two.prepare, &[]);
                    pass.dispatch_workgroups(1, 1, 1);
                    pass.set_pipeline(p.trace.get().expect("made when the frame was bound"));
                    pass.set_bind_group(0, &bound.surface, &[]);
                    pass.set_bind_group(1, &two.trace, &[]);
                    pass.dispatch_workgroups_indirect(&two.dispatch, 0);
                }
                if let (Some(two), Some(auto)) = (&bound.two, &bound.auto) {
                    // The point-sampled frame is done (its queue, if any, traced): the queue
                    // now takes the pixels that need samples.
                    encoder.clear_buffer(&two.queue_info, 0, None);
                    encoder.clear_buffer(&auto.line_queue_info, 0, None);
                    encoder.clear_buffer(&auto.candidates_info, 0, None);
                    encoder.clear_buffer(&auto.tiles_info, 0, None);
                    encoder.clear_buffer(&auto.blocks_info, 0, None);
                    let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("groovers auto"),
                        timestamp_writes: None,
                    });
                    let side = shaders::SUPERSAMPLE_GROUP_SIDE;
                    pass.set_bind_group(0, &bound.surface, &[]);
                    let (gx, gy) = (targets.width.div_ceil(side), targets.height.div_ceil(side));
                    let passes = p.auto.get().expect("made when the frame was bound");
                    pass.set_pipeline(&passes.blocks);
                    pass.set_bind_group(1, &auto.classify, &[]);
                    pass.dispatch_workgroups(gx.div_ceil(8), gy.div_ceil(8), 1);
                    pass.set_pipeline(&passes.prepare_blocks);
                    pass.set_bind_group(0, &auto.prepare_blocks, &[]);
                    pass.dispatch_workgroups(1, 1, 1);
                    pass.set_pipeline(&passes.classify);
                    pass.set_bind_group(0, &bound.surface, &[]);
                    pass.set_bind_group(1, &auto.classify, &[]);
                    pass.dispatch_workgroups_indirect(&auto.blocks_dispatch, 0);
                    pass.set_pipeline(&p.prepare);
                    pass.set_bind_group(0, &auto.prepare_tiles, &[]);
                    pass.dispatch_workgroups(1, 1, 1);
                    pass.set_pipeline(&passes.tiles);
                    pass.set_bind_group(0, &bound.surface, &[]);
                    pass.set_bind_group(1, &auto.tiles, &[]);
                    pass.dispatch_workgroups_indirect(&auto.tiles_dispatch, 0);
                    pass.set_pipeline(&p.prepare);
                    pass.set_bind_group(0, &auto.prepare_isolated, &[]);
                    pass.dispatch_workgroups(1, 1, 1);
                    pass.set_pipeline(&passes.isolated);
                    pass.set_bind_group(0, &bound.surface, &[]);
                    pass.set_bind_group(1, &auto.isolated, &[]);
                    pass.dispatch_workgroups_indirect(&auto.candidates_dispatch, 0);
                    pass.set_pipeline(&passes.prepare);
                    pass.set_bind_group(0, &two.prepare, &[]);
                    pass.dispatch_workgroups(1, 1, 1);
                    pass.set_pipeline(&passes.sample);
                    pass.set_bind_group(0, &bound.surface, &[]);
                    pass.set_bind_group(1, &auto.sample, &[]);
                    pass.dispatch_workgroups_indirect(&two.dispatch, 0);
                    pass.set_pipeline(&p.prepare);
                    pass.set_bind_group(0, &auto.prepare_lines, &[]);
                    pass.dispatch_workgroups(1, 1, 1);
                    pass.set_pipeline(&passes.lines);
                    pass.set_bind_group(0, &bound.surface, &[]);
                    pass.set_bind_group(1, &auto.lines, &[]);
                    pass.dispatch_workgroups_indirect(&auto.line_dispatch, 0);
                    pass.set_pipeline(&passes.resolve);
                    pass.set_bind_group(1, &auto.resolve, &[]);
                    pass.dispatch_workgroups_indirect(&auto.blocks_dispatch, 0);
                }
            },
        )
    }

    /// The supersampling passes' group 1 over the accumulator of `targets`' size (made or
    /// remade here), and the accumulator.
    fn supersample_group(
        &self,
        p: &SurfacePipeline,
        accumulators: &SharedAccumulator,
        targets: &Targets,
    ) -> Result<(wgpu::BindGroup, wgpu::Buffer), GpuError> {
        let accumulator = self.accumulator(accumulators, targets)?;
        let group = self.device().create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("groovers supersample passes"),
            layout: &p.supersample_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: accumulator.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&targets.color_view),
                },
            ],
        });
        Ok((group, accumulator))
    }

    /// The accumulator of `targets`' size (made or remade here), shared by supersampling and
    /// "auto".
    fn accumulator(
        &self,
        accumulators: &SharedAccumulator,
        targets: &Targets,
    ) -> Result<wgpu::Buffer, GpuError> {
        let pixels = u64::from(targets.width) * u64::from(targets.height);
        let mut slot = accumulators
            .0
            .lock()
            .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
        if slot.as_ref().is_none_or(|(size, _)| *size != pixels) {
            let buffer = frame::storage_buffer(
                self.device(),
                "groovers supersample accumulator",
                pixels * 16,
                wgpu::BufferUsages::COPY_DST,
            );
            *slot = Some((pixels, buffer));
        }
        let (_, accumulator) = slot.as_ref().expect("the accumulator was just made");
        Ok(accumulator.clone())
    }

    /// The two-pass frame's groups over the queue of `targets`' size (made or remade here).
    fn two_pass_groups(
        &self,
        p: &SurfacePipeline,
        queues: &SharedQueue,
        surface: &GpuSurface,
        targets: &Targets,
    ) -> Result<TwoPass, GpuError> {
        let pixels = u64::from(targets.width) * u64::from(targets.height);
        let mut slot = queues
            .0
            .lock()
            .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
        if slot.as_ref().is_none_or(|q| q.pixels != pixels) {
            *slot = Some(TraceQueue::new(self.device(), pixels));
        }
        let q = slot.as_ref().expect("the queue was just made");
        let group = |layout: &wgpu::BindGroupLayout, resources: &[wgpu::BindingResource]| {
            let entries: Vec<wgpu::BindGroupEntry> = resources
                .iter()
                .enumerate()
                .map(|(i, r)| wgpu::BindGroupEntry {
                    binding: i as u32,
                    resource: r.clone(),
                })
                .collect();
            self.device().create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("groovers surface pass"),
                layout,
                entries: &entries,
            })
        };
        Ok(TwoPass {
            first: group(
                &p.first_layout,
                &[
                    q.queue.as_entire_binding(),
                    q.queue_info.as_entire_binding(),
                    wgpu::BindingResource::TextureView(&surface.occupancy_view),
                ],
            ),
            prepare: group(
                &p.prepare_layout,
                &[
                    q.queue_info.as_entire_binding(),
                    q.dispatch.as_entire_binding(),
                ],
            ),
            trace: group(
                &p.trace_layout,
                &[
                    q.queue.as_entire_binding(),
                    q.queue_info.as_entire_binding(),
                    wgpu::BindingResource::TextureView(&targets.color_view),
                ],
            ),
            queue: q.queue.clone(),
            queue_info: q.queue_info.clone(),
            dispatch: q.dispatch.clone(),
        })
    }

    /// The "auto" passes' groups over the queue of `two`, the accumulator of `targets`' size
    /// (shared with supersampling) and the line queue of that size (both made or remade here).
    fn auto_groups(
        &self,
        p: &SurfacePipeline,
        accumulators: &SharedAccumulator,
        line_queues: &SharedLineQueue,
        two: &TwoPass,
        surface: &GpuSurface,
        targets: &Targets,
    ) -> Result<AutoPass, GpuError> {
        let accumulator = self.accumulator(accumulators, targets)?;
        let pixels = u64::from(targets.width) * u64::from(targets.height);
        let mut slot = line_queues
            .0
            .lock()
            .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
        if slot.as_ref().is_none_or(|q| q.pixels != pixels) {
            *slot = Some(LineQueue::new(self.device(), pixels));
        }
        let lines = slot.as_ref().expect("the line queue was just made");
        let group = |label, layout, entries: &[wgpu::BindGroupEntry]| {
            self.device().create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout,
                entries,
            })
        };
        let entry = |binding, resource| wgpu::BindGroupEntry { binding, resource };
        // A sizing pass's group (prepare.wgsl) over a queue's length and dispatch arguments.
        let prepare = |label, q: &TraceQueue| {
            group(
                label,
                &p.prepare_layout,
                &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: q.queue_info.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: q.dispatch.as_entire_binding(),
                    },
                ],
            )
        };
        let classify = group(
            "groovers auto classify",
            &p.classify_layout,
            &[
                entry(0, two.queue.as_entire_binding()),
                entry(1, two.queue_info.as_entire_binding()),
                entry(
                    2,
                    wgpu::BindingResource::TextureView(&surface.occupancy_view),
                ),
                entry(3, accumulator.as_entire_binding()),
                entry(4, lines.candidates.queue.as_entire_binding()),
                entry(5, lines.candidates.queue_info.as_entire_binding()),
                entry(6, lines.tiles.queue.as_entire_binding()),
                entry(7, lines.tiles.queue_info.as_entire_binding()),
                entry(8, lines.blocks.queue.as_entire_binding()),
                entry(9, lines.blocks.queue_info.as_entire_binding()),
            ],
        );
        let prepare_blocks = prepare("groovers prepare blocks", &lines.blocks);
        let resolve = group(
            "groovers auto resolve",
            &p.resolve_layout,
            &[
                entry(0, accumulator.as_entire_binding()),
                entry(1, wgpu::BindingResource::TextureView(&targets.color_view)),
                entry(2, lines.blocks.queue.as_entire_binding()),
                entry(3, lines.blocks.queue_info.as_entire_binding()),
            ],
        );
        let prepare_tiles = prepare("groovers prepare tiles", &lines.tiles);
        let tiles = group(
            "groovers auto tiles",
            &p.tiles_layout,
            &[
                entry(0, lines.tiles.queue.as_entire_binding()),
                entry(1, lines.tiles.queue_info.as_entire_binding()),
                entry(2, lines.candidates.queue.as_entire_binding()),
                entry(3, lines.candidates.queue_info.as_entire_binding()),
            ],
        );
        let prepare_isolated = prepare("groovers prepare isolated", &lines.candidates);
        let isolated = group(
            "groovers auto isolated",
            &p.isolated_layout,
            &[
                entry(0, lines.candidates.queue.as_entire_binding()),
                entry(1, lines.candidates.queue_info.as_entire_binding()),
                entry(2, two.queue.as_entire_binding()),
                entry(3, two.queue_info.as_entire_binding()),
                entry(4, accumulator.as_entire_binding()),
                entry(5, lines.strips.queue.as_entire_binding()),
                entry(6, lines.strips.queue_info.as_entire_binding()),
            ],
        );
        let sample = group(
            "groovers auto samples",
            &p.auto_layout,
            &[
                entry(0, two.queue.as_entire_binding()),
                entry(1, two.queue_info.as_entire_binding()),
                entry(2, accumulator.as_entire_binding()),
                entry(
                    3,
                    wgpu::BindingResource::TextureView(&surface.occupancy_view),
                ),
            ],
        );
        let prepare_lines = prepare("groovers prepare lines", &lines.strips);
        let line_pass = group(
            "groovers auto lines",
            &p.lines_layout,
            &[
                entry(0, lines.strips.queue.as_entire_binding()),
                entry(1, lines.strips.queue_info.as_entire_binding()),
                entry(2, accumulator.as_entire_binding()),
            ],
        );
        Ok(AutoPass {
            classify,
            prepare_blocks,
            blocks_info: lines.blocks.queue_info.clone(),
            blocks_dispatch: lines.blocks.dispatch.clone(),
            prepare_tiles,
            tiles,
            tiles_info: lines.tiles.queue_info.clone(),
            tiles_dispatch: lines.tiles.dispatch.clone(),
            prepare_isolated,
            isolated,
            candidates_info: lines.candidates.queue_info.clone(),
            candidates_dispatch: lines.candidates.dispatch.clone(),
            sample,
            prepare_lines,
            lines: line_pass,
            line_queue_info: lines.strips.queue_info.clone(),
            line_dispatch: lines.strips.dispatch.clone(),
            resolve,
        })
    }
}
