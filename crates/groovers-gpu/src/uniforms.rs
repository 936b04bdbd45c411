//! The `Frame` uniform, byte for byte as `struct Frame` in `shaders/surface/common.wgsl` and
//! in the shared `src/wgsl/frame.wgsl` (keep them in sync; `tests/shaders.rs` checks the sizes against
//! naga's layouts).

use bytemuck::{Pod, Zeroable};
use glam::DVec2;
use glam::DVec3;
use groovers_core::camera::{CameraFrame, view_projection};
use groovers_core::scene::{Light, Projection, View};

/// Most lights one frame shades with: as many as a scene may have. The shared WGSL gets it
/// from here ([`crate::wgsl::limits`]).
pub const MAX_LIGHTS: usize = groovers_core::scene::MAX_LIGHTS;

/// One light as the shader sees it.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct LightUniform {
    /// x: 0 directional, 1 point.
    pub kind: [f32; 4],
    /// Directional: unit vector towards the light; point: its position.
    pub vector: [f32; 4],
    /// Colour × intensity, linear RGB.
    pub radiance: [f32; 4],
}

/// Per-frame constants: camera, lights, image size, proxy, flags.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct FrameUniform {
    /// World → clip, for rasterising the proxy.
    pub view_proj: [[f32; 4]; 4],
    /// Eye position.
    pub eye: [f32; 4],
    /// Unit view direction.
    pub forward: [f32; 4],
    /// Unit right vector.
    pub right: [f32; 4],
    /// Unit corrected up vector.
    pub up: [f32; 4],
    /// Ambient light, linear RGB.
    pub ambient: [f32; 4],
    /// Background, sRGB-encoded RGB and alpha (what the colour target receives on a miss).
    pub background: [f32; 4],
    /// width, height, tan(fov/2) or ortho_height/2, 0 perspective / 1 orthographic.
    pub view: [f32; 4],
    /// Plane size u, v, proxy height h_top, unused.
    pub proxy: [f32; 4],
    /// Light count, shadows on, AOV mask, samples per pixel side (`render.antialias`).
    pub flags: [u32; 4],
    /// The lights; the first `flags[0]` are used.
    pub lights: [LightUniform; MAX_LIGHTS],
}

/// AOV mask bits of `flags[2]`.
pub mod aov_bits {
    /// Write the position AOV.
    pub const POSITION: u32 = 1;
    /// Write the normal AOV.
    pub const NORMAL: u32 = 2;
    /// Write the depth AOV.
    pub const DEPTH: u32 = 4;
}

/// The standard sRGB transfer curve of a linear value in [0, 1].
pub fn srgb_encode(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

fn v4(v: DVec3, w: f64) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w as f32]
}

impl FrameUniform {
    /// The uniform for rendering `scene` at `width` × `height` over a plane of `size` whose
    /// proxy sits at `h_top`.
    pub fn new(
        scene: &View,
        size: DVec2,
        width: u32,
        height: u32,
        h_top: f64,
        aov_mask: u32,
    ) -> Self {
        let corners = [(0.0, 0.0), (size.x, 0.0), (0.0, size.y), (size.x, size.y)]
            .map(|(x, y)| DVec3::new(x, y, h_top));
        Self::enclosing(scene, &corners, size, width, height, h_top, aov_mask)
    }

    /// As [`FrameUniform::new`] for a proxy that `corners` enclose (a mesh's shell: the
    /// corners of its bounding box), over texture space of `size`.
    pub fn enclosing(
        scene: &View,
        corners: &[DVec3],
        size: DVec2,
        width: u32,
        height: u32,
        h_top: f64,
        aov_mask: u32,
    ) -> Self {
        let frame = CameraFrame::new(&scene.camera);
        // Depth range enclosing the proxy from this eye: the proxy's depth only decides coverage.
        let far = corners
            .iter()
            .map(|&c| (c - frame.eye).length())
            .fold(0.0, f64::max)
            * 2.0
            + 1.0;
        let near = far * 1e-6;
        let m = view_projection(&scene.camera, width, height, near, far);
        let (k, ortho) = match scene.camera.projection {
            Projection::Perspective { fov_y_deg } => ((fov_y_deg.to_radians() * 0.5).tan(), 0.0),
            Projection::Orthographic { ortho_height } => (ortho_height * 0.5, 1.0),
        };
        let mut lights = [LightUniform::zeroed(); MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(&scene.lights) {
            *slot = match light {
                Light::Directional {
                    to_light,
                    color,
                    intensity,
                } => LightUniform {
                    kind: [0.0; 4],
                    vector: v4(*to_light, 0.0),
                    radiance: v4(*color * *intensity, 0.0),
                },
                Light::Point {
                    position,
                    color,
                    intensity,
                } => LightUniform {
                    kind: [1.0, 0.0, 0.0, 0.0],
                    vector: v4(*position, 1.0),
                    radiance: v4(*color * *intensity, 0.0),
                },
            };
        }
        let bg = scene.background;
        Self {
            view_proj: m.as_mat4().to_cols_array_2d(),
            eye: v4(frame.eye, 1.0),
            forward: v4(frame.forward, 0.0),
            right: v4(frame.right, 0.0),
            up: v4(frame.up, 0.0),
            ambient: v4(scene.ambient, 0.0),
            background: [
                srgb_encode(bg[0]) as f32,
                srgb_encode(bg[1]) as f32,
                srgb_encode(bg[2]) as f32,
                bg[3] as f32,
            ],
            view: [width as f32, height as f32, k as f32, ortho],
            proxy: [size.x as f32, size.y as f32, h_top as f32, 0.0],
            flags: [
                scene.lights.len().min(MAX_LIGHTS) as u32,
                scene.render.shadows as u32,
                aov_mask,
                scene.render.antialias.samples_per_side(),
            ],
            lights,
        }
    }
}
