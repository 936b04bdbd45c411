//! A mesh with UVs on the device (paper §3; `shaders/surface/mesh_pass.wgsl`): its triangles
//! and tangent frames as a vertex buffer, with each vertex's shell direction, and the band of
//! texture space that wraps around it. [`crate::mesh_render`] draws its frames.

use crate::context::GpuContext;
use crate::error::GpuError;
use glam::{DVec3, Vec3};
use groovers_core::mesh::TangentFrames;
use std::collections::HashMap;
use wgpu::util::DeviceExt;

/// Floats a vertex: position 3, normal 3, tangent 4, uv 2, scale 3, push 3 (`vs_shell`).
pub(crate) const VERTEX_FLOATS: usize = 18;

/// A mesh's triangles and tangent frames on the device.
pub struct GpuMesh {
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) index_count: u32,
    /// The corners of the shell's bounding box (the frame's depth range encloses them).
    pub(crate) corners: [DVec3; 8],
    /// `mesh_wrap` of mesh_pass.wgsl: the band whose u wraps around the mesh.
    pub(crate) wrap: wgpu::Buffer,
}

/// Per vertex, the shell's direction: one unit of offset along it moves each face meeting at
/// the vertex's position by one unit along that face's normal. With `a` the mean of the unit
/// normals of every vertex at that position, it is `a / |a|²`: `n` on a smooth mesh, and on a
/// box's corner the corner's diagonal, so the faces pushed out still meet (no cracks along
/// edges where the vertices are split).
fn shell_directions(frames: &TangentFrames) -> Vec<DVec3> {
    let key = |p: DVec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    let mut sums: HashMap<[u64; 3], (DVec3, Vec<DVec3>)> = HashMap::new();
    for (p, n) in frames.positions.iter().zip(&frames.normals) {
        let entry = sums.entry(key(*p)).or_default();
        // Each distinct normal once: a vertex split by UVs alone must not weigh twice.
        if !entry.1.iter().any(|m| (*m - *n).length_squared() < 1e-18) {
            entry.1.push(*n);
            entry.0 += *n;
        }
    }
    frames
        .positions
        .iter()
        .zip(&frames.normals)
        .map(|(p, n)| {
            let (sum, normals) = &sums[&key(*p)];
            let a = *sum / normals.len() as f64;
            // Opposite normals (a sheet's two sides) cancel: push along the vertex's own.
            if a.length_squared() < 1e-6 {
                *n
            } else {
                a / a.length_squared()
            }
        })
        .collect()
}

impl GpuMesh {
    /// Uploads `frames` to the device of `ctx`, its shell pushed out by `h_top` height units;
    /// `wrap` is the band of texture space whose u wraps around the mesh, (period, v_max)
    /// (`groovers_core::scene::Mesh::uv_wrap`).
    pub fn upload(
        ctx: &GpuContext,
        frames: &TangentFrames,
        h_top: f64,
        wrap: Option<(f64, f64)>,
    ) -> Result<Self, GpuError> {
        if frames.indices.is_empty() {
            return Err(GpuError::Wgpu("the mesh has no triangles".into()));
        }
        let push = shell_directions(frames);
        let mut data = Vec::with_capacity(frames.positions.len() * VERTEX_FLOATS);
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for (i, (&p, &push)) in frames.positions.iter().zip(&push).enumerate() {
            let scale = frames.height_scale[i];
            let shell = p + push * (scale * h_top);
            lo = lo.min(shell).min(p);
            hi = hi.max(shell).max(p);
            let [lu, lv] = frames.uv_lengths[i];
            let v3 = |v: DVec3| v.as_vec3().to_array();
            data.extend(v3(p));
            data.extend(v3(frames.normals[i]));
            data.extend(frames.tangents[i].map(|x| x as f32));
            data.extend(frames.uvs[i].as_vec2().to_array());
            data.extend(Vec3::new(lu as f32, lv as f32, scale as f32).to_array());
            data.extend(v3(push));
        }
        let indices: Vec<u32> = frames.indices.iter().flatten().copied().collect();
        let (period, v_max) = wrap.unwrap_or((0.0, 0.0));
        let buffer = |label, usage, bytes: &[u8]| {
            ctx.device()
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytes,
                    usage,
                })
        };
        let corners = [0, 1, 2, 3, 4, 5, 6, 7].map(|k| {
            DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            )
        });
        ctx.checked(|| {
            Ok(Self {
                vertices: buffer(
                    "groovers mesh vertices",
                    wgpu::BufferUsages::VERTEX,
                    bytemuck::cast_slice(&data),
                ),
                indices: buffer(
                    "groovers mesh indices",
                    wgpu::BufferUsages::INDEX,
                    bytemuck::cast_slice(&indices),
                ),
                index_count: indices.len() as u32,
                corners,
                wrap: buffer(
                    "groovers mesh wrap",
                    wgpu::BufferUsages::UNIFORM,
                    bytemuck::cast_slice(&[period as f32, v_max as f32, 0.0, 0.0]),
                ),
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use groovers_core::mesh::{builtin_triangles, tangent_frames};
    use groovers_core::scene::Mesh;

    fn directions(mesh: Mesh) -> (TangentFrames, Vec<DVec3>) {
        let frames = tangent_frames(&builtin_triangles(&mesh).expect("a built-in"));
        let push = shell_directions(&frames);
        (frames, push)
    }

    /// On a box every vertex is a corner: each moves along the corner's diagonal, so each face
    /// moves out by exactly one unit along its own normal and the faces still meet.
    #[test]
    fn a_box_pushes_its_corners_along_their_diagonals() {
        let (frames, push) = directions(Mesh::Box {
            size: DVec3::new(1.0, 2.0, 3.0),
        });
        for ((p, n), d) in frames.positions.iter().zip(&frames.normals).zip(&push) {
            assert!((*d - p.signum()).length() < 1e-12, "{p}: {d}");
            assert!(
                (d.dot(*n) - 1.0).abs() < 1e-12,
                "the face moves one unit out"
            );
        }
    }

    /// On a smooth mesh the shell moves along the normal (the sphere's seam and poles, whose
    /// vertices are split by UVs alone, included).
    #[test]
    fn a_sphere_pushes_along_its_normals() {
        let (frames, push) = directions(Mesh::Sphere {
            radius: 0.5,
            segments: [16, 8],
        });
        for (n, d) in frames.normals.iter().zip(&push) {
            assert!((*d - *n).length() < 1e-9, "{n}: {d}");
        }
    }
}
