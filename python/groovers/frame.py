"""A rendered frame: the AOVs (arbitrary output values) of one render, as numpy arrays.

See docs/semantics.md ("Frames and AOVs") for what each AOV holds:

==========  ==============  =========  ============================================  ===========
AOV         shape           dtype      value                                         on a miss
==========  ==============  =========  ============================================  ===========
color       (H, W, 4)       uint8      sRGB colour, alpha                            background
position    (H, W, 4)       float32    texture-space hit (u, v, h), 1.0              all 0.0
normal      (H, W, 4)       float32    world-space unit normal, 1.0                  all 0.0
material    (H, W)          int32      index of the material seen (scene order)      -1
depth       (H, W)          float32    world distance from the ray's origin          +inf
==========  ==============  =========  ============================================  ===========

Row 0 is the top of the image.
"""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Callable, Iterator, Mapping
from typing import IO, Any, Final

import numpy as np
import numpy.typing as npt

from groovers import _native
from groovers.errors import MissingAOVError

__all__ = ["AOVS", "Frame"]

#: The AOV names, in the order of docs/semantics.md ("Frames and AOVs").
AOVS: Final = ("color", "position", "normal", "material", "depth")

# name -> (dtype, channels or None for a 2-D array)
_SPECS: Final[dict[str, tuple[type[np.generic], int | None]]] = {
    "color": (np.uint8, 4),
    "position": (np.float32, 4),
    "normal": (np.float32, 4),
    "material": (np.int32, None),
    "depth": (np.float32, None),
}


def _atomic_write(path: str | os.PathLike[str], write: Callable[[IO[bytes]], object]) -> None:
    """Write a file whole or not at all.

    `write` fills a temporary file in the same folder, which then replaces `path`
    (``os.replace``, atomic on POSIX and Windows). If anything fails, the temporary file is
    removed and `path` is left as it was; a missing folder raises ``FileNotFoundError`` and
    creates nothing.
    """
    target = os.fspath(path)
    folder, name = os.path.split(os.path.abspath(target))
    if not name:
        raise IsADirectoryError(f"not a file name: {target!r}")
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        # A dot file with a random part: invisible in listings, never clashes. Mode 0o666 so
        # the umask applies as for any new file (mkstemp would make it 0o600).
        tmp = os.path.join(folder, f".{name}.{secrets.token_hex(6)}.tmp")
        try:
            fd = os.open(tmp, flags, 0o666)
        except FileExistsError:
            continue
        break
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _srgb_to_linear(c: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4).astype(np.float32)


class Frame(Mapping[str, npt.NDArray[Any]]):
    """The AOVs of one render, by name.

    A Frame is a read-only mapping from AOV name to numpy array (``frame["depth"]``), with a
    property for each AOV (``frame.depth``). Asking for an AOV that was not rendered raises
    :class:`~groovers.MissingAOVError`, which says how to ask for it.

    Parameters
    ----------
    aovs : mapping of str to numpy.ndarray
        Arrays named and shaped as in the module's table, all of the same height and width.
    gpu_seconds : float, optional
        GPU time of the render, when the renderer measured it.

    Examples
    --------
    >>> import numpy as np
    >>> from groovers import Frame
    >>> frame = Frame({"color": np.zeros((2, 3, 4), np.uint8),
    ...                "depth": np.full((2, 3), np.inf, np.float32)})
    >>> frame.width, frame.height, frame.aovs
    (3, 2, ('color', 'depth'))
    >>> frame["depth"] is frame.depth
    True
    >>> frame.normal
    Traceback (most recent call last):
    ...
    groovers.errors.MissingAOVError: AOV 'normal' was not rendered (this frame has color, depth); ask for it with groovers.render(scene, aovs=('color', 'depth', 'normal'))
    """

    __slots__ = ("_arrays", "_gpu_seconds", "_height", "_width")

    def __init__(
        self, aovs: Mapping[str, npt.ArrayLike], *, gpu_seconds: float | None = None
    ) -> None:
        arrays: dict[str, npt.NDArray[Any]] = {}
        size: tuple[int, int] | None = None
        # Keep the order of AOVS, whatever order they came in.
        unknown = [name for name in aovs if name not in _SPECS]
        if unknown:
            raise ValueError(f"unknown AOV {unknown[0]!r}; expected some of: {', '.join(AOVS)}")
        if not aovs:
            raise ValueError("a Frame needs at least one AOV")
        for name in AOVS:
            if name not in aovs:
                continue
            a = np.asarray(aovs[name])
            dtype, channels = _SPECS[name]
            want = "(H, W)" if channels is None else f"(H, W, {channels})"
            ndim = 2 if channels is None else 3
            if a.dtype != dtype or a.ndim != ndim or (channels is not None and a.shape[2] != channels):
                raise ValueError(
                    f"AOV {name!r}: expected a {want} {np.dtype(dtype).name} array, got "
                    f"{a.shape} {a.dtype.name}"
                )
            hw = (int(a.shape[0]), int(a.shape[1]))
            if size is None:
                size = hw
            elif hw != size:
                raise ValueError(
                    f"AOV {name!r} is {hw[0]}x{hw[1]} (H x W), the others {size[0]}x{size[1]}"
                )
            arrays[name] = a
        assert size is not None
        self._arrays = arrays
        self._height, self._width = size
        self._gpu_seconds = None if gpu_seconds is None else float(gpu_seconds)

    @classmethod
    def _rendered(
        cls, arrays: dict[str, npt.NDArray[Any]], gpu_seconds: float | None
    ) -> Frame:
        """A frame of the renderer's own arrays, which have the AOVs' dtypes and shapes
        already and come in the order of ``AOVS``: made without checking them again (this is
        on the path of every render)."""
        frame = cls.__new__(cls)
        frame._arrays = arrays
        first = next(iter(arrays.values()))
        frame._height, frame._width = int(first.shape[0]), int(first.shape[1])
        frame._gpu_seconds = gpu_seconds
        return frame

    # -- mapping ------------------------------------------------------------------------------

    def __getitem__(self, name: str) -> npt.NDArray[Any]:
        try:
            return self._arrays[name]
        except KeyError:
            pass
        if name not in _SPECS:
            raise MissingAOVError(
                f"unknown AOV {name!r}; expected one of: {', '.join(AOVS)}"
            ) from None
        asked = (*self._arrays, name)
        raise MissingAOVError(
            f"AOV {name!r} was not rendered (this frame has {', '.join(self._arrays)}); "
            f"ask for it with groovers.render(scene, aovs={asked!r})"
        ) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._arrays)

    def __len__(self) -> int:
        return len(self._arrays)

    def __contains__(self, name: object) -> bool:
        return name in self._arrays

    def __repr__(self) -> str:
        return f"<Frame {self._width}x{self._height} aovs={self.aovs!r}>"

    # -- properties ---------------------------------------------------------------------------

    @property
    def aovs(self) -> tuple[str, ...]:
        """Names of the AOVs this frame holds, in docs/semantics.md ("Frames and AOVs") order."""
        return tuple(self._arrays)

    @property
    def width(self) -> int:
        """Image width in pixels."""
        return self._width

    @property
    def height(self) -> int:
        """Image height in pixels."""
        return self._height

    @property
    def gpu_seconds(self) -> float | None:
        """GPU time the render took, in seconds, where the adapter can time it (else None)."""
        return self._gpu_seconds

    @property
    def color(self) -> npt.NDArray[np.uint8]:
        """(H, W, 4) uint8 sRGB colour; alpha 255 on hits, the background's elsewhere."""
        return self["color"]

    @property
    def position(self) -> npt.NDArray[np.float32]:
        """(H, W, 4) float32 texture-space hit (u, v, h) and 1.0; all 0.0 on a miss."""
        return self["position"]

    @property
    def normal(self) -> npt.NDArray[np.float32]:
        """(H, W, 4) float32 world-space unit normal and 1.0; all 0.0 on a miss."""
        return self["normal"]

    @property
    def material(self) -> npt.NDArray[np.int32]:
        """(H, W) int32 index of the material seen, in scene order; -1 on a miss."""
        return self["material"]

    @property
    def depth(self) -> npt.NDArray[np.float32]:
        """(H, W) float32 world distance along the ray to the hit; +inf on a miss."""
        return self["depth"]

    # -- output -------------------------------------------------------------------------------

    def to_png(self) -> bytes:
        """The ``color`` AOV encoded as an RGBA PNG.

        Examples
        --------
        >>> import numpy as np
        >>> from groovers import Frame
        >>> Frame({"color": np.zeros((2, 3, 4), np.uint8)}).to_png()[:8]
        b'\\x89PNG\\r\\n\\x1a\\n'
        """
        return _native.encode_png(np.ascontiguousarray(self.color))

    def save_png(self, path: str | os.PathLike[str]) -> None:
        """Write the ``color`` AOV as an RGBA PNG, atomically.

        The file is written beside `path` under a temporary name and moved into place, so
        `path` never holds half a file; on failure nothing is left behind.

        Raises
        ------
        MissingAOVError
            If ``color`` was not rendered.
        OSError
            If the file cannot be written (e.g. the folder does not exist).
        """
        data = self.to_png()
        _atomic_write(path, lambda f: f.write(data))

    def save_npy(self, path: str | os.PathLike[str], aov: str = "color") -> None:
        """Write one AOV as a ``.npy`` array (numpy.load reads it back), atomically.

        Examples
        --------
        >>> import numpy as np, os, tempfile
        >>> from groovers import Frame
        >>> frame = Frame({"depth": np.ones((2, 3), np.float32)})
        >>> with tempfile.TemporaryDirectory() as d:
        ...     frame.save_npy(os.path.join(d, "depth.npy"), "depth")
        ...     np.load(os.path.join(d, "depth.npy")).shape
        (2, 3)
        """
        array = self[aov]
        _atomic_write(path, lambda f: np.save(f, array, allow_pickle=False))

    def save_exr(self, path: str | os.PathLike[str], aov: str = "depth") -> None:
        """Write one AOV as an OpenEXR image (32-bit float), atomically.

        ``material`` is written as float (indices are exact up to 2**24); ``color`` is
        decoded from sRGB to linear, as EXR viewers expect, with alpha in [0, 1].

        Raises
        ------
        FileNotFoundError
            If the folder does not exist.
        """
        array = self[aov]
        target = os.fspath(path)
        folder = os.path.dirname(os.path.abspath(target))
        if not os.path.isdir(folder):
            raise FileNotFoundError(f"no such folder: {folder!r}")
        if aov == "color":
            c = array.astype(np.float32) / np.float32(255.0)
            data = np.concatenate([_srgb_to_linear(c[..., :3]), c[..., 3:]], axis=-1)
        else:
            data = array.astype(np.float32, copy=False)
        _native.write_exr(target, np.ascontiguousarray(data, dtype=np.float32))

    def save(self, path: str | os.PathLike[str], aov: str | None = None) -> None:
        """Write one AOV, the format chosen by the extension: ``.png``, ``.npy`` or ``.exr``.

        Parameters
        ----------
        path : str or path-like
        aov : str, optional
            Default ``color``. A PNG holds ``color`` only.

        Raises
        ------
        ValueError
            For another extension, or an AOV a PNG cannot hold.
        """
        name = "color" if aov is None else aov
        ext = os.path.splitext(os.fspath(path))[1].lower()
        if ext == ".png":
            if name != "color":
                raise ValueError(f"a PNG holds the 'color' AOV only; write {name!r} to .npy or .exr")
            self.save_png(path)
        elif ext == ".npy":
            self.save_npy(path, name)
        elif ext == ".exr":
            self.save_exr(path, name)
        else:
            raise ValueError(
                f"cannot tell the format of {os.fspath(path)!r}: use .png, .npy or .exr"
            )

    def _repr_png_(self) -> bytes | None:
        """PNG of ``color`` for Jupyter (None without ``color``, so Jupyter shows the repr)."""
        if "color" not in self._arrays:
            return None
        return self.to_png()
