"""glTF 2.0 export: a scene's plane as a textured quad whose PBR material carries the baked
base colour, normal and occlusion maps (docs/gltf.md).

:func:`export_gltf` bakes the maps (:func:`groovers.bake_maps`) and writes ``.glb`` (binary glTF)
or a self-contained ``.gltf`` (JSON, the buffer in a ``data:`` URI); :func:`gltf_document` builds
the document from maps already baked. The document is assembled and serialised with
`pygltflib <https://pypi.org/project/pygltflib/>`_ (:mod:`groovers._gltf_file`, imported on
first use); the PNGs are encoded by the core.

Axes: texture space (u, v, h) has h up (the plane is world z = 0, u = x, v = y); glTF is
Y-up, so ``(u, v, h) -> (X, Y, Z) = (u, h, -v)`` (:data:`TEXTURE_TO_GLTF`, a rotation: still
right-handed). UVs: glTF's texture origin is the image's top-left corner, and the maps' row 0 is
the top (v = sy), so a point (u, v) gets ``TEXCOORD_0 = (u / sx, 1 - v / sy)``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Final

import numpy as np
import numpy.typing as npt

from groovers import _pbr
from groovers._pbr import roughness_of
from groovers._render import SceneLike, _scene
from groovers.frame import _atomic_write
from groovers.maps import DEFAULT_AO_SAMPLES, Maps, bake_maps
from groovers.scene import Plane

if TYPE_CHECKING:
    import pygltflib  # type: ignore[import-untyped]  # no stubs, no py.typed

    from groovers import _gltf_file

__all__ = [
    "GLTF_EXTENSIONS",
    "TEXTURE_TO_GLTF",
    "export_gltf",
    "gltf_document",
    "gltf_uv",
    "roughness_of",
    "write_gltf",
]

#: The file kinds :func:`write_gltf` writes, by extension.
GLTF_EXTENSIONS: Final = {
    ".glb": "binary glTF (one file: JSON and buffer chunks)",
    ".gltf": "glTF JSON, self-contained (the buffer, textures included, in a data: URI)",
}

#: (u, v, h) in texture space -> (X, Y, Z) in glTF: X = u, Y = h (up), Z = -v. A rotation
#: (determinant +1) of a quarter turn about the x axis, so handedness is kept.
TEXTURE_TO_GLTF: Final = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])

#: The quad's corners in texture space (u, v as fractions of the plane's size), counter-clockwise
#: seen from above, and its two triangles (so front faces look up: +Y in glTF).
_CORNERS: Final = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
_TRIANGLES: Final = (0, 1, 2, 0, 2, 3)

#: The tangent's w: the bitangent cross(N, T) * w must be +v, the direction of the normal map's
#: +y (green up): cross(+Y, +X) = -Z, which is +v, so w = +1.
_HANDEDNESS: Final = 1.0


def gltf_uv(u: npt.ArrayLike, v: npt.ArrayLike, size: Sequence[float]) -> npt.NDArray[np.float64]:
    """glTF ``TEXCOORD_0`` of texture-space points (u, v) on a plane of `size` (sx, sy):
    ``(u / sx, 1 - v / sy)``, as glTF's UV origin is the image's top-left corner (v = sy).

    Examples
    --------
    >>> gltf_uv([0.0, 2.0], [0.0, 1.0], (2.0, 1.0)).tolist()
    [[0.0, 1.0], [1.0, 0.0]]
    """
    sx, sy = (float(s) for s in size)
    uu, vv = np.broadcast_arrays(np.asarray(u, np.float64), np.asarray(v, np.float64))
    return np.stack([uu / sx, 1.0 - vv / sy], axis=-1)


def _extension(path: str | os.PathLike[str]) -> str:
    """The (lower-case) extension of `path`, which must be one of :data:`GLTF_EXTENSIONS`."""
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext not in GLTF_EXTENSIONS:
        raise ValueError(f"path: expected a .glb or .gltf file name, got {os.fspath(path)!r}")
    return ext


def _check_name(name: object) -> None:
    """`name` (of the node, mesh and material) must be a non-empty string."""
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"name: expected a non-empty string, got {name!r}")


def _quad(size: tuple[float, float]) -> _gltf_file.Geometry:
    """The plane's quad in glTF's axes: positions, normals (+h), tangents (+u) and UVs."""
    from groovers import _gltf_file

    sx, sy = size
    uv = np.array([(a * sx, b * sy) for a, b in _CORNERS])
    position = np.column_stack([uv, np.zeros(4)]) @ TEXTURE_TO_GLTF.T
    normal = np.tile(TEXTURE_TO_GLTF @ (0.0, 0.0, 1.0), (4, 1))
    tangent = np.tile([*(TEXTURE_TO_GLTF @ (1.0, 0.0, 0.0)), _HANDEDNESS], (4, 1))
    return _gltf_file.Geometry(position, normal, tangent, gltf_uv(uv[:, 0], uv[:, 1], size),
                               np.array(_TRIANGLES, np.uint16))


def gltf_document(scene: SceneLike, maps: Maps, *, name: str = "surface") -> pygltflib.GLTF2:
    """The glTF 2.0 document of `scene`'s plane with `maps` (baked from that scene's surface) as
    its material: a quad (two triangles: POSITION, NORMAL, TANGENT, TEXCOORD_0) and a
    metallic-roughness material with an sRGB ``baseColorTexture`` (each texel's material
    diffuse), a ``normalTexture`` (tangent space, OpenGL convention), a ``metallicRoughnessTexture``
    (roughness from each material's shininess, :func:`roughness_of`) that is also
    the ``occlusionTexture`` (red: the ambient occlusion; no occlusion texture where `maps` has
    none), ``metallicFactor`` 0. The textures are PNGs in the document's buffer
    (:meth:`pygltflib.GLTF2.binary_blob`).

    Parameters
    ----------
    scene : Scene, dict, str or path-like
        The scene (its plane's size and its materials' shininess).
    maps : Maps
        Maps of the scene's surface (:func:`groovers.bake_maps`).
    name : str, default "surface"
        The name of the node, mesh and material.

    Raises
    ------
    ValueError
        If `maps` names a material that the scene lacks.
    """
    from groovers import __version__, _gltf_file

    s = _scene(scene)
    if not isinstance(s.mesh, Plane):
        # The document is the textured quad of a plane; other meshes carry their own UVs.
        raise ValueError(
            f"mesh.type: glTF documents are made of plane meshes only, not {type(s.mesh).__name__}"
        )
    if not isinstance(maps, Maps):
        raise TypeError(f"maps: expected groovers.Maps, got {type(maps).__name__}")
    _check_name(name)
    roughness = _pbr.material_roughness(maps, s.surface.materials)
    textures = _gltf_file.Textures(
        base_colour=_pbr.base_colour_texels(maps),
        normal=_pbr.normal_texels(maps),
        orm=_pbr.orm_texels(maps, roughness),
        occlusion=maps.ao is not None,
        extras={"groovers": _extras(s.mesh.size, maps, roughness)},
    )
    generator = f"groovers {__version__} (pygltflib {_gltf_file.PYGLTFLIB_VERSION})"
    return _gltf_file.document(name, _quad(s.mesh.size), textures, generator)


def _extras(plane_size: tuple[float, float], maps: Maps,
            roughness: list[float]) -> dict[str, object]:
    """What the material's ``extras.groovers`` records: sizes, conventions and the palette."""
    rows, cols = maps.shape
    return {
        "plane_size": list(plane_size),
        "texture_size": [cols, rows],
        "axes": "texture (u, v, h) -> glTF (X, Y, Z) = (u, h, -v)",
        "uv": "TEXCOORD_0 = (u / sx, 1 - v / sy): row 0 of every texture is v = sy",
        "normal": "tangent space, OpenGL convention: +x = +u (TANGENT), +y = +v (green up)",
        "ao_samples": maps.ao_samples,
        "ao_distance": maps.ao_distance,
        "palette": [
            {"index": k, "name": n, "diffuse": list(d), "roughness": r}
            for k, ((n, d), r) in enumerate(zip(maps.materials, roughness, strict=True))
        ],
    }


def write_gltf(document: pygltflib.GLTF2, path: str | os.PathLike[str]) -> None:
    """Write `document` (:func:`gltf_document`) to `path`, a ``.glb`` or ``.gltf`` file
    (:data:`GLTF_EXTENSIONS`), atomically: a temporary file beside it, then renamed, so a failed
    write leaves nothing behind and an existing file as it was.

    Raises
    ------
    ValueError
        If `path` does not end in .glb or .gltf.
    OSError
        If the file cannot be written (a missing folder creates nothing).
    """
    from groovers import _gltf_file

    data = _gltf_file.file_bytes(document, binary=_extension(path) == ".glb")
    _atomic_write(path, lambda f: f.write(data))


def export_gltf(
    scene: SceneLike,
    path: str | os.PathLike[str],
    resolution: int | Sequence[int] = 1024,
    *,
    ao_samples: int = DEFAULT_AO_SAMPLES,
    ao_distance: float | None = None,
    ao_seed: int = 0,
    name: str = "surface",
) -> Maps:
    """Bake `scene`'s maps and write its plane as a glTF 2.0 asset with a PBR material.

    The file (``.glb``, or a self-contained ``.gltf``) holds one node, a quad of the plane in
    glTF's Y-up axes (:data:`TEXTURE_TO_GLTF`) with POSITION, NORMAL, TANGENT and TEXCOORD_0,
    and its material (:func:`gltf_document`): base colour, normal and occlusion textures as
    8-bit PNGs, the size of the maps. docs/gltf.md has the conventions.

    Parameters
    ----------
    scene : Scene, dict, str or path-like
        As for :func:`groovers.render`.
    path : str or path-like
        The file to write; its extension (.glb or .gltf) says which kind. Checked before the
        bake.
    resolution : int or (int, int), default 1024
        The textures' size, as for :func:`groovers.bake_maps`.
    ao_samples : int, default 16
        Ambient-occlusion rays a texel; 0 bakes none and writes no occlusion texture.
    ao_distance : float, optional
        How far an occlusion ray looks (texture units; default 8 x the height range).
    ao_seed : int, default 0
        Seed of the occlusion's sampling pattern.
    name : str, default "surface"
        The name of the node, mesh and material.

    Returns
    -------
    Maps
        The maps the textures were made from.

    Raises
    ------
    SceneError
        If the scene is invalid.
    ValueError, TypeError
        For a path that is not .glb or .gltf, or a resolution or occlusion argument out of
        range (as :func:`groovers.bake_maps`).
    OSError
        If the file cannot be written; nothing is left behind.

    Examples
    --------
    >>> import os, tempfile, groovers
    >>> scene = groovers.Scene(
    ...     camera=groovers.Camera(eye=(1, -1, 1), target=(1, 0.5, 0)),
    ...     surface=groovers.Surface(
    ...         "stone", {"stone": groovers.Material((0.6, 0.55, 0.5))},
    ...         {"v": groovers.Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
    ...         [groovers.Path([(0.2, 0.5), (1.8, 0.5)], "v")]),
    ...     mesh=groovers.Plane((2, 1)))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     maps = groovers.export_gltf(scene, os.path.join(d, "plate.glb"), 32, ao_samples=4)
    ...     os.listdir(d)
    ['plate.glb']
    >>> maps.shape  # the textures' size: (rows, columns)
    (16, 32)
    """
    _extension(path)
    _check_name(name)
    s = _scene(scene)
    maps = bake_maps(s, resolution, ao_samples=ao_samples, ao_distance=ao_distance, ao_seed=ao_seed)
    write_gltf(gltf_document(s, maps, name=name), path)
    return maps
