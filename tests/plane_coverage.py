"""Random bare planes seen by random cameras, and which pixels must hit them (computed in f64).

Shared by ``tests/test_plane_coverage.py`` (a few thousand small cases in CI) and
``benches/plane_coverage.py`` (as many as asked for). A bare plane is the simplest surface
there is, so every pixel whose central ray meets its rectangle must hit it: a miss there is a
pin-hole in the image (issue 14), whatever the features elsewhere would have done.

The reference follows DESIGN.md §2's camera model exactly, in f64. A pixel counts only where the
answer is robust: the rays through points 1/100 pixel away from its centre (left, right, up,
down) all agree with the centre's, so that f32 rounding of the ray on the GPU cannot flip it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

#: How far (in pixels) from a pixel's centre the robustness rays go.
JITTER = 0.01


@dataclass(frozen=True)
class Case:
    """One random plane, camera and image size."""

    scene: dict[str, Any]
    width: int
    height: int


def _unit(v: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    return v / np.linalg.norm(v)


def random_size(rng: np.random.Generator) -> tuple[float, float]:
    """A plane size: the longer side from 0.03 to 30, the aspect ratio up to 10."""
    sx = 10.0 ** rng.uniform(-1.5, 1.5)
    return sx, sx * 10.0 ** rng.uniform(-1.0, 1.0)


def random_cases(rng: np.random.Generator, planes: int, cameras: int) -> list[Case]:
    """`planes` random plane sizes, each seen by `cameras` random cameras (a bake per plane,
    so that many cases cost few bakes), in that order."""
    return [random_case(rng, size) for size in (random_size(rng) for _ in range(planes))
            for _ in range(cameras)]


def random_case(rng: np.random.Generator, size: tuple[float, float] | None = None) -> Case:
    """A bare plane of `size` (default random), a camera above it (perspective or
    orthographic, a third of them looking straight down as in issue 14's example) and a small
    image."""
    sx, sy = random_size(rng) if size is None else size
    scale = max(sx, sy)
    target = np.array([rng.uniform(-0.2, 1.2) * sx, rng.uniform(-0.2, 1.2) * sy, 0.0])
    height = scale * 10.0 ** rng.uniform(-1.0, 1.3)
    if rng.random() < 1 / 3:
        eye = target + np.array([0.0, 0.0, height])
        up = np.array([0.0, 1.0, 0.0])
    else:
        while True:
            offset = rng.normal(size=2) * height * rng.uniform(0.0, 2.0)
            eye = np.array([target[0] + offset[0], target[1] + offset[1], height])
            up = rng.normal(size=3)
            forward = _unit(target - eye)
            if np.linalg.norm(np.cross(forward, _unit(up))) > 0.1:
                break
    camera: dict[str, Any] = {"eye": eye.tolist(), "target": target.tolist(), "up": up.tolist()}
    if rng.random() < 0.75:
        camera.update(projection="perspective", fov_y_deg=float(rng.uniform(5.0, 120.0)))
    else:
        camera.update(projection="orthographic", ortho_height=float(scale * rng.uniform(0.2, 3.0)))
    scene = {
        "groovers_scene": 1,
        "camera": camera,
        "mesh": {"type": "plane", "size": [sx, sy]},
        "surface": {
            "base_material": "stone",
            "materials": {"stone": {"diffuse": [0.5, 0.5, 0.5]}},
            "profiles": {},
        },
        "render": {"width": 16, "height": 16, "shadows": False, "antialias": "none"},
    }
    return Case(scene, int(rng.integers(4, 49)), int(rng.integers(4, 49)))


def _meets(case: Case, px: npt.NDArray[np.float64], py: npt.NDArray[np.float64]) -> Any:
    """Whether the rays through image points (px, py) (in pixels, DESIGN §2) meet the plane's
    rectangle [0, sx] x [0, sy] at z = 0, in f64."""
    c = case.scene["camera"]
    sx, sy = case.scene["mesh"]["size"]
    w, h = case.width, case.height
    eye = np.array(c["eye"], dtype=np.float64)
    forward = _unit(np.array(c["target"], dtype=np.float64) - eye)
    right = _unit(np.cross(forward, np.array(c["up"], dtype=np.float64)))
    up = np.cross(right, forward)
    ndc_x = 2.0 * px / w - 1.0
    ndc_y = 1.0 - 2.0 * py / h
    if c["projection"] == "perspective":
        k = math.tan(math.radians(c["fov_y_deg"]) / 2.0)
        d = forward + (ndc_x * (w / h) * k)[..., None] * right + (ndc_y * k)[..., None] * up
        o = np.broadcast_to(eye, d.shape)
    else:
        k = c["ortho_height"] / 2.0
        o = eye + (ndc_x * (w / h) * k)[..., None] * right + (ndc_y * k)[..., None] * up
        d = np.broadcast_to(forward, o.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -o[..., 2] / d[..., 2]
    x = o[..., 0] + t * d[..., 0]
    y = o[..., 1] + t * d[..., 1]
    return (d[..., 2] < 0) & (t > 0) & (x >= 0) & (x <= sx) & (y >= 0) & (y <= sy)


def expected(case: Case) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
    """(must_hit, must_miss): the pixels whose central ray, and every ray `JITTER` pixels
    beside it, meets (misses) the rectangle."""
    j, i = np.mgrid[0 : case.height, 0 : case.width].astype(np.float64)
    cx, cy = i + 0.5, j + 0.5
    rays = [_meets(case, cx, cy)]
    for dx, dy in ((JITTER, 0.0), (-JITTER, 0.0), (0.0, JITTER), (0.0, -JITTER)):
        rays.append(_meets(case, cx + dx, cy + dy))
    stack = np.stack(rays)
    return stack.all(axis=0), ~stack.any(axis=0)


def check(case: Case, hit: npt.NDArray[np.bool_]) -> tuple[int, int]:
    """(holes, false hits) of a render's hit flags against :func:`expected`."""
    must_hit, must_miss = expected(case)
    return int((must_hit & ~hit).sum()), int((must_miss & hit).sum())
