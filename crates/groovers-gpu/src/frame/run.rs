//! The frame loop every pipeline runs: check the size, take the shared targets, clear the AOV
//! buffers, record the pipeline's passes, submit, and time or read back.

use super::images::{Aovs, FrameImages, FrameRequest};
use super::readback::{submit_and_read, wait_idle};
use super::targets::{Targets, WIDEST_AOV_BYTES};
use crate::context::GpuContext;
use crate::error::GpuError;
use crate::uniforms::aov_bits;
use std::sync::Mutex;
use std::time::Instant;

/// The targets of the last image size, shared by every pipeline of a context: a frame holds
/// the lock from its uniforms' upload to its readback.
#[derive(Default)]
struct SharedTargets(Mutex<Option<Targets>>);

/// The AOV mask of `aovs` for the frame uniform's `flags.z`.
pub fn aov_mask(aovs: Aovs) -> u32 {
    (aovs.position as u32 * aov_bits::POSITION)
        | (aovs.normal as u32 * aov_bits::NORMAL)
        | (aovs.depth as u32 * aov_bits::DEPTH)
}

/// The colour attachment of a shading pass: `t`'s colour target cleared to `background`
/// (sRGB-encoded RGB and alpha, as the frame uniform holds it).
pub fn clear_to_background(
    t: &Targets,
    background: [f32; 4],
) -> wgpu::RenderPassColorAttachment<'_> {
    let bg = background;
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

/// Begins a render pass that clears the colour target of `targets` to `background` (as
/// [`clear_to_background`]), with no depth attachment: every shading pass starts this way.
pub fn begin_shading_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    targets: &'e Targets,
    background: [f32; 4],
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(clear_to_background(targets, background))],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Records a pass that clears the colour target of `targets` to `background` (as
/// [`clear_to_background`]) and draws six vertices with `pipeline` and `bind_group`: the two
/// triangles of the plane's quad, as `vs_proxy` (frame.wgsl) and the textured plane's vertex
/// stage make them.
pub fn draw_quad(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    targets: &Targets,
    background: [f32; 4],
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
) {
    let mut pass = begin_shading_pass(encoder, label, targets, background);
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, bind_group, &[]);
    pass.draw(0..6, 0..1);
}

/// The one frame of a [`run_frames`] call with `count` 1 and readback.
pub fn first(mut frames: Vec<FrameImages>) -> FrameImages {
    frames.remove(0)
}

/// Each frame's seconds from submission to completion, of a [`run_frames`] call.
pub fn seconds(frames: Vec<FrameImages>) -> Vec<f64> {
    frames.into_iter().map(|f| f.gpu_seconds).collect()
}

/// Renders `count` frames: `setup` writes the frame's uniforms and makes what the passes need
/// (bind groups, …) once; `record` records one frame's passes after the AOV buffers are
/// cleared. With `readback` each frame's AOVs are read back; without, each frame is only
/// submitted and waited for, and its images hold nothing but the time.
pub fn run_frames<S>(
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
    let pixels = u64::from(w) * u64::from(h);
    let most = ctx.max_image_pixels();
    if pixels > most {
        return Err(GpuError::TooLarge(format!(
            "a {w}x{h} image ({pixels} pixels) does not fit this adapter's buffers: it allows \
             at most {most} pixels a frame ({WIDEST_AOV_BYTES} bytes a pixel in the position \
             and normal AOVs)"
        )));
    }
    let shared = ctx.resource(|_| Ok(SharedTargets::default()))?;
    let mut guard = shared
        .0
        .lock()
        .map_err(|_| GpuError::Wgpu("a previous frame failed mid-way".into()))?;
    ctx.checked(|| {
        if guard.as_ref().is_none_or(|t| t.width != w || t.height != h) {
            *guard = Some(Targets::new(ctx.device(), w, h));
        }
        let targets = guard.as_ref().expect("targets were just created");
        let state = setup(targets)?;
        let aovs = request.aovs;
        let mut frames = Vec::with_capacity(count);
        for _ in 0..count {
            let mut encoder = ctx.device().create_command_encoder(&Default::default());
            // Misses keep the cleared values: zeros, which the shaders' encoding reads as
            // "no hit" (material index + 1 = 0). The material buffer is read back for the
            // material and the depth AOVs (readback.rs), and only then needs clearing.
            for (wanted, buffer) in [
                (aovs.position, &targets.position),
                (aovs.normal, &targets.normal),
                (aovs.depth, &targets.depth),
                (aovs.material || aovs.depth, &targets.material),
            ] {
                if wanted {
                    encoder.clear_buffer(buffer, 0, None);
                }
            }
            record(&state, targets, &mut encoder);
            let started = Instant::now();
            if !readback {
                ctx.queue().submit([encoder.finish()]);
                wait_idle(ctx)?;
                frames.push(FrameImages {
                    width: w,
                    height: h,
                    gpu_seconds: started.elapsed().as_secs_f64(),
                    ..Default::default()
                });
                continue;
            }
            frames.push(submit_and_read(ctx, encoder, targets, aovs, started)?);
        }
        Ok(frames)
    })
}
