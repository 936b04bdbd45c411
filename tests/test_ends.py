"""Joins, free ends and T-junctions (issue 3; docs/semantics.md "Segments, joins, ends").

Each case of tests/scenes.py is compared with the ground-truth tracer from two views (one of
them grazing); the named tests below check the shapes docs/semantics.md promises directly from the
position AOV of close orthographic renders.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest

import groovers
import groundtruth
import scenes
from agreement import compare

AOVS = ("color", "position", "normal", "material", "depth")


@pytest.mark.gpu
@pytest.mark.parametrize("view", scenes.VIEWS)
@pytest.mark.parametrize("case", sorted(scenes.ISSUE3_CASES))
def test_case_agrees_with_ground_truth(case: str, view: str) -> None:
    scene = scenes.ISSUE3_CASES[case](view)
    frame = groovers.render(scene, aovs=AOVS)
    truth = groundtruth.trace(scene)
    result = compare({a: frame[a] for a in AOVS}, truth)
    assert result.compared > 0.5 * frame.width * frame.height
    assert result.feature_pixels >= 100, "the features must be seen"
    for aov in ("position", "material", "normal", "color", "feature"):
        assert getattr(result, aov) >= 0.99, f"{case}/{view}: {aov} {getattr(result, aov):.4f} ({result})"


def _top_down(paths: list[dict[str, Any]], centre: tuple[float, float], height: float,
              profiles: dict[str, Any], size: int = 161) -> groovers.Frame:
    """An orthographic view straight down on `centre`, `height` texture units across."""
    scene = scenes._scene(
        {"eye": [centre[0], centre[1], 1.0], "target": [centre[0], centre[1], 0.0], "up": [0, 1, 0],
         "projection": "orthographic", "ortho_height": height},
        paths,
    )
    scene["surface"]["profiles"] = copy.deepcopy(profiles)
    scene["lights"] = []
    return groovers.render(scene, size, size, aovs=("position", "material"))


SQUARE = {"points": [[-0.04, 0], [-0.04, -0.05], [0.04, -0.05], [0.04, 0]]}
V = {"points": [[-0.04, 0], [0, -0.05], [0.04, 0]]}


def _past_end(frame: groovers.Frame, end: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """Texture positions and heights of the hits beyond x = end[0] (the path runs along +u)."""
    p = frame.position.reshape(-1, 4)
    beyond = (p[:, 3] == 1) & (p[:, 0] > end[0])
    return p[beyond, :2] - np.asarray(end), p[beyond, 2]


@pytest.mark.gpu
def test_round_cap_of_a_square_groove_is_a_half_disc_of_half_its_width() -> None:
    end = (0.6, 0.5)
    frame = _top_down([{"points": [[0.3, 0.5], list(end)], "profile": "sq", "cap": "round"}],
                      end, 0.16, {"sq": SQUARE})
    offset, h = _past_end(frame, end)
    rho = np.linalg.norm(offset, axis=1)
    pixel = 0.16 / 161
    floor = np.isclose(h, -0.05, atol=1e-5)
    assert floor.any()
    # The floor beyond the end is exactly the half disc of radius 0.04 (half the width).
    assert rho[floor].max() <= 0.04 + 1e-4
    assert rho[floor].max() >= 0.04 - 2 * pixel
    assert np.all(floor[rho < 0.04 - 1e-4]), "every point of the half disc is floor"
    assert np.all(np.isclose(h[rho > 0.04 + 1e-4], 0.0, atol=1e-6)), "outside it, the base"


@pytest.mark.gpu
def test_butt_end_of_a_square_groove_is_a_wall_at_the_endpoint() -> None:
    end = (0.6, 0.5)
    frame = _top_down([{"points": [[0.3, 0.5], list(end)], "profile": "sq", "cap": "butt"}],
                      end, 0.16, {"sq": SQUARE})
    offset, h = _past_end(frame, end)
    assert offset[:, 0].min() < 0.01
    assert np.all(np.isclose(h, 0.0, atol=1e-6)), "nothing of the groove lies past the endpoint"
    # Seen along the groove from its far end, the wall at u = 0.6 faces the viewer.
    scene = scenes._scene(scenes._persp([0.2, 0.5, 0.12], [0.58, 0.5, -0.03], fov=30.0),
                          [{"points": [[0.3, 0.5], list(end)], "profile": "sq", "cap": "butt"}])
    scene["surface"]["profiles"] = {"sq": SQUARE}
    f = groovers.render(scene, 64, 48, aovs=("position", "normal"))
    p, n = f.position.reshape(-1, 4), f.normal.reshape(-1, 4)
    wall = (p[:, 3] == 1) & np.isclose(p[:, 0], 0.6, atol=1e-5) & (p[:, 2] < -1e-3)
    assert wall.sum() > 20
    assert np.allclose(n[wall, :3], [-1, 0, 0], atol=1e-5)


@pytest.mark.gpu
def test_round_end_of_a_v_groove_is_a_cone() -> None:
    end = (0.6, 0.5)
    frame = _top_down([{"points": [[0.3, 0.5], list(end)], "profile": "v"}], end, 0.16, {"v": V})
    offset, h = _past_end(frame, end)
    rho = np.linalg.norm(offset, axis=1)
    inside = rho < 0.04 - 1e-4
    assert inside.sum() > 100
    # The V revolved about the endpoint: h = −0.05·(1 − ρ / 0.04).
    # (f32 root finding loses a little near the apex: 5e-5 is far inside the 1e-3 of issue 2.)
    assert np.allclose(h[inside], -0.05 * (1 - rho[inside] / 0.04), atol=5e-5)


@pytest.mark.gpu
def test_t_junction_keeps_the_far_wall_whole() -> None:
    # A through groove along u at v = 0.5 and a groove from below ending on it; seen from below,
    # the through groove's far wall (v = 0.54) must be whole across the junction.
    paths = [{"points": [[0.2, 0.5], [0.8, 0.5]], "profile": "sq"},
             {"points": [[0.5, 0.2], [0.5, 0.5]], "profile": "sq"}]
    scene = scenes._scene(scenes._persp([0.5, 0.3, 0.25], [0.5, 0.55, -0.03], fov=30.0), paths)
    scene["surface"]["profiles"] = {"sq": SQUARE}
    frame = groovers.render(scene, 160, 120, aovs=("position",))
    p = frame.position.reshape(-1, 4)
    far = (p[:, 3] == 1) & np.isclose(p[:, 1], 0.54, atol=1e-5) & (p[:, 2] < -1e-3)
    u = p[far, 0]
    # Across the junction (the ending groove spans u ∈ [0.46, 0.54]) the far wall is hit
    # everywhere: no gap wider than two pixels' worth of u.
    across = np.sort(u[(u > 0.44) & (u < 0.56)])
    assert across.size > 20
    assert across.min() < 0.445 and across.max() > 0.555
    assert np.diff(across).max() < 0.004
    # And the ending groove is really there, open into the through groove: its floor is seen
    # right up to the through groove's near wall (v = 0.46), and nothing of it lies beyond.
    hit = p[:, 3] == 1
    floor = hit & np.isclose(p[:, 2], -0.05, atol=1e-5)
    ending = floor & (np.abs(p[:, 0] - 0.5) < 0.035) & (p[:, 1] > 0.4) & (p[:, 1] < 0.46)
    assert ending.sum() > 20
    assert p[ending, 1].max() > 0.455
    assert not np.any(hit & (p[:, 1] > 0.545) & (p[:, 2] < -1e-4)), "no groove past the far wall"


@pytest.mark.gpu
def test_mitre_limit_turns_a_sharp_join_into_two_free_ends() -> None:
    # Interior angle 20°: mitre ratio 1/sin(10°) ≈ 5.8 > 4, so two round free ends.
    vertex = np.array([0.5, 0.5])
    d1 = np.array([1.0, 0.0])
    back = np.array([math.cos(math.radians(160)), math.sin(math.radians(160))])
    pts = [list(vertex - 0.3 * d1), list(vertex), list(vertex + 0.3 * back)]
    frame = _top_down([{"points": pts, "profile": "v"}], tuple(vertex), 0.4, {"v": V}, size=201)
    p = frame.position.reshape(-1, 4)

    def height_at(q: np.ndarray) -> float:
        i = np.argmin(np.linalg.norm(p[:, :2] - q, axis=1))
        return float(p[i, 2])

    # 0.06 beyond the vertex along the incoming direction: inside a mitre (it reaches 0.23
    # past the vertex), outside a round cap (radius 0.04).
    assert height_at(vertex + 0.06 * d1) == pytest.approx(0.0, abs=1e-6)
    # 0.02 beyond it: inside the round cap, a cone of depth 0.05·(1 − 0.02/0.04).
    assert height_at(vertex + 0.02 * d1) == pytest.approx(-0.025, abs=2e-3)
