"""Makes examples/engraved-text.json: carved text on a stone plaque (groovers.text).

"GROOVERS" in Hershey's Roman Duplex (a single-stroke font whose letters are drawn with double
strokes) as V-grooves, a line in Roman Simplex under it, and a border: a closed path with a
one-sided profile that cuts inwards. Run from the repository root to write the scene file again:

    python examples/engraved-text.py
"""

from __future__ import annotations

import pathlib

import groovers as g

SIZE = (1.0, 0.5)


def scene() -> g.Scene:
    """The plaque, seen from the lower left, lit from the upper left at a low angle."""
    big = g.text("GROOVERS", at=(0.5, 0.25), height=0.11, profile="v", font="rowmand",
                 material="groove", align="center", spacing=0.004)
    small = g.text("path-based surface detail", at=(0.5, 0.12), height=0.035, profile="fine",
                   material="groove", align="center")
    border = g.Path([(0.04, 0.04), (0.96, 0.04), (0.96, 0.46), (0.04, 0.46)], "border",
                    material="groove", closed=True)
    surface = g.Surface(
        "stone",
        {"stone": g.Material((0.62, 0.57, 0.5), (0.08, 0.08, 0.08), 16),
         "groove": g.Material((0.36, 0.31, 0.26), (0.2, 0.2, 0.2), 32)},
        {"v": g.Profile([(-0.008, 0.0), (0.0, -0.007), (0.008, 0.0)]),
         "fine": g.Profile([(-0.0025, 0.0), (0.0, -0.0025), (0.0025, 0.0)]),
         # x >= 0 only: left of a counter-clockwise path, inside the border.
         "border": g.Profile([(0.0, 0.0), (0.0, -0.006), (0.012, -0.006), (0.012, 0.0)])},
        [*big, *small, border],
    )
    return g.Scene(
        camera=g.Camera(eye=(0.5, -0.42, 0.62), target=(0.5, 0.24, 0.0), fov_y_deg=40),
        surface=surface,
        lights=[g.DirectionalLight((-0.5, 0.35, 0.45), (1.0, 0.96, 0.9), 0.95)],
        ambient=(0.12, 0.12, 0.13),
        background=(0.03, 0.035, 0.05, 1.0),
        mesh=g.Plane(SIZE),
        render=g.RenderSettings(1024, 640),
    )


if __name__ == "__main__":
    scene().to_json(pathlib.Path(__file__).with_suffix(".json"))
