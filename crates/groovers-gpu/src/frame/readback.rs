//! Copying GPU results back to the CPU: one helper, used for every AOV of every pipeline.

use super::images::{Aovs, FrameImages};
use super::targets::Targets;
use crate::context::GpuContext;
use crate::error::GpuError;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// How long a frame may take before we give up instead of hanging.
pub const GPU_TIMEOUT: Duration = Duration::from_secs(600);

/// Bytes per row of a texture-to-buffer copy: `unpadded` rounded up to
/// `COPY_BYTES_PER_ROW_ALIGNMENT` (256), as wgpu requires.
pub(crate) fn padded_row_bytes(unpadded: u32) -> u32 {
    unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

/// A buffer the GPU copies into and the CPU then maps.
pub(crate) fn staging_buffer(ctx: &GpuContext, size: u64) -> wgpu::Buffer {
    ctx.device().create_buffer(&wgpu::BufferDescriptor {
        label: Some("groovers readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    })
}

/// Waits for all submitted work, bounded by [`GPU_TIMEOUT`].
pub(crate) fn wait_idle(ctx: &GpuContext) -> Result<(), GpuError> {
    ctx.device()
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: Some(GPU_TIMEOUT),
        })
        .map(|_| ())
        .map_err(|e| match e {
            wgpu::PollError::Timeout => GpuError::Timeout(GPU_TIMEOUT.as_secs()),
            other => GpuError::Wgpu(other.to_string()),
        })
}

/// A staging buffer to read and, for a texture's copy, its rows: (padded bytes, unpadded
/// bytes, rows).
type Readback<'a> = (&'a wgpu::Buffer, Option<(u32, u32, u32)>);

/// Maps each of `buffers` (already filled by submitted copies) and returns their bytes, rows
/// un-padded where `row` is `Some((padded, unpadded, rows))`.
pub(crate) fn read_buffers(
    ctx: &GpuContext,
    buffers: &[Readback<'_>],
) -> Result<Vec<Vec<u8>>, GpuError> {
    let (tx, rx) = mpsc::channel();
    for (i, (buffer, _)) in buffers.iter().enumerate() {
        let tx = tx.clone();
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send((i, r));
        });
    }
    drop(tx);
    wait_idle(ctx)?;
    for (_, r) in rx.try_iter() {
        r.map_err(|e| GpuError::Wgpu(format!("mapping a readback buffer failed: {e}")))?;
    }
    let mut out = Vec::with_capacity(buffers.len());
    for (buffer, rows) in buffers {
        let view = buffer
            .get_mapped_range(..)
            .map_err(|e| GpuError::Wgpu(e.to_string()))?;
        let bytes = match rows {
            None => view.to_vec(),
            Some((padded, unpadded, count)) => {
                let mut v = Vec::with_capacity((*unpadded * *count) as usize);
                for r in 0..*count as usize {
                    let start = r * *padded as usize;
                    v.extend_from_slice(&view[start..start + *unpadded as usize]);
                }
                v
            }
        };
        drop(view);
        buffer.unmap();
        out.push(bytes);
    }
    Ok(out)
}

/// Submits `encoder` (the frame's passes), copies the AOVs `aovs` asks for out of `t` and
/// reads them back; `started` is when the frame's timing began.
pub(crate) fn submit_and_read(
    ctx: &GpuContext,
    mut encoder: wgpu::CommandEncoder,
    t: &Targets,
    aovs: Aovs,
    started: Instant,
) -> Result<FrameImages, GpuError> {
    let (w, h) = (t.width, t.height);
    let pixels = w as u64 * h as u64;
    let color_row = padded_row_bytes(w * 4);
    let color_stage = aovs.color.then(|| {
        let b = staging_buffer(ctx, color_row as u64 * h as u64);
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
            let b = staging_buffer(ctx, bytes);
            encoder.copy_buffer_to_buffer(src, 0, &b, 0, bytes);
            b
        })
    };
    let position = copy(aovs.position, &t.position, pixels * 16);
    let normal = copy(aovs.normal, &t.normal, pixels * 16);
    let depth = copy(aovs.depth, &t.depth, pixels * 4);
    let material = copy(aovs.material || aovs.depth, &t.material, pixels * 4);
    ctx.queue().submit([encoder.finish()]);

    let mut list: Vec<Readback<'_>> = Vec::new();
    if let Some(b) = &color_stage {
        list.push((b, Some((color_row, w * 4, h))));
    }
    for b in [&position, &normal, &depth, &material]
        .into_iter()
        .flatten()
    {
        list.push((b, None));
    }
    let mut bytes = read_buffers(ctx, &list)?.into_iter();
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
