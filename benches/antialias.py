"""The cost of antialiasing (issue 9 item 5): the frame time of ``render.antialias`` = "auto",
of "auto" with its line sampling off (``GROOVERS_AUTO_LINES=off``: every queued pixel sampled)
and of = 4 (4 x 4 supersampling) against "none", on the bench scenes of benches/frame.py (its
cameras, lights and settings), in one run on one adapter.

For each scene and distance: the median frame time over ``frames`` frames after warm-up
(submission to completion, no readback), the modes' frames interleaved, one of each in turn, so
that a change of the machine's load falls on all of them alike and the ratios hold. Prints a
markdown table; timings are never asserted anywhere.

Run from a checkout: ``python benches/antialias.py [--size 1024] [--frames 5] [--scene NAME]
[--distance far|close]``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import frame  # noqa: E402  (benches/frame.py: the bench scenes)

from groovers._render import _baked, _renderer, _view_json  # noqa: E402
from groovers.scene import Scene  # noqa: E402

#: The modes timed, "none" first (the ratios' denominator): their label, `render.antialias`,
#: and whether "auto" line-samples (crates/groovers-gpu/shaders/surface/lines.wgsl).
MODES: tuple[tuple[str, str | int, bool], ...] = (
    ("none", "none", True), ("auto", "auto", True), ("auto, sampled", "auto", False),
    ("4x4", 4, True))


def _time(r: object, baked: object, view: str, size: int, count: int, lines: bool) -> list[float]:
    """`count` frames' seconds, with "auto"'s line sampling on or off."""
    if lines:
        os.environ.pop("GROOVERS_AUTO_LINES", None)
    else:
        os.environ["GROOVERS_AUTO_LINES"] = "off"
    try:
        return r.time_frames(baked, view, size, size, count)  # type: ignore[attr-defined]
    finally:
        os.environ.pop("GROOVERS_AUTO_LINES", None)


def run(size: int, frames: int, warmup: int, only: Sequence[str],
        distances: Sequence[str] = ()) -> list[dict[str, object]]:
    """Times every mode on every bench scene (or those named in `only`) and distance (or those
    named in `distances`)."""
    r = _renderer("auto")
    rows: list[dict[str, object]] = []
    for name, (base, shift_v) in frame.scenes().items():
        if only and name not in only:
            continue
        for distance, camera in frame.CAMERAS.items():
            if distances and distance not in distances:
                continue
            d = frame._with_view(base, camera, shift_v)
            baked = _baked(Scene.from_dict(d))
            views = []
            for _, mode, lines in MODES:
                d["render"]["antialias"] = mode
                views.append((_view_json(Scene.from_dict(d).to_dict()), lines))
            for view, lines in views:
                _time(r, baked, view, size, warmup, lines)
            times: list[list[float]] = [[] for _ in MODES]
            for _ in range(frames):
                for t, (view, lines) in zip(times, views):
                    t.extend(_time(r, baked, view, size, 1, lines))
            ms = [1e3 * statistics.median(t) for t in times]
            labels = [label for label, _, _ in MODES]
            row = {"scene": name, "distance": distance,
                   **{f"{m} ms": v for m, v in zip(labels, ms)},
                   **{f"{m} / none": v / ms[0] for m, v in zip(labels[1:], ms[1:])}}
            rows.append(row)
            print(json.dumps(row), flush=True)
    return rows


def markdown(rows: Sequence[dict[str, object]]) -> str:
    """The rows as a markdown table."""
    keys = list(rows[0]) if rows else []
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    for row in rows:
        cells = [f"{v:.2f}" if isinstance(v, float) else str(v) for v in row.values()]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    p = argparse.ArgumentParser(prog="benches/antialias.py",
                                description="frame time of antialias auto and 4 against none")
    p.add_argument("--size", type=int, default=1024, help="frame side in pixels (default 1024)")
    p.add_argument("--frames", type=int, default=5, help="timed frames per mode (default 5)")
    p.add_argument("--warmup", type=int, default=1, help="untimed frames per mode (default 1)")
    p.add_argument("--scene", action="append", default=[], help="only this bench scene (repeatable)")
    p.add_argument("--distance", action="append", default=[], choices=sorted(frame.CAMERAS),
                   help="only this camera distance (repeatable)")
    a = p.parse_args(argv)
    print(markdown(run(a.size, a.frames, a.warmup, a.scene, a.distance)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
