"""Makes the scenes of examples/meshes/: features on meshes other than the plane
(docs/semantics.md, "Meshes").

| file | what it shows |
|---|---|
| scratched-sphere.json | the paper's Fig. 7 bottom right as the paper has it: scratches with burrs (a multi-facet profile) on a stone sphere |
| fluted-column.json | a cylinder column: flutes around it, carved rings and a raised band across its UV seam |
| torus-model.json | a mesh read from a file (torus.glb, written here with its UVs): grooves along and around the tube |

The scratches are random but seeded, so the files are the same on every run. Run from the
repository root to write them (and torus.glb) again:

    python examples/meshes/make_meshes.py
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
#: The torus of torus.glb: major and minor radii.
TORUS = (0.6, 0.22)


def _r(x: float) -> float:
    return round(x, 5)


def _scene(eye: list[float], mesh: dict[str, Any], surface: dict[str, Any],
           fov: float = 36.0, target: tuple[float, float, float] = (0, 0, 0)) -> dict[str, Any]:
    return {
        "groovers_scene": 1,
        "camera": {"eye": eye, "target": list(target), "up": [0, 0, 1],
                   "projection": "perspective", "fov_y_deg": fov},
        "lights": [
            {"type": "directional", "to_light": [0.5, -0.45, 0.75], "color": [1, 0.96, 0.9],
             "intensity": 0.95},
            {"type": "directional", "to_light": [-0.6, -0.2, 0.3], "color": [0.7, 0.8, 1.0],
             "intensity": 0.25},
        ],
        "ambient": [0.1, 0.1, 0.11],
        "background": BACKGROUND,
        "mesh": mesh,
        "surface": surface,
        "render": {"width": 1024, "height": 768, "shadows": True},
    }


def scratched_sphere(count: int = 70, seed: int = 7) -> dict[str, Any]:
    """Fig. 7 bottom right: scratches with burrs thrown up either side, crossing each other, on
    a stone sphere of radius 0.5 (texture space [0, π] × [0, π/2], away from the poles)."""
    rng = random.Random(seed)
    radius = 0.5
    u_max, v_max = 2 * math.pi * radius, math.pi * radius
    paths = []
    while len(paths) < count:
        a = (rng.uniform(0.05, u_max - 0.05), rng.uniform(0.25 * v_max, 0.75 * v_max))
        angle = rng.gauss(0.4, 0.5) if rng.random() < 0.7 else rng.uniform(0, math.pi)
        length = rng.uniform(0.12, 0.4)
        bend = rng.uniform(-0.6, 0.6) / length * 0.05
        pts = []
        for i in range(6):
            t = i / 5 * length
            h = angle + bend * t
            pts.append([a[0] + t * math.cos(h), a[1] + t * math.sin(h)])
        if not all(0.02 < x < u_max - 0.02 and 0.2 * v_max < y < 0.8 * v_max for x, y in pts):
            continue
        paths.append({"points": [[_r(x), _r(y)] for x, y in pts],
                      "profile": rng.choice(["fine", "coarse"]), "material": "scratch",
                      "cap": "round"})
    burr = [[-1.0, 0], [-0.78, 0.22], [-0.55, -0.55], [-0.2, -0.9], [0.05, -0.55],
            [0.35, -1.0], [0.6, -0.5], [0.82, 0.2], [1.0, 0]]
    return _scene(
        [1.0, -1.15, 0.6],
        {"type": "sphere", "radius": radius, "segments": [128, 64]},
        {"base_material": "stone",
         "materials": {"stone": STONE,
                       "scratch": {"diffuse": [0.45, 0.41, 0.36], "specular": [0.2, 0.2, 0.2],
                                   "shininess": 30}},
         "profiles": {"fine": {"points": [[_r(0.006 * x), _r(0.005 * y)] for x, y in burr]},
                      "coarse": {"points": [[_r(0.01 * x), _r(0.008 * y)] for x, y in burr]}},
         "paths": paths})


def fluted_column() -> dict[str, Any]:
    """A column of radius 0.3 and height 1.6: 20 flutes (round-bottomed grooves) between two
    carved rings at each end, and a raised band at mid-height that crosses the UV seam (u = 0,
    the +x side) unbroken."""
    radius, height = 0.3, 1.6
    u_max = 2 * math.pi * radius
    flute = [[-0.022, 0]] + [[_r(0.022 * math.cos(a)), _r(-0.016 * math.sin(a))]
                             for a in (math.pi * k / 8 for k in range(7, 0, -1))] + [[0.022, 0]]
    paths = [{"points": [[_r(u_max * (k + 0.5) / 20), 0.22], [_r(u_max * (k + 0.5) / 20), 0.72]],
              "profile": "flute", "material": "shade", "cap": "round"} for k in range(20)]
    paths += [{"points": [[_r(u_max * (k + 0.5) / 20), 0.88], [_r(u_max * (k + 0.5) / 20), 1.38]],
               "profile": "flute", "material": "shade", "cap": "round"} for k in range(20)]
    for v in (0.1, 0.16, 1.44, 1.5):
        paths.append({"points": [[0, v], [_r(u_max), v]], "profile": "ring", "material": "shade"})
    paths.append({"points": [[0, 0.8], [_r(u_max), 0.8]], "profile": "band",
                  "material": "stone"})
    return _scene(
        [0.8, -0.95, 0.55],
        {"type": "cylinder", "radius": radius, "height": height, "segments": [128, 1]},
        {"base_material": "stone",
         "materials": {"stone": STONE,
                       "shade": {"diffuse": [0.5, 0.45, 0.39], "specular": [0.05, 0.05, 0.05],
                                 "shininess": 16}},
         "profiles": {"flute": {"points": flute},
                      "ring": {"points": [[-0.012, 0], [0, -0.012], [0.012, 0]]},
                      "band": {"points": [[-0.03, 0], [-0.02, 0.012], [0.02, 0.012],
                                          [0.03, 0]]}},
         "paths": paths},
        fov=40.0, target=(0, 0, 0.12))


def torus_model() -> dict[str, Any]:
    """torus.glb, read as a file mesh (its UVs in [0, 1]² scaled to the tube's lengths): rings
    around the tube and grooves along it, each short of the UVs' seams (a file's UVs do not
    wrap)."""
    big, small = TORUS
    su, sv = 2 * math.pi * big, 2 * math.pi * small
    paths = [{"points": [[_r(su * (k + 0.5) / 16), 0.03], [_r(su * (k + 0.5) / 16), _r(sv - 0.03)]],
              "profile": "v", "material": "groove"} for k in range(16)]
    paths += [{"points": [[0.03, _r(sv * f)], [_r(su - 0.03), _r(sv * f)]], "profile": "v",
               "material": "groove"} for f in (0.25, 0.5, 0.75)]
    return _scene(
        [1.05, -1.35, 1.05],
        {"type": "file", "path": "torus.glb", "uv_scale": [_r(su), _r(sv)]},
        {"base_material": "brass",
         "materials": {"brass": {"diffuse": [0.55, 0.42, 0.2], "specular": [0.6, 0.55, 0.4],
                                 "shininess": 40},
                       "groove": {"diffuse": [0.3, 0.22, 0.1], "specular": [0.2, 0.2, 0.2],
                                  "shininess": 20}},
         "profiles": {"v": {"points": [[-0.015, 0], [0, -0.012], [0.015, 0]]}},
         "paths": paths})


def write_torus(path: pathlib.Path, around: int = 96, tube: int = 48) -> None:
    """A torus with UVs (u along the ring, v around the tube, both in [0, 1]) as a GLB file."""
    import numpy as np
    import trimesh

    big, small = TORUS
    i, j = np.meshgrid(np.arange(around + 1), np.arange(tube + 1), indexing="ij")
    phi, theta = 2 * np.pi * i / around, 2 * np.pi * j / tube
    centre = np.stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)], axis=-1)
    normal = centre * np.cos(theta)[..., None] + np.array([0, 0, 1.0]) * np.sin(theta)[..., None]
    positions = (big * centre + small * normal).reshape(-1, 3)
    uvs = np.stack([i / around, j / tube], axis=-1).reshape(-1, 2)
    k = lambda a, b: a * (tube + 1) + b  # noqa: E731
    faces = []
    for a in range(around):
        for b in range(tube):
            faces += [[k(a, b), k(a + 1, b), k(a + 1, b + 1)], [k(a, b), k(a + 1, b + 1), k(a, b + 1)]]
    mesh = trimesh.Trimesh(positions, np.array(faces), vertex_normals=normal.reshape(-1, 3),
                           visual=trimesh.visual.TextureVisuals(uv=uvs), process=False)
    mesh.export(path)


SCENES = {"scratched-sphere": scratched_sphere, "fluted-column": fluted_column,
          "torus-model": torus_model}


def write() -> None:
    for name, make in SCENES.items():
        (HERE / f"{name}.json").write_text(json.dumps(make(), indent=2) + "\n")
    write_torus(HERE / "torus.glb")


if __name__ == "__main__":
    write()
