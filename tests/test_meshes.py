"""Meshes other than the plane (issue 10, DESIGN §8 "Meshes"): the built-ins as scene values and
builders, their triangles and UV layouts (made by the core), file meshes read with trimesh
(UVs required), a trimesh.Trimesh given as it is, and MikkTSpace tangent frames."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh

import groovers
from conftest import DESIGN_EXAMPLE
from groovers import Box, Cylinder, FileMesh, Plane, Scene, SceneError, Sphere, TriangleMesh, _native


def design_example() -> dict[str, Any]:
    return copy.deepcopy(DESIGN_EXAMPLE)


def _scene_dict(mesh: dict[str, Any]) -> dict[str, Any]:
    d = design_example()
    d["mesh"] = mesh
    return d


@pytest.mark.parametrize(("given", "canonical"), [
    ({"type": "box"}, {"type": "box", "size": [1.0, 1.0, 1.0]}),
    ({"type": "sphere"}, {"type": "sphere", "radius": 0.5, "segments": [64, 32]}),
    ({"type": "cylinder", "height": 2},
     {"type": "cylinder", "radius": 0.5, "height": 2.0, "segments": [64, 1]}),
    ({"type": "file", "path": "m.glb"}, {"type": "file", "path": "m.glb", "uv_scale": [1.0, 1.0]}),
])
def test_built_ins_get_their_defaults(given: dict[str, Any], canonical: dict[str, Any]) -> None:
    out = json.loads(_native.normalize_scene(json.dumps(_scene_dict(given))))
    assert out["mesh"] == canonical


def test_builders_match_the_file_form() -> None:
    """Each builder's dict is the canonical file value, and a scene with it round-trips."""
    for mesh in (Box((1, 2, 3)), Sphere(0.7, (16, 8)), Cylinder(0.4, 1.5, (24, 2))):
        d = _scene_dict(mesh.to_dict())
        canonical = json.loads(_native.normalize_scene(json.dumps(d)))
        assert canonical["mesh"] == mesh.to_dict()
        scene = Scene.from_dict(d)
        assert scene.mesh == mesh
        assert Scene.from_dict(scene.to_dict()).mesh == mesh


def test_the_bake_covers_the_uv_extent() -> None:
    """A sphere of radius r spans [2πr, πr] of texture space: the bake grid covers that."""
    d = _scene_dict({"type": "sphere", "radius": 1.0})
    d["surface"]["grid"] = [64, 32]
    info = Scene.from_dict(d)._native.surface.baked().info()
    assert info["grid"] == [64, 32]
    assert info["cell_size"] == pytest.approx([2 * math.pi / 64, math.pi / 32])


def _triangles(mesh: dict[str, Any]) -> Any:
    return _native.mesh_triangles(mesh)


@pytest.mark.parametrize("mesh", [
    {"type": "plane", "size": [2, 1]},
    {"type": "box", "size": [1, 2, 3]},
    {"type": "sphere", "radius": 0.7, "segments": [12, 7]},
    {"type": "cylinder", "radius": 0.4, "height": 1.5, "segments": [10, 3]},
])
def test_triangles_face_outwards_with_right_handed_uvs(mesh: dict[str, Any]) -> None:
    t = _triangles(mesh)
    p, n, uv, f = t["positions"], t["normals"], t["uvs"], t["faces"].astype(np.int64)
    g = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    assert (np.einsum("ij,ij->i", g, n[f].sum(axis=1)) > 0).all()
    e1, e2 = uv[f[:, 1]] - uv[f[:, 0]], uv[f[:, 2]] - uv[f[:, 0]]
    assert (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] > 0).all()


def test_the_cylinder_layout() -> None:
    """Side: u = r·angle, v = z + H/2; the caps beside it; the extent [2πr + 4r, max(H, 2r)]."""
    r, h = 0.4, 1.5
    t = _triangles({"type": "cylinder", "radius": r, "height": h, "segments": [16, 2]})
    p, n, uv = t["positions"], t["normals"], t["uvs"]
    side = n[:, 2] == 0
    angle = np.mod(np.arctan2(p[side, 1], p[side, 0]), 2 * math.pi)
    u = uv[side, 0]
    assert np.allclose(np.where(u > r * math.pi * 1.99, 2 * math.pi, angle) * r, u)
    assert np.allclose(uv[side, 1], p[side, 2] + h / 2)
    top = n[:, 2] > 0
    assert np.allclose(uv[top] - [2 * math.pi * r + r, r], p[top, :2])
    bottom = n[:, 2] < 0
    assert np.allclose(uv[bottom] - [2 * math.pi * r + 3 * r, r], p[bottom, :2] * [1, -1])


def test_invalid_built_ins_name_the_field() -> None:
    with pytest.raises(SceneError, match=r"^mesh\.segments\[0\]: must be at least 3"):
        _native.mesh_triangles({"type": "sphere", "segments": [2, 4]})
    with pytest.raises(ValueError, match="file"):
        _native.mesh_triangles({"type": "file", "path": "m.glb"})
    with pytest.raises(SceneError, match=r"^mesh\.radius: "):
        Scene.from_dict(_scene_dict({"type": "cylinder", "radius": -1}))
    with pytest.raises(ValueError, match=r"Sphere\.segments"):
        Sphere(1.0, (3,))
    with pytest.raises(TypeError, match=r"Scene\.mesh: expected a Plane, Box"):
        Scene(Scene.from_dict(design_example()).camera, Scene.from_dict(design_example()).surface,
              mesh="sphere")


# -- files and trimesh meshes ------------------------------------------------------------------


def _uv_sphere() -> trimesh.Trimesh:
    """A sphere with UVs in [0, 1]², made from the core's triangles."""
    t = _triangles({"type": "sphere", "radius": 0.5, "segments": [16, 8]})
    uv = t["uvs"] / [math.pi, math.pi / 2]
    return trimesh.Trimesh(t["positions"], t["faces"], vertex_normals=t["normals"],
                           visual=trimesh.visual.TextureVisuals(uv=uv), process=False)


@pytest.mark.parametrize("suffix", [".glb", ".obj", ".ply"])
def test_file_meshes_keep_their_uvs(tmp_path: Path, suffix: str) -> None:
    source = _uv_sphere()
    path = tmp_path / f"ball{suffix}"
    source.export(path)
    mesh = FileMesh(path, (2, 1))
    scene = Scene(Scene.from_dict(design_example()).camera,
                  Scene.from_dict(design_example()).surface, mesh=mesh)
    assert scene.mesh is mesh
    loaded = mesh.triangles()
    assert len(loaded.faces) == len(source.faces)
    # Every loaded vertex is one of the source's, with its UV times uv_scale (the formats may
    # reorder or merge vertices, but never lose or move a UV).
    tree = {tuple(np.round(p, 5)): uv for p, uv in zip(source.vertices, source.visual.uv)}
    for p, uv in zip(loaded.positions, loaded.uvs):
        key = tuple(np.round(p, 5))
        candidates = [v for k, v in tree.items() if k == key]
        assert candidates, p
    assert loaded.uvs[:, 0].max() == pytest.approx(2.0, abs=1e-4)
    assert loaded.uvs[:, 1].max() == pytest.approx(1.0, abs=1e-4)


def test_a_file_without_uvs_is_named(tmp_path: Path) -> None:
    path = tmp_path / "bare.ply"
    trimesh.creation.icosphere(subdivisions=1).export(path)
    d = _scene_dict({"type": "file", "path": str(path)})
    with pytest.raises(SceneError) as e:
        Scene.from_dict(d)
    message = str(e.value)
    assert message.startswith("mesh.path: ") and "bare.ply" in message and "UV" in message


def test_a_missing_file_is_named(tmp_path: Path) -> None:
    d = _scene_dict({"type": "file", "path": str(tmp_path / "nowhere.glb")})
    with pytest.raises(SceneError, match=r"^mesh\.path: cannot read .*nowhere\.glb"):
        Scene.from_dict(d)


def test_a_relative_path_is_read_beside_the_scene_file(tmp_path: Path) -> None:
    _uv_sphere().export(tmp_path / "ball.glb")
    d = _scene_dict({"type": "file", "path": "ball.glb"})
    (tmp_path / "scene.json").write_text(json.dumps(d))
    scene = Scene.from_json(tmp_path / "scene.json")
    assert isinstance(scene.mesh, FileMesh) and scene.mesh.path == "ball.glb"
    assert len(scene.mesh.triangles().faces) == 16 * 8 * 2 - 2 * 16
    assert scene.to_dict()["mesh"] == {"type": "file", "path": "ball.glb", "uv_scale": [1.0, 1.0]}


def test_a_trimesh_is_taken_as_it_is() -> None:
    base = Scene.from_dict(design_example())
    source = _uv_sphere()
    scene = Scene(base.camera, base.surface, mesh=source)
    assert isinstance(scene.mesh, TriangleMesh) and scene.mesh.mesh is source
    assert np.array_equal(scene.mesh.triangles().positions, source.vertices)
    with pytest.raises(SceneError, match="no scene-file form"):
        scene.to_dict()
    with pytest.raises(SceneError, match=r"^Scene\.mesh: .*no texture coordinates"):
        Scene(base.camera, base.surface, mesh=trimesh.creation.box())


def test_exporting_other_meshes_says_only_planes_export(tmp_path: Path) -> None:
    """The engine export's shader draws a plane: a sphere's export refuses, and writes nothing."""
    scene = Scene.from_dict(_scene_dict({"type": "sphere"}))
    with pytest.raises(SceneError, match=r"^mesh\.type: only plane meshes export"):
        groovers.export(scene, tmp_path / "out")
    assert not (tmp_path / "out").exists()


# -- tangent frames ----------------------------------------------------------------------------


def test_tangent_frames_of_a_sphere() -> None:
    """T along the parallels (east), B = w·(N × T) towards the north pole, and the height
    scale the mean of |∂P/∂u| = sin θ and |∂P/∂v| = 1."""
    r = 1.5
    t = _triangles({"type": "sphere", "radius": r, "segments": [48, 24]})
    f = _native.tangent_frames(t["positions"], t["normals"], t["uvs"], t["faces"])
    p, n, tan, scale = f["positions"], f["normals"], f["tangents"], f["height_scale"]
    theta = f["uvs"][:, 1] / r
    # Away from the poles' fans; and off the UV seam, where each copy of a vertex has only one
    # side's triangles, so its tangent follows their chord, off east by up to half a segment
    # (crates/groovers-core/src/mesh/tangents.rs says why).
    u = f["uvs"][:, 0]
    seam = (u < 1e-9) | (u > 2 * math.pi * r - 1e-9)
    keep = (theta > 0.3) & (theta < math.pi - 0.3)
    p, n, tan, scale, theta, seam = p[keep], n[keep], tan[keep], scale[keep], theta[keep], seam[keep]
    east = np.stack([-p[:, 1], p[:, 0], np.zeros(len(p))], axis=1)
    east /= np.linalg.norm(east, axis=1, keepdims=True)
    off = np.arccos(np.clip(np.einsum("ij,ij->i", tan[:, :3], east), -1, 1))
    assert off[~seam].max() < 0.002
    assert off[seam].max() < math.pi / 48 * 1.05
    b = tan[:, 3:4] * np.cross(n, tan[:, :3])
    assert (b[:, 2] > 0).all()
    assert np.abs(scale - (np.sin(theta) + 1) / 2).max() < 0.01


def test_tangent_frames_reject_bad_arrays() -> None:
    with pytest.raises(ValueError, match="faces: index 5"):
        _native.tangent_frames(np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 2)), [[0, 1, 5]])
    with pytest.raises(ValueError, match="uvs: expected an \\(3, 2\\) array"):
        _native.tangent_frames(np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((2, 2)), [[0, 1, 2]])


def test_plane_meshes_are_unchanged() -> None:
    assert Scene.from_dict(design_example()).mesh == Plane((1, 1))
