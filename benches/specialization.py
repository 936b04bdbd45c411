"""What specialised pipelines buy (issue 7; crates/groovers-gpu/src/specialization.rs): the frame
time of the pipeline compiled for the surface's features against the general pipeline
(``GROOVERS_SPECIALIZE=off``), on the bench scenes of benches/frame.py, in one process.

For each scene and distance: the median frame time over ``frames`` frames after warm-up for both
(submission to completion, no readback; their frames interleaved, so that a change in the
machine's load falls on both alike), the ratio, and whether the two frames agree bit for bit in
every AOV (they must: what is dropped is code no segment runs).

Run from a checkout: ``python benches/specialization.py [--size 1024] [--frames 5]
[--scene NAME] [--check-size 128]``. Prints a markdown table.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import frame  # noqa: E402  (benches/frame.py: the bench scenes)
from antialias import markdown  # noqa: E402  (the table, as the antialiasing bench writes it)

import groovers  # noqa: E402
from groovers import _render as render_module  # noqa: E402
from groovers._render import _baked, _renderer, _view_json  # noqa: E402
from groovers.scene import Scene  # noqa: E402

AOVS = ("color", "position", "normal", "material", "depth")


def _uploaded(d: dict[str, Any], specialize: bool, size: int, check: int,
              renderers: dict[str, Any]) -> tuple[Any, Any, str, Any]:
    """A fresh bake of `d` uploaded with specialisation on or off (read at upload) by the
    renderer kept in `renderers` (one per setting, so that neither reuses the other's
    uploads): the renderer, the bake, its view, and a frame of every AOV at `check`² for the
    comparison."""
    if specialize:
        os.environ.pop("GROOVERS_SPECIALIZE", None)
    else:
        os.environ["GROOVERS_SPECIALIZE"] = "off"
    saved = render_module._renderers
    render_module._renderers = renderers
    try:
        scene = Scene.from_dict(d)
        baked = _baked(scene)
        view = _view_json(scene.to_dict())
        renderer = _renderer("auto")
        renderer.time_frames(baked, view, size, size, 1)  # type: ignore[attr-defined]
        images = groovers.render(scene, check, check, aovs=AOVS)
        return renderer, baked, view, images
    finally:
        render_module._renderers = saved
        os.environ.pop("GROOVERS_SPECIALIZE", None)


def _same(a: Any, b: Any) -> bool:
    for aov in AOVS:
        x, y = np.asarray(a[aov]), np.asarray(b[aov])
        if ((x != y) & ~(np.isnan(x) & np.isnan(y))).any():
            return False
    return True


def run(size: int, frames: int, warmup: int, check: int,
        only: Sequence[str] = ()) -> list[dict[str, object]]:
    """Times both pipelines on every bench scene (or those named in `only`) and distance."""
    general_renderers: dict[str, Any] = {}
    specialised_renderers: dict[str, Any] = {}
    rows: list[dict[str, object]] = []
    for name, (base, shift_v) in frame.scenes().items():
        if only and name not in only:
            continue
        for distance, camera in frame.CAMERAS.items():
            d = frame._with_view(base, camera, shift_v)
            general = _uploaded(d, False, size, check, general_renderers)
            specialised = _uploaded(d, True, size, check, specialised_renderers)
            times: list[list[float]] = [[], []]
            for _ in range(warmup + frames):
                for t, (renderer, baked, view, _) in zip(times, (general, specialised)):
                    t.extend(renderer.time_frames(baked, view, size, size, 1))
            g, s = (1e3 * statistics.median(t[warmup:]) for t in times)
            row = {"scene": name, "distance": distance, "general ms": g, "specialised ms": s,
                   "specialised / general": s / g, "identical": _same(general[3], specialised[3])}
            rows.append(row)
            print(json.dumps(row), flush=True)
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    p = argparse.ArgumentParser(prog="benches/specialization.py",
                                description="frame time of specialised against general pipelines")
    p.add_argument("--size", type=int, default=1024, help="frame side in pixels (default 1024)")
    p.add_argument("--frames", type=int, default=5, help="timed frames per pipeline (default 5)")
    p.add_argument("--warmup", type=int, default=1, help="untimed frames per pipeline (default 1)")
    p.add_argument("--check-size", type=int, default=128,
                   help="side of the frames compared bit for bit (default 128)")
    p.add_argument("--scene", action="append", default=[],
                   help="only this bench scene (repeatable)")
    a = p.parse_args(argv)
    print(markdown(run(a.size, a.frames, a.warmup, a.check_size, a.scene)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
