"""The native scene (issue 8, item 1): a Scene holds the validated native scene, a Surface the
native surface that owns its bake; JSON only at the edges; defaults from the core."""

from __future__ import annotations

import copy
import dataclasses
import inspect
import json
import math
from typing import Any

import pytest

import groovers
from conftest import render_module
from groovers import Camera, Material, Path, Profile, Scene, SceneError, Surface, _native


def grooved() -> dict[str, Any]:
    return {
        "groovers_scene": 1,
        "camera": {"eye": [0.5, -0.6, 0.8], "target": [0.5, 0.5, 0.0],
                   "projection": "perspective", "fov_y_deg": 40},
        "mesh": {"type": "plane"},
        "surface": {
            "base_material": "stone",
            "materials": {"stone": {"diffuse": [0.6, 0.55, 0.5]}},
            "profiles": {"v": {"points": [[-0.02, 0], [0, -0.015], [0.02, 0]]}},
            "paths": [{"points": [[0.1, 0.2], [0.9, 0.8]], "profile": "v"},
                      {"d": "M 0.1 0.5 Q 0.5 0.9 0.9 0.5", "profile": "v", "cap": "butt"}],
        },
    }


def test_a_camera_only_change_keeps_the_native_surface_and_its_bake() -> None:
    scene = Scene.from_dict(grooved())
    baked = render_module._baked(scene)
    moved = dataclasses.replace(scene, camera=Camera((0.5, -0.5, 1), (0.5, 0.5, 0)))
    assert moved._native is not scene._native
    assert moved._native.surface.id == scene._native.surface.id
    assert render_module._baked(moved) is baked
    # Another mesh is another native surface, validated and baked on its own.
    wide = dataclasses.replace(scene, mesh=groovers.Plane((2, 1)))
    assert wide._native.surface.id != scene._native.surface.id


def test_a_loaded_surface_makes_its_paths_on_first_read() -> None:
    text = json.dumps(grooved())
    scene = Scene.from_json(text)
    assert "paths" not in vars(scene.surface)
    before = scene.to_dict()
    paths = scene.surface.paths
    assert [type(p) for p in paths] == [Path, Path]
    assert paths[1].d == "M 0.1 0.5 Q 0.5 0.9 0.9 0.5" and paths[1].cap == "butt"
    assert paths[0].material == "stone" and paths[1].tolerance == pytest.approx(0.01)
    assert scene.to_dict() == before == Scene.from_dict(grooved()).to_dict()
    assert Scene.from_json(text) == scene


def test_from_json_reports_what_only_the_python_reader_sees() -> None:
    text = json.dumps(grooved()).replace('"mesh": {"type": "plane"}',
                                         '"mesh": {"type": "plane", "type": "plane"}')
    with pytest.raises(SceneError, match=r"^mesh\.type: duplicate key$"):
        Scene.from_json(text)
    text = json.dumps(grooved()).replace('"fov_y_deg": 40', '"fov_y_deg": NaN')
    with pytest.raises(SceneError, match=r"^camera\.fov_y_deg: expected a finite number, got NaN$"):
        Scene.from_json(text)
    with pytest.raises(SceneError, match=r"^not valid JSON: "):
        Scene.from_json('{"groovers_scene": 1,')


def test_view_errors_on_a_validated_surface_name_their_field() -> None:
    scene = Scene.from_dict(grooved())
    with pytest.raises(SceneError, match=r"^camera\.eye\[2\]: expected a finite number, got NaN$"):
        dataclasses.replace(scene, camera=Camera((0.5, -0.5, math.nan), (0.5, 0.5, 0)))
    with pytest.raises(SceneError, match=r"^camera\.target: must differ"):
        dataclasses.replace(scene, camera=Camera((0.5, 0.5, 1), (0.5, 0.5, 1)))
    with pytest.raises(SceneError, match=r"^lights\[0\]\.to_light: must not be the zero vector"):
        dataclasses.replace(scene, lights=[groovers.DirectionalLight((0, 0, 0))])


def test_a_surface_error_comes_before_a_view_error_as_in_a_whole_scene() -> None:
    d = grooved()
    d["surface"]["paths"][0]["profile"] = "w"
    d["camera"]["target"] = d["camera"]["eye"]
    with pytest.raises(SceneError) as whole:
        Scene.from_dict(copy.deepcopy(d))
    surface = Surface("stone", {"stone": Material((0.6, 0.55, 0.5))},
                      {"v": Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
                      [Path([(0.1, 0.2), (0.9, 0.8)], "w")])
    with pytest.raises(SceneError) as built:
        Scene(Camera((0.5, -0.6, 0.8), (0.5, -0.6, 0.8)), surface)
    assert str(whole.value) == str(built.value)
    assert str(built.value).startswith("surface.paths[0].profile: unknown profile")


def test_defaults_are_the_cores() -> None:
    d = _native.defaults()
    assert d["render"] == {"width": 640, "height": 480, "shadows": True, "antialias": "none"}
    sig = inspect.signature(Material)
    assert sig.parameters["shininess"].default == d["material"]["shininess"]
    assert inspect.signature(Camera).parameters["up"].default == d["camera"]["up"]
    assert inspect.signature(groovers.Plane).parameters["size"].default == d["plane"]["size"]
    # What the core fills in for a minimal scene is what the builders default to.
    loaded = Scene.from_dict(grooved())
    assert loaded.render == groovers.RenderSettings()
    assert (loaded.ambient, loaded.background) == (d["scene"]["ambient"], d["scene"]["background"])
    assert loaded.surface.materials["stone"] == Material((0.6, 0.55, 0.5))
