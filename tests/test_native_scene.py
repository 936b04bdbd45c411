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


# -------------------------------------------------------------------------------------------
# The parts wrap native parts (issue 8, item 1)
# -------------------------------------------------------------------------------------------

def _parts() -> list[Any]:
    return [
        Material((0.6, 0.55, 0.5), specular=(0.1, 0.1, 0.1), shininess=8),
        Profile([(-0.02, 0), (0, -0.015), (0.02, 0)], facet_materials=["rust", None]),
        Path([(0.1, 0.2), (0.9, 0.8)], "v", "groove", cap="butt", tolerance=0.001,
             perturb={"width": {"linear": [1, 0]}}),
        Path.cubic((0.1, 0.5), [((0.3, 0.9), (0.7, 0.1), (0.9, 0.5))], "v"),
        Camera((0.5, -0.6, 0.8), (0.5, 0.5, 0), projection="orthographic", ortho_height=1.5),
        groovers.DirectionalLight((0, 0, 2), color=(1, 0.9, 0.8), intensity=2),
        groovers.PointLight((0.2, 0.2, 1.0), intensity=1.5),
    ]


@pytest.mark.parametrize("part", _parts(), ids=lambda p: type(p).__name__)
def test_each_part_holds_its_native_part(part: Any) -> None:
    native = part._native
    assert type(native) is getattr(_native, type(part).__name__)
    assert part.to_dict() == native.to_dict()
    for field in dataclasses.fields(part):
        assert getattr(part, field.name) == getattr(native, field.name)
    # Dataclasses still: replace makes a new part of the fields, changed and not.
    assert dataclasses.replace(part) == part
    assert dataclasses.asdict(part) == {f.name: getattr(part, f.name)
                                        for f in dataclasses.fields(part)}
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        part.nothing  # noqa: B018
    # Immutable, compared and hashed by value, and copied and pickled through its fields.
    with pytest.raises(dataclasses.FrozenInstanceError):
        part.color = (0, 0, 0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        del part._native
    import pickle

    for twin in (copy.copy(part), copy.deepcopy(part), pickle.loads(pickle.dumps(part))):
        assert twin == part and hash(twin) == hash(part) and twin._native is not native
    assert repr(part).startswith(f"{type(part).__name__}(")
    assert eval(repr(part), vars(groovers)) == part


def test_parts_compare_by_every_field() -> None:
    moved = dataclasses.replace(Path([(0, 0), (1, 1)], "v"), material="rust", cap="butt")
    assert moved == Path([(0, 0), (1, 1)], "v", "rust", cap="butt")
    assert dataclasses.replace(Material((1, 1, 1)), shininess=4).shininess == 4.0
    assert Material((0.5, 0.5, 0.5)) != Material((0.5, 0.5, 0.5), shininess=2)
    assert Material((0.5, 0.5, 0.5)) != Camera((0, 0, 1), (1, 1, 0))
    assert Path([(0, 0), (1, 1)], "v") != Path([(0, 0), (1, 1)], "v", "stone")
    assert Path([(0, 0), (1, 1)], "v", perturb={"depth": {"linear": [1, 0]}}) != Path(
        [(0, 0), (1, 1)], "v", perturb={"depth": {"linear": [1, 0.5]}})
    assert {Path([(0, 0), (1, 1)], "v"), Path([(0.0, 0.0), (1.0, 1.0)], "v")} == {
        Path([(0, 0), (1, 1)], "v")}
    assert hash(Material((0.0, 0, 0))) == hash(Material((-0.0, 0, 0)))
    # A part keeps its own copy of the plain data it was given.
    perturb = {"width": {"linear": [1, 0]}}
    path = Path([(0, 0), (1, 1)], "v", perturb=perturb)
    perturb["width"]["linear"][0] = 5
    assert path.perturb == {"width": {"linear": [1, 0]}}
    got = path.perturb
    assert got is not None
    got["width"] = None
    assert path.perturb == {"width": {"linear": [1, 0]}}


def test_a_scene_of_plain_parts_is_validated_from_the_parts(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # The core reads the native parts: the Python walk of the document is not needed.
    def walked(self: Scene) -> None:
        raise AssertionError("the scene was walked in Python")

    monkeypatch.setattr(Scene, "_validate_plain", walked)
    built = Scene(Camera((0.5, -0.6, 0.8), (0.5, 0.5, 0), fov_y_deg=40),
                  Surface("stone", {"stone": Material((0.6, 0.55, 0.5))},
                          {"v": Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
                          [Path([(0.1, 0.2), (0.9, 0.8)], "v"),
                           Path(None, "v", cap="butt", d="M 0.1 0.5 Q 0.5 0.9 0.9 0.5")]))
    loaded = Scene.from_dict(grooved())
    assert Scene.from_dict(built.to_dict()) == loaded  # loaded: defaults filled in
    # A loaded surface's paths are native parts made by the core, equal to the builders'.
    assert [type(p._native) for p in loaded.surface.paths] == [_native.Path, _native.Path]
    assert loaded.surface.paths[0] == Path([(0.1, 0.2), (0.9, 0.8)], "v", "stone")
    with pytest.raises(SceneError, match=r"^surface\.paths\[2\]\.profile: unknown profile"):
        Scene(built.camera, dataclasses.replace(
            built.surface, paths=[*built.surface.paths, Path([(0.1, 0.2), (0.9, 0.8)], "w")]))


def test_a_part_holding_what_is_not_plain_is_named_by_the_python_walk() -> None:
    surface = Surface("stone", {"stone": Material((0.6, 0.55, 0.5))},
                      {"v": Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
                      [Path([(0.1, 0.2), (0.9, 0.8)], "v",
                            perturb={"width": {"linear": [1, math.inf]}})])
    with pytest.raises(SceneError, match=r"^surface\.paths\[0\]\.perturb\.width\.linear\[1\]: "
                                         r"expected a finite number, got Infinity$"):
        Scene(Camera((0.5, -0.6, 0.8), (0.5, 0.5, 0)), surface)
    assert math.isinf(surface.paths[0].to_dict()["perturb"]["width"]["linear"][1])
    with pytest.raises(SceneError, match=r"^lights\[0\]\.intensity: expected a finite number"):
        Scene(Camera((0.5, -0.6, 0.8), (0.5, 0.5, 0)), surface,
              [groovers.DirectionalLight((0, 0, 1), intensity=math.nan)])
