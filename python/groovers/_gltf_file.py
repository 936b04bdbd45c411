"""A glTF 2.0 document of one textured mesh, assembled and serialised with pygltflib.

:mod:`groovers.gltf` decides what goes in (the quad in glTF's axes, the texels, the material's
factors); this module only lays it out as glTF: one buffer of 4-byte-aligned views, accessors,
PNG images, textures sharing one sampler, one metallic-roughness material, one mesh, one node,
one scene. It is imported on first export, so ``import groovers`` does not load pygltflib.
"""

from __future__ import annotations

import base64
import copy
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import numpy.typing as npt
import pygltflib  # type: ignore[import-untyped]  # no stubs, no py.typed

from groovers import _native

__all__ = ["PYGLTFLIB_VERSION", "Geometry", "Textures", "document", "file_bytes"]

#: The version of pygltflib that writes the documents (named in the asset's generator).
PYGLTFLIB_VERSION: Final[str] = str(pygltflib.__version__)

# glTF enumerations (glTF 2.0 specification: accessor.componentType, bufferView.target, sampler).
_FLOAT: Final = 5126
_UNSIGNED_SHORT: Final = 5123
_ARRAY_BUFFER: Final = 34962
_ELEMENT_ARRAY_BUFFER: Final = 34963
_LINEAR: Final = 9729
_LINEAR_MIPMAP_LINEAR: Final = 9987
_CLAMP_TO_EDGE: Final = 33071


@dataclass(frozen=True)
class Geometry:
    """One triangle list: (N, 3) positions and normals, (N, 4) tangents (w: handedness), (N, 2)
    UVs, all float in glTF's axes, and the uint16 indices (3 a triangle)."""

    position: npt.NDArray[np.float64]
    normal: npt.NDArray[np.float64]
    tangent: npt.NDArray[np.float64]
    uv: npt.NDArray[np.float64]
    indices: npt.NDArray[np.uint16]


@dataclass(frozen=True)
class Textures:
    """The material's textures, (H, W, 4) uint8 each: `base_colour` (sRGB), `normal` (tangent
    space, OpenGL convention), `orm` (occlusion, roughness, metallic in R, G, B), and whether the
    red channel of `orm` is an occlusion to use (`occlusion`); `extras` go on the material."""

    base_colour: npt.NDArray[np.uint8]
    normal: npt.NDArray[np.uint8]
    orm: npt.NDArray[np.uint8]
    occlusion: bool
    extras: dict[str, Any]


class _Buffer:
    """The document's one buffer, filled view by view (each 4-byte aligned)."""

    def __init__(self, gltf: pygltflib.GLTF2) -> None:
        self._gltf = gltf
        self._blob = bytearray()

    def view(self, data: bytes, target: int | None = None) -> int:
        """Append `data` as a new bufferView; its index."""
        self._blob += b"\0" * (-len(self._blob) % 4)
        self._gltf.bufferViews.append(pygltflib.BufferView(
            buffer=0, byteOffset=len(self._blob), byteLength=len(data), target=target))
        self._blob += data
        return len(self._gltf.bufferViews) - 1

    def accessor(self, array: npt.NDArray[Any], kind: str, *, bounds: bool = False) -> int:
        """Append `array` (float rows, stored as float32, or uint16 indices) as a bufferView and
        an accessor of type `kind` (``"VEC3"``, ``"SCALAR"``, ...); `bounds` adds min and max."""
        indices = array.dtype == np.uint16
        stored = np.ascontiguousarray(array, "<u2" if indices else "<f4")
        view = self.view(stored.tobytes(), _ELEMENT_ARRAY_BUFFER if indices else _ARRAY_BUFFER)
        rows = stored.reshape(len(stored), -1)
        self._gltf.accessors.append(pygltflib.Accessor(
            bufferView=view, byteOffset=0, componentType=_UNSIGNED_SHORT if indices else _FLOAT,
            count=len(stored), type=kind,
            min=[float(x) for x in rows.min(axis=0)] if bounds else None,
            max=[float(x) for x in rows.max(axis=0)] if bounds else None,
        ))
        return len(self._gltf.accessors) - 1

    def texture(self, rgba: npt.NDArray[np.uint8], name: str) -> int:
        """Append `rgba` as an embedded PNG image and a texture of it (sampler 0); the
        texture's index."""
        view = self.view(_native.encode_png(np.ascontiguousarray(rgba)))
        self._gltf.images.append(pygltflib.Image(bufferView=view, mimeType="image/png", name=name))
        self._gltf.textures.append(pygltflib.Texture(
            sampler=0, source=len(self._gltf.images) - 1, name=name))
        return len(self._gltf.textures) - 1

    def close(self) -> None:
        """Attach the blob as buffer 0 (a GLB's binary chunk)."""
        self._blob += b"\0" * (-len(self._blob) % 4)
        self._gltf.buffers = [pygltflib.Buffer(byteLength=len(self._blob))]
        self._gltf.set_binary_blob(bytes(self._blob))


def document(name: str, geometry: Geometry, textures: Textures, generator: str) -> pygltflib.GLTF2:
    """The glTF document of `geometry` with `textures` as its metallic-roughness material
    (``metallicFactor`` 0, ``roughnessFactor`` 1: the roughness is the texture's), each named
    `name`; textures clamp to the edge and filter linearly with mipmaps."""
    gltf = pygltflib.GLTF2(
        asset=pygltflib.Asset(generator=generator),
        scene=0,
        scenes=[pygltflib.Scene(nodes=[0])],
        nodes=[pygltflib.Node(mesh=0, name=name)],
        samplers=[pygltflib.Sampler(magFilter=_LINEAR, minFilter=_LINEAR_MIPMAP_LINEAR,
                                    wrapS=_CLAMP_TO_EDGE, wrapT=_CLAMP_TO_EDGE)],
    )
    buffer = _Buffer(gltf)
    attributes = pygltflib.Attributes(
        POSITION=buffer.accessor(geometry.position, "VEC3", bounds=True),
        NORMAL=buffer.accessor(geometry.normal, "VEC3"),
        TANGENT=buffer.accessor(geometry.tangent, "VEC4"),
        TEXCOORD_0=buffer.accessor(geometry.uv, "VEC2"),
    )
    indices = buffer.accessor(geometry.indices, "SCALAR")
    base = buffer.texture(textures.base_colour, f"{name}_base_colour")
    normal = buffer.texture(textures.normal, f"{name}_normal_gl")
    orm = buffer.texture(textures.orm, f"{name}_occlusion_roughness_metallic")
    buffer.close()
    gltf.materials = [pygltflib.Material(
        name=name,
        pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(
            baseColorFactor=[1.0, 1.0, 1.0, 1.0], metallicFactor=0.0, roughnessFactor=1.0,
            baseColorTexture=pygltflib.TextureInfo(index=base),
            metallicRoughnessTexture=pygltflib.TextureInfo(index=orm)),
        normalTexture=pygltflib.NormalMaterialTexture(index=normal, scale=1.0),
        occlusionTexture=pygltflib.OcclusionTextureInfo(index=orm, strength=1.0)
        if textures.occlusion else None,
        alphaMode="OPAQUE",
        doubleSided=False,
        extras=textures.extras,
    )]
    gltf.meshes = [pygltflib.Mesh(name=name, primitives=[pygltflib.Primitive(
        attributes=attributes, indices=indices, material=0, mode=pygltflib.TRIANGLES)])]
    return gltf


def file_bytes(gltf: pygltflib.GLTF2, binary: bool) -> bytes:
    """`gltf` (made by :func:`document`) as a .glb file, or as a self-contained .gltf whose
    buffer is a base64 ``data:`` URI."""
    blob = gltf.binary_blob()
    if not isinstance(blob, bytes) or len(gltf.buffers) != 1:
        raise ValueError("document: expected a glTF document with one buffer held as a binary blob")
    if binary:
        return b"".join(bytes(chunk) for chunk in gltf.save_to_bytes())
    inline = copy.deepcopy(gltf)
    inline.destroy_binary_blob()
    inline.buffers = [pygltflib.Buffer(
        byteLength=len(blob), uri=pygltflib.DATA_URI_HEADER + base64.b64encode(blob).decode("ascii"))]
    return (str(inline.gltf_to_json()) + "\n").encode("utf-8")
