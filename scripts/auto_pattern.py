"""Finds the sample pattern of "auto" antialiasing (crates/groovers-gpu/src/auto_pattern.rs):
64 of the reference's 16 x 16 sample positions, four in every row and column, whose share on
one side of any straight edge stays as close as it can to the share of all 256.

A local search: start from the best of a family of shifted diagonals (four a row and a column),
then try swaps of two positions' columns (which keep four a row and a column) and keep those that
do not make the worst edge's error, then the root-mean-square error, worse. Edges are swept at
every half degree through every gap between the reference's samples (the Rust test's sweep).
Deterministic (seeded); prints the table for auto_pattern.rs and its errors.

Run: ``python scripts/auto_pattern.py`` (needs numpy; about a minute).
"""

from __future__ import annotations

import numpy as np

SIDE = 16
PER_LINE = 4
SWAPS = 4000


def main() -> None:
    rng = np.random.default_rng(1)
    centres = (np.arange(SIDE) + 0.5) / SIDE
    points = np.stack(np.meshgrid(centres, centres, indexing="xy"), -1).reshape(-1, 2)
    angles = np.deg2rad(np.arange(0, 180, 0.5))
    along = points @ np.stack([np.cos(angles), np.sin(angles)], -1).T  # (256, angles)
    ordered = np.sort(along, axis=0)
    cuts = (ordered[1:] + ordered[:-1]) / 2  # every gap, per angle
    below = along.T[None, :, :] < cuts[:, :, None]  # (cuts, angles, 256)
    full = below.mean(-1)

    def error(mask: np.ndarray) -> tuple[float, float]:
        d = np.abs(below[:, :, mask.reshape(-1)].mean(-1) - full)
        return float(d.max()), float(np.sqrt((d**2).mean()))

    best: tuple[tuple[float, float], np.ndarray] | None = None
    for slope in range(1, SIDE, 2):
        for shift in range(1, SIDE):
            mask = np.zeros((SIDE, SIDE), bool)
            for k in range(PER_LINE):
                for y in range(SIDE):
                    mask[y, (slope * y + k * (SIDE // PER_LINE) + shift * k * k) % SIDE] = True
            if mask.sum(0).max() == PER_LINE and mask.sum(1).max() == PER_LINE:
                e = error(mask)
                if best is None or e < best[0]:
                    best = (e, mask)
    assert best is not None
    e, mask = best
    for _ in range(SWAPS):
        ys, xs = np.nonzero(mask)
        i, j = rng.choice(len(ys), 2, replace=False)
        if mask[ys[i], xs[j]] or mask[ys[j], xs[i]]:
            continue
        swapped = mask.copy()
        swapped[ys[i], xs[i]] = swapped[ys[j], xs[j]] = False
        swapped[ys[i], xs[j]] = swapped[ys[j], xs[i]] = True
        e2 = error(swapped)
        if e2 <= e:
            e, mask = e2, swapped
    print(f"worst edge {e[0]:.4f}, rms {e[1]:.4f}")
    print([int(y * SIDE + x) for y, x in zip(*np.nonzero(mask))])


if __name__ == "__main__":
    main()
