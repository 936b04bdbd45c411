"""Scene builders: scene file version 1 (docs/scene-format.md) as small immutable values.

A :class:`Scene` is a camera, lights and a :class:`Surface` (materials, profiles and the paths
swept with them) on a mesh. Build one in Python, or load one with :meth:`Scene.from_json` /
:meth:`Scene.from_dict`; :meth:`Scene.to_dict` and :meth:`Scene.to_json` give scene v1 back.

The parts (:class:`Material`, :class:`Profile`, :class:`Path`, :class:`Camera` and the lights)
each hold a native part (``groovers._native.Material``, ...) with the typed values they were
made with; their constructors check the kinds of their arguments only. The core reads those
native parts directly when a Scene is made of them, and each writes its own scene v1 form
(``to_dict``). Every class here is a frozen dataclass (``dataclasses.replace`` makes a changed
copy); the parts' fields are read from their native parts, and :class:`Scene` and
:class:`Surface` hold the native scene and surfaces they were validated as.

Every scene is validated once, by the native core, when it is made, so an invalid one raises
:class:`~groovers.SceneError` whose message starts with the path of the offending field
(``surface.paths[3].points[0]: expected a finite number, got NaN``). A :class:`Scene` holds the
native scene (``groovers._native.Scene``) and a :class:`Surface` the native surface it was
validated as (with its mesh), which owns the surface's bake: a scene made again with another
camera checks only its view, and re-bakes nothing.

Defaults are the core's (``groovers._native.defaults()``), not restated here.

The dictionary form is *canonical*: keys in the order of docs/scene-format.md, every default written
out, materials and profiles in the order they were given (which fixes the material indices of
the ``material`` AOV). A scene loaded from a dict or file holds the canonical values the core
returns (defaults filled in, direction vectors such as ``to_light`` normalised), so
``Scene.from_dict(d).to_dict()`` is the canonical form of ``d``, and a canonical dict round-trips
unchanged.

Examples
--------
>>> from groovers import Camera, DirectionalLight, Material, Path, Profile, Scene, Surface
>>> scene = Scene(
...     camera=Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0.0)),
...     surface=Surface(
...         base_material="stone",
...         materials={"stone": Material((0.6, 0.55, 0.5)), "groove": Material((0.2, 0.18, 0.16))},
...         profiles={"v": Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
...         paths=[Path([(0.1, 0.2), (0.9, 0.8)], profile="v", material="groove")],
...     ),
...     lights=[DirectionalLight(to_light=(0, 0, 1))],
... )
>>> scene.to_dict()["surface"]["paths"]
[{'points': [[0.1, 0.2], [0.9, 0.8]], 'profile': 'v', 'material': 'groove', 'closed': False, 'cap': 'round'}]
>>> Scene.from_json(scene.to_json()) == scene
True
"""

from __future__ import annotations

import dataclasses
import json
import math
import numbers
import operator
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from types import MappingProxyType
import sys
from typing import TYPE_CHECKING, Any, Final, Literal, TypeAlias, TypeVar, cast

from groovers import _mesh_file, _native
from groovers.errors import SceneError

if TYPE_CHECKING:
    from groovers._native import Camera as _NativeCamera
    from groovers._native import DirectionalLight as _NativeDirectionalLight
    from groovers._native import Material as _NativeMaterial
    from groovers._native import Path as _NativePath
    from groovers._native import PointLight as _NativePointLight
    from groovers._native import Profile as _NativeProfile
    from groovers._native import Scene as _NativeScene
    from groovers._native import Surface as _NativeSurface

__all__ = [
    "SCENE_VERSION",
    "Camera",
    "DirectionalLight",
    "Light",
    "Material",
    "Box",
    "Cylinder",
    "FileMesh",
    "Mesh",
    "Path",
    "Plane",
    "PointLight",
    "Profile",
    "RenderSettings",
    "Scene",
    "Sphere",
    "Surface",
    "TriangleMesh",
]

#: The scene file version this package reads and writes (the ``groovers_scene`` key).
SCENE_VERSION = 1

#: The longer side, in pixels, of the preview render a Scene shows in Jupyter.
PREVIEW_SIZE = 320

Vec2: TypeAlias = tuple[float, float]
Vec3: TypeAlias = tuple[float, float, float]
Vec4: TypeAlias = tuple[float, float, float, float]
Projection: TypeAlias = Literal["perspective", "orthographic"]
Cap: TypeAlias = Literal["round", "butt"]
Grid: TypeAlias = Literal["auto"] | tuple[int, int]

_NativeT = TypeVar("_NativeT")

#: The defaults of scene v1, by object and field, as the core applies them.
_DEFAULTS: dict[str, dict[str, Any]] = _native.defaults()
_D_CAMERA, _D_LIGHT, _D_MATERIAL = _DEFAULTS["camera"], _DEFAULTS["light"], _DEFAULTS["material"]
_D_PATH, _D_RENDER = _DEFAULTS["path"], _DEFAULTS["render"]
_DEFAULT_FOV_Y_DEG: float = _D_CAMERA["fov_y_deg"]


# -------------------------------------------------------------------------------------------
# Argument coercion. Builders turn what they are given into tuples of floats (so that scenes
# are immutable, hashable and compare by value) and reject the wrong *kinds* of value at once.
# Value checks (finite, positive, non-zero, names that exist...) are the core's: they run when a
# Scene is made and their messages name the field path.
# -------------------------------------------------------------------------------------------


def _number(value: object, what: str) -> float:
    # The common kinds first, without the ABC checks (a camera per frame is made of these).
    kind = type(value)
    if kind is float:
        return cast(float, value)
    if kind is int:
        return float(cast(int, value))
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{what}: expected a number, got {type(value).__name__}")
    return float(value)


def _integer(value: object, what: str) -> int:
    if isinstance(value, bool):
        raise TypeError(f"{what}: expected an integer, got bool")
    try:
        return operator.index(value)  # type: ignore[arg-type]
    except TypeError:
        raise TypeError(f"{what}: expected an integer, got {type(value).__name__}") from None


def _boolean(value: object, what: str) -> bool:
    # numpy.bool_ is not a bool subclass; accept it, but not 0/1 or strings.
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return bool(value)
    raise TypeError(f"{what}: expected a bool, got {type(value).__name__}")


def _string(value: object, what: str) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{what}: expected a string, got {type(value).__name__}")
    return value


def _vector(value: object, n: int, what: str) -> tuple[float, ...]:
    # A tuple of n floats is kept as it is (what a scene's own vectors are, on the path of
    # every camera-only re-render).
    if type(value) is tuple and len(value) == n and all(type(x) is float for x in value):
        return cast(tuple[float, ...], value)
    if type(value) is tuple or type(value) is list:
        # Plain floats and ints, as a camera made per frame is written, without _number.
        if len(value) == n and all(type(x) is float or type(x) is int for x in value):
            return tuple(float(x) for x in value)
        items = tuple(cast(Sequence[object], value))
    elif isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise TypeError(f"{what}: expected {n} numbers, got {type(value).__name__}")
    else:
        items = tuple(value)
    if len(items) != n:
        raise ValueError(f"{what}: expected {n} numbers, got {len(items)}")
    return tuple(_number(x, what) for x in items)


def _vec2(value: object, what: str) -> Vec2:
    return cast(Vec2, _vector(value, 2, what))


def _vec3(value: object, what: str) -> Vec3:
    return cast(Vec3, _vector(value, 3, what))


def _vec4(value: object, what: str) -> Vec4:
    return cast(Vec4, _vector(value, 4, what))


def _points(value: object, what: str) -> tuple[Vec2, ...]:
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise TypeError(f"{what}: expected a sequence of (x, y) points, got {type(value).__name__}")
    return tuple(_vec2(p, f"{what}[{i}]") for i, p in enumerate(value))


def _native_points(make: Callable[[Any], _NativeT], points: object, what: str) -> _NativeT:
    """`make(points)`, the native part of `points` as given where the core takes them as
    they are (plain lists or tuples of floats and ints: it refuses anything else with a
    TypeError, unread), else of the points :func:`_points` makes of them, or its error."""
    try:
        return make(points)
    except TypeError:
        return make(_points(points, what))


def _list(v: Sequence[float]) -> list[float]:
    return list(v)


# -------------------------------------------------------------------------------------------
# Parts: each holds its native part (groovers._native.Material, ...), the typed values it was
# made with; the native part writes the scene v1 form and compares and hashes by value.
# -------------------------------------------------------------------------------------------

_PartT = TypeVar("_PartT", bound="_Part")


class _Part:
    """An immutable scene part wrapping its native part (``_native``), compared by value.

    Each part is a frozen dataclass whose fields live in the native part: they are read from
    it, so ``dataclasses.replace``, ``fields`` and ``asdict`` work as on any dataclass.
    """

    __slots__ = ("_native",)
    _native: Any

    if not TYPE_CHECKING:  # hidden from mypy, which would let any name through it

        def __getattr__(self, name: str) -> Any:
            # Reached only for what is not found otherwise: the fields, read from the part.
            if name in type(self).__dataclass_fields__:
                return getattr(object.__getattribute__(self, "_native"), name)
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    @classmethod
    def _wrap(cls: type[_PartT], native: Any) -> _PartT:
        """The part of a native part (valid already: nothing is checked again)."""
        part = object.__new__(cls)
        object.__setattr__(part, "_native", native)
        return part

    def __setattr__(self, name: str, value: object) -> None:
        raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        return self is other or bool(self._native == other._native)

    def __hash__(self) -> int:
        return hash(self._native)

    def __reduce__(self) -> tuple[Any, ...]:
        # Copies and pickles are made again from the fields, through the constructor.
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(cast(Any, self))}
        return (_remake, (type(self), fields))


def _remake(cls: type[_PartT], fields: dict[str, Any]) -> _PartT:
    return cls(**fields)


# -------------------------------------------------------------------------------------------
# Surface content
# -------------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, init=False, eq=False)
class Material(_Part):
    """A Blinn-Phong material, in linear RGB.

    Parameters
    ----------
    diffuse : (r, g, b)
        Diffuse reflectance.
    specular : (r, g, b), default (0, 0, 0)
        Specular reflectance.
    shininess : float, default 1.0
        Blinn-Phong exponent, ``>= 0`` (``0 ** 0 == 1``).

    Examples
    --------
    >>> Material((0.6, 0.55, 0.5), specular=(0.1, 0.1, 0.1), shininess=16).to_dict()
    {'diffuse': [0.6, 0.55, 0.5], 'specular': [0.1, 0.1, 0.1], 'shininess': 16.0}
    """

    __slots__ = ()
    diffuse: Vec3
    specular: Vec3
    shininess: float
    if TYPE_CHECKING:
        _native: _NativeMaterial

    def __init__(
        self,
        diffuse: Sequence[float],
        specular: Sequence[float] = _D_MATERIAL["specular"],
        shininess: float = _D_MATERIAL["shininess"],
    ) -> None:
        object.__setattr__(self, "_native", _native.Material(
            _vec3(diffuse, "Material.diffuse"),
            _vec3(specular, "Material.specular"),
            _number(shininess, "Material.shininess"),
        ))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this material."""
        return self._native.to_dict()


@dataclasses.dataclass(frozen=True, init=False, eq=False)
class Profile(_Part):
    """A feature's cross-section: a polyline of (x, y) points (docs/semantics.md).

    ``x`` is the lateral offset from the path's centreline, positive to the left of the
    direction of travel; ``y`` is the height (negative inside a groove). The first and last
    points lie on ``y = 0`` with ``x_first < x_last``, and the polyline must not cross itself.

    Parameters
    ----------
    points : sequence of (x, y)
        The profile polyline, in texture units.
    facet_materials : sequence of (str or None), optional
        One material name per profile edge (``len(points) - 1`` entries); ``None`` for an edge
        means the path's own material. Omitted: every edge has the path's material.

    Examples
    --------
    A V-groove 4 units wide and 1.5 deep whose left wall is "rust":

    >>> v = Profile([(-0.02, 0), (0, -0.015), (0.02, 0)], facet_materials=["rust", None])
    >>> v.to_dict()
    {'points': [[-0.02, 0.0], [0.0, -0.015], [0.02, 0.0]], 'facet_materials': ['rust', None]}
    """

    __slots__ = ()
    points: tuple[Vec2, ...]
    facet_materials: tuple[str | None, ...] | None
    if TYPE_CHECKING:
        _native: _NativeProfile

    def __init__(
        self,
        points: Iterable[Sequence[float]],
        facet_materials: Iterable[str | None] | None = None,
    ) -> None:
        facets: tuple[str | None, ...] | None = None
        if facet_materials is not None:
            if isinstance(facet_materials, str):
                raise TypeError("Profile.facet_materials: expected a sequence of names, got str")
            facets = tuple(
                None if m is None else _string(m, f"Profile.facet_materials[{i}]")
                for i, m in enumerate(facet_materials)
            )
        object.__setattr__(self, "_native", _native_points(
            lambda xy: _native.Profile(xy, facets), points, "Profile.points"))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this profile (``facet_materials`` only when one is named)."""
        return self._native.to_dict()


def _ends_in_z(d: str) -> bool:
    return d.rstrip().endswith(("z", "Z"))


@dataclasses.dataclass(frozen=True, init=False, eq=False)
class Path(_Part):
    """A feature: a polyline or curve in texture space swept with a named profile.

    A path is given by `points` (a polyline), by `d`, SVG path data such as Inkscape writes
    (lines, cubic and quadratic Béziers, arcs; one subpath), or by `curve`, the same drawing as
    plain numbers (a start point and segments); the core flattens a curve into a polyline
    within `tolerance` (docs/semantics.md, "Curves"). :meth:`from_svg` makes a `d` path,
    :meth:`cubic` and :meth:`arc` make `curve` paths.

    Parameters
    ----------
    points : sequence of (u, v), or None
        The centreline. Consecutive duplicate points are dropped when the scene is loaded, as
        is a closed path's repeated first point; at least 2 distinct points must remain.
        None when the path is given by `d` or `curve`.
    profile : str
        Name of a profile in :attr:`Surface.profiles`.
    material : str, optional
        Name of a material in :attr:`Surface.materials`; default the surface's
        ``base_material``.
    closed : bool, default False
        Join the last point back to the first. A `d` that ends in ``Z`` closes the path too.
    cap : {"round", "butt"}, default "round"
        How free ends look: the profile revolved about the endpoint (as a rotating tool leaves
        it), or cut square.
    d : str, optional
        SVG path data (texture coordinates as they are: y is v, not flipped).
    curve : mapping, optional
        ``{"start": [u, v], "segments": [...]}``, each segment one of ``{"line": P}``,
        ``{"cubic": [C1, C2, P]}``, ``{"quadratic": [C, P]}`` or ``{"arc": {"center": C,
        "sweep_deg": S}}`` (a circular arc about C from the current point, S degrees towards
        +v, |S| ≤ 360), drawn one after the other (docs/scene-format.md, "curve"). The core
        checks it when the scene is made.
    tolerance : float, optional
        For `d` and `curve`: the largest distance allowed between the curve and its polyline;
        default a quarter of the width of the surface's narrowest profile.
    perturb : mapping, optional
        How the profile is scaled along the path (paper §4.5): ``{"width": F, "depth": F}``,
        each optional, F one of ``{"linear": [a, b]}``, ``{"sine": {"mean": m, "amplitude": a,
        "periods": k, "phase": p}}`` or ``{"poly": [c0, c1, ...]}``, a function of the path's
        arc-length parameter s from 0 to 1 (docs/scene-format.md, "perturb"). A crack is
        ``{"width": {"linear": [1, 0]}}``. The core checks it when the scene is made.
        :meth:`from_svg`, :meth:`cubic` and :meth:`arc` take it too.

    Examples
    --------
    >>> Path([(0.1, 0.2), (0.9, 0.8)], profile="v").to_dict(base_material="stone")
    {'points': [[0.1, 0.2], [0.9, 0.8]], 'profile': 'v', 'material': 'stone', 'closed': False, 'cap': 'round'}
    >>> Path(None, "v", d="M 0.1 0.5 Q 0.5 0.9 0.9 0.5", tolerance=0.001).to_dict()
    {'d': 'M 0.1 0.5 Q 0.5 0.9 0.9 0.5', 'tolerance': 0.001, 'profile': 'v', 'closed': False, 'cap': 'round'}
    """

    __slots__ = ()
    points: tuple[Vec2, ...] | None
    profile: str
    material: str | None
    closed: bool
    cap: Cap
    d: str | None
    tolerance: float | None
    #: Plain data (checked by the core); each read gives a new copy.
    perturb: dict[str, Any] | None
    curve: dict[str, Any] | None
    if TYPE_CHECKING:
        _native: _NativePath

    def __init__(
        self,
        points: Iterable[Sequence[float]] | None,
        profile: str,
        material: str | None = None,
        closed: bool = _D_PATH["closed"],
        cap: Cap = _D_PATH["cap"],
        *,
        d: str | None = None,
        tolerance: float | None = None,
        perturb: Mapping[str, Any] | None = None,
        curve: Mapping[str, Any] | None = None,
    ) -> None:
        if points is None and d is None and curve is None:
            raise TypeError("Path: expected points (a polyline), d (SVG path data) or curve "
                            "(segments), got none")
        profile = _string(profile, "Path.profile")
        material = None if material is None else _string(material, "Path.material")
        closed = _boolean(closed, "Path.closed")
        if d is not None:
            d = _string(d, "Path.d")
            closed = closed or _ends_in_z(d)
        cap_name = _string(cap, "Path.cap")
        tolerance = None if tolerance is None else _number(tolerance, "Path.tolerance")
        perturb = _plain_mapping(perturb, "Path.perturb")
        curve = _plain_mapping(curve, "Path.curve")

        def make(xy: Any) -> _NativePath:
            return _native.Path(xy, profile, material, closed, cap_name, d, tolerance, perturb,
                                curve)

        object.__setattr__(self, "_native", make(None) if points is None
                           else _native_points(make, points, "Path.points"))

    @classmethod
    def from_svg(
        cls,
        d: str,
        profile: str,
        material: str | None = None,
        *,
        cap: Cap = "round",
        tolerance: float | None = None,
        perturb: Mapping[str, Any] | None = None,
    ) -> Path:
        """A path from SVG path data (the ``d`` attribute of an SVG ``<path>``).

        Commands M, L, H, V, C, S, Q, T, A and Z, absolute and relative, in one subpath; a
        final ``Z`` closes the path. Coordinates are texture coordinates as they are (y is v;
        nothing is flipped). Errors in `d` are reported when the scene is made, as
        :class:`~groovers.SceneError` naming ``surface.paths[i].d`` and the character.

        Examples
        --------
        >>> Path.from_svg("M 0.2 0.2 C 0.4 0.6 0.6 0.6 0.8 0.2 Z", "v").closed
        True
        """
        return cls(None, profile, material, cap=cap, d=_string(d, "Path.from_svg d"),
                   tolerance=tolerance, perturb=perturb)

    @classmethod
    def cubic(
        cls,
        start: Sequence[float],
        segments: Iterable[tuple[Sequence[float], Sequence[float], Sequence[float]]],
        profile: str,
        material: str | None = None,
        *,
        cap: Cap = "round",
        tolerance: float | None = None,
        closed: bool = False,
        perturb: Mapping[str, Any] | None = None,
    ) -> Path:
        """A chain of cubic Béziers from `start`, one per ``(c1, c2, end)`` of `segments`.

        The path's `curve` holds the points as given (``{"start": start, "segments":
        [{"cubic": [c1, c2, end]}, ...]}``); `closed` joins the last `end` back to `start` with
        a straight line (none when the last `end` is `start`).

        Examples
        --------
        >>> Path.cubic((0.1, 0.5), [((0.3, 0.9), (0.7, 0.1), (0.9, 0.5))], "v").curve
        {'start': [0.1, 0.5], 'segments': [{'cubic': [[0.3, 0.9], [0.7, 0.1], [0.9, 0.5]]}]}
        """
        first = _list(_vec2(start, "Path.cubic start"))
        if isinstance(segments, (str, bytes)) or not isinstance(segments, Iterable):
            raise TypeError(
                f"Path.cubic segments: expected (c1, c2, end) triples, got {type(segments).__name__}"
            )
        drawn = []
        for i, segment in enumerate(segments):
            what = f"Path.cubic segments[{i}]"
            if isinstance(segment, (str, bytes)) or not isinstance(segment, Iterable):
                raise TypeError(f"{what}: expected (c1, c2, end), got {type(segment).__name__}")
            triple = tuple(segment)
            if len(triple) != 3:
                raise ValueError(f"{what}: expected (c1, c2, end), got {len(triple)} items")
            drawn.append({"cubic": [_list(_vec2(p, what)) for p in triple]})
        if not drawn:
            raise ValueError("Path.cubic: needs at least one (c1, c2, end) segment")
        return cls(None, profile, material, _boolean(closed, "Path.cubic closed"), cap,
                   tolerance=tolerance, perturb=perturb,
                   curve={"start": first, "segments": drawn})

    @classmethod
    def arc(
        cls,
        center: Sequence[float],
        radius: float,
        start_deg: float,
        end_deg: float,
        profile: str,
        material: str | None = None,
        *,
        cap: Cap = "round",
        tolerance: float | None = None,
        perturb: Mapping[str, Any] | None = None,
    ) -> Path:
        """A circular arc about `center` from angle `start_deg` to `end_deg`.

        Angles are in degrees from the +u axis towards +v, so the point at angle a is
        ``center + radius * (cos a, sin a)``; the arc runs from `start_deg` to `end_deg` the
        short or long way as their difference says (``end_deg < start_deg`` runs clockwise
        when v points up). A difference of exactly ±360° gives a closed full circle; more than
        that is an error. The path's `curve` is the start point and one arc about `center`,
        so the core flattens the circle itself (no endpoint parametrisation in between).

        Examples
        --------
        >>> Path.arc((0.5, 0.5), 0.25, 0, 90, "v").curve
        {'start': [0.75, 0.5], 'segments': [{'arc': {'center': [0.5, 0.5], 'sweep_deg': 90.0}}]}
        >>> Path.arc((0.5, 0.5), 0.25, 0, 360, "v").closed
        True
        """
        cx, cy = _vec2(center, "Path.arc center")
        r = _number(radius, "Path.arc radius")
        a0 = _number(start_deg, "Path.arc start_deg")
        a1 = _number(end_deg, "Path.arc end_deg")
        if not (r > 0 and math.isfinite(r)):
            raise ValueError(f"Path.arc radius: must be positive and finite, got {r!r}")
        sweep = a1 - a0
        if not math.isfinite(sweep) or abs(sweep) > 360:
            raise ValueError(
                f"Path.arc: the arc must span at most 360 degrees, got {a0!r} to {a1!r}"
            )
        rad = math.radians(a0)
        first = [cx + r * math.cos(rad), cy + r * math.sin(rad)]
        curve = {"start": first, "segments": [{"arc": {"center": [cx, cy], "sweep_deg": sweep}}]}
        return cls(None, profile, material, abs(sweep) == 360, cap, tolerance=tolerance,
                   perturb=perturb, curve=curve)

    def to_dict(self, base_material: str | None = None) -> dict[str, Any]:
        """The scene v1 form of this path: ``points``, ``d`` or ``curve`` (and ``tolerance``
        when given).

        Parameters
        ----------
        base_material : str, optional
            Written as ``material`` when the path has none of its own (the default the core
            applies); without it the key is left out.
        """
        return self._native.to_dict(base_material)


@dataclasses.dataclass(frozen=True, init=False, eq=False, repr=False)
class Surface:
    """The detail on a mesh: materials, profiles, and the paths swept with them.

    Parameters
    ----------
    base_material : str
        Material of the base surface (``h = 0``), a key of `materials`.
    materials : mapping of str to Material
        The materials, by name. Their order is the order of the indices in the ``material``
        AOV (the first is 0).
    profiles : mapping of str to Profile
        The profiles, by name.
    paths : sequence of Path, default ()
        The features; a surface without any is valid (a plain base).
    grid : "auto" or (nx, ny), default "auto"
        Size of the bake grid: "auto" picks cells about as wide as the mean feature.

    Examples
    --------
    >>> s = Surface("stone", {"stone": Material((0.5, 0.5, 0.5)), "groove": Material((0.2, 0.2, 0.2))},
    ...             {"v": Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])})
    >>> list(s.materials)
    ['stone', 'groove']
    >>> s.material_index("groove")
    1
    """

    base_material: str
    materials: Mapping[str, Material]
    profiles: Mapping[str, Profile]
    paths: tuple[Path, ...]
    grid: Grid
    if TYPE_CHECKING:  # not fields: the native surfaces by mesh, and the lazy source
        _natives: dict[Mesh, _NativeSurface]
        _lazy: _NativeSurface

    def __init__(
        self,
        base_material: str,
        materials: Mapping[str, Material],
        profiles: Mapping[str, Profile],
        paths: Iterable[Path] = (),
        grid: Literal["auto"] | Sequence[int] = _DEFAULTS["surface"]["grid"],
    ) -> None:
        # The native surfaces this surface was validated as, by core mesh (Scene._validate).
        object.__setattr__(self, "_natives", {})
        object.__setattr__(self, "base_material", _string(base_material, "Surface.base_material"))
        object.__setattr__(self, "materials", _named(materials, Material, "Surface.materials"))
        object.__setattr__(self, "profiles", _named(profiles, Profile, "Surface.profiles"))
        path_tuple = tuple(paths)
        for i, p in enumerate(path_tuple):
            if not isinstance(p, Path):
                raise TypeError(f"Surface.paths[{i}]: expected a Path, got {type(p).__name__}")
        object.__setattr__(self, "paths", path_tuple)
        if isinstance(grid, str):
            if grid != "auto":
                raise ValueError(f"Surface.grid: expected 'auto' or (nx, ny), got {grid!r}")
            object.__setattr__(self, "grid", "auto")
        else:
            g = tuple(_integer(n, "Surface.grid") for n in grid)
            if len(g) != 2:
                raise ValueError(f"Surface.grid: expected (nx, ny), got {len(g)} numbers")
            object.__setattr__(self, "grid", g)

    @classmethod
    def _from_native(cls, native: _NativeSurface, head: Mapping[str, Any], mesh: Mesh) -> Surface:
        """The surface of a natively loaded scene on `mesh`: `head` is its canonical dict
        without the paths, which are made into :class:`Path` objects only when first read."""
        surface = cls.__new__(cls)
        base = head["base_material"]
        object.__setattr__(surface, "_natives", {mesh: native})
        object.__setattr__(surface, "_lazy", native)
        object.__setattr__(surface, "base_material", base)
        object.__setattr__(surface, "materials", MappingProxyType({
            name: Material(m["diffuse"], m["specular"], m["shininess"])
            for name, m in head["materials"].items()
        }))
        object.__setattr__(surface, "profiles", MappingProxyType({
            name: Profile(p["points"], p.get("facet_materials"))
            for name, p in head["profiles"].items()
        }))
        grid = head["grid"]
        object.__setattr__(surface, "grid", grid if grid == "auto" else tuple(grid))
        return surface

    def __getattr__(self, name: str) -> Any:
        # Reached only for attributes not set: the paths of a natively loaded surface, made
        # on first read (a scene of 100,000 paths loads without making 100,000 Paths).
        lazy = self.__dict__.get("_lazy")
        if name == "paths" and lazy is not None:
            paths = tuple(Path._wrap(p) for p in lazy.path_parts())
            object.__setattr__(self, "paths", paths)
            return paths
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def _native_parts(self, mesh: dict[str, Any]) -> _NativeSurface:
        """This surface validated on `mesh` (its core dict) from its native parts: a
        TypeError where a part holds what is not plain data."""
        lazy = self.__dict__.get("_lazy")
        if lazy is not None and "paths" not in self.__dict__:
            # Loaded natively on another mesh and its paths never read: the core's own
            # canonical form, without making a Path of each.
            return _native_plain(_native.Surface, {"mesh": mesh, "surface": self.to_dict()})
        return _native.Surface.from_parts(
            mesh,
            self.base_material,
            [(name, m._native) for name, m in self.materials.items()],
            [(name, p._native) for name, p in self.profiles.items()],
            [p._native for p in self.paths],
            self.grid if self.grid == "auto" else list(self.grid),
        )

    def material_index(self, name: str) -> int:
        """Index of material `name` in the ``material`` AOV (its position in `materials`)."""
        for i, key in enumerate(self.materials):
            if key == name:
                return i
        raise KeyError(name)

    def _key(self) -> tuple[Any, ...]:
        # Order matters (material indices), so compare items in order, not as dicts.
        return (
            self.base_material,
            tuple(self.materials.items()),
            tuple(self.profiles.items()),
            self.paths,
            self.grid,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Surface):
            return NotImplemented
        if self is other:
            return True
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        return (
            f"Surface(base_material={self.base_material!r}, materials={dict(self.materials)!r}, "
            f"profiles={dict(self.profiles)!r}, paths={list(self.paths)!r}, grid={self.grid!r})"
        )

    @classmethod
    def from_svg_file(
        cls,
        path: str | os.PathLike[str],
        profile: Profile | Mapping[str, Profile],
        size: float | Sequence[float] | None = None,
        *,
        fit_stroke_width: bool = False,
        materials: Mapping[str, Material] | None = None,
        base_material: str | None = None,
        material: str | None = None,
        cap: Cap = "round",
        tolerance: float | None = None,
    ) -> Surface:
        """A surface whose features are the stroked shapes of an SVG file (e.g. Inkscape's).

        Units, the ``viewBox`` and every transform are applied; ``<path>`` (several subpaths
        each become a path), ``<line>``, ``<polyline>``, ``<polygon>``, ``<rect>``,
        ``<circle>`` and ``<ellipse>`` are read; shapes without a stroke are left out. The
        page maps onto ``[0, sx] x [0, sy]`` with the y axis flipped, so that the drawing
        appears as drawn on a ``Plane((sx, sy))`` seen with v up (:mod:`groovers.svg`).

        Parameters
        ----------
        path : str or path-like
            The SVG file.
        profile : Profile or mapping of str to Profile
            One profile for every stroke, or a table: keys ``"#id"`` (an element's or an
            enclosing group's id, e.g. an Inkscape layer's), ``".class"`` (one of its classes),
            and ``"*"`` for any other stroke. A stroke takes the entry of its own id, else of
            its classes, else of the nearest group's id or classes, else ``"*"``; a stroke that
            matches nothing is an error. Profiles are named by their keys (one profile:
            ``"svg"``).
        size : float or (sx, sy), optional
            The texture rectangle of the page: ``(sx, sy)``, or the longer side (the other in
            proportion). Default: the longer side is 1 (``groovers.svg.read_svg(path).size``
            says what the other is).
        fit_stroke_width : bool, default False
            Scale each stroke's profile (both ways, about its origin) so that the profile's
            strip is exactly as wide as the stroke as drawn: wider lines, wider grooves. The
            widths are rounded to 6 significant digits, and each width gets one profile,
            named ``"NAME@WIDTH"``. Otherwise the profiles are used as they are.
        materials : mapping of str to Material, optional
            Default ``{"stone": Material((0.6, 0.55, 0.5))}``.
        base_material : str, optional
            Default: the first of `materials`.
        material, cap, tolerance
            As for :class:`Path`, for every feature.

        Raises
        ------
        OSError
            If the file cannot be read.
        ValueError
            If it is not SVG, has no page size, or a stroke matches no entry of the table
            (the message names the element and what it could be matched by).

        Examples
        --------
        A cross of two grooves, drawn 8 px square, y down:

        >>> import os, tempfile
        >>> from groovers import Profile, Surface
        >>> svg = ('<svg xmlns="http://www.w3.org/2000/svg" width="8" height="8">'
        ...        '<g transform="translate(1 1)">'
        ...        '<path d="M 0 6 H 6 M 3 0 V 6" stroke="#000" stroke-width="0.5"/></g></svg>')
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     name = os.path.join(folder, "cross.svg")
        ...     with open(name, "w") as f:
        ...         _ = f.write(svg)
        ...     surface = Surface.from_svg_file(
        ...         name, Profile([(-0.5, 0), (0, -0.4), (0.5, 0)]), fit_stroke_width=True)
        >>> [p.d for p in surface.paths]
        ['M 0.125 0.125 L 0.875 0.125', 'M 0.5 0.875 L 0.5 0.125']
        >>> surface.profiles["svg@0.0625"].points
        ((-0.03125, 0.0), (0.0, -0.025), (0.03125, 0.0))
        """
        # Here, not at the top: svgelements takes a tenth of a second to import, and only SVG
        # users need it (groovers.svg imports nothing of groovers, so there is no cycle).
        from groovers.svg import read_svg

        return cls._from_drawing(
            read_svg(path, size), os.fspath(path), profile, fit_stroke_width=fit_stroke_width,
            materials=materials, base_material=base_material, material=material, cap=cap,
            tolerance=tolerance,
        )

    @classmethod
    def _from_drawing(
        cls,
        drawing: Any,
        name: str,
        profile: Profile | Mapping[str, Profile],
        *,
        fit_stroke_width: bool,
        materials: Mapping[str, Material] | None,
        base_material: str | None,
        material: str | None,
        cap: Cap,
        tolerance: float | None,
    ) -> Surface:
        """:meth:`from_svg_file` of a :class:`groovers.svg.Drawing` read already (file `name`)."""
        table: Mapping[str, Profile]
        if isinstance(profile, Profile):
            table = {"*": profile}
            named = {"*": "svg"}
        elif isinstance(profile, Mapping):
            table = _named(profile, Profile, "Surface.from_svg_file profile")
            named = {k: k for k in table}
        else:
            raise TypeError(
                "Surface.from_svg_file profile: expected a Profile or a mapping of '#id', "
                f"'.class' or '*' to Profile, got {type(profile).__name__}"
            )
        if materials is None:
            materials = {"stone": Material((0.6, 0.55, 0.5))}
        if base_material is None:
            base_material = next(iter(materials), "stone")
        profiles: dict[str, Profile] = {}
        paths: list[Path] = []
        for stroke in drawing.strokes:
            key = next((k for k in (*stroke.keys, "*") if k in table), None)
            if key is None:
                could = ", ".join(repr(k) for k in stroke.keys) or "nothing (no id or class)"
                raise ValueError(
                    f"{name}: {stroke.element} matches no profile of the table; it "
                    f"could be matched by {could}, or '*'"
                )
            prof, prof_name = table[key], named[key]
            if fit_stroke_width:
                prof, prof_name = _fit_profile(prof, prof_name, stroke.width, stroke.element)
            profiles.setdefault(prof_name, prof)
            paths.append(Path(None, prof_name, material, cap=cap, d=stroke.d, tolerance=tolerance))
        return cls(base_material, materials, profiles, paths)

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this surface (paths' default material written out)."""
        lazy = self.__dict__.get("_lazy")
        if lazy is not None and "paths" not in self.__dict__:
            # Loaded natively and its paths never read: the core's canonical form is this.
            return cast(dict[str, Any], lazy.to_dict()["surface"])
        return {
            "base_material": self.base_material,
            "materials": {k: m.to_dict() for k, m in self.materials.items()},
            "profiles": {k: p.to_dict() for k, p in self.profiles.items()},
            "paths": [p.to_dict(self.base_material) for p in self.paths],
            "grid": self.grid if self.grid == "auto" else list(self.grid),
        }


def _fit_profile(profile: Profile, name: str, width: float, element: str) -> tuple[Profile, str]:
    """`profile` scaled about its origin so that its strip is `width` wide (6 significant
    digits), and its name ``NAME@WIDTH``."""
    xs = [x for x, _ in profile.points]
    strip = max(xs) - min(xs) if xs else 0.0
    rounded = float(f"{width:.6g}")
    if not (strip > 0 and rounded > 0 and math.isfinite(rounded)):
        raise ValueError(
            f"{element}: cannot fit profile {name!r} (strip width {strip:g}) to a stroke "
            f"{width:g} wide"
        )
    k = rounded / strip
    scaled = Profile([(k * x, k * y) for x, y in profile.points], profile.facet_materials)
    return scaled, f"{name}@{rounded:.6g}"


def _plain_mapping(value: Mapping[str, Any] | None, what: str) -> dict[str, Any] | None:
    """A JSON-plain copy of a mapping the core checks (a path's `perturb` or `curve`), so
    that later changes to the caller's dict cannot change the path."""
    if value is None:
        return None
    if not isinstance(value, Mapping):
        raise TypeError(f"{what}: expected a mapping, got {type(value).__name__}")
    copied: dict[str, Any] = json.loads(json.dumps(value))
    return copied


def _named(value: object, kind: type, what: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise TypeError(f"{what}: expected a mapping of names to {kind.__name__}, got "
                        f"{type(value).__name__}")
    out: dict[str, Any] = {}
    for k, v in value.items():
        if not isinstance(k, str):
            raise TypeError(f"{what}: names must be strings, got {type(k).__name__}")
        if not isinstance(v, kind):
            raise TypeError(f"{what}[{k!r}]: expected a {kind.__name__}, got {type(v).__name__}")
        out[k] = v
    return MappingProxyType(out)


# -------------------------------------------------------------------------------------------
# Camera, lights, mesh, render settings
# -------------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, init=False, eq=False)
class Camera(_Part):
    """A pinhole or orthographic camera (docs/scene-format.md gives the exact ray of each pixel).

    Parameters
    ----------
    eye, target : (x, y, z)
        World-space position of the camera and the point it looks at (they must differ).
    up : (x, y, z), default (0, 0, 1)
        World-space up; must not be parallel to ``target - eye``.
    projection : {"perspective", "orthographic"}, default "perspective"
    fov_y_deg : float, default 40.0
        Vertical field of view in degrees (perspective).
    ortho_height : float, optional
        World units visible vertically (orthographic, where it is required).

    Examples
    --------
    >>> Camera(eye=(0.5, 0.5, 1), target=(0.5, 0.5, 0), up=(0, 1, 0),
    ...        projection="orthographic", ortho_height=1.2).to_dict()
    {'eye': [0.5, 0.5, 1.0], 'target': [0.5, 0.5, 0.0], 'up': [0.0, 1.0, 0.0], 'projection': 'orthographic', 'ortho_height': 1.2}
    """

    __slots__ = ()
    eye: Vec3
    target: Vec3
    up: Vec3
    projection: Projection
    fov_y_deg: float
    ortho_height: float | None
    if TYPE_CHECKING:
        _native: _NativeCamera

    def __init__(
        self,
        eye: Sequence[float],
        target: Sequence[float],
        up: Sequence[float] = _D_CAMERA["up"],
        projection: Projection = _D_CAMERA["projection"],
        fov_y_deg: float = _DEFAULT_FOV_Y_DEG,
        ortho_height: float | None = None,
    ) -> None:
        object.__setattr__(self, "_native", _native.Camera(
            _vec3(eye, "Camera.eye"),
            _vec3(target, "Camera.target"),
            _vec3(up, "Camera.up"),
            _string(projection, "Camera.projection"),
            _number(fov_y_deg, "Camera.fov_y_deg"),
            None if ortho_height is None else _number(ortho_height, "Camera.ortho_height"),
        ))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form: ``fov_y_deg`` for a perspective camera, ``ortho_height`` for an
        orthographic one (the other only when it was set to something else than its default)."""
        return self._native.to_dict()


class _Light(_Part):
    """What the two kinds of light share: how they are made and written."""

    __slots__ = ()
    _native: _NativeDirectionalLight | _NativePointLight

    def _make(self, native: Callable[[Vec3, Vec3, float], Any], place: Sequence[float],
              color: Sequence[float], intensity: float) -> None:
        kind, where = type(self).__name__, dataclasses.fields(cast(Any, self))[0].name
        object.__setattr__(self, "_native", native(
            _vec3(place, f"{kind}.{where}"),
            _vec3(color, f"{kind}.color"),
            _number(intensity, f"{kind}.intensity"),
        ))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this light."""
        return self._native.to_dict()


@dataclasses.dataclass(frozen=True, init=False, eq=False)
class DirectionalLight(_Light):
    """A light at infinity.

    Parameters
    ----------
    to_light : (x, y, z)
        World-space direction from the surface towards the light (normalised on load; must not
        be zero).
    color : (r, g, b), default (1, 1, 1)
        Linear RGB.
    intensity : float, default 1.0

    Examples
    --------
    >>> DirectionalLight((0, 0, 2)).to_dict()
    {'type': 'directional', 'to_light': [0.0, 0.0, 2.0], 'color': [1.0, 1.0, 1.0], 'intensity': 1.0}
    """

    __slots__ = ()
    to_light: Vec3
    color: Vec3
    intensity: float
    if TYPE_CHECKING:
        _native: _NativeDirectionalLight

    def __init__(
        self,
        to_light: Sequence[float],
        color: Sequence[float] = _D_LIGHT["color"],
        intensity: float = _D_LIGHT["intensity"],
    ) -> None:
        self._make(_native.DirectionalLight, to_light, color, intensity)


@dataclasses.dataclass(frozen=True, init=False, eq=False)
class PointLight(_Light):
    """A point light, falling off with 1/d².

    Parameters
    ----------
    position : (x, y, z)
        World-space position.
    color : (r, g, b), default (1, 1, 1)
        Linear RGB.
    intensity : float, default 1.0

    Examples
    --------
    >>> PointLight((0.2, 0.2, 1.0), intensity=1.5).to_dict()
    {'type': 'point', 'position': [0.2, 0.2, 1.0], 'color': [1.0, 1.0, 1.0], 'intensity': 1.5}
    """

    __slots__ = ()
    position: Vec3
    color: Vec3
    intensity: float
    if TYPE_CHECKING:
        _native: _NativePointLight

    def __init__(
        self,
        position: Sequence[float],
        color: Sequence[float] = _D_LIGHT["color"],
        intensity: float = _D_LIGHT["intensity"],
    ) -> None:
        self._make(_native.PointLight, position, color, intensity)


Light: TypeAlias = DirectionalLight | PointLight


@dataclasses.dataclass(frozen=True, init=False)
class Plane:
    """The plane mesh: world z = 0 over x in [0, sx], y in [0, sy], with u = x and v = y.

    On a plane, texture space is world space and a height h is world z = h.

    Parameters
    ----------
    size : (sx, sy), default (1, 1)
        Both positive.

    Examples
    --------
    >>> Plane((2, 1)).to_dict()
    {'type': 'plane', 'size': [2.0, 1.0]}
    """

    size: Vec2

    def __init__(self, size: Sequence[float] = _DEFAULTS["plane"]["size"]) -> None:
        object.__setattr__(self, "size", _vec2(size, "Plane.size"))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this mesh."""
        return {"type": "plane", "size": _list(self.size)}


_D_BOX, _D_SPHERE, _D_CYLINDER, _D_FILE = (
    _DEFAULTS["box"], _DEFAULTS["sphere"], _DEFAULTS["cylinder"], _DEFAULTS["file"])


def _segments(value: object, what: str) -> tuple[int, int]:
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise TypeError(f"{what}: expected (around, along), got {type(value).__name__}")
    items = tuple(_integer(x, what) for x in value)
    if len(items) != 2:
        raise ValueError(f"{what}: expected (around, along), got {len(items)} numbers")
    return items


@dataclasses.dataclass(frozen=True, init=False)
class Box:
    """An axis-aligned box centred at the world origin.

    Its faces lie side by side in texture space, in world units (docs/scene-format.md "Mesh"):
    the four sides wrap around z in one band, u in [0, 2(x + y)] and v = z + z_size/2, then
    the top and the bottom. Each face is a plane, so features on it render as on a plane.

    Parameters
    ----------
    size : (x, y, z), default (1, 1, 1)
        Edge lengths, all positive.

    Examples
    --------
    >>> Box((1, 2, 3)).to_dict()
    {'type': 'box', 'size': [1.0, 2.0, 3.0]}
    """

    size: Vec3

    def __init__(self, size: Sequence[float] = _D_BOX["size"]) -> None:
        object.__setattr__(self, "size", _vec3(size, "Box.size"))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this mesh."""
        return {"type": "box", "size": _list(self.size)}


@dataclasses.dataclass(frozen=True, init=False)
class Sphere:
    """A UV sphere centred at the world origin, its poles on the z axis.

    Texture space: u = r·longitude in [0, 2πr], v = r·colatitude from the south pole in
    [0, πr] (docs/scene-format.md "Mesh"): world units along the meridians and the equator.

    Parameters
    ----------
    radius : float, default 0.5
    segments : (around, along), default (64, 32)
        Quads around the axis (at least 3) and from pole to pole (at least 2).

    Examples
    --------
    >>> Sphere(2.0).to_dict()
    {'type': 'sphere', 'radius': 2.0, 'segments': [64, 32]}
    """

    radius: float
    segments: tuple[int, int]

    def __init__(self, radius: float = _D_SPHERE["radius"],
                 segments: Sequence[int] = _D_SPHERE["segments"]) -> None:
        object.__setattr__(self, "radius", _number(radius, "Sphere.radius"))
        object.__setattr__(self, "segments", _segments(segments, "Sphere.segments"))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this mesh."""
        return {"type": "sphere", "radius": self.radius, "segments": list(self.segments)}


@dataclasses.dataclass(frozen=True, init=False)
class Cylinder:
    """A capped cylinder centred at the world origin, its axis along z.

    Texture space: the side u = r·angle in [0, 2πr] (from +x towards +y), v = z + height/2;
    the caps beside it (docs/scene-format.md "Mesh").

    Parameters
    ----------
    radius : float, default 0.5
    height : float, default 1
    segments : (around, along), default (64, 1)
        Quads around the axis (at least 3) and along it (at least 1).

    Examples
    --------
    >>> Cylinder(0.25, 2).to_dict()
    {'type': 'cylinder', 'radius': 0.25, 'height': 2.0, 'segments': [64, 1]}
    """

    radius: float
    height: float
    segments: tuple[int, int]

    def __init__(self, radius: float = _D_CYLINDER["radius"],
                 height: float = _D_CYLINDER["height"],
                 segments: Sequence[int] = _D_CYLINDER["segments"]) -> None:
        object.__setattr__(self, "radius", _number(radius, "Cylinder.radius"))
        object.__setattr__(self, "height", _number(height, "Cylinder.height"))
        object.__setattr__(self, "segments", _segments(segments, "Cylinder.segments"))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this mesh."""
        return {"type": "cylinder", "radius": self.radius, "height": self.height,
                "segments": list(self.segments)}


@dataclasses.dataclass(frozen=True, init=False, eq=False)
class FileMesh:
    """Triangles from a file (OBJ, glTF, GLB or PLY), loaded with trimesh; they need UVs.

    The file is read (``process=False``, so that trimesh keeps every vertex and its UV) when
    the first Scene is made with this mesh, and kept; a file without UVs is a SceneError
    naming it. Texture space is the UVs times `uv_scale`.

    Parameters
    ----------
    path : str or path-like
        The file. A relative path is taken from the current directory, or, in a scene file
        read by :meth:`Scene.from_json`, from that file's folder.
    uv_scale : (su, sv), default (1, 1)
        Texture units per UV unit: UVs in [0, 1] cover [0, su] x [0, sv] of texture space.

    Examples
    --------
    >>> FileMesh("model.glb", (2, 1)).to_dict()
    {'type': 'file', 'path': 'model.glb', 'uv_scale': [2.0, 1.0]}
    """

    path: str
    uv_scale: Vec2
    if TYPE_CHECKING:  # not a field: where the file is read from, and what it held
        _resolved: str
        _loaded: _mesh_file.Loaded | None

    def __init__(self, path: str | os.PathLike[str],
                 uv_scale: Sequence[float] = _D_FILE["uv_scale"]) -> None:
        if not isinstance(path, (str, os.PathLike)):
            raise TypeError(f"FileMesh.path: expected a path, got {type(path).__name__}")
        object.__setattr__(self, "path", os.fspath(path))
        object.__setattr__(self, "uv_scale", _vec2(uv_scale, "FileMesh.uv_scale"))
        object.__setattr__(self, "_resolved", self.path)
        object.__setattr__(self, "_loaded", None)

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, FileMesh) and self.path == other.path
                and self.uv_scale == other.uv_scale and self._resolved == other._resolved)

    def __hash__(self) -> int:
        return hash((self.path, self.uv_scale, self._resolved))

    def _relative_to(self, folder: str) -> FileMesh:
        """This mesh with a relative `path` read from `folder` (a scene file's)."""
        mesh = FileMesh(self.path, self.uv_scale)
        object.__setattr__(mesh, "_resolved", os.path.join(folder, self.path))
        return mesh

    def triangles(self) -> _mesh_file.Loaded:
        """The file's triangles (read on first use, then kept): positions, normals, UVs in
        texture space (scaled by `uv_scale`) and faces, as numpy arrays."""
        if self._loaded is None:
            loaded = _mesh_file.load(self._resolved, self.uv_scale, "mesh.path")
            object.__setattr__(self, "_loaded", loaded)
        assert self._loaded is not None
        return self._loaded

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of this mesh."""
        return {"type": "file", "path": self.path, "uv_scale": _list(self.uv_scale)}


@dataclasses.dataclass(frozen=True, init=False, eq=False)
class TriangleMesh:
    """A ``trimesh.Trimesh`` with UVs, as it is (``Scene(mesh=a_trimesh)`` wraps it in this).

    It has no scene-file form: :meth:`to_dict` raises (export it, e.g. ``m.export("m.glb")``,
    and use :class:`FileMesh`). Compared by identity, as the Trimesh is mutable.

    Its triangles are copied when it is made, and each TriangleMesh is baked and uploaded on
    its own: to render again without either, pass the same TriangleMesh (``scene.mesh``), not
    the Trimesh again, which makes a new one.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Its ``visual.uv`` gives one UV a vertex (a SceneError when it has none).
    uv_scale : (su, sv), default (1, 1)
        Texture units per UV unit.
    """

    mesh: Any
    uv_scale: Vec2
    if TYPE_CHECKING:
        _loaded: _mesh_file.Loaded

    def __init__(self, mesh: Any, uv_scale: Sequence[float] = _D_FILE["uv_scale"]) -> None:
        object.__setattr__(self, "uv_scale", _vec2(uv_scale, "TriangleMesh.uv_scale"))
        object.__setattr__(self, "mesh", mesh)
        object.__setattr__(
            self, "_loaded", _mesh_file.from_trimesh(mesh, self.uv_scale, "Scene.mesh"))

    def triangles(self) -> _mesh_file.Loaded:
        """The mesh's triangles as they were when this was made (positions, normals, UVs in
        texture space, faces)."""
        return self._loaded

    def _core_dict(self) -> dict[str, Any]:
        # The core validates a mesh's fields and takes its texture-space extent from them; it
        # never opens a file mesh's path, so an in-memory mesh is a file mesh to it.
        return {"type": "file", "path": "<trimesh.Trimesh>", "uv_scale": _list(self.uv_scale)}

    def to_dict(self) -> dict[str, Any]:
        """Raises SceneError: an in-memory mesh has no scene-file form."""
        raise SceneError(
            "mesh: a trimesh.Trimesh has no scene-file form; export it (mesh.export('m.glb')) "
            "and use groovers.FileMesh('m.glb')")


#: The meshes a scene may have: a plane, the built-ins, a file, or a trimesh.Trimesh.
Mesh: TypeAlias = Plane | Box | Sphere | Cylinder | FileMesh | TriangleMesh

_MESH_TYPES: Final = (Plane, Box, Sphere, Cylinder, FileMesh, TriangleMesh)


def _mesh(value: object) -> Mesh:
    """`value` as a scene's mesh: a trimesh.Trimesh is wrapped in a TriangleMesh."""
    if isinstance(value, _MESH_TYPES):
        return value
    trimesh = sys.modules.get("trimesh")  # a Trimesh exists only once trimesh is imported
    if trimesh is not None and isinstance(value, trimesh.Trimesh):
        return TriangleMesh(value)
    raise TypeError(
        "Scene.mesh: expected a Plane, Box, Sphere, Cylinder, FileMesh or trimesh.Trimesh, got "
        f"{type(value).__name__}")


def _core_dict(mesh: Mesh) -> dict[str, Any]:
    """The mesh as the core validates it (an in-memory mesh as a file mesh)."""
    return mesh._core_dict() if isinstance(mesh, TriangleMesh) else mesh.to_dict()


#: How many in-memory meshes' native surfaces (and bakes) a Surface keeps, the latest ones.
_KEPT_TRIANGLE_MESHES = 4


def _forget_old_triangle_meshes(natives: dict[Mesh, Any]) -> None:
    """Drop all but the latest _KEPT_TRIANGLE_MESHES in-memory meshes' entries of a Surface's
    native surfaces (dicts keep their insertion order): each TriangleMesh keys its own (by
    identity), so a loop wrapping a new trimesh for every render would otherwise keep every
    bake."""
    keys = [k for k in natives if isinstance(k, TriangleMesh)]
    for k in keys[:-_KEPT_TRIANGLE_MESHES]:
        del natives[k]


def _plain_of(part: RenderSettings) -> dict[str, Any]:
    """`part.to_dict()`, made once per object and kept on it (the settings are immutable, and
    a camera-only re-render passes the same ones): for the core to read only, never to hand
    out."""
    d = part.__dict__.get("_plain")
    if d is None:
        d = part.to_dict()
        object.__setattr__(part, "_plain", d)
    return cast(dict[str, Any], d)


def _mesh_from_dict(d: Mapping[str, Any]) -> Mesh:
    """The mesh of a canonical scene dict (the core's, every default written out)."""
    kind = d["type"]
    if kind == "plane":
        return Plane(d["size"])
    if kind == "box":
        return Box(d["size"])
    if kind == "sphere":
        return Sphere(d["radius"], d["segments"])
    if kind == "cylinder":
        return Cylinder(d["radius"], d["height"], d["segments"])
    if kind == "file":
        return FileMesh(d["path"], d["uv_scale"])
    raise SceneError(f"mesh.type: {kind!r} is not supported by this version")


@dataclasses.dataclass(frozen=True, init=False)
class RenderSettings:
    """Image size and switches a scene renders with by default.

    Parameters
    ----------
    width, height : int, default 640, 480
        Pixels; :func:`groovers.render` may override them.
    shadows : bool, default True
        Trace shadow rays.
    antialias : "none", "auto" or int, default "none"
        How a pixel's colour is sampled (docs/semantics.md, "Antialiasing"): "none", one ray
        through its centre; "auto", the paper's adaptive method (§4.6); or a number n, the mean
        of n x n stratified rays over the pixel (1 to :data:`groovers.MAX_SUPERSAMPLING`). The core checks it when the scene is made.

    Examples
    --------
    >>> RenderSettings(64, 48).to_dict()
    {'width': 64, 'height': 48, 'shadows': True, 'antialias': 'none'}
    """

    width: int
    height: int
    shadows: bool
    antialias: str | int

    def __init__(
        self,
        width: int = _D_RENDER["width"],
        height: int = _D_RENDER["height"],
        shadows: bool = _D_RENDER["shadows"],
        antialias: str | int = _D_RENDER["antialias"],
    ) -> None:
        object.__setattr__(self, "width", _integer(width, "RenderSettings.width"))
        object.__setattr__(self, "height", _integer(height, "RenderSettings.height"))
        object.__setattr__(self, "shadows", _boolean(shadows, "RenderSettings.shadows"))
        object.__setattr__(self, "antialias", antialias if isinstance(antialias, str)
                           else _integer(antialias, "RenderSettings.antialias (\"none\", \"auto\" or n)"))

    def to_dict(self) -> dict[str, Any]:
        """The scene v1 form of these settings."""
        return {
            "width": self.width,
            "height": self.height,
            "shadows": self.shadows,
            "antialias": self.antialias,
        }


# -------------------------------------------------------------------------------------------
# Scene
# -------------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, init=False)
class Scene:
    """Everything one render needs: scene file v1 as an immutable value.

    Making a Scene validates it (through the native core); an invalid scene raises
    :class:`~groovers.SceneError` naming the field path, e.g. ``surface.paths[0].profile``.
    Use :func:`dataclasses.replace` to change a part: ``replace(scene, camera=...)``.

    Parameters
    ----------
    camera : Camera
    surface : Surface
    lights : sequence of DirectionalLight or PointLight, default ()
    ambient : (r, g, b), default (0, 0, 0)
        Linear RGB ambient light.
    background : (r, g, b, a), default (0, 0, 0, 1)
        Linear RGB and alpha where a ray misses the mesh.
    mesh : Plane, Box, Sphere, Cylinder, FileMesh, TriangleMesh or trimesh.Trimesh, default Plane()
        The base surface; a ``trimesh.Trimesh`` (with UVs) is wrapped in a TriangleMesh (a
        FileMesh's file is read when the scene is made). Meshes other than the plane render
        point-sampled only in this version, and export takes planes only
        (docs/semantics.md, "Meshes").
    render : RenderSettings, default RenderSettings()

    Raises
    ------
    SceneError
        If the scene is invalid.

    Examples
    --------
    Looking straight down with the default ``up`` (0, 0, 1) leaves the image's up undefined:

    >>> from groovers import Camera, Material, Scene, SceneError, Surface
    >>> try:
    ...     Scene(camera=Camera(eye=(0.5, 0.5, 1), target=(0.5, 0.5, 0)),
    ...           surface=Surface("stone", {"stone": Material((0.5, 0.5, 0.5))}, {}))
    ... except SceneError as e:
    ...     print(e)
    camera.up: ...
    """

    camera: Camera
    surface: Surface
    lights: tuple[Light, ...]
    ambient: Vec3
    background: Vec4
    mesh: Mesh
    render: RenderSettings
    if TYPE_CHECKING:  # not a field: the validated native scene
        _native: _NativeScene

    def __init__(
        self,
        camera: Camera,
        surface: Surface,
        lights: Iterable[Light] = (),
        ambient: Sequence[float] = _DEFAULTS["scene"]["ambient"],
        background: Sequence[float] = _DEFAULTS["scene"]["background"],
        mesh: Mesh | Any | None = None,
        render: RenderSettings | None = None,
    ) -> None:
        self._set(camera, surface, lights, ambient, background, mesh, render)
        self._validate()

    def _validate(self) -> None:
        """Validate through the core and keep the native scene.

        The surface is validated once per Surface object and mesh (the native surface is kept
        by the Surface); the view, small, every time. The checks run in the order a whole
        scene's would: plain-data checks (non-finite numbers, ...) field by field in document
        order (camera, lights, ambient, background, mesh, surface, render), then the core's
        (mesh, surface, then the view), so the same scene gives the same first error. (One
        exception: the render settings' plain check, which only a lone surrogate in
        `antialias` fails, comes after the surface's core checks, which read the surface as
        it is when it is plain data.)

        The core reads the native parts themselves. Where one holds what is not plain data
        (the core refuses it with a TypeError), :meth:`_validate_plain` walks the scene's
        document instead, to name the field.
        """
        camera = self.camera._native
        lights = [light._native for light in self.lights]
        # Keyed by the mesh itself: equal meshes have equal fields (a FileMesh its file too),
        # and a TriangleMesh is equal only to itself. A native surface is uploaded with the
        # triangles of the mesh it first renders on, so another file or trimesh under the same
        # Surface must not find it.
        natives = self.surface._natives
        try:
            native_surface = natives.get(self.mesh)
            if native_surface is None:
                _native.Scene.check_plain_view(camera, lights, self.ambient, self.background)
                native_surface = self._new_native_surface(self.surface._native_parts)
            native = _native.Scene.from_parts(native_surface, camera, lights, self.ambient,
                                              self.background, _plain_of(self.render))
        except TypeError:
            native = self._validate_plain()
        object.__setattr__(self, "_native", native)

    def _new_native_surface(
        self, make: Callable[[dict[str, Any]], _NativeSurface]
    ) -> _NativeSurface:
        """The surface validated on this scene's mesh by `make` (of the mesh's core dict),
        kept by the Surface."""
        natives = self.surface._natives
        native_surface = natives[self.mesh] = make(_core_dict(self.mesh))
        if isinstance(self.mesh, TriangleMesh):
            _forget_old_triangle_meshes(natives)
        if isinstance(self.mesh, FileMesh):
            self.mesh.triangles()  # read now, so that a missing file or UV is told here
        return native_surface

    def _validate_plain(self) -> _NativeScene:
        """The native scene, validated as a plain document walked in Python: the same checks
        as :meth:`_validate`'s, for a scene whose parts hold what is not plain data, which
        this names with its field path (or converts, numpy data)."""
        view: dict[str, Any] = {
            "camera": self.camera.to_dict(),
            "lights": [light.to_dict() for light in self.lights],
            "ambient": self.ambient,
            "background": self.background,
        }
        natives = self.surface._natives
        native_surface = natives.get(self.mesh)
        if native_surface is None:
            view = _plain(view, "")
            native_surface = self._new_native_surface(lambda mesh: _native_plain(
                _native.Surface, {"mesh": mesh, "surface": self.surface.to_dict()}))
            view["render"] = _plain(self.render.to_dict(), "render")
        else:
            # The surface is valid already, so only the view can be wrong. The core takes it
            # as it is, refusing (TypeError) what is not plain data (a NaN, a lone surrogate,
            # a huge integer), which _plain then reports with its field path.
            view["render"] = _plain_of(self.render)
        try:
            return _native.Scene(native_surface, view)
        except TypeError:
            _plain(view, "")
            raise

    def _set(
        self,
        camera: Camera,
        surface: Surface,
        lights: Iterable[Light],
        ambient: Sequence[float],
        background: Sequence[float],
        mesh: Mesh | Any | None,
        render: RenderSettings | None,
    ) -> None:
        if not isinstance(camera, Camera):
            raise TypeError(f"Scene.camera: expected a Camera, got {type(camera).__name__}")
        if not isinstance(surface, Surface):
            raise TypeError(f"Scene.surface: expected a Surface, got {type(surface).__name__}")
        light_tuple = tuple(lights)
        for i, light in enumerate(light_tuple):
            if not isinstance(light, (DirectionalLight, PointLight)):
                raise TypeError(
                    f"Scene.lights[{i}]: expected a DirectionalLight or PointLight, got "
                    f"{type(light).__name__}"
                )
        mesh = Plane() if mesh is None else _mesh(mesh)
        render = RenderSettings() if render is None else render
        if not isinstance(render, RenderSettings):
            raise TypeError(
                f"Scene.render: expected a RenderSettings, got {type(render).__name__}"
            )
        object.__setattr__(self, "camera", camera)
        object.__setattr__(self, "surface", surface)
        object.__setattr__(self, "lights", light_tuple)
        object.__setattr__(self, "ambient", _vec3(ambient, "Scene.ambient"))
        object.__setattr__(self, "background", _vec4(background, "Scene.background"))
        object.__setattr__(self, "mesh", mesh)
        object.__setattr__(self, "render", render)

    # -- notebooks ----------------------------------------------------------------------------

    def _repr_png_(self) -> bytes | None:
        """A small preview render for Jupyter: the colour image at most
        :data:`PREVIEW_SIZE` pixels on its longer side, in the proportions of the scene's
        ``render`` size. None where it cannot be rendered (no GPU adapter), so that Jupyter
        shows the repr instead."""
        # Here, not at the top: groovers._render imports this module.
        from groovers._render import render
        from groovers.errors import GrooversError

        w, h = self.render.width, self.render.height
        scale = min(1.0, PREVIEW_SIZE / max(w, h, 1))
        try:
            frame = render(self, max(1, round(w * scale)), max(1, round(h * scale)))
        except (GrooversError, ValueError):
            return None
        return frame.to_png()

    # -- conversions --------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The canonical scene v1 dict (keys in docs/scene-format.md order, defaults written out).

        Examples
        --------
        >>> from groovers import Camera, Material, Scene, Surface
        >>> scene = Scene(Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0)),
        ...               Surface("stone", {"stone": Material((0.5, 0.5, 0.5))}, {}))
        >>> list(scene.to_dict())
        ['groovers_scene', 'camera', 'lights', 'ambient', 'background', 'mesh', 'surface', 'render']
        """
        return {
            "groovers_scene": SCENE_VERSION,
            "camera": self.camera.to_dict(),
            "lights": [light.to_dict() for light in self.lights],
            "ambient": _list(self.ambient),
            "background": _list(self.background),
            "mesh": self.mesh.to_dict(),
            "surface": self.surface.to_dict(),
            "render": self.render.to_dict(),
        }

    def to_json(self, path: str | os.PathLike[str] | None = None, indent: int | None = 2) -> str:
        """Scene v1 JSON text; also written to `path` (atomically) when given.

        Parameters
        ----------
        path : str or path-like, optional
            File to write (UTF-8, with a final newline). It is replaced whole or not at all.
        indent : int or None, default 2
            As for :func:`json.dumps`; None gives one compact line.

        Returns
        -------
        str
            The JSON text (without the final newline).
        """
        text = json.dumps(self.to_dict(), indent=indent, allow_nan=False, ensure_ascii=False)
        if path is not None:
            from groovers.frame import _atomic_write

            data = (text + "\n").encode("utf-8")
            _atomic_write(path, lambda f: f.write(data))
        return text

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Scene:
        """Load a scene v1 dict (validated; defaults filled in).

        Lists may be tuples or numpy arrays and numbers numpy scalars; the dict's order of
        materials and profiles is kept.

        Raises
        ------
        SceneError
            If the scene is invalid; the message names the field path.

        Examples
        --------
        >>> from groovers import Scene, SceneError
        >>> d = {"groovers_scene": 1,
        ...      "camera": {"eye": [0.5, -0.6, 0.8], "target": [0.5, 0.5, 0.0],
        ...                 "projection": "perspective", "fov_y_deg": 40},
        ...      "mesh": {"type": "plane"},
        ...      "surface": {"base_material": "stone",
        ...                  "materials": {"stone": {"diffuse": [0.6, 0.55, 0.5]}},
        ...                  "profiles": {}}}
        >>> scene = Scene.from_dict(d)
        >>> scene.camera.up, scene.mesh.size, scene.surface.materials["stone"].shininess
        ((0.0, 0.0, 1.0), (1.0, 1.0), 1.0)
        >>> d["surface"]["paths"] = [{"points": [[0.1, 0.1], [0.9, 0.9]], "profile": "w"}]
        >>> try:
        ...     Scene.from_dict(d)
        ... except SceneError as e:
        ...     print(e)
        surface.paths[0].profile: ...
        """
        if not isinstance(d, Mapping):
            raise TypeError(f"Scene.from_dict: expected a mapping, got {type(d).__name__}")
        # The core reads plain data as it is. What it refuses as not plain (a NaN, a numpy
        # array, a tuple-keyed dict, a cycle...) _plain then reports with its field path, or
        # converts (numpy data) for the core to read.
        return cls._from_native(_native_plain(_native.Scene.from_plain, d))

    @classmethod
    def from_json(cls, path_or_text: str | bytes | os.PathLike[str]) -> Scene:
        """Load scene v1 JSON from a file, or from the text itself.

        Parameters
        ----------
        path_or_text : str, bytes or path-like
            A path-like or a string that does not start with ``{`` is a file name; otherwise
            the JSON text. ``NaN`` and ``Infinity`` in the text are reported as non-finite
            numbers with their field path.

        Raises
        ------
        SceneError
            If the text is not JSON or the scene is invalid.
        OSError
            If the file cannot be read.

        Examples
        --------
        >>> from groovers import Scene, SceneError
        >>> try:
        ...     Scene.from_json('{"groovers_scene": 1, "camera": {"eye": [0, 0, NaN]}}')
        ... except SceneError as e:
        ...     print(e)
        camera.eye[2]: expected a finite number, got NaN
        """
        folder = None  # where a file mesh's relative path is read from
        if isinstance(path_or_text, bytes):
            text = path_or_text.decode("utf-8")
        elif isinstance(path_or_text, str) and path_or_text.lstrip().startswith("{"):
            text = path_or_text
        elif isinstance(path_or_text, (str, os.PathLike)):
            with open(path_or_text, encoding="utf-8") as f:
                text = f.read()
            folder = os.path.dirname(os.path.abspath(path_or_text))
        else:
            raise TypeError(
                f"Scene.from_json: expected a path or JSON text, got {type(path_or_text).__name__}"
            )
        # The core reads the text itself when it is plain JSON data; where it is not (a syntax
        # error, NaN, a duplicate key, ...) Python's reader below reports it in its words.
        try:
            native = _native.Scene.from_json(text, _MAX_NESTING)
        except UnicodeEncodeError:  # a lone surrogate in the str itself
            native = None
        if native is not None:
            return cls._from_native(native, folder)
        data = _loads(text)
        if not isinstance(data, dict):
            raise SceneError(f"expected an object, got {_describe(data)}")
        return cls._from_native(_native.Scene.from_plain(_plain(data, "")), folder)

    @classmethod
    def _from_native(cls, native: _NativeScene, folder: str | None = None) -> Scene:
        """The scene of a native scene the core has validated (nothing is checked again):
        the view's objects are made from its canonical dict, the surface's paths on demand. A
        file mesh's relative path is read from `folder` when given, and the file is read now."""
        d = native.view_dict()
        native_surface = native.surface
        head = native_surface.to_dict(paths=False)
        mesh = _mesh_from_dict(head["mesh"])
        if folder is not None and isinstance(mesh, FileMesh) and not os.path.isabs(mesh.path):
            mesh = mesh._relative_to(folder)
        surface = Surface._from_native(native_surface, head["surface"], mesh)
        if isinstance(mesh, FileMesh):
            mesh.triangles()
        c = d["camera"]
        camera = Camera(
            eye=c["eye"],
            target=c["target"],
            up=c["up"],
            projection=c["projection"],
            fov_y_deg=c.get("fov_y_deg", _DEFAULT_FOV_Y_DEG),
            ortho_height=c.get("ortho_height"),
        )
        lights: list[Light] = []
        for i, light in enumerate(d["lights"]):
            kind = light["type"]
            color, intensity = light["color"], light["intensity"]
            if kind == "directional":
                lights.append(DirectionalLight(light["to_light"], color, intensity))
            elif kind == "point":
                lights.append(PointLight(light["position"], color, intensity))
            else:  # the core rejects these; guard against a newer core
                raise SceneError(f"lights[{i}].type: {kind!r} is not supported by this version")
        r = d["render"]
        render = RenderSettings(r["width"], r["height"], r["shadows"], r["antialias"])
        scene = cls.__new__(cls)
        scene._set(camera, surface, lights, d["ambient"], d["background"], mesh, render)
        object.__setattr__(scene, "_native", native)
        return scene


# -------------------------------------------------------------------------------------------
# JSON plumbing: Python's json reads NaN/Infinity and keeps duplicate keys' last value, and
# JSON text cannot carry non-finite numbers to the core at all, so both are caught here, with
# the same "FIELD.PATH: problem" messages the core gives.
# -------------------------------------------------------------------------------------------


class _PairsDict(dict[str, Any]):
    """A JSON object as parsed, remembering keys it had more than once."""

    duplicates: tuple[str, ...] = ()


def _pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    d = _PairsDict(pairs)
    if len(d) != len(pairs):
        seen: set[str] = set()
        dups: list[str] = []
        for k, _ in pairs:
            if k in seen and k not in dups:
                dups.append(k)
            seen.add(k)
        d.duplicates = tuple(dups)
    return d


#: Digits an integer in scene JSON may have before it is reported as out of range (Python's
#: int() refuses more than 4300 by default, with a ValueError that names no field).
_MAX_INT_DIGITS = 400

#: How deeply scene data may nest (the core's limit): deeper data is reported instead of
#: exhausting Python's recursion limit.
_MAX_NESTING: Final[int] = _native.MAX_NESTING


class _HugeInt(str):
    """An integer literal of more than `_MAX_INT_DIGITS` digits, kept as text so that
    :func:`_plain` can report it with its field path."""


def _parse_int(text: str) -> int | _HugeInt:
    return _HugeInt(text) if len(text.lstrip("-")) > _MAX_INT_DIGITS else int(text)


def _loads(text: str) -> Any:
    try:
        return json.loads(text, object_pairs_hook=_pairs, parse_int=_parse_int)
    except json.JSONDecodeError as e:
        raise SceneError(f"not valid JSON: {e.msg} at line {e.lineno} column {e.colno}") from None
    except RecursionError:
        raise SceneError(
            f"not valid scene JSON: nested too deeply (scenes nest at most {_MAX_NESTING} levels)"
        ) from None


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _error(path: str, message: str) -> SceneError:
    # The core's format: "FIELD.PATH: problem", or the bare problem for the document itself.
    return SceneError(f"{path}: {message}" if path else message)


def _describe(value: object) -> str:
    if isinstance(value, list):
        return f"an array of {len(value)} items"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def _nonfinite(x: float) -> str:
    return "NaN" if math.isnan(x) else ("Infinity" if x > 0 else "-Infinity")


_T = TypeVar("_T")


def _native_plain(make: Callable[[Any], _T], doc: Mapping[str, Any]) -> _T:
    """`make(doc)`, a native constructor that validates plain data, given `doc` as it is; where
    the core refuses it as not plain data (TypeError: a NaN, a numpy array, a key that is not a
    string, a cycle, ...), `make(_plain(doc))`, which reports that with its field path or
    converts it (numpy data). The Python walk is paid only by data that needs it."""
    try:
        return make(doc)
    except TypeError:
        pass
    return make(_plain(doc, ""))


def _plain(value: Any, path: str, depth: int = 0, active: frozenset[int] = frozenset()) -> Any:
    """`value` as plain JSON data (dict, list, str, int, float, bool, None), checked.

    Errors name the exact element, as the core's do: a NaN in a path's second point's y is
    ``surface.paths[0].points[1][1]: expected a finite number, got NaN``. Also caught here,
    each with its field path: integers too large for a float, lone surrogates in strings
    (which cannot become UTF-8), data nested deeper than :data:`_MAX_NESTING` and containers
    that contain themselves (`active` holds the ids of the containers being walked).
    """
    if isinstance(value, _HugeInt):
        raise _error(path, f"number out of range (an integer of {len(value.lstrip('-'))} digits)")
    if value is None or isinstance(value, bool):
        return value
    if isinstance(value, str):
        _check_text(value, path)
        return value
    if isinstance(value, numbers.Integral):
        n = int(value)
        if -(2**63) <= n < 2**64:
            return n
        # Beyond 64 bits the core reads a number as a float anyway; one too large even for
        # that is an error here, where its field is known.
        try:
            return float(n)
        except OverflowError:
            digits = int(n.bit_length() * math.log10(2)) + 1
            raise _error(path, f"number out of range (an integer of about {digits} digits)") from None
    if isinstance(value, numbers.Real):
        x = float(value)
        if not math.isfinite(x):
            raise _error(path, f"expected a finite number, got {_nonfinite(x)}")
        return x
    if type(value).__name__ == "bool_":  # numpy.bool_
        return bool(value)
    container = isinstance(value, (Mapping, list, tuple)) or (
        hasattr(value, "tolist") and hasattr(value, "ndim")
    )
    if container:
        if id(value) in active:
            raise _error(path, "contains itself (a cycle); scene data must be a tree")
        if depth >= _MAX_NESTING:
            raise _error(path, f"nested too deeply (scenes nest at most {_MAX_NESTING} levels)")
        active = active | {id(value)}
    if isinstance(value, Mapping):
        dups = getattr(value, "duplicates", ())
        if dups:
            raise _error(_join(path, dups[0]), "duplicate key")
        out: dict[str, Any] = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise _error(path, f"keys must be strings, got {type(k).__name__} {k!r}")
            _check_text(k, path, key=True)
            out[k] = _plain(v, _join(path, k), depth + 1, active)
        return out
    if hasattr(value, "tolist") and hasattr(value, "ndim"):  # numpy arrays
        return _plain(value.tolist(), path, depth, active)
    if isinstance(value, (list, tuple)):
        return [_plain(v, f"{path}[{i}]", depth + 1, active) for i, v in enumerate(value)]
    raise _error(
        path,
        f"expected JSON data (dict, list, str, number, bool or None), got {type(value).__name__}",
    )


def _check_text(text: str, path: str, key: bool = False) -> None:
    """Raise naming `path` if `text` cannot be UTF-8 (a lone surrogate such as ``"\\ud800"``)."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as e:
        what = f"the key {text!r}" if key else "the string"
        raise _error(
            path,
            f"{what} is not valid Unicode: a lone surrogate U+{ord(text[e.start]):04X} at "
            f"index {e.start}",
        ) from None
