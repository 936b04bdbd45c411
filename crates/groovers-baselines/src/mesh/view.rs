//! Where the mesh's passes look from: the camera's projection with its depth range fitted to
//! the mesh, and each directional light's orthographic shadow-map projection.

use bytemuck::{Pod, Zeroable};
use glam::{DMat4, DVec2, DVec3, DVec4};
use groovers_core::camera::{CameraFrame, view_projection};
use groovers_core::scene::{Light, Projection, View};
use groovers_gpu::uniforms::MAX_LIGHTS;

/// Texels per side of each directional light's shadow map.
pub const SHADOW_MAP_SIDE: u32 = 2048;
/// Bytes of one shadow-map layer (Depth32Float).
pub const SHADOW_MAP_LAYER_BYTES: usize = SHADOW_MAP_SIDE as usize * SHADOW_MAP_SIDE as usize * 4;

/// The mesh baseline's shadow maps and base material, byte for byte as `struct Mesh` in
/// `mesh.wgsl` (`tests/shaders.rs` checks the size against naga's layout).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct MeshUniform {
    /// World → light clip space of each shadow-map layer (an orthographic projection along the
    /// light's direction; depth 0 nearest the light).
    pub light_view_proj: [[[f32; 4]; 4]; MAX_LIGHTS],
    /// Per light: x = its shadow-map layer, −1 for none (point lights, or shadows off).
    pub layer_of: [[i32; 4]; MAX_LIGHTS],
    /// Per layer: x: depth bias per unit of tan θ, y: constant depth bias (both in the
    /// layer's depth units), z, w: unused.
    pub bias: [[f32; 4]; MAX_LIGHTS],
    /// x: the base material index (the rectangle's sides), y, z, w: unused.
    pub base: [u32; 4],
}

/// The corners of the box [0, sx] × [0, sy] × [z0, z1].
pub(crate) fn box_corners(size: DVec2, z: (f64, f64)) -> [DVec3; 8] {
    let mut c = [DVec3::ZERO; 8];
    for (k, corner) in c.iter_mut().enumerate() {
        *corner = DVec3::new(
            if k & 1 == 0 { 0.0 } else { size.x },
            if k & 2 == 0 { 0.0 } else { size.y },
            if k & 4 == 0 { z.0 } else { z.1 },
        );
    }
    c
}

/// The camera's world → clip matrix with its depth range fitted to the mesh (the groovers
/// proxy's range is far too loose for a depth buffer): from the nearest corner of its bounding
/// box (everything seen lies beyond the proxy, inside the box) to the farthest of the box and
/// the base ring (`ring`, the ring's outer corners).
pub(crate) fn mesh_view_proj(
    view: &View,
    width: u32,
    height: u32,
    corners: &[DVec3; 8],
    ring: &[DVec3; 4],
) -> DMat4 {
    let frame = CameraFrame::new(&view.camera);
    let depth = |c: &DVec3| (*c - frame.eye).dot(frame.forward);
    let lo = corners.iter().map(depth).fold(f64::INFINITY, f64::min);
    let hi = corners
        .iter()
        .chain(ring)
        .map(depth)
        .fold(f64::NEG_INFINITY, f64::max);
    let pad = 1e-3 * (hi - lo).max(1e-6);
    let (near, far) = match view.camera.projection {
        Projection::Perspective { .. } => {
            let far = (hi + pad).max(1e-3);
            ((lo - pad).max(far * 1e-5), far)
        }
        Projection::Orthographic { .. } => {
            let far = (hi + pad).max(pad);
            ((lo - pad).max(0.0), far)
        }
    };
    view_projection(&view.camera, width, height, near, far)
}

/// An orthographic projection along −`to_light` enclosing `corners`, depth 0 nearest the
/// light, and one texel's world size and the depth range (world units).
fn light_view_proj(to_light: DVec3, corners: &[DVec3; 8]) -> (DMat4, f64, f64) {
    let f = -to_light.normalize();
    let hint = if f.z.abs() < 0.99 { DVec3::Z } else { DVec3::Y };
    let right = f.cross(hint).normalize();
    let up = right.cross(f);
    let range = |axis: DVec3| {
        corners
            .iter()
            .map(|c| c.dot(axis))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            })
    };
    let pad = |(lo, hi): (f64, f64)| {
        let p = 1e-3 * (hi - lo) + 1e-6;
        (lo - p, hi + p)
    };
    let (x0, x1) = pad(range(right));
    let (y0, y1) = pad(range(up));
    let (z0, z1) = pad(range(f));
    let row = |axis: DVec3, scale: f64, offset: f64| {
        DVec4::new(axis.x * scale, axis.y * scale, axis.z * scale, offset)
    };
    let m = DMat4::from_cols(
        row(right, 2.0 / (x1 - x0), -2.0 * x0 / (x1 - x0) - 1.0),
        row(up, 2.0 / (y1 - y0), -2.0 * y0 / (y1 - y0) - 1.0),
        row(f, 1.0 / (z1 - z0), -z0 / (z1 - z0)),
        DVec4::W,
    )
    .transpose();
    let texel = (x1 - x0).max(y1 - y0) / SHADOW_MAP_SIDE as f64;
    (m, texel, z1 - z0)
}

/// The shadow uniform of `view` over `corners`, and how many layers it uses.
pub(crate) fn shadow_uniform(view: &View, corners: &[DVec3; 8]) -> (MeshUniform, u32) {
    let mut u = MeshUniform::zeroed();
    for l in u.layer_of.iter_mut() {
        l[0] = -1;
    }
    let mut layers = 0u32;
    if !view.render.shadows {
        return (u, 0);
    }
    for (i, light) in view.lights.iter().take(MAX_LIGHTS).enumerate() {
        if let Light::Directional { to_light, .. } = light {
            let (m, texel, depth_range) = light_view_proj(*to_light, corners);
            let k = layers as usize;
            u.light_view_proj[k] = m.as_mat4().to_cols_array_2d();
            // One texel of slope bias per unit of tan θ, and one texel constant (depth units).
            let texel_depth = (texel / depth_range) as f32;
            u.bias[k] = [texel_depth, texel_depth, 0.0, 0.0];
            u.layer_of[i][0] = layers as i32;
            layers += 1;
        }
    }
    (u, layers)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn light_projection_maps_the_box_into_clip_space() {
        let corners = box_corners(DVec2::new(1.0, 2.0), (-0.1, 0.05));
        for to_light in [
            DVec3::Z,
            DVec3::new(0.3, -0.4, 0.85),
            DVec3::new(1.0, 0.0, 0.1),
        ] {
            let (m, texel, range) = light_view_proj(to_light, &corners);
            assert!(texel > 0.0 && range > 0.0);
            for c in corners {
                let p = m * c.extend(1.0);
                assert!(p.x.abs() < 1.0 && p.y.abs() < 1.0, "{p}");
                assert!(p.z > 0.0 && p.z < 1.0, "{p}");
            }
            // Nearer the light means a smaller depth.
            let a = m * DVec4::new(0.5, 0.5, 0.0, 1.0);
            let b = m * (DVec3::new(0.5, 0.5, 0.0) + to_light.normalize() * 0.01).extend(1.0);
            assert!(b.z < a.z);
        }
    }
}
