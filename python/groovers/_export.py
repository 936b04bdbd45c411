"""Exporting the technique itself: :func:`export` writes a scene's baked textures, the shader as
one WGSL module and a manifest into a folder that an engine loads without groovers
(docs/export.md; ``examples/wgpu-viewer`` is such a loader)."""

from __future__ import annotations

import dataclasses
import os

from groovers import _native
from groovers._render import SceneLike, _scene

__all__ = ["Export", "export"]


@dataclasses.dataclass(frozen=True)
class Export:
    """What :func:`export` wrote.

    Attributes
    ----------
    directory : str
        The export folder.
    files : dict[str, int]
        Each file's name in the folder and its size in bytes, in the order written:
        ``grid.bin``, ``data.bin``, ``groovers.wgsl``, ``manifest.json``.
    seconds : float
        Wall-clock seconds of the export: the bake (where the scene's surface was not baked
        yet) and the writing.
    """

    directory: str
    files: dict[str, int]
    seconds: float

    def paths(self) -> list[str]:
        """The path of every file written."""
        return [os.path.join(self.directory, name) for name in self.files]


def export(scene: SceneLike, directory: str | os.PathLike[str], *, force: bool = False) -> Export:
    """Write `scene`'s surface for engines that do not use groovers into the folder `directory`.

    The folder gets ``grid.bin`` and ``data.bin`` (the grid and data textures' texels exactly as
    uploaded, little-endian), ``groovers.wgsl`` (the one-pass renderer as one self-contained
    module, with a header saying what to bind and set) and ``manifest.json`` (versions, each
    file's size and SHA-256, extents, the binding interface with byte offsets, the draw call and
    the scene's view). See docs/export.md.

    The folder is written atomically: built beside it and renamed into place, so it is never
    seen half-written. The target is checked before the bake.

    Parameters
    ----------
    scene : Scene, dict or path
        The scene (a plane mesh).
    directory : str or PathLike
        The folder to create; an existing one must be empty unless `force`.
    force : bool, optional
        Replace an existing folder and everything in it (default False).

    Returns
    -------
    Export
        The folder, the files written with their sizes, and the seconds it took.

    Raises
    ------
    FileExistsError
        `directory` is a folder with something in it and `force` is False.
    NotADirectoryError
        `directory` is a file.
    FileNotFoundError
        The folder `directory` would be made in does not exist.
    SceneError
        The scene is invalid (the message names the field).

    Examples
    --------
    >>> import groovers, os, tempfile
    >>> scene = groovers.Scene(
    ...     camera=groovers.Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0)),
    ...     surface=groovers.Surface(
    ...         "stone", {"stone": groovers.Material((0.6, 0.55, 0.5))},
    ...         {"v": groovers.Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
    ...         [groovers.Path([(0.1, 0.5), (0.9, 0.5)], "v")]),
    ... )
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     out = groovers.export(scene, os.path.join(tmp, "export"))
    ...     list(out.files)
    ['grid.bin', 'data.bin', 'groovers.wgsl', 'manifest.json']
    """
    s = _scene(scene)
    path = os.fspath(directory)
    done = _native.export(s._native, path, force)
    return Export(directory=path, files=dict(done["files"]), seconds=done["seconds"])
