"""Pin-hole hunt: render N random bare planes and count pixels that should hit and miss.

    .venv/bin/python benches/plane_coverage.py [--cases 20000] [--cameras 50] [--seed 1]

The cases and the f64 reference are those of tests/plane_coverage.py (the CI test runs 2,000).
Prints the number of cases with holes or false hits, the totals, and the time taken.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import groovers  # noqa: E402
from plane_coverage import check, random_cases  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=20000, help="how many cases (default 20000)")
    parser.add_argument("--cameras", type=int, default=50, help="cameras per plane (default 50)")
    parser.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    started = time.perf_counter()
    bad = holes = false_hits = pixels = 0
    cases = random_cases(rng, max(1, args.cases // args.cameras), args.cameras)
    for k, case in enumerate(cases):
        frame = groovers.render(case.scene, case.width, case.height, aovs=("position",))
        h, f = check(case, frame.position[..., 3] > 0)
        pixels += case.width * case.height
        if h or f:
            bad += 1
            holes += h
            false_hits += f
            print(f"case {k}: {h} holes, {f} false hits: {case}")
    seconds = time.perf_counter() - started
    print(f"{len(cases)} cases ({pixels} pixels): {bad} wrong, {holes} holes, {false_hits} false "
          f"hits; {seconds:.1f} s")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
