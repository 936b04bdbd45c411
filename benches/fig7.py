"""The paper's Figure 7 and Table 1 (issue 11 item 3): renders the six scenes of examples/fig7/
into docs/images/fig7-<name>.png and writes docs/fig7.md, a table in the form of the paper's
Table 1 (frames/s, memory, grid and data texture resolution) beside the paper's own figures.

Run from a checkout: ``python benches/fig7.py`` (``--size 512 --frames 9 --warmup 2`` are the
defaults; ``--no-images`` measures only). Frames/s are 1 / the median GPU time of ``frames``
frames (submission to completion, colour only, no readback: ``Renderer.time_frames``) after
``warmup`` frames, at size × size pixels, on the adapter wgpu picks. Memory and resolutions
come from ``groovers.info``. Writes docs/fig7.md and benches/fig7.json atomically; prints
only on stdout.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import sys
import tempfile
from pathlib import Path
from typing import Any

import groovers
from groovers._render import _baked, _renderer, _view_json

ROOT = Path(__file__).resolve().parents[1]
FIG7 = ROOT / "examples" / "fig7"
IMAGES = ROOT / "docs" / "images"

#: The six panels in the paper's order: name, panel, caption.
PANELS = [
    ("curved-sine", "7 top left",
     "a curved path with a sinusoidal width and depth variation (`perturb` sine)"),
    ("undercut", "7 top middle",
     "non-height-field profiles: a dovetail crossing a T-slot, at a grazing angle"),
    ("square", "7 top right",
     "a one-sided profile on a closed square path: a raised, bevelled plateau"),
    ("cracks", "7 bottom left",
     "cracks: branches meet their parents in T-junctions and taper to nothing (`perturb` linear, poly)"),
    ("grooves", "7 bottom middle",
     "grooves: crossings, T-junctions, corners, round and butt ends, a closed ring"),
    ("scratches", "7 bottom right",
     "60 scratches of a multi-facet profile (burrs above the surface) — on a plane, not a sphere"),
]

#: Table 1 of the paper (GeForce 8800, Cg/OpenGL): fps, memory in Kb, grid / data texture.
PAPER = {
    "7 top left": (245.0, 49, "75x75", "42x42"),
    "7 top middle": (56.6, 12, "25x25", "24x24"),
    "7 top right": (156.4, 1, "2x2", "8x8"),
    "7 bottom left": (193.2, 64, "100x100", "39x39"),
    "7 bottom middle": (36.8, 50, "75x75", "42x42"),
    "7 bottom right": (425.6, 8, "25x25", "16x16"),
}


def _atomic_write(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _record_bytes(info: dict[str, Any], perturbed: bool) -> int:
    """The bytes the bake's records need, by docs/baked-format.md "Sizes": 16 a grid cell, 64 a
    segment (+ 32 for its scales when perturbed), 4 a cell-list entry; without the data
    texture's padding to whole 4096-texel rows, the header, profiles and materials (a few
    hundred bytes) and the per-cell rounding of lists to whole texels."""
    nx, ny = info["grid"]
    entries = round(info["nonempty_cells"] * info["mean_list"])
    return 16 * nx * ny + (64 + 32 * perturbed) * info["segments"] + 4 * entries


def measure(size: int, frames: int, warmup: int, images: bool) -> list[dict[str, Any]]:
    """Renders (when `images`) and measures the six scenes. The timed frames are interleaved,
    one frame of each scene in turn, so that a change of the machine's load falls on all
    alike."""
    renderer = _renderer("auto")
    rows, jobs = [], []
    for name, panel, caption in PANELS:
        scene = groovers.Scene.from_json(FIG7 / f"{name}.json")
        if images:
            groovers.render(scene, size, size).save_png(IMAGES / f"fig7-{name}.png")
        info = groovers.info(scene)
        baked = _baked(scene)
        d = scene.to_dict()
        view = _view_json(d)
        renderer.time_frames(baked, view, size, size, warmup)
        jobs.append((baked, view))
        perturbed = any(p.get("perturb") for p in d["surface"]["paths"])
        grid, data = info["grid_texture"], info["data_texture"]
        records = _record_bytes(info, perturbed)
        rows.append({
            "name": name, "panel": panel, "caption": caption,
            "bytes": grid["bytes"] + data["bytes"], "record_bytes": records,
            "grid": f"{grid['width']}x{grid['height']}",
            "data": f"{data['width']}x{data['height']}",
            # The side of a square data texture holding the segment and list records.
            "data_square": math.ceil(math.sqrt((records - grid["bytes"]) / 16)),
            "segments": info["segments"], "mean_list": info["mean_list"],
            "longest_list": info["longest_list"],
        })
    times: list[list[float]] = [[] for _ in jobs]
    for _ in range(frames):
        for k, (baked, view) in enumerate(jobs):
            times[k] += renderer.time_frames(baked, view, size, size, 1)
    for row, t in zip(rows, times):
        gpu = statistics.median(t)
        row["gpu_ms"], row["fps"] = 1e3 * gpu, 1.0 / gpu
        print(f"{row['name']:12s} {1e3 * gpu:8.1f} ms  {1.0 / gpu:6.2f} fps  "
              f"{row['bytes'] / 1024:7.1f} KB  grid {row['grid']}  data {row['data']}",
              flush=True)
    return rows


def _markdown(rows: list[dict[str, Any]], adapter: dict[str, Any], size: int, frames: int,
              warmup: int) -> str:
    base = rows[0]
    paper_base = PAPER[base["panel"]]
    table1, table2 = [], []
    for r in rows:
        fps, mem, pgrid, pdata = PAPER[r["panel"]]
        figure = f"| {r['panel']} ({r['name']}) "
        table1.append(
            f"{figure}| {r['fps']:.2f} | {fps} "
            f"| {r['bytes'] / 1024:.0f} / {r['record_bytes'] / 1024:.1f} | {mem} "
            f"| {r['grid']} / {r['data']} (≈ {r['data_square']}x{r['data_square']}) "
            f"| {pgrid} / {pdata} |")
        table2.append(
            f"{figure}| {r['fps'] / base['fps']:.2f} "
            f"| {fps / paper_base[0]:.2f} | {r['record_bytes'] / base['record_bytes']:.2f} "
            f"| {mem / paper_base[1]:.2f} | {r['segments']} "
            f"| {r['mean_list']:.2f} / {r['longest_list']} | {r['gpu_ms']:.0f} |")
    lines = [
        "# Figure 7 of the paper, reproduced",
        "",
        "Bosch & Patow, *Real-Time Path-Based Surface Detail*, Figure 7: \"a curved path with a",
        "sinusoidal profile variation, a non-height field profile, a one-sided profile (with a",
        "square path), cracks, grooves and complex-profile scratches onto spherical shapes\" — here",
        "the six scenes of [`examples/fig7/`](../examples/fig7/) (made by",
        "[`make_fig7.py`](../examples/fig7/make_fig7.py)), rendered and measured by",
        f"[`benches/fig7.py`](../benches/fig7.py) at {size} × {size} pixels, one ray a pixel.",
        "groovers has only the plane so far, so the scratches of the last panel are on a plane;",
        "the sphere waits for mesh support (issue 10).",
        "",
        "| | | |",
        "|---|---|---|",
    ]
    for k in range(0, 6, 3):
        lines.append("| " + " | ".join(f"![{r['name']}](images/fig7-{r['name']}.png)"
                                         for r in rows[k:k + 3]) + " |")
        lines.append("| " + " | ".join(f"**{r['panel'][2:]}**: {r['caption']}"
                                         for r in rows[k:k + 3]) + " |")
    lines += [
        "",
        "## Table 1, ours beside the paper's",
        "",
        "**The machines differ.** The paper's frames/s are of its Cg fragment shader on a GeForce",
        f"8800 (2008), at an image size it does not state. Ours are on `{adapter['name']}` "
        f"({adapter['backend']}, {adapter['device_type']}),",
        "Mesa's lavapipe: Vulkan run on this machine's 2 shared CPU cores, no GPU at all. The",
        "absolute frames/s are therefore **not comparable**; what compares is memory, the",
        "resolutions, and each figure relative to the top-left example (the ÷ columns).",
        "",
        f"Ours: frames/s = 1 / median GPU time of {frames} frames (interleaved across the scenes) "
        f"after {warmup} warm-up frames, "
        f"{size} × {size},",
        "colour only, shadows on. Memory: both textures as allocated (`groovers.info`: grid",
        "texture `rgba32uint`, 16 bytes a cell; data texture `rgba32float`, always 4096 texels",
        "wide, so it is never less than one 64 KB row); *records*: what the bake's records need",
        "without that padding (docs/baked-format.md \"Sizes\": 16 B a cell, 64 B a segment, 32 B",
        "more a perturbed one, 4 B a list entry), the closer measure to the paper's, whose data",
        "texture is square; *data ≈ square* is the side of a square texture of those segment and",
        "list records. KB = 1024 bytes; the paper says \"Kb\".",
        "",
        "| Figure | fps (ours) | fps (paper) | memory KB (ours: allocated / records) "
        "| memory Kb (paper) | grid / data texture (ours) | grid / data texture (paper) |",
        "|---|---:|---:|---:|---:|---|---|",
        *table1,
        "",
        "Each figure relative to the top left's (the paper's ratios from its Table 1), and",
        "what the bake made:",
        "",
        "| Figure | fps ÷ top left (ours) | (paper) | memory ÷ top left (ours, records) "
        "| (paper) | segments | cell list mean / longest | GPU ms a frame (ours) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
        *table2,
        "",
        "Our scenes are ours, made to look like the paper's panels, not its data: the number of",
        "features and their widths differ (the grids are the paper's, given explicitly; groovers'",
        "`\"auto\"` grid would pick cells about the mean feature width), so the table compares",
        "orders of magnitude, not like for like. The sine and poly perturbations are",
        "cut into collinear pieces at bake time (docs/semantics.md \"Perturbations\"), which",
        "adds segments the paper's shader, evaluating the function per pixel, does not have.",
        "",
        "What the table says:",
        "",
        "- **Memory.** The grids are the paper's; the records come to the same order as the",
        "  paper's kilobytes (within a factor of about 3 for the top left and the cracks, where",
        "  the features are alike, more for the scratches, of which ours are many more), and the",
        "  cracks need about 1.3 times the top left's memory in both. What groovers allocates is",
        "  larger, by the data texture's 4096-texel rows (64 KB each), a choice of layout",
        "  (docs/baked-format.md) that a square data texture would not have.",
        "- **Frames/s.** Only the ratios mean anything, and they do not follow the paper's: on",
        "  lavapipe a frame's cost follows the screen area covered by features times the",
        "  segments listed in their cells. The top left's dense, sine-cut polyline (373",
        "  segments, 5.5 a cell on average, 15 at most) is our slowest; the raised square, a",
        "  single feature that covers most of the image, is slow too; the cracks, thin and",
        "  covering little of the image, are our fastest. In the paper the grooves and the",
        "  non-height-field profile were the slowest.",
        "",
        "Found while making these: a perturbed path used to refuse segments shorter than 1000 ε,",
        "so SVG `d` curves (whose flattening makes shorter segments) could not carry a",
        "perturbation, and the top left is a dense polyline sampled from two cubic Béziers. Only",
        "the pieces that cutting a sine or poly factor makes must now be longer than 64 ε, so `d`",
        "curves take perturbations too. The isolated dark pixels along the top left's groove (30",
        "at 512², darker than their neighbours by more than 40 levels) are the geometry's: the",
        "ground-truth tracer (tests/groundtruth.py) gives 26 of them the same colour, shadows that",
        "the low light casts across the curved, sine-scaled walls; the other 4 lie on shadow edges.",
        "",
        f"Machine: {platform.machine()}, {os.cpu_count()} CPUs, load average "
        f"{os.getloadavg()[0]:.1f} when the run ended (the cores are shared, so the frame",
        "times vary by tens of per cent between runs; the ratios between examples less, as the",
        "scenes' frames are interleaved). "
        f"Python {platform.python_version()}, groovers "
        f"{groovers.__version__}. Regenerate: `python examples/fig7/make_fig7.py && "
        "python benches/fig7.py`.",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--frames", type=int, default=9)
    p.add_argument("--warmup", type=int, default=2)
    p.add_argument("--no-images", action="store_true", help="measure only; write no PNG")
    args = p.parse_args(argv)
    adapter = _renderer("auto").adapter_info()
    rows = measure(args.size, args.frames, args.warmup, not args.no_images)
    _atomic_write(ROOT / "docs" / "fig7.md",
                  _markdown(rows, adapter, args.size, args.frames, args.warmup))
    _atomic_write(Path(__file__).parent / "fig7.json", json.dumps(
        {"adapter": adapter, "size": args.size, "frames": args.frames, "warmup": args.warmup,
         "results": rows, "paper": PAPER}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
