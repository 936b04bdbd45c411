"""Triangle meshes from files and from ``trimesh.Trimesh`` objects, with their UVs (DESIGN §7:
trimesh loses UVs in several load paths, so files are read with ``process=False`` and every
part is checked for UVs before its arrays are joined by hand, never by trimesh's concatenate).

The built-in meshes' triangles come from the core (``groovers._native.mesh_triangles``), not
from here: one generator, in Rust.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

from groovers.errors import SceneError

__all__ = ["Loaded", "from_trimesh", "load"]


class Loaded(NamedTuple):
    """An indexed triangle mesh as float64 / uint32 numpy arrays."""

    #: (N, 3) world positions.
    positions: npt.NDArray[np.float64]
    #: (N, 3) world unit normals.
    normals: npt.NDArray[np.float64]
    #: (N, 2) texture-space (u, v): the mesh's UVs times the uv_scale.
    uvs: npt.NDArray[np.float64]
    #: (M, 3) vertex indices, counter-clockwise seen from outside.
    faces: npt.NDArray[np.uint32]


def _uvs(mesh: Any) -> npt.NDArray[np.float64] | None:
    uv = getattr(getattr(mesh, "visual", None), "uv", None)
    if uv is None:
        return None
    uv = np.asarray(uv, dtype=np.float64)
    if uv.ndim != 2 or uv.shape[1] != 2 or len(uv) != len(mesh.vertices):
        return None
    return uv


def from_trimesh(mesh: Any, uv_scale: Sequence[float], field: str, name: str = "") -> Loaded:
    """The arrays of a ``trimesh.Trimesh`` (copied). A SceneError naming `field` (and the
    file `name`, when given) if it has no UV per vertex, no faces, or non-finite numbers."""
    import trimesh

    what = f"{name}: " if name else ""
    if not isinstance(mesh, trimesh.Trimesh):
        raise TypeError(f"{field}: expected a trimesh.Trimesh, got {type(mesh).__name__}")
    uv = _uvs(mesh)
    if uv is None:
        raise SceneError(
            f"{field}: {what}the mesh has no texture coordinates (UVs, one per vertex); "
            "features are placed in UV space, so the mesh needs them")
    positions = np.array(mesh.vertices, dtype=np.float64)
    faces = np.array(mesh.faces, dtype=np.int64)
    if len(faces) == 0:
        raise SceneError(f"{field}: {what}the mesh has no triangles")
    if faces.min() < 0 or faces.max() >= len(positions):
        raise SceneError(f"{field}: {what}a face refers to a vertex the mesh does not have")
    # trimesh computes normals from the faces where the file gives none.
    normals = np.array(mesh.vertex_normals, dtype=np.float64)
    for what_array, array in (("positions", positions), ("normals", normals), ("UVs", uv)):
        if not np.isfinite(array).all():
            raise SceneError(f"{field}: {what}the mesh's {what_array} are not all finite")
    scale = np.asarray(uv_scale, dtype=np.float64)
    return Loaded(positions, normals, uv * scale, faces.astype(np.uint32))


def load(path: str | os.PathLike[str], uv_scale: Sequence[float], field: str) -> Loaded:
    """Reads an OBJ, glTF, GLB or PLY file into one mesh (a scene's parts placed by their
    transforms, joined). SceneError naming `field` and the file if it cannot be read or has
    a part without UVs."""
    import trimesh

    name = os.fspath(path)
    try:
        loaded = trimesh.load(name, process=False)
    except (OSError, ValueError, KeyError, IndexError) as e:
        raise SceneError(f"{field}: cannot read {name!r}: {e}") from None
    if isinstance(loaded, trimesh.Scene):
        parts = [g for g in loaded.dump(concatenate=False) if isinstance(g, trimesh.Trimesh)]
    elif isinstance(loaded, trimesh.Trimesh):
        parts = [loaded]
    else:
        parts = []
    if not parts:
        raise SceneError(f"{field}: {name!r} holds no triangle mesh")
    arrays = [from_trimesh(p, uv_scale, field, repr(name)) for p in parts]
    offsets = np.cumsum([0] + [len(a.positions) for a in arrays[:-1]])
    return Loaded(
        np.concatenate([a.positions for a in arrays]),
        np.concatenate([a.normals for a in arrays]),
        np.concatenate([a.uvs for a in arrays]),
        np.concatenate([a.faces + np.uint32(o) for a, o in zip(arrays, offsets)]),
    )
