"""The README's comparison picture: one view of the brick wall rendered by relief mapping
(512² height map), real geometry (257² vertices) and groovers, side by side.

Run from a checkout: .venv/bin/python benches/comparison_picture.py [OUT.png]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import frame as bench  # benches/frame.py, beside this file
from groovers import _native
from groovers._render import _baked, _renderer, _view_json
from groovers.maps import bake_maps
from groovers.scene import Scene

ROOT = Path(__file__).resolve().parent.parent


def main(out: Path, size: int = 400) -> None:
    camera = {"eye": [0.3, 0.28, 0.09], "target": [0.42, 0.45, 0.0], "up": [0, 0, 1],
              "projection": "perspective", "fov_y_deg": 35.0}
    scene = Scene.from_dict(bench._with_view(bench.scenes()["brick wall"][0], camera))
    view = _view_json(scene.to_dict())
    r = _renderer("auto")
    b = bench._baselines.BaselineRenderer(r)
    baked = _baked(scene)
    sx = tuple(scene.to_dict()["mesh"]["size"])
    m = bake_maps(baked, 512)
    relief = bench._baselines.ReliefSurface(m.height, m.normal, m.material, sx, materials=baked)
    mm = bake_maps(baked, 1024)
    exact = bench._baselines.MeshSurface.exact_vertex_heights(baked, 257)
    mesh = bench._baselines.MeshSurface(mm.height, mm.normal, mm.material, sx, 257, materials=baked,
                                        vertex_heights=exact)
    images = [
        b.render_relief(relief, view, size, size, ["color"])["color"],
        b.render_mesh(mesh, view, size, size, ["color"])["color"],
        r.render(baked, view, size, size, ["color"])["color"],
    ]
    gap = np.zeros((size, 6, 4), dtype=np.uint8)
    gap[..., 3] = 255
    row = np.concatenate([images[0], gap, images[1], gap, images[2]], axis=1)
    out.write_bytes(_native.encode_png(np.ascontiguousarray(row)))
    print(f"wrote {out}: relief mapping 512² | geometry 257² | groovers")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "images" / "comparison.png")
