//! Copying GPU results back to the CPU: one helper, used for every AOV.

use crate::context::GpuContext;
use crate::error::GpuError;
use std::sync::mpsc;
use std::time::Duration;

/// How long a frame may take before we give up instead of hanging.
pub(crate) const GPU_TIMEOUT: Duration = Duration::from_secs(600);

/// Bytes per row of a texture-to-buffer copy: `unpadded` rounded up to
/// `COPY_BYTES_PER_ROW_ALIGNMENT` (256), as wgpu requires.
pub(crate) fn padded_row_bytes(unpadded: u32) -> u32 {
    unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

/// A buffer the GPU copies into and the CPU then maps.
pub(crate) fn staging_buffer(ctx: &GpuContext, size: u64) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("groovers readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    })
}

/// Waits for all submitted work, bounded by [`GPU_TIMEOUT`].
pub(crate) fn wait_idle(ctx: &GpuContext) -> Result<(), GpuError> {
    ctx.device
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

/// Maps each of `buffers` (already filled by submitted copies) and returns their bytes, rows
/// un-padded where `row` is `Some((padded, unpadded, rows))`.
pub(crate) fn read_buffers(
    ctx: &GpuContext,
    buffers: &[(&wgpu::Buffer, Option<(u32, u32, u32)>)],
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
