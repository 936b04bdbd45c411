"""Quality of ``render.antialias`` (issue 9's report): colour PSNR and the share of pixels off by
more than 8 levels in some channel, against the ground-truth tracer's 16 x 16 reference
(docs/semantics.md "Antialiasing"), for "none", "auto" and 4 (4 x 4 supersampling), on every
scene tests/test_antialias.py holds "auto" to its bars (the test scenes, the examples and the
line-sampling scenes), at the tests' size.

The scenes, the reference and both figures are the tests' own (tests/test_antialias.py), so the
table measures what the tests assert. Run from a checkout: ``python benches/antialias_quality.py
[--scene NAME]``. Prints one JSON row per scene and a markdown table; nothing is asserted.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import test_antialias as t  # noqa: E402  (the tests' scenes, reference and figures)

import groovers  # noqa: E402
import scenes  # noqa: E402  (tests/scenes.py)

#: The modes measured, by their `render.antialias` value.
MODES: tuple[str | int, ...] = ("none", "auto", 4)


def names() -> list[str]:
    """Every scene "auto" is held to the bars on, in the tests' order."""
    return sorted(scenes.ALL) + sorted(t.EXAMPLE_SCENES) + sorted(t.LINE_SCENES)


def run(only: Sequence[str] = ()) -> list[dict[str, object]]:
    """One row per scene: each mode's PSNR (dB) and off share against the reference."""
    rows: list[dict[str, object]] = []
    for name in names():
        if only and name not in only:
            continue
        ref = t.reference(name)
        row: dict[str, object] = {"scene": name}
        for mode in MODES:
            color = groovers.render(t.scene_named(name), t.WIDTH, t.HEIGHT, antialias=mode).color
            row[f"{mode} dB"] = t.colour_psnr(color, ref)
            row[f"{mode} off"] = t.off_share(color, ref)
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def markdown(rows: Sequence[dict[str, object]]) -> str:
    """The rows as a markdown table, each mode's cell "PSNR dB, off %"."""
    heads = [str(m) if m != 4 else "4 × 4" for m in MODES]
    lines = ["| scene | " + " | ".join(heads) + " |", "|---|" + "---|" * len(MODES)]
    for row in rows:
        cells = [f"{row[f'{m} dB']:.1f} dB, {100 * float(row[f'{m} off']):.2f} %"  # type: ignore[arg-type]
                 for m in MODES]
        lines.append(f"| {row['scene']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    p = argparse.ArgumentParser(prog="benches/antialias_quality.py",
                                description="PSNR of antialias none, auto and 4 against the reference")
    p.add_argument("--scene", action="append", default=[], help="only this scene (repeatable)")
    a = p.parse_args(argv)
    print(markdown(run(a.scene)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
