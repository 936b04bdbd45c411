"""Features rendered on meshes (issue 10 item 3): the mesh's shell rasterised, each fragment
tracing texture space in its tangent frame.

A box's faces are flat, so there the local-planarity assumption is exact and every face must show
what the plane shows: each ground-truth plane scene is moved onto one face of a unit box (its
features shifted to that face's place in the box's UV layout, its camera and lights carried by
the face's rigid map from texture space to the world), rendered on the box, and compared with
the ground-truth tracer's image of the plane scene, AOV by AOV with the plane tests' tolerances
(agreement.py). The face's map comes from the box's triangles (``_native.mesh_triangles``), not
from the renderer's tangent frames.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest
import trimesh

import groovers
import groundtruth
import scenes
from agreement import COLOR_TOL, NORMAL_TOL, POSITION_TOL
from groovers import SceneError, _native

pytestmark = pytest.mark.gpu

AOVS = ("color", "position", "normal", "material", "depth")
BOX = {"type": "box", "size": [1.0, 1.0, 1.0]}
#: Faces of the unit box in its UV layout (docs/scene-format.md "Mesh"): +x, +y, −x, −y, top,
#: bottom, each 1 × 1 from u = k.
FACES = 6
#: Compared hits lie this far inside their face (texture units): a ray that reaches the surface
#: nearer the face's edge may have crossed it within the slab, where the box bends away and
#: the plane goes on.
EDGE_MARGIN = 0.1
#: Depth agrees within this (world units; the plane tests' position tolerance).
DEPTH_TOL = 1e-3


def _face_map(k: int) -> tuple[np.ndarray, np.ndarray]:
    """(origin, R) of face k: texture point (u, v, h) of the face lies at origin + R @ (u − k,
    v, h), from the face's triangles."""
    t = _native.mesh_triangles(BOX)
    uv, p, n = t["uvs"], t["positions"], t["normals"]
    # The face's triangles are those whose UV centroid lies in its rectangle.
    centroid_u = uv[t["faces"], 0].mean(axis=1)
    mine = np.zeros(len(uv), bool)
    mine[t["faces"][(centroid_u > k) & (centroid_u < k + 1)].ravel()] = True
    normal = n[mine][0]
    assert np.abs(n[mine] - normal).max() < 1e-12, "a face is flat"
    # World = origin + du·T + dv·B: least squares over the face's four corners (exact).
    a = np.column_stack([uv[mine, 0] - k, uv[mine, 1], np.ones(mine.sum())])
    coef, *_ = np.linalg.lstsq(a, p[mine], rcond=None)
    tangent, bitangent, origin = coef
    r = np.column_stack([tangent, bitangent, normal])
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    return origin, r


def _on_face(plane_scene: dict[str, Any], k: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """(the plane scene with its features shifted to face k's place in the box's UV layout, the
    same scene on the box, its camera and lights carried onto face k)."""
    origin, r = _face_map(k)
    shift = np.array([k, 0.0, 0.0])
    point = lambda x: list(map(float, origin + r @ (np.asarray(x, float))))  # noqa: E731
    direction = lambda d: list(map(float, r @ np.asarray(d, float)))  # noqa: E731

    plane = copy.deepcopy(plane_scene)
    plane["mesh"] = {"type": "plane", "size": [float(FACES), 1.0]}
    for path in plane["surface"]["paths"]:
        path["points"] = [[x + k, y] for x, y in path["points"]]
    cam = plane["camera"]
    for key in ("eye", "target"):
        cam[key] = list(map(float, np.asarray(cam[key], float) + shift))
    for light in plane.get("lights", []):
        if light["type"] == "point":
            light["position"] = list(map(float, np.asarray(light["position"], float) + shift))

    box = copy.deepcopy(plane)
    box["mesh"] = copy.deepcopy(BOX)
    bcam = box["camera"]
    bcam["eye"] = point(np.asarray(cam["eye"]) - shift)
    bcam["target"] = point(np.asarray(cam["target"]) - shift)
    bcam["up"] = direction(cam["up"])
    for light, source in zip(box.get("lights", []), plane.get("lights", [])):
        if light["type"] == "point":
            light["position"] = point(np.asarray(source["position"]) - shift)
        else:
            light["to_light"] = direction(source["to_light"])
    return plane, box


#: (face, ground-truth scene): every scene on every face.
CASES = [(k, name) for k in range(FACES) for name in sorted(scenes.ALL)]
#: Feature pixels a case must compare at least (the grazing dovetail's view shows ~60 away from
#: the face's edges).
MIN_FEATURE_PIXELS = 50


@pytest.mark.parametrize(("face", "name"), CASES)
def test_every_box_face_shows_what_the_plane_shows(face: int, name: str) -> None:
    plane, box = _on_face(scenes.ALL[name](), face)
    width, height = 160, 120
    truth = groundtruth.trace(plane, width, height)
    frame = groovers.render(box, width, height, aovs=AOVS)
    _, r = _face_map(face)

    u, v = truth["position"][..., 0] - face, truth["position"][..., 1]
    inside = (u > EDGE_MARGIN) & (u < 1 - EDGE_MARGIN) & (v > EDGE_MARGIN) & (v < 1 - EDGE_MARGIN)
    keep = ~groundtruth.discontinuity_mask(truth, radius=1) & (truth["material"] >= 0) & inside
    n = int(keep.sum())
    assert n > 0.1 * width * height, f"face {face} must fill a tenth of the image ({n} pixels)"
    features = keep & (truth["surface_id"] != 0)
    assert features.sum() >= MIN_FEATURE_PIXELS, "the features must be seen"

    hit = frame.material >= 0
    dpos = np.abs(frame.position[..., :3] - truth["position"][..., :3]).max(axis=-1)
    world_normal = truth["normal"][..., :3] @ r.T
    dnrm = np.abs(frame.normal[..., :3] - world_normal).max(axis=-1)
    dcol = np.abs(frame.color.astype(int) - truth["color"].astype(int)).max(axis=-1)
    with np.errstate(invalid="ignore"):  # misses are infinitely far in both
        ddep = np.abs(frame.depth - truth["depth"])
    checks = {
        "position": hit & (dpos <= POSITION_TOL),
        "material": frame.material == truth["material"],
        "normal": hit & (dnrm <= NORMAL_TOL),
        "color": dcol <= COLOR_TOL,
        "depth": hit & (ddep <= DEPTH_TOL),
    }
    for aov, ok in checks.items():
        share = float((ok & keep).sum()) / n
        feature_share = float((ok & features).sum()) / max(int(features.sum()), 1)
        assert share >= 0.99 and feature_share >= 0.99, (
            f"{name} on box face {face}: {aov} agrees in {share:.4f} of {n} pixels, "
            f"{feature_share:.4f} of the feature pixels"
        )


def test_meshes_render_point_sampled_only() -> None:
    """Antialiasing is written for the plane: a mesh asked for it says so, naming the field."""
    scene = scenes.oblique_crossing()
    scene["mesh"] = {"type": "sphere"}
    scene["render"]["antialias"] = "auto"
    with pytest.raises(SceneError, match=r"^render\.antialias: only \"none\" renders on meshes other than the plane"):
        groovers.render(scene, 8, 8)
    scene["render"]["antialias"] = "none"
    frame = groovers.render(scene, 8, 8, antialias="none")
    assert frame.color.shape == (8, 8, 4)


def test_a_trimesh_renders_as_the_built_in_it_copies(tmp_path: Any) -> None:
    """The built-in sphere's triangles as a trimesh.Trimesh (and saved to a GLB file) render
    exactly as the built-in sphere: the package hands the renderer a file mesh's triangles."""
    scene = scenes.oblique_crossing()
    scene["mesh"] = {"type": "sphere", "radius": 0.5, "segments": [32, 16]}
    scene["camera"] = {"eye": [1.2, -1.6, 1.0], "target": [0, 0, 0], "up": [0, 0, 1],
                       "projection": "perspective", "fov_y_deg": 35.0}
    built_in = groovers.render(scene, 64, 48, aovs=("color", "position"))
    t = _native.mesh_triangles(scene["mesh"])
    extent = np.array([np.pi, 0.5 * np.pi])
    mesh = trimesh.Trimesh(t["positions"], t["faces"], vertex_normals=t["normals"], process=False,
                           visual=trimesh.visual.TextureVisuals(uv=t["uvs"] / extent))
    base = groovers.Scene.from_dict(scene)
    in_memory = groovers.Scene(base.camera, base.surface, lights=base.lights, ambient=base.ambient,
                               background=base.background,
                               mesh=groovers.TriangleMesh(mesh, tuple(extent)))
    glb = tmp_path / "sphere.glb"
    mesh.export(glb)
    from_file = copy.deepcopy(scene)
    from_file["mesh"] = {"type": "file", "path": str(glb), "uv_scale": list(extent)}
    assert (built_in.position[..., 3] > 0).mean() > 0.3
    same = groovers.render(in_memory, 64, 48, aovs=("color", "position"))
    np.testing.assert_array_equal(same.color, built_in.color)
    np.testing.assert_array_equal(same.position, built_in.position)
    # The file keeps float32 positions, normals and UVs: the same picture within that rounding.
    read = groovers.render(from_file, 64, 48, aovs=("color", "position"))
    hit = (read.position[..., 3] > 0) & (built_in.position[..., 3] > 0)
    assert (hit == (built_in.position[..., 3] > 0)).mean() > 0.99
    assert np.abs(read.position[hit] - built_in.position[hit]).max() < 1e-4
    off = np.abs(read.color.astype(int) - built_in.color.astype(int)).max(axis=-1) > 8
    assert off.mean() < 0.01


def _as_trimesh(mesh: dict[str, Any]) -> Any:
    """A built-in mesh's triangles as a trimesh.Trimesh with its texture-space UVs."""
    t = _native.mesh_triangles(mesh)
    return trimesh.Trimesh(t["positions"], t["faces"], vertex_normals=t["normals"], process=False,
                           visual=trimesh.visual.TextureVisuals(uv=t["uvs"]))


def test_one_surface_on_two_trimeshes_draws_each() -> None:
    """A Surface's native surface is uploaded with the triangles of the mesh it first renders
    on; another trimesh under the same Surface must draw its own triangles, not those."""
    scene = scenes.oblique_crossing()
    scene["camera"] = {"eye": [1.2, -1.6, 1.0], "target": [0, 0, 0], "up": [0, 0, 1],
                       "projection": "perspective", "fov_y_deg": 35.0}
    sphere = {"type": "sphere", "radius": 0.5, "segments": [32, 16]}
    cylinder = {"type": "cylinder", "radius": 0.5, "height": 0.8, "segments": [32, 1]}

    def on(base: groovers.Scene, mesh: dict[str, Any]) -> Any:
        s = groovers.Scene(base.camera, base.surface, base.lights, base.ambient,
                           base.background, mesh=_as_trimesh(mesh))
        return groovers.render(s, 48, 32, aovs=("position",)).position

    shared = groovers.Scene.from_dict(scene)
    first, second = on(shared, sphere), on(shared, cylinder)
    alone = on(groovers.Scene.from_dict(scene), cylinder)
    assert not np.array_equal(first[..., 3] > 0, second[..., 3] > 0)
    np.testing.assert_array_equal(second, alone)
    # Each new trimesh keys a bake of its own; the Surface keeps only the latest few.
    for _ in range(6):
        groovers.Scene(shared.camera, shared.surface, mesh=_as_trimesh(sphere))
    assert len(shared.surface._natives) <= 1 + 4


# -- curved meshes against real geometry (mesh_truth.py) -------------------------------------

#: The curved meshes' radius and the features' slab: 0.03 above the base to 0.03 below.
RADIUS = 0.5
SLAB = 0.06
#: Pixels whose ray meets the surface within this angle's cosine of its normal are compared.
COS_MIN = 0.8


def _curved(kind: str, eye: list[float]) -> dict[str, Any]:
    """Rings, flutes and a raised band on a cylinder or sphere of RADIUS; the ring crosses the
    UV seam (u = 0, the +x side)."""
    u = 2 * np.pi * RADIUS
    v = np.pi * RADIUS if kind == "sphere" else 1.2
    mesh = ({"type": "sphere", "radius": RADIUS, "segments": [64, 32]} if kind == "sphere"
            else {"type": "cylinder", "radius": RADIUS, "height": 1.2, "segments": [64, 1]})
    paths = [{"points": [[0.0, v / 2], [u, v / 2]], "profile": "v", "material": "groove"},
             {"points": [[0.05, v / 4], [u - 0.05, v / 4 + 0.05]], "profile": "band",
              "material": "ridge"}]
    paths += [{"points": [[x, 0.1 * v], [x, 0.9 * v]], "profile": "v", "material": "groove"}
              for x in np.arange(0.15, u, 0.35)]
    scene = scenes.oblique_crossing()
    scene["mesh"] = mesh
    scene["camera"] = {"eye": eye, "target": [0, 0, 0], "up": [0, 0, 1],
                       "projection": "perspective", "fov_y_deg": 40.0}
    scene["surface"]["profiles"] = {
        "v": {"points": [[-0.03, 0], [0, -0.03], [0.03, 0]]},
        "band": {"points": [[-0.04, 0], [-0.02, 0.03], [0.02, 0.03], [0.04, 0]]},
    }
    scene["surface"]["paths"] = [{**p, "points": [list(map(float, q)) for q in p["points"]]}
                                 for p in paths]
    return scene


def _planarity_bound(segments: int) -> float:
    """How far (texture units) a tangent-plane trace may land from the real surface's hit at
    COS_MIN: the real surface curves away from the tangent plane by L² / 2R over the L = SLAB /
    COS_MIN a ray runs in the slab, and a facet's chord lies R(1 − cos(π/n)) inside the circle."""
    run = SLAB / COS_MIN
    return run * run / (2 * RADIUS) + RADIUS * (1 - np.cos(np.pi / segments))


def _compare_curved(scene: dict[str, Any], width: int, height: int
                    ) -> tuple[dict[str, np.ndarray], Any, np.ndarray]:
    import mesh_truth

    truth = mesh_truth.trace(scene, width, height, step=1e-3)
    frame = groovers.render(scene, width, height, aovs=("color", "position"))
    d = np.abs(frame.position[..., :3] - truth["position"][..., :3])
    period = 2 * np.pi * RADIUS
    d[..., 0] = np.minimum(d[..., 0], period - d[..., 0])  # u wraps at the seam
    return truth, frame, d.max(axis=-1)


@pytest.mark.parametrize("kind", ["cylinder", "sphere"])
def test_curved_meshes_land_near_the_real_surface(kind: str) -> None:
    """Away from silhouettes, hits lie within the local-planarity bound of the real geometry's."""
    scene = _curved(kind, [2.0, -0.6, 0.5])
    truth, frame, d = _compare_curved(scene, 96, 72)
    hit = frame.position[..., 3] > 0
    compared = truth["hit"] & ~truth["cap"] & (truth["cos"] >= COS_MIN)
    assert compared.sum() > 500
    assert hit[compared].all(), "a pixel facing the camera must hit"
    bound = _planarity_bound(64)
    share = float((d[compared] <= bound).mean())
    assert share >= 0.99, f"{kind}: {share:.4f} of {compared.sum()} pixels within {bound:.2e}"


def test_a_groove_crosses_the_cylinders_seam() -> None:
    """The ring groove goes on across u = 0 (the +x side): no wall, no crack where the texture
    space's two ends meet. The camera looks straight at the seam."""
    scene = _curved("cylinder", [2.0, 0.0, 0.1])
    truth, frame, d = _compare_curved(scene, 96, 72)
    hit = frame.position[..., 3] > 0
    u = truth["position"][..., 0]
    period = 2 * np.pi * RADIUS
    near_seam = (truth["hit"] & ~truth["cap"] & (np.minimum(u, period - u) < 0.1)
                 & (truth["cos"] >= COS_MIN))
    in_ring = near_seam & (np.abs(truth["position"][..., 1] - 0.6) < 0.03)
    assert in_ring.sum() >= 10, "the ring must be seen at the seam"
    assert hit[near_seam].all()
    bound = _planarity_bound(64)
    assert (d[near_seam] <= bound).mean() >= 0.99
    assert (d[in_ring] <= bound).all(), f"the ring at the seam: up to {d[in_ring].max():.2e} off"


@pytest.mark.parametrize("kind", ["cylinder", "sphere"])
def test_the_outline_follows_the_real_one(kind: str) -> None:
    """Rays that leave the shell unmet are discarded (silhouettes, beyond the paper): the image's
    outline lies within the shell's width of the real geometry's, nowhere else differs in
    coverage, and protrusions stand out of the base outline."""
    scene = _curved(kind, [2.0, -0.6, 0.5])
    truth, frame, _ = _compare_curved(scene, 96, 72)
    hit = frame.position[..., 3] > 0
    real = truth["hit"]
    # The shell (0.03 above the base) seen 2.1 units away at 40° over 72 rows: ~1.1 pixels.
    pixel = 2 * np.linalg.norm([2.0, -0.6, 0.5]) * np.tan(np.radians(20)) / 72
    reach = int(np.ceil(0.03 / pixel)) + 1
    outline = np.zeros_like(real)
    for dy in range(-reach, reach + 1):
        for dx in range(-reach, reach + 1):
            outline |= np.roll(np.roll(real, dy, 0), dx, 1) != real
    differ = hit != real
    assert not (differ & ~outline).any(), f"{kind}: coverage differs away from the outline"
    # The raised band: pixels whose ray passes by the base mesh but meets the band.
    import groundtruth as gt
    import mesh_truth

    o, dirs = gt._camera_rays(scene["camera"], 96, 72)
    lo, _ = mesh_truth._bounds(scene["mesh"], o, dirs, RADIUS)
    misses_base = ~np.isfinite(lo).reshape(72, 96)
    assert (real & misses_base).sum() >= 5, "the real band stands out of the base outline"
    assert (hit & misses_base).sum() >= 5, "the rendered band stands out of the base outline"
