"""How long exact meshes take (issue 12, item 4; docs/export-mesh.md): ``groovers.export_mesh``
of examples/brick-wall.json and of 10,000 random round-capped scratches (benches/frame.py's
generator), to .glb, with the triangle counts. Timing only; nothing is asserted.

Run from a checkout: .venv/bin/python benches/export_mesh.py [--scratches N] [--tolerance T]
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

import groovers
from frame import _scratches  # benches/frame.py: the scratch generator the frame bench uses

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _time(name: str, scene: groovers.Scene, tolerance: float) -> None:
    groovers.info(scene)  # bake first: the export's own time is what is measured
    with tempfile.TemporaryDirectory() as d:
        started = time.perf_counter()
        mesh = groovers.export_mesh(scene, os.path.join(d, "detail.glb"), tolerance)
        seconds = time.perf_counter() - started
        size = os.path.getsize(os.path.join(d, "detail.glb"))
    print(f"{name}: {seconds:.2f} s, {len(mesh.faces)} triangles, {len(mesh.vertices)} vertices,"
          f" {size / 1e6:.1f} MB .glb (tolerance {tolerance:g})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scratches", type=int, default=10_000)
    parser.add_argument("--tolerance", type=float, default=groovers.mesh_export.DEFAULT_TOLERANCE)
    args = parser.parse_args()
    brick = groovers.Scene.from_dict(json.loads((EXAMPLES / "brick-wall.json").read_text()))
    _time("brick wall", brick, args.tolerance)
    scratches = groovers.Scene.from_dict(_scratches(args.scratches))
    _time(f"{args.scratches} scratches", scratches, args.tolerance)


if __name__ == "__main__":
    main()
