"""Scene validation: one test per error, each checking that a SceneError is raised, that its
message starts with the exact field path ("FIELD.PATH: problem"), and that it names the
problem. No GPU needed.

The scenes are docs/scene-format.md's example with two more paths (so that path indices are seen to be
counted), broken in one place each.
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from conftest import DESIGN_EXAMPLE

import groovers
from groovers import Camera, Material, Path, Profile, Scene, SceneError, Surface
from groovers import _native

Mutation = Callable[[dict[str, Any]], None]

_STEP = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def _steps(path: str) -> list[str | int]:
    return [key if key else int(index) for key, index in _STEP.findall(path)]


def _parent(d: Any, path: str) -> tuple[Any, str | int]:
    steps = _steps(path)
    for step in steps[:-1]:
        d = d[step]
    return d, steps[-1]


def at(path: str, value: Any) -> Mutation:
    """A mutation setting `path` (e.g. "surface.paths[2].points") to `value`."""

    def mutate(d: dict[str, Any]) -> None:
        parent, last = _parent(d, path)
        parent[last] = copy.deepcopy(value)

    return mutate


def drop(path: str) -> Mutation:
    """A mutation removing the key at `path`."""

    def mutate(d: dict[str, Any]) -> None:
        parent, last = _parent(d, path)
        del parent[last]

    return mutate


def base() -> dict[str, Any]:
    d = copy.deepcopy(DESIGN_EXAMPLE)
    d["surface"]["paths"] += [
        {"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v"},
        {"points": [[0.2, 0.9], [0.5, 0.8], [0.8, 0.9]], "profile": "v", "material": "stone"},
    ]
    return d


def expect_error(scene: dict[str, Any] | str, path: str, *problem: str) -> str:
    """Load `scene` (dict or JSON text); check the SceneError's path and problem; return the
    message."""
    with pytest.raises(SceneError) as info:
        if isinstance(scene, str):
            Scene.from_json(scene)
        else:
            Scene.from_dict(scene)
    error = info.value
    assert isinstance(error, ValueError) and isinstance(error, groovers.GrooversError)
    message = str(error)
    assert message.startswith(f"{path}: "), f"expected the path {path!r} first, got: {message}"
    detail = message[len(path) + 2 :]
    for pattern in problem:
        assert re.search(pattern, detail, re.IGNORECASE), (
            f"expected the problem to match {pattern!r}, got: {message}"
        )
    return message


def test_the_base_scene_is_valid() -> None:
    Scene.from_dict(base())


POSITIVE = r"positive|> ?0|greater than (0|zero)|between 1 and"
MISSING = r"missing|required"
WHOLE = r"whole number|integer"
BOOL = r"true or false|bool"
FOV = r"\(0, 180\)"
X_ORDER = r"first point's x .* less than the last point's x|x_first"


def case(id: str, mutations: Mutation | list[Mutation], path: str, *problem: str) -> Any:
    ms = mutations if isinstance(mutations, list) else [mutations]
    return pytest.param(ms, path, problem, id=id)


CASES = [
    # -- unknown keys ---------------------------------------------------------------------
    case("unknown-top-level-key", at("colour", [1, 0, 0]), "colour", "unknown"),
    case("unknown-camera-key", at("camera.fov", 30), "camera.fov", "unknown"),
    case("unknown-light-key", at("lights[1].radius", 0.1), "lights[1].radius", "unknown"),
    case("unknown-mesh-key", at("mesh.radius", 1), "mesh.radius", "unknown"),
    case("unknown-material-key", at("surface.materials.stone.gloss", 1),
         "surface.materials.stone.gloss", "unknown"),
    case("unknown-profile-key", at("surface.profiles.v.width", 1),
         "surface.profiles.v.width", "unknown"),
    case("unknown-path-key", at("surface.paths[2].width", 0.1),
         "surface.paths[2].width", "unknown"),
    case("unknown-surface-key", at("surface.height_scale", 2), "surface.height_scale", "unknown"),
    case("unknown-render-key", at("render.samples", 4), "render.samples", "unknown"),
    # -- missing keys ---------------------------------------------------------------------
    case("missing-version", drop("groovers_scene"), "groovers_scene", MISSING),
    case("missing-camera", drop("camera"), "camera", MISSING),
    case("missing-camera-eye", drop("camera.eye"), "camera.eye", MISSING),
    case("missing-surface", drop("surface"), "surface", MISSING),
    case("missing-base-material", drop("surface.base_material"), "surface.base_material", MISSING),
    case("missing-diffuse", drop("surface.materials.groove.diffuse"),
         "surface.materials.groove.diffuse", MISSING),
    case("missing-path-profile", drop("surface.paths[2].profile"),
         "surface.paths[2].profile", MISSING),
    case("missing-light-type", drop("lights[1].type"), "lights[1].type", MISSING),
    case("orthographic-without-height",
         [at("camera.projection", "orthographic"), drop("camera.fov_y_deg")],
         "camera.ortho_height", MISSING),
    case("missing-projection", drop("camera.projection"), "camera.projection", MISSING),
    case("perspective-without-fov", drop("camera.fov_y_deg"), "camera.fov_y_deg", MISSING),
    case("orthographic-with-fov",
         [at("camera.projection", "orthographic"), at("camera.ortho_height", 1.0)],
         "camera.fov_y_deg", "perspective"),
    case("perspective-with-ortho-height", at("camera.ortho_height", 1.0),
         "camera.ortho_height", "orthographic"),
    case("missing-mesh", drop("mesh"), "mesh", MISSING),
    # -- wrong types ----------------------------------------------------------------------
    case("vector-as-string", at("camera.eye", "up"), "camera.eye", "expected"),
    case("vector-too-short", at("camera.eye", [1, 2]), "camera.eye", r"\[x, y, z\]"),
    case("colour-too-long", at("ambient", [0.1, 0.1, 0.1, 0.1]), "ambient", r"\[r, g, b\]"),
    case("colour-negative", at("surface.materials.stone.diffuse", [0.5, -0.1, 0.5]),
         "surface.materials.stone.diffuse", r"≥ ?0|negative"),
    case("alpha-above-one", at("background", [0, 0, 0, 1.5]), "background", "alpha"),
    case("intensity-negative", at("lights[1].intensity", -1), "lights[1].intensity", r"≥ ?0|negative"),
    case("number-as-string", at("lights[0].intensity", "bright"), "lights[0].intensity", "number"),
    case("width-not-integer", at("render.width", 64.5), "render.width", WHOLE),
    case("width-as-float", at("render.width", 64.0), "render.width", WHOLE),
    case("width-as-bool", at("render.width", True), "render.width", WHOLE),
    case("width-too-large", at("render.width", 16385), "render.width", "16384"),
    case("shadows-not-bool", at("render.shadows", "yes"), "render.shadows", BOOL),
    case("closed-not-bool", at("surface.paths[2].closed", 1), "surface.paths[2].closed", BOOL),
    case("materials-not-object", at("surface.materials", []), "surface.materials", "expected"),
    case("lights-not-list", at("lights", {}), "lights", "expected"),
    case("point-not-pair", at("surface.paths[2].points[1]", [0.5]),
         "surface.paths[2].points[1]", r"\[x, y\]"),
    case("point-of-strings", at("surface.paths[2].points[1]", ["a", "b"]),
         "surface.paths[2].points[1][0]", "number"),
    case("profile-name-not-string", at("surface.paths[2].profile", 3),
         "surface.paths[2].profile", "string"),
    case("version-as-string", at("groovers_scene", "1"), "groovers_scene", "expected|integer|version"),
    case("unknown-projection", at("camera.projection", "fisheye"), "camera.projection", "fisheye"),
    case("unknown-light-type", at("lights[0].type", "spot"), "lights[0].type", "spot"),
    case("unknown-cap", at("surface.paths[2].cap", "square"), "surface.paths[2].cap", "square"),
    case("unknown-antialias", at("render.antialias", "bogus"), "render.antialias", "bogus"),
    case("grid-word", at("surface.grid", "fine"), "surface.grid", "fine|auto"),
    case("grid-zero", at("surface.grid", [0, 4]), "surface.grid[0]", POSITIVE),
    case("grid-three-numbers", at("surface.grid", [4, 4, 4]), "surface.grid", r"\[nx, ny\]"),
    case("too-many-lights", at("lights", [{"type": "point", "position": [0, 0, 1]}] * 9), "lights",
         r"\b8\b"),
    # -- profiles -------------------------------------------------------------------------
    case("profile-starts-off-zero",
         at("surface.profiles.v.points", [[-0.02, 0.01], [0, -0.015], [0.02, 0]]),
         "surface.profiles.v.points[0]", r"must start and end on y = 0"),
    case("profile-ends-off-zero",
         at("surface.profiles.v.points", [[-0.02, 0], [0, -0.015], [0.02, -0.001]]),
         "surface.profiles.v.points[2]", r"must start and end on y = 0"),
    case("profile-crosses-itself",
         at("surface.profiles.v.points", [[-0.02, 0], [0.01, -0.02], [-0.01, -0.02], [0.02, 0]]),
         "surface.profiles.v.points", "cross"),
    case("profile-reversed",
         at("surface.profiles.v.points", [[0.02, 0], [0, -0.015], [-0.02, 0]]),
         "surface.profiles.v.points", X_ORDER),
    case("profile-ends-where-it-starts",
         at("surface.profiles.v.points", [[0, 0], [0.01, -0.015], [0, 0]]),
         "surface.profiles.v.points", X_ORDER),
    case("profile-one-point", at("surface.profiles.v.points", [[0, 0]]),
         "surface.profiles.v.points", r"\b3\b"),
    case("profile-flat", at("surface.profiles.v.points", [[-0.02, 0], [0, 0], [0.02, 0]]),
         "surface.profiles.v.points", "y = 0"),
    case("profile-repeated-point",
         at("surface.profiles.v.points", [[-0.02, 0], [0, -0.015], [0, -0.015], [0.02, 0]]),
         "surface.profiles.v.points[2]", r"zero.length|repeats"),
    # -- paths ----------------------------------------------------------------------------
    case("path-no-points", at("surface.paths[2].points", []), "surface.paths[2].points", r"\b2\b"),
    case("path-one-point", at("surface.paths[2].points", [[0.5, 0.5]]),
         "surface.paths[2].points", r"\b2\b"),
    case("path-one-point-after-duplicates",
         at("surface.paths[2].points", [[0.5, 0.5], [0.5, 0.5], [0.5, 0.5]]),
         "surface.paths[2].points", r"\b2\b"),
    case("path-closed-two-points-after-duplicates",
         [at("surface.paths[2].points", [[0.2, 0.5], [0.5, 0.5], [0.2, 0.5]]),
          at("surface.paths[2].closed", True)],
         "surface.paths[2].points", r"\b3\b"),
    case("path-zero-length-segment",
         at("surface.paths[2].points", [[0.2, 0.9], [0.2 + 1e-9, 0.9], [0.8, 0.9]]),
         "surface.paths[2].points[1]", r"zero.length"),
    case("path-zero-length-closing-segment",
         [at("surface.paths[2].points", [[0.2, 0.9], [0.5, 0.8], [0.8, 0.9], [0.2, 0.9 + 1e-9]]),
          at("surface.paths[2].closed", True)],
         "surface.paths[2].points[0]", r"zero.length"),
    # -- names ----------------------------------------------------------------------------
    case("unknown-profile", at("surface.paths[2].profile", "w"),
         "surface.paths[2].profile", "unknown profile", '"w"'),
    case("unknown-path-material", at("surface.paths[2].material", "gold"),
         "surface.paths[2].material", "unknown material", '"gold"'),
    case("unknown-base-material", at("surface.base_material", "marble"),
         "surface.base_material", "unknown material", '"marble"'),
    case("unknown-facet-material", at("surface.profiles.v.facet_materials", [None, "rust"]),
         "surface.profiles.v.facet_materials[1]", "unknown material", '"rust"'),
    case("no-materials", [at("surface.materials", {}), at("surface.paths", [])],
         "surface.materials", "at least one"),
    case("facet-materials-too-many", at("surface.profiles.v.facet_materials", ["groove", None, None]),
         "surface.profiles.v.facet_materials", r"\b2\b"),
    case("facet-materials-too-few", at("surface.profiles.v.facet_materials", ["groove"]),
         "surface.profiles.v.facet_materials", r"\b2\b"),
    # -- sizes ----------------------------------------------------------------------------
    case("mesh-size-zero", at("mesh.size", [0, 1]), "mesh.size", POSITIVE),
    case("mesh-size-negative", at("mesh.size", [1, -1]), "mesh.size", POSITIVE),
    case("render-width-zero", at("render.width", 0), "render.width", r"between 1 and"),
    case("render-height-negative", at("render.height", -5), "render.height", POSITIVE),
    case("fov-zero", at("camera.fov_y_deg", 0), "camera.fov_y_deg", FOV),
    case("fov-negative", at("camera.fov_y_deg", -10), "camera.fov_y_deg", FOV),
    case("fov-180", at("camera.fov_y_deg", 180), "camera.fov_y_deg", "180"),
    case("ortho-height-zero",
         [at("camera.projection", "orthographic"), drop("camera.fov_y_deg"),
          at("camera.ortho_height", 0)],
         "camera.ortho_height", POSITIVE),
    case("shininess-negative", at("surface.materials.groove.shininess", -1),
         "surface.materials.groove.shininess", r"negative|>= ?0|≥ ?0|at least 0"),
    # -- zero and parallel vectors --------------------------------------------------------
    case("to-light-zero", at("lights[0].to_light", [0, 0, 0]), "lights[0].to_light", "zero"),
    case("camera-up-zero", at("camera.up", [0, 0, 0]), "camera.up", "zero"),
    case("camera-up-parallel",
         [at("camera.eye", [0.5, 0.5, 1]), at("camera.target", [0.5, 0.5, 0])],
         "camera.up", "parallel"),
    case("camera-eye-is-target", at("camera.target", [0.5, -0.6, 0.8]), "camera.target", "eye"),
    # -- meshes ---------------------------------------------------------------------------
    case("mesh-box-size-zero", at("mesh", {"type": "box", "size": [1, 0, 1]}), "mesh.size",
         POSITIVE),
    case("mesh-box-size-two", at("mesh", {"type": "box", "size": [1, 1]}), "mesh.size",
         r"\[x, y, z\]"),
    case("mesh-sphere-radius-zero", at("mesh", {"type": "sphere", "radius": 0}), "mesh.radius",
         POSITIVE),
    case("mesh-sphere-segments-few", at("mesh", {"type": "sphere", "segments": [2, 8]}),
         "mesh.segments[0]", r"at least 3"),
    case("mesh-sphere-segments-along", at("mesh", {"type": "sphere", "segments": [8, 1]}),
         "mesh.segments[1]", r"at least 2"),
    case("mesh-sphere-segments-huge", at("mesh", {"type": "sphere", "segments": [8, 5000]}),
         "mesh.segments[1]", r"4096"),
    case("mesh-sphere-segments-fraction", at("mesh", {"type": "sphere", "segments": [8.5, 4]}),
         "mesh.segments[0]", r"whole number"),
    case("mesh-sphere-size", at("mesh", {"type": "sphere", "size": [1, 1]}), "mesh.size",
         "unknown key", "radius, segments"),
    case("mesh-cylinder-height-negative", at("mesh", {"type": "cylinder", "height": -1}),
         "mesh.height", POSITIVE),
    case("mesh-cylinder-segments-one", at("mesh", {"type": "cylinder", "segments": [16]}),
         "mesh.segments", r"\[around, along\]"),
    case("mesh-file-no-path", at("mesh", {"type": "file"}), "mesh.path", MISSING),
    case("mesh-file-empty-path", at("mesh", {"type": "file", "path": ""}), "mesh.path",
         "must name a file"),
    case("mesh-file-uv-scale", at("mesh", {"type": "file", "path": "m.glb", "uv_scale": [1, 0]}),
         "mesh.uv_scale", POSITIVE),
    case("mesh-unknown", at("mesh", {"type": "torus"}), "mesh.type", "torus"),
    # -- version --------------------------------------------------------------------------
    case("version-2", at("groovers_scene", 2), "groovers_scene", r"\b2\b", r"\b1\b"),
    case("version-0", at("groovers_scene", 0), "groovers_scene", r"\b0\b", r"\b1\b"),
]


@pytest.mark.parametrize(("mutations", "path", "problem"), CASES)
def test_invalid_scene(mutations: list[Mutation], path: str, problem: tuple[str, ...]) -> None:
    d = base()
    for mutate in mutations:
        mutate(d)
    expect_error(d, path, *problem)
    # The same error, from JSON text and from the core itself.
    expect_error(json.dumps(d), path, *problem)
    with pytest.raises(SceneError) as info:
        _native.normalize_scene(json.dumps(d))
    assert str(info.value).startswith(f"{path}: ")


# -------------------------------------------------------------------------------------------
# Non-finite numbers: JSON text cannot carry them (Python's json reads NaN and Infinity), dicts
# and builders can.
# -------------------------------------------------------------------------------------------


def _text_with(path: str, token: str) -> str:
    d = base()
    parent, last = _parent(d, path)
    parent[last] = "@@TOKEN@@"
    return json.dumps(d).replace('"@@TOKEN@@"', token)


@pytest.mark.parametrize(
    ("where", "token", "path", "shown"),
    [
        ("surface.paths[2].points[0][1]", "NaN", "surface.paths[2].points[0][1]", "NaN"),
        ("camera.fov_y_deg", "Infinity", "camera.fov_y_deg", "Infinity"),
        ("lights[0].intensity", "-Infinity", "lights[0].intensity", "-Infinity"),
        ("surface.profiles.v.points[1][0]", "NaN", "surface.profiles.v.points[1][0]", "NaN"),
        ("background[3]", "NaN", "background[3]", "NaN"),
    ],
)
def test_non_finite_numbers_in_json_text(where: str, token: str, path: str, shown: str) -> None:
    text = _text_with(where, token)
    message = expect_error(text, path, "finite")
    assert message == f"{path}: expected a finite number, got {shown}"
    # The core says the same of the raw text (Python's json is not in the way).
    with pytest.raises(SceneError) as info:
        _native.normalize_scene(text)
    assert str(info.value) == message


@pytest.mark.parametrize(
    ("where", "value", "path"),
    [
        ("surface.paths[2].points[0][1]", float("nan"), "surface.paths[2].points[0][1]"),
        ("surface.materials.stone.diffuse[0]", float("nan"), "surface.materials.stone.diffuse[0]"),
        ("lights[1].position[2]", float("inf"), "lights[1].position[2]"),
        ("camera.fov_y_deg", -float("inf"), "camera.fov_y_deg"),
        ("ambient[0]", np.float32("nan"), "ambient[0]"),
        ("mesh.size", np.array([1.0, np.inf]), "mesh.size[1]"),
    ],
)
def test_non_finite_numbers_in_dicts(where: str, value: Any, path: str) -> None:
    d = base()
    parent, last = _parent(d, where)
    parent[last] = value
    expect_error(d, path, "finite")


def test_non_finite_numbers_in_builders() -> None:
    with pytest.raises(SceneError) as info:
        Scene(
            Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0)),
            Surface(
                "stone",
                {"stone": Material((0.5, 0.5, 0.5))},
                {"v": Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
                [Path([(0.1, 0.5), (0.9, 0.5)], "v"), Path([(0.1, 0.1), (0.5, float("nan"))], "v")],
            ),
        )
    assert str(info.value) == "surface.paths[1].points[1][1]: expected a finite number, got NaN"


def test_the_core_reports_bad_json_text_without_crashing() -> None:
    for text in ("", "{", "[1, 2]", '{"groovers_scene": 1,}', "\u0000"):
        with pytest.raises(SceneError):
            _native.normalize_scene(text)


# -------------------------------------------------------------------------------------------
# Points that are fine
# -------------------------------------------------------------------------------------------


def test_consecutive_duplicate_points_are_dropped_not_errors() -> None:
    d = base()
    d["surface"]["paths"][2]["points"] = [[0.2, 0.9], [0.2, 0.9], [0.5, 0.8], [0.8, 0.9], [0.8, 0.9]]
    d["surface"]["paths"].append(
        {"points": [[0.3, 0.3], [0.6, 0.3], [0.45, 0.6], [0.3, 0.3]], "profile": "v", "closed": True}
    )
    Scene.from_dict(d)


# -------------------------------------------------------------------------------------------
# JSON and Python-level problems
# -------------------------------------------------------------------------------------------


def test_text_that_is_not_json() -> None:
    with pytest.raises(SceneError) as info:
        Scene.from_json('{"groovers_scene": 1,\n "camera": }')
    assert str(info.value).startswith("not valid JSON: ") and "line 2" in str(info.value)


def test_json_that_is_not_an_object() -> None:
    with pytest.raises(SceneError) as info:
        Scene.from_json(b"[1, 2, 3]")
    assert str(info.value) == "expected an object, got an array of 3 items"


def test_duplicate_keys_in_json_text() -> None:
    text = json.dumps(base()).replace('"groove": {', '"stone": {')
    expect_error(text, "surface.materials.stone", "duplicate")


def test_values_that_are_not_json_data() -> None:
    d = base()
    d["camera"]["eye"] = {0.5, -0.6, 0.8}
    expect_error(d, "camera.eye", "JSON data")


def test_keys_that_are_not_strings() -> None:
    d = base()
    d["surface"]["materials"][3] = {"diffuse": [1, 1, 1]}
    expect_error(d, "surface.materials", "keys must be strings")


def test_errors_name_the_field_for_builder_scenes_too() -> None:
    with pytest.raises(SceneError) as info:
        Scene(
            Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0)),
            Surface("stone", {"stone": Material((0.5, 0.5, 0.5))},
                    {"v": Profile([(-0.02, 0), (0, -0.015), (0.02, 0)], facet_materials=["x", None])}),
        )
    assert str(info.value).startswith("surface.profiles.v.facet_materials[0]: ")
