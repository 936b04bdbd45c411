"""Height, normal, material, ambient-occlusion and curvature maps baked from a scene's
features (docs/maps.md).

For engines without groovers' shader: :func:`bake_maps` evaluates, at the centre of every texel,
what a vertical ray from above first meets (docs/semantics.md, exactly: no sampling along the ray),
optionally traces ambient-occlusion rays through the same exact geometry, and :meth:`Maps.save`
writes the maps as EXR and PNG files named for engines (``<name>_height.exr``,
``<name>_normal_gl.png``, ...), with their mip chains if asked.
"""

from __future__ import annotations

import colorsys
import json
import math
import operator
import os
from collections.abc import Iterable, Sequence
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from groovers import _mips, _native
from groovers._native import BakedSurface
from groovers._render import SceneLike, _baked, _scene
from groovers.frame import _atomic_write

__all__ = [
    "DEFAULT_AO_SAMPLES",
    "MAP_KINDS",
    "MAX_AO_SAMPLES",
    "MAX_MAP_SIZE",
    "NORMAL_CONVENTIONS",
    "Maps",
    "bake_maps",
    "curvature_of",
    "id_colours",
    "map_files",
]

#: The maps :meth:`Maps.save` can write, in the order it writes them.
MAP_KINDS: Final = ("height", "normal", "material", "ao", "curvature")

#: Normal-map conventions: the file suffix of each (``<name>_normal_gl.png``).
NORMAL_CONVENTIONS: Final = {"opengl": "gl", "directx": "dx"}

#: Ambient-occlusion rays a texel unless told otherwise (groovers bake-maps --ao-samples).
DEFAULT_AO_SAMPLES: Final = 16

#: The most ambient-occlusion rays a texel.
MAX_AO_SAMPLES: Final = 4096

_U16_MAX: Final = 65535

#: The most levels a mip chain has: 8192 (MAX_MAP_SIZE) halves 13 times to 1.
_MAX_MIP_LEVELS: Final = 14

#: The longer side, in texels, of each map in the preview a Maps shows in Jupyter.
_PREVIEW_SIDE: Final = 256

#: Transparent pixels between the height and the normal map in that preview.
_PREVIEW_GAP: Final = 4


def _level_files(name: str, kinds: tuple[str, ...], suffix: str, level: int) -> list[str]:
    """The files of one mip level (0: the maps themselves), map by map."""
    tail = f"_mip{level}" if level else ""
    files = []
    for kind in kinds:
        if kind == "height":
            files += [f"{name}_height{tail}.exr", f"{name}_height{tail}.png"]
        elif kind == "normal":
            files += [f"{name}_normal_{suffix}{tail}.png", f"{name}_normal_{suffix}{tail}.exr"]
        elif kind == "material":
            files += [f"{name}_material{tail}.png", f"{name}_material_id{tail}.png"]
        else:
            files.append(f"{name}_{kind}{tail}.png")
    return files


def map_files(
    name: str = "maps",
    *,
    maps: Iterable[str] = MAP_KINDS,
    normal: str = "opengl",
    levels: int = 1,
) -> list[str]:
    """The file names :meth:`Maps.save` writes, in order (the last is ``<name>_maps.json``).

    Level 0 has the plain names; level k of a mip chain (``levels`` > 1) adds ``_mip<k>``
    before the extension.

    Examples
    --------
    >>> map_files("wall", maps=("height", "normal"), normal="directx")
    ['wall_height.exr', 'wall_height.png', 'wall_normal_dx.png', 'wall_normal_dx.exr', 'wall_maps.json']
    >>> map_files("wall", maps=("ao",), levels=2)
    ['wall_ao.png', 'wall_ao_mip1.png', 'wall_maps.json']
    """
    kinds = _check_kinds(maps)
    suffix = _normal_suffix(normal)
    _check_name(name)
    files = [f for level in range(levels) for f in _level_files(name, kinds, suffix, level)]
    return [*files, f"{name}_maps.json"]


def _check_kinds(maps: Iterable[str]) -> tuple[str, ...]:
    kinds = tuple(maps)
    for kind in kinds:
        if kind not in MAP_KINDS:
            raise ValueError(f"maps: unknown map {kind!r}; expected some of {', '.join(MAP_KINDS)}")
    if not kinds:
        raise ValueError("maps: expected at least one map")
    return tuple(k for k in MAP_KINDS if k in kinds)  # the canonical order, no repeats


def _normal_suffix(normal: str) -> str:
    try:
        return NORMAL_CONVENTIONS[normal]
    except (KeyError, TypeError):
        raise ValueError(f"normal: expected 'opengl' or 'directx', got {normal!r}") from None


def _check_name(name: str) -> None:
    if not isinstance(name, str) or not name or name.startswith(".") or any(
        c in name for c in '/\\:*?"<>|\0'
    ):
        raise ValueError(
            f"name: expected a plain file-name prefix (no folder, not starting with '.'), got {name!r}"
        )


def id_colours(count: int) -> npt.NDArray[np.uint8]:
    """(count, 3) uint8 sRGB colours of the colour-ID map: hues a golden-ratio turn apart
    (HSV saturation 0.75, value 0.95), so that neighbouring indices differ strongly.

    Examples
    --------
    >>> id_colours(2).tolist()
    [[242, 61, 61], [61, 114, 242]]
    """
    golden = (math.sqrt(5.0) - 1.0) / 2.0
    rgb = [colorsys.hsv_to_rgb((k * golden) % 1.0, 0.75, 0.95) for k in range(count)]
    return np.clip(np.rint(np.asarray(rgb, np.float64).reshape(count, 3) * 255), 0, 255).astype(np.uint8)


def curvature_of(normal: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
    """The curvature (cavity) map of an OpenGL-convention normal map (docs/maps.md):
    ``0.5 + 0.25 * k`` clipped to [0, 1], with ``k`` the divergence of the normal at texel
    scale, ``(n_x[j, i+1] - n_x[j, i-1]) / 2 + (n_y[j-1, i] - n_y[j+1, i]) / 2`` (row j - 1 is
    the higher v; edges repeat the border texel). 0.5 is flat, above it convex (a ridge's
    crest, a groove's rim), below it concave (a groove's floor crease).

    Examples
    --------
    >>> n = np.zeros((1, 3, 3), np.float32); n[..., 2] = 1
    >>> n[0, 0] = (-0.6, 0, 0.8); n[0, 2] = (0.6, 0, 0.8)  # facets facing away: convex
    >>> [round(float(c), 3) for c in curvature_of(n)[0]]  # the border repeats its edge texel
    [0.575, 0.65, 0.575]
    """
    pad = np.pad(normal.astype(np.float64), ((1, 1), (1, 1), (0, 0)), mode="edge")
    du = (pad[1:-1, 2:, 0] - pad[1:-1, :-2, 0]) / 2.0
    dv = (pad[:-2, 1:-1, 1] - pad[2:, 1:-1, 1]) / 2.0
    return np.clip(0.5 + 0.25 * (du + dv), 0.0, 1.0).astype(np.float32)


def _u16(a: npt.NDArray[Any]) -> npt.NDArray[np.uint16]:
    return np.clip(np.rint(np.asarray(a, np.float64) * _U16_MAX), 0, _U16_MAX).astype(np.uint16)


class Maps:
    """Height, normal, material and (optionally) ambient-occlusion maps of a surface, as numpy
    arrays, with the curvature map derived from the normals.

    Texel (row j, column i) of a ``W x H`` map is sampled at its centre
    ``u = (i + 1/2) * sx / W``, ``v = sy - (j + 1/2) * sy / H``: row 0 is the top of the image,
    at the largest v, so the maps display the right way up.

    Parameters
    ----------
    height : numpy.ndarray
        (H, W) float32 height h of the top surface (texture units; 0 is the base, negative in
        grooves, positive on ridges).
    normal : numpy.ndarray
        (H, W, 3) float32 unit normals in tangent space, **OpenGL convention** (green up):
        +x along +u, +y along +v, +z out of the surface.
    material : numpy.ndarray
        (H, W) int32 index of the material seen from above, in the order the scene lists
        materials.
    h_range : (float, float)
        The surface's height range (h_min <= 0 <= h_max), which the 16-bit height PNG spans.
    seconds : float, optional
        How long the bake took.
    ao : numpy.ndarray, optional
        (H, W) float32 ambient occlusion in [0, 1] (1: open).
    ao_samples, ao_distance : int and float, optional
        How `ao` was sampled: rays a texel, and how far each looks (texture units).
    materials : sequence of (str, (float, float, float)), optional
        Each material's name and diffuse colour, in index order (for the palette).
    curvature : numpy.ndarray, optional
        (H, W) float32 curvature in [0, 1]; by default :func:`curvature_of` the normals.

    Examples
    --------
    >>> import numpy as np
    >>> from groovers import Maps
    >>> m = Maps(np.zeros((2, 3), np.float32),
    ...          np.tile(np.float32([0, 0, 1]), (2, 3, 1)), np.zeros((2, 3), np.int32), (-0.1, 0.0))
    >>> m.shape, m.height_png16()[0, 0], m.normal_png16()[0, 0].tolist()
    ((2, 3), np.uint16(65535), [32768, 32768, 65535])
    """

    __slots__ = (
        "_ao",
        "_ao_distance",
        "_ao_samples",
        "_curvature",
        "_h_range",
        "_height",
        "_material",
        "_materials",
        "_normal",
        "_seconds",
    )

    def __init__(
        self,
        height: npt.ArrayLike,
        normal: npt.ArrayLike,
        material: npt.ArrayLike,
        h_range: tuple[float, float],
        seconds: float | None = None,
        *,
        ao: npt.ArrayLike | None = None,
        ao_samples: int | None = None,
        ao_distance: float | None = None,
        materials: Sequence[tuple[str, tuple[float, float, float]]] | None = None,
        curvature: npt.ArrayLike | None = None,
    ) -> None:
        h = np.asarray(height)
        n = np.asarray(normal)
        m = np.asarray(material)
        if h.dtype != np.float32 or h.ndim != 2:
            raise ValueError(f"height: expected an (H, W) float32 array, got {h.shape} {h.dtype.name}")
        if n.dtype != np.float32 or n.shape != (*h.shape, 3):
            raise ValueError(
                f"normal: expected a {(*h.shape, 3)} float32 array, got {n.shape} {n.dtype.name}"
            )
        if m.dtype != np.int32 or m.shape != h.shape:
            raise ValueError(
                f"material: expected a {h.shape} int32 array, got {m.shape} {m.dtype.name}"
            )
        lo, hi = (float(v) for v in h_range)
        if not lo <= hi:
            raise ValueError(f"h_range: expected (h_min, h_max) with h_min <= h_max, got {h_range}")

        def plane(value: npt.ArrayLike | None, what: str) -> npt.NDArray[np.float32] | None:
            if value is None:
                return None
            a = np.asarray(value)
            if a.dtype != np.float32 or a.shape != h.shape:
                raise ValueError(f"{what}: expected a {h.shape} float32 array, got {a.shape} {a.dtype.name}")
            return a

        self._height, self._normal, self._material = h, n, m
        self._h_range = (lo, hi)
        self._seconds = None if seconds is None else float(seconds)
        self._ao = plane(ao, "ao")
        self._ao_samples = None if ao_samples is None else int(ao_samples)
        self._ao_distance = None if ao_distance is None else float(ao_distance)
        self._curvature = plane(curvature, "curvature")
        count = int(m.max()) + 1 if m.size else 1
        self._materials = (
            [(str(k), (float(c[0]), float(c[1]), float(c[2]))) for k, c in materials]
            if materials is not None
            else [(f"material {k}", (1.0, 1.0, 1.0)) for k in range(count)]
        )

    def __repr__(self) -> str:
        rows, cols = self.shape
        ao = "" if self._ao is None else f" ao={self._ao_samples} rays"
        return f"<Maps {cols}x{rows} h_range={self._h_range!r}{ao}>"

    @property
    def height(self) -> npt.NDArray[np.float32]:
        """(H, W) float32 height of the top surface; row 0 at v = sy (the top)."""
        return self._height

    @property
    def normal(self) -> npt.NDArray[np.float32]:
        """(H, W, 3) float32 tangent-space unit normals, OpenGL convention (+y = +v, green up)."""
        return self._normal

    def normal_in(self, convention: str) -> npt.NDArray[np.float32]:
        """The normals in `convention`: ``"opengl"`` (+y = +v, green up: Blender, glTF, Unity,
        Godot) or ``"directx"`` (+y = -v, green down: Unreal, 3ds Max)."""
        if _normal_suffix(convention) == "gl":
            return self._normal
        flip_green = np.array([1, -1, 1], np.float32)
        flipped: npt.NDArray[np.float32] = self._normal * flip_green
        return flipped

    @property
    def material(self) -> npt.NDArray[np.int32]:
        """(H, W) int32 index of the top surface's material (the scene's order)."""
        return self._material

    @property
    def materials(self) -> list[tuple[str, tuple[float, float, float]]]:
        """Each material's name and diffuse colour, in index order."""
        return list(self._materials)

    @property
    def ao(self) -> npt.NDArray[np.float32] | None:
        """(H, W) float32 ambient occlusion: the cosine-weighted fraction of the hemisphere
        above the texel's top surface that is open within :attr:`ao_distance` (1: open), or
        None when not baked."""
        return self._ao

    @property
    def ao_samples(self) -> int | None:
        """Rays a texel the ambient occlusion was estimated with (None: not baked)."""
        return self._ao_samples

    @property
    def ao_distance(self) -> float | None:
        """How far each occlusion ray looked, in texture units (None: not baked)."""
        return self._ao_distance

    @property
    def curvature(self) -> npt.NDArray[np.float32]:
        """(H, W) float32 curvature (cavity) in [0, 1]: 0.5 flat, above convex, below concave
        (:func:`curvature_of`)."""
        if self._curvature is None:
            self._curvature = curvature_of(self._normal)
        return self._curvature

    @property
    def shape(self) -> tuple[int, int]:
        """(H, W): rows and texels per row."""
        rows, cols = self._height.shape
        return int(rows), int(cols)

    @property
    def h_range(self) -> tuple[float, float]:
        """(h_min, h_max): the surface's height range, mapped to 0 and 65535 in the height PNG."""
        return self._h_range

    @property
    def seconds(self) -> float | None:
        """How long the bake took, in seconds (None when not measured)."""
        return self._seconds

    def height_png16(self) -> npt.NDArray[np.uint16]:
        """The height as 16-bit values: ``round((h - h_min) / (h_max - h_min) * 65535)``.

        Decode with ``h = h_min + (h_max - h_min) * value / 65535``. A flat surface
        (h_min = h_max = 0) gives all zeros.
        """
        lo, hi = self._h_range
        if hi <= lo:
            return np.zeros(self._height.shape, np.uint16)
        return _u16((self._height.astype(np.float64) - lo) / (hi - lo))

    def normal_png16(self, convention: str = "opengl") -> npt.NDArray[np.uint16]:
        """The normals as 16-bit RGB: ``round((n + 1) / 2 * 65535)`` per component."""
        return _u16((self.normal_in(convention).astype(np.float64) + 1.0) * 0.5)

    def material_png(self) -> npt.NDArray[np.uint8] | npt.NDArray[np.uint16]:
        """The material index map as stored: uint8 for up to 256 materials, else uint16."""
        if len(self._materials) <= 256:
            return self._material.astype(np.uint8)
        return self._material.astype(np.uint16)

    def material_id_png(self) -> npt.NDArray[np.uint8]:
        """The colour-ID map: (H, W, 3) uint8 sRGB, material k in :func:`id_colours` colour k."""
        palette = id_colours(max(len(self._materials), int(self._material.max()) + 1))
        colours: npt.NDArray[np.uint8] = palette[self._material]
        return colours

    def mips(self) -> list[Maps]:
        """The mip chain below these maps, down to 1 x 1 (docs/maps.md "Mip chain"): each
        level halves both sides (rounding down, at least 1) with an area-weighted box filter
        (:mod:`groovers._mips`) — heights, ambient occlusion and curvature averaged, normals
        averaged and renormalised, the material the one covering the largest area (a tie: the
        lower index)."""
        levels = []
        level = self
        for _ in _mips.mip_sizes(*self.shape):
            normal = _mips.renormalised(_mips.box_down(level._normal))
            level = Maps(
                _mips.box_down(level._height).astype(np.float32),
                normal,
                _mips.majority_down(level._material),
                self._h_range,
                ao=None if level._ao is None else _mips.box_down(level._ao).astype(np.float32),
                ao_samples=self._ao_samples,
                ao_distance=self._ao_distance,
                materials=self._materials,
                curvature=_mips.box_down(level.curvature).astype(np.float32),
            )
            levels.append(level)
        return levels

    def preview(self) -> npt.NDArray[np.uint8]:
        """An RGBA8 picture of the maps: the height (black at h_min, white at h_max; mid grey
        for a flat surface) beside the normals as colours (RGB = (n + 1) / 2 * 255, OpenGL
        convention), each at most 256 texels on its longer side (every k-th texel).

        Examples
        --------
        >>> import numpy as np
        >>> from groovers import Maps
        >>> m = Maps(np.zeros((600, 300), np.float32), np.tile(np.float32([0, 0, 1]), (600, 300, 1)),
        ...          np.zeros((600, 300), np.int32), (-0.1, 0.0))
        >>> m.preview().shape, m.preview()[0, 0].tolist(), m.preview()[0, -1].tolist()
        ((200, 204, 4), [255, 255, 255, 255], [128, 128, 255, 255])
        """
        rows, cols = self.shape
        step = max(1, math.ceil(max(rows, cols) / _PREVIEW_SIDE))
        pick = (slice(step // 2, None, step), slice(step // 2, None, step))
        h = self._height[pick].astype(np.float64)
        lo, hi = self._h_range
        gray = (h - lo) / (hi - lo) if hi > lo else np.full(h.shape, 0.5)
        normal = (self._normal[pick].astype(np.float64) + 1.0) * 0.5

        def to8(a: npt.NDArray[np.float64]) -> npt.NDArray[np.uint8]:
            return np.clip(np.rint(a * 255.0), 0, 255).astype(np.uint8)

        opaque = np.full((*h.shape, 1), 255, np.uint8)
        left = np.concatenate([np.repeat(to8(gray)[..., None], 3, axis=-1), opaque], axis=-1)
        right = np.concatenate([to8(normal), opaque], axis=-1)
        gap = np.zeros((h.shape[0], _PREVIEW_GAP, 4), np.uint8)
        return np.ascontiguousarray(np.concatenate([left, gap, right], axis=1))

    def _repr_png_(self) -> bytes:
        """PNG of :meth:`preview`, for Jupyter."""
        return _native.encode_png(self.preview())

    def _write_level(self, folder: str, files: list[str], kinds: tuple[str, ...], normal: str) -> None:
        """Write this level's files (`files`, in :func:`map_files` order for `kinds`)."""
        paths = iter(os.path.join(folder, f) for f in files)
        for kind in kinds:
            if kind == "height":
                _native.write_exr_y(next(paths), np.ascontiguousarray(self._height))
                _native.write_map_png(next(paths), self.height_png16(), "linear")
            elif kind == "normal":
                _native.write_map_png(next(paths), self.normal_png16(normal), "linear")
                _native.write_exr(next(paths), np.ascontiguousarray(self.normal_in(normal)))
            elif kind == "material":
                _native.write_map_png(next(paths), self.material_png(), "linear")
                _native.write_map_png(next(paths), self.material_id_png(), "srgb")
            elif kind == "ao":
                assert self._ao is not None
                _native.write_map_png(next(paths), _u16(self._ao), "linear")
            else:
                _native.write_map_png(next(paths), _u16(self.curvature), "linear")

    def save(
        self,
        directory: str | os.PathLike[str],
        name: str = "maps",
        *,
        maps: Iterable[str] | None = None,
        normal: str = "opengl",
        mips: bool = False,
    ) -> dict[str, str]:
        """Write the maps into `directory` (created if missing), each file atomically.

        Files (:func:`map_files`; docs/maps.md "Files"): ``<name>_height.exr`` (one 32-bit float
        channel "Y"), ``<name>_height.png`` (16-bit gray, see :meth:`height_png16`),
        ``<name>_normal_gl.png`` (or ``_dx``: 16-bit RGB, see :meth:`normal_png16`),
        ``<name>_normal_gl.exr`` (32-bit float x, y, z), ``<name>_material.png`` (the index,
        8-bit gray, 16-bit past 256 materials), ``<name>_material_id.png`` (8-bit sRGB colour
        ID), ``<name>_ao.png`` and ``<name>_curvature.png`` (16-bit gray) and
        ``<name>_maps.json`` (ranges, conventions, the palette, displacement settings). Data
        PNGs are tagged linear (gAMA 1.0), the colour-ID PNG sRGB.

        Parameters
        ----------
        directory : path-like
            The folder.
        name : str, default "maps"
            The prefix of every file name.
        maps : iterable of str, optional
            Which of :data:`MAP_KINDS` to write; by default all, less ``"ao"`` if it was not
            baked.
        normal : {"opengl", "directx"}, default "opengl"
            The normal map's convention (the file says which: ``_gl`` or ``_dx``).
        mips : bool, default False
            Also write every mip level below (:meth:`mips`), as ``<file>_mip<k>.<ext>``.

        Returns
        -------
        dict
            File name -> path written, in the order of :func:`map_files`.

        Raises
        ------
        ValueError
            For an unknown map, convention or a name that is not a plain prefix, or ``"ao"``
            asked for but not baked.
        OSError
            If a file cannot be written.
        """
        default = [k for k in MAP_KINDS if k != "ao" or self._ao is not None]
        kinds = _check_kinds(default if maps is None else maps)
        if "ao" in kinds and self._ao is None:
            raise ValueError("maps: 'ao' was not baked (bake_maps(..., ao_samples=N))")
        levels = [self, *(self.mips() if mips else [])]
        names = map_files(name, maps=kinds, normal=normal, levels=len(levels))
        folder = os.fspath(directory)
        os.makedirs(folder, exist_ok=True)
        suffix = _normal_suffix(normal)
        for k, level in enumerate(levels):
            level._write_level(folder, _level_files(name, kinds, suffix, k), kinds, normal)
        text = json.dumps(self._metadata(name, kinds, normal, names, len(levels)), indent=2) + "\n"
        _atomic_write(os.path.join(folder, names[-1]), lambda f: f.write(text.encode("utf-8")))
        return {f: os.path.join(folder, f) for f in names}

    def _metadata(
        self, name: str, kinds: tuple[str, ...], normal: str, files: list[str], levels: int
    ) -> dict[str, Any]:
        """What ``<name>_maps.json`` says (docs/maps.md "maps.json")."""
        lo, hi = self._h_range
        rows, cols = self.shape
        suffix = _normal_suffix(normal)
        span = hi - lo
        mid = -lo / span if span > 0 else 0.0
        colours = id_colours(len(self._materials))
        meta: dict[str, Any] = {
            "groovers_maps": 2,
            "name": name,
            "width": cols,
            "height": rows,
            "rows": "row 0 is the top of the image: texel (i, j) is sampled at "
            "u = (i + 0.5) * sx / width, v = sy - (j + 0.5) * sy / height",
            "h_min": lo,
            "h_max": hi,
            "files": files[:-1],
            "mip_levels": levels,
            "maps": {},
        }
        if "height" in kinds:
            meta["maps"]["height"] = {
                "exr": f"{name}_height.exr: one 32-bit float channel Y, h in texture units",
                "png": f"{name}_height.png: 16-bit gray, linear; h = h_min + (h_max - h_min) * value / 65535",
            }
            meta["displacement"] = {
                "units": "texture units: multiply the scales by the mesh's size per texture unit",
                "blender": {
                    "node": "Displacement (image Non-Color)",
                    "png": {"image": f"{name}_height.png", "midlevel": mid, "scale": span},
                    "exr": {"image": f"{name}_height.exr", "midlevel": 0.0, "scale": 1.0},
                },
                "unreal": {
                    "setting": "material Displacement: Magnitude and Center",
                    "png": {"image": f"{name}_height.png", "center": mid, "magnitude": span},
                },
            }
        if "normal" in kinds:
            meta["maps"]["normal"] = {
                "convention": normal,
                "png": f"{name}_normal_{suffix}.png: 16-bit RGB, linear; n = value / 65535 * 2 - 1",
                "exr": f"{name}_normal_{suffix}.exr: 32-bit float x, y, z",
                "tangent_space": "+x = +u, +z out of the surface, "
                + ("+y = +v (green up)" if suffix == "gl" else "+y = -v (green down)"),
            }
        if "material" in kinds:
            meta["maps"]["material"] = {
                "index_png": f"{name}_material.png: {'8' if len(self._materials) <= 256 else '16'}"
                "-bit gray, linear: the material index",
                "id_png": f"{name}_material_id.png: 8-bit RGB, sRGB: the palette's id_colour",
            }
        meta["palette"] = [
            {"index": k, "name": n, "id_colour": colours[k].tolist(), "diffuse": list(d)}
            for k, (n, d) in enumerate(self._materials)
        ]
        if "ao" in kinds:
            meta["maps"]["ao"] = {
                "png": f"{name}_ao.png: 16-bit gray, linear; 1 = open",
                "samples": self._ao_samples,
                "max_distance": self._ao_distance,
                "method": "cosine-weighted hemisphere rays about the normal, traced exactly "
                "through the surface's features (stratified, seeded, deterministic)",
            }
        if "curvature" in kinds:
            meta["maps"]["curvature"] = {
                "png": f"{name}_curvature.png: 16-bit gray, linear; 0.5 flat, > 0.5 convex",
                "formula": "0.5 + 0.25 * (divergence of the OpenGL normal at texel scale), "
                "clipped to [0, 1]",
            }
        if levels > 1:
            meta["mips"] = (
                "level k halves level k - 1 (rounding down, at least 1) with an area-weighted "
                "box filter; normals renormalised; material: the largest area, ties to the "
                "lower index; files <name>_<map>_mip<k>.<ext>"
            )
        return meta


#: The largest width or height of a map: 8192 texels, so that a bake's arrays (32 bytes a
#: texel with the normal map's copy) stay within 2 GiB.
MAX_MAP_SIZE: Final = 8192


def _integer(value: object, name: str) -> int:
    """`value` as an int (a bool is not one), or a TypeError naming `name`."""
    if isinstance(value, bool):
        raise TypeError(f"{name} must be an integer, got bool")
    try:
        return operator.index(value)  # type: ignore[arg-type]
    except TypeError:
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}") from None


def _map_size(value: object, name: str) -> int:
    n = _integer(value, name)
    if not 1 <= n <= MAX_MAP_SIZE:
        raise ValueError(f"{name} must be between 1 and {MAX_MAP_SIZE} texels, got {n}")
    return n


def _check_resolution(resolution: object) -> tuple[int, ...]:
    """The resolution's numbers, checked (before anything is baked)."""
    if isinstance(resolution, Sequence) and not isinstance(resolution, (str, bytes)):
        if len(resolution) != 2:
            raise ValueError(f"resolution: expected an int or (width, height), got {resolution!r}")
        return _map_size(resolution[0], "width"), _map_size(resolution[1], "height")
    return (_map_size(resolution, "resolution"),)


def _resolution(surface: BakedSurface, resolution: int | Sequence[int]) -> tuple[int, int]:
    sizes = _check_resolution(resolution)
    if len(sizes) == 2:
        return sizes[0], sizes[1]
    w, h = _native.map_resolution(surface, sizes[0])
    return int(w), int(h)


def _ao_samples(value: object) -> int:
    n = _integer(value, "ao_samples")
    if not 0 <= n <= MAX_AO_SAMPLES:
        raise ValueError(f"ao_samples must be between 0 and {MAX_AO_SAMPLES}, got {n}")
    return n


def bake_maps(
    scene: SceneLike | BakedSurface,
    resolution: int | Sequence[int] = 1024,
    *,
    ao_samples: int = 0,
    ao_distance: float | None = None,
    ao_seed: int = 0,
) -> Maps:
    """Bake height, normal and material maps of a scene's surface, and optionally its ambient
    occlusion (on the CPU).

    Each texel's centre is evaluated exactly from docs/semantics.md: the height is where a vertical
    ray from above first passes from air into solid (over an undercut, the top surface, not
    the floor beneath the overhang), the normal that surface's (flat per profile edge, revolved
    on round caps, +z on the base), the material its material. The ambient occlusion casts
    `ao_samples` cosine-weighted rays a texel about that normal, each traced exactly through
    the same features (docs/maps.md "Ambient occlusion").

    Parameters
    ----------
    scene : Scene, dict, str or path-like, or BakedSurface
        A scene (as for :func:`groovers.render`; its bake is cached and shared with renders) or
        a surface already baked.
    resolution : int or (int, int), default 1024
        Texels on the longer side of the surface (the other side in proportion, at least 1),
        or ``(width, height)``; at most :data:`MAX_MAP_SIZE` (8192) each.
    ao_samples : int, default 0
        Occlusion rays a texel, 0 to :data:`MAX_AO_SAMPLES`; 0 bakes no ambient occlusion.
    ao_distance : float, optional
        How far an occlusion ray looks, in texture units; by default 8 x the surface's height
        range (h_max - h_min).
    ao_seed : int, default 0
        Seed of the per-texel sampling pattern (the same seed gives the same map).

    Returns
    -------
    Maps
        ``height`` (H, W) float32, ``normal`` (H, W, 3) float32, ``material`` (H, W) int32,
        ``ao`` (H, W) float32 or None, and ``curvature`` derived from the normals.
        Row 0 is the top of the image (v = sy; texel row j is sampled at
        ``v = sy - (j + 1/2) * sy / H``). The normal map is in tangent space with the
        **OpenGL convention** (+x = +u, +y = +v: green up, +z out of the surface);
        :meth:`Maps.normal_in` gives the DirectX one.

    Raises
    ------
    SceneError
        If the scene is invalid.
    ValueError, TypeError
        For a resolution or sample count that is not a whole number in range, or an
        ao_distance that is not positive.

    Examples
    --------
    >>> import groovers
    >>> scene = groovers.Scene(
    ...     camera=groovers.Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0)),
    ...     surface=groovers.Surface(
    ...         "stone", {"stone": groovers.Material((0.6, 0.55, 0.5))},
    ...         {"v": groovers.Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
    ...         [groovers.Path([(0.1, 0.5), (0.9, 0.5)], "v")]),
    ... )
    >>> maps = groovers.bake_maps(scene, 65, ao_samples=8)
    >>> maps.height.shape, maps.normal.shape, round(float(maps.height.min()), 6)
    ((65, 65), (65, 65, 3), -0.015)
    >>> float(maps.ao.min()) < 1.0 == float(maps.ao.max())
    True
    """
    return _bake_maps(scene, resolution, ao_samples=ao_samples, ao_distance=ao_distance,
                      ao_seed=ao_seed)


def _bake_maps(
    scene: SceneLike | BakedSurface,
    resolution: int | Sequence[int],
    *,
    ao_samples: int,
    ao_distance: float | None,
    ao_seed: int = 0,
    ao_progress: _native.WorkCounter | None = None,
) -> Maps:
    """:func:`bake_maps`, with the occlusion's finished rows counted in `ao_progress` while it
    runs (the command line's progress bar reads it from its own thread)."""
    _check_resolution(resolution)
    samples = _ao_samples(ao_samples)
    distance = None
    if ao_distance is not None:
        distance = float(ao_distance)
        if not (math.isfinite(distance) and distance > 0):
            raise ValueError(f"ao_distance must be a positive finite number, got {ao_distance!r}")
    surface = scene if isinstance(scene, BakedSurface) else _baked(_scene(scene))
    w, h = _resolution(surface, resolution)
    result = _native.bake_maps(surface, w, h, samples, distance, int(ao_seed), ao_progress)
    lo, hi = result["slab"]
    seconds = result["seconds"] + result.get("ao_seconds", 0.0)
    return Maps(
        result["height"], result["normal"], result["material"], (lo, hi), seconds,
        ao=result.get("ao"), ao_samples=samples if samples else None,
        ao_distance=result.get("ao_distance"), materials=result["materials"],
    )
