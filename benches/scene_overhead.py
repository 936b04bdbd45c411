"""What the Python side of a scene costs (issue 8, item 1): loading a large scene against the
Rust bake of it, and the Python overhead of a re-render where only the camera changes.

- ``from_json``: ``Scene.from_json`` of the text of a generated scene of ``--paths`` short
  polylines (default 100,000), best of ``--repeat``, against the bake time the core reports
  for the same surface (``groovers.info(scene)["bake_seconds"]``, measured in Rust around
  the bake alone) in the same process: the ratio is from_json / bake. Then ``from_dict`` of
  the same scene as a dict; ``first frame``, from the text to a 64 x 64 render (load, bake,
  upload; the shaders compiled before); and ``builders``: the same scene made in Python of ``Path``
  objects (their making timed apart from the ``Scene`` made of them, which validates them).
- ``re-render``: for scenes of 10 and 10,000 paths, each call builds a new ``Camera`` and a
  new ``Scene`` from the old one's parts and renders it 16 x 16; the whole call is timed and
  its GPU part (``Frame.gpu_seconds``: submit to readback) subtracted, so what is left is
  what Python and the bindings add. Median and p90 over ``--calls`` calls, after a warm-up
  render that bakes, uploads and compiles once. Beside it, the Python part alone: the call
  minus the native renderer call it makes (timed around it by a stand-in for the shared
  renderer), which leaves out wgpu's per-frame work on the CPU (encoding, bind groups,
  readback mapping) that wall - GPU counts.

Run from a checkout: .venv/bin/python benches/scene_overhead.py [--paths N] [--calls N]
"""

from __future__ import annotations

import argparse
import json
import math
import random
import statistics
import time
from typing import Any

import groovers
from groovers import _render


def scene_dict(paths: int, seed: int = 1) -> dict[str, Any]:
    """A unit plane with `paths` random scratches of 2 to 4 points (a V profile)."""
    rng = random.Random(seed)
    items = []
    for _ in range(paths):
        x, y = rng.uniform(0.05, 0.95), rng.uniform(0.05, 0.95)
        points = [[x, y]]
        for _ in range(rng.randint(1, 3)):
            a = rng.uniform(0, 2 * math.pi)
            x = min(0.99, max(0.01, x + 0.01 * math.cos(a)))
            y = min(0.99, max(0.01, y + 0.01 * math.sin(a)))
            points.append([x, y])
        items.append({"points": points, "profile": "v"})
    return {
        "groovers_scene": 1,
        "camera": {"eye": [0.5, -0.6, 0.8], "target": [0.5, 0.5, 0.0],
                   "projection": "perspective", "fov_y_deg": 40},
        "lights": [{"type": "directional", "to_light": [0.3, -0.4, 0.85]}],
        "mesh": {"type": "plane"},
        "surface": {
            "base_material": "stone",
            "materials": {"stone": {"diffuse": [0.6, 0.55, 0.5]}},
            "profiles": {"v": {"points": [[-0.0005, 0], [0, -0.0004], [0.0005, 0]]}},
            "paths": items,
        },
        "render": {"width": 16, "height": 16},
    }


def scene_json(paths: int) -> str:
    """The text of :func:`scene_dict`'s scene."""
    return json.dumps(scene_dict(paths))


def _best(load: Any, repeat: int) -> tuple[float, Any]:
    """(the shortest of `repeat` calls of `load()`, in seconds; its last result)."""
    times, result = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        result = load()
        times.append(time.perf_counter() - t)
    return min(times), result


def from_json(paths: int, repeat: int) -> None:
    d = scene_dict(paths)
    text = json.dumps(d)
    best, scene = _best(lambda: groovers.Scene.from_json(text), repeat)
    bake = groovers.info(scene)["bake_seconds"]
    print(f"from_json: {paths} paths, {len(text) / 1e6:.1f} MB of JSON: {best:.3f} s (best of "
          f"{repeat}); Rust bake {bake:.3f} s; ratio {best / bake:.2f}")
    best, _ = _best(lambda: groovers.Scene.from_dict(d), repeat)
    print(f"from_dict: the same scene as a dict: {best:.3f} s (best of {repeat}); ratio to the "
          f"bake {best / bake:.2f}")
    groovers.render(groovers.Scene.from_json(scene_json(8)), 16, 16)  # compile the shaders
    best, _ = _best(lambda: groovers.render(groovers.Scene.from_json(text), 64, 64), repeat)
    print(f"first frame: from_json, bake, upload and a 64 x 64 render: {best:.3f} s (best of "
          f"{repeat})")
    made, paths_made = _best(lambda: builder_paths(d), repeat)
    best, _ = _best(lambda: builder_scene(d, paths_made), repeat)
    print(f"builders: {paths} Path objects made in {made:.3f} s, the Scene of them in "
          f"{best:.3f} s (best of {repeat}); ratio of the Scene to the bake {best / bake:.2f}")


def builder_paths(d: dict[str, Any]) -> list[groovers.Path]:
    """The scene's paths as :class:`groovers.Path` objects."""
    return [groovers.Path(p["points"], p["profile"]) for p in d["surface"]["paths"]]


def builder_scene(d: dict[str, Any], paths: list[groovers.Path]) -> groovers.Scene:
    """The scene of `d` made with the builders, of `paths` (a new Surface, so validated)."""
    c = d["camera"]
    surface = groovers.Surface(
        "stone", {"stone": groovers.Material((0.6, 0.55, 0.5))},
        {"v": groovers.Profile(d["surface"]["profiles"]["v"]["points"])}, paths)
    return groovers.Scene(
        groovers.Camera(c["eye"], c["target"], fov_y_deg=c["fov_y_deg"]), surface,
        [groovers.DirectionalLight((0.3, -0.4, 0.85))],
        render=groovers.RenderSettings(16, 16))


class _TimedRenderer:
    """The shared renderer, with each native render call timed (`last`, seconds)."""

    def __init__(self, inner: Any) -> None:
        self.inner, self.last = inner, 0.0

    def __getattr__(self, name: str) -> Any:
        attr = getattr(self.inner, name)
        if name not in ("render", "render_scene"):
            return attr

        def timed(*args: Any) -> Any:
            t = time.perf_counter()
            try:
                return attr(*args)
            finally:
                self.last = time.perf_counter() - t

        return timed


def rerender(paths: int, calls: int) -> None:
    scene = groovers.Scene.from_dict(scene_dict(paths))
    groovers.render(scene, 16, 16)  # bake, upload, compile: once
    timed = _TimedRenderer(_render._renderer("auto"))
    _render._renderers["auto"] = timed  # type: ignore[assignment]
    overhead, python = [], []
    for i in range(calls):
        a = 2 * math.pi * i / calls
        t = time.perf_counter()
        camera = groovers.Camera(eye=(0.5 + 0.8 * math.cos(a), 0.5 + 0.8 * math.sin(a), 0.7),
                                 target=(0.5, 0.5, 0))
        moved = groovers.Scene(camera, scene.surface, lights=scene.lights, ambient=scene.ambient,
                               background=scene.background, mesh=scene.mesh, render=scene.render)
        frame = groovers.render(moved, 16, 16)
        wall = time.perf_counter() - t
        overhead.append(wall - (frame.gpu_seconds or 0.0))
        python.append(wall - timed.last)
    _render._renderers["auto"] = timed.inner
    overhead.sort()
    python.sort()
    print(f"re-render: {paths} paths, camera only, over {calls} calls: wall - GPU median "
          f"{1e3 * statistics.median(overhead):.3f} ms (p90 "
          f"{1e3 * overhead[int(0.9 * len(overhead))]:.3f}); Python part (wall - native "
          f"render call) median {1e3 * statistics.median(python):.3f} ms (p90 "
          f"{1e3 * python[int(0.9 * len(python))]:.3f})")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--paths", type=int, default=100_000)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--calls", type=int, default=200)
    p.add_argument("--skip-load", action="store_true", help="only the re-render figures")
    args = p.parse_args()
    if not args.skip_load:
        from_json(args.paths, args.repeat)
    for paths in (10, 10_000):
        rerender(paths, args.calls)


if __name__ == "__main__":
    main()
