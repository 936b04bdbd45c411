"""Exact meshes of the detail: a plane with every feature cut in or added on, as a closed triangle
mesh (docs/export-mesh.md).

:func:`exact_mesh` builds it (:mod:`groovers._exact_mesh`: swept profile solids and manifold3d
booleans, over the segments exactly as the bake resolved them); :func:`export_mesh` writes it as
``.glb`` (one primitive per material, PBR base colour = the material's diffuse), ``.obj``
(geometry) or ``.ply`` (geometry and per-face sRGB colours), written atomically. trimesh writes
the files.

Axes: OBJ and PLY are in texture space (u, v, h) = world (x, y, z) of the plane, z up; glTF is
Y-up, so ``.glb`` has ``(X, Y, Z) = (u, h, -v)`` as :func:`groovers.export_gltf` does
(:data:`groovers.gltf.TEXTURE_TO_GLTF`).
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Callable
from typing import TYPE_CHECKING, Final

import numpy as np

from groovers import _exact_mesh
from groovers._exact_mesh import DEFAULT_TOLERANCE, ExactMesh
from groovers._pbr import linear_to_srgb
from groovers._render import SceneLike, _baked, _scene
from groovers.frame import _atomic_write
from groovers.gltf import TEXTURE_TO_GLTF
from groovers.scene import Plane

if TYPE_CHECKING:
    import trimesh

__all__ = [
    "DEFAULT_TOLERANCE",
    "MESH_EXTENSIONS",
    "ExactMesh",
    "exact_mesh",
    "export_mesh",
    "write_mesh",
]

#: The file kinds :func:`export_mesh` writes, by extension.
MESH_EXTENSIONS: Final = {
    ".glb": "binary glTF 2.0, Y-up, one primitive per material (PBR base colour)",
    ".obj": "Wavefront OBJ, texture space (z up), geometry only",
    ".ply": "binary PLY, texture space (z up), per-face sRGB colours",
}


def _extension(path: str | os.PathLike[str]) -> str:
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext not in MESH_EXTENSIONS:
        raise ValueError(
            f"path: {os.fspath(path)!r} is not one of {', '.join(MESH_EXTENSIONS)}"
        )
    return ext


def _check_tolerance(tolerance: float) -> float:
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)):
        raise TypeError(f"tolerance: expected a number, got {type(tolerance).__name__}")
    t = float(tolerance)
    if not (math.isfinite(t) and t > 0):
        raise ValueError(f"tolerance: expected a positive finite number, got {tolerance!r}")
    return t


def exact_mesh(
    scene: SceneLike,
    tolerance: float = DEFAULT_TOLERANCE,
    progress: Callable[[int, int], None] | None = None,
) -> ExactMesh:
    """The exact solid of `scene`'s plane and features as a closed, oriented triangle mesh.

    The solid of docs/semantics.md: the base slab (h from below the deepest groove up to 0 over the
    plane's rectangle) with every ridge added and every groove (with its wedge) cut away,
    clipped to the rectangle. Faces are exact planes except the round caps, whose revolved
    surfaces, and perturbed paths' faces (docs/semantics.md: ruled surfaces), are tessellated within
    `tolerance`.

    Parameters
    ----------
    scene : Scene, dict, str or path-like
        As for :func:`groovers.render`; its mesh must be a plane.
    tolerance : float, default 1e-4
        Largest distance, in texture units, between the facets of a curved surface (a round
        cap, a perturbed path's face) and the true surface.
    progress : callable, optional
        Called as ``progress(done, total)`` as segments are swept.

    Returns
    -------
    ExactMesh
        Vertices (u, v, h), triangles, each triangle's material index and the materials.

    Raises
    ------
    SceneError
        If the scene is invalid.
    ValueError
        If the mesh is not a plane (``mesh.type``) or `tolerance` is not a positive number.

    Examples
    --------
    >>> import groovers
    >>> scene = groovers.Scene(
    ...     camera=groovers.Camera(eye=(0.5, -1, 1), target=(0.5, 0.5, 0)),
    ...     surface=groovers.Surface(
    ...         "stone", {"stone": groovers.Material((0.6, 0.55, 0.5))},
    ...         {"v": groovers.Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
    ...         [groovers.Path([(0.2, 0.5), (0.8, 0.5)], "v", cap="butt")]))
    >>> mesh = groovers.exact_mesh(scene)
    >>> round(float(mesh.vertices[:, 2].min()), 4), mesh.faces.shape[1]
    (-0.0165, 3)
    """
    t = _check_tolerance(tolerance)
    s = _scene(scene)
    if not isinstance(s.mesh, Plane):
        raise ValueError(
            f"mesh.type: exact meshes are made of plane meshes only, not {type(s.mesh).__name__}"
        )
    return _exact_mesh.build(_baked(s).geometry(), t, progress)


def _trimesh(mesh: ExactMesh, faces: np.ndarray | None = None) -> trimesh.Trimesh:
    import trimesh

    return trimesh.Trimesh(
        mesh.vertices, mesh.faces if faces is None else mesh.faces[faces], process=False
    )


def _glb(mesh: ExactMesh) -> bytes:
    """One node per material (its triangles, vertices rotated to Y-up), each a PBR material
    whose base colour is the material's linear diffuse, as glTF's baseColorFactor is."""
    import trimesh
    from trimesh.visual.material import PBRMaterial

    scene = trimesh.Scene()
    rotated = mesh.vertices @ TEXTURE_TO_GLTF.T
    for index, (name, diffuse) in enumerate(mesh.materials):
        tris = np.flatnonzero(mesh.face_material == index)
        if not tris.size:
            continue
        used, inverse = np.unique(mesh.faces[tris], return_inverse=True)
        part = trimesh.Trimesh(rotated[used], inverse.reshape(-1, 3), process=False)
        # trimesh has no type annotations: these calls are untyped for mypy --strict.
        part.visual = trimesh.visual.TextureVisuals(  # type: ignore[no-untyped-call]
            material=PBRMaterial(  # type: ignore[no-untyped-call]
                name=name, baseColorFactor=[*diffuse, 1.0], metallicFactor=0.0
            )
        )
        scene.add_geometry(part, node_name=name, geom_name=name)
    data = scene.export(file_type="glb")  # type: ignore[no-untyped-call]
    assert isinstance(data, bytes)
    return data


def _ply(mesh: ExactMesh) -> bytes:
    colours = np.array([linear_to_srgb(np.clip(d, 0, 1)) for _, d in mesh.materials])
    rgb = np.floor(255 * colours + 0.5).astype(np.uint8)
    import trimesh

    m = _trimesh(mesh)
    m.visual = trimesh.visual.ColorVisuals(
        m, face_colors=np.column_stack([rgb[mesh.face_material], np.full(len(mesh.faces), 255, np.uint8)])
    )
    data = m.export(file_type="ply", encoding="binary")
    assert isinstance(data, bytes)
    return data


def _obj(mesh: ExactMesh) -> bytes:
    text = _trimesh(mesh).export(file_type="obj", include_normals=False, include_texture=False)
    assert isinstance(text, str)
    return text.encode()


_WRITERS: Final = {".glb": _glb, ".ply": _ply, ".obj": _obj}


def write_mesh(mesh: ExactMesh, path: str | os.PathLike[str]) -> None:
    """Write `mesh` to `path` (.glb, .obj or .ply, by its extension), whole or not at all."""
    data = _WRITERS[_extension(path)](mesh)
    buffer = io.BytesIO(data)
    _atomic_write(path, lambda f: f.write(buffer.getbuffer()))


def export_mesh(
    scene: SceneLike,
    path: str | os.PathLike[str],
    tolerance: float = DEFAULT_TOLERANCE,
    progress: Callable[[int, int], None] | None = None,
) -> ExactMesh:
    """Build `scene`'s exact mesh (:func:`exact_mesh`) and write it to `path`.

    Parameters
    ----------
    scene : Scene, dict, str or path-like
        As for :func:`groovers.render`; its mesh must be a plane.
    path : str or path-like
        ``.glb``, ``.obj`` or ``.ply`` (:data:`MESH_EXTENSIONS`); checked before any work.
    tolerance : float, default 1e-4
        Largest distance, in texture units, between the facets of a curved surface (a round
        cap, a perturbed path's face) and the true surface.
    progress : callable, optional
        As for :func:`exact_mesh`.

    Returns
    -------
    ExactMesh
        The mesh written.

    Raises
    ------
    SceneError, ValueError
        As for :func:`exact_mesh`, and for a path of another extension.
    OSError
        If the file cannot be written; nothing is left behind.

    Examples
    --------
    >>> import os, tempfile, groovers
    >>> ridge = groovers.Profile([(-0.02, 0), (0, 0.01), (0.02, 0)])
    >>> surface = groovers.Surface("stone", {"stone": groovers.Material((0.6, 0.55, 0.5))},
    ...                            {"ridge": ridge}, [groovers.Path([(0.1, 0.1), (0.9, 0.9)], "ridge")])
    >>> scene = groovers.Scene(camera=groovers.Camera(eye=(0.5, -1, 1), target=(0.5, 0.5, 0)),
    ...                        surface=surface)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     mesh = groovers.export_mesh(scene, os.path.join(d, "ridge.ply"))
    ...     os.listdir(d)
    ['ridge.ply']
    >>> round(float(mesh.vertices[:, 2].max()), 4)  # the ridge's top
    0.01
    """
    _extension(path)
    mesh = exact_mesh(scene, tolerance, progress)
    write_mesh(mesh, path)
    return mesh
