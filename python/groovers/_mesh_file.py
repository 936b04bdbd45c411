"""Triangle meshes from files and from ``trimesh.Trimesh`` objects, with their UVs
(docs/semantics.md "Meshes"):
trimesh loses UVs in several load paths, so files are read with ``process=False`` and every
part is checked for UVs before its arrays are joined by hand, never by trimesh's concatenate.

The built-in meshes' triangles come from the core (``groovers._native.mesh_triangles``), not
from here: one generator, in Rust.
"""

from __future__ import annotations

import logging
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
    normals = _vertex_normals(mesh)
    for what_array, array in (("positions", positions), ("normals", normals), ("UVs", uv)):
        if not np.isfinite(array).all():
            raise SceneError(f"{field}: {what}the mesh's {what_array} are not all finite")
    scale = np.asarray(uv_scale, dtype=np.float64)
    return Loaded(positions, normals, uv * scale, faces.astype(np.uint32))


def _placed(part: Loaded, transform: npt.NDArray[np.float64]) -> Loaded:
    """`part` moved by the 4 x 4 `transform`: positions by it, normals by its linear part's
    inverse transpose (renormalised), the winding reversed where it mirrors. The part's own
    normals are kept: trimesh's scene dump would drop the file's and recompute them."""
    if np.array_equal(transform, np.eye(4)):
        return part
    linear = transform[:3, :3]
    positions = part.positions @ linear.T + transform[:3, 3]
    normals = part.normals @ np.linalg.inv(linear)
    normals /= np.maximum(np.linalg.norm(normals, axis=1), 1e-300)[:, None]
    faces = part.faces if np.linalg.det(linear) > 0 else part.faces[:, ::-1].copy()
    return Loaded(positions, normals, part.uvs, faces)


def _vertex_normals(mesh: Any) -> npt.NDArray[np.float64]:
    """The mesh's vertex normals: the file's, or where it gives none trimesh's, computed from
    the faces (quietly: without scipy trimesh logs a traceback before its fallback)."""
    logger = logging.getLogger("trimesh")
    level = logger.level
    logger.setLevel(logging.ERROR)
    try:
        return np.array(mesh.vertex_normals, dtype=np.float64)
    finally:
        logger.setLevel(level)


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
    # Each part with the transform that places it (a scene's nodes; the identity for a mesh).
    parts: list[tuple[Any, npt.NDArray[np.float64]]] = []
    if isinstance(loaded, trimesh.Scene):
        for node in loaded.graph.nodes_geometry:
            transform, geometry = loaded.graph[node]
            part = loaded.geometry.get(geometry)
            if isinstance(part, trimesh.Trimesh):
                parts.append((part, np.asarray(transform, dtype=np.float64)))
    elif isinstance(loaded, trimesh.Trimesh):
        parts = [(loaded, np.eye(4))]
    if not parts:
        raise SceneError(f"{field}: {name!r} holds no triangle mesh")
    arrays = [_placed(from_trimesh(p, uv_scale, field, repr(name)), m) for p, m in parts]
    offsets = np.cumsum([0] + [len(a.positions) for a in arrays[:-1]])
    return Loaded(
        np.concatenate([a.positions for a in arrays]),
        np.concatenate([a.normals for a in arrays]),
        np.concatenate([a.uvs for a in arrays]),
        np.concatenate([a.faces + np.uint32(o) for a, o in zip(arrays, offsets)]),
    )
