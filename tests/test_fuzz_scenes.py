"""Property-based tests over the scene schema (issue 14), with hypothesis.

- Random valid scenes (planes, cameras, lights, V / square / ridge profiles, open and closed
  paths with either cap) render with finite AOVs, hit flags that agree across position,
  normal, material and depth, positive depths, and unit normals.
- Mutations of valid scenes (a key removed, an unknown key added, a value replaced by one of
  another type, a non-finite, huge or out-of-range number, a lone surrogate, deep nesting)
  are either accepted or raise SceneError naming a field of the scene, never another
  exception.

Bounded for CI: a fixed number of examples, no deadline, 24 x 18 images.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import groovers
from conftest import DESIGN_EXAMPLE

RENDER_EXAMPLES = 40
MUTATION_EXAMPLES = 400

_unit = st.floats(0.05, 0.95)


@st.composite
def profiles(draw: st.DrawFn) -> dict[str, Any]:
    w = draw(st.floats(0.01, 0.08))
    h = draw(st.floats(0.005, 0.06))
    kind = draw(st.sampled_from(["v", "square", "ridge"]))
    if kind == "v":
        points = [[-w, 0], [0, -h], [w, 0]]
    elif kind == "square":
        points = [[-w, 0], [-w, -h], [w, -h], [w, 0]]
    else:
        points = [[-w, 0], [-w / 2, h], [w / 2, h], [w, 0]]
    return {"points": points}


@st.composite
def scenes(draw: st.DrawFn) -> dict[str, Any]:
    sx = draw(st.floats(0.3, 3.0))
    sy = sx * draw(st.floats(0.5, 2.0))
    names = [f"p{k}" for k in range(draw(st.integers(1, 3)))]
    paths = []
    for _ in range(draw(st.integers(0, 4))):
        n = draw(st.integers(2, 4))
        points = [[draw(_unit) * sx, draw(_unit) * sy] for _ in range(n)]
        closed = n >= 3 and draw(st.booleans())
        paths.append({"points": points, "profile": draw(st.sampled_from(names)),
                      "material": draw(st.sampled_from(["stone", "groove"])), "closed": closed,
                      "cap": draw(st.sampled_from(["round", "butt"]))})
    target = [draw(_unit) * sx, draw(_unit) * sy, 0.0]
    eye = [target[0] + draw(st.floats(-2, 2)) * sx, target[1] + draw(st.floats(-2, 2)) * sy,
           draw(st.floats(0.1, 3.0)) * max(sx, sy)]
    if draw(st.booleans()):
        camera: dict[str, Any] = {"projection": "perspective", "fov_y_deg": draw(st.floats(10, 90))}
    else:
        camera = {"projection": "orthographic", "ortho_height": draw(st.floats(0.2, 3.0)) * sx}
    camera.update(eye=eye, target=target, up=[0.0, 1.0, 0.3])
    lights = [{"type": "directional", "to_light": [draw(st.floats(-1, 1)), draw(st.floats(-1, 1)),
                                                    draw(st.floats(0.1, 1))]}
              for _ in range(draw(st.integers(0, 2)))]
    return {
        "groovers_scene": 1,
        "camera": camera,
        "lights": lights,
        "ambient": [0.1, 0.1, 0.1],
        "mesh": {"type": "plane", "size": [sx, sy]},
        "surface": {
            "base_material": "stone",
            "materials": copy.deepcopy(DESIGN_EXAMPLE["surface"]["materials"]),
            "profiles": {name: draw(profiles()) for name in names},
            "paths": paths,
        },
        "render": {"width": 24, "height": 18, "shadows": draw(st.booleans())},
    }


@pytest.mark.gpu
@settings(max_examples=RENDER_EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(scenes())
def test_random_valid_scenes_render_consistent_aovs(d: dict[str, Any]) -> None:
    try:
        scene = groovers.Scene.from_dict(d)
    except groovers.SceneError as e:
        # Random polylines may cross themselves or make too-short segments: the core refuses
        # those by name, which is all a fuzzer can ask of an invalid scene.
        assume(not str(e).startswith("surface.paths"))
        raise
    f = groovers.render(scene, aovs=groovers.AOVS)
    hit = f.position[..., 3] == 1.0
    assert np.all((f.position[..., 3] == 0.0) | hit)
    np.testing.assert_array_equal(f.normal[..., 3] == 1.0, hit)
    np.testing.assert_array_equal(f.material >= 0, hit)
    np.testing.assert_array_equal(np.isfinite(f.depth), hit)
    assert np.all(np.isposinf(f.depth[~hit]))
    assert np.all(f.position[~hit] == 0.0) and np.all(f.normal[~hit] == 0.0)
    assert np.all(np.isfinite(f.position)) and np.all(np.isfinite(f.normal))
    assert np.all(f.depth[hit] > 0)
    lengths = np.linalg.norm(f.normal[..., :3][hit], axis=-1)
    np.testing.assert_allclose(lengths, 1.0, atol=1e-4)
    assert np.all(f.material < len(d["surface"]["materials"]))
    assert np.all(f.color[..., 3][hit] == 255)


def _paths(value: Any, path: str = "") -> list[str]:
    out = [path]
    if isinstance(value, dict):
        for k, v in value.items():
            out += _paths(v, f"{path}.{k}" if path else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out += _paths(v, f"{path}[{i}]")
    return out


def _locate(doc: Any, path: str) -> tuple[Any, Any]:
    parts: list[Any] = []
    for piece in path.replace("]", "").replace("[", ".[").split("."):
        if piece:
            parts.append(int(piece[1:]) if piece.startswith("[") else piece)
    node = doc
    for p in parts[:-1]:
        node = node[p]
    return node, parts[-1]


_nested: Any = 1
for _ in range(200):
    _nested = [_nested]

_WEIRD = [None, True, "x", "\ud800", -1, 0, 10**400, 2**64, -(2**70), 1e308, math.nan, math.inf,
          -math.inf, [], {}, [1], {"a": 1}, _nested, 1.5, "auto", [0.5, 0.5], [0, 0, 0]]


@settings(max_examples=MUTATION_EXAMPLES, deadline=None)
@given(st.data())
def test_mutated_scenes_raise_scene_error_or_load(data: st.DataObject) -> None:
    d = copy.deepcopy(DESIGN_EXAMPLE)
    for _ in range(data.draw(st.integers(1, 3))):
        where = data.draw(st.sampled_from([p for p in _paths(d) if p]))
        parent, key = _locate(d, where)
        action = data.draw(st.sampled_from(["replace", "delete", "add"]))
        if action == "delete" and isinstance(parent, dict):
            del parent[key]
        elif action == "add" and isinstance(parent[key], dict):
            parent[key][data.draw(st.sampled_from(["colour", "\udc00", "points", "type"]))] = 1
        else:
            parent[key] = copy.deepcopy(data.draw(st.sampled_from(_WEIRD)))
    try:
        groovers.Scene.from_dict(d)
    except groovers.SceneError as e:
        message = str(e)
        field = message.split(":", 1)[0]
        assert field.split(".")[0].split("[")[0] in (
            "groovers_scene", "camera", "lights", "ambient", "background", "mesh", "surface",
            "render",
        ) or not field.strip(), message
