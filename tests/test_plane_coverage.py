"""No pin-holes: every pixel whose central ray meets a bare plane's rectangle hits it (issue 14).

2,000 random cases (40 plane sizes x 50 cameras, images from 4 x 4 to 48 x 48) against the f64
reference of ``plane_coverage.py``; ``benches/plane_coverage.py`` runs as many as asked for.
Before the fix (the ray traced from the eye, so f32 lost the step past the base plane) about one
case in ten had holes.
"""

from __future__ import annotations

import numpy as np
import pytest

import groovers
from plane_coverage import check, random_cases

pytestmark = pytest.mark.gpu

PLANES = 40
CAMERAS = 50


def test_every_pixel_that_meets_the_plane_hits_it() -> None:
    rng = np.random.default_rng(14)
    failures = []
    for k, case in enumerate(random_cases(rng, PLANES, CAMERAS)):
        frame = groovers.render(case.scene, case.width, case.height, aovs=("position",))
        holes, false_hits = check(case, frame.position[..., 3] > 0)
        if holes or false_hits:
            failures.append((k, holes, false_hits, case))
    assert not failures, (
        f"{len(failures)} of {PLANES * CAMERAS} cases wrong; first (case, holes, false hits, "
        f"case): {failures[:3]}"
    )


def test_issue_14_example_has_no_holes() -> None:
    """The example of the issue: 40-46 holes before the fix."""
    from plane_coverage import Case

    scene = {
        "groovers_scene": 1,
        "camera": {"eye": [0.19, 0.25, 2.08], "target": [0.19, 0.25, 0.0], "up": [0, 1, 0],
                   "projection": "perspective", "fov_y_deg": 35.0},
        "mesh": {"type": "plane", "size": [0.8055, 0.639]},
        "surface": {"base_material": "s", "materials": {"s": {"diffuse": [0.5, 0.5, 0.5]}},
                    "profiles": {}},
    }
    case = Case(scene, 256, 192)
    frame = groovers.render(scene, 256, 192, aovs=("position", "depth"))
    assert check(case, frame.position[..., 3] > 0) == (0, 0)
    # Depth is still measured from the eye (the trace now starts at the plane).
    hit = frame.position[..., 3] > 0
    eye = np.array([0.19, 0.25, 2.08], np.float32)
    distance = np.linalg.norm(frame.position[..., :3] - eye, axis=-1)
    np.testing.assert_allclose(frame.depth[hit], distance[hit], rtol=1e-5)
