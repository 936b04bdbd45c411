//! [`Scene`] → canonical scene-file JSON, every default written out.

use super::*;
use crate::geometry::svg::Command;
use serde_json::{Map, Value, json};

fn v2(v: DVec2) -> Value {
    json!([v.x, v.y])
}

fn v3(v: DVec3) -> Value {
    json!([v.x, v.y, v.z])
}

/// The scene as a scene v1 document with every default filled in and directions normalised;
/// parsing it gives back the same scene.
pub fn scene_to_json(scene: &Scene) -> Value {
    let mut doc = view_to_json(&scene.view());
    let (mesh, surface) = surface_to_json(&scene.mesh, &scene.surface, &scene.path_sources);
    // The file's key order (docs/scene-format.md): the view's keys, with mesh and surface
    // before render.
    let render = doc.remove("render").unwrap_or(Value::Null);
    doc.insert("mesh".into(), mesh);
    doc.insert("surface".into(), surface);
    doc.insert("render".into(), render);
    Value::Object(doc)
}

/// A view as the canonical view document: `groovers_scene`, `camera`, `lights`, `ambient`,
/// `background` and `render`, every default written out.
pub fn view_to_json(view: &View) -> Map<String, Value> {
    let cam = &view.camera;
    let mut camera = Map::new();
    camera.insert("eye".into(), v3(cam.eye));
    camera.insert("target".into(), v3(cam.target));
    camera.insert("up".into(), v3(cam.up));
    match cam.projection {
        Projection::Perspective { fov_y_deg } => {
            camera.insert("projection".into(), json!("perspective"));
            camera.insert("fov_y_deg".into(), json!(fov_y_deg));
        }
        Projection::Orthographic { ortho_height } => {
            camera.insert("projection".into(), json!("orthographic"));
            camera.insert("ortho_height".into(), json!(ortho_height));
        }
    }
    let lights: Vec<Value> = view
        .lights
        .iter()
        .map(|l| match l {
            Light::Directional { to_light, color, intensity } => json!({
                "type": "directional", "to_light": v3(*to_light), "color": v3(*color), "intensity": intensity
            }),
            Light::Point { position, color, intensity } => json!({
                "type": "point", "position": v3(*position), "color": v3(*color), "intensity": intensity
            }),
        })
        .collect();
    let bg = view.background;
    let mut doc = Map::new();
    doc.insert("groovers_scene".into(), json!(SCENE_VERSION));
    doc.insert("camera".into(), Value::Object(camera));
    doc.insert("lights".into(), Value::Array(lights));
    doc.insert("ambient".into(), v3(view.ambient));
    doc.insert("background".into(), json!([bg[0], bg[1], bg[2], bg[3]]));
    doc.insert(
        "render".into(),
        json!({
            "width": view.render.width,
            "height": view.render.height,
            "shadows": view.render.shadows,
            "antialias": match view.render.antialias {
                Antialias::None => json!(defaults::ANTIALIAS),
                Antialias::Supersample(n) => json!(n),
                Antialias::Auto => json!(defaults::ANTIALIAS_AUTO),
            },
        }),
    );
    doc
}

/// A mesh and its surface as the canonical `mesh` and `surface` values; `sources` says how
/// each path was given (missing entries: as points).
pub fn surface_to_json(mesh: &Mesh, s: &Surface, sources: &[PathSource]) -> (Value, Value) {
    let material_name = |i: usize| json!(s.materials[i].0);
    let materials: Map<String, Value> = s
        .materials
        .iter()
        .map(|(name, m)| {
            (name.clone(), json!({"diffuse": v3(m.diffuse), "specular": v3(m.specular), "shininess": m.shininess}))
        })
        .collect();
    let profiles: Map<String, Value> = s
        .profiles
        .iter()
        .map(|(name, p)| {
            let mut obj = Map::new();
            obj.insert(
                "points".into(),
                Value::Array(p.points.iter().map(|&q| v2(q)).collect()),
            );
            if p.facet_materials.iter().any(Option::is_some) {
                let facets = p
                    .facet_materials
                    .iter()
                    .map(|m| m.map_or(Value::Null, material_name))
                    .collect();
                obj.insert("facet_materials".into(), Value::Array(facets));
            }
            (name.clone(), Value::Object(obj))
        })
        .collect();
    let paths: Vec<Value> = s
        .paths
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let mut obj = Map::new();
            match sources.get(i).unwrap_or(&PathSource::Points) {
                PathSource::Points => {
                    obj.insert(
                        "points".into(),
                        Value::Array(p.points.iter().map(|&q| v2(q)).collect()),
                    );
                }
                PathSource::Svg { d, tolerance } => {
                    obj.insert("d".into(), json!(d));
                    obj.insert("tolerance".into(), json!(tolerance));
                }
                PathSource::Curve { subpath, tolerance } => {
                    obj.insert("curve".into(), curve_to_json(subpath));
                    obj.insert("tolerance".into(), json!(tolerance));
                }
            }
            obj.insert("profile".into(), json!(s.profiles[p.profile].0));
            obj.insert("material".into(), json!(s.materials[p.material].0));
            obj.insert("closed".into(), json!(p.closed));
            obj.insert(
                "cap".into(),
                json!(match p.cap {
                    Cap::Round => "round",
                    Cap::Butt => "butt",
                }),
            );
            if !p.perturb.is_none() {
                obj.insert("perturb".into(), perturb_to_json(&p.perturb));
            }
            Value::Object(obj)
        })
        .collect();
    let grid = match s.grid {
        GridSpec::Auto => json!("auto"),
        GridSpec::Fixed { nx, ny } => json!([nx, ny]),
    };
    // Built by moving the parts in: `json!` would copy them, and the paths may be many.
    let mut surface = Map::with_capacity(5);
    surface.insert(
        "base_material".into(),
        json!(s.materials[s.base_material].0),
    );
    surface.insert("materials".into(), Value::Object(materials));
    surface.insert("profiles".into(), Value::Object(profiles));
    surface.insert("paths".into(), Value::Array(paths));
    surface.insert("grid".into(), grid);
    (mesh_to_json(mesh), Value::Object(surface))
}

/// A mesh as the file writes it, every default written out.
fn mesh_to_json(mesh: &Mesh) -> Value {
    match mesh {
        Mesh::Plane { size } => json!({"type": "plane", "size": v2(*size)}),
        Mesh::Box { size } => json!({"type": "box", "size": v3(*size)}),
        Mesh::Sphere { radius, segments } => {
            json!({"type": "sphere", "radius": radius, "segments": segments})
        }
        Mesh::Cylinder {
            radius,
            height,
            segments,
        } => json!({"type": "cylinder", "radius": radius, "height": height, "segments": segments}),
        Mesh::File { path, uv_scale } => {
            json!({"type": "file", "path": path, "uv_scale": v2(*uv_scale)})
        }
    }
}

/// A path's `perturb` as the file writes it: the factors other than 1.
fn perturb_to_json(p: &Perturb) -> Value {
    let factor = |f: &Factor| match f {
        Factor::One => None,
        Factor::Linear { from, to } => Some(json!({"linear": [from, to]})),
        Factor::Sine {
            mean,
            amplitude,
            periods,
            phase,
        } => Some(json!({"sine": {
            "mean": mean, "amplitude": amplitude, "periods": periods, "phase": phase
        }})),
        Factor::Poly(c) => Some(json!({ "poly": c })),
    };
    let mut obj = Map::new();
    for (key, f) in [("width", &p.width), ("depth", &p.depth)] {
        if let Some(v) = factor(f) {
            obj.insert(key.into(), v);
        }
    }
    Value::Object(obj)
}

/// A `curve` path's segments as the scene file writes them (docs/scene-format.md, "curve").
fn curve_to_json(subpath: &Subpath) -> Value {
    let segments: Vec<Value> = subpath
        .commands
        .iter()
        .map(|located| match located.command {
            Command::LineTo(p) => json!({ "line": v2(p) }),
            Command::CubicTo { c1, c2, to } => json!({ "cubic": [v2(c1), v2(c2), v2(to)] }),
            Command::QuadTo { c, to } => json!({ "quadratic": [v2(c), v2(to)] }),
            Command::ArcAbout {
                center, sweep_deg, ..
            } => {
                json!({ "arc": { "center": v2(center), "sweep_deg": sweep_deg } })
            }
            // The curve parser makes no other command.
            Command::MoveTo(_) | Command::ArcTo { .. } | Command::Close => {
                unreachable!("a curve's segments are lines, Béziers and arcs about a centre")
            }
        })
        .collect();
    json!({ "start": v2(subpath.start), "segments": segments })
}
