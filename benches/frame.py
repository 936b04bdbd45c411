"""The comparison of issue 4 (the paper's Fig. 8 and Table 1): groovers against relief mapping,
real geometry and a plain textured plane, in one run, on one adapter.

Six scenes × two camera distances (far, close) at 1024×1024:

- *sparse grooves* (examples/crossing-grooves.json), *brick wall*, *1000 scratches*;
- *dovetail (undercut)*: examples/dovetail-grazing.json's two crossing dovetail grooves, whose
  overhanging walls a height field (relief mapping, the height-field grids) cannot hold and the
  exact mesh can;
- *bare base*: the sparse-grooves surface on a plane 12 long, its three grooves moved to
  v ≥ 11, seen by the same two cameras, which look at v ≤ 2.1: no feature on screen, only
  bare base (a view of a featureless part of a real surface, rather than a surface without
  paths, so that the grid and data texture are those of a surface with features);
- *sparse grooves + 10× off-screen*: the same plane 12 long with the three grooves at
  v ≥ 11 and the cameras moved by +11 in v, so that they see what they see in *sparse
  grooves*, plus 30 more grooves (ten copies of the three, at v offsets 0 to 9) in the part of
  the plane behind both cameras, outside both view frusta (a bare strip, v from 10 to 11,
  keeps them off the bottom rows of the far camera). What it measures is what features that
  are not seen cost the frame (a larger grid and data texture): groovers is timed on it twice,
  with the copies and without them ("groovers, seen grooves only": the same image), the two
  interleaved with the other methods like any pair. The baselines bake their maps
  and meshes over the whole plane here, so their resolution on the part seen is 1/12 of the
  other scenes'.

Methods: groovers; relief mapping of 512² and 2048² maps at 64 linear + 8 binary steps, and
of the 512² map at 32 + 8 (Bevy's default: "relief 512² (32+8)"); real geometry: height-field
grids of 257² and 1025² vertices (what a displaced mesh costs at a given density), and the
exact mesh of ``groovers.exact_mesh`` ("geometry exact": the solid itself, undercuts included,
at the triangle count the features need); a textured plane. For every method: the median frame time over ``frames``
frames after warm-up (submission to completion, no readback; the methods' frames interleaved,
one of each in turn, so that a change in the machine's load falls on all alike), the bytes it
needs on the GPU (textures, geometry), and its error against the tests' ground-truth tracer on a downscaled
frame (position agreement within 1e-3 away from discontinuities, and colour PSNR). Every figure
is also given as a ratio to groovers in the same run and scene.

Needs the bench build of the extension (cargo feature ``baselines``; scripts/setup.sh builds
it). Run from a checkout: ``python benches/frame.py``; ``--quick`` for a tiny run (the tests
use it). Writes ``benches/results.json`` and ``benches/results.md``.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import platform
import random
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from groovers import _native
from groovers._render import _baked, _renderer, _view_json
from groovers.maps import bake_maps
from groovers.mesh_export import exact_mesh
from groovers.scene import Scene

#: The baselines, only in the bench build of the extension (cargo feature `baselines`).
_baselines: Any = getattr(_native, "_baselines", None)

__all__ = ["Method", "Result", "main", "run", "scenes"]

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"

#: Lights of every bench scene: one directional light (the geometry baseline shadows
#: directional lights only) and the same ambient, so all methods shade alike.
LIGHTS = [{"type": "directional", "to_light": [-0.45, -0.35, 0.6], "color": [1, 0.96, 0.9], "intensity": 1.0}]

CAMERAS = {
    "far": {"eye": [0.5, -0.42, 0.78], "target": [0.5, 0.5, 0.0], "up": [0, 0, 1],
            "projection": "perspective", "fov_y_deg": 45.0},
    "close": {"eye": [0.42, 0.3, 0.11], "target": [0.52, 0.5, 0.0], "up": [0, 0, 1],
              "projection": "perspective", "fov_y_deg": 40.0},
}


def _with_view(d: dict[str, Any], camera: dict[str, Any], shift_v: float = 0.0) -> dict[str, Any]:
    """`d` seen by `camera` moved by `shift_v` along v, with the bench's lights and settings."""
    d = json.loads(json.dumps(d))
    camera = json.loads(json.dumps(camera))
    for key in ("eye", "target"):
        camera[key][1] += shift_v
    d["camera"] = camera
    d["lights"] = LIGHTS
    d["ambient"] = [0.1, 0.1, 0.1]
    d["background"] = [0.03, 0.035, 0.05, 1.0]
    d["render"] = {"width": 1024, "height": 1024, "shadows": True, "antialias": "none"}
    return d


def _scratches(count: int = 1000, seed: int = 4) -> dict[str, Any]:
    """A unit plane with `count` random straight scratches crossing each other."""
    rng = random.Random(seed)
    d = json.loads((EXAMPLES / "crossing-grooves.json").read_text())
    d["surface"]["profiles"] = {
        "fine": {"points": [[-0.003, 0], [0, -0.002], [0.003, 0]]},
        "mid": {"points": [[-0.006, 0], [0, -0.004], [0.006, 0]]},
    }
    paths = []
    for _ in range(count):
        a = (rng.uniform(0.02, 0.98), rng.uniform(0.02, 0.98))
        angle = rng.uniform(0, math.tau)
        length = rng.uniform(0.05, 0.25)
        b = (min(max(a[0] + length * math.cos(angle), 0.0), 1.0),
             min(max(a[1] + length * math.sin(angle), 0.0), 1.0))
        if math.dist(a, b) < 0.01:
            continue
        paths.append({"points": [list(a), list(b)], "profile": rng.choice(["fine", "mid"]),
                      "material": "groove", "cap": "round"})
    d["surface"]["paths"] = paths
    d["surface"]["grid"] = "auto"
    return d


#: The long plane of the bare-base and off-screen scenes: the three grooves lie at v ≥ SHIFT_V.
LONG_PLANE, SHIFT_V = 12.0, 11.0


def _moved(paths: list[dict[str, Any]], dv: float) -> list[dict[str, Any]]:
    """`paths` (straight polylines) moved by `dv` along v."""
    return [{**p, "points": [[x, y + dv] for x, y in p["points"]]} for p in paths]


def _long_sparse_grooves(copies: int) -> dict[str, Any]:
    """Sparse grooves on a 1 × LONG_PLANE plane, the grooves at v ≥ SHIFT_V, and `copies` more
    copies of them at v offsets 0, 1, … (below SHIFT_V − 1)."""
    d = json.loads((EXAMPLES / "crossing-grooves.json").read_text())
    d["mesh"]["size"] = [1.0, LONG_PLANE]
    paths = d["surface"]["paths"]
    d["surface"]["paths"] = _moved(paths, SHIFT_V) + [
        q for k in range(copies) for q in _moved(paths, float(k))]
    return d


#: The scene whose groovers frame is also timed without the off-screen copies.
OFF_SCREEN = "sparse grooves + 10× off-screen"
#: That second groovers row's method name.
SEEN_ONLY = "groovers, seen grooves only"


def scenes() -> dict[str, tuple[dict[str, Any], float]]:
    """The bench surfaces, as scene dicts with the v shift of both cameras (the cameras are
    set per distance)."""
    return {
        "sparse grooves": (json.loads((EXAMPLES / "crossing-grooves.json").read_text()), 0.0),
        "brick wall": (json.loads((EXAMPLES / "brick-wall.json").read_text()), 0.0),
        "1000 scratches": (_scratches(), 0.0),
        "dovetail (undercut)": (json.loads((EXAMPLES / "dovetail-grazing.json").read_text()), 0.0),
        "bare base": (_long_sparse_grooves(0), 0.0),
        OFF_SCREEN: (_long_sparse_grooves(10), SHIFT_V),
    }


@dataclass
class Result:
    """One method on one scene and distance."""

    scene: str
    distance: str
    method: str
    frame_ms: float
    bytes: int
    position_agreement: float | None
    feature_position_agreement: float | None
    mean_position_error: float | None
    color_psnr_db: float | None
    ratios: dict[str, float] = field(default_factory=dict)


@dataclass
class Method:
    """A way to render a scene: how to prepare it, time it and render its AOVs."""

    name: str
    prepare: Callable[[Scene], Any]
    time: Callable[[Any, str, int, int, int], list[float]]
    render: Callable[[Any, str, int, int], dict[str, np.ndarray]]
    bytes: Callable[[Any], int]


def _methods(quick: bool) -> list[Method]:
    if _baselines is None:
        raise SystemExit("bench: groovers._native was built without the `baselines` feature; "
                         "build it with scripts/setup.sh (maturin develop --features baselines)")
    r = _renderer("auto")
    br = _baselines.BaselineRenderer(r)
    relief_sizes = (64, 128) if quick else (512, 2048)
    mesh_sizes = (33, 65) if quick else (257, 1025)
    mesh_map = 128 if quick else 1024
    aovs = ["color", "position", "material"]

    def groovers_method() -> Method:
        def prep(s: Scene) -> Any:
            return _baked(s)

        def info_bytes(b: Any) -> int:
            i = b.info()
            return int(i["grid_texture"]["bytes"] + i["data_texture"]["bytes"])

        return Method("groovers", prep, lambda b, v, w, h, n: r.time_frames(b, v, w, h, n),
                      lambda b, v, w, h: r.render(b, v, w, h, aovs), info_bytes)

    def relief(size: int, linear: int = 64, binary: int = 8) -> Method:
        def prep(s: Scene) -> Any:
            baked = _baked(s)
            m = bake_maps(baked, size)
            return _baselines.ReliefSurface(m.height, m.normal, m.material,
                                            tuple(s.to_dict()["mesh"]["size"]), materials=baked)

        name = f"relief {size}²" + ("" if (linear, binary) == (64, 8) else f" ({linear}+{binary})")
        return Method(name, prep,
                      lambda s, v, w, h, n: br.time_relief(s, v, w, h, n, linear, binary),
                      lambda s, v, w, h: br.render_relief(s, v, w, h, aovs, linear, binary),
                      lambda s: int(s.bytes))

    def mesh(vertices: int) -> Method:
        # Vertex heights exact (the height function at the vertices); per-fragment normals and
        # materials from maps of MESH_MAP_SIZE², the same for both densities.
        def prep(s: Scene) -> Any:
            baked = _baked(s)
            m = bake_maps(baked, mesh_map)
            exact = _baselines.MeshSurface.exact_vertex_heights(baked, vertices)
            return _baselines.MeshSurface(m.height, m.normal, m.material,
                                          tuple(s.to_dict()["mesh"]["size"]), vertices,
                                          materials=baked, vertex_heights=exact)

        return Method(f"geometry {vertices}²", prep,
                      lambda s, v, w, h, n: br.time_mesh(s, v, w, h, n),
                      lambda s, v, w, h: br.render_mesh(s, v, w, h, aovs), lambda s: int(s.bytes))

    def exact() -> Method:
        # The exact mesh of groovers.exact_mesh (docs/export-mesh.md): the solid itself, so
        # undercuts too, each triangle with its own normal and material. Built once a surface
        # (both distances share it): at 1000 scratches it takes tens of seconds.
        built: dict[str, Any] = {}

        def prep(s: Scene) -> Any:
            d = s.to_dict()
            key = json.dumps([d["mesh"], d["surface"]], sort_keys=True)
            if key not in built:
                mesh = exact_mesh(s)
                built[key] = _baselines.MeshSurface.from_triangles(
                    mesh.vertices, mesh.faces, mesh.face_material, tuple(d["mesh"]["size"]),
                    materials=_baked(s))
            return built[key]

        return Method("geometry exact", prep,
                      lambda s, v, w, h, n: br.time_mesh(s, v, w, h, n),
                      lambda s, v, w, h: br.render_mesh(s, v, w, h, aovs), lambda s: int(s.bytes))

    def plane() -> Method:
        def prep(s: Scene) -> Any:
            rgba = np.zeros((1024, 1024, 4), dtype=np.uint8)
            rgba[..., :3] = 160
            rgba[..., 3] = 255
            return _baselines.TexturedPlane(rgba, tuple(s.to_dict()["mesh"]["size"]))

        return Method("textured plane", prep,
                      lambda s, v, w, h, n: br.time_plane(s, v, w, h, n),
                      lambda s, v, w, h: br.render_plane(s, v, w, h, ["color"]),
                      lambda s: int(s.bytes))

    return ([groovers_method()] + [relief(n) for n in relief_sizes] + [relief(relief_sizes[0], 32, 8)]
            + [mesh(n) for n in mesh_sizes] + [exact(), plane()])


def _seen_only(groovers: Method) -> Method:
    """groovers on the off-screen scene's surface with the copies left out (its three grooves
    at v ≥ SHIFT_V only): the same image, so that, its frames interleaved with the full
    surface's, the ratio between the two rows is what the unseen features cost."""
    def prep(s: Scene) -> Any:
        d = s.to_dict()
        d["surface"]["paths"] = [p for p in d["surface"]["paths"]
                                 if all(y >= SHIFT_V for _, y in p["points"])]
        return groovers.prepare(Scene.from_dict(d))

    return Method(SEEN_ONLY, prep, groovers.time, groovers.render, groovers.bytes)


def _load_groundtruth() -> Any:
    path = ROOT / "tests" / "groundtruth.py"
    if not path.exists():
        return None
    spec = importlib.util.spec_from_file_location("groundtruth", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["groundtruth"] = module
    spec.loader.exec_module(module)
    return module


def _errors(frame: dict[str, np.ndarray], truth: dict[str, np.ndarray], mask: np.ndarray
            ) -> tuple[float | None, float | None, float | None, float]:
    """Position agreement within 1e-3 away from discontinuities, the same over the pixels
    where the tracer sees a feature (not bare base), the mean position error (max norm, texture
    units) over the pixels both hit, and colour PSNR in dB. Colour-only methods get None."""
    keep = ~mask
    agreement = feature_agreement = mean_error = None
    if "position" in frame:
        hit_f, hit_t = frame["position"][..., 3] == 1, truth["position"][..., 3] == 1
        dpos = np.abs(frame["position"][..., :3] - truth["position"][..., :3]).max(axis=-1)
        ok = (hit_f == hit_t) & (dpos <= 1e-3)
        agreement = float((keep & ok).sum() / max(int(keep.sum()), 1))
        feature = keep & hit_t & (truth["surface_id"] != 0)
        # None where no feature pixel survives the mask (sub-pixel features at this size).
        feature_agreement = float((feature & ok).sum() / feature.sum()) if feature.any() else None
        both = hit_f & hit_t
        mean_error = float(dpos[both].mean()) if both.any() else None
    diff = frame["color"][..., :3].astype(float) - truth["color"][..., :3].astype(float)
    mse = float(np.mean(diff**2))
    psnr = math.inf if mse == 0 else 10 * math.log10(255.0**2 / mse)
    return agreement, feature_agreement, mean_error, psnr


def run(*, quick: bool = False, frames: int = 20, warmup: int = 2, size: int = 1024,
        error_size: int = 96, out: Path | None = None, log: Callable[[str], None] = print
        ) -> list[Result]:
    """Runs the comparison and returns its results (and writes them when `out` is given)."""
    groundtruth = _load_groundtruth()
    methods = _methods(quick)
    scene_dicts = scenes()
    if quick:
        scene_dicts = {k: v for k, v in scene_dicts.items() if k != "1000 scratches"}
        scene_dicts["100 scratches"] = (_scratches(100), 0.0)
    results: list[Result] = []
    for scene_name, (base, shift_v) in scene_dicts.items():
        for distance, camera in CAMERAS.items():
            d = _with_view(base, camera, shift_v)
            scene = Scene.from_dict(d)
            view = _view_json(scene.to_dict())
            truth = mask = None
            if groundtruth is not None:
                small = json.loads(json.dumps(d))
                truth = groundtruth.trace(small, error_size, error_size)
                mask = groundtruth.discontinuity_mask(truth, radius=1)
            scene_methods = methods + ([_seen_only(methods[0])] if scene_name == OFF_SCREEN else [])
            prepared_all = [m.prepare(scene) for m in scene_methods]
            for m, prepared in zip(scene_methods, prepared_all):
                m.time(prepared, view, size, size, warmup)
            # The methods' frames interleaved, one frame of each in turn, so that a change of
            # the machine's load during the run falls on all of them alike and the ratios
            # hold.
            frame_times: list[list[float]] = [[] for _ in scene_methods]
            for _ in range(frames):
                for times, m, prepared in zip(frame_times, scene_methods, prepared_all):
                    times.extend(m.time(prepared, view, size, size, 1))
            for m, prepared, times in zip(scene_methods, prepared_all, frame_times):
                agreement = feature = mean_error = psnr = None
                if truth is not None and mask is not None:
                    frame = m.render(prepared, view, error_size, error_size)
                    agreement, feature, mean_error, psnr = _errors(frame, truth, mask)
                res = Result(scene_name, distance, m.name, 1e3 * statistics.median(times),
                             m.bytes(prepared), agreement, feature, mean_error, psnr)
                results.append(res)
                log(f"{scene_name:16s} {distance:5s} {m.name:16s} {res.frame_ms:9.1f} ms "
                    f"{res.bytes / 1024:10.1f} KiB  pos {_fmt(res.position_agreement)}  "
                    f"features {_fmt(res.feature_position_agreement)}  "
                    f"mean err {_fmt(res.mean_position_error, 5)}  "
                    f"PSNR {_fmt(res.color_psnr_db, 1)}")
    _add_ratios(results)
    if out is not None:
        _write(results, out, size, frames)
    return results


def _add_ratios(results: list[Result]) -> None:
    base = {(r.scene, r.distance): r for r in results if r.method == "groovers"}
    for r in results:
        g = base[(r.scene, r.distance)]
        r.ratios = {"frame_ms": r.frame_ms / g.frame_ms, "bytes": r.bytes / max(g.bytes, 1)}


def _fmt(v: float | None, digits: int = 4) -> str:
    if v is None:
        return "—"
    if math.isinf(v):
        return "∞"
    return f"{v:.{digits}f}"


def _write(results: list[Result], out: Path, size: int, frames: int) -> None:
    adapter = _renderer("auto").adapter_info()
    meta = {"adapter": adapter, "machine": {"platform": platform.platform(), "cpus": _cpus()},
            "frame_size": [size, size], "frames": frames,
            "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")}
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps({"meta": meta, "results": [asdict(r) for r in results]},
                                                 indent=2))
    (out / "results.md").write_text(markdown(results, meta))


def _cpus() -> int:
    import os
    return os.cpu_count() or 0


def markdown(results: Sequence[Result], meta: dict[str, Any]) -> str:
    """The results as a table in the form of the paper's Table 1 / Fig. 8."""
    a = meta["adapter"]
    lines = [
        f"Measured on {a['name']} ({a['backend']}, {a['device_type']}), {meta['machine']['cpus']} CPU cores, "
        f"{meta['frame_size'][0]}×{meta['frame_size'][1]}, median of {meta['frames']} frames after warm-up, "
        "the methods' frames interleaved.",
        "Error against the ground-truth tracer on a downscaled frame: position agreement within 1e-3 "
        "away from discontinuities (all pixels / pixels showing a feature), mean position error "
        "(texture units), colour PSNR. ×: ratio to groovers in the same run.",
        "",
        "| scene | distance | method | frame ms (×) | fps | memory KiB (×) | position agreement: all / features | mean position error | colour PSNR dB |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| {r.scene} | {r.distance} | {r.method} | {r.frame_ms:.1f} ({r.ratios['frame_ms']:.2f}) | "
            f"{1e3 / r.frame_ms:.1f} | {r.bytes / 1024:.1f} ({r.ratios['bytes']:.2f}) | "
            f"{_fmt(r.position_agreement)} / {_fmt(r.feature_position_agreement)} | "
            f"{_fmt(r.mean_position_error, 5)} | {_fmt(r.color_psnr_db, 1)} |")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Command line of ``benches/frame.py``."""
    p = argparse.ArgumentParser(prog="benches/frame.py",
                                description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("--quick", action="store_true", help="tiny sizes (seconds; for tests)")
    p.add_argument("--frames", type=int, default=20, help="timed frames per method (default 20)")
    p.add_argument("--size", type=int, default=1024, help="frame side in pixels (default 1024)")
    p.add_argument("--error-size", type=int, default=96, help="side of the frame compared with the ground truth")
    p.add_argument("-o", "--out", type=Path, default=ROOT / "benches", help="where results.json/.md go")
    args = p.parse_args(argv)
    if args.quick:
        args.frames, args.size, args.error_size = min(args.frames, 3), min(args.size, 64), min(args.error_size, 32)
    started = time.perf_counter()
    run(quick=args.quick, frames=args.frames, size=args.size, error_size=args.error_size, out=args.out)
    print(f"bench: done in {time.perf_counter() - started:.0f} s; wrote {args.out / 'results.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
