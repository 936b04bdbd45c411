//! Scene file v1 → [`Scene`], validating every field (docs/scene-format.md).
//!
//! Parsing walks the `serde_json::Value` tree by hand instead of deriving `Deserialize`, so each
//! error names its exact field path (`surface.paths[3].points[0]`) and says what is wrong in
//! words a user can act on. Unknown keys are errors everywhere.

use super::json_text::{NON_FINITE_MARKER, quote_non_finite_tokens};
use super::*;
use crate::error::{SceneError, SceneResult};
use crate::geometry::curves::{FlattenError, Flattening, flatten_subpath};
use crate::geometry::polyline::{segments_cross, strictly_collinear_reversal};
use crate::geometry::svg::{Subpath, parse_subpath};
use serde_json::{Map, Value};
use std::rc::Rc;

mod curve;

/// Largest image side and grid side accepted (lavapipe's texture limit).
pub const MAX_DIMENSION: u64 = 16384;

/// Largest world coordinate (camera and light positions) and plane size accepted: far inside
/// f32's range, so that the GPU's products of coordinates stay finite.
pub const MAX_COORDINATE: f64 = 1e18;

/// Smallest plane size accepted (ε = 1e-6 of it stays a normal f32).
pub const MIN_SIZE: f64 = 1e-18;

/// Most segments a built-in mesh may have along either direction (a 4096 × 4096 sphere is
/// 33 M triangles, already far more than a render of features needs).
pub const MAX_SEGMENTS: u64 = 4096;

/// Most lights a scene may have (the shader's fixed light array).
pub const MAX_LIGHTS: usize = 8;

/// Most samples per pixel side of `render.antialias` = n (n × n a pixel): the reference's 16 of
/// docs/semantics.md "Antialiasing".
pub const MAX_SUPERSAMPLING: u64 = 16;

/// Parses a scene file's text and validates its fields (not its resource limits: see
/// [`crate::load`]).
pub(crate) fn parse_fields_json(text: &str) -> SceneResult<Scene> {
    let value: Value = serde_json::from_str(&quote_non_finite_tokens(text))
        .map_err(|e| SceneError::new("", format!("not valid JSON: {e}")))?;
    parse_fields_value(&value)
}

/// Validates the fields of an already parsed scene document (not its resource limits: see
/// [`crate::load`]).
pub(crate) fn parse_fields_value(value: &Value) -> SceneResult<Scene> {
    let root = Node::root(value);
    let top = root.object(&[
        "groovers_scene",
        "camera",
        "lights",
        "ambient",
        "background",
        "mesh",
        "surface",
        "render",
    ])?;
    check_version(&top)?;
    let mesh = parse_mesh(&top.required("mesh")?)?;
    let (surface, path_sources) = parse_surface(&top.required("surface")?, mesh.scale())?;
    let view = parse_view(&top)?;
    Ok(Scene {
        path_sources,
        camera: view.camera,
        lights: view.lights,
        ambient: view.ambient,
        background: view.background,
        mesh,
        surface,
        render: view.render,
    })
}

/// Parses and validates a view document: a scene file without its `mesh` and `surface`
/// (what changes between frames of one baked surface).
pub fn parse_view_json(text: &str) -> SceneResult<View> {
    let value: Value = serde_json::from_str(&quote_non_finite_tokens(text))
        .map_err(|e| SceneError::new("", format!("not valid JSON: {e}")))?;
    parse_view_value(&value)
}

/// Validates an already parsed view document (as [`parse_view_json`]): the camera, lights,
/// ambient, background and render settings of a scene, with the same field paths.
pub fn parse_view_value(value: &Value) -> SceneResult<View> {
    let root = Node::root(value);
    let top = root.object(&[
        "groovers_scene",
        "camera",
        "lights",
        "ambient",
        "background",
        "render",
    ])?;
    check_version(&top)?;
    parse_view(&top)
}

/// Validates a scene's `mesh` value on its own; errors name `mesh.…` as in a whole scene.
pub fn parse_mesh_value(value: &Value) -> SceneResult<Mesh> {
    let root = Node::root(value);
    parse_mesh(&Node {
        value: root.value,
        path: FieldPath::named("mesh"),
    })
}

/// Validates the fields of a document holding a scene's `mesh` and `surface` only (not the
/// resource limits: see [`crate::load`]). Field paths are those of the whole scene file
/// (`surface.paths[3].points[0]`), so a surface validated alone reports what a scene would.
pub(crate) fn parse_surface_fields_value(
    value: &Value,
) -> SceneResult<(Mesh, Surface, Vec<PathSource>)> {
    let root = Node::root(value);
    let top = root.object(&["mesh", "surface"])?;
    let mesh = parse_mesh(&top.required("mesh")?)?;
    let (surface, sources) = parse_surface(&top.required("surface")?, mesh.scale())?;
    Ok((mesh, surface, sources))
}

fn check_version(top: &Obj) -> SceneResult<()> {
    let version = top.required("groovers_scene")?;
    if version.value.as_u64() != Some(SCENE_VERSION) {
        return Err(version.error(format!(
            "unsupported scene version {}; this groovers reads version {SCENE_VERSION}",
            version.value
        )));
    }
    Ok(())
}

fn parse_view(top: &Obj) -> SceneResult<View> {
    Ok(View {
        camera: parse_camera(&top.required("camera")?)?,
        lights: match top.optional("lights") {
            Some(n) => {
                let items = n.array()?;
                if items.len() > MAX_LIGHTS {
                    return Err(n.error(format!(
                        "at most {MAX_LIGHTS} lights are supported, got {}",
                        items.len()
                    )));
                }
                items.iter().map(parse_light).collect::<SceneResult<_>>()?
            }
            None => Vec::new(),
        },
        ambient: top
            .optional("ambient")
            .map_or(Ok(DVec3::from(defaults::AMBIENT)), |n| n.color3())?,
        background: match top.optional("background") {
            Some(n) => n.color4()?,
            None => defaults::BACKGROUND,
        },
        render: match top.optional("render") {
            Some(n) => parse_render(&n)?,
            None => defaults::RENDER,
        },
    })
}

fn parse_camera(node: &Node) -> SceneResult<Camera> {
    let obj = node.object(&[
        "eye",
        "target",
        "up",
        "projection",
        "fov_y_deg",
        "ortho_height",
    ])?;
    let eye = obj.required("eye")?.position()?;
    let target_node = obj.required("target")?;
    let target = target_node.position()?;
    let forward = target - eye;
    if forward.length() == 0.0 {
        return Err(target_node.error("must differ from camera.eye (the view direction is zero)"));
    }
    let up = match obj.optional("up") {
        Some(n) => {
            let up = n.nonzero_vec3()?;
            if forward.normalize().cross(up.normalize()).length() < 1e-9 {
                return Err(n.error("is parallel to the view direction (target - eye)"));
            }
            up
        }
        None => {
            let up = DVec3::from(defaults::CAMERA_UP);
            if forward.normalize().cross(up).length() < 1e-9 {
                return Err(obj.path_error(
                    "up",
                    "the default up [0, 0, 1] is parallel to the view direction; give camera.up",
                ));
            }
            up
        }
    };
    let projection_node = obj.required("projection")?;
    let projection = match projection_node.string()? {
        "perspective" => {
            obj.forbid("ortho_height", "only applies to \"orthographic\" cameras")?;
            let n = obj.required("fov_y_deg")?;
            let fov_y_deg = n.number()?;
            if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
                return Err(n.error(format!("must be in (0, 180) degrees, got {fov_y_deg}")));
            }
            Projection::Perspective { fov_y_deg }
        }
        "orthographic" => {
            obj.forbid("fov_y_deg", "only applies to \"perspective\" cameras")?;
            Projection::Orthographic {
                ortho_height: obj.required("ortho_height")?.positive()?,
            }
        }
        other => {
            return Err(projection_node.error(format!(
                "unknown projection {other:?}; expected \"perspective\" or \"orthographic\""
            )));
        }
    };
    Ok(Camera {
        eye,
        target,
        up: up.normalize(),
        projection,
    })
}

fn parse_light(node: &Node) -> SceneResult<Light> {
    let kind_obj = node.object_any()?;
    let kind_node = kind_obj.required("type")?;
    match kind_node.string()? {
        "directional" => {
            let obj = node.object(&["type", "to_light", "color", "intensity"])?;
            Ok(Light::Directional {
                to_light: obj.required("to_light")?.nonzero_vec3()?.normalize(),
                color: obj
                    .optional("color")
                    .map_or(Ok(DVec3::from(defaults::LIGHT_COLOR)), |n| n.color3())?,
                intensity: obj
                    .optional("intensity")
                    .map_or(Ok(defaults::LIGHT_INTENSITY), |n| n.non_negative())?,
            })
        }
        "point" => {
            let obj = node.object(&["type", "position", "color", "intensity"])?;
            Ok(Light::Point {
                position: obj.required("position")?.position()?,
                color: obj
                    .optional("color")
                    .map_or(Ok(DVec3::from(defaults::LIGHT_COLOR)), |n| n.color3())?,
                intensity: obj
                    .optional("intensity")
                    .map_or(Ok(defaults::LIGHT_INTENSITY), |n| n.non_negative())?,
            })
        }
        other => Err(kind_node.error(format!(
            "unknown light type {other:?}; expected \"directional\" or \"point\""
        ))),
    }
}

fn parse_mesh(node: &Node) -> SceneResult<Mesh> {
    let kind_obj = node.object_any()?;
    let kind_node = kind_obj.required("type")?;
    match kind_node.string()? {
        "plane" => {
            let obj = node.object(&["type", "size"])?;
            let size = match obj.optional("size") {
                Some(n) => size_vector(&n, n.vec2()?.to_array())?,
                None => defaults::PLANE_SIZE,
            };
            Ok(Mesh::Plane {
                size: DVec2::from(size),
            })
        }
        "box" => {
            let obj = node.object(&["type", "size"])?;
            let size = match obj.optional("size") {
                Some(n) => size_vector(&n, n.vec3()?.to_array())?,
                None => defaults::BOX_SIZE,
            };
            Ok(Mesh::Box {
                size: DVec3::from(size),
            })
        }
        "sphere" => {
            let obj = node.object(&["type", "radius", "segments"])?;
            Ok(Mesh::Sphere {
                radius: mesh_length(&obj, "radius", defaults::RADIUS)?,
                segments: mesh_segments(&obj, defaults::SPHERE_SEGMENTS, 2)?,
            })
        }
        "cylinder" => {
            let obj = node.object(&["type", "radius", "height", "segments"])?;
            Ok(Mesh::Cylinder {
                radius: mesh_length(&obj, "radius", defaults::RADIUS)?,
                height: mesh_length(&obj, "height", defaults::CYLINDER_HEIGHT)?,
                segments: mesh_segments(&obj, defaults::CYLINDER_SEGMENTS, 1)?,
            })
        }
        "file" => {
            let obj = node.object(&["type", "path", "uv_scale"])?;
            let path_node = obj.required("path")?;
            let path = path_node.string()?;
            if path.is_empty() {
                return Err(path_node.error("must name a file (OBJ, glTF, GLB or PLY), got \"\""));
            }
            let uv_scale = match obj.optional("uv_scale") {
                Some(n) => size_vector(&n, n.vec2()?.to_array())?,
                None => defaults::FILE_UV_SCALE,
            };
            Ok(Mesh::File {
                path: path.to_string(),
                uv_scale: DVec2::from(uv_scale),
            })
        }
        other => Err(kind_node.error(format!(
            "unknown mesh type {other:?}; expected \"plane\", \"box\", \"sphere\", \"cylinder\" or \"file\""
        ))),
    }
}

/// A mesh's size-like vector (a plane's or box's `size`, a file's `uv_scale`): every component
/// positive and within [`MIN_SIZE`, `MAX_COORDINATE`] (the GPU computes in f32, and ε = 1e-6
/// of the size must stay a normal f32).
fn size_vector<const N: usize>(n: &Node, v: [f64; N]) -> SceneResult<[f64; N]> {
    let list = v.map(|x| format!("{x}")).join(", ");
    if !v.iter().all(|&x| x > 0.0) {
        let all = if N == 2 {
            "both directions"
        } else {
            "every direction"
        };
        return Err(n.error(format!("must be positive in {all}, got [{list}]")));
    }
    if v.iter().any(|&x| !(MIN_SIZE..=MAX_COORDINATE).contains(&x)) {
        let list = v.map(|x| format!("{x:e}")).join(", ");
        let (all, got) = match N {
            1 => ("", list),
            2 => (" in both directions", format!("[{list}]")),
            _ => (" in every direction", format!("[{list}]")),
        };
        return Err(n.error(format!(
            "must lie between {MIN_SIZE:e} and {MAX_COORDINATE:e}{all} (the GPU computes in \
             f32), got {got}"
        )));
    }
    Ok(v)
}

/// A built-in's length (`radius`, `height`), `default` when absent; the bounds of
/// [`size_vector`].
fn mesh_length(obj: &Obj, key: &str, default: f64) -> SceneResult<f64> {
    match obj.optional(key) {
        Some(n) => {
            let x = n.positive()?;
            Ok(size_vector(&n, [x])?[0])
        }
        None => Ok(default),
    }
}

/// A built-in's `segments` [around, along], `default` when absent: at least 3 around the axis
/// (fewer encloses nothing) and `min_along` along it, at most [`MAX_SEGMENTS`] each.
fn mesh_segments(obj: &Obj, default: [u32; 2], min_along: u32) -> SceneResult<[u32; 2]> {
    let Some(n) = obj.optional("segments") else {
        return Ok(default);
    };
    let items = match n.value {
        Value::Array(_) => n.array()?,
        _ => return Err(n.wrong_type("[around, along]")),
    };
    if items.len() != 2 {
        return Err(n.error(format!(
            "expected [around, along], got an array of {} items",
            items.len()
        )));
    }
    let mut out = [0u32; 2];
    for (k, (item, min)) in items.iter().zip([3, min_along]).enumerate() {
        let s = item.positive_int(MAX_SEGMENTS)?;
        if s < min {
            let which = if k == 0 {
                "around the axis"
            } else {
                "along it"
            };
            return Err(item.error(format!("must be at least {min} ({which}), got {s}")));
        }
        out[k] = s;
    }
    Ok(out)
}

fn parse_surface(node: &Node, scale: f64) -> SceneResult<(Surface, Vec<PathSource>)> {
    let obj = node.object(&["base_material", "materials", "profiles", "paths", "grid"])?;
    let materials_node = obj.required("materials")?;
    let materials: Vec<(String, Material)> = materials_node
        .object_any()?
        .entries()
        .map(|(name, n)| Ok((name.to_string(), parse_material(&n)?)))
        .collect::<SceneResult<_>>()?;
    if materials.is_empty() {
        return Err(materials_node.error("must define at least one material"));
    }
    let material_index = |n: &Node| -> SceneResult<usize> {
        let name = n.string()?;
        materials
            .iter()
            .position(|(m, _)| m == name)
            .ok_or_else(|| {
                n.error(format!(
                    "unknown material {name:?}; defined: {}",
                    names(&materials)
                ))
            })
    };
    let base_material = material_index(&obj.required("base_material")?)?;
    let profiles: Vec<(String, Profile)> = match obj.optional("profiles") {
        Some(n) => n
            .object_any()?
            .entries()
            .map(|(name, p)| Ok((name.to_string(), parse_profile(&p, &material_index)?)))
            .collect::<SceneResult<_>>()?,
        None => Vec::new(),
    };
    let (paths, path_sources) = match obj.optional("paths") {
        Some(n) => n
            .array()?
            .iter()
            .map(|p| parse_path(p, &profiles, &material_index, base_material, scale))
            .collect::<SceneResult<Vec<_>>>()?
            .into_iter()
            .unzip(),
        None => (Vec::new(), Vec::new()),
    };
    let grid = match obj.optional("grid") {
        None => GridSpec::Auto,
        Some(n) => match n.value {
            Value::String(s) if s == "auto" => GridSpec::Auto,
            Value::Array(_) => {
                let items = n.array()?;
                if items.len() != 2 {
                    return Err(n.error(format!(
                        "expected \"auto\" or [nx, ny], got an array of {} items",
                        items.len()
                    )));
                }
                let nx = items[0].positive_int(MAX_DIMENSION)?;
                let ny = items[1].positive_int(MAX_DIMENSION)?;
                GridSpec::Fixed { nx, ny }
            }
            _ => {
                return Err(n.error(format!(
                    "expected \"auto\" or [nx, ny], got {}",
                    n.describe()
                )));
            }
        },
    };
    Ok((
        Surface {
            base_material,
            materials,
            profiles,
            paths,
            grid,
        },
        path_sources,
    ))
}

fn names<T>(items: &[(String, T)]) -> String {
    if items.is_empty() {
        return "none".to_string();
    }
    items
        .iter()
        .map(|(n, _)| format!("{n:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn parse_material(node: &Node) -> SceneResult<Material> {
    let obj = node.object(&["diffuse", "specular", "shininess"])?;
    Ok(Material {
        diffuse: obj.required("diffuse")?.color3()?,
        specular: obj
            .optional("specular")
            .map_or(Ok(DVec3::from(defaults::MATERIAL_SPECULAR)), |n| n.color3())?,
        shininess: obj
            .optional("shininess")
            .map_or(Ok(defaults::MATERIAL_SHININESS), |n| n.non_negative())?,
    })
}

fn parse_profile(
    node: &Node,
    material_index: &dyn Fn(&Node) -> SceneResult<usize>,
) -> SceneResult<Profile> {
    let obj = node.object(&["points", "facet_materials"])?;
    let points_node = obj.required("points")?;
    let items = points_node.array()?;
    let points: Vec<DVec2> = items.iter().map(|n| n.vec2()).collect::<SceneResult<_>>()?;
    if points.len() < 3 {
        return Err(points_node.error(format!(
            "a profile needs at least 3 points (two on y = 0 and one off it), got {}",
            points.len()
        )));
    }
    let (first, last) = (points[0], points[points.len() - 1]);
    if first.y != 0.0 {
        return Err(items[0].error(format!(
            "must start and end on y = 0; the first point has y = {}",
            first.y
        )));
    }
    if last.y != 0.0 {
        return Err(items[points.len() - 1].error(format!(
            "must start and end on y = 0; the last point has y = {}",
            last.y
        )));
    }
    if first.x >= last.x {
        return Err(points_node.error(format!(
            "the first point's x ({}) must be less than the last point's x ({})",
            first.x, last.x
        )));
    }
    if points.iter().all(|p| p.y == 0.0) {
        return Err(
            points_node.error("all points lie on y = 0: the profile has no depth or height")
        );
    }
    for k in 1..points.len() {
        if points[k] == points[k - 1] {
            return Err(items[k].error("repeats the previous point (a zero-length edge)"));
        }
    }
    let edges = points.len() - 1;
    for i in 0..edges {
        for j in i + 1..edges {
            let crossing = if j == i + 1 {
                strictly_collinear_reversal(points[i], points[j], points[j + 1])
            } else {
                segments_cross(points[i], points[i + 1], points[j], points[j + 1])
            };
            if crossing {
                return Err(points_node.error(format!(
                    "crosses itself: edge {i} (points {i}-{}) meets edge {j} (points {j}-{})",
                    i + 1,
                    j + 1
                )));
            }
        }
    }
    let facet_materials = match obj.optional("facet_materials") {
        None => vec![None; edges],
        Some(n) => {
            let entries = n.array()?;
            if entries.len() != edges {
                return Err(n.error(format!(
                    "needs one entry per profile edge ({edges} for {} points), got {}",
                    points.len(),
                    entries.len()
                )));
            }
            entries
                .iter()
                .map(|e| {
                    if e.value.is_null() {
                        Ok(None)
                    } else {
                        material_index(e).map(Some)
                    }
                })
                .collect::<SceneResult<_>>()?
        }
    };
    Ok(Profile {
        points,
        facet_materials,
    })
}

/// Most points a path given as `d` may flatten into.
pub const MAX_FLATTENED_POINTS: usize = 100_000;

fn parse_path(
    node: &Node,
    profiles: &[(String, Profile)],
    material_index: &dyn Fn(&Node) -> SceneResult<usize>,
    base_material: usize,
    scale: f64,
) -> SceneResult<(PathFeature, PathSource)> {
    let obj = node.object(&[
        "points",
        "d",
        "curve",
        "tolerance",
        "profile",
        "material",
        "closed",
        "cap",
        "perturb",
    ])?;
    let perturb = obj
        .optional("perturb")
        .map_or(Ok(Perturb::NONE), |n| parse_perturb(&n))?;
    let given: Vec<(&str, Node)> = ["points", "d", "curve"]
        .into_iter()
        .filter_map(|key| obj.optional(key).map(|n| (key, n)))
        .collect();
    let (source_key, source_node) = match given.as_slice() {
        [one] => one.clone(),
        [] => {
            return Err(node.error(
                "needs \"points\" (a polyline), \"d\" (SVG path data) or \"curve\" \
                 (segments); none is given",
            ));
        }
        several => {
            let keys: Vec<String> = several.iter().map(|(k, _)| format!("{k:?}")).collect();
            return Err(node.error(format!(
                "give one of \"points\", \"d\" and \"curve\", not {}",
                keys.join(" and ")
            )));
        }
    };
    let closed_node = obj.optional("closed");
    let closed = closed_node
        .as_ref()
        .map_or(Ok(defaults::PATH_CLOSED), |n| n.boolean())?;
    let cap = match obj.optional("cap") {
        None => Cap::Round,
        Some(n) => match n.string()? {
            "round" => Cap::Round,
            "butt" => Cap::Butt,
            other => {
                return Err(n.error(format!(
                    "unknown cap {other:?}; expected \"round\" or \"butt\""
                )));
            }
        },
    };
    let profile_node = obj.required("profile")?;
    let profile_name = profile_node.string()?;
    let profile = profiles
        .iter()
        .position(|(p, _)| p == profile_name)
        .ok_or_else(|| {
            profile_node.error(format!(
                "unknown profile {profile_name:?}; defined: {}",
                names(profiles)
            ))
        })?;
    let material = obj
        .optional("material")
        .map_or(Ok(base_material), |n| material_index(&n))?;
    let epsilon = 1e-6 * scale;

    let (kept, closed, source) = if source_key == "points" {
        let points_node = source_node;
        obj.forbid(
            "tolerance",
            "only applies to paths given as \"d\" or \"curve\" (a polyline is not flattened)",
        )?;
        let items = points_node.array()?;
        // Keep each kept point's index in the file, so errors point at what the user wrote.
        let mut kept: Vec<(usize, DVec2)> = Vec::with_capacity(items.len());
        for (k, item) in items.iter().enumerate() {
            let p = item.vec2()?;
            if kept.last().is_none_or(|&(_, q)| q != p) {
                kept.push((k, p));
            }
        }
        if closed && kept.len() > 1 && kept[0].1 == kept[kept.len() - 1].1 {
            kept.pop();
        }
        let needed = if closed { 3 } else { 2 };
        if kept.len() < needed {
            return Err(points_node.error(format!(
                "a{} path needs at least {needed} distinct points, got {}",
                if closed { " closed" } else { "n open" },
                kept.len()
            )));
        }
        check_segment_lengths(&kept, closed, epsilon, |_, k, message| {
            items[k].error(message)
        })?;
        (
            kept.into_iter().map(|(_, p)| p).collect(),
            closed,
            PathSource::Points,
        )
    } else {
        let tolerance_node = obj.optional("tolerance");
        let tolerance = match &tolerance_node {
            Some(n) => n.positive()?,
            None => default_tolerance(profiles),
        };
        let curved = if source_key == "d" {
            let d = source_node.string()?;
            let subpath = parse_subpath(d).map_err(|e| source_node.error(e.to_string()))?;
            if let Some(n) = closed_node.filter(|_| subpath.closed && !closed) {
                return Err(n.error("is false, but \"d\" ends in Z (which closes the path)"));
            }
            let source = PathSource::Svg {
                d: d.to_string(),
                tolerance,
            };
            Curved {
                subpath,
                commands: Commands::Svg,
                source,
            }
        } else {
            let (subpath, segments) = curve::parse_curve(&source_node)?;
            let source = PathSource::Curve {
                subpath: subpath.clone(),
                tolerance,
            };
            Curved {
                subpath,
                commands: Commands::Segments(segments),
                source,
            }
        };
        let closed = closed || curved.subpath.closed;
        let points = flatten_path(
            &curved,
            &source_node,
            tolerance,
            tolerance_node.as_ref(),
            closed,
            epsilon,
        )?;
        (points, closed, curved.source)
    };
    Ok((
        PathFeature {
            points: kept,
            profile,
            material,
            closed,
            cap,
            perturb,
        },
        source,
    ))
}

/// A path's `perturb`: `{"width": F, "depth": F}`, each optional (docs/scene-format.md).
fn parse_perturb(node: &Node) -> SceneResult<Perturb> {
    let obj = node.object(&["width", "depth"])?;
    let factor = |key: &str| {
        obj.optional(key)
            .map_or(Ok(Factor::One), |n| parse_factor(&n))
    };
    Ok(Perturb {
        width: factor("width")?,
        depth: factor("depth")?,
    })
}

/// One factor: `{"linear": [a, b]}`, `{"sine": {...}}` or `{"poly": [c0, ...]}`, ≥ 0 on all of
/// [0, 1].
fn parse_factor(node: &Node) -> SceneResult<Factor> {
    let obj = node.object(&["linear", "sine", "poly"])?;
    if obj.map.len() != 1 {
        return Err(node.error(format!(
            "expected exactly one of \"linear\", \"sine\" or \"poly\", got {}",
            if obj.map.is_empty() {
                "none".to_string()
            } else {
                obj.map
                    .keys()
                    .map(|k| format!("{k:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        )));
    }
    let (kind, n) = obj.entries().next().expect("one key");
    let factor = match kind {
        "linear" => {
            let [from, to] = n.numbers::<2>("[from, to]")?;
            Factor::Linear { from, to }
        }
        "sine" => {
            let sine = n.object(&["mean", "amplitude", "periods", "phase"])?;
            Factor::Sine {
                mean: sine.required("mean")?.number()?,
                amplitude: sine.required("amplitude")?.number()?,
                periods: sine.required("periods")?.number()?,
                phase: sine.optional("phase").map_or(Ok(0.0), |p| p.number())?,
            }
        }
        _ => {
            let items = n.array()?;
            if items.is_empty() || items.len() > perturb::MAX_POLY_COEFFICIENTS {
                return Err(n.error(format!(
                    "expected 1 to {} coefficients [c0, c1, ...], got {}",
                    perturb::MAX_POLY_COEFFICIENTS,
                    items.len()
                )));
            }
            Factor::Poly(
                items
                    .iter()
                    .map(|c| c.number())
                    .collect::<SceneResult<_>>()?,
            )
        }
    };
    let (least, _) = factor.range();
    if least < 0.0 {
        return Err(n.error(format!(
            "must be ≥ 0 on all of [0, 1] (it scales the profile), but falls to {least}"
        )));
    }
    Ok(factor)
}

/// The zero-length-segment check (docs/semantics.md's ε): `error(j, k, message)` makes the error for
/// the segment from the point kept with index `j` to the one kept with index `k`.
fn check_segment_lengths(
    kept: &[(usize, DVec2)],
    closed: bool,
    epsilon: f64,
    error: impl Fn(usize, usize, String) -> SceneError,
) -> SceneResult<()> {
    let n = kept.len();
    let segment_count = if closed { n } else { n - 1 };
    for s in 0..segment_count {
        let (j, a) = kept[s];
        let (k, b) = kept[(s + 1) % n];
        if a.distance(b) <= epsilon {
            return Err(error(
                j,
                k,
                format!(
                    "makes a zero-length segment (length {:e} ≤ ε = {epsilon:e})",
                    a.distance(b)
                ),
            ));
        }
    }
    Ok(())
}

/// A curved path's drawing commands, what to write back, and where its commands came from.
struct Curved<'a> {
    subpath: Subpath,
    commands: Commands<'a>,
    source: PathSource,
}

/// Where a curved path's commands were written, for errors that name one.
enum Commands<'a> {
    /// In SVG path data: a command's offset is its character index in `d`.
    Svg,
    /// In `curve.segments`: a command's offset is its index there.
    Segments(Vec<Node<'a>>),
}

impl Commands<'_> {
    /// How an error names the command of `offset` ("the command at character 5",
    /// "surface.paths[0].curve.segments[2]").
    fn name(&self, offset: usize) -> String {
        match self {
            Commands::Svg => format!("the command at character {}", offset + 1),
            Commands::Segments(nodes) => nodes[offset].path.render(),
        }
    }

    /// `message` about the command of `offset`, as an error of the path's `source` field.
    fn error(&self, source: &Node, offset: usize, message: String) -> SceneError {
        match self {
            Commands::Svg => source.error(format!("{message} at character {}", offset + 1)),
            Commands::Segments(nodes) => nodes[offset].error(message),
        }
    }
}

/// A curved path (`d` or `curve`, given by `source`) flattened within its tolerance and
/// checked like a polyline.
fn flatten_path(
    curved: &Curved,
    source: &Node,
    tolerance: f64,
    tolerance_node: Option<&Node>,
    closed: bool,
    epsilon: f64,
) -> SceneResult<Vec<DVec2>> {
    let flattening = Flattening {
        tolerance,
        min_length: MIN_FLATTENED_LENGTH * epsilon,
        max_points: MAX_FLATTENED_POINTS,
    };
    let vertices = flatten_subpath(&curved.subpath, &flattening).map_err(|e| match e {
        FlattenError::TooManyPoints { limit } => match tolerance_node {
            Some(n) => n.error(format!(
                "too small for this curve: flattening it within {tolerance} needs more than \
                 {limit} points"
            )),
            None => source.error(format!(
                "flattening this curve within the default tolerance {tolerance} needs more \
                 than {limit} points; give a larger \"tolerance\""
            )),
        },
    })?;
    // As for "points": consecutive duplicates dropped, then a closed path's repeated start.
    let mut kept: Vec<(usize, DVec2)> = Vec::with_capacity(vertices.len());
    for (k, v) in vertices.iter().enumerate() {
        if kept.last().is_none_or(|&(_, q)| q != v.point) {
            kept.push((k, v.point));
        }
    }
    if closed && kept.len() > 1 && kept[0].1 == kept[kept.len() - 1].1 {
        kept.pop();
    }
    let needed = if closed { 3 } else { 2 };
    if kept.len() < needed {
        return Err(source.error(format!(
            "a{} path needs at least {needed} distinct points, got {}",
            if closed { " closed" } else { "n open" },
            kept.len()
        )));
    }
    check_segment_lengths(&kept, closed, epsilon, |j, k, message| {
        let (a, v) = (vertices[j], vertices[k]);
        if v.generated || a.generated {
            // Only a tolerance far below ε can do this.
            tolerance_node.unwrap_or(source).error(format!(
                "{message}: the tolerance {tolerance} is too small for {}",
                curved.commands.name(v.offset)
            ))
        } else if k == kept[0].0 {
            source.error(format!("closing the path {message}"))
        } else {
            curved.commands.error(source, v.offset, message)
        }
    })?;
    Ok(kept.into_iter().map(|(_, p)| p).collect())
}

/// Flattening keeps its own segments at least this many ε long (curves::Flattening).
const MIN_FLATTENED_LENGTH: f64 = 8.0;

/// A quarter of the width (x_max − x_min) of the surface's narrowest profile.
fn default_tolerance(profiles: &[(String, Profile)]) -> f64 {
    let width = |p: &Profile| {
        let xs = p.points.iter().map(|q| q.x);
        xs.clone().fold(f64::NEG_INFINITY, f64::max) - xs.fold(f64::INFINITY, f64::min)
    };
    0.25 * profiles
        .iter()
        .map(|(_, p)| width(p))
        .fold(f64::INFINITY, f64::min)
}

fn parse_render(node: &Node) -> SceneResult<RenderSettings> {
    let obj = node.object(&["width", "height", "shadows", "antialias"])?;
    let antialias = match obj.optional("antialias") {
        None => defaults::RENDER.antialias,
        Some(n) => parse_antialias(&n)?,
    };
    Ok(RenderSettings {
        width: obj
            .optional("width")
            .map_or(Ok(defaults::RENDER.width), |n| {
                n.positive_int(MAX_DIMENSION)
            })?,
        height: obj
            .optional("height")
            .map_or(Ok(defaults::RENDER.height), |n| {
                n.positive_int(MAX_DIMENSION)
            })?,
        shadows: obj
            .optional("shadows")
            .map_or(Ok(defaults::RENDER.shadows), |n| n.boolean())?,
        antialias,
    })
}

/// `render.antialias`: `"none"`, `"auto"` or a whole number of samples per pixel side.
fn parse_antialias(n: &Node) -> SceneResult<Antialias> {
    match n.value {
        Value::String(_) => match n.string()? {
            defaults::ANTIALIAS => Ok(Antialias::None),
            defaults::ANTIALIAS_AUTO => Ok(Antialias::Auto),
            other => Err(n.error(format!(
                "expected \"none\", \"auto\" or a number n of samples per pixel side (1 to \
                 {MAX_SUPERSAMPLING}), got {other:?}"
            ))),
        },
        Value::Number(_) => n
            .positive_int(MAX_SUPERSAMPLING)
            .map(Antialias::Supersample),
        _ => Err(n.wrong_type(&format!(
            "\"none\", \"auto\" or a number n of samples per pixel side (1 to {MAX_SUPERSAMPLING})"
        ))),
    }
}

/// Parses an antialiasing mode given on its own (a render call's override), with errors naming
/// `field`.
pub fn parse_antialias_value(value: &Value, field: &str) -> SceneResult<Antialias> {
    parse_antialias(&Node {
        value,
        path: FieldPath::named(field),
    })
}

/// Where a node lies in the document (`surface.paths[3].points[0]`), as the steps from the
/// root, each node's shared by the nodes below it; written out only for an error message.
/// (Writing out every node's path as the parser went took a large share of a large scene's
/// validation, for messages almost never shown.)
#[derive(Clone, Default)]
struct FieldPath<'a>(Option<Rc<Step<'a>>>);

struct Step<'a> {
    parent: FieldPath<'a>,
    kind: StepKind<'a>,
}

enum StepKind<'a> {
    /// The whole path of a document checked on its own (`mesh`, or a field given by name).
    Named(String),
    Key(&'a str),
    Index(usize),
}

impl<'a> FieldPath<'a> {
    fn named(path: &str) -> Self {
        FieldPath(None).then(StepKind::Named(path.to_string()))
    }

    fn then(&self, kind: StepKind<'a>) -> Self {
        FieldPath(Some(Rc::new(Step {
            parent: self.clone(),
            kind,
        })))
    }

    fn key(&self, key: &'a str) -> Self {
        self.then(StepKind::Key(key))
    }

    fn index(&self, i: usize) -> Self {
        self.then(StepKind::Index(i))
    }

    /// The path as error messages name it: keys joined by dots, indices in brackets.
    fn render(&self) -> String {
        let mut steps = Vec::new();
        let mut at = &self.0;
        while let Some(step) = at {
            steps.push(&step.kind);
            at = &step.parent.0;
        }
        let mut out = String::new();
        for kind in steps.into_iter().rev() {
            match kind {
                StepKind::Named(path) => out.push_str(path),
                StepKind::Key(key) => {
                    if !out.is_empty() {
                        out.push('.');
                    }
                    out.push_str(key);
                }
                StepKind::Index(i) => out.push_str(&format!("[{i}]")),
            }
        }
        out
    }
}

/// A JSON value together with its field path, for error messages.
#[derive(Clone)]
struct Node<'a> {
    value: &'a Value,
    path: FieldPath<'a>,
}

impl<'a> Node<'a> {
    fn root(value: &'a Value) -> Self {
        Node {
            value,
            path: FieldPath::default(),
        }
    }

    fn error(&self, message: impl Into<String>) -> SceneError {
        SceneError::new(self.path.render(), message)
    }

    /// The path of this node's field `key` (which it may lack), written out.
    fn child_key(&self, key: &str) -> String {
        let path = self.path.render();
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    }

    /// A short description of the value's type, for "expected X, got Y".
    fn describe(&self) -> String {
        match self.value {
            Value::Null => "null".into(),
            Value::Bool(b) => format!("a boolean ({b})"),
            Value::Number(n) => format!("a number ({n})"),
            Value::String(s) if s.starts_with(NON_FINITE_MARKER) => {
                s[NON_FINITE_MARKER.len()..].to_string()
            }
            Value::String(s) => format!("a string ({s:?})"),
            Value::Array(a) => format!("an array of {} items", a.len()),
            Value::Object(_) => "an object".into(),
        }
    }

    fn wrong_type(&self, expected: &str) -> SceneError {
        self.error(format!("expected {expected}, got {}", self.describe()))
    }

    /// This value as an object whose keys must all be in `allowed`.
    fn object(&self, allowed: &[&str]) -> SceneResult<Obj<'a>> {
        let obj = self.object_any()?;
        for key in obj.map.keys() {
            if !allowed.contains(&key.as_str()) {
                return Err(SceneError::new(
                    obj.node.child_key(key),
                    format!("unknown key; expected one of: {}", allowed.join(", ")),
                ));
            }
        }
        Ok(obj)
    }

    /// This value as an object with any keys (maps of names, or objects checked later).
    fn object_any(&self) -> SceneResult<Obj<'a>> {
        match self.value {
            Value::Object(map) => Ok(Obj {
                map,
                node: self.clone(),
            }),
            _ => Err(self.wrong_type("an object")),
        }
    }

    fn array(&self) -> SceneResult<Vec<Node<'a>>> {
        match self.value {
            Value::Array(items) => Ok(items
                .iter()
                .enumerate()
                .map(|(i, value)| Node {
                    value,
                    path: self.path.index(i),
                })
                .collect()),
            _ => Err(self.wrong_type("an array")),
        }
    }

    fn string(&self) -> SceneResult<&'a str> {
        match self.value {
            Value::String(s) if !s.starts_with(NON_FINITE_MARKER) => Ok(s),
            _ => Err(self.wrong_type("a string")),
        }
    }

    fn boolean(&self) -> SceneResult<bool> {
        self.value
            .as_bool()
            .ok_or_else(|| self.wrong_type("true or false"))
    }

    fn number(&self) -> SceneResult<f64> {
        match self.value {
            Value::Number(n) => match n.as_f64() {
                Some(x) if x.is_finite() => Ok(x),
                _ => Err(self.error(format!("expected a finite number, got {n}"))),
            },
            Value::String(s) if s.starts_with(NON_FINITE_MARKER) => Err(self.error(format!(
                "expected a finite number, got {}",
                &s[NON_FINITE_MARKER.len()..]
            ))),
            _ => Err(self.wrong_type("a number")),
        }
    }

    fn positive(&self) -> SceneResult<f64> {
        let x = self.number()?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.error(format!("must be positive, got {x}")))
        }
    }

    fn non_negative(&self) -> SceneResult<f64> {
        let x = self.number()?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.error(format!("must be ≥ 0, got {x}")))
        }
    }

    fn positive_int(&self, max: u64) -> SceneResult<u32> {
        match self.value.as_u64() {
            Some(n) if (1..=max).contains(&n) => Ok(n as u32),
            Some(n) => Err(self.error(format!("must be between 1 and {max}, got {n}"))),
            None if self.value.is_number() => Err(self.error(format!(
                "expected a positive whole number, got {}",
                self.describe()
            ))),
            None => Err(self.wrong_type("a positive whole number")),
        }
    }

    fn numbers<const N: usize>(&self, what: &str) -> SceneResult<[f64; N]> {
        let items = match self.value {
            Value::Array(_) => self.array()?,
            _ => return Err(self.wrong_type(what)),
        };
        if items.len() != N {
            return Err(self.error(format!(
                "expected {what}, got an array of {} items",
                items.len()
            )));
        }
        let mut out = [0.0; N];
        for (o, item) in out.iter_mut().zip(&items) {
            *o = item.number()?;
        }
        Ok(out)
    }

    fn vec2(&self) -> SceneResult<DVec2> {
        self.numbers::<2>("[x, y]").map(DVec2::from)
    }

    fn vec3(&self) -> SceneResult<DVec3> {
        self.numbers::<3>("[x, y, z]").map(DVec3::from)
    }

    /// A point in world space, each coordinate within ±[`MAX_COORDINATE`].
    fn position(&self) -> SceneResult<DVec3> {
        let v = self.vec3()?;
        if v.abs().max_element() > MAX_COORDINATE {
            return Err(self.error(format!(
                "coordinates must lie within ±{MAX_COORDINATE:e} (the GPU computes in f32), got \
                 [{:e}, {:e}, {:e}]",
                v.x, v.y, v.z
            )));
        }
        Ok(v)
    }

    /// A direction: any non-zero vector, scaled so that normalising it cannot overflow.
    fn nonzero_vec3(&self) -> SceneResult<DVec3> {
        let v = self.vec3()?;
        let largest = v.abs().max_element();
        if largest > 0.0 {
            Ok(v / largest)
        } else {
            Err(self.error("must not be the zero vector"))
        }
    }

    fn color3(&self) -> SceneResult<DVec3> {
        let c = self.numbers::<3>("[r, g, b]")?;
        if c.iter().any(|&x| x < 0.0) {
            return Err(self.error(format!("colour components must be ≥ 0, got {c:?}")));
        }
        Ok(DVec3::from(c))
    }

    fn color4(&self) -> SceneResult<[f64; 4]> {
        let c = self.numbers::<4>("[r, g, b, a]")?;
        if c.iter().any(|&x| x < 0.0) || c[3] > 1.0 {
            return Err(self.error(format!(
                "colour components must be ≥ 0 and alpha ≤ 1, got {c:?}"
            )));
        }
        Ok(c)
    }
}

/// An object node with access to its fields.
struct Obj<'a> {
    map: &'a Map<String, Value>,
    node: Node<'a>,
}

impl<'a> Obj<'a> {
    fn optional(&self, key: &str) -> Option<Node<'a>> {
        // The path takes the document's own key, which lives as long as the node.
        self.map.get_key_value(key).map(|(key, value)| Node {
            value,
            path: self.node.path.key(key),
        })
    }

    fn required(&self, key: &str) -> SceneResult<Node<'a>> {
        self.optional(key)
            .ok_or_else(|| self.path_error(key, "is required"))
    }

    fn forbid(&self, key: &str, why: &str) -> SceneResult<()> {
        match self.optional(key) {
            Some(n) => Err(n.error(why.to_string())),
            None => Ok(()),
        }
    }

    fn path_error(&self, key: &str, message: &str) -> SceneError {
        SceneError::new(self.node.child_key(key), message)
    }

    /// Entries in file order, each with its path (`surface.profiles.v`).
    fn entries(&self) -> impl Iterator<Item = (&'a str, Node<'a>)> + '_ {
        self.map.iter().map(|(k, value)| {
            (
                k.as_str(),
                Node {
                    value,
                    path: self.node.path.key(k),
                },
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::{parse_scene_json, parse_scene_value};
    use crate::scene::to_json::scene_to_json;
    use serde_json::json;

    /// A unit plane with profiles "v" (width 0.04) and "wide" (width 0.2) and the given paths.
    fn scene(paths: Value) -> Value {
        json!({
            "groovers_scene": 1,
            "camera": {"eye": [0.5, -0.6, 0.8], "target": [0.5, 0.5, 0.0],
                       "projection": "perspective", "fov_y_deg": 40},
            "mesh": {"type": "plane"},
            "surface": {
                "base_material": "stone",
                "materials": {"stone": {"diffuse": [0.6, 0.55, 0.5]}},
                "profiles": {
                    "wide": {"points": [[-0.1, 0], [0, -0.05], [0.1, 0]]},
                    "v": {"points": [[-0.02, 0], [0, -0.015], [0.02, 0]]}
                },
                "paths": paths
            }
        })
    }

    fn path(extra: Value) -> Value {
        let mut p = json!({"profile": "v"});
        for (k, v) in extra.as_object().unwrap() {
            p[k] = v.clone();
        }
        p
    }

    fn one_with_source(extra: Value) -> SceneResult<(PathFeature, PathSource)> {
        parse_scene_value(&scene(json!([path(extra)])))
            .map(|s| (s.surface.paths[0].clone(), s.path_sources[0].clone()))
    }

    fn one(extra: Value) -> SceneResult<PathFeature> {
        one_with_source(extra).map(|(f, _)| f)
    }

    fn error(extra: Value) -> String {
        match one(extra) {
            Ok(p) => panic!("parsed: {p:?}"),
            Err(e) => e.to_string(),
        }
    }

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn straight_path_data_gives_the_polyline() {
        let (from_points, source) = one_with_source(
            json!({"points": [[0.125, 0.25], [0.5, 0.25], [0.5, 0.75], [0.875, 0.875]]}),
        )
        .unwrap();
        for d in [
            "M 0.125 0.25 L 0.5 0.25 L 0.5 0.75 L 0.875 0.875",
            "M0.125,0.25 H0.5 V0.75 L0.875,0.875",
            "m .125 .25 .375 0 v .5 l .375 .125",
            "M 0.125 0.25 L 0.125 0.25 L 0.5 0.25 H 0.5 V 0.75 0.75 L 0.875 0.875",
            "M 0.125 0.25 L 0.5 0.25 A 0 1 0 0 0 0.5 0.75 L 0.875 0.875",
        ] {
            let (from_d, source) = one_with_source(json!({"d": d})).unwrap();
            assert_eq!(from_d.points, from_points.points, "{d}");
            assert_eq!((from_d.closed, from_d.cap), (false, Cap::Round));
            assert_eq!(
                source,
                PathSource::Svg {
                    d: d.into(),
                    tolerance: 0.01
                }
            );
        }
        assert_eq!(source, PathSource::Points);
    }

    #[test]
    fn z_closes_the_path() {
        let want = vec![p(0.2, 0.2), p(0.8, 0.2), p(0.5, 0.7)];
        for (extra, closed) in [
            (json!({"d": "M .2 .2 L .8 .2 L .5 .7 Z"}), true),
            (json!({"d": "M .2 .2 L .8 .2 L .5 .7 L .2 .2 z"}), true),
            (
                json!({"d": "M .2 .2 L .8 .2 L .5 .7 Z", "closed": true}),
                true,
            ),
            (
                json!({"d": "M .2 .2 L .8 .2 L .5 .7", "closed": true}),
                true,
            ),
            (
                json!({"d": "M .2 .2 L .8 .2 L .5 .7 L .2 .2", "closed": true}),
                true,
            ),
            (
                json!({"d": "M .2 .2 L .8 .2 L .5 .7", "closed": false}),
                false,
            ),
        ] {
            let f = one(extra.clone()).unwrap();
            assert_eq!(f.closed, closed, "{extra}");
            if closed {
                assert_eq!(f.points, want, "{extra}");
            }
        }
        assert_eq!(
            error(json!({"d": "M .2 .2 L .8 .2 L .5 .7 Z", "closed": false})),
            "surface.paths[0].closed: is false, but \"d\" ends in Z (which closes the path)"
        );
        assert!(
            error(json!({"d": "M .2 .2 L .8 .2 Z"}))
                .starts_with("surface.paths[0].d: a closed path needs at least 3 distinct points")
        );
    }

    #[test]
    fn curve_segments_flatten_as_the_path_data_they_stand_for() {
        let curve = json!({"start": [0.1, 0.5], "segments": [
            {"line": [0.2, 0.5]},
            {"cubic": [[0.3, 0.9], [0.5, 0.1], [0.6, 0.5]]},
            {"quadratic": [[0.7, 0.8], [0.8, 0.5]]},
        ]});
        let d = "M 0.1 0.5 L 0.2 0.5 C 0.3 0.9 0.5 0.1 0.6 0.5 Q 0.7 0.8 0.8 0.5";
        let (from_curve, source) = one_with_source(json!({"curve": curve})).unwrap();
        assert_eq!(from_curve.points, one(json!({"d": d})).unwrap().points);
        assert!(matches!(source, PathSource::Curve { tolerance, .. } if tolerance == 0.01));
        // An arc about its centre draws the circle SVG's endpoint form draws.
        let arc = json!({"start": [0.8, 0.5], "segments": [
            {"arc": {"center": [0.5, 0.5], "sweep_deg": 180}}]});
        let from_arc = one(json!({"curve": arc, "tolerance": 1e-4}))
            .unwrap()
            .points;
        let from_d = one(json!({"d": "M 0.8 0.5 A 0.3 0.3 0 0 1 0.2 0.5", "tolerance": 1e-4}))
            .unwrap()
            .points;
        assert_eq!(from_arc.len(), from_d.len());
        for (a, b) in from_arc.iter().zip(&from_d) {
            assert!(a.distance(*b) < 1e-12, "{a} {b}");
        }
        assert!(
            from_arc
                .iter()
                .all(|q| (q.distance(p(0.5, 0.5)) - 0.3).abs() < 1e-12)
        );
        // A full turn ends exactly where it began: a closed circle.
        let circle = json!({"start": [0.8, 0.5], "segments": [
            {"arc": {"center": [0.5, 0.5], "sweep_deg": -360}}]});
        let f = one(json!({"curve": circle, "closed": true})).unwrap();
        assert!(f.closed && f.points.len() > 60 && f.points[0] == p(0.8, 0.5));
    }

    #[test]
    fn curve_errors_name_the_segment() {
        let with =
            |segments: Value| error(json!({"curve": {"start": [0.1, 0.1], "segments": segments}}));
        assert_eq!(
            with(json!([])),
            "surface.paths[0].curve.segments: needs at least one segment"
        );
        assert_eq!(
            with(json!([{"line": [0.5, 0.5]}, {"cubic": [[0.6, 0.6], [0.7, 0.7]]}])),
            "surface.paths[0].curve.segments[1].cubic: expected [c1, c2, end], got an array \
             of 2 items"
        );
        assert_eq!(
            with(json!([{"line": [0.5, 0.5], "arc": {}}])),
            "surface.paths[0].curve.segments[0]: expected exactly one of \"line\", \"cubic\", \
             \"quadratic\" or \"arc\", got \"line\", \"arc\""
        );
        assert_eq!(
            with(json!([{"arc": {"center": [0.5, 0.5], "sweep_deg": 400}}])),
            "surface.paths[0].curve.segments[0].arc.sweep_deg: an arc turns by at most 360 \
             degrees either way, got 400"
        );
        assert!(
            with(json!([{"arc": {"center": [0.1, 0.1], "sweep_deg": 90}}]))
                .starts_with("surface.paths[0].curve.segments[0].arc.center: is the arc's start")
        );
        assert_eq!(
            with(
                json!([{"line": [0.5, 0.5]}, {"line": [0.5, 0.5]}, {"line": [0.5, 0.5000000001]}])
            ),
            "surface.paths[0].curve.segments[2]: makes a zero-length segment (length 1.000000082740371e-10 ≤ ε = 1e-6)"
        );
        assert_eq!(
            error(json!({"points": [[0.1, 0.1], [0.5, 0.5]], "curve": {}})),
            "surface.paths[0]: give one of \"points\", \"d\" and \"curve\", not \"points\" \
             and \"curve\""
        );
        assert!(
            error(json!({"d": "M 0 0 L 1 1", "curve": {}, "points": []}))
                .contains("not \"points\" and \"d\" and \"curve\"")
        );
    }

    #[test]
    fn curves_are_flattened_within_the_tolerance() {
        let arc = "M 0.2 0.5 A 0.3 0.3 0 0 1 0.8 0.5";
        let counts: Vec<usize> = [0.05, 0.01, 1e-3, 1e-4, 1e-5]
            .iter()
            .map(|t| one(json!({"d": arc, "tolerance": t})).unwrap().points.len())
            .collect();
        // 5° steps until the tolerance asks for more.
        assert_eq!(counts[0], 37);
        assert!(
            counts.windows(2).all(|w| w[0] <= w[1]) && counts[4] > 100,
            "{counts:?}"
        );
        let f = one(json!({"d": arc, "tolerance": 1e-4})).unwrap();
        assert_eq!(f.points[0], p(0.2, 0.5));
        assert_eq!(*f.points.last().unwrap(), p(0.8, 0.5));
        // A full circle, closed: the repeated start is dropped.
        let circle =
            one(json!({"d": "M 0.2 0.5 A 0.3 0.3 0 0 1 0.8 0.5 A 0.3 0.3 0 0 1 0.2 0.5 Z"}))
                .unwrap();
        assert!(circle.closed);
        assert_eq!(circle.points.len(), 72);
    }

    #[test]
    fn the_default_tolerance_is_a_quarter_of_the_narrowest_profile() {
        let (f, source) =
            one_with_source(json!({"d": "M 0 0 C 0 1 1 1 1 0", "profile": "wide"})).unwrap();
        let PathSource::Svg { tolerance, .. } = source else {
            panic!()
        };
        assert!((tolerance - 0.01).abs() < 1e-15, "{tolerance}");
        let explicit = one(json!({"d": "M 0 0 C 0 1 1 1 1 0", "tolerance": tolerance})).unwrap();
        assert_eq!(explicit.points, f.points);
    }

    #[test]
    fn the_canonical_form_writes_d_and_tolerance_back() {
        let doc = scene(json!([
            path(json!({"d": "M 0.1 0.1 Q 0.5 0.9 0.9 0.1", "cap": "butt"})),
            path(json!({"points": [[0.1, 0.5], [0.9, 0.5]]})),
            path(json!({"d": "M .2 .2 C .4 .3 .6 .3 .8 .2 L .5 .7 z", "tolerance": 0.002})),
        ]));
        let s = parse_scene_value(&doc).unwrap();
        let canonical = scene_to_json(&s);
        let paths = &canonical["surface"]["paths"];
        assert_eq!(
            paths[0],
            json!({"d": "M 0.1 0.1 Q 0.5 0.9 0.9 0.1", "tolerance": 0.01, "profile": "v",
                   "material": "stone", "closed": false, "cap": "butt"})
        );
        assert_eq!(paths[1]["points"], json!([[0.1, 0.5], [0.9, 0.5]]));
        assert!(paths[1].get("d").is_none() && paths[1].get("tolerance").is_none());
        assert_eq!(paths[2]["tolerance"], json!(0.002));
        assert_eq!(paths[2]["closed"], json!(true));
        let again = parse_scene_value(&canonical).unwrap();
        assert_eq!(again, s);
        assert_eq!(scene_to_json(&again), canonical);
    }

    #[test]
    fn path_errors_name_the_field() {
        assert_eq!(
            error(json!({"points": [[0, 0], [1, 1]], "d": "M 0 0 L 1 1"})),
            "surface.paths[0]: give one of \"points\", \"d\" and \"curve\", not \"points\" \
             and \"d\""
        );
        assert!(error(json!({})).starts_with("surface.paths[0]: needs \"points\""));
        assert!(
            error(json!({"d": "M 0 0 L 1 1 X 2 3"}))
                .starts_with("surface.paths[0].d: unknown command 'X' at character 13 (")
        );
        assert!(error(json!({"d": ""})).starts_with("surface.paths[0].d: empty path data"));
        assert!(
            error(json!({"d": "M 0 0 L 1"})).starts_with("surface.paths[0].d: missing numbers")
        );
        assert!(
            error(json!({"d": "M 0 0 L NaN 1"}))
                .starts_with("surface.paths[0].d: not a finite number: 'NaN'")
        );
        assert_eq!(
            error(json!({"d": "M 0 0 L 1 1 M 2 2 L 3 3"})),
            "surface.paths[0].d: several subpaths; give each its own path (a second move-to) \
             at character 13"
        );
        assert_eq!(
            error(json!({"d": 3})),
            "surface.paths[0].d: expected a string, got a number (3)"
        );
        assert_eq!(
            error(json!({"d": "M 0 0 L 1 1", "tolerance": 0})),
            "surface.paths[0].tolerance: must be positive, got 0"
        );
        assert_eq!(
            error(json!({"d": "M 0 0 L 1 1", "tolerance": -0.5})),
            "surface.paths[0].tolerance: must be positive, got -0.5"
        );
        assert!(
            error(json!({"d": "M 0 0 L 1 1", "tolerance": "fine"}))
                .starts_with("surface.paths[0].tolerance: expected a number")
        );
        assert!(
            error(json!({"points": [[0, 0], [1, 1]], "tolerance": 0.1}))
                .starts_with("surface.paths[0].tolerance: only applies to paths given as \"d\"")
        );
        assert!(
            error(json!({"d": "M 0 0 A 1 1 0 0 1 1 1", "tolerance": 1e-13}))
                .starts_with("surface.paths[0].tolerance: too small for this curve")
        );
        assert!(error(json!({"d": "M 0.5 0.5"})).starts_with(
            "surface.paths[0].d: an open path needs at least 2 distinct points, got 1"
        ));
        let e = error(json!({"d": "M 0.2 0.9 l 1e-9 0 L 0.8 0.9"}));
        assert!(
            e.starts_with("surface.paths[0].d: makes a zero-length segment (length 9.9")
                && e.ends_with("≤ ε = 1e-6) at character 11"),
            "{e}"
        );
        assert!(
            error(json!({"d": "M 0.2 0.9 L 0.5 0.8 L 0.8 0.9 L 0.2 0.9000000001 Z"}))
                .starts_with("surface.paths[0].d: closing the path makes a zero-length segment")
        );
        // Unknown profile is reported before anything about the curve.
        assert!(
            error(json!({"d": "M 0 0 L 1", "profile": "w"}))
                .starts_with("surface.paths[0].profile: unknown profile")
        );
    }

    #[test]
    fn non_finite_tolerance_is_named() {
        let text = serde_json::to_string(&scene(json!([path(
            json!({"d": "M 0 0 L 1 1", "tolerance": 1})
        )])))
        .unwrap()
        .replace("\"tolerance\":1", "\"tolerance\":NaN");
        assert_eq!(
            parse_scene_json(&text).unwrap_err().to_string(),
            "surface.paths[0].tolerance: expected a finite number, got NaN"
        );
    }
}
