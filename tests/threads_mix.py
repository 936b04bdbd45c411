"""Run by tests/test_threads.py in a subprocess (so that a deadlock is a timeout, not a hung
CI): renders, map bakes and ``info`` of cold and warm surfaces from many threads at once,
compared with the same work done serially. Prints "ok ROUNDS JOBS" and exits 0 when every
result matches; a mismatch raises.

    python tests/threads_mix.py ROUNDS THREADS
"""

from __future__ import annotations

import faulthandler
import importlib
import random
import sys
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

import groovers
import scenes

render_module = importlib.import_module("groovers._render")


def _scenes() -> list[dict[str, Any]]:
    out = []
    for k, make in enumerate([scenes.oblique_crossing, scenes.ridge_cut_by_groove,
                              scenes.ortho_top_down, scenes.low_sun_shadows]):
        for shift in (0.0, 0.05):
            s = make()
            for p in s["surface"]["paths"]:
                p["points"] = [[x + shift, y] for x, y in p["points"]]
            # Two cameras per surface: the second render of a surface is warm.
            out.append(s)
            t = dict(s, camera=dict(s["camera"], target=[0.45 + 0.02 * k, 0.5, 0.0]))
            out.append(t)
    return out


def _job(kind: str, scene: dict[str, Any]) -> Any:
    if kind == "render":
        f = groovers.render(scene, 48, 36, aovs=("color", "position", "material"))
        return (f.color, f.position, f.material)
    if kind == "maps":
        m = groovers.bake_maps(scene, 24)
        return (m.height, m.normal, m.material)
    stats = groovers.info(scene)
    return (stats["grid"], stats["segments"], stats["nonempty_cells"], stats["longest_list"])


def _same(a: Any, b: Any) -> bool:
    return all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def main() -> int:
    rounds, threads = int(sys.argv[1]), int(sys.argv[2])
    faulthandler.dump_traceback_later(100, exit=True)  # a hang shows where each thread is
    all_scenes = _scenes()
    jobs = [(kind, i) for i in range(len(all_scenes)) for kind in ("render", "maps", "info")]
    expected = {job: _job(job[0], all_scenes[job[1]]) for job in jobs}
    rng = random.Random(14)
    for _ in range(rounds):
        render_module._clear_caches()  # every surface cold again
        order = jobs * 2
        rng.shuffle(order)
        with ThreadPoolExecutor(threads) as pool:
            results = list(pool.map(lambda job: _job(job[0], all_scenes[job[1]]), order))
        for job, result in zip(order, results, strict=True):
            if not _same(result, expected[job]):
                raise AssertionError(f"{job}: differs from the serial run")
    print(f"ok {rounds} {len(jobs) * 2}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
