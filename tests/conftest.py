"""Shared fixtures, and the ``gpu`` marker's policy.

A test marked ``@pytest.mark.gpu`` (or using the ``gpu`` fixture) needs a wgpu adapter. Where
``groovers.Renderer()`` raises NoAdapterError it is skipped, unless the environment variable
``GROOVERS_REQUIRE_GPU=1`` is set: then it fails, so that a CI machine whose driver went missing
can never pass without having rendered anything. CI sets it; lavapipe
(``mesa-vulkan-drivers``) is adapter enough.
"""

from __future__ import annotations

import copy
import importlib
import os
from typing import Any

import pytest

import groovers

REQUIRE_GPU_ENV = "GROOVERS_REQUIRE_GPU"

# The module behind groovers.render (the function).
render_module = importlib.import_module("groovers._render")

_adapter: tuple[groovers.Renderer | None, str] | None = None


def _probe() -> tuple[groovers.Renderer | None, str]:
    """The shared "auto" renderer, or None and why; probed once per session."""
    global _adapter
    if _adapter is None:
        try:
            _adapter = (render_module._renderer("auto"), "")
        except groovers.NoAdapterError as e:
            _adapter = (None, str(e))
    return _adapter


def _require_gpu() -> groovers.Renderer:
    renderer, why = _probe()
    if renderer is not None:
        return renderer
    if os.environ.get(REQUIRE_GPU_ENV, "").strip() == "1":
        pytest.fail(f"{REQUIRE_GPU_ENV}=1 but wgpu found no adapter: {why}", pytrace=False)
    pytest.skip(f"no wgpu adapter ({why}); {REQUIRE_GPU_ENV}=1 makes this a failure")


def pytest_runtest_setup(item: pytest.Item) -> None:
    if item.get_closest_marker("gpu") is not None:
        _require_gpu()


def pytest_report_header(config: pytest.Config) -> str:
    try:
        renderer, why = _probe()
        if renderer is None:
            return f"groovers: no wgpu adapter ({why})"
        a = renderer.adapter_info()
    except Exception as e:  # the tests will report it properly
        return f"groovers: adapter probe failed: {e!r}"
    return f"groovers: adapter {a.get('name')} ({a.get('backend')}, {a.get('device_type')})"


@pytest.fixture
def gpu() -> groovers.Renderer:
    """The shared "auto" Renderer that groovers.render uses (skips or fails as above)."""
    return _require_gpu()


# -------------------------------------------------------------------------------------------
# Scenes
# -------------------------------------------------------------------------------------------

#: The example of docs/scene-format.md, verbatim.
DESIGN_EXAMPLE: dict[str, Any] = {
    "groovers_scene": 1,
    "camera": {
        "eye": [0.5, -0.6, 0.8],
        "target": [0.5, 0.5, 0.0],
        "up": [0, 0, 1],
        "projection": "perspective",
        "fov_y_deg": 40,
    },
    "lights": [
        {"type": "directional", "to_light": [0.3, -0.4, 0.85], "color": [1, 1, 1], "intensity": 1.0},
        {"type": "point", "position": [0.2, 0.2, 1.0], "color": [1, 0.9, 0.8], "intensity": 1.5},
    ],
    "ambient": [0.08, 0.08, 0.08],
    "background": [0.05, 0.05, 0.05, 1.0],
    "mesh": {"type": "plane", "size": [1, 1]},
    "surface": {
        "base_material": "stone",
        "materials": {
            "stone": {"diffuse": [0.6, 0.55, 0.5], "specular": [0.1, 0.1, 0.1], "shininess": 16},
            "groove": {"diffuse": [0.2, 0.18, 0.16], "specular": [0.3, 0.3, 0.3], "shininess": 64},
        },
        "profiles": {"v": {"points": [[-0.02, 0], [0, -0.015], [0.02, 0]]}},
        "paths": [
            {"points": [[0.1, 0.2], [0.9, 0.8]], "profile": "v", "material": "groove", "closed": False}
        ],
        "grid": "auto",
    },
    "render": {"width": 640, "height": 480, "shadows": True, "antialias": "none"},
}

#: The smallest valid scene: everything that has a default left out, a bare surface. (The
#: camera's projection and field of view have none: docs/scene-format.md lists no default for them.)
MINIMAL: dict[str, Any] = {
    "groovers_scene": 1,
    "camera": {"eye": [0.5, -0.6, 0.8], "target": [0.5, 0.5, 0.0], "projection": "perspective",
               "fov_y_deg": 40},
    "mesh": {"type": "plane"},
    "surface": {
        "base_material": "stone",
        "materials": {"stone": {"diffuse": [0.6, 0.55, 0.5]}},
        "profiles": {},
    },
}


@pytest.fixture
def design_example() -> dict[str, Any]:
    """A fresh deep copy of docs/scene-format.md's example scene."""
    return copy.deepcopy(DESIGN_EXAMPLE)


@pytest.fixture
def minimal_scene() -> dict[str, Any]:
    """A fresh deep copy of the smallest valid scene dict."""
    return copy.deepcopy(MINIMAL)


def top_down_scene(**overrides: Any) -> dict[str, Any]:
    """A 1 x 1 plane seen straight down by an orthographic camera of height 2, so that in a
    64 x 48 image columns 20..43 and rows 12..35 hit the plane (each pixel centre at least
    0.015 from its edge) and the rest miss. Pixel (i, j) sees (u, v) =
    (0.5 + (2(i + 0.5)/64 - 1) * 4/3, 0.5 + 1 - 2(j + 0.5)/48); the depth of a hit is 1."""
    d: dict[str, Any] = {
        "groovers_scene": 1,
        "camera": {
            "eye": [0.5, 0.5, 1.0],
            "target": [0.5, 0.5, 0.0],
            "up": [0.0, 1.0, 0.0],
            "projection": "orthographic",
            "ortho_height": 2.0,
        },
        "lights": [],
        "ambient": [0.5, 0.5, 0.5],
        "background": [0.2, 0.4, 0.6, 0.5],
        "mesh": {"type": "plane", "size": [1.0, 1.0]},
        "surface": {
            "base_material": "stone",
            "materials": {
                "stone": {"diffuse": [0.6, 0.4, 0.2], "specular": [0.0, 0.0, 0.0], "shininess": 1.0}
            },
            "profiles": {},
            "paths": [],
            "grid": "auto",
        },
        "render": {"width": 64, "height": 48, "shadows": True, "antialias": "none"},
    }
    d.update(overrides)
    return d
