"""Profile perturbations (paper §4.5; issue 11 items 1 and 4): the perturbed surface's accuracy,
a crack, the maps of a perturbed surface, and bad `perturb` input as SceneErrors naming the
field. The perturbed scenes are compared with the ground-truth tracer AOV by AOV with the others,
in tests/test_against_groundtruth.py (scenes.PERTURBED).
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest

import groovers
import groundtruth
import scenes
from agreement import compare

AOVS = ("color", "position", "normal", "material", "depth")


def _scene(perturb: dict[str, Any] | None, **path: Any) -> dict[str, Any]:
    """A straight V-groove across a unit plane seen from above at an angle, perturbed."""
    d = copy.deepcopy(scenes.ALL["oblique_crossing"]())
    d["surface"]["paths"] = [{"points": [[0.15, 0.45], [0.85, 0.55]], "profile": "v",
                              "material": "groove", **path}]
    if perturb is not None:
        d["surface"]["paths"][0]["perturb"] = perturb
    return d


#: How far the traced perturbed surface may lie from the true one (issue 11: 1e-4 texture units;
#: the bake cuts sine and poly factors within 5e-5, docs/semantics.md "Perturbations").
POSITION_ACCURACY = 1e-4


@pytest.mark.gpu
@pytest.mark.parametrize("name", sorted(scenes.PERTURBED))
def test_perturbed_surfaces_are_traced_within_the_stated_accuracy(name: str) -> None:
    """Every compared pixel on a feature hits within 1e-4 of the tracer's exact surface (the
    comparison of tests/test_against_groundtruth.py allows 1e-3 for every scene)."""
    scene = scenes.PERTURBED[name]()
    truth = groundtruth.trace(scene)
    frame = groovers.render(scene, aovs=("position", "material"))
    compared = ((truth["material"] >= 0) & (frame.material >= 0)
                & ~groundtruth.discontinuity_mask(truth) & (truth["surface_id"] != 0))
    assert compared.sum() >= 300
    error = np.abs(frame.position[..., :3] - truth["position"][..., :3]).max(axis=-1)[compared]
    assert error.max() <= POSITION_ACCURACY, f"{name}: {error.max():.2e}"


@pytest.mark.gpu
@pytest.mark.parametrize("perturb", [{}, {"width": {"linear": [1, 1]}},
                                     {"depth": {"poly": [1]}}])
def test_a_factor_of_one_changes_nothing(perturb: dict[str, Any]) -> None:
    plain = groovers.render(_scene(None), 64, 48, aovs=AOVS)
    same = groovers.render(_scene(perturb), 64, 48, aovs=AOVS)
    for aov in AOVS:
        assert np.array_equal(plain[aov], same[aov]), aov


@pytest.mark.gpu
def test_the_floor_of_a_tapering_groove_follows_its_depth_factor() -> None:
    """Seen straight down, a V-groove's floor (its centreline) lies at depth(s)·y_min: the
    positions are those of the perturbed surface within the stated 1e-4."""
    d = _scene({"depth": {"sine": {"mean": 1, "amplitude": 0.4, "periods": 1.5, "phase": 0.3}}},
               points=[[0.1, 0.5], [0.9, 0.5]])
    width = 400
    # One row of pixels across the unit plane along v = 0.5, the groove's centreline.
    d["camera"] = {"eye": [0.5, 0.5, 2], "target": [0.5, 0.5, 0], "up": [0, 1, 0],
                   "projection": "orthographic", "ortho_height": 1.0 / width}
    d["lights"] = []
    frame = groovers.render(d, width, 1, aovs=("position",))
    pos = frame.position[0]
    u = pos[:, 0]
    on = (pos[:, 3] == 1) & (u > 0.12) & (u < 0.88)
    y_min = min(y for _, y in d["surface"]["profiles"]["v"]["points"])
    s = (u[on] - 0.1) / 0.8
    expected = (1 + 0.4 * np.sin(2 * np.pi * 1.5 * s + 0.3)) * y_min
    assert on.sum() > 300
    assert np.abs(pos[on, 2] - expected).max() <= 1e-4


@pytest.mark.gpu
def test_a_crack_narrows_to_nothing_with_no_cap() -> None:
    d = _scene({"width": {"linear": [1, 0]}}, cap="round")
    truth = groundtruth.trace(d, 96, 72)
    frame = groovers.render(d, 96, 72, aovs=AOVS)
    result = compare({a: frame[a] for a in AOVS}, truth)
    assert result.position >= 0.99 and result.material >= 0.99, result
    # The far end (s = 1) is bare base: no cap there.
    tip = groovers.render(_scene({"width": {"linear": [1, 0]}}, cap="round"), 96, 72,
                          aovs=("material",)).material
    plain = groovers.render(_scene(None, cap="round"), 96, 72, aovs=("material",)).material
    groove = d["surface"]["materials"]
    index = list(groove).index("groove")
    assert (tip == index).sum() < 0.75 * (plain == index).sum()


@pytest.mark.gpu
def test_maps_of_a_perturbed_surface_match_the_renderer_seen_from_above() -> None:
    """The CPU's height maps and the shader agree on the perturbed surface (a top-down
    orthographic view samples the same points as the map's texel centres)."""
    d = _scene({"depth": {"linear": [1, 0.3]}, "width": {"sine": {"mean": 1, "amplitude": 0.3,
                                                                     "periods": 2}}},
               points=[[0.1, 0.5], [0.9, 0.5]])
    n = 128
    maps = groovers.bake_maps(d, n)
    d["camera"] = {"eye": [0.5, 0.5, 2], "target": [0.5, 0.5, 0], "up": [0, 1, 0],
                   "projection": "orthographic", "ortho_height": 1.0}
    frame = groovers.render(d, n, n, aovs=("position", "material"))
    hit = frame.position[..., 3] == 1
    edges = groundtruth.discontinuity_mask({"material": frame.material,
                                            "position": frame.position,
                                            "normal": np.zeros_like(frame.position)})
    keep = hit & ~edges
    assert keep.mean() > 0.8
    assert np.abs(maps.height[keep] - frame.position[..., 2][keep]).max() <= 2e-5
    assert np.array_equal(maps.material[keep], frame.material[keep])


# --------------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("perturb", "field", "message"), [
    ({"width": {"linear": [1, -0.5]}}, "perturb.width.linear", "must be ≥ 0 on all of [0, 1]"),
    ({"depth": {"sine": {"mean": 0.5, "amplitude": 0.8, "periods": 2}}}, "perturb.depth.sine",
     "must be ≥ 0 on all of [0, 1]"),
    ({"depth": {"poly": [0.1, -1, 1]}}, "perturb.depth.poly", "must be ≥ 0 on all of [0, 1]"),
    ({"width": {"cubic": [1, 2]}}, "perturb.width.cubic", "unknown"),
    ({"width": {"linear": [1, 0], "poly": [1]}}, "perturb.width", "exactly one of"),
    ({"width": {}}, "perturb.width", "exactly one of"),
    ({"depth": {"sine": {"amplitude": 0.1, "periods": 2}}}, "perturb.depth.sine.mean",
     "is required"),
    ({"depth": {"poly": []}}, "perturb.depth.poly", "1 to 16 coefficients"),
    ({"depth": {"poly": [1] * 17}}, "perturb.depth.poly", "1 to 16 coefficients"),
    ({"width": {"linear": [1]}}, "perturb.width.linear", "[from, to]"),
    ({"width": {"linear": ["1", 0]}}, "perturb.width.linear[0]", "number"),
    ({"size": {"linear": [1, 0]}}, "perturb.size", "unknown"),
    ("wide", "perturb", "object"),
    ({"width": {"sine": {"mean": 1, "amplitude": 0.5, "periods": 1e12}}}, "perturb",
     "varies too fast"),
])
def test_bad_perturbations_name_the_field(perturb: Any, field: str, message: str) -> None:
    with pytest.raises(groovers.SceneError) as info:
        groovers.Scene.from_dict(_scene(perturb))
    text = str(info.value)
    assert text.startswith(f"surface.paths[0].{field}:"), text
    assert message in text, text


@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_non_finite_factors_name_the_field(value: float) -> None:
    with pytest.raises(groovers.SceneError, match=r"^surface\.paths\[0\]\.perturb\.width\.linear\[1\]"):
        groovers.Scene.from_dict(_scene({"width": {"linear": [1, value]}}))


def test_perturb_round_trips_through_the_scene_and_the_path() -> None:
    perturb = {"width": {"linear": [1, 0]},
               "depth": {"sine": {"mean": 1, "amplitude": 0.2, "periods": 3, "phase": 0.5}}}
    scene = groovers.Scene.from_dict(_scene(perturb))
    path = scene.surface.paths[0]
    assert path.perturb == perturb
    assert scene.to_dict()["surface"]["paths"][0]["perturb"] == perturb
    again = groovers.Scene.from_json(scene.to_json())
    assert again.surface.paths[0].perturb == perturb
    built = groovers.Path([(0.1, 0.5), (0.9, 0.5)], "v", perturb={"depth": {"poly": [1, -0.5]}})
    assert built.to_dict()["perturb"] == {"depth": {"poly": [1, -0.5]}}
    with pytest.raises(TypeError, match="Path.perturb"):
        groovers.Path([(0.1, 0.5), (0.9, 0.5)], "v", perturb=[1, 2])  # type: ignore[arg-type]
    # The curve builders take it too.
    arc = groovers.Path.arc((0.5, 0.5), 0.3, 0, 180, "v", perturb={"width": {"linear": [1, 0]}})
    cubic = groovers.Path.cubic((0.1, 0.5), [((0.3, 0.9), (0.7, 0.1), (0.9, 0.5))], "v",
                                perturb={"depth": {"poly": [1, -0.5]}})
    svg = groovers.Path.from_svg("M 0.1 0.1 L 0.9 0.9", "v", perturb={"depth": {"linear": [1, 0.5]}})
    assert [p.to_dict()["perturb"] for p in (arc, cubic, svg)] == [
        {"width": {"linear": [1, 0]}}, {"depth": {"poly": [1, -0.5]}},
        {"depth": {"linear": [1, 0.5]}}]

