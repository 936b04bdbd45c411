"""Renders compared with the independent ground-truth tracer (issue 2, item 9; docs/testing.md).

At least 99 % of the pixels away from discontinuities must agree in position (within 1e-3) and in
material; normals and colour are held to the same 99 % (tolerances in agreement.py), and so is
the colour of every pixel the renderer hit, next to a discontinuity too, against the tracer's
shading of the renderer's own hit (`groundtruth.shade_hits`).

Each scene is rendered three ways: with the renderer the surface chooses, and with each of the one-
and two-pass renderers forced (`GROOVERS_PASSES`, docs/performance.md), so that both pipelines are
held to the ground truth on every scene, not only on those that choose them.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import groovers
from groovers import _render as render_module
import groundtruth
import scenes
from agreement import compare, shading_agreement

AOVS = ("color", "position", "normal", "material", "depth")

#: Every ground-truth scene, the perturbed ones (paper §4.5) and those of one part included.
SCENES = {**scenes.ALL, **scenes.PERTURBED, **scenes.PARTS}


#: The ground truth of each scene, traced once for the three renders.
_TRUTHS: dict[str, dict[str, Any]] = {}
#: The renderers of each mode: the mode is read when a renderer uploads a surface, so each mode
#: keeps renderers of its own.
_RENDERERS: dict[str, dict[str, Any]] = {}


@pytest.fixture(params=["chosen", "one", "two"])
def passes(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    mode: str = request.param
    if mode == "chosen":
        monkeypatch.delenv("GROOVERS_PASSES", raising=False)
    else:
        monkeypatch.setenv("GROOVERS_PASSES", mode)
    monkeypatch.setattr(render_module, "_renderers", _RENDERERS.setdefault(mode, {}))
    return mode


@pytest.mark.gpu
@pytest.mark.parametrize("name", sorted(SCENES))
def test_render_agrees_with_ground_truth(name: str, passes: str) -> None:
    scene = SCENES[name]()
    frame = groovers.render(scene, aovs=AOVS)
    if name not in _TRUTHS:
        _TRUTHS[name] = groundtruth.trace(scene)
    truth = _TRUTHS[name]
    render = {a: frame[a] for a in AOVS}
    result = compare(render, truth)
    assert result.compared > 0.5 * frame.width * frame.height, "most of the image must be compared"
    assert (truth["material"] >= 0).mean() > 0.3, "the scene must show the surface"
    assert result.feature_pixels >= 100, "the features must be seen"
    for aov in ("position", "material", "normal", "color", "feature"):
        assert getattr(result, aov) >= 0.99, f"{name} ({passes} passes): {aov} agrees in only {getattr(result, aov):.4f} ({result})"
    shaded, held = groundtruth.shade_hits(scene, render)
    assert held.sum() > 0.9 * (render["material"] >= 0).sum(), "the shading is held where it hit"
    shading = shading_agreement(render["color"], shaded, held)
    assert shading >= 0.99, f"{name} ({passes} passes): the shading of its own hits agrees in only {shading:.4f}"


@pytest.mark.gpu
def test_scenes_exercise_what_they_claim() -> None:
    """The comparison would be hollow if the features were not seen: check the tracer's view."""
    truth = groundtruth.trace(scenes.ridge_cut_by_groove())
    assert (truth["position"][..., 2] > 0.01).mean() > 0.02, "the ridge is visible"
    assert (truth["position"][..., 2] < -0.01).mean() > 0.02, "the groove is visible"
    shadows = groundtruth.trace(scenes.low_sun_shadows())
    lit = shadows["lit"][..., 0]
    hit = shadows["material"] >= 0
    assert (hit & ~lit).mean() > 0.05, "the low light casts visible shadows"
    grooves = groundtruth.trace(scenes.grooves_low_sun())
    inside = (grooves["material"] >= 0) & (grooves["position"][..., 2] < -0.005)
    lit = grooves["lit"][..., 0]
    assert (inside & lit).mean() > 0.02, "some groove walls see the low light"
    assert (inside & ~lit).mean() > 0.02, "some groove walls are shaded by their groove"
    dove = groundtruth.trace(scenes.dovetail_grazing())
    assert np.any(dove["position"][..., 2] < -0.04), "the undercut floor is seen"
