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
