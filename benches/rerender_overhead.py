"""Python overhead of a re-render where only the camera changes (issue 4): no re-bake, no
re-upload. Each call of groovers.render(scene, ...) with a new camera is timed whole and its
GPU part (Frame.gpu_seconds: submit to readback) subtracted; tiny frames keep the GPU part small.

Run from a checkout: .venv/bin/python benches/rerender_overhead.py [--calls N]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import groovers
from groovers._render import _baked, _renderer

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--calls", type=int, default=200)
    p.add_argument("--scene", default=str(EXAMPLES / "brick-wall.json"))
    args = p.parse_args()
    scene = groovers.Scene.from_json(args.scene)
    groovers.render(scene, 16, 16)  # bake, upload, compile: once
    baked, uploads = _baked(scene), _renderer("auto").uploads
    overhead = []
    for i in range(args.calls):
        a = 2 * math.pi * i / args.calls
        camera = groovers.Camera(eye=(0.5 + 0.8 * math.cos(a), 0.5 + 0.8 * math.sin(a), 0.7), target=(0.5, 0.5, 0))
        moved = groovers.Scene(camera, scene.surface, lights=scene.lights, ambient=scene.ambient,
                               background=scene.background, mesh=scene.mesh, render=scene.render)
        t = time.perf_counter()
        frame = groovers.render(moved, 16, 16)
        wall = time.perf_counter() - t
        overhead.append(wall - (frame.gpu_seconds or 0.0))
    assert _baked(scene) is baked and _renderer("auto").uploads == uploads, "nothing re-baked or re-uploaded"
    print(f"{Path(args.scene).stem}: {len(scene.surface.paths)} paths; Python overhead per re-render "
          f"(wall − GPU) median {1e3 * statistics.median(overhead):.2f} ms, "
          f"p90 {1e3 * sorted(overhead)[int(0.9 * len(overhead))]:.2f} ms over {args.calls} calls")


if __name__ == "__main__":
    main()
