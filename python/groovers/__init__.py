"""groovers: real-time path-based surface detail (Bosch & Patow), from Python.

Scratches, grooves, cracks and engravings are 2D paths in texture space, each swept with a
cross-section profile and carrying a material. groovers bakes them into two textures and
ray-traces them per pixel in a WGSL shader (wgpu), on any GPU or on Mesa's lavapipe.

Examples
--------
>>> import groovers
>>> scene = groovers.Scene(
...     camera=groovers.Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0.0)),
...     surface=groovers.Surface(
...         base_material="stone",
...         materials={"stone": groovers.Material((0.6, 0.55, 0.5)),
...                    "groove": groovers.Material((0.2, 0.18, 0.16), (0.3, 0.3, 0.3), 64)},
...         profiles={"v": groovers.Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])},
...         paths=[groovers.Path([(0.1, 0.2), (0.9, 0.8)], profile="v", material="groove")],
...     ),
...     lights=[groovers.DirectionalLight((0.3, -0.4, 0.85))],
... )
>>> frame = groovers.render(scene, 64, 48, aovs=("color", "material"))  # doctest: +SKIP
>>> frame.save_png("grooves.png")  # doctest: +SKIP
"""

from __future__ import annotations

from importlib import metadata as _metadata

# Before the native module is loaded: the Vulkan loader's window-system code must find an
# XDG_RUNTIME_DIR, or it prints an error on stderr whenever a Renderer is made.
from groovers._runtime_dir import ensure_runtime_dir as _ensure_runtime_dir

_ensure_runtime_dir()

from groovers._native import BakedSurface, Renderer
from groovers.errors import (
    AdapterWarning,
    GrooversError,
    MissingAOVError,
    NoAdapterError,
    RenderError,
    SceneError,
)
from groovers.frame import AOVS, Frame
from groovers._render import BACKENDS, MAX_IMAGE_SIZE, MAX_SUPERSAMPLING, adapter, info, render
from groovers._export import Export, export
from groovers.fonts import text
from groovers.gltf import export_gltf
from groovers.maps import Maps, bake_maps
from groovers.mesh_export import ExactMesh, exact_mesh, export_mesh
from groovers.scene import (
    SCENE_VERSION,
    Box,
    Camera,
    Cylinder,
    DirectionalLight,
    FileMesh,
    Light,
    Material,
    Mesh,
    Path,
    Plane,
    PointLight,
    Profile,
    RenderSettings,
    Scene,
    Sphere,
    Surface,
    TriangleMesh,
)

try:
    __version__: str = _metadata.version("groovers")
except _metadata.PackageNotFoundError:  # pragma: no cover - running from a bare source tree
    __version__ = "0+unknown"

__all__ = [
    "AOVS",
    "AdapterWarning",
    "BACKENDS",
    "MAX_IMAGE_SIZE",
    "MAX_SUPERSAMPLING",
    "SCENE_VERSION",
    "BakedSurface",
    "Box",
    "Camera",
    "Cylinder",
    "DirectionalLight",
    "Export",
    "ExactMesh",
    "FileMesh",
    "Frame",
    "GrooversError",
    "Light",
    "Maps",
    "Material",
    "Mesh",
    "MissingAOVError",
    "NoAdapterError",
    "Path",
    "Plane",
    "PointLight",
    "Profile",
    "RenderError",
    "RenderSettings",
    "Renderer",
    "Scene",
    "SceneError",
    "Sphere",
    "Surface",
    "TriangleMesh",
    "__version__",
    "adapter",
    "bake_maps",
    "export",
    "exact_mesh",
    "export_gltf",
    "export_mesh",
    "info",
    "render",
    "text",
]
