//! Scene file v1 → [`Scene`], validating every field (DESIGN §2).
//!
//! Parsing walks the `serde_json::Value` tree by hand instead of deriving `Deserialize`, so each
//! error names its exact field path (`surface.paths[3].points[0]`) and says what is wrong in
//! words a user can act on. Unknown keys are errors everywhere.

use super::json_text::{NON_FINITE_MARKER, quote_non_finite_tokens};
use super::*;
use crate::error::{SceneError, SceneResult};
use crate::geometry::polyline::{segments_cross, strictly_collinear_reversal};
use serde_json::{Map, Value};

/// Largest image side and grid side accepted (lavapipe's texture limit).
pub const MAX_DIMENSION: u64 = 16384;

/// Most lights a scene may have (the shader's fixed light array).
pub const MAX_LIGHTS: usize = 8;

/// Parses and validates a scene file's text.
pub fn parse_scene_json(text: &str) -> SceneResult<Scene> {
    let value: Value = serde_json::from_str(&quote_non_finite_tokens(text))
        .map_err(|e| SceneError::new("", format!("not valid JSON: {e}")))?;
    parse_scene_value(&value)
}

/// Validates an already parsed scene document.
pub fn parse_scene_value(value: &Value) -> SceneResult<Scene> {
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
    let surface = parse_surface(&top.required("surface")?, mesh.scale())?;
    let view = parse_view(&top)?;
    Ok(Scene {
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
    let root = Node::root(&value);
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
            .map_or(Ok(DVec3::ZERO), |n| n.color3())?,
        background: match top.optional("background") {
            Some(n) => n.color4()?,
            None => [0.0, 0.0, 0.0, 1.0],
        },
        render: match top.optional("render") {
            Some(n) => parse_render(&n)?,
            None => RenderSettings {
                width: 640,
                height: 480,
                shadows: true,
                antialias: Antialias::None,
            },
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
    let eye = obj.required("eye")?.vec3()?;
    let target_node = obj.required("target")?;
    let target = target_node.vec3()?;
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
            let up = DVec3::Z;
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
                    .map_or(Ok(DVec3::ONE), |n| n.color3())?,
                intensity: obj
                    .optional("intensity")
                    .map_or(Ok(1.0), |n| n.non_negative())?,
            })
        }
        "point" => {
            let obj = node.object(&["type", "position", "color", "intensity"])?;
            Ok(Light::Point {
                position: obj.required("position")?.vec3()?,
                color: obj
                    .optional("color")
                    .map_or(Ok(DVec3::ONE), |n| n.color3())?,
                intensity: obj
                    .optional("intensity")
                    .map_or(Ok(1.0), |n| n.non_negative())?,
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
                Some(n) => {
                    let size = n.vec2()?;
                    if !(size.x > 0.0 && size.y > 0.0) {
                        return Err(n.error(format!(
                            "must be positive in both directions, got [{}, {}]",
                            size.x, size.y
                        )));
                    }
                    size
                }
                None => DVec2::ONE,
            };
            Ok(Mesh::Plane { size })
        }
        kind @ ("sphere" | "cylinder" | "box" | "file") => Err(kind_node.error(format!(
            "{kind:?} meshes are not supported yet; this version renders \"plane\" meshes only"
        ))),
        other => Err(kind_node.error(format!(
            "unknown mesh type {other:?}; expected \"plane\", \"sphere\", \"cylinder\", \"box\" or \"file\""
        ))),
    }
}

fn parse_surface(node: &Node, scale: f64) -> SceneResult<Surface> {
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
    let paths = match obj.optional("paths") {
        Some(n) => n
            .array()?
            .iter()
            .map(|p| parse_path(&p, &profiles, &material_index, base_material, scale))
            .collect::<SceneResult<_>>()?,
        None => Vec::new(),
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
    Ok(Surface {
        base_material,
        materials,
        profiles,
        paths,
        grid,
    })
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
            .map_or(Ok(DVec3::ZERO), |n| n.color3())?,
        shininess: obj
            .optional("shininess")
            .map_or(Ok(1.0), |n| n.non_negative())?,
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

fn parse_path(
    node: &Node,
    profiles: &[(String, Profile)],
    material_index: &dyn Fn(&Node) -> SceneResult<usize>,
    base_material: usize,
    scale: f64,
) -> SceneResult<PathFeature> {
    let obj = node.object(&["points", "profile", "material", "closed", "cap"])?;
    let closed = obj.optional("closed").map_or(Ok(false), |n| n.boolean())?;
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

    let points_node = obj.required("points")?;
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
    let epsilon = 1e-6 * scale;
    let n = kept.len();
    let segment_count = if closed { n } else { n - 1 };
    for s in 0..segment_count {
        let (_, a) = kept[s];
        let (k, b) = kept[(s + 1) % n];
        if a.distance(b) <= epsilon {
            return Err(items[k].error(format!(
                "makes a zero-length segment (length {:e} ≤ ε = {epsilon:e})",
                a.distance(b)
            )));
        }
    }
    Ok(PathFeature {
        points: kept.into_iter().map(|(_, p)| p).collect(),
        profile,
        material,
        closed,
        cap,
    })
}

fn parse_render(node: &Node) -> SceneResult<RenderSettings> {
    let obj = node.object(&["width", "height", "shadows", "antialias"])?;
    let antialias = match obj.optional("antialias") {
        None => Antialias::None,
        Some(n) => match n.string()? {
            "none" => Antialias::None,
            other => {
                return Err(n.error(format!(
                    "antialias {other:?} is not supported yet; this version does \"none\""
                )));
            }
        },
    };
    Ok(RenderSettings {
        width: obj
            .optional("width")
            .map_or(Ok(640), |n| n.positive_int(MAX_DIMENSION))?,
        height: obj
            .optional("height")
            .map_or(Ok(480), |n| n.positive_int(MAX_DIMENSION))?,
        shadows: obj.optional("shadows").map_or(Ok(true), |n| n.boolean())?,
        antialias,
    })
}

/// A JSON value together with its field path, for error messages.
#[derive(Clone)]
struct Node<'a> {
    value: &'a Value,
    path: String,
}

impl<'a> Node<'a> {
    fn root(value: &'a Value) -> Self {
        Node {
            value,
            path: String::new(),
        }
    }

    fn error(&self, message: impl Into<String>) -> SceneError {
        SceneError::new(self.path.clone(), message)
    }

    fn child_key(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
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
                    path: format!("{}[{i}]", self.path),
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

    fn nonzero_vec3(&self) -> SceneResult<DVec3> {
        let v = self.vec3()?;
        if v.length() > 0.0 {
            Ok(v)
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
        self.map.get(key).map(|value| Node {
            value,
            path: self.node.child_key(key),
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
                    path: self.node.child_key(k),
                },
            )
        })
    }
}
