"""Exact meshes of the detail (issue 12 item 4; docs/export-mesh.md).

The mesh is checked against DESIGN §3 through the independent ground-truth tracer
(tests/groundtruth.py): the same camera rays are cast into the mesh with trimesh
(``trimesh.ray.ray_triangle``, float64, with rtree) and the first hits compared. Away from round
caps at least 99.9 % of the rays must agree within POSITION_TOLERANCE; rays whose true hit lies
in a cap region (past a free round end's line, within the strip's reach of the endpoint) are
held to the cap tessellation tolerance instead. Rays whose true hit lies within EDGE_MARGIN of the
plane's border are left out (beyond the border the tracer has bare base, the mesh nothing), and
so are rays that do not cross the proxy over the plane (DESIGN §3: they miss). Where the tracer
marks a ray as near a discontinuity (where it may step over a thin sliver of solid) and the two
disagree, the ray is traced again with the tracer's own classification, 20,000 points from the
proxy to the mesh's hit (`_compare`).
"""

from __future__ import annotations

import copy
import functools
import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import groovers
import groundtruth
import scenes
from groovers import _render
from groovers.cli import main

trimesh = pytest.importorskip("trimesh")
pytest.importorskip("rtree")  # trimesh.ray.ray_triangle's triangle tree

ROOT = Path(__file__).resolve().parent.parent

#: Largest distance between the mesh's hit and the tracer's, texture units (the tracer bisects
#: to ~1e-11 of the size; the mesh's faces are exact planes in float64).
POSITION_TOLERANCE = 1e-6
#: Cap tessellation tolerance the tests build with.
CAP_TOLERANCE = 1e-4
#: Rays whose true hit lies this close to the plane's border are not compared.
EDGE_MARGIN = 1e-3
#: Points along a doubtful ray where the tracer's classification is asked again.
RETRACE_SAMPLES = 20_000
#: The image size the rays are a grid of (64 x 48 = 3072 rays a view).
SIZE = (64, 48)

#: Ground-truth scenes the mesh is compared on: the §3 cases (crossings, a ridge cut by a groove,
#: an undercut dovetail seen grazing, round caps, T-junctions, mitres, a closed one-sided path).
COMPARED = {
    "oblique_crossing": scenes.oblique_crossing,
    "ridge_cut_by_groove": scenes.ridge_cut_by_groove,
    "dovetail_grazing": scenes.dovetail_grazing,
    "ortho_oblique_mixed": scenes.ortho_oblique_mixed,
    "round_caps_oblique": lambda: scenes.round_caps("oblique"),
    "round_caps_grazing": lambda: scenes.round_caps("grazing"),
    "t_junction_grazing": lambda: scenes.t_junction("grazing"),
    "joined_paths_oblique": lambda: scenes.joined_paths("oblique"),
    "mitre_limit_oblique": lambda: scenes.mitre_limit("oblique"),
    "closed_one_sided_grazing": lambda: scenes.closed_one_sided("grazing"),
    "ends_in_a_ridge_oblique": lambda: scenes.ends_in_a_ridge("oblique"),
}


def _load_example(name: str) -> dict[str, Any]:
    return json.loads((ROOT / "examples" / name).read_text())


def _cast(mesh: Any, origins: np.ndarray, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First hit of each ray on the mesh (NaN where it misses) and its triangle (-1)."""
    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    tri, ray, where = tm.ray.intersects_id(origins, directions, multiple_hits=True,
                                           return_locations=True)
    out = np.full((len(origins), 3), np.nan)
    face = np.full(len(origins), -1)
    t = np.einsum("ij,ij->i", where - origins[ray], directions[ray])
    order = np.argsort(-t)  # nearest last, so it wins
    out[ray[order]] = where[order]
    face[ray[order]] = tri[order]
    return out, face


def _cap_region(geo: dict[str, Any], points: np.ndarray, margin: float) -> np.ndarray:
    """Whether texture-space points lie in a round cap's region: past a free round end's line
    (by more than -margin) and within the strip's reach (+ margin) of the endpoint."""
    s = geo["segments"]
    out = np.zeros(len(points), dtype=bool)
    for i in range(len(s["length"])):
        reach = float(np.abs(geo["profiles"][s["profile"][i]]["points"][:, 0]).max())
        for kind, clip, point in (
            (s["start_kind"][i], s["start_clip"][i], s["a"][i]),
            (s["end_kind"][i], s["end_clip"][i], s["b"][i]),
        ):
            if kind != 0:
                continue
            past = points[:, :2] @ clip[:2] - clip[2] < margin
            near = np.linalg.norm(points[:, :2] - point, axis=1) <= reach + margin
            out |= past & near
    return out


def _compare(scene: dict[str, Any], retrace: bool = True) -> dict[str, Any]:
    """The ground truth's and the mesh's hits along the same rays, and which rays count
    (`retrace`: trace doubtful disagreeing rays again, below)."""
    scene = copy.deepcopy(scene)
    scene["render"] = {**scene.get("render", {}), "width": SIZE[0], "height": SIZE[1],
                       "shadows": False}
    truth = groundtruth.trace(scene, *SIZE)
    origins, directions = groundtruth._camera_rays(scene["camera"], *SIZE)
    mesh = groovers.exact_mesh(scene, CAP_TOLERANCE)
    got, face = _cast(mesh, origins, directions)
    want = truth["position"].reshape(-1, 4)
    sx, sy = scene["mesh"]["size"] if "mesh" in scene else (1.0, 1.0)
    geo = _render._baked(groovers.Scene.from_dict(scene)).geometry()

    def inner(p: np.ndarray) -> np.ndarray:
        return (p[:, 0] > EDGE_MARGIN) & (p[:, 0] < sx - EDGE_MARGIN) & (
            p[:, 1] > EDGE_MARGIN) & (p[:, 1] < sy - EDGE_MARGIN)

    # DESIGN §3: a primary ray that does not cross the proxy (the plane lifted to the highest
    # protrusion) misses; the mesh has no proxy, so only rays that cross it are compared.
    h_top = float(geo["slab"][1])
    proxy = origins + ((h_top - origins[:, 2]) / directions[:, 2])[:, None] * directions
    hit = want[:, 3] > 0
    p = np.where(hit[:, None], want[:, :3], got)
    counted = inner(proxy) & inner(np.nan_to_num(p)) & (hit | np.isfinite(got[:, 0]))
    cap = _cap_region(geo, np.nan_to_num(p), 2 * CAP_TOLERANCE)
    error = np.where(hit & np.isfinite(got[:, 0]), np.linalg.norm(got - want[:, :3], axis=1), np.inf)
    # Where the tracer says itself that it may be wrong (near a discontinuity: a solid sliver
    # thinner than its sample step can be stepped over), a disagreeing ray is traced again, by
    # the tracer's own point classification, at RETRACE_SAMPLES points from the proxy to the
    # mesh's hit: the mesh's hit stands if all of them are air and a point just past it solid.
    doubtful = np.flatnonzero(
        counted & (error > POSITION_TOLERANCE) & groundtruth.discontinuity_mask(truth).reshape(-1)
        & np.isfinite(got[:, 0]))
    confirmed = np.zeros(len(error), dtype=bool)
    if doubtful.size and retrace:
        surf = groundtruth._Surface(scene)
        for i in doubtful:
            t_hit = float((got[i] - proxy[i]) @ directions[i])
            ts = np.linspace(0.0, t_hit - 10 * POSITION_TOLERANCE, RETRACE_SAMPLES)
            air = ~surf.solid(proxy[i] + ts[:, None] * directions[i]).any()
            # Just past it (a ray that grazes an edge meets a sliver thinner than 1e-5).
            past = surf.solid(got[i] + np.array([[0.2], [1.0], [10.0]]) * POSITION_TOLERANCE
                              * directions[i]).any()
            confirmed[i] = air and past
    material = np.where(face >= 0, mesh.face_material[face], -1)
    return {"counted": counted, "cap": cap, "error": error, "confirmed": confirmed,
            "mesh": mesh, "truth": truth, "directions": directions, "material": material}


@functools.cache
def _compared(name: str) -> dict[str, Any]:
    """`_compare` of scene `name` of COMPARED, once per session (three tests read it)."""
    return _compare(COMPARED[name]())


@pytest.mark.parametrize("name", sorted(COMPARED))
def test_mesh_matches_ground_truth(name: str) -> None:
    r = _compared(name)
    away = r["counted"] & ~r["cap"]
    agree = (r["error"] <= POSITION_TOLERANCE)[away] | r["confirmed"][away]
    assert away.sum() > 500, "too few rays compared"
    share = agree.mean()
    assert share >= 0.999, (
        f"{name}: {share:.4%} of {away.sum()} rays agree within {POSITION_TOLERANCE}")


@pytest.mark.parametrize("name", ["round_caps_oblique", "round_caps_grazing",
                                  "mitre_limit_oblique"])
def test_caps_within_tolerance(name: str) -> None:
    """On a cap, the facets lie within CAP_TOLERANCE of the revolved surface: a ray meets them
    within CAP_TOLERANCE / cos(incidence) of the true hit (the true normal's cosine with the
    ray), wherever the incidence is not grazing (cos > 0.2)."""
    r = _compared(name)
    cap = r["counted"] & r["cap"]
    normal = r["truth"]["normal"].reshape(-1, 4)[:, :3]
    cos = np.abs(np.einsum("ij,ij->i", normal, r["directions"]))
    steep = cap & (cos > 0.2)
    assert steep.sum() > 20, "too few cap rays compared"
    bound = CAP_TOLERANCE / cos[steep] + POSITION_TOLERANCE
    share = (r["error"][steep] <= bound).mean()
    assert share >= 0.99, f"{name}: {share:.4%} of {steep.sum()} cap rays within tolerance"


@pytest.mark.parametrize("name", sorted(scenes.ALL) + ["dovetail-grazing.json", "brick-wall.json"])
def test_watertight(name: str) -> None:
    scene = _load_example(name) if name.endswith(".json") else scenes.ALL[name]()
    mesh = groovers.exact_mesh(scene)
    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    assert tm.is_watertight
    assert tm.is_volume
    assert mesh.face_material.min() >= 0
    assert mesh.face_material.max() < len(mesh.materials)


@pytest.mark.parametrize("name", sorted(COMPARED))
def test_materials_follow_the_surface(name: str) -> None:
    """Where the tracer sees a material away from its discontinuities, the mesh's triangle
    there has it (the wall a groove's wedge cuts through a ridge takes the ridge's, DESIGN §3)."""
    r = _compared(name)
    keep = r["counted"] & ~groundtruth.discontinuity_mask(r["truth"]).reshape(-1)
    want = r["truth"]["material"].reshape(-1)
    assert (r["material"][keep] == want[keep]).mean() >= 0.999


#: Perturbed ground-truth scenes (DESIGN §8) the mesh is compared on: a tapering crack with
#: round caps and a perturbed T-junction (the others' tracing is slower; all of them are held
#: watertight below).
PERTURBED = ("taper_round_caps", "perturbed_t_junction")


@pytest.mark.parametrize("name", PERTURBED)
def test_perturbed_mesh_matches_ground_truth(name: str) -> None:
    """A perturbed path's faces are ruled surfaces, lofted within the tolerance; the bake's
    segments follow a sine or poly factor within groovers' POSITION_TOLERANCE (5e-5) too. So
    away from the tracer's discontinuities a hit must lie within (CAP_TOLERANCE + 5e-5) /
    cos(incidence) of the true one (cos floored at 0.2), on at least 99.9 % of the rays, and
    the materials must agree."""
    r = _compare(scenes.PERTURBED[name](), retrace=False)
    keep = r["counted"] & ~groundtruth.discontinuity_mask(r["truth"]).reshape(-1)
    assert keep.sum() > 500, "too few rays compared"
    normal = r["truth"]["normal"].reshape(-1, 4)[:, :3]
    cos = np.abs(np.einsum("ij,ij->i", normal, r["directions"]))
    bound = (CAP_TOLERANCE + 5e-5) / np.maximum(cos, 0.2)
    share = (r["error"] <= bound)[keep].mean()
    assert share >= 0.999, f"{name}: {share:.4%} of {keep.sum()} rays within tolerance"
    want = r["truth"]["material"].reshape(-1)
    assert (r["material"][keep] == want[keep]).mean() >= 0.999


@pytest.mark.parametrize("name", sorted(scenes.PERTURBED))
def test_perturbed_watertight(name: str) -> None:
    mesh = groovers.exact_mesh(scenes.PERTURBED[name]())
    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    assert tm.is_watertight
    assert tm.is_volume


def test_bad_input() -> None:
    scene = scenes.oblique_crossing()
    with pytest.raises(ValueError, match="tolerance"):
        groovers.exact_mesh(scene, tolerance=0.0)
    with pytest.raises(TypeError, match="tolerance"):
        groovers.exact_mesh(scene, tolerance="fine")  # type: ignore[arg-type]
    boxed = copy.deepcopy(scene)
    boxed["mesh"] = {"type": "box", "size": [1, 1, 1]}
    with pytest.raises(ValueError, match="mesh.type"):
        groovers.exact_mesh(boxed)


def test_export_writes_nothing_on_a_bad_extension(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="path"):
        groovers.export_mesh(scenes.oblique_crossing(), tmp_path / "detail.stl")
    assert not os.listdir(tmp_path)


def _scene_file(tmp_path: Path) -> Path:
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scenes.ridge_cut_by_groove()))
    return path


@pytest.mark.parametrize("ext", [".glb", ".obj", ".ply"])
def test_cli_formats_load_back(tmp_path: Path, ext: str, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / f"detail{ext}"
    assert main(["export-mesh", str(_scene_file(tmp_path)), "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert str(out) in captured.out
    # (Forcing a PLY into a mesh copies its face colours to the vertices, which needs scipy.)
    read = trimesh.load(out, process=False, force="mesh" if ext == ".glb" else None)
    # A .glb has one primitive per material, and the vertices they share are written once in
    # each: merged again (trimesh's processing) before the check.
    loaded = trimesh.Trimesh(read.vertices, read.faces, process=ext == ".glb")
    assert loaded.is_watertight
    assert loaded.is_volume
    assert len(loaded.faces) > 0
    if ext == ".ply":  # the face colours are the materials' diffuse, sRGB-encoded
        assert len(np.unique(read.visual.face_colors, axis=0)) == 3
    if ext == ".glb":
        named = trimesh.load(out, process=False)
        assert set(named.geometry) == {"stone", "ridge", "groove"}
    assert sorted(os.listdir(tmp_path)) == sorted(["scene.json", out.name])


def test_cli_bad_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Output paths and options are checked before any work: nothing is written."""
    scene = _scene_file(tmp_path)
    for bad, said in ((["-o", str(tmp_path / "detail.stl")], ".stl"),
                      (["-o", str(tmp_path / "d.glb"), "--tolerance", "-1"], "--tolerance")):
        with pytest.raises(SystemExit) as e:  # usage errors exit through argparse
            main(["export-mesh", str(scene), *bad])
        assert e.value.code == 2
        assert said in capsys.readouterr().err
    assert main(["export-mesh", str(scene), "-o", str(tmp_path / "no" / "detail.glb")]) == 2
    assert "no such folder" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == ["scene.json"]


def test_cli_quiet(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "detail.obj"
    assert main(["export-mesh", str(_scene_file(tmp_path)), "-o", str(out), "--quiet"]) == 0
    assert capsys.readouterr() == ("", "")
    assert out.exists()
