//! Camera rays exactly as docs/scene-format.md defines them, and the matrix that rasterises the proxy.

use crate::scene::{Camera, Projection};
use glam::{DMat4, DVec3, DVec4};

/// The orthonormal frame of a camera: forward f, right, and the corrected up'.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraFrame {
    /// Eye position (ray origin for perspective; image-plane centre for orthographic).
    pub eye: DVec3,
    /// normalise(target − eye).
    pub forward: DVec3,
    /// normalise(f × up).
    pub right: DVec3,
    /// right × f.
    pub up: DVec3,
}

impl CameraFrame {
    /// The frame of a validated camera.
    pub fn new(camera: &Camera) -> Self {
        let forward = (camera.target - camera.eye).normalize();
        let right = forward.cross(camera.up).normalize();
        Self {
            eye: camera.eye,
            forward,
            right,
            up: right.cross(forward),
        }
    }
}

/// A world-space ray with a unit direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where distances (the `depth` AOV) are measured from.
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
}

/// The ray through the centre of pixel (i, j) of a `width` × `height` image (row 0 at the top).
pub fn pixel_ray(camera: &Camera, width: u32, height: u32, i: u32, j: u32) -> Ray {
    let frame = CameraFrame::new(camera);
    let ndc_x = 2.0 * (i as f64 + 0.5) / width as f64 - 1.0;
    let ndc_y = 1.0 - 2.0 * (j as f64 + 0.5) / height as f64;
    let aspect = width as f64 / height as f64;
    match camera.projection {
        Projection::Perspective { fov_y_deg } => {
            let t = (fov_y_deg.to_radians() * 0.5).tan();
            let dir = frame.forward + frame.right * (ndc_x * aspect * t) + frame.up * (ndc_y * t);
            Ray {
                origin: frame.eye,
                dir: dir.normalize(),
            }
        }
        Projection::Orthographic { ortho_height } => {
            let half = ortho_height * 0.5;
            let origin =
                frame.eye + frame.right * (ndc_x * aspect * half) + frame.up * (ndc_y * half);
            Ray {
                origin,
                dir: frame.forward,
            }
        }
    }
}

/// World → clip matrix (wgpu conventions: depth in [0, 1]) whose rasterisation covers the same
/// pixels as [`pixel_ray`]: a point on a pixel's ray projects to that pixel's centre.
///
/// `near` and `far` bound the depth range; the proxy's depth is not used for visibility, so
/// they only need to enclose it.
pub fn view_projection(camera: &Camera, width: u32, height: u32, near: f64, far: f64) -> DMat4 {
    let frame = CameraFrame::new(camera);
    let view = DMat4::from_cols(
        DVec4::new(frame.right.x, frame.up.x, -frame.forward.x, 0.0),
        DVec4::new(frame.right.y, frame.up.y, -frame.forward.y, 0.0),
        DVec4::new(frame.right.z, frame.up.z, -frame.forward.z, 0.0),
        DVec4::new(
            -frame.right.dot(frame.eye),
            -frame.up.dot(frame.eye),
            frame.forward.dot(frame.eye),
            1.0,
        ),
    );
    let aspect = width as f64 / height as f64;
    // Right-handed view space looking down −z, depth mapped to [0, 1] as wgpu expects.
    let depth_scale = far / (near - far);
    let projection = match camera.projection {
        Projection::Perspective { fov_y_deg } => {
            let f = 1.0 / (fov_y_deg.to_radians() * 0.5).tan();
            DMat4::from_cols(
                DVec4::new(f / aspect, 0.0, 0.0, 0.0),
                DVec4::new(0.0, f, 0.0, 0.0),
                DVec4::new(0.0, 0.0, depth_scale, -1.0),
                DVec4::new(0.0, 0.0, near * depth_scale, 0.0),
            )
        }
        Projection::Orthographic { ortho_height } => {
            let half = ortho_height * 0.5;
            DMat4::from_cols(
                DVec4::new(1.0 / (half * aspect), 0.0, 0.0, 0.0),
                DVec4::new(0.0, 1.0 / half, 0.0, 0.0),
                DVec4::new(0.0, 0.0, 1.0 / (near - far), 0.0),
                DVec4::new(0.0, 0.0, near / (near - far), 1.0),
            )
        }
    };
    projection * view
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(projection: Projection) -> Camera {
        Camera {
            eye: DVec3::new(0.5, -0.6, 0.8),
            target: DVec3::new(0.5, 0.5, 0.0),
            up: DVec3::Z,
            projection,
        }
    }

    #[test]
    fn matrix_projects_rays_to_their_pixel_centres() {
        for projection in [
            Projection::Perspective { fov_y_deg: 40.0 },
            Projection::Orthographic { ortho_height: 1.3 },
        ] {
            let cam = camera(projection);
            let (w, h) = (64, 48);
            let m = view_projection(&cam, w, h, 0.01, 100.0);
            for (i, j) in [(0, 0), (63, 47), (10, 30)] {
                let ray = pixel_ray(&cam, w, h, i, j);
                let p = m * (ray.origin + ray.dir * 1.7).extend(1.0);
                let ndc = p.truncate() / p.w;
                let px = (ndc.x + 1.0) * 0.5 * w as f64;
                let py = (1.0 - ndc.y) * 0.5 * h as f64;
                assert!(
                    (px - (i as f64 + 0.5)).abs() < 1e-9 && (py - (j as f64 + 0.5)).abs() < 1e-9
                );
                assert!(ndc.z > 0.0 && ndc.z < 1.0);
            }
        }
    }
}
