//! The defaults of scene file v1 (docs/scene-format.md), written once: the parser fills them
//! in, and the Python builders read them from here (`groovers._native.defaults()`), so the two
//! languages cannot disagree.

use super::{Antialias, RenderSettings};

/// `camera.up` when omitted.
pub const CAMERA_UP: [f64; 3] = [0.0, 0.0, 1.0];

/// The projection a Python `Camera` gets when none is named (the file requires the key).
pub const CAMERA_PROJECTION: &str = "perspective";

/// The field of view a Python `Camera` gets when none is given (the file requires it for
/// perspective cameras).
pub const CAMERA_FOV_Y_DEG: f64 = 40.0;

/// A light's `color` when omitted (linear RGB).
pub const LIGHT_COLOR: [f64; 3] = [1.0, 1.0, 1.0];

/// A light's `intensity` when omitted.
pub const LIGHT_INTENSITY: f64 = 1.0;

/// A material's `specular` when omitted.
pub const MATERIAL_SPECULAR: [f64; 3] = [0.0, 0.0, 0.0];

/// A material's `shininess` when omitted.
pub const MATERIAL_SHININESS: f64 = 1.0;

/// The scene's `ambient` when omitted.
pub const AMBIENT: [f64; 3] = [0.0, 0.0, 0.0];

/// The scene's `background` when omitted (opaque black).
pub const BACKGROUND: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

/// A plane mesh's `size` when omitted.
pub const PLANE_SIZE: [f64; 2] = [1.0, 1.0];

/// A box mesh's `size` when omitted (the unit cube).
pub const BOX_SIZE: [f64; 3] = [1.0, 1.0, 1.0];

/// A sphere's or cylinder's `radius` when omitted.
pub const RADIUS: f64 = 0.5;

/// A sphere's `segments` when omitted: [around the axis, pole to pole]; fine enough that the
/// facets' interpolated normals stay within 0.2° of the sphere's.
pub const SPHERE_SEGMENTS: [u32; 2] = [64, 32];

/// A cylinder's `height` when omitted.
pub const CYLINDER_HEIGHT: f64 = 1.0;

/// A cylinder's `segments` when omitted: [around the axis, along it] (the side is straight
/// along z, so one row suffices).
pub const CYLINDER_SEGMENTS: [u32; 2] = [64, 1];

/// A file mesh's `uv_scale` when omitted: UV units are texture units.
pub const FILE_UV_SCALE: [f64; 2] = [1.0, 1.0];

/// A path's `closed` when omitted.
pub const PATH_CLOSED: bool = false;

/// A path's `cap` when omitted.
pub const PATH_CAP: &str = "round";

/// A surface's `grid` when omitted.
pub const SURFACE_GRID: &str = "auto";

/// The `render` settings when omitted (and each of their fields).
pub const RENDER: RenderSettings = RenderSettings {
    width: 640,
    height: 480,
    shadows: true,
    antialias: Antialias::None,
};

/// The name of `Antialias::None` in the file.
pub const ANTIALIAS: &str = "none";

/// The name of `Antialias::Auto` in the file.
pub const ANTIALIAS_AUTO: &str = "auto";
