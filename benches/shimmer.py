"""Shimmer of distant detail (issue 9 item 3): how much a frame changes from the one before while
the camera pans by a quarter of a pixel a frame, for ``render.antialias`` = "none", "auto" and
4 (4 x 4 supersampling), against the 16 x 16 reference (docs/semantics.md "Antialiasing").

The scenes are benches/frame.py's, seen by its far camera at a small size, where a pixel's
footprint is as wide as the features or wider (the 1000 scratches' grooves are 0.006 and 0.012
wide; at 128 x 128 a pixel covers about 0.01 of the plane). Each frame moves the eye and the
target by 0.25 pixel along the image's x axis, measured at the target (so the view direction
stays the same and the image slides). The figure is the mean absolute difference between
consecutive frames' 8-bit sRGB colour, over every pixel and channel, in levels. A moving image
changes even under a perfect filter, so the reference's own figure is the floor: the shimmer a
mode adds is its figure less the reference's.

Run from a checkout: ``python benches/shimmer.py [--size 128] [--frames 8] [--scene NAME]``.
Prints one JSON row per scene and a markdown table; nothing is asserted.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import frame  # noqa: E402  (benches/frame.py: the bench scenes)

import groovers  # noqa: E402
from groovers.scene import Scene  # noqa: E402

#: The modes measured; the last is the reference (docs/semantics.md: 16 x 16, box filter).
MODES: tuple[str | int, ...] = ("none", "auto", 4, 16)
#: The pan per frame, in pixels.
STEP_PIXELS = 0.25


def _panned(d: dict[str, Any], size: int, k: int) -> dict[str, Any]:
    """`d` with its (perspective) camera moved by k steps along the image's x axis."""
    d = json.loads(json.dumps(d))
    c = d["camera"]
    eye, target = np.array(c["eye"], float), np.array(c["target"], float)
    forward = target - eye
    right = np.cross(forward, np.array(c["up"], float))
    right /= np.linalg.norm(right)
    # One pixel at the target: the image's height there over its rows.
    pixel = 2 * np.linalg.norm(forward) * math.tan(math.radians(c["fov_y_deg"]) / 2) / size
    shift = right * (k * STEP_PIXELS * pixel)
    c["eye"], c["target"] = list(eye + shift), list(target + shift)
    return d


def shimmer(d: dict[str, Any], size: int, frames: int, mode: str | int) -> tuple[float, float]:
    """(mean absolute frame-to-frame difference in 8-bit levels, seconds a frame) of `mode`."""
    surface = Scene.from_dict(d).surface  # one bake for every frame
    previous = None
    diffs = []
    start = time.perf_counter()
    for k in range(frames):
        panned = Scene.from_dict(_panned(d, size, k))
        scene = Scene(panned.camera, surface, panned.lights, panned.ambient, panned.background,
                      panned.mesh, panned.render)
        color = groovers.render(scene, size, size, antialias=mode).color[..., :3].astype(float)
        if previous is not None:
            diffs.append(float(np.abs(color - previous).mean()))
        previous = color
    return float(np.mean(diffs)), (time.perf_counter() - start) / frames


def run(size: int, frames: int, only: Sequence[str]) -> list[dict[str, Any]]:
    """One row per bench scene (or those named in `only`) at the far camera."""
    rows = []
    for name, (base, shift_v) in frame.scenes().items():
        if only and name not in only:
            continue
        d = frame._with_view(base, frame.CAMERAS["far"], shift_v)
        row: dict[str, Any] = {"scene": name}
        for mode in MODES:
            level, seconds = shimmer(d, size, frames, mode)
            row[f"{mode}"] = level
            row[f"{mode} s/frame"] = seconds
        reference = row[f"{MODES[-1]}"]
        for mode in MODES[:-1]:
            row[f"{mode} excess"] = row[f"{mode}"] - reference
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def markdown(rows: Sequence[dict[str, Any]]) -> str:
    """The rows as a markdown table: each mode's figure (levels) and its excess over the
    reference's."""
    head = ["scene"] + [f"{m}" for m in MODES] + [f"{m} − reference" for m in MODES[:-1]]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        cells = [row["scene"]] + [f"{row[f'{m}']:.2f}" for m in MODES]
        cells += [f"{row[f'{m} excess']:.2f}" for m in MODES[:-1]]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    p = argparse.ArgumentParser(prog="benches/shimmer.py",
                                description="frame-to-frame change while panning, per mode")
    p.add_argument("--size", type=int, default=128, help="image side in pixels (default 128)")
    p.add_argument("--frames", type=int, default=8, help="frames per mode (default 8)")
    p.add_argument("--scene", action="append", default=[],
                   help="a bench scene to measure (repeatable; default: all)")
    args = p.parse_args(argv)
    print(markdown(run(args.size, args.frames, args.scene)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
