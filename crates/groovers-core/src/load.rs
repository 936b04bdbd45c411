//! Scenes from their documents, validated whole: every field ([`crate::scene`]'s parser), then
//! the resource limits of baking them ([`crate::limits`]), so that a scene too large to bake is
//! refused before any work.
//!
//! The limits need the geometry and the bake's layout, which need the scene's types: checking
//! them here, above both, keeps the scene module free of them.

use crate::error::SceneResult;
use crate::limits::check_bake;
use crate::scene::{
    Mesh, PathSource, Scene, Surface, parse_fields_json, parse_fields_value,
    parse_surface_fields_value,
};
use serde_json::Value;

/// Parses and validates a scene file's text (docs/scene-format.md), limits included.
pub fn parse_scene_json(text: &str) -> SceneResult<Scene> {
    checked(parse_fields_json(text)?)
}

/// Validates an already parsed scene document, limits included.
pub fn parse_scene_value(value: &Value) -> SceneResult<Scene> {
    checked(parse_fields_value(value)?)
}

/// Validates a document of a scene's `mesh` and `surface` alone, limits included: what a
/// surface needs to be baked, checked once whatever view it is later seen with.
pub fn parse_surface_value(value: &Value) -> SceneResult<(Mesh, Surface, Vec<PathSource>)> {
    let (mesh, surface, sources) = parse_surface_fields_value(value)?;
    check_bake(&surface, &mesh)?;
    Ok((mesh, surface, sources))
}

fn checked(scene: Scene) -> SceneResult<Scene> {
    check_bake(&scene.surface, &scene.mesh)?;
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{surface_to_json, view_to_json};
    use serde_json::json;

    fn doc() -> Value {
        json!({
            "groovers_scene": 1,
            "camera": {"eye": [0.5, -0.6, 0.8], "target": [0.5, 0.5, 0.0],
                       "projection": "perspective", "fov_y_deg": 40},
            "mesh": {"type": "plane", "size": [2, 1]},
            "surface": {
                "base_material": "stone",
                "materials": {"stone": {"diffuse": [0.6, 0.55, 0.5]}},
                "profiles": {"v": {"points": [[-0.02, 0], [0, -0.015], [0.02, 0]]}},
                "paths": [{"points": [[0.1, 0.2], [0.9, 0.8]], "profile": "v"},
                          {"d": "M 0.1 0.5 Q 0.5 0.9 0.9 0.5", "profile": "v"}]
            }
        })
    }

    #[test]
    fn a_surface_alone_validates_as_in_its_scene() {
        let d = doc();
        let scene = parse_scene_value(&d).unwrap();
        let alone = json!({"mesh": d["mesh"], "surface": d["surface"]});
        let (mesh, surface, sources) = parse_surface_value(&alone).unwrap();
        assert_eq!(
            (&mesh, &surface, &sources),
            (&scene.mesh, &scene.surface, &scene.path_sources)
        );
        // The canonical form of the parts is the canonical form of the whole.
        let whole = crate::scene_to_json(&scene);
        let (m, s) = surface_to_json(&mesh, &surface, &sources);
        assert_eq!((&whole["mesh"], &whole["surface"]), (&m, &s));
        let view = view_to_json(&scene.view());
        for key in ["camera", "lights", "ambient", "background", "render"] {
            assert_eq!(whole[key], view[key], "{key}");
        }
        let mut bad = alone.clone();
        bad["surface"]["paths"][1]["profile"] = json!("w");
        assert!(
            parse_surface_value(&bad)
                .unwrap_err()
                .to_string()
                .starts_with("surface.paths[1].profile: unknown profile")
        );
    }
}
