//! The scene model (scene file v1, docs/scene-format.md): validated, with every default applied.
//!
//! Values are only ever built by the `parse` module (from JSON, through [`crate::load`], which checks
//! the resource limits after the fields) so every `Scene` in the program has
//! passed validation: indices are in range, vectors are finite and non-zero where they must be,
//! profiles are simple polygons. Names (materials, profiles) keep the order the file lists them,
//! which is the order of the `material` AOV.

pub mod defaults;
mod json_text;
mod parse;
pub mod perturb;
mod to_json;

pub use parse::{
    MAX_DIMENSION, MAX_LIGHTS, MAX_SEGMENTS, MAX_SUPERSAMPLING, parse_antialias_value,
    parse_mesh_value, parse_view_json, parse_view_value,
};
pub(crate) use parse::{parse_fields_json, parse_fields_value, parse_surface_fields_value};
pub use to_json::{scene_to_json, surface_to_json, view_to_json};

use crate::geometry::svg::Subpath;
use glam::{DVec2, DVec3};
pub use perturb::{Factor, Perturb};
use std::f64::consts::PI;

/// The scene file version this crate reads and writes.
pub const SCENE_VERSION: u64 = 1;

/// A whole scene: what is seen (surface on a mesh), from where, under which lights.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The viewpoint.
    pub camera: Camera,
    /// Light sources, in file order.
    pub lights: Vec<Light>,
    /// Linear RGB ambient light, multiplied by each hit's diffuse colour.
    pub ambient: DVec3,
    /// Linear RGBA colour where rays miss the mesh.
    pub background: [f64; 4],
    /// The mesh the surface is applied to.
    pub mesh: Mesh,
    /// The path features and materials in texture space.
    pub surface: Surface,
    /// Default output settings.
    pub render: RenderSettings,
    /// How each of `surface.paths` was written (same order): as `points`, or as SVG path data
    /// that its points are the flattening of. Only [`scene_to_json`] needs it, to write the
    /// `d` and `tolerance` back.
    pub path_sources: Vec<PathSource>,
}

/// What a frame is rendered with besides the surface: the parts of a scene that may change
/// from frame to frame without re-baking.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// The viewpoint.
    pub camera: Camera,
    /// Light sources, in file order.
    pub lights: Vec<Light>,
    /// Linear RGB ambient light.
    pub ambient: DVec3,
    /// Linear RGBA background.
    pub background: [f64; 4],
    /// Output settings.
    pub render: RenderSettings,
}

impl Scene {
    /// The scene's view (camera, lights, ambient, background, render settings).
    pub fn view(&self) -> View {
        View {
            camera: self.camera.clone(),
            lights: self.lights.clone(),
            ambient: self.ambient,
            background: self.background,
            render: self.render,
        }
    }
}

/// The camera (docs/scene-format.md, "Camera").
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// World position of the eye (for orthographic cameras, the centre of the image plane).
    pub eye: DVec3,
    /// A world point the camera looks at.
    pub target: DVec3,
    /// World up hint; not parallel to `target - eye`.
    pub up: DVec3,
    /// How rays leave the eye.
    pub projection: Projection,
}

/// Camera projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Rays from the eye; `fov_y_deg` is the vertical field of view in degrees, in (0, 180).
    Perspective {
        /// Vertical field of view, degrees.
        fov_y_deg: f64,
    },
    /// Parallel rays along the view direction; `ortho_height` world units are visible vertically.
    Orthographic {
        /// World units visible vertically.
        ortho_height: f64,
    },
}

/// A light source. Colours are linear RGB.
#[derive(Debug, Clone, PartialEq)]
pub enum Light {
    /// Light from infinitely far away.
    Directional {
        /// Unit vector from the surface towards the light.
        to_light: DVec3,
        /// Linear RGB colour.
        color: DVec3,
        /// Scale of `color`.
        intensity: f64,
    },
    /// Light from a point, falling off with 1/d².
    Point {
        /// World position.
        position: DVec3,
        /// Linear RGB colour.
        color: DVec3,
        /// Scale of `color` at distance 1.
        intensity: f64,
    },
}

/// The mesh that carries the surface (docs/scene-format.md "Mesh"; docs/semantics.md "Meshes").
///
/// Every mesh maps texture space (u, v) onto its surface; the features live in the
/// texture-space rectangle [0, e.x] × [0, e.y] of [`Mesh::uv_extent`]. The built-ins' UV layouts
/// are in world units (`crate::mesh`), so that features keep their proportions where the
/// parametrisation is uniform.
#[derive(Debug, Clone, PartialEq)]
pub enum Mesh {
    /// The plane z = 0 over x ∈ [0, sx], y ∈ [0, sy], with u = x, v = y.
    Plane {
        /// Extent [sx, sy], both > 0.
        size: DVec2,
    },
    /// An axis-aligned box centred at the origin; its six faces are laid out side by side in
    /// texture space ([`crate::mesh`]).
    Box {
        /// Edge lengths [x, y, z], all > 0.
        size: DVec3,
    },
    /// A UV sphere centred at the origin with its poles on the z axis.
    Sphere {
        /// Radius, > 0.
        radius: f64,
        /// Quads around the axis (≥ 3) and from pole to pole (≥ 2).
        segments: [u32; 2],
    },
    /// A capped cylinder centred at the origin with its axis along z.
    Cylinder {
        /// Radius, > 0.
        radius: f64,
        /// Height along z, > 0.
        height: f64,
        /// Quads around the axis (≥ 3) and along it (≥ 1).
        segments: [u32; 2],
    },
    /// Triangles loaded from a file (OBJ, glTF/GLB, PLY) by the Python package (trimesh); the
    /// core never opens it. Texture space is the file's UVs scaled by `uv_scale`.
    File {
        /// The file, as written in the scene (relative paths are the caller's to resolve).
        path: String,
        /// Texture units per UV unit, [su, sv], both > 0: UVs in [0, 1]² cover [0, su] × [0, sv].
        uv_scale: DVec2,
    },
}

impl Mesh {
    /// The size of the texture-space rectangle the surface covers.
    pub fn uv_extent(&self) -> DVec2 {
        // The built-ins' layouts are crate::mesh's (its module docs draw them).
        match *self {
            Mesh::Plane { size } => size,
            Mesh::File { uv_scale, .. } => uv_scale,
            Mesh::Box { size } => DVec2::new(4.0 * size.x + 2.0 * size.y, size.y.max(size.z)),
            Mesh::Sphere { radius, .. } => DVec2::new(2.0 * PI * radius, PI * radius),
            Mesh::Cylinder { radius, height, .. } => {
                DVec2::new(2.0 * PI * radius + 4.0 * radius, height.max(2.0 * radius))
            }
        }
    }

    /// The band of texture space whose u wraps around the mesh, as (period, v_max): u ∈
    /// [0, period) over v ∈ [0, v_max], where u = period is u = 0 again (the sides of a box and
    /// a cylinder, the whole sphere). `None` for the plane and file meshes, whose UVs may wrap
    /// in any way.
    pub fn uv_wrap(&self) -> Option<(f64, f64)> {
        match *self {
            Mesh::Plane { .. } | Mesh::File { .. } => None,
            Mesh::Box { size } => Some((2.0 * (size.x + size.y), size.z)),
            Mesh::Sphere { radius, .. } => Some((2.0 * PI * radius, PI * radius)),
            Mesh::Cylinder { radius, height, .. } => Some((2.0 * PI * radius, height)),
        }
    }

    /// The length scale of the surface: ε of docs/semantics.md is 1e-6 times this.
    pub fn scale(&self) -> f64 {
        let e = self.uv_extent();
        e.x.max(e.y)
    }
}

/// Blinn-Phong material, linear RGB.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Diffuse reflectance.
    pub diffuse: DVec3,
    /// Specular reflectance.
    pub specular: DVec3,
    /// Blinn-Phong exponent, ≥ 0 (0^0 = 1).
    pub shininess: f64,
}

/// A cross-section (docs/semantics.md "Profile"): x is the offset to the left of the path, y the height.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// The polyline; first and last on y = 0, x_first < x_last, not self-crossing.
    pub points: Vec<DVec2>,
    /// Per edge (points − 1 entries): material index, or `None` for the path's material.
    pub facet_materials: Vec<Option<usize>>,
}

/// How a free path end looks (docs/semantics.md "Free end").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cap {
    /// The profile revolved about the endpoint.
    Round,
    /// The feature stops in a plane wall at the endpoint.
    Butt,
}

/// One path feature: a polyline swept with a profile.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFeature {
    /// Polyline vertices in texture space, consecutive duplicates (and a closed path's repeated
    /// first point) already dropped; at least 2 (3 when closed). For a path given as `d`, the
    /// flattened curve.
    pub points: Vec<DVec2>,
    /// Index into [`Surface::profiles`].
    pub profile: usize,
    /// Index into [`Surface::materials`].
    pub material: usize,
    /// Whether the last point joins back to the first.
    pub closed: bool,
    /// Shape of free ends.
    pub cap: Cap,
    /// How the profile is scaled along the path ([`Perturb::NONE`]: not at all).
    pub perturb: Perturb,
}

/// How a path was given in the scene file ([`Scene::path_sources`]).
#[derive(Debug, Clone, PartialEq)]
pub enum PathSource {
    /// As a polyline (`"points"`).
    Points,
    /// As SVG path data (`"d"`), flattened within `tolerance`.
    Svg {
        /// The path data, as written.
        d: String,
        /// The tolerance it was flattened with (the default filled in).
        tolerance: f64,
    },
    /// As segments (`"curve"`), flattened within `tolerance`.
    Curve {
        /// The segments as drawing commands, each command's offset its index in `segments`.
        subpath: Subpath,
        /// The tolerance it was flattened with (the default filled in).
        tolerance: f64,
    },
}

/// Grid resolution request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GridSpec {
    /// Cells about the mean feature width (paper §3.1).
    Auto,
    /// Exactly `nx` × `ny` cells.
    Fixed {
        /// Cells along u.
        nx: u32,
        /// Cells along v.
        ny: u32,
    },
}

/// The features and materials of a surface, in texture space.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// Index into `materials` of the base surface.
    pub base_material: usize,
    /// Named materials, in file order.
    pub materials: Vec<(String, Material)>,
    /// Named profiles, in file order.
    pub profiles: Vec<(String, Profile)>,
    /// The features, in file order (segment numbering follows it).
    pub paths: Vec<PathFeature>,
    /// Grid resolution.
    pub grid: GridSpec,
}

/// Antialiasing mode (`render.antialias`, docs/scene-format.md): how many rays a pixel's colour
/// is the mean of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Antialias {
    /// One ray through each pixel centre (`"none"`).
    None,
    /// n × n stratified samples a pixel (the number n, 1 to [`MAX_SUPERSAMPLING`]), box-filtered:
    /// the brute-force reference of docs/semantics.md "Antialiasing".
    Supersample(u32),
    /// Adaptive (`"auto"`, paper §4.6; docs/semantics.md "Antialiasing"): point sampling where
    /// the pixel's texture-space footprint sees only bare base, stratified samples in the
    /// footprint elsewhere, more of them where those disagree.
    Auto,
}

impl Antialias {
    /// Samples per pixel side of the brute-force modes: 1 for point sampling and for `Auto`
    /// (whose first pass is point-sampled; the GPU renderer adds its samples).
    pub fn samples_per_side(self) -> u32 {
        match self {
            Antialias::None | Antialias::Auto => 1,
            Antialias::Supersample(n) => n,
        }
    }
}

/// Default output settings of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderSettings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Whether shadow rays are traced.
    pub shadows: bool,
    /// Antialiasing mode.
    pub antialias: Antialias,
}
