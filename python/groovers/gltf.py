"""glTF 2.0 export: a scene's plane as a textured quad whose PBR material carries the baked
base colour, normal and occlusion maps (docs/gltf.md).

:func:`export_gltf` bakes the maps (:func:`groovers.bake_maps`) and writes ``.glb`` (binary glTF)
or a self-contained ``.gltf`` (JSON, the buffer in a ``data:`` URI); :func:`gltf_document` builds
the document from maps already baked. The document is assembled and serialised with
`pygltflib <https://pypi.org/project/pygltflib/>`_; the PNGs are encoded by the core.

Axes: texture space (u, v, h) has h up (the plane is world z = 0, u = x, v = y); glTF is
Y-up, so ``(u, v, h) -> (X, Y, Z) = (u, h, -v)`` (:data:`TEXTURE_TO_GLTF`, a rotation: still
right-handed). UVs: glTF's texture origin is the image's top-left corner, and the maps' row 0 is
the top (v = sy), so a point (u, v) gets ``TEXCOORD_0 = (u / sx, 1 - v / sy)``.
"""

from __future__ import annotations

import base64
import copy
import os
from collections.abc import Sequence
from typing import Final

import numpy as np
import numpy.typing as npt
import pygltflib

from groovers import _native, _pbr
from groovers._render import SceneLike, _scene
from groovers.frame import _atomic_write
from groovers.maps import DEFAULT_AO_SAMPLES, Maps, bake_maps
from groovers.scene import Scene

__all__ = [
    "GLTF_EXTENSIONS",
    "TEXTURE_TO_GLTF",
    "export_gltf",
    "gltf_document",
    "gltf_uv",
    "write_gltf",
]

#: The file kinds :func:`export_gltf` writes, by extension.
GLTF_EXTENSIONS: Final = {
    ".glb": "binary glTF (one file: JSON and buffer chunks)",
    ".gltf": "glTF JSON, self-contained (the buffer, textures included, in a data: URI)",
}

#: (u, v, h) in texture space -> (X, Y, Z) in glTF: X = u, Y = h (up), Z = -v.
TEXTURE_TO_GLTF: Final = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])

# glTF enumerations (glTF 2.0 specification, 5.1 accessor, 5.11 bufferView, 5.26 sampler).
_FLOAT: Final = 5126
_UNSIGNED_SHORT: Final = 5123
_ARRAY_BUFFER: Final = 34962
_ELEMENT_ARRAY_BUFFER: Final = 34963
_LINEAR: Final = 9729
_LINEAR_MIPMAP_LINEAR: Final = 9987
_CLAMP_TO_EDGE: Final = 33071

#: The quad's corners in texture space (u, v as fractions of the plane's size), counter-clockwise
#: seen from above, and its two triangles (front faces up: +Y in glTF).
_CORNERS: Final = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
_TRIANGLES: Final = (0, 1, 2, 0, 2, 3)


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


class _Buffer:
    """The document's one buffer, filled view by view (each 4-byte aligned)."""

    def __init__(self, document: pygltflib.GLTF2) -> None:
        self._document = document
        self._blob = bytearray()

    def view(self, data: bytes, target: int | None = None) -> int:
        """Append `data` as a new bufferView; its index."""
        self._blob += b"\0" * (-len(self._blob) % 4)
        self._document.bufferViews.append(pygltflib.BufferView(
            buffer=0, byteOffset=len(self._blob), byteLength=len(data), target=target))
        self._blob += data
        return len(self._document.bufferViews) - 1

    def accessor(self, array: npt.NDArray[np.generic], kind: str, *, bounds: bool = False) -> int:
        """Append `array` (float32 rows, or uint16 indices) as a bufferView and accessor of type
        `kind` (``"VEC3"``, ``"SCALAR"``, ...); `bounds` adds its min and max."""
        indices = array.dtype == np.uint16
        view = self.view(np.ascontiguousarray(array).astype("<u2" if indices else "<f4").tobytes(),
                         _ELEMENT_ARRAY_BUFFER if indices else _ARRAY_BUFFER)
        rows = array.reshape(len(array), -1)
        self._document.accessors.append(pygltflib.Accessor(
            bufferView=view, byteOffset=0, componentType=_UNSIGNED_SHORT if indices else _FLOAT,
            count=len(array), type=kind,
            min=[float(x) for x in rows.min(axis=0)] if bounds else None,
            max=[float(x) for x in rows.max(axis=0)] if bounds else None,
        ))
        return len(self._document.accessors) - 1

    def image(self, rgba: npt.NDArray[np.uint8], name: str) -> int:
        """Append `rgba` as an embedded PNG image and a texture of it (sampler 0); the texture's
        index."""
        view = self.view(_native.encode_png(rgba))
        self._document.images.append(pygltflib.Image(bufferView=view, mimeType="image/png",
                                                     name=name))
        self._document.textures.append(pygltflib.Texture(
            sampler=0, source=len(self._document.images) - 1, name=name))
        return len(self._document.textures) - 1

    def close(self) -> None:
        """Attach the blob as the document's buffer 0 (the GLB's binary chunk)."""
        self._blob += b"\0" * (-len(self._blob) % 4)
        self._document.buffers = [pygltflib.Buffer(byteLength=len(self._blob))]
        self._document.set_binary_blob(bytes(self._blob))


def _quad(buffer: _Buffer, size: tuple[float, float]) -> pygltflib.Attributes:
    """The plane's quad: positions, normals, tangents (w = +1) and UVs, in glTF's axes."""
    sx, sy = size
    uv_tex = np.array([(a * sx, b * sy) for a, b in _CORNERS])
    texture = np.column_stack([uv_tex, np.zeros(4)])
    position = texture @ TEXTURE_TO_GLTF.T
    normal = np.tile(TEXTURE_TO_GLTF @ (0.0, 0.0, 1.0), (4, 1))  # +h: +Y
    tangent = np.tile([*(TEXTURE_TO_GLTF @ (1.0, 0.0, 0.0)), 1.0], (4, 1))  # +u; w: see docs
    return pygltflib.Attributes(
        POSITION=buffer.accessor(position, "VEC3", bounds=True),
        NORMAL=buffer.accessor(normal, "VEC3"),
        TANGENT=buffer.accessor(tangent, "VEC4"),
        TEXCOORD_0=buffer.accessor(gltf_uv(uv_tex[:, 0], uv_tex[:, 1], size), "VEC2"),
    )


def gltf_document(scene: SceneLike, maps: Maps, *, name: str = "surface") -> pygltflib.GLTF2:
    """The glTF 2.0 document of `scene`'s plane with `maps` (baked from that scene's surface) as
    its material: a quad (two triangles: POSITION, NORMAL, TANGENT, TEXCOORD_0) and a
    metallic-roughness material with an sRGB ``baseColorTexture`` (each texel's material
    diffuse), a ``normalTexture`` (tangent space, OpenGL convention), a ``metallicRoughnessTexture``
    (roughness from each material's shininess, :func:`groovers._pbr.roughness_of`) that is also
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
    s = _scene(scene)
    if not isinstance(maps, Maps):
        raise TypeError(f"maps: expected groovers.Maps, got {type(maps).__name__}")
    roughness = _pbr.material_roughness(maps, s.surface.materials)
    document = pygltflib.GLTF2(
        asset=pygltflib.Asset(generator=f"groovers {_version()} (pygltflib {pygltflib.__version__})"),
        scene=0,
        scenes=[pygltflib.Scene(nodes=[0])],
        nodes=[pygltflib.Node(mesh=0, name=name)],
        samplers=[pygltflib.Sampler(magFilter=_LINEAR, minFilter=_LINEAR_MIPMAP_LINEAR,
                                    wrapS=_CLAMP_TO_EDGE, wrapT=_CLAMP_TO_EDGE)],
    )
    buffer = _Buffer(document)
    attributes = _quad(buffer, s.mesh.size)
    indices = buffer.accessor(np.array(_TRIANGLES, np.uint16), "SCALAR")
    base = buffer.image(_pbr.base_colour_texels(maps), f"{name}_base_colour")
    normal = buffer.image(_pbr.normal_texels(maps), f"{name}_normal_gl")
    orm = buffer.image(_pbr.orm_texels(maps, roughness), f"{name}_occlusion_roughness_metallic")
    buffer.close()
    document.materials = [pygltflib.Material(
        name=name,
        pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(
            baseColorFactor=[1.0, 1.0, 1.0, 1.0], metallicFactor=0.0, roughnessFactor=1.0,
            baseColorTexture=pygltflib.TextureInfo(index=base),
            metallicRoughnessTexture=pygltflib.TextureInfo(index=orm)),
        normalTexture=pygltflib.NormalMaterialTexture(index=normal, scale=1.0),
        occlusionTexture=None if maps.ao is None else pygltflib.OcclusionTextureInfo(
            index=orm, strength=1.0),
        alphaMode="OPAQUE",
        doubleSided=False,
        extras={"groovers": _extras(s, maps, roughness)},
    )]
    document.meshes = [pygltflib.Mesh(name=name, primitives=[pygltflib.Primitive(
        attributes=attributes, indices=indices, material=0, mode=pygltflib.TRIANGLES)])]
    return document


def _version() -> str:
    from groovers import __version__

    return __version__


def _extras(scene: Scene, maps: Maps, roughness: list[float]) -> dict[str, object]:
    """What the material's ``extras.groovers`` records: sizes, conventions and the palette."""
    rows, cols = maps.shape
    return {
        "plane_size": list(scene.mesh.size),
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


def _file_bytes(document: pygltflib.GLTF2, ext: str) -> bytes:
    """The document as a .glb file, or as a self-contained .gltf (its buffer a data: URI)."""
    if ext == ".glb":
        return b"".join(document.save_to_bytes())
    inline = copy.deepcopy(document)
    blob = document.binary_blob()
    if blob is None:
        raise ValueError("document: it has no binary blob to embed")
    inline.buffers = [pygltflib.Buffer(
        byteLength=len(blob), uri=pygltflib.DATA_URI_HEADER + base64.b64encode(blob).decode("ascii"))]
    inline.destroy_binary_blob()
    return (inline.gltf_to_json() + "\n").encode("utf-8")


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
    data = _file_bytes(document, _extension(path))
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
    >>> with tempfile.TemporaryDirectory() as d:  # doctest: +SKIP
    ...     maps = groovers.export_gltf("examples/brick-wall.json", os.path.join(d, "wall.glb"), 256)
    """
    _extension(path)
    s = _scene(scene)
    maps = bake_maps(s, resolution, ao_samples=ao_samples, ao_distance=ao_distance, ao_seed=ao_seed)
    write_gltf(gltf_document(s, maps, name=name), path)
    return maps
