"""Makes the six scenes of examples/fig7/: the paper's Figure 7 (Bosch & Patow, "Real-Time
Path-Based Surface Detail"), panel by panel, as scene files (docs/scene-format.md).

| file | Fig. 7 panel | what it shows |
|---|---|---|
| curved-sine.json | top left | a curved path (cubic Béziers, sampled) with a sinusoidal width and depth (`perturb` sine) |
| undercut.json | top middle | non-height-field profiles: a dovetail and a T-slot crossing, seen at a grazing angle |
| square.json | top right | a one-sided profile on a closed square path: a raised, bevelled square |
| cracks.json | bottom left | branching cracks tapering to nothing at their tips (`perturb` linear / poly), T-junctions |
| grooves.json | bottom middle | a pattern of grooves: crossings, T-junctions, corners and free ends |
| scratches.json | bottom right | many scratches with a multi-facet profile (burrs above the surface), on a metal plane |

The paper puts the scratches on a sphere; here they are on a plane, beside the other panels'
planes, and examples/meshes/scratched-sphere.json puts them on a sphere as the paper does. The
cracks and scratches are random but seeded, so the
files are the same on every run. Run from the repository root to write the scene files again:

    python examples/fig7/make_fig7.py

benches/fig7.py renders them into docs/images/fig7-*.png and writes docs/fig7.md.
"""

from __future__ import annotations

import json
import math
import pathlib
import random
from typing import Any

HERE = pathlib.Path(__file__).resolve().parent

BACKGROUND = [0.03, 0.035, 0.05, 1.0]
STONE = {"diffuse": [0.62, 0.57, 0.5], "specular": [0.08, 0.08, 0.08], "shininess": 16}
GROOVE = {"diffuse": [0.34, 0.29, 0.24], "specular": [0.25, 0.25, 0.25], "shininess": 48}


def _scene(camera: dict[str, Any], lights: list[dict[str, Any]], surface: dict[str, Any],
           grid: int, ambient: float = 0.12, size: tuple[float, float] = (1.0, 1.0)
           ) -> dict[str, Any]:
    """A scene of `surface` on a plane, its grid `grid` x `grid` cells: the grid resolution the
    paper's Table 1 gives for the panel, so that the memory compares like for like."""
    return {
        "groovers_scene": 1,
        "camera": {"up": [0, 0, 1], "projection": "perspective", **camera},
        "lights": lights,
        "ambient": [ambient, ambient, ambient * 1.05],
        "background": BACKGROUND,
        "mesh": {"type": "plane", "size": list(size)},
        "surface": {**surface, "grid": [grid, grid]},
        "render": {"width": 512, "height": 512, "shadows": True, "antialias": "none"},
    }


def _sun(to_light: list[float], intensity: float = 0.95) -> dict[str, Any]:
    return {"type": "directional", "to_light": to_light, "color": [1, 0.96, 0.9],
            "intensity": intensity}


def _fill(position: list[float], intensity: float = 0.12) -> dict[str, Any]:
    return {"type": "point", "position": position, "color": [0.7, 0.8, 1.0],
            "intensity": intensity}


def _r(x: float) -> float:
    return round(x, 5)


def _bezier(ctrl: list[tuple[float, float]], step: float = 0.01) -> list[list[float]]:
    """Cubic Bézier curves through ctrl[0], ctrl[3], ctrl[6], ... sampled as a dense polyline
    (about `step` apart). Not SVG `d`: a perturbed path may not have segments shorter than
    1000 ε, and flattening `d` can make such segments (reported with issue 11)."""
    out = [list(ctrl[0])]
    for k in range(0, len(ctrl) - 1, 3):
        p0, p1, p2, p3 = ctrl[k:k + 4]
        n = max(8, int((math.dist(p0, p1) + math.dist(p1, p2) + math.dist(p2, p3)) / step))
        for i in range(1, n + 1):
            t = i / n
            a, b, c, d = (1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t * t * (1 - t), t ** 3
            out.append([_r(a * p0[j] + b * p1[j] + c * p2[j] + d * p3[j]) for j in (0, 1)])
    return out


def curved_sine() -> dict[str, Any]:
    """Top left: one long curve (two cubic Béziers, smooth where they meet) whose groove swells
    and narrows sinusoidally along it."""
    return _scene(
        {"eye": [0.5, -0.55, 1.0], "target": [0.5, 0.48, 0.0], "fov_y_deg": 44},
        [_sun([-0.55, 0.25, 0.5]), _fill([0.9, 0.1, 0.5])],
        {"base_material": "stone",
         "materials": {"stone": STONE, "groove": GROOVE},
         # A rounded U: six facets.
         "profiles": {"u": {"points": [[-0.04, 0], [-0.032, -0.018], [-0.016, -0.03], [0, -0.033],
                                       [0.016, -0.03], [0.032, -0.018], [0.04, 0]]}},
         "paths": [{"points": _bezier([(0.06, 0.2), (0.3, -0.05), (0.42, 0.55), (0.5, 0.5),
                                       (0.58, 0.45), (0.62, 0.98), (0.94, 0.8)]),
                    "profile": "u", "material": "groove",
                    "perturb": {"width": {"sine": {"mean": 0.75, "amplitude": 0.35, "periods": 5,
                                                   "phase": 0.0}},
                                "depth": {"sine": {"mean": 0.75, "amplitude": 0.35, "periods": 5,
                                                   "phase": 0.0}}}}]},
        grid=75)


def undercut() -> dict[str, Any]:
    """Top middle: two non-height-field profiles (a dovetail and a T-slot) crossing, low view."""
    return _scene(
        {"eye": [0.14, -0.1, 0.2], "target": [0.55, 0.5, -0.03], "fov_y_deg": 45},
        [_sun([-0.6, 0.2, 0.55], 0.9), _fill([0.9, 0.1, 0.5])],
        {"base_material": "stone",
         "materials": {"stone": STONE, "groove": GROOVE},
         "profiles": {
             "dovetail": {"points": [[-0.025, 0], [-0.055, -0.05], [0.055, -0.05], [0.025, 0]]},
             "tslot": {"points": [[-0.018, 0], [-0.018, -0.025], [-0.05, -0.025], [-0.05, -0.055],
                                  [0.05, -0.055], [0.05, -0.025], [0.018, -0.025], [0.018, 0]]}},
         "paths": [{"points": [[0.02, 0.32], [0.98, 0.44]], "profile": "dovetail",
                    "material": "groove", "cap": "butt"},
                   {"points": [[0.36, 0.02], [0.56, 0.98]], "profile": "tslot",
                    "material": "groove", "cap": "butt"}]},
        grid=25)


def square() -> dict[str, Any]:
    """Top right: a one-sided profile (x >= 0: left of the counter-clockwise path, inside it)
    on a closed square: a raised square plateau with bevelled sides."""
    return _scene(
        {"eye": [0.5, -0.32, 0.78], "target": [0.5, 0.5, 0.0], "fov_y_deg": 40},
        [_sun([-0.4, -0.5, 0.6]), _fill([0.9, 0.1, 0.5])],
        {"base_material": "stone",
         "materials": {"stone": STONE, "tile": {"diffuse": [0.55, 0.42, 0.3],
                                                "specular": [0.2, 0.2, 0.2], "shininess": 32}},
         # Wider than half the square (0.3): the four sides' floors meet at the mitres and
         # the plateau is whole.
         "profiles": {"plateau": {"points": [[0.0, 0], [0.03, 0.04], [0.32, 0.04], [0.32, 0]]}},
         "paths": [{"points": [[0.2, 0.2], [0.8, 0.2], [0.8, 0.8], [0.2, 0.8]],
                    "profile": "plateau", "material": "tile", "closed": True}]},
        grid=2)


def _wander(rng: random.Random, start: tuple[float, float], angle: float, length: float,
            step: float, wiggle: float) -> list[list[float]]:
    """A jagged polyline from `start`: steps of `step` whose heading drifts by up to `wiggle`
    radians each (small enough to keep every join under the mitre limit)."""
    pts = [list(start)]
    x, y = start
    for _ in range(max(2, round(length / step))):
        angle += rng.uniform(-wiggle, wiggle)
        x, y = x + step * math.cos(angle), y + step * math.sin(angle)
        pts.append([x, y])
    return [[_r(a), _r(b)] for a, b in pts]


def cracks(seed: int = 7) -> dict[str, Any]:
    """Bottom left: a crack tree. Main cracks taper to nothing at both ends (width poly 4s(1-s)
    over a floor); branches start on a main crack (a T-junction) and taper linearly to 0 at
    their tips; twigs start on branches likewise."""
    rng = random.Random(seed)
    paths: list[dict[str, Any]] = []
    taper_both = {"width": {"poly": [0.15, 3.4, -3.4]}, "depth": {"poly": [0.3, 2.8, -2.8]}}
    taper_tip = {"width": {"linear": [1, 0]}, "depth": {"linear": [1, 0.25]}}
    mains = [_wander(rng, (0.05, 0.6), -0.25, 0.9, 0.02, 0.3),
             _wander(rng, (0.62, 0.96), -1.75, 0.75, 0.02, 0.3)]
    mains = [[p for p in pts if 0.01 < p[0] < 0.99 and 0.01 < p[1] < 0.99] for pts in mains]
    for pts in mains:
        paths.append({"points": pts, "profile": "main", "material": "crack", "cap": "round",
                      "perturb": taper_both})

    def branch(parent: list[list[float]], profile: str, count: int, length: float,
               out: list[dict[str, Any]], children: int = 0) -> None:
        n = len(parent)
        for k in rng.sample(range(n // 5, 4 * n // 5), count):
            a, b = parent[k], parent[k + 1]
            heading = math.atan2(b[1] - a[1], b[0] - a[0])
            angle = heading + rng.choice([-1, 1]) * rng.uniform(0.6, 1.2)
            pts = _wander(rng, (a[0], a[1]), angle, length * rng.uniform(0.6, 1.2), 0.015, 0.4)
            pts = [p for p in pts if 0.01 < p[0] < 0.99 and 0.01 < p[1] < 0.99]
            if len(pts) < 3:
                continue
            out.append({"points": pts, "profile": profile, "material": "crack",
                        "cap": "round", "perturb": taper_tip})
            if children:
                branch(pts, "twig", children, length * 0.45, out)

    for pts in mains:
        branch(pts, "branch", 4, 0.3, paths, children=1)
    return _scene(
        {"eye": [0.5, -0.45, 1.0], "target": [0.5, 0.49, 0.0], "fov_y_deg": 42},
        [_sun([-0.45, 0.3, 0.55], 1.0), _fill([0.9, 0.1, 0.5])],
        {"base_material": "plaster",
         "materials": {"plaster": {"diffuse": [0.7, 0.68, 0.63], "specular": [0.05, 0.05, 0.05],
                                   "shininess": 8},
                       "crack": {"diffuse": [0.22, 0.2, 0.18], "specular": [0.05, 0.05, 0.05],
                                 "shininess": 8}},
         # Jagged, asymmetric Vs, deep for their width.
         "profiles": {"main": {"points": [[-0.009, 0], [-0.003, -0.01], [0.001, -0.016],
                                          [0.009, 0]]},
                      "branch": {"points": [[-0.006, 0], [-0.001, -0.011], [0.006, 0]]},
                      "twig": {"points": [[-0.004, 0], [0.0005, -0.007], [0.004, 0]]}},
         "paths": paths},
        grid=100)


def grooves() -> dict[str, Any]:
    """Bottom middle: a pattern of grooves with crossings, T-junctions, corners and free ends
    (round and butt)."""
    p = "g"
    paths = [
        # A long horizontal and vertical pair crossing each other.
        {"points": [[0.08, 0.3], [0.92, 0.3]], "cap": "round"},
        {"points": [[0.08, 0.62], [0.92, 0.62]], "cap": "butt"},
        {"points": [[0.3, 0.08], [0.3, 0.92]], "cap": "round"},
        {"points": [[0.64, 0.12], [0.64, 0.88]], "cap": "round"},
        # A meander (corners) in the top-left cell, ending against the grooves (T-junctions).
        {"points": [[0.3, 0.76], [0.14, 0.76], [0.14, 0.86], [0.24, 0.86]], "cap": "round"},
        # An L corner and a free end in the top-right block.
        {"points": [[0.78, 0.62], [0.78, 0.78], [0.86, 0.86]], "cap": "round"},
        # A diagonal crossing the lower-right block, ending against both grooves.
        {"points": [[0.64, 0.18], [0.86, 0.3]], "cap": "round"},
        # A closed square ring in the middle block.
        {"points": [[0.4, 0.4], [0.54, 0.4], [0.54, 0.52], [0.4, 0.52]], "closed": True},
        # Short free stubs from the left groove.
        {"points": [[0.3, 0.16], [0.18, 0.16]], "cap": "round"},
        {"points": [[0.3, 0.46], [0.18, 0.46]], "cap": "butt"},
    ]
    return _scene(
        {"eye": [0.5, -0.36, 0.74], "target": [0.5, 0.5, 0.0], "fov_y_deg": 42},
        [_sun([-0.4, -0.45, 0.55], 0.95), _fill([0.9, 0.1, 0.5])],
        {"base_material": "stone",
         "materials": {"stone": STONE, "groove": GROOVE},
         # A flat-bottomed groove with bevelled walls.
         "profiles": {p: {"points": [[-0.022, 0], [-0.012, -0.018], [0.012, -0.018],
                                     [0.022, 0]]}},
         "paths": [{**q, "profile": p, "material": "groove"} for q in paths]},
        grid=75)


def scratches(count: int = 60, seed: int = 11) -> dict[str, Any]:
    """Bottom right: scratches of a multi-facet profile (a double-bottomed cut with burrs thrown
    up on either side) in polished metal, slightly curved, crossing each other."""
    rng = random.Random(seed)
    paths = []
    while len(paths) < count:
        a = (rng.uniform(0.05, 0.95), rng.uniform(0.05, 0.95))
        angle = rng.gauss(0.5, 0.5) if rng.random() < 0.7 else rng.uniform(0, math.pi)
        length = rng.uniform(0.12, 0.45)
        bend = rng.uniform(-0.6, 0.6) / length * 0.05
        pts = []
        for i in range(6):
            t = i / 5 * length
            h = angle + bend * t
            pts.append([a[0] + t * math.cos(h), a[1] + t * math.sin(h)])
        if not all(0.02 < x < 0.98 and 0.02 < y < 0.98 for x, y in pts):
            continue
        paths.append({"points": [[_r(x), _r(y)] for x, y in pts],
                      "profile": rng.choice(["fine", "coarse"]), "material": "scratch",
                      "cap": "round"})
    burr = [[-1.0, 0], [-0.78, 0.22], [-0.55, -0.55], [-0.2, -0.9], [0.05, -0.55],
            [0.35, -1.0], [0.6, -0.5], [0.82, 0.2], [1.0, 0]]
    return _scene(
        {"eye": [0.5, -0.4, 0.75], "target": [0.5, 0.5, 0.0], "fov_y_deg": 44},
        [_sun([-0.5, 0.6, 0.3], 0.9), _fill([0.2, -0.1, 0.5], 0.25)],
        {"base_material": "steel",
         "materials": {"steel": {"diffuse": [0.3, 0.31, 0.33], "specular": [0.7, 0.7, 0.7],
                                 "shininess": 60},
                       "scratch": {"diffuse": [0.36, 0.37, 0.39], "specular": [0.9, 0.9, 0.9],
                                   "shininess": 30}},
         "profiles": {"fine": {"points": [[_r(0.003 * x), _r(0.0025 * y)] for x, y in burr]},
                      "coarse": {"points": [[_r(0.005 * x), _r(0.004 * y)] for x, y in burr]}},
         "paths": paths},
        grid=25, ambient=0.1)


SCENES = {"curved-sine": curved_sine, "undercut": undercut, "square": square,
          "cracks": cracks, "grooves": grooves, "scratches": scratches}


def write() -> None:
    for name, make in SCENES.items():
        (HERE / f"{name}.json").write_text(json.dumps(make(), indent=2) + "\n")


if __name__ == "__main__":
    write()
