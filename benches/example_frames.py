"""Frame times of the examples (issue 2): median of 10 frames after warm-up, at 1024×768.

Run: .venv/bin/python benches/example_frames.py [--width W --height H --frames N]

Every example, those on meshes (examples/meshes/) included. Two figures per example, both measured in this process on the adapter wgpu picks:
- gpu: submit to completion of one frame (colour only, no readback) — the shader's cost;
- render: one whole groovers.render(scene, aovs=("color",)) call from Python, readback and the
  numpy array included — what a script pays per frame once the surface is baked and uploaded.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import groovers
from groovers import _native, _render

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--width", type=int, default=1024)
    p.add_argument("--height", type=int, default=768)
    p.add_argument("--frames", type=int, default=10)
    p.add_argument("--warmup", type=int, default=2)
    p.add_argument("--only", nargs="*", default=[],
                   help="examples whose name holds one of these (the others' figures are kept)")
    args = p.parse_args(argv)
    renderer = _native.Renderer("auto")
    adapter = renderer.adapter_info()
    print(f"adapter: {adapter['name']} ({adapter['backend']}), {args.width}x{args.height}, "
          f"median of {args.frames} after {args.warmup} warm-up frames")
    out = Path(__file__).parent / "example_frames.json"
    results = {}
    if args.only and out.exists():
        # A partial run keeps the other examples' figures.
        results = json.loads(out.read_text())["results"]
    paths = sorted(EXAMPLES.glob("*.json")) + sorted((EXAMPLES / "meshes").glob("*.json"))
    for path in paths:
        name = path.relative_to(EXAMPLES).with_suffix("").as_posix()
        if args.only and not any(o in name for o in args.only):
            continue
        scene = groovers.Scene.from_json(path)
        triangles = _render._triangles(scene)
        renderer.time_scene_frames(scene._native, args.width, args.height, args.warmup, triangles)
        gpu = renderer.time_scene_frames(scene._native, args.width, args.height, args.frames,
                                         triangles)
        walls = []
        for _ in range(args.warmup + args.frames):
            t = time.perf_counter()
            groovers.render(scene, args.width, args.height)
            walls.append(time.perf_counter() - t)
        walls = walls[args.warmup:]
        results[name] = {"gpu_ms": 1e3 * statistics.median(gpu), "render_ms": 1e3 * statistics.median(walls)}
        print(f"{name:24s} gpu {results[name]['gpu_ms']:8.1f} ms   "
              f"render() {results[name]['render_ms']:8.1f} ms", flush=True)
    with open(out, "w") as f:
        json.dump({"adapter": adapter, "width": args.width, "height": args.height,
                   "results": dict(sorted(results.items()))}, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
