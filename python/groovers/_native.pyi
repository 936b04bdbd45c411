# Stubs of the extension module built from crates/groovers-py (PyO3). Checked against the built
# module by tests/test_stubs.py (mypy.stubtest); keep the two in step.

from typing import Any, Literal, Self, TypedDict, final, type_check_only

import os

import numpy as np
import numpy.typing as npt

class GrooversError(Exception):
    """Base of every groovers exception."""

class SceneError(GrooversError, ValueError):
    """An invalid scene; the message is "FIELD.PATH: problem"."""

class NoAdapterError(GrooversError, RuntimeError):
    """wgpu found no adapter for the asked backend; the message says how to get one."""

class RenderError(GrooversError, RuntimeError):
    """The GPU failed while rendering or reading back."""

__all__ = [
    "GrooversError",
    "SceneError",
    "NoAdapterError",
    "RenderError",
    "normalize_scene",
    "check_antialias",
    "defaults",
    "mesh_triangles",
    "tangent_frames",
    "export",
    "check_export_target",
    "Material",
    "Profile",
    "Path",
    "Camera",
    "DirectionalLight",
    "PointLight",
    "Scene",
    "Surface",
    "encode_png",
    "write_exr",
    "write_png16",
    "bake_maps",
    "map_resolution",
    "write_map_png",
    "write_exr_y",
    "BakedSurface",
    "WorkCounter",
    "Renderer",
    "FORMAT_VERSION",
    "MAX_SUPERSAMPLING",
    "MAX_NESTING",
    "AUTO_PATTERN",
]

#: Version of the baked texture layout (also in BakedSurface.info()["format_version"]).
FORMAT_VERSION: int

#: Most samples per pixel side of ``render.antialias`` = n (n x n rays a pixel).
MAX_SUPERSAMPLING: int

#: How deeply scene data may nest: deeper data (or a container holding itself) is not plain
#: data to the core.
MAX_NESTING: int

#: Where ``render.antialias`` = "auto" samples a pixel it supersamples: positions on the 16 x 16
#: reference grid, each y * 16 + x (crates/groovers-gpu/src/auto_pattern.rs).
AUTO_PATTERN: tuple[int, ...]

def check_antialias(value: object, field: str) -> None:
    """Check an antialiasing mode as ``render.antialias`` takes it: "none" or a whole number n
    of samples per pixel side, 1 to MAX_SUPERSAMPLING; SceneError naming `field` otherwise."""

def normalize_scene(scene_json: str, flatten: bool = False) -> str:
    """Validate scene v1 JSON; return it canonical (defaults filled in, directions unit).

    With `flatten`, every path is written as the polyline it is rendered as (SVG `d` curves
    flattened within their tolerance)."""

def defaults() -> dict[str, dict[str, Any]]:
    """The defaults of scene v1 by object ("camera", "light", "material", "scene", "plane",
    "box", "sphere", "cylinder", "file", "path", "surface", "render") and field, as the core
    applies them."""

@type_check_only
class _Triangles(TypedDict):
    positions: npt.NDArray[np.float64]
    normals: npt.NDArray[np.float64]
    uvs: npt.NDArray[np.float64]
    faces: npt.NDArray[np.uint32]

@type_check_only
class _TangentFrames(_Triangles):
    tangents: npt.NDArray[np.float64]
    height_scale: npt.NDArray[np.float64]

def mesh_triangles(mesh: object) -> _Triangles:
    """The triangles of a built-in mesh or a plane given as a scene's ``mesh`` value
    (SceneError naming ``mesh.…`` when invalid; ValueError for a file mesh)."""

def tangent_frames(
    positions: npt.ArrayLike, normals: npt.ArrayLike, uvs: npt.ArrayLike, faces_in: npt.ArrayLike
) -> _TangentFrames:
    """MikkTSpace tangent frames (xyz, bitangent sign) and height scales per vertex; vertices
    split where one has several frames."""

@type_check_only
class ExportInfo(TypedDict):
    files: list[tuple[str, int]]
    seconds: float

def export(scene: Scene, directory: str | os.PathLike[str], force: bool = False) -> ExportInfo:
    """Write `scene`'s export (grid.bin, data.bin, groovers.wgsl, manifest.json) as the folder
    `directory`, atomically; the target is checked before the bake. An existing folder must be
    empty (FileExistsError) unless `force`, which replaces it; a missing parent folder is a
    FileNotFoundError, a file in the way a NotADirectoryError."""

def check_export_target(directory: str | os.PathLike[str], force: bool = False) -> None:
    """Check that `directory` can receive an export, as `export` does before its bake
    (FileExistsError, NotADirectoryError or FileNotFoundError otherwise)."""

_V2 = tuple[float, float]
_V3 = tuple[float, float, float]

@final
class Material:
    """A material's typed values (groovers.Material holds one)."""

    def __new__(cls, diffuse: _V3, specular: _V3, shininess: float) -> Self: ...
    @property
    def diffuse(self) -> _V3: ...
    @property
    def specular(self) -> _V3: ...
    @property
    def shininess(self) -> float: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Profile:
    """A profile's typed values (groovers.Profile holds one)."""

    def __new__(
        cls, points: object, facet_materials: tuple[str | None, ...] | None = None
    ) -> Self:
        """`points` a list or tuple of (x, y) lists or tuples of floats or ints (TypeError
        otherwise)."""
    @property
    def points(self) -> tuple[_V2, ...]: ...
    @property
    def facet_materials(self) -> tuple[str | None, ...] | None: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Path:
    """A path's typed values (groovers.Path holds one)."""

    def __new__(
        cls,
        points: object,
        profile: str,
        material: str | None,
        closed: bool,
        cap: str,
        d: str | None,
        tolerance: float | None,
        perturb: dict[str, Any] | None,
        curve: dict[str, Any] | None,
    ) -> Self: ...
    @property
    def points(self) -> tuple[_V2, ...] | None: ...
    @property
    def profile(self) -> str: ...
    @property
    def material(self) -> str | None: ...
    @property
    def closed(self) -> bool: ...
    @property
    def cap(self) -> str: ...
    @property
    def d(self) -> str | None: ...
    @property
    def tolerance(self) -> float | None: ...
    @property
    def perturb(self) -> dict[str, Any] | None: ...
    @property
    def curve(self) -> dict[str, Any] | None: ...
    def to_dict(self, base_material: str | None = None) -> dict[str, Any]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Camera:
    """A camera's typed values (groovers.Camera holds one)."""

    def __new__(
        cls,
        eye: _V3,
        target: _V3,
        up: _V3,
        projection: str,
        fov_y_deg: float,
        ortho_height: float | None,
    ) -> Self: ...
    @property
    def eye(self) -> _V3: ...
    @property
    def target(self) -> _V3: ...
    @property
    def up(self) -> _V3: ...
    @property
    def projection(self) -> str: ...
    @property
    def fov_y_deg(self) -> float: ...
    @property
    def ortho_height(self) -> float | None: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class DirectionalLight:
    """A directional light's typed values (groovers.DirectionalLight holds one)."""

    def __new__(cls, to_light: _V3, color: _V3, intensity: float) -> Self: ...
    @property
    def to_light(self) -> _V3: ...
    @property
    def color(self) -> _V3: ...
    @property
    def intensity(self) -> float: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class PointLight:
    """A point light's typed values (groovers.PointLight holds one)."""

    def __new__(cls, position: _V3, color: _V3, intensity: float) -> Self: ...
    @property
    def position(self) -> _V3: ...
    @property
    def color(self) -> _V3: ...
    @property
    def intensity(self) -> float: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Surface:
    """A mesh and surface, validated (limits included); bakes itself on first use."""

    def __new__(cls, doc: dict[str, Any]) -> Self:
        """Validate plain data {"mesh": ..., "surface": ...} (raises SceneError)."""
    @property
    def id(self) -> int:
        """Unique per surface: equal ids mean the same surface and the same bake."""
    @property
    def path_count(self) -> int:
        """How many paths the surface has."""
    def to_dict(self, paths: bool = True) -> dict[str, Any]:
        """The canonical {"mesh": ..., "surface": ...}; without "paths" when `paths` is False."""
    @staticmethod
    def from_parts(
        mesh: dict[str, Any],
        base_material: str,
        materials: list[tuple[str, Material]],
        profiles: list[tuple[str, Profile]],
        paths: list[Path],
        grid: str | list[int],
    ) -> Surface:
        """Validate a surface made of native parts on `mesh` (raises SceneError; TypeError
        where a part holds what is not plain data)."""
    def path_parts(self) -> list[Path]:
        """The canonical paths as native parts."""
    def baked(self) -> BakedSurface:
        """The bake, made on first use and then always the same object."""

@final
class Scene:
    """A validated view (camera, lights, ambient, background, render) on a Surface."""

    def __new__(cls, surface: Surface, view: dict[str, Any]) -> Self:
        """Validate plain view data {"camera": ..., "lights": ..., ...} (raises SceneError)."""
    @staticmethod
    def from_parts(
        surface: Surface,
        camera: Camera,
        lights: list[DirectionalLight | PointLight],
        ambient: tuple[float, ...],
        background: tuple[float, ...],
        render: dict[str, Any],
    ) -> Scene:
        """Validate a view of native parts on `surface` (raises SceneError; TypeError where a
        part holds what is not plain data)."""
    @staticmethod
    def check_plain_view(
        camera: Camera,
        lights: list[DirectionalLight | PointLight],
        ambient: tuple[float, ...],
        background: tuple[float, ...],
    ) -> None:
        """TypeError where the view's parts hold what is not plain data."""
    @staticmethod
    def from_plain(doc: dict[str, Any]) -> Scene:
        """Validate a whole scene document given as plain data (raises SceneError)."""
    @staticmethod
    def from_json(text: str, max_depth: int) -> Scene | None:
        """Validate scene JSON text; None where it is not plain JSON data as Python reads it."""
    @property
    def surface(self) -> Surface:
        """The surface."""
    def view_dict(self) -> dict[str, Any]:
        """The canonical camera, lights, ambient, background and render."""

@type_check_only
class _TextureInfo(TypedDict):
    width: int
    height: int
    format: str
    bytes: int

@type_check_only
class _SurfaceInfo(TypedDict):
    grid: list[int]
    cell_size: list[float]
    segments: int
    nonempty_cells: int
    longest_list: int
    mean_list: float
    grid_texture: _TextureInfo
    data_texture: _TextureInfo
    format_version: int
    bake_seconds: float
    slab: list[float]

@type_check_only
class _AdapterInfo(TypedDict):
    name: str
    backend: str
    driver: str
    device_type: str
    max_texture_side: int
    max_image_pixels: int

_Backend = Literal["auto", "vulkan", "metal", "dx12", "gl"]

@final
class BakedSurface:
    """A scene's surface, validated and baked into the grid and data textures."""

    def __new__(cls, scene_json: str) -> Self:
        """Validate `scene_json` and bake its surface (raises SceneError)."""
    @property
    def id(self) -> int:
        """Unique per bake: equal ids mean the same textures."""
    @property
    def bake_seconds(self) -> float:
        """Seconds the bake took."""
    def info(self) -> _SurfaceInfo: ...
    def geometry(self) -> dict[str, Any]:
        """The resolved geometry of the bake, for exact meshes: "segments" (numpy arrays, one
        row a segment: a, b, dir, left, length, path, profile, material, start_kind/end_kind
        (0 free round, 1 free butt, 2 mitre, 3 intersected), start_by/end_by (the segment an
        intersected end stops at, else -1), start_clip/end_clip ([nx, ny, offset]: the segment
        keeps n·X >= offset), scale (perturbed factors, NaN where none)), "profiles" (points,
        opening intervals, facet materials), "materials" (name, diffuse), "base_material",
        "slab", "epsilon" and "extent"."""

@type_check_only
class _Maps(TypedDict, total=False):
    height: npt.NDArray[np.float32]
    normal: npt.NDArray[np.float32]
    material: npt.NDArray[np.int32]
    materials: list[tuple[str, tuple[float, float, float]]]
    slab: tuple[float, float]
    seconds: float
    ao: npt.NDArray[np.float32]
    ao_distance: float
    ao_seconds: float

@final
class WorkCounter:
    """How much of a long native computation is done, readable from another thread while it
    runs: `done` units of `total` (0 until it has started)."""

    def __new__(cls) -> Self: ...
    @property
    def done(self) -> int: ...
    @property
    def total(self) -> int: ...

def bake_maps(
    surface: BakedSurface,
    width: int,
    height: int,
    ao_samples: int = 0,
    ao_distance: float | None = None,
    ao_seed: int = 0,
    ao_progress: WorkCounter | None = None,
) -> _Maps:
    """Bake `width` x `height` maps of `surface` on the CPU (GIL released).

    "height" (H, W) float32, "normal" (H, W, 3) float32 (tangent space, OpenGL convention:
    +x = +u, +y = +v, green up), "material" (H, W) int32, "materials" (name, diffuse) in index
    order; "slab" (h_min, h_max) of the surface and "seconds" the bake took. With
    `ao_samples` > 0 also "ao" (H, W) float32 (1 = open), "ao_distance" (default 8 x the
    height range) and "ao_seconds". Row 0 is the top: v = sy - (j + 1/2) * sy / H.
    `ao_progress` counts the occlusion's rows as they finish."""

def write_map_png(
    path: str | os.PathLike[str],
    array: npt.NDArray[np.uint8] | npt.NDArray[np.uint16],
    colour_space: Literal["srgb", "linear"],
) -> None:
    """Write a uint8 or uint16 (H, W), (H, W, 3) or (H, W, 4) array as PNG, atomically, tagged
    sRGB (an sRGB chunk) or linear (gAMA 1.0)."""

def write_exr_y(path: str | os.PathLike[str], array: npt.NDArray[np.float32]) -> None:
    """Write an (H, W) float32 array as a single-channel ("Y") OpenEXR file, atomically."""

def map_resolution(surface: BakedSurface, longest_side: int) -> tuple[int, int]:
    """(width, height) with `longest_side` texels on the surface's longer side."""

@final
class Renderer:
    """A wgpu device with the render pipeline; uploads each surface once."""

    def __new__(cls, backend: _Backend | str = "auto") -> Self:
        """Open an adapter for `backend` (raises NoAdapterError where there is none)."""
    @property
    def uploads(self) -> int:
        """How many surfaces this renderer has uploaded."""
    @property
    def lost(self) -> str | None:
        """Why the GPU device was lost, or None while it works."""
    def _lose_device(self) -> None:
        """Destroy the device, as a driver reset would (for tests of recovery)."""
    def adapter_info(self) -> _AdapterInfo: ...
    def render(
        self,
        surface: BakedSurface,
        view_json: str,
        width: int,
        height: int,
        aovs: list[str],
    ) -> dict[str, Any]:
        """The AOVs asked for, as numpy arrays, and "gpu_seconds" (float).

        `view_json` is a scene document without its "mesh" and "surface": the camera, lights,
        ambient, background and render settings, which may change without re-baking."""
    def render_scene(
        self,
        scene: Scene,
        width: int,
        height: int,
        aovs: list[str],
        antialias: str | int | None = None,
        triangles: tuple[Any, Any, Any, Any] | None = None,
    ) -> dict[str, Any]:
        """The AOVs of `scene` asked for, as numpy arrays, and "gpu_seconds" (float); bakes
        and uploads its surface on first use. `antialias` replaces the scene's
        ``render.antialias`` ("none" or n). A file mesh's `triangles` (positions, normals,
        texture-space UVs, faces), which the package reads, are taken on first upload."""
    def time_scene_frames(
        self,
        scene: Scene,
        width: int,
        height: int,
        count: int,
        triangles: tuple[Any, Any, Any, Any] | None = None,
    ) -> list[float]:
        """Each of `count` frames' GPU seconds (no readback) of `scene` on its mesh; a file
        mesh's `triangles` as for :meth:`render_scene`."""
    def time_frames(
        self,
        surface: BakedSurface,
        view_json: str,
        width: int,
        height: int,
        count: int,
    ) -> list[float]:
        """Render `count` frames without readback; each one's GPU seconds (benchmarks)."""

def encode_png(rgba: npt.NDArray[np.uint8]) -> bytes:
    """Encode an (H, W, 4) uint8 array as an RGBA PNG."""

def write_exr(path: str | os.PathLike[str], array: npt.NDArray[np.float32]) -> None:
    """Write an (H, W) or (H, W, C) float32 array as OpenEXR, atomically."""

def write_png16(path: str | os.PathLike[str], array: npt.NDArray[np.uint16]) -> None:
    """Write an (H, W) uint16 array as 16-bit gray PNG, or (H, W, 3) as 16-bit RGB, atomically."""
