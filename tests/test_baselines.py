"""The comparison baselines of docs/baselines.md — relief mapping, real geometry and a plain textured
plane — render a surface from its maps with the camera, lights, shading and AOVs of groovers.

Each is checked where the answer is known: a V-groove height field seen straight down
orthographically, whose position AOV must match the height function within the method's own
error bound (relief: the binary refinement's bracket plus the bilinear filter's error at the
groove's kinks; mesh: the linear interpolation between vertices), the same for a real scene's
maps against groovers' own render, the plane's texture, and the bytes each one uploads. On an
undercut scene (a dovetail seen grazing) the real-geometry baseline rendering the exact mesh
(``MeshSurface.from_triangles`` of ``groovers.exact_mesh``) sees what groovers sees under the
overhangs, where a height-field grid cannot.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

import groovers
import groundtruth
from conftest import DESIGN_EXAMPLE
from groovers import _native

#: The baselines live only in the bench build of the extension (cargo feature `baselines`,
#: which scripts/setup.sh enables); a plain build leaves them out.
_baselines: Any = getattr(_native, "_baselines", None)
if _baselines is None:
    raise ImportError("groovers._native was built without the `baselines` feature; "
                      "build with scripts/setup.sh (maturin develop --features baselines)")


@pytest.fixture
def baselines(gpu: _native.Renderer) -> Any:
    """The baselines' renderer on the device of the shared "auto" Renderer (`gpu`)."""
    return _baselines.BaselineRenderer(gpu)

#: The synthetic groove: along v at u = U0, half-width W, depth D, walls of slope S; off the
#: texel and vertex grids, so that its kinks fall between samples.
U0, W, D = 0.5037, 0.2411, 0.1
S = D / W

SIDE = 48  # the image: SIDE x SIDE pixels, the unit plane filling it

#: Two materials: base, groove. Rows of [diffuse rgb, specular rgb, shininess].
MATERIALS = np.array([[0.6, 0.4, 0.2, 0, 0, 0, 1], [0.2, 0.3, 0.5, 0, 0, 0, 1]])

ALL_AOVS = ["color", "position", "normal", "material", "depth"]


def height_of(u: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    return -D * np.maximum(0.0, 1.0 - np.abs(u - U0) / W)


def groove_maps(width: int, height: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The groove's maps at texel centres, laid out as groovers.bake_maps lays them out."""
    u = (np.arange(width) + 0.5) / width
    h = np.tile(height_of(u).astype(np.float32), (height, 1))
    slope = np.where(np.abs(u - U0) >= W, 0.0, np.where(u < U0, -S, S))
    n = np.stack([-slope, np.zeros_like(u), np.ones_like(u)], -1)
    n = (n / np.linalg.norm(n, axis=-1, keepdims=True)).astype(np.float32)
    normal = np.tile(n, (height, 1, 1))
    material = np.tile((np.abs(u - U0) < W).astype(np.int32), (height, 1))
    return h, normal, material


def view(lights: list[dict[str, Any]] | None = None, shadows: bool = True) -> str:
    """Straight down on the unit plane, which fills the image exactly."""
    return json.dumps({
        "groovers_scene": 1,
        "camera": {"eye": [0.5, 0.5, 1.0], "target": [0.5, 0.5, 0.0], "up": [0, 1, 0],
                   "projection": "orthographic", "ortho_height": 1.0},
        "lights": lights or [],
        "ambient": [0.5, 0.5, 0.5],
        "background": [0.2, 0.4, 0.6, 0.5],
        "render": {"width": SIDE, "height": SIDE, "shadows": shadows},
    })


def pixel_uv() -> tuple[np.ndarray, np.ndarray]:
    c = (np.arange(SIDE) + 0.5) / SIDE
    return np.tile(c, (SIDE, 1)), np.tile(1.0 - c[:, None], (1, SIDE))


def check_top_down(frame: dict[str, Any], tol: float) -> float:
    """Every pixel hits at its own (u, v), within `tol` of the height function, at depth 1 - h;
    returns the worst height error."""
    pos = frame["position"]
    assert (pos[..., 3] == 1.0).all()
    u, v = pixel_uv()
    np.testing.assert_allclose(pos[..., 0], u, atol=1e-5)
    np.testing.assert_allclose(pos[..., 1], v, atol=1e-5)
    err = np.abs(pos[..., 2] - height_of(pos[..., 0].astype(np.float64)))
    assert err.max() <= tol, (err.max(), tol)
    np.testing.assert_allclose(frame["depth"], 1.0 - pos[..., 2], atol=1e-5)
    # Materials are nearest-texel: compare away from the groove's edges.
    away = np.abs(np.abs(u - U0) - W) > 1.5 / SIDE
    assert (frame["material"][away] == (np.abs(u - U0) < W)[away]).all()
    return float(err.max())


# -------------------------------------------------------------------------------------------
# Relief mapping


@pytest.mark.gpu
@pytest.mark.parametrize("steps", [(64, 8), (8, 2)])
def test_relief_finds_the_height_field(baselines: Any, steps: tuple[int, int]) -> None:
    h, n, m = groove_maps(96, 64)
    surface = _baselines.ReliefSurface(h, n, m, (1.0, 1.0), materials=MATERIALS)
    assert surface.h_range == (pytest.approx(float(h.min())), 0.0)
    f = baselines.render_relief(surface, view(), SIDE, SIDE, ALL_AOVS, *steps)
    # The hit lies within the last bracket of the binary refinement, (h_max - h_min) /
    # (N 2^(M+1)) in height, of the bilinearly filtered map, which is within S/2 texel of the
    # V at its kinks (linear interpolation of a kink of slope S across one texel, 1/96 in u).
    linear, binary = steps
    tol = (0.0 - float(h.min())) / (linear * 2 ** (binary + 1)) + S * 0.5 / 96 + 1e-5
    check_top_down(f, tol)
    # Ambient only: each material's diffuse times 0.5, sRGB-encoded.
    assert f["color"][0, 0].tolist() == [149, 124, 89, 255]
    # Normals from the normal map, away from the kinks.
    u, _ = pixel_uv()
    wall = (np.abs(u - U0) > 2 / 96) & (np.abs(u - U0) < W - 2 / 96)
    np.testing.assert_allclose(f["normal"][..., 0][wall], np.where(u < U0, S, -S)[wall]
                               / np.hypot(S, 1), atol=1e-5)


@pytest.mark.gpu
def test_relief_times_frames(baselines: Any) -> None:
    surface = _baselines.ReliefSurface(*groove_maps(32, 32), (1.0, 1.0), materials=MATERIALS)
    times = baselines.time_relief(surface, view(), 32, 24, 2, linear_steps=16, binary_steps=4)
    assert len(times) == 2 and all(t > 0 for t in times)


# -------------------------------------------------------------------------------------------
# Real geometry


@pytest.mark.gpu
@pytest.mark.parametrize("exact", [True, False])
def test_the_mesh_is_the_height_field_up_to_its_triangles(baselines: Any,
                                                          exact: bool) -> None:
    maps = groove_maps(128, 128)
    n = 33 if exact else 65
    vertex_heights = None
    if exact:
        u = np.arange(n) / (n - 1)
        vertex_heights = np.tile(height_of(u), (n, 1)).astype(np.float32)
    surface = _baselines.MeshSurface(*maps, (1.0, 1.0), n, materials=MATERIALS,
                                  vertex_heights=vertex_heights)
    f = baselines.render_mesh(surface, view(), SIDE, SIDE, ALL_AOVS)
    # Between vertices c = 1/(N - 1) apart the mesh interpolates the V linearly: at most S c/2
    # off at a kink (the groove varies along u only). Heights resampled from the 128^2 map
    # add the map's own bilinear error there, S/2 texel.
    c = 1.0 / (n - 1)
    tol = S * c / 2 + (0.0 if exact else S * 0.5 / 128) + 1e-5
    worst = check_top_down(f, tol)
    assert worst > tol / 20  # the kinks are off the vertices: the bound is not vacuous


@pytest.mark.gpu
def test_mesh_shadows_come_from_a_shadow_map_per_directional_light(
        baselines: Any) -> None:
    maps = groove_maps(64, 64)
    surface = _baselines.MeshSurface(*maps, (1.0, 1.0), 33, materials=MATERIALS)
    fixed = (33 * 33 + 4 * 33 + 8) * 12 + (32 * 32 + 4 * 32 + 4) * 6 * 4 + 64 * 64 * 18 + 2 * 32
    assert surface.bytes == fixed
    lights = [{"type": "directional", "to_light": [1, 0, 0.1]},
              {"type": "point", "position": [0.5, 0.5, 2.0]},
              {"type": "directional", "to_light": [0, 1, 1]}]
    baselines.render_mesh(surface, view(lights), 16, 16, ["color"])
    assert surface.bytes == fixed + 2 * 2048 * 2048 * 4  # the point light has none
    baselines.render_mesh(surface, view(lights, shadows=False), 16, 16, ["color"])
    assert surface.bytes == fixed + 2 * 2048 * 2048 * 4  # kept for later frames
    times = baselines.time_mesh(surface, view(lights), 16, 16, 2)
    assert len(times) == 2 and all(t > 0 for t in times)


@pytest.mark.gpu
def test_relief_and_mesh_shadow_the_groove_where_its_rim_does(baselines: Any) -> None:
    """Light from +u at elevation tan e = 1/10 < S: on the groove's left wall the points with
    u0 - u < W (S - tan e) / (S + tan e) lie in the shadow of the right wall's rim."""
    tan_e = 0.1
    lights = [{"type": "directional", "to_light": [1, 0, tan_e]}]
    line = W * (S - tan_e) / (S + tan_e)
    l = np.array([1, 0, tan_e]) / np.hypot(1, tan_e)
    n_left = np.array([S, 0, 1]) / np.hypot(S, 1)
    groove = MATERIALS[1, :3]
    srgb = lambda c: np.floor(255 * np.where(c <= 0.0031308, 12.92 * c,  # noqa: E731
                                             1.055 * c ** (1 / 2.4) - 0.055) + 0.5)
    lit, dark = srgb(groove * (0.5 + n_left @ l)), srgb(groove * 0.5)
    maps = groove_maps(96, 96)
    relief = _baselines.ReliefSurface(*maps, (1.0, 1.0), materials=MATERIALS)
    mesh = _baselines.MeshSurface(*maps, (1.0, 1.0), 97, materials=MATERIALS)
    u, _ = pixel_uv()
    a = U0 - u[SIDE // 2]
    for name, f, margin in [
        ("relief", baselines.render_relief(relief, view(lights), SIDE, SIDE, ["color"]), 2 / 96),
        # The mesh rounds the rim over one facet and (resampled) one texel.
        ("mesh", baselines.render_mesh(mesh, view(lights), SIDE, SIDE, ["color"]), 3 / 96),
    ]:
        row = f["color"][SIDE // 2, :, :3].astype(int)
        on_wall = (a > margin) & (a < W - margin)
        shadowed = on_wall & (a < line - margin)
        in_light = on_wall & (a > line + margin)
        assert shadowed.sum() >= 2 and in_light.sum() >= 2, name
        assert (np.abs(row[shadowed] - dark) <= 2).all(), (name, row[shadowed], dark)
        assert (np.abs(row[in_light] - lit) <= 2).all(), (name, row[in_light], lit)


# -------------------------------------------------------------------------------------------
# Textured plane


@pytest.mark.gpu
def test_the_textured_plane_shows_its_texture(baselines: Any) -> None:
    rng = np.random.default_rng(4)
    rgba = rng.integers(0, 256, (SIDE, SIDE, 4), dtype=np.uint8)
    plane = _baselines.TexturedPlane(rgba, (1.0, 1.0))
    assert plane.bytes == SIDE * SIDE * 4
    f = baselines.render_plane(plane, view(), SIDE, SIDE, ALL_AOVS)
    # Pixel centres are texel centres here, where the bilinear filter returns the texel.
    np.testing.assert_array_equal(f["color"], rgba)
    assert (f["material"] == 0).all()
    np.testing.assert_allclose(f["depth"], 1.0, atol=1e-6)
    np.testing.assert_allclose(f["normal"][..., 2:], 1.0)
    times = baselines.time_plane(plane, view(), SIDE, SIDE, 3)
    assert len(times) == 3


# -------------------------------------------------------------------------------------------
# A real scene's maps (groovers.bake_maps) against groovers' own render


def groove_scene() -> dict[str, Any]:
    """The synthetic groove as a scene: a V path along v through the whole plane."""
    scene = copy.deepcopy(DESIGN_EXAMPLE)
    scene["surface"]["profiles"] = {"v": {"points": [[-W, 0], [0, -D], [W, 0]]}}
    scene["surface"]["paths"] = [{"points": [[U0, -0.5], [U0, 1.5]], "profile": "v",
                                  "material": "groove", "cap": "butt"}]
    return scene


@pytest.mark.gpu
def test_baselines_of_a_baked_scene_match_groovers(gpu: _native.Renderer, baselines: Any) -> None:
    if not hasattr(groovers, "bake_maps"):
        pytest.skip("groovers.bake_maps is not there yet")
    scene = groove_scene()
    baked = _native.BakedSurface(json.dumps(scene))
    maps = groovers.bake_maps(baked, 96)
    gt = gpu.render(baked, view(), SIDE, SIDE, ALL_AOVS)
    relief = _baselines.ReliefSurface(maps.height, maps.normal, maps.material, (1.0, 1.0),
                                   maps.h_range, materials=baked)
    n = 49
    mesh = _baselines.MeshSurface(maps.height, maps.normal, maps.material, (1.0, 1.0), n,
                               materials=baked,
                               vertex_heights=_baselines.MeshSurface.exact_vertex_heights(baked, n))
    for f, tol in [
        (baselines.render_relief(relief, view(), SIDE, SIDE, ALL_AOVS),
         D / (64 * 2 ** 9) + S * 0.5 / 96 + 1e-5),
        (baselines.render_mesh(mesh, view(), SIDE, SIDE, ALL_AOVS), S / (n - 1) / 2 + 1e-5),
    ]:
        np.testing.assert_allclose(f["position"][..., :2], gt["position"][..., :2], atol=1e-5)
        assert np.abs(f["position"][..., 2] - gt["position"][..., 2]).max() <= tol
        away = np.abs(np.abs(pixel_uv()[0] - U0) - W) > 1.5 / SIDE
        assert (f["material"][away] == gt["material"][away]).all()

    # Perspective, two lights, shadows: the same picture, up to the methods' errors at the
    # groove's edges.
    scene_view = json.dumps({k: v for k, v in scene.items() if k not in ("mesh", "surface")})
    gt = gpu.render(baked, scene_view, 64, 48, ["color", "material"])
    for f in [baselines.render_relief(relief, scene_view, 64, 48, ["color", "material"]),
              baselines.render_mesh(mesh, scene_view, 64, 48, ["color", "material"])]:
        assert ((f["material"] >= 0) == (gt["material"] >= 0)).all()
        close = np.abs(f["color"].astype(int) - gt["color"]).max(-1) <= 3
        assert close.mean() > 0.9, close.mean()


# -------------------------------------------------------------------------------------------
# Undercuts: the exact mesh against a height field

#: The position agreement asked of a rasterised mesh and groovers along the same pixel ray
#: (both in f32: the mesh's interpolated positions and groovers' traced hits are each within a
#: few ulps, ~1e-7, of the unit plane's true point).
RASTER_POSITION_TOLERANCE = 1e-5


def _lateral(points: np.ndarray, paths: list[dict[str, Any]]) -> np.ndarray:
    """Each (u, v)'s distance to the nearest path's centreline (straight two-point paths)."""
    out = np.full(len(points), np.inf)
    for p in paths:
        a, b = (np.asarray(q, dtype=float) for q in p["points"])
        t = np.clip((points - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
        out = np.minimum(out, np.linalg.norm(points - (a + t[:, None] * (b - a)), axis=1))
    return out


@pytest.mark.gpu
def test_the_exact_mesh_shows_undercuts_that_a_height_field_cannot(
        gpu: _native.Renderer, baselines: Any) -> None:
    scene = json.loads((Path(__file__).resolve().parents[1] / "examples"
                        / "dovetail-grazing.json").read_text())
    baked = _native.BakedSurface(json.dumps(scene))
    mesh = groovers.exact_mesh(scene)
    exact = _baselines.MeshSurface.from_triangles(mesh.vertices, mesh.faces, mesh.face_material,
                                                  (1.0, 1.0), materials=baked)
    assert exact.triangles == len(mesh.faces) and exact.vertices_per_side is None
    # 28 bytes a vertex, 3 a triangle (16 more: border walls and ring), 18 of placeholder maps.
    assert exact.bytes == (len(mesh.faces) + 16) * 3 * 28 + 18 + 3 * 32
    n = 257
    maps = groovers.bake_maps(baked, 256)
    grid = _baselines.MeshSurface(maps.height, maps.normal, maps.material, (1.0, 1.0), n,
                                  materials=baked,
                                  vertex_heights=_baselines.MeshSurface.exact_vertex_heights(baked, n))
    scene_view = json.dumps({k: v for k, v in scene.items() if k not in ("mesh", "surface")})
    w, h = 192, 144
    aovs = ["color", "position", "normal", "material"]
    truth = gpu.render(baked, scene_view, w, h, aovs)
    keep = ~groundtruth.discontinuity_mask(truth, radius=1)
    pos = truth["position"]
    # The dovetail (half-width 0.03 at the top, 0.065 at the bottom, 0.06 deep): a hit below the
    # base farther than 0.03 from a centreline lies under an overhang, where the top surface a
    # height field holds is the base, h = 0.
    lateral = _lateral(pos[..., :2].reshape(-1, 2).astype(float),
                       scene["surface"]["paths"]).reshape(h, w)
    under = keep & (pos[..., 3] == 1) & (pos[..., 2] < -1e-3) & (lateral > 0.03 + 2e-3)
    assert under.sum() >= 100, under.sum()  # the view does look under the overhangs

    def agree(f: dict[str, Any]) -> np.ndarray:
        same_hit = (f["position"][..., 3] == 1) == (pos[..., 3] == 1)
        d = np.abs(f["position"][..., :3] - pos[..., :3]).max(axis=-1)
        return same_hit & ((pos[..., 3] == 0) | (d <= RASTER_POSITION_TOLERANCE))

    f = baselines.render_mesh(exact, scene_view, w, h, aovs)
    ok = agree(f)
    assert ok[keep].mean() >= 0.999, ok[keep].mean()
    assert ok[under].mean() >= 0.999, ok[under].mean()
    hits = keep & (pos[..., 3] == 1)
    assert (f["material"][hits] == truth["material"][hits]).mean() >= 0.999
    # Flat faces: the normals are the faces' own (the dovetail has no curved surface).
    np.testing.assert_allclose(f["normal"][hits][..., :3], truth["normal"][hits][..., :3],
                               atol=1e-5)
    # The same shading where both see the same point, normal and material (shadows off: a
    # shadow map's edges are not groovers' shadow rays').
    unshadowed = json.dumps({**json.loads(scene_view),
                             "render": {**scene["render"], "shadows": False}})
    colour = gpu.render(baked, unshadowed, w, h, ["color"])["color"].astype(int)
    close = np.abs(baselines.render_mesh(exact, unshadowed, w, h, ["color"])["color"]
                   - colour).max(-1) <= 1
    assert close[keep].mean() >= 0.999, close[keep].mean()

    g = baselines.render_mesh(grid, scene_view, w, h, aovs)
    # The height field has the base where the overhang is: under it, it sees something else,
    # whatever its density.
    assert agree(g)[under].mean() <= 0.01, agree(g)[under].mean()


# -------------------------------------------------------------------------------------------
# Sizes and bad input


def test_bytes_are_what_the_textures_and_buffers_take() -> None:
    h, n, m = groove_maps(20, 10)
    assert _baselines.ReliefSurface(h, n, m, (1.0, 1.0), materials=MATERIALS).bytes \
        == 200 * (4 + 16 + 2) + 2 * 32
    mesh = _baselines.MeshSurface(h, n, m, (1.0, 1.0), 5, materials=MATERIALS)
    # The grid, its four sides and the base ring: N^2 + 4N + 8 vertices, (N - 1)^2 + 4(N - 1) + 4
    # quads.
    assert mesh.bytes == (25 + 20 + 8) * 12 + (16 + 16 + 4) * 6 * 4 + 200 * (16 + 2) + 2 * 32
    assert mesh.vertices_per_side == 5
    assert _baselines.TexturedPlane(np.zeros((3, 5, 4), np.uint8), (1.0, 2.0)).bytes == 60


def test_bad_input_is_a_value_error() -> None:
    h, n, m = groove_maps(8, 8)
    with pytest.raises(ValueError, match="normal"):
        _baselines.ReliefSurface(h, n[:4], m, (1.0, 1.0))
    with pytest.raises(ValueError, match="material map holds index 1"):
        _baselines.ReliefSurface(h, n, m, (1.0, 1.0), materials=MATERIALS[:1])
    with pytest.raises(ValueError, match="h_range"):
        _baselines.ReliefSurface(h, n, m, (1.0, 1.0), (-0.01, 0.0))
    with pytest.raises(ValueError, match="vertex_heights"):
        _baselines.MeshSurface(h, n, m, (1.0, 1.0), 5, vertex_heights=np.zeros((4, 4)))
    with pytest.raises(ValueError, match="materials"):
        _baselines.MeshSurface(h, n, m, (1.0, 1.0), 5, materials=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="rgba"):
        _baselines.TexturedPlane(np.zeros((4, 4, 3), np.uint8), (1.0, 1.0))
    tri = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    with pytest.raises(ValueError, match="faces: index 3"):
        _baselines.MeshSurface.from_triangles(tri, [[0, 1, 3]], [0], (1.0, 1.0))
    with pytest.raises(ValueError, match="face_material"):
        _baselines.MeshSurface.from_triangles(tri, [[0, 1, 2]], [0, 0], (1.0, 1.0))
    with pytest.raises(ValueError, match="base_material 2"):
        _baselines.MeshSurface.from_triangles(tri, [[0, 1, 2]], [1], (1.0, 1.0),
                                              materials=MATERIALS, base_material=2)


@pytest.mark.gpu
def test_bad_steps_and_sizes_are_refused_at_render(baselines: Any) -> None:
    surface = _baselines.ReliefSurface(*groove_maps(8, 8), (1.0, 1.0), materials=MATERIALS)
    with pytest.raises(ValueError, match="relief steps"):
        baselines.render_relief(surface, view(), 8, 8, ["color"], linear_steps=0)
    plane = _baselines.TexturedPlane(np.zeros((4, 4, 4), np.uint8), (0.0, 1.0))
    with pytest.raises(ValueError, match="size"):
        baselines.render_plane(plane, view(), 8, 8, ["color"])
    with pytest.raises(ValueError, match="unknown AOV"):
        baselines.render_plane(plane, view(), 8, 8, ["colour"])
