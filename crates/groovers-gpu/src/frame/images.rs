//! What a frame is asked for and what it returns.

/// Which AOVs (docs/semantics.md "AOVs") to read back.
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
    pub view: &'a groovers_core::scene::View,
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
