"""What the local-planarity assumption costs on curved meshes (issue 10 item 4), and how the
outline compares with the real geometry's (item 5).

The scenes of tests/test_mesh_render.py (`_curved`: rings, flutes and a raised band on a
cylinder and a sphere of radius 0.5; slab 0.03 above to 0.03 below the base) are rendered and
ray-marched as real displaced geometry (tests/mesh_truth.py). Reported, by the cosine between
the ray and the surface normal at the real hit: the pixels compared, the median and 99th
percentile distance between the two hits in texture space (u wrapping at the seam), and the
share beyond 1e-3; then the pixels whose coverage differs (hit in one, miss in the other), and
the same with the meshes 8 times finer around (faceting's share of the error).

Run: .venv/bin/python benches/mesh_accuracy.py [--size W H] [--picture docs/images/mesh-accuracy.png]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import groovers  # noqa: E402
import mesh_truth  # noqa: E402
import test_mesh_render as cases  # noqa: E402

BINS = [(0.0, 0.2), (0.2, 0.5), (0.5, 0.8), (0.8, 1.01)]


def measure(kind: str, width: int, height: int, finer: int = 1) -> dict:
    scene = cases._curved(kind, [2.0, -0.6, 0.5])
    scene["mesh"]["segments"] = [s * finer if i == 0 or kind == "sphere" else s
                                 for i, s in enumerate(scene["mesh"]["segments"])]
    truth = mesh_truth.trace(scene, width, height, step=5e-4)
    frame = groovers.render(scene, width, height, aovs=("color", "position"))
    d = np.abs(frame.position[..., :3] - truth["position"][..., :3])
    period = 2 * np.pi * cases.RADIUS
    d[..., 0] = np.minimum(d[..., 0], period - d[..., 0])
    d = d.max(axis=-1)
    hit = frame.position[..., 3] > 0
    both = hit & truth["hit"] & ~truth["cap"]
    rows = []
    for lo, hi in BINS:
        m = both & (truth["cos"] >= lo) & (truth["cos"] < hi)
        if m.sum():
            rows.append((lo, min(hi, 1.0), int(m.sum()), float(np.median(d[m])),
                         float(np.quantile(d[m], 0.99)), float((d[m] > 1e-3).mean())))
    return {"rows": rows, "differ": int((hit != truth["hit"]).sum()),
            "covered": int(truth["hit"].sum()), "frame": frame, "truth": truth, "d": d}


def picture(results: dict, path: Path) -> None:
    """The renders beside maps of the distance to the real hit (black 0, white ≥ 5e-3; red: hit
    where the real geometry is missed, green: the reverse; blue: the cylinder's bare caps)."""
    from PIL import Image

    tiles = []
    for r in results.values():
        frame, truth, d = r["frame"], r["truth"], r["d"]
        hit = frame.position[..., 3] > 0
        vis = np.zeros(d.shape + (3,), np.uint8)
        both = hit & truth["hit"]
        vis[both] = (np.clip(d[both] / 5e-3, 0, 1)[:, None] * 255).astype(np.uint8)
        vis[hit & ~truth["hit"]] = (230, 40, 40)
        vis[~hit & truth["hit"]] = (40, 230, 40)
        vis[truth["cap"]] = (30, 30, 140)
        tiles.append(np.concatenate([frame.color[..., :3], vis], axis=1))
    Image.fromarray(np.concatenate(tiles, axis=0)).save(path)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, nargs=2, default=[192, 144])
    p.add_argument("--picture", type=Path)
    args = p.parse_args(argv)
    w, h = args.size
    results = {}
    for kind in ("cylinder", "sphere"):
        r = results[kind] = measure(kind, w, h)
        fine = measure(kind, w, h, finer=8)
        print(f"\n{kind} ({w}x{h}): coverage differs in {r['differ']} of {r['covered']} "
              f"covered pixels ({fine['differ']} with 8x finer segments)")
        print("| cos(ray, normal) | pixels | median | p99 | share > 1e-3 | p99, 8x finer |")
        print("|---|---|---|---|---|---|")
        for row, frow in zip(r["rows"], fine["rows"]):
            lo, hi, n, med, p99, share = row
            print(f"| {lo:.1f}–{hi:.1f} | {n} | {med:.1e} | {p99:.1e} | {100 * share:.1f} % | "
                  f"{frow[4]:.1e} |")
    if args.picture:
        picture(results, args.picture)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
