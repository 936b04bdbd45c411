"""Renders the README's pictures into docs/images: the six examples of its table with
``antialias="auto"`` at their own sizes, the brick wall's close-up pair (point sampling
beside "auto", a crop of the far wall enlarged 3 times with each pixel kept square, so the
stair-steps of "none" and their absence under "auto" show), and the examples on meshes
(examples/meshes/, point-sampled: antialiasing is the plane's only so far).

Run from a checkout after scripts/setup.sh: ``.venv/bin/python scripts/readme_images.py``
(several minutes on lavapipe: "auto" traces 64 rays for each pixel near a feature);
``--meshes`` renders the mesh examples only.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from PIL import Image

import groovers

ROOT = Path(__file__).resolve().parent.parent
IMAGES = ROOT / "docs" / "images"
#: The README's table, in its order.
EXAMPLES = ("crossing-grooves", "ridge-and-groove", "dovetail-grazing", "brick-wall",
            "closed-square", "free-scratches")
#: The close-up's crop of the brick wall at its own 1024 x 768 (x, y, width, height): the far
#: corner, where the mortar runs thin and the plane's edge cuts the pixels; and how much it is
#: enlarged.
CLOSE_UP = (420, 228, 180, 120)
ENLARGE = 3
#: Between the pair, in pixels of the enlarged image.
GAP = 8
#: The examples on meshes, in the README's order, and the size they are shown at.
MESH_EXAMPLES = ("scratched-sphere", "fluted-column", "torus-model")
MESH_SIZE = (512, 384)


def meshes() -> None:
    for name in MESH_EXAMPLES:
        path = ROOT / "examples" / "meshes" / f"{name}.json"
        groovers.render(path, *MESH_SIZE).save_png(IMAGES / f"mesh-{name}.png")
        print(f"docs/images/mesh-{name}.png", flush=True)


def main() -> None:
    meshes()
    if "--meshes" in sys.argv[1:]:
        return
    for name in EXAMPLES:
        scene = json.loads((ROOT / "examples" / f"{name}.json").read_text())
        groovers.render(scene, antialias="auto").save_png(IMAGES / f"{name}.png")
        print(f"docs/images/{name}.png", flush=True)
    scene = json.loads((ROOT / "examples" / "brick-wall.json").read_text())
    x, y, w, h = CLOSE_UP
    crops = []
    for mode in ("none", "auto"):
        color = groovers.render(scene, antialias=mode).color[y:y + h, x:x + w]
        crops.append(np.repeat(np.repeat(color, ENLARGE, axis=0), ENLARGE, axis=1))
    gap = np.full((h * ENLARGE, GAP, 4), 255, dtype=np.uint8)
    pair = np.concatenate([crops[0], gap, crops[1]], axis=1)
    Image.fromarray(pair, "RGBA").save(IMAGES / "brick-wall-close-up.png", optimize=True)
    print("docs/images/brick-wall-close-up.png")


if __name__ == "__main__":
    main()
