"""Rendering: :func:`render` a scene to a :class:`~groovers.Frame`, :func:`info` on its bake.

Baking a surface (grid and data textures) and uploading it to the GPU are the slow steps, and
they depend only on the surface and the mesh. The bake belongs to the native surface a
:class:`~groovers.Surface` holds (made on first use, then kept), and this module keeps one
:class:`~groovers.Renderer` per backend, which uploads each native surface once (by its
identity) and reuses it. So rendering a scene again with another camera, other lights,
background or image size re-bakes nothing and re-uploads nothing: ``render`` hands the native
scene to the renderer, and nothing crosses as text. Rendering releases the GIL.
"""

from __future__ import annotations

import json
import operator
import os
import threading
import warnings
from collections.abc import Iterable, Mapping
from typing import Any, Final

from groovers import _native
from groovers._native import BakedSurface, Renderer
from groovers.errors import AdapterWarning, RenderError
from groovers.frame import AOVS, Frame
from groovers.scene import FileMesh, Scene, TriangleMesh

__all__ = ["AOVS", "BACKENDS", "MAX_IMAGE_PIXELS", "MAX_IMAGE_SIZE", "MAX_SUPERSAMPLING", "adapter",
           "info", "render"]

#: The backends :func:`render` accepts ("auto" lets wgpu choose).
BACKENDS: Final = ("auto", "vulkan", "metal", "dx12", "gl")

#: The largest width or height :func:`render` accepts, in pixels (lavapipe's texture limit).
MAX_IMAGE_SIZE: Final = 16384

#: The most pixels (width x height) :func:`render` accepts: 2**26, an 8192 x 8192 image. The
#: GPU holds 44 bytes a pixel for the AOV targets, so this keeps a frame within 3 GiB. An
#: adapter may allow fewer: its largest buffer must hold 16 bytes a pixel (the position and
#: normal AOVs), and :func:`adapter`'s ``max_image_pixels`` says how many that is.
MAX_IMAGE_PIXELS: Final = 1 << 26

#: Most samples per pixel side of antialiasing by supersampling (``render.antialias`` = n, n x n
#: rays a pixel): the core's limit.
MAX_SUPERSAMPLING: Final[int] = _native.MAX_SUPERSAMPLING

_lock = threading.Lock()
_renderers: dict[str, Renderer] = {}

SceneLike = Scene | Mapping[str, Any] | str | os.PathLike[str]


def _scene(scene: SceneLike) -> Scene:
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, Mapping):
        return Scene.from_dict(scene)
    if isinstance(scene, (str, os.PathLike)):
        return Scene.from_json(scene)
    raise TypeError(
        f"expected a Scene, a scene dict or the path of a scene file, got {type(scene).__name__}"
    )


def _size(value: object, name: str) -> int:
    if isinstance(value, bool):
        raise TypeError(f"{name} must be an integer, got bool")
    try:
        n = operator.index(value)  # type: ignore[arg-type]
    except TypeError:
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}") from None
    if not 1 <= n <= MAX_IMAGE_SIZE:
        raise ValueError(f"{name} must be between 1 and {MAX_IMAGE_SIZE} pixels, got {n}")
    return n


#: What :func:`render` renders unless asked for more.
_COLOR_ONLY: Final = ("color",)


def _aovs(aovs: str | Iterable[str]) -> tuple[str, ...]:
    if aovs is _COLOR_ONLY:
        return _COLOR_ONLY
    names = (aovs,) if isinstance(aovs, str) else tuple(aovs)
    for name in names:
        if name not in AOVS:
            raise ValueError(f"unknown AOV {name!r}; expected some of: {', '.join(AOVS)}")
    if not names:
        raise ValueError(f"aovs is empty; ask for some of: {', '.join(AOVS)}")
    return tuple(dict.fromkeys(names))  # drop repeats, keep order


def _backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; expected one of: {', '.join(BACKENDS)}")
    return backend


def _baked(scene: Scene) -> BakedSurface:
    """The bake of `scene`'s surface (on its mesh): made on first use by the native surface,
    which keeps it, so every scene sharing that surface gets this same object. Threads that
    want a bake another thread is making wait for it (without the GIL)."""
    return scene._native.surface.baked()


def _triangles(scene: Scene) -> tuple[Any, Any, Any, Any] | None:
    """A file or in-memory mesh's triangles, which the package reads (the core never opens a
    file): positions, normals, texture-space UVs, faces. None for the plane and the built-ins,
    whose triangles the core makes."""
    if not isinstance(scene.mesh, (FileMesh, TriangleMesh)):
        return None
    t = scene.mesh.triangles()
    return (t.positions, t.normals, t.uvs, t.faces)


def _view_json(d: Mapping[str, Any]) -> str:
    """The scene without its mesh and surface, as text: what the benchmarks'
    ``Renderer.time_frames`` takes beside a baked surface (``render`` passes the native scene
    instead)."""
    view = {k: v for k, v in d.items() if k not in ("mesh", "surface")}
    return json.dumps(view, allow_nan=False, ensure_ascii=False)


def _renderer(backend: str = "auto") -> Renderer:
    """The shared Renderer of `backend` (NoAdapterError is raised, and nothing kept, when
    there is no adapter). One whose device was lost is replaced by a new one.

    "auto" that lands on OpenGL (no Vulkan, Metal or DX12 adapter) says so with an
    :class:`AdapterWarning`, once per renderer.
    """
    # Without the lock first: a dict read is atomic, and this is on the path of every render.
    r = _renderers.get(backend)
    if r is not None and r.lost is None:
        return r
    with _lock:
        r = _renderers.get(backend)
        if r is not None and r.lost is None:
            return r
        r = Renderer(backend)
        _renderers[backend] = r
    if backend == "auto" and r.adapter_info().get("backend") == "Gl":
        a = r.adapter_info()
        warnings.warn(
            f"groovers: no Vulkan, Metal or DX12 adapter found; rendering with OpenGL on "
            f"{a.get('name')!r} (ask for backend='gl' to choose it and silence this)",
            AdapterWarning,
            stacklevel=3,
        )
    return r


def _forget_lost(backend: str, renderer: Renderer) -> None:
    """Drop `renderer` if its device was lost, so that the next render opens a new one."""
    if renderer.lost is None:
        return
    with _lock:
        if _renderers.get(backend) is renderer:
            del _renderers[backend]


def adapter(backend: str = "auto") -> dict[str, Any]:
    """The adapter :func:`render` uses for `backend`: ``name``, ``backend`` (Vulkan, Metal,
    Dx12 or Gl), ``driver``, ``device_type``, ``max_texture_side`` and ``max_image_pixels``
    (the most pixels one frame may have there: at most :data:`MAX_IMAGE_PIXELS`, fewer where
    the adapter's buffers are smaller).

    Raises
    ------
    NoAdapterError
        If wgpu finds no adapter for `backend`.
    """
    return dict(_renderer(_backend(backend)).adapter_info())


def _clear_caches() -> None:
    """Drop every renderer (their GPU memory goes when nothing else holds them; bakes belong
    to the surfaces and go with them)."""
    with _lock:
        _renderers.clear()


def render(
    scene: SceneLike,
    width: int | None = None,
    height: int | None = None,
    aovs: str | Iterable[str] = _COLOR_ONLY,
    backend: str = "auto",
    antialias: str | int | None = None,
) -> Frame:
    """Render a scene on the GPU.

    Parameters
    ----------
    scene : Scene, dict, or str or path-like
        A :class:`~groovers.Scene`, a scene v1 dict, or the path of a scene file.
    width, height : int, optional
        Image size in pixels, 1 to 16384 each and at most :data:`MAX_IMAGE_PIXELS` (8192 x
        8192) together, or fewer where the adapter's buffers are smaller (``max_image_pixels``
        of :func:`adapter`); default the scene's ``render`` settings.
    aovs : str or iterable of str, default ("color",)
        Which AOVs to render: some of "color", "position", "normal", "material", "depth"
        (docs/semantics.md, "Frames and AOVs"). Rendering fewer is faster.
    backend : {"auto", "vulkan", "metal", "dx12", "gl"}, default "auto"
    antialias : "none", "auto" or int, optional
        How a pixel's colour is sampled (docs/semantics.md, "Antialiasing"): ``"none"``, one
        ray through its centre; ``"auto"``, the paper's adaptive method (one ray where the
        pixel's footprint sees only bare base, stratified rays where it meets a feature, a
        shadow or the plane's outline); or a number n, the mean of n x n stratified rays over
        the pixel (1 to :data:`MAX_SUPERSAMPLING`; n x n times the work). The
        other AOVs stay point-sampled at the centre. Default the scene's
        ``render.antialias``.

    Returns
    -------
    Frame
        The AOVs asked for.

    Raises
    ------
    SceneError
        If the scene is invalid (the message names the field path), or `antialias` is (the
        message starts with ``antialias``).
    NoAdapterError
        If wgpu finds no adapter for `backend`.
    RenderError
        If the GPU fails.
    ValueError, TypeError
        For an unknown AOV or backend, or a size that is not an integer in range.

    Examples
    --------
    >>> import groovers
    >>> scene = groovers.Scene(
    ...     camera=groovers.Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0)),
    ...     surface=groovers.Surface("stone", {"stone": groovers.Material((0.6, 0.55, 0.5))}, {}),
    ... )
    >>> frame = groovers.render(scene, 64, 48, aovs=("color", "depth"))  # doctest: +SKIP
    >>> frame.color.shape, frame.depth.dtype  # doctest: +SKIP
    ((48, 64, 4), dtype('float32'))

    Arguments are checked before anything is rendered:

    >>> groovers.render(scene, aovs=("colour",))
    Traceback (most recent call last):
    ...
    ValueError: unknown AOV 'colour'; expected some of: color, position, normal, material, depth
    """
    names = _aovs(aovs)
    backend = _backend(backend)
    if antialias is not None:
        _native.check_antialias(antialias, "antialias")
    w = None if width is None else _size(width, "width")
    h = None if height is None else _size(height, "height")
    s = _scene(scene)
    w = _size(s.render.width, "width") if w is None else w
    h = _size(s.render.height, "height") if h is None else h
    if w * h > MAX_IMAGE_PIXELS:
        raise ValueError(
            f"width x height must be at most {MAX_IMAGE_PIXELS} pixels (8192 x 8192), got "
            f"{w} x {h} = {w * h}"
        )

    renderer = _renderer(backend)
    most = _max_image_pixels(backend, renderer)
    if w * h > most:
        raise ValueError(
            f"width x height must be at most {most} pixels on this adapter (its buffers hold "
            f"no more; see `groovers info --adapter`), got {w} x {h} = {w * h}"
        )
    try:
        result = renderer.render_scene(s._native, w, h, list(names), antialias, _triangles(s))
    except RenderError:
        _forget_lost(backend, renderer)
        raise
    # In the order of AOVS, as Frame keeps them.
    arrays: dict[str, Any] = {
        name: result[name] for name in AOVS if name in names and name in result
    }
    if len(arrays) != len(names):
        missing = [name for name in names if name not in result]
        raise RenderError(f"the renderer did not return the AOVs {missing} it was asked for")
    gpu_seconds = result.get("gpu_seconds")
    return Frame._rendered(arrays, gpu_seconds if isinstance(gpu_seconds, float) else None)


#: The ``max_image_pixels`` of each backend's shared renderer, read once per renderer (an
#: adapter's limits do not change; a renderer that replaces a lost one replaces its entry).
_image_limits: dict[str, tuple[Renderer, int]] = {}


def _max_image_pixels(backend: str, renderer: Renderer) -> int:
    known = _image_limits.get(backend)
    if known is None or known[0] is not renderer:
        most = int(renderer.adapter_info()["max_image_pixels"])
        known = _image_limits[backend] = (renderer, most)
    return known[1]


def info(scene: SceneLike) -> dict[str, Any]:
    """Statistics of a scene's baked surface (the bake is kept, as for :func:`render`).

    Returns
    -------
    dict
        ``grid`` [nx, ny], ``cell_size`` [w, h] (texture units), ``segments``,
        ``nonempty_cells``, ``longest_list`` and ``mean_list`` (segments per cell; the mean
        over non-empty cells), ``grid_texture`` and ``data_texture`` (each ``width``,
        ``height``, ``format``, ``bytes``), ``format_version``, ``bake_seconds``.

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
    >>> stats = groovers.info(scene)
    >>> stats["segments"], stats["longest_list"]
    (1, 1)
    """
    s = _scene(scene)
    return dict(_baked(s).info())
