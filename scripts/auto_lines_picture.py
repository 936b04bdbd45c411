"""Renders docs/images/auto-lines.png: where "auto" antialiasing line-samples a pixel and how far
its result is from the 16 x 16 reference (issue 9's report: where the paper's approximation
shows). Four panels of one example at 256 x 192, enlarged 2 times with each pixel kept square:

1. ``antialias="auto"``;
2. the pixels whose colour line sampling changes (red: they differ from the same frame with
   line sampling off, ``GROOVERS_AUTO_LINES=off``), the other pixels "auto" queues (blue:
   sampled at 64 positions, or line-sampled to the same 8-bit colour as the samples give; a
   queued pixel whose colour equals its point sample shows as kept), and those that keep
   their point sample (grey);
3. and 4. the difference from the renderer's own 16 x 16 supersampled image (the reference the
   tests hold to the ground-truth tracer), the largest over the RGB channels, times 16 (white:
   16 levels or more), with line sampling and with every queued pixel sampled.

Run from a checkout after scripts/setup.sh: ``.venv/bin/python scripts/auto_lines_picture.py
[EXAMPLE]`` (a couple of minutes on lavapipe: the reference traces 256 rays a pixel).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

import groovers

ROOT = Path(__file__).resolve().parent.parent
SIZE = (256, 192)
ENLARGE = 2
GAP = 6


def _render(scene: dict[str, Any], antialias: str | int, lines: bool = True) -> np.ndarray:
    if lines:
        os.environ.pop("GROOVERS_AUTO_LINES", None)
    else:
        os.environ["GROOVERS_AUTO_LINES"] = "off"
    try:
        return groovers.render(scene, *SIZE, antialias=antialias).color
    finally:
        os.environ.pop("GROOVERS_AUTO_LINES", None)


def _psnr(a: np.ndarray, b: np.ndarray) -> float:
    mse = float(np.mean((a[..., :3].astype(float) - b[..., :3].astype(float)) ** 2))
    return float("inf") if mse == 0 else float(10 * np.log10(255.0**2 / mse))


def _difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    diff = np.abs(a[..., :3].astype(int) - b[..., :3].astype(int)).max(axis=-1)
    grey = np.clip(diff * 16, 0, 255).astype(np.uint8)
    return np.dstack([grey, grey, grey])


def main(argv: list[str]) -> int:
    """Command-line entry point."""
    name = argv[0] if argv else "crossing-grooves"
    scene = json.loads((ROOT / "examples" / f"{name}.json").read_text())
    point = _render(scene, "none")
    auto = _render(scene, "auto")
    sampled = _render(scene, "auto", lines=False)
    reference = _render(scene, 16)
    line = np.any(auto != sampled, axis=-1)
    queued = np.any(sampled != point, axis=-1) & ~line
    kinds = np.full(point.shape[:2] + (3,), 96, np.uint8)
    kinds[queued] = (40, 90, 230)
    kinds[line] = (230, 40, 40)
    panels = [auto[..., :3], kinds, _difference(auto, reference), _difference(sampled, reference)]
    w, h = SIZE[0] * ENLARGE, SIZE[1] * ENLARGE
    out = Image.new("RGB", (4 * w + 3 * GAP, h), (255, 255, 255))
    for i, panel in enumerate(panels):
        image = Image.fromarray(np.ascontiguousarray(panel)).resize((w, h), Image.Resampling.NEAREST)
        out.paste(image, (i * (w + GAP), 0))
    target = ROOT / "docs" / "images" / "auto-lines.png"
    out.save(target)
    print(f"{target.relative_to(ROOT)}: {int(line.sum())} pixels changed by line sampling, "
          f"{int(queued.sum())} other queued; largest difference from 16 x 16: "
          f"{int(_difference(auto, reference)[..., 0].max()) // 16} levels with lines, "
          f"{int(_difference(sampled, reference)[..., 0].max()) // 16} sampled; colour PSNR "
          f"{_psnr(auto, reference):.1f} dB with lines, {_psnr(sampled, reference):.1f} sampled")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
