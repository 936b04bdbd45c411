"""Baked maps as the 8-bit texels of a glTF 2.0 metallic-roughness material (docs/gltf.md):
base colour (sRGB), tangent-space normals (OpenGL convention) and occlusion-roughness-metallic.

Each ``*_texels`` function takes :class:`~groovers.Maps` and returns an (H, W, 4) uint8 array
in the maps' own layout (row 0 the top of the image, at v = sy), which is also glTF's (its UV
origin is the image's top-left corner), so nothing is flipped here; the alpha channel is 255
(opaque, unused). :func:`roughness_of` turns a Blinn-Phong material into glTF's roughness.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Final

import numpy as np
import numpy.typing as npt

from groovers.maps import Maps
from groovers.scene import Material

__all__ = [
    "MATTE_ROUGHNESS",
    "base_colour_texels",
    "linear_to_srgb",
    "material_roughness",
    "normal_texels",
    "orm_texels",
    "roughness_of",
]

#: The roughness of a material without a specular highlight (specular colour black).
MATTE_ROUGHNESS: Final = 1.0


def linear_to_srgb(c: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Linear RGB in [0, 1] (clipped) encoded with the sRGB transfer function (IEC 61966-2-1).

    Examples
    --------
    >>> [round(float(x), 4) for x in linear_to_srgb([0.0, 0.0031308, 0.5, 1.0, 2.0])]
    [0.0, 0.0404, 0.7354, 1.0, 1.0]
    """
    x = np.clip(np.asarray(c, np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1.0 / 2.4) - 0.055)


def roughness_of(material: Material) -> float:
    """glTF's (perceptual) roughness for a Blinn-Phong material: ``(2 / (n + 2)) ** 0.25`` for
    shininess n, or 1 where the specular colour is black (no highlight at all).

    Blinn-Phong exponent n and the GGX width alpha are matched by ``n = 2 / alpha**2 - 2``
    (Walter et al. 2007), and glTF's roughness is ``sqrt(alpha)``. The specular colour's
    strength has no counterpart in the core metallic-roughness model (a dielectric's
    reflectance is fixed at 4 %), so only its absence counts.

    Examples
    --------
    >>> round(roughness_of(Material((0.5, 0.5, 0.5), (0.3, 0.3, 0.3), 64)), 4)
    0.4172
    >>> roughness_of(Material((0.5, 0.5, 0.5)))  # no specular colour
    1.0
    """
    if max(material.specular) <= 0.0:
        return MATTE_ROUGHNESS
    return float(min(1.0, (2.0 / (material.shininess + 2.0)) ** 0.25))


def _to8(a: npt.NDArray[np.float64]) -> npt.NDArray[np.uint8]:
    return np.clip(np.rint(a * 255.0), 0, 255).astype(np.uint8)


def _rgba(rgb: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
    alpha = np.full((*rgb.shape[:-1], 1), 255, np.uint8)
    return np.ascontiguousarray(np.concatenate([rgb, alpha], axis=-1))


def _palette_lookup(maps: Maps, values: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
    """`values[k]` (one row a material) at every texel of material k."""
    index = maps.material
    if index.size and (int(index.min()) < 0 or int(index.max()) >= len(values)):
        raise ValueError(
            f"maps.material: indices {int(index.min())}..{int(index.max())} outside the "
            f"{len(values)} materials of maps.materials"
        )
    return values[index]


def base_colour_texels(maps: Maps) -> npt.NDArray[np.uint8]:
    """Each texel's material diffuse colour (linear RGB, :attr:`Maps.materials`), sRGB-encoded
    to 8 bits: glTF's ``baseColorTexture``."""
    diffuse = np.asarray([d for _, d in maps.materials], np.float64).reshape(-1, 3)
    return _rgba(_palette_lookup(maps, _to8(linear_to_srgb(diffuse))))


def normal_texels(maps: Maps) -> npt.NDArray[np.uint8]:
    """The tangent-space normals, OpenGL convention (+x = +u, +y = +v, green up, which is glTF's
    ``normalTexture`` convention), as ``round((n + 1) / 2 * 255)``."""
    n = maps.normal_in("opengl").astype(np.float64)
    return _rgba(_to8((n + 1.0) * 0.5))


def orm_texels(maps: Maps, roughness: Sequence[float]) -> npt.NDArray[np.uint8]:
    """Occlusion (red: :attr:`Maps.ao`, 1 where it was not baked), roughness (green: `roughness`
    of each texel's material, in index order) and metallic (blue: 0), linear: glTF's
    ``occlusionTexture`` and ``metallicRoughnessTexture`` in one image."""
    rough = np.asarray(roughness, np.float64).reshape(-1)
    if not np.all((rough >= 0.0) & (rough <= 1.0)):
        raise ValueError(f"roughness: expected values in [0, 1], got {rough.tolist()}")
    ao = np.ones(maps.shape) if maps.ao is None else maps.ao.astype(np.float64)
    green = _palette_lookup(maps, _to8(rough)[:, None])[..., 0]
    rgb = np.stack([_to8(ao), green, np.zeros(maps.shape, np.uint8)], axis=-1)
    return _rgba(rgb)


def material_roughness(maps: Maps, materials: Mapping[str, Material]) -> list[float]:
    """:func:`roughness_of` each material of `maps` (:attr:`Maps.materials`, index order), found
    by name in `materials` (a surface's); ValueError naming one that is missing."""
    out = []
    for name, _ in maps.materials:
        if name not in materials:
            have = ", ".join(repr(k) for k in materials)
            raise ValueError(f"maps.materials: {name!r} is not a material of the scene (it has {have})")
        out.append(roughness_of(materials[name]))
    return out
