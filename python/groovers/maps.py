"""Height, normal and material maps baked from a scene's features (docs/maps.md).

For engines without groovers' shader: :func:`bake_maps` evaluates, at the centre of every texel,
what a vertical ray from above first meets (docs/semantics.md, exactly: no sampling along the ray),
and :meth:`Maps.save` writes the maps as EXR and 16-bit PNG files.
"""

from __future__ import annotations

import json
import operator
import os
from collections.abc import Sequence
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from groovers import _native
from groovers._native import BakedSurface
from groovers._render import MAX_IMAGE_SIZE, SceneLike, _baked, _scene
from groovers.frame import _atomic_write

__all__ = ["MAP_FILES", "Maps", "bake_maps"]

#: The files :meth:`Maps.save` writes, in order.
MAP_FILES: Final = ("height.exr", "height.png", "normal.png", "normal.exr", "maps.json")

_U16_MAX: Final = 65535


class Maps:
    """Height, normal and material maps of a surface, as numpy arrays.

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

    Examples
    --------
    >>> import numpy as np
    >>> from groovers import Maps
    >>> m = Maps(np.zeros((2, 3), np.float32),
    ...          np.tile(np.float32([0, 0, 1]), (2, 3, 1)), np.zeros((2, 3), np.int32), (-0.1, 0.0))
    >>> m.shape, m.height_png16()[0, 0], m.normal_png16()[0, 0].tolist()
    ((2, 3), np.uint16(65535), [32768, 32768, 65535])
    """

    __slots__ = ("_h_range", "_height", "_material", "_normal", "_seconds")

    def __init__(
        self,
        height: npt.ArrayLike,
        normal: npt.ArrayLike,
        material: npt.ArrayLike,
        h_range: tuple[float, float],
        seconds: float | None = None,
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
        self._height, self._normal, self._material = h, n, m
        self._h_range = (lo, hi)
        self._seconds = None if seconds is None else float(seconds)

    def __repr__(self) -> str:
        rows, cols = self.shape
        return f"<Maps {cols}x{rows} h_range={self._h_range!r}>"

    @property
    def height(self) -> npt.NDArray[np.float32]:
        """(H, W) float32 height of the top surface; row 0 at v = sy (the top)."""
        return self._height

    @property
    def normal(self) -> npt.NDArray[np.float32]:
        """(H, W, 3) float32 tangent-space unit normals, OpenGL convention (+y = +v, green up)."""
        return self._normal

    @property
    def material(self) -> npt.NDArray[np.int32]:
        """(H, W) int32 index of the top surface's material (the scene's order)."""
        return self._material

    @property
    def shape(self) -> tuple[int, int]:
        """(H, W): rows and texels per row."""
        rows, cols = self._height.shape
        return int(rows), int(cols)

    @property
    def h_range(self) -> tuple[float, float]:
        """(h_min, h_max): the surface's height range, mapped to 0 and 65535 in ``height.png``."""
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
        q = np.rint((self._height.astype(np.float64) - lo) / (hi - lo) * _U16_MAX)
        return np.clip(q, 0, _U16_MAX).astype(np.uint16)

    def normal_png16(self) -> npt.NDArray[np.uint16]:
        """The normals as 16-bit RGB: ``round((n + 1) / 2 * 65535)`` per component."""
        q = np.rint((self._normal.astype(np.float64) + 1.0) * 0.5 * _U16_MAX)
        return np.clip(q, 0, _U16_MAX).astype(np.uint16)

    def save(self, directory: str | os.PathLike[str]) -> dict[str, str]:
        """Write the maps into `directory` (created if missing), each file atomically.

        Files: ``height.exr`` (32-bit float h in R, G and B), ``height.png`` (16-bit gray, see
        :meth:`height_png16`), ``normal.png`` (16-bit RGB, see :meth:`normal_png16`),
        ``normal.exr`` (32-bit float normal components in R, G, B) and ``maps.json`` (the
        height range and the conventions).

        Returns
        -------
        dict
            File name -> path written, in the order of :data:`MAP_FILES`.

        Raises
        ------
        OSError
            If a file cannot be written.
        """
        folder = os.fspath(directory)
        os.makedirs(folder, exist_ok=True)
        paths = {name: os.path.join(folder, name) for name in MAP_FILES}
        _native.write_exr(paths["height.exr"], np.ascontiguousarray(self._height))
        _native.write_png16(paths["height.png"], self.height_png16())
        _native.write_png16(paths["normal.png"], self.normal_png16())
        _native.write_exr(paths["normal.exr"], np.ascontiguousarray(self._normal))
        lo, hi = self._h_range
        rows, cols = self.shape
        meta: dict[str, Any] = {
            "groovers_maps": 1,
            "width": cols,
            "height": rows,
            "rows": "row 0 is the top of the image: texel (i, j) is sampled at "
            "u = (i + 0.5) * sx / width, v = sy - (j + 0.5) * sy / height",
            "h_min": lo,
            "h_max": hi,
            "height_png": "16-bit gray; h = h_min + (h_max - h_min) * value / 65535",
            "normal_png": "16-bit RGB; n = value / 65535 * 2 - 1; tangent space, OpenGL "
            "convention (+x = +u, +y = +v: green up, +z out of the surface)",
            "height_exr": "32-bit float h in R, G and B",
            "normal_exr": "32-bit float normal x, y, z in R, G, B (same convention)",
        }
        text = json.dumps(meta, indent=2) + "\n"
        _atomic_write(paths["maps.json"], lambda f: f.write(text.encode("utf-8")))
        return paths


def _resolution(surface: BakedSurface, resolution: int | Sequence[int]) -> tuple[int, int]:
    def size(value: object, name: str) -> int:
        if isinstance(value, bool):
            raise TypeError(f"{name} must be an integer, got bool")
        try:
            n = operator.index(value)  # type: ignore[arg-type]
        except TypeError:
            raise TypeError(f"{name} must be an integer, got {type(value).__name__}") from None
        if not 1 <= n <= MAX_IMAGE_SIZE:
            raise ValueError(f"{name} must be between 1 and {MAX_IMAGE_SIZE} texels, got {n}")
        return n

    if isinstance(resolution, Sequence) and not isinstance(resolution, (str, bytes)):
        if len(resolution) != 2:
            raise ValueError(f"resolution: expected an int or (width, height), got {resolution!r}")
        return size(resolution[0], "width"), size(resolution[1], "height")
    w, h = _native.map_resolution(surface, size(resolution, "resolution"))
    return int(w), int(h)


def bake_maps(scene: SceneLike | BakedSurface, resolution: int | Sequence[int] = 1024) -> Maps:
    """Bake height, normal and material maps of a scene's surface (on the CPU).

    Each texel's centre is evaluated exactly from docs/semantics.md: the height is where a vertical
    ray from above first passes from air into solid (over an undercut, the top surface, not
    the floor beneath the overhang), the normal that surface's (flat per profile edge, revolved
    on round caps, +z on the base), the material its material.

    Parameters
    ----------
    scene : Scene, dict, str or path-like, or BakedSurface
        A scene (as for :func:`groovers.render`; its bake is cached and shared with renders) or
        a surface already baked.
    resolution : int or (int, int), default 1024
        Texels on the longer side of the surface (the other side in proportion, at least 1),
        or ``(width, height)``; at most 16384 each.

    Returns
    -------
    Maps
        ``height`` (H, W) float32, ``normal`` (H, W, 3) float32 and ``material`` (H, W) int32.
        Row 0 is the top of the image (v = sy; texel row j is sampled at
        ``v = sy - (j + 1/2) * sy / H``). The normal map is in tangent space with the
        **OpenGL convention** (+x = +u, +y = +v: green up, +z out of the surface); flip green
        for DirectX-convention engines.

    Raises
    ------
    SceneError
        If the scene is invalid.
    ValueError, TypeError
        For a resolution that is not a whole number in range.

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
    >>> maps = groovers.bake_maps(scene, 65)
    >>> maps.height.shape, maps.normal.shape, round(float(maps.height.min()), 6)
    ((65, 65), (65, 65, 3), -0.015)
    """
    surface = scene if isinstance(scene, BakedSurface) else _baked(_scene(scene))
    w, h = _resolution(surface, resolution)
    result = _native.bake_maps(surface, w, h)
    lo, hi = result["slab"]
    return Maps(result["height"], result["normal"], result["material"], (lo, hi), result["seconds"])
