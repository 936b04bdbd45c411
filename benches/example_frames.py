"""Frame times of the examples (issue 2): median of 10 frames after warm-up, at 1024×768.

Run: .venv/bin/python benches/example_frames.py [--width W --height H --frames N]

Two figures per example, both measured in this process on the adapter wgpu picks:
- gpu: submit to completion of one frame (colour only, no readback) — the shader's cost;
- render: one whole groovers.render(scene, aovs=("color",)) call from Python, readback and the
  numpy array included — what a script pays per frame once the surface is baked and uploaded.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import groovers
from groovers import _native

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--width", type=int, default=1024)
    p.add_argument("--height", type=int, default=768)
    p.add_argument("--frames", type=int, default=10)
    p.add_argument("--warmup", type=int, default=2)
    args = p.parse_args(argv)
    renderer = _native.Renderer("auto")
    adapter = renderer.adapter_info()
    print(f"adapter: {adapter['name']} ({adapter['backend']}), {args.width}x{args.height}, "
          f"median of {args.frames} after {args.warmup} warm-up frames")
    results = {}
    for path in sorted(EXAMPLES.glob("*.json")):
        scene = groovers.Scene.from_json(path)
        d = scene.to_dict()
        baked = _native.BakedSurface(json.dumps(d))
        view = json.dumps({k: v for k, v in d.items() if k not in ("mesh", "surface")})
        renderer.time_frames(baked, view, args.width, args.height, args.warmup)
        gpu = renderer.time_frames(baked, view, args.width, args.height, args.frames)
        walls = []
        for _ in range(args.warmup + args.frames):
            t = time.perf_counter()
            groovers.render(scene, args.width, args.height)
            walls.append(time.perf_counter() - t)
        walls = walls[args.warmup:]
        results[path.stem] = {"gpu_ms": 1e3 * statistics.median(gpu), "render_ms": 1e3 * statistics.median(walls)}
        print(f"{path.stem:20s} gpu {results[path.stem]['gpu_ms']:8.1f} ms   "
              f"render() {results[path.stem]['render_ms']:8.1f} ms", flush=True)
    json.dump({"adapter": adapter, "width": args.width, "height": args.height, "results": results},
              sys.stdout if False else open(Path(__file__).parent / "example_frames.json", "w"), indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
