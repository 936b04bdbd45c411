"""Tests of the ground-truth tracer (tests/groundtruth.py) against hand-computed answers.

Every expectation below is derived by hand from docs/scene-format.md and docs/semantics.md for simple geometry: straight
paths along the axes, orthographic cameras whose rays are written out in closed form, and
profiles whose facets are easy planes.  Perturbations (/work/shared/DESIGN.md §8) are checked the same
way on straight paths with linear, poly and sine factors; at the end, two self-consistency checks
on scenes.PERTURBED (the features are seen; normals are the gradient of the traced positions).
"""

import math

import numpy as np
import pytest

import scenes
from groundtruth import discontinuity_mask, shade_hits, trace

# Material indices follow the listing order; the base ("stone") is deliberately not first.
MATERIALS = {
    "groove": {"diffuse": [0.2, 0.2, 0.2]},
    "stone": {"diffuse": [0.6, 0.6, 0.6]},
    "ridge": {"diffuse": [0.4, 0.3, 0.2]},
    "red": {"diffuse": [0.8, 0.1, 0.1]},
}
GROOVE, STONE, RIDGE, RED = 0, 1, 2, 3

SQUARE = {"points": [[-0.05, 0], [-0.05, -0.05], [0.05, -0.05], [0.05, 0]]}  # 0.1 wide, 0.05 deep


def make_scene(camera, paths=(), profiles=None, lights=(), shadows=True, **extra):
    """A scene v1 dict on the unit plane with base material "stone"."""
    scene = {
        "groovers_scene": 1,
        "camera": camera,
        "lights": list(lights),
        "mesh": {"type": "plane", "size": [1, 1]},
        "surface": {"base_material": "stone", "materials": MATERIALS,
                    "profiles": profiles or {}, "paths": list(paths)},
        "render": {"width": 8, "height": 8, "shadows": shadows},
    }
    scene.update(extra)
    return scene


def top_down(cx, cy, ortho_height):
    """Orthographic camera looking straight down at (cx, cy): right = +u, up' = +v, so pixel
    (i, j) sees u = cx + ndc_x·(W/H)·ortho_height/2, v = cy + ndc_y·ortho_height/2."""
    return {"eye": [cx, cy, 1.0], "target": [cx, cy, 0.0], "up": [0, 1, 0],
            "projection": "orthographic", "ortho_height": ortho_height}


def pixel_uv(cx, cy, ortho_height, W, H):
    """(u, v) grids seen by `top_down` pixel centres, shape (H, W)."""
    ndc_x = 2 * (np.arange(W) + 0.5) / W - 1
    ndc_y = 1 - 2 * (np.arange(H) + 0.5) / H
    U, V = np.meshgrid(cx + ndc_x * (W / H) * ortho_height / 2, cy + ndc_y * ortho_height / 2)
    return U, V


def aimed(point, direction, ortho_height=0.004):
    """Orthographic camera whose centre pixel ray (odd W, H) runs along `direction` through
    `point`, starting 1 unit before it."""
    p = np.asarray(point, float)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    return {"eye": (p - d).tolist(), "target": p.tolist(), "up": [0, 0, 1],
            "projection": "orthographic", "ortho_height": ortho_height}


def centre(aovs, key):
    a = aovs[key]
    return a[a.shape[0] // 2, a.shape[1] // 2]


def along_y(u, profile, material, **kw):
    """A path at u = const running in +v (its left, +x, is towards -u)."""
    return {"points": [[u, 0.05], [u, 0.95]], "profile": profile, "material": material, **kw}


def along_x(v, profile, material, **kw):
    """A path at v = const running in +u (its left, +x, is towards +v)."""
    return {"points": [[0.05, v], [0.95, v]], "profile": profile, "material": material, **kw}


# ---------------------------------------------------------------------------------------------


def test_bare_plane_top_down():
    W, H, oh = 8, 6, 0.6
    light = {"type": "directional", "to_light": [0, 0, 2]}
    a = trace(make_scene(top_down(0.5, 0.5, oh), lights=[light], ambient=[0.1, 0.1, 0.1]), W, H)
    U, V = pixel_uv(0.5, 0.5, oh, W, H)
    np.testing.assert_allclose(a["position"][..., 0], U, atol=1e-6)
    np.testing.assert_allclose(a["position"][..., 1], V, atol=1e-6)
    np.testing.assert_allclose(a["position"][..., 2], 0, atol=1e-7)
    assert (a["position"][..., 3] == 1).all()
    np.testing.assert_allclose(a["normal"], np.broadcast_to([0, 0, 1, 1], (H, W, 4)), atol=1e-7)
    assert (a["material"] == STONE).all()
    np.testing.assert_allclose(a["depth"], 1.0, atol=1e-6)
    assert a["lit"].shape == (H, W, 1) and a["lit"].all()
    # 0.1·0.6 + 0.6·1 = 0.66 linear -> sRGB 0.83229 -> floor(212.23 + 0.5) = 212.
    assert (a["color"][..., :3] == 212).all() and (a["color"][..., 3] == 255).all()


def test_perspective_rays_and_misses():
    cam = {"eye": [0.5, -0.5, 1.0], "target": [0.5, 0.5, 0.0], "projection": "perspective",
           "fov_y_deg": 40}
    a = trace(make_scene(cam), 5, 5)
    np.testing.assert_allclose(centre(a, "position")[:3], [0.5, 0.5, 0], atol=1e-7)
    assert centre(a, "depth") == pytest.approx(math.sqrt(2), abs=1e-6)
    # Every hit lies on z = 0 at the distance it reports from the eye.
    hit = a["material"] >= 0
    pos = a["position"][..., :3]
    np.testing.assert_allclose(pos[hit][:, 2], 0, atol=1e-7)
    np.testing.assert_allclose(np.linalg.norm(pos[hit] - [0.5, -0.5, 1.0], axis=1),
                               a["depth"][hit], rtol=1e-6)
    # The top row looks over the far edge: tan(20°) above the centre ray at the centre row...
    # the centre ray meets the plane at 45°, the top-row rays at 45° - 16° = 29°: v > 1, a miss.
    assert (~hit[0]).all() and hit[-1].all()
    assert (a["depth"][0] == np.inf).all() and (a["position"][0] == 0).all()
    assert (a["normal"][0] == 0).all() and (a["material"][0] == -1).all()


def test_v_groove_seen_straight_down():
    # Asymmetric V: x from -0.1 (u = 0.6) down to (0.04, -0.05) (u = 0.46), up to 0.1 (u = 0.4);
    # the path runs +v at u = 0.5, so lateral x = 0.5 - u.
    prof = {"v": {"points": [[-0.1, 0], [0.04, -0.05], [0.1, 0]], "facet_materials": [None, "red"]}}
    W, H, oh = 40, 4, 0.03
    a = trace(make_scene(top_down(0.5, 0.5, oh), [along_y(0.5, "v", "groove")], prof), W, H)
    U, _ = pixel_uv(0.5, 0.5, oh, W, H)
    x = 0.5 - U
    y = np.where(x < 0.04, -0.05 * (x + 0.1) / 0.14, -0.05 * (0.1 - x) / 0.06)
    y = np.where(np.abs(x) < 0.1, y, 0.0)
    np.testing.assert_allclose(a["position"][..., 2], y, atol=1e-9)
    n0 = np.array([-0.05, 0, 0.14]) / math.hypot(0.05, 0.14)  # 0.05·(-u) + 0.14·z
    n1 = np.array([0.05, 0, 0.06]) / math.hypot(0.05, 0.06)
    expect_n = np.where((np.abs(x) >= 0.1)[..., None], [0, 0, 1],
                        np.where((x < 0.04)[..., None], n0, n1))
    np.testing.assert_allclose(a["normal"][..., :3], expect_n, atol=1e-7)
    expect_m = np.where(np.abs(x) >= 0.1, STONE, np.where(x < 0.04, GROOVE, RED))
    np.testing.assert_array_equal(a["material"], expect_m)


@pytest.mark.parametrize("elevation_deg", [45.0, 60.0])
def test_square_groove_near_wall_hides_floor(elevation_deg):
    # Square groove u in [0.45, 0.55], floor h = -0.05, seen along f = (cos a, 0, -sin a).
    # Centre column, row j: the ray meets h = 0 at u0 = 0.5 + ndc_y·(oh/2)/sin a (from the
    # orthographic origin eye + ndc_y·(oh/2)·up' with up' = (sin a, 0, cos a)).  Inside the
    # opening it reaches the floor at u0 + 0.05·cot a unless that is past the far wall u = 0.55;
    # the floor over [0.45, 0.45 + 0.05·cot a) is hidden by the near wall.
    al = math.radians(elevation_deg)
    s, c = math.sin(al), math.cos(al)
    W, H = 3, 60
    oh = 2 * 0.125 * s  # u0 spans 0.5 ± 0.125
    cam = aimed([0.5, 0.5, 0.0], [c, 0, -s], ortho_height=oh)
    a = trace(make_scene(cam, [along_y(0.5, "sq", "groove")], {"sq": SQUARE}), W, H)
    ndc_y = 1 - 2 * (np.arange(H) + 0.5) / H
    u0 = 0.5 + ndc_y * (oh / 2) / s
    cot = c / s
    pos = a["position"][:, 1, :3]
    nrm = a["normal"][:, 1, :3]
    mat = a["material"][:, 1]
    hidden_end = 0.45 + 0.05 * cot
    floor_seen = []
    for j in range(H):
        if min(abs(u0[j] - b) for b in (0.45, 0.55, 0.55 - 0.05 * cot)) < 1e-6:
            continue
        if not 0.45 < u0[j] < 0.55:
            exp_p, exp_n, exp_m = [u0[j], 0.5, 0], [0, 0, 1], STONE
        elif u0[j] + 0.05 * cot < 0.55:
            exp_p, exp_n, exp_m = [u0[j] + 0.05 * cot, 0.5, -0.05], [0, 0, 1], GROOVE
            floor_seen.append(exp_p[0])
        else:
            exp_p, exp_n, exp_m = [0.55, 0.5, -(0.55 - u0[j]) / cot], [-1, 0, 0], GROOVE
        np.testing.assert_allclose(pos[j], exp_p, atol=1e-8)
        np.testing.assert_allclose(nrm[j], exp_n, atol=1e-7)
        assert mat[j] == exp_m
    assert min(floor_seen) >= hidden_end and len(floor_seen) >= 3


def test_ridge_crossed_by_groove_wedge():
    profiles = {"ridge": {"points": [[-0.05, 0], [-0.05, 0.04], [0.05, 0.04], [0.05, 0]]},
                "sq": {"points": [[-0.03, 0], [-0.03, -0.03], [0.03, -0.03], [0.03, 0]]}}
    paths = [along_x(0.5, "ridge", "ridge"), along_y(0.5, "sq", "groove")]
    # Straight down: the groove's wedge removes the ridge over the opening u in (0.47, 0.53).
    W, H, oh = 9, 9, 0.16
    a = trace(make_scene(top_down(0.5, 0.5, oh), paths, profiles), W, H)
    U, V = pixel_uv(0.5, 0.5, oh, W, H)
    in_groove = np.abs(U - 0.5) < 0.03
    on_ridge = (np.abs(V - 0.5) < 0.05) & ~in_groove
    np.testing.assert_allclose(a["position"][..., 2],
                               np.where(in_groove, -0.03, np.where(on_ridge, 0.04, 0)), atol=1e-9)
    np.testing.assert_array_equal(a["material"],
                                  np.where(in_groove, GROOVE, np.where(on_ridge, RIDGE, STONE)))
    # Looking along +u at 45° onto the far wedge wall u = 0.53: above h = 0 it is the wall the
    # wedge cuts through the ridge (ridge's material); below, the groove's own wall.
    for h, m in ((0.02, RIDGE), (-0.015, GROOVE)):
        a = trace(make_scene(aimed([0.53, 0.5, h], [1, 0, -1]), paths, profiles), 5, 5)
        np.testing.assert_allclose(centre(a, "position")[:3], [0.53, 0.5, h], atol=1e-9)
        np.testing.assert_allclose(centre(a, "normal")[:3], [-1, 0, 0], atol=1e-9)
        assert centre(a, "material") == m


def test_dovetail_undercut_at_grazing_angle():
    # Dovetail: opening u in (0.48, 0.52), floor u in (0.46, 0.54) at h = -0.04.  Its edge 0 runs
    # from (x, y) = (-0.02, 0) to (-0.04, -0.04), i.e. from u = 0.52 at h = 0 to u = 0.54 at
    # h = -0.04: the plane u = 0.52 - h/2, overhung by the base.  A ray at 15° elevation along +u
    # through the opening reaches it at (0.525, v, -0.01), under the overhang.
    profiles = {"dove": {"points": [[-0.02, 0], [-0.04, -0.04], [0.04, -0.04], [0.02, 0]],
                         "facet_materials": ["red", None, None]}}
    al = math.radians(15)
    cam = aimed([0.525, 0.5, -0.01], [math.cos(al), 0, -math.sin(al)], ortho_height=0.004)
    a = trace(make_scene(cam, [along_y(0.5, "dove", "groove")], profiles), 9, 9)
    np.testing.assert_allclose(centre(a, "position")[:3], [0.525, 0.5, -0.01], atol=1e-9)
    expect_n = np.array([-2, 0, -1]) / math.sqrt(5)  # faces the ray, into the groove, downwards
    pos = a["position"][..., :3].reshape(-1, 3)
    assert (a["material"] == RED).all()
    np.testing.assert_allclose(a["normal"][..., :3].reshape(-1, 3), np.tile(expect_n, (81, 1)),
                               atol=1e-7)
    np.testing.assert_allclose(pos[:, 0], 0.52 - pos[:, 2] / 2, atol=2e-7)  # on the plane (float32)
    assert (pos[:, 0] > 0.52).all() and (pos[:, 2] < 0).all()  # beneath the overhang


def test_butt_and_round_ends_of_a_square_groove():
    profiles = {"sq": {"points": [[-0.05, 0], [-0.05, -0.03], [0.05, -0.03], [0.05, 0]]}}
    W, H, oh = 33, 33, 0.16
    U, V = pixel_uv(0.7, 0.5, oh, W, H)
    r = np.hypot(U - 0.7, V - 0.5)
    body = (U <= 0.7) & (np.abs(V - 0.5) < 0.05)
    far = np.minimum(np.abs(np.abs(V - 0.5) - 0.05), np.where(U > 0.7, np.abs(r - 0.05), 1))
    for cap, inside in (("butt", body), ("round", body | (r < 0.05))):  # half-disc of radius 0.05
        path = {"points": [[0.3, 0.5], [0.7, 0.5]], "profile": "sq", "material": "groove",
                "cap": cap}
        a = trace(make_scene(top_down(0.7, 0.5, oh), [path], profiles), W, H)
        keep = (far > 1e-3) & (np.abs(U - 0.7) > 1e-3)
        np.testing.assert_allclose(a["position"][..., 2][keep], np.where(inside, -0.03, 0)[keep],
                                   atol=1e-9)
        # Looking along +u at 45° through (0.7, 0.5, -0.015): the butt wall u = 0.7 stops the
        # ray there; a round end lets it on to the cap's floor at (0.715, 0.5, -0.03).
        a = trace(make_scene(aimed([0.7, 0.5, -0.015], [1, 0, -1]), [path], profiles), 5, 5)
        if cap == "butt":
            np.testing.assert_allclose(centre(a, "position")[:3], [0.7, 0.5, -0.015], atol=1e-9)
            np.testing.assert_allclose(centre(a, "normal")[:3], [-1, 0, 0], atol=1e-9)
        else:
            np.testing.assert_allclose(centre(a, "position")[:3], [0.715, 0.5, -0.03], atol=1e-9)
            np.testing.assert_allclose(centre(a, "normal")[:3], [0, 0, 1], atol=1e-9)
        assert centre(a, "material") == GROOVE
    # The round end's wall is the half-cylinder r = 0.05: hit at 30° around it, normal -rho.
    p = [0.7 + 0.05 * math.cos(math.radians(30)), 0.5 + 0.05 * math.sin(math.radians(30)), -0.015]
    a = trace(make_scene(aimed(p, [1, 0, -1]), [path], profiles), 5, 5)
    np.testing.assert_allclose(centre(a, "position")[:3], p, atol=1e-9)
    np.testing.assert_allclose(centre(a, "normal")[:3],
                               [-math.cos(math.radians(30)), -math.sin(math.radians(30)), 0],
                               atol=1e-7)


def test_round_end_of_a_v_groove_is_a_cone():
    # V of half-width 0.05 and depth 0.03 ending at (0.7, 0.5): past the end, at distance r from
    # the end point, h = -0.03·(1 - r/0.05) and the normal is (-0.6·rho, 1) normalised.
    profiles = {"v": {"points": [[-0.05, 0], [0, -0.03], [0.05, 0]]}}
    path = {"points": [[0.3, 0.5], [0.7, 0.5]], "profile": "v", "material": "groove"}
    W, H, oh = 24, 24, 0.12
    a = trace(make_scene(top_down(0.7, 0.5, oh), [path], profiles), W, H)
    U, V = pixel_uv(0.7, 0.5, oh, W, H)
    r = np.hypot(U - 0.7, V - 0.5)
    sel = (U > 0.7) & (r > 0.002) & (r < 0.048)
    assert sel.sum() > 50
    np.testing.assert_allclose(a["position"][..., 2][sel], -0.03 * (1 - r[sel] / 0.05), atol=1e-9)
    rho = np.stack([(U - 0.7) / r, (V - 0.5) / r], axis=-1)[sel]
    n = np.column_stack([-0.6 * rho, np.ones(len(rho))]) / math.hypot(0.6, 1)
    np.testing.assert_allclose(a["normal"][..., :3][sel], n, atol=1e-7)
    assert (a["material"][sel] == GROOVE).all()
    outside = (r > 0.052) & (U > 0.7)
    np.testing.assert_allclose(a["position"][..., 2][outside], 0, atol=1e-9)


def test_t_junction_keeps_the_far_wall_whole():
    # Through groove along +u at v = 0.5 (walls v = 0.45, 0.55, floor -0.03).  The ending groove
    # (half-width 0.04, depth 0.05) runs +v at u = 0.5 and ends at (0.5, 0.52), inside the
    # through strip: it is clipped at the centreline v = 0.5 with no cap (a round cap would reach
    # v = 0.56 and cut the far wall).
    profiles = {"thru": {"points": [[-0.05, 0], [-0.05, -0.03], [0.05, -0.03], [0.05, 0]]},
                "end": {"points": [[-0.04, 0], [-0.04, -0.05], [0.04, -0.05], [0.04, 0]]}}
    paths = [{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "thru", "material": "groove"},
             {"points": [[0.5, 0.1], [0.5, 0.52]], "profile": "end", "material": "red"}]
    W, H, oh = 9, 45, 0.18  # u = 0.5 ± 0.016, v = 0.501 ± 0.09 in steps of 0.004
    a = trace(make_scene(top_down(0.5, 0.501, oh), paths, profiles), W, H)
    _, V = pixel_uv(0.5, 0.501, oh, W, H)
    expect = np.where(V < 0.5, -0.05, np.where(V < 0.55, -0.03, 0.0))
    np.testing.assert_allclose(a["position"][..., 2], expect, atol=1e-9)
    # Looking along +v at 45°: the far wall v = 0.55 is the through groove's, whole...
    a = trace(make_scene(aimed([0.5, 0.55, -0.015], [0, 1, -1]), paths, profiles), 5, 5)
    np.testing.assert_allclose(centre(a, "position")[:3], [0.5, 0.55, -0.015], atol=1e-9)
    np.testing.assert_allclose(centre(a, "normal")[:3], [0, -1, 0], atol=1e-9)
    assert centre(a, "material") == GROOVE
    # ...and below the through floor, the T-clip wall at v = 0.5 has the ending path's material.
    a = trace(make_scene(aimed([0.5, 0.5, -0.04], [0, 1, -1]), paths, profiles), 5, 5)
    np.testing.assert_allclose(centre(a, "position")[:3], [0.5, 0.5, -0.04], atol=1e-9)
    np.testing.assert_allclose(centre(a, "normal")[:3], [0, -1, 0], atol=1e-9)
    assert centre(a, "material") == RED


def test_mitred_corners_have_no_gap():
    profiles = {"sq": {"points": [[-0.05, 0], [-0.05, -0.03], [0.05, -0.03], [0.05, 0]]}}
    W, H, oh = 30, 30, 0.3  # u, v = 0.6 ± 0.15 in steps of 0.01
    U, V = pixel_uv(0.6, 0.3, oh, W, H)
    # An L through (0.6, 0.3) with butt caps: the mitre fills the outer corner square.
    L_path = {"points": [[0.2, 0.3], [0.6, 0.3], [0.6, 0.7]], "profile": "sq",
              "material": "groove", "cap": "butt"}
    a = trace(make_scene(top_down(0.6, 0.3, oh), [L_path], profiles), W, H)
    inside = (((U < 0.65) & (np.abs(V - 0.3) < 0.05))
              | ((np.abs(U - 0.6) < 0.05) & (V > 0.25)))
    np.testing.assert_allclose(a["position"][..., 2], np.where(inside, -0.03, 0), atol=1e-9)
    # The same corner from the two ends of one open path meeting there (a join of exactly two
    # coincident endpoints).
    loop = {"points": [[0.6, 0.3], [0.6, 0.9], [0.1, 0.9], [0.1, 0.3], [0.6, 0.3]],
            "profile": "sq", "material": "groove", "cap": "butt"}
    a = trace(make_scene(top_down(0.6, 0.3, oh), [loop], profiles), W, H)
    inside = (((U < 0.65) & (np.abs(V - 0.3) < 0.05))
              | ((np.abs(U - 0.6) < 0.05) & (V > 0.25)))
    np.testing.assert_allclose(a["position"][..., 2], np.where(inside, -0.03, 0), atol=1e-9)
    # A hairpin of interior angle atan(1/6) = 9.5° exceeds the mitre limit: two butt free
    # ends, so nothing lies beyond the vertex (a mitre would reach 0.05/sin(4.7°) = 0.6 past it).
    pin = {"points": [[0.2, 0.5], [0.8, 0.5], [0.2, 0.6]], "profile": "sq",
           "material": "groove", "cap": "butt"}
    a = trace(make_scene(top_down(0.8, 0.5, 0.005), [pin], profiles), 4, 1)
    # Pixels at u = 0.8 + (-0.0075, -0.0025, 0.0025, 0.0075), v = 0.5.
    np.testing.assert_allclose(a["position"][0, :, 2], [-0.03, -0.03, 0, 0], atol=1e-9)


def test_ridge_shadow_edge():
    # Ridge u in [0.45, 0.55], height 0.04.  Light towards (-1, 0, 1): the base point (u, 0) for
    # u > 0.55 is shadowed while its ray back to the light, reaching height u - 0.55 at the
    # ridge's face, is below 0.04: the shadow edge is u = 0.59.  For a point light at (0.3, 0.5,
    # 0.1) that ray is at height 0.1·(u - 0.55)/(u - 0.3) at the face, below 0.04 up to
    # u = 0.043/0.06 = 0.71667.
    profiles = {"ridge": {"points": [[-0.05, 0], [-0.05, 0.04], [0.05, 0.04], [0.05, 0]]}}
    lights = [{"type": "directional", "to_light": [-1, 0, 1]},
              {"type": "point", "position": [0.3, 0.5, 0.1]}]
    W, H, oh = 101, 3, 0.5 * 3 / 101  # u = 0.65 ± 0.25 in steps of 0.005
    scene = make_scene(top_down(0.65, 0.5, oh), [along_y(0.5, "ridge", "ridge")], profiles,
                       lights, ambient=[0.1, 0.1, 0.1])
    a = trace(scene, W, H)
    u = pixel_uv(0.65, 0.5, oh, W, H)[0][1]
    lit = a["lit"][1]
    on_ridge = np.abs(u - 0.5) < 0.05
    keep = np.min(np.abs(u[:, None] - [0.45, 0.55, 0.59, 0.71667]), axis=1) > 1e-3
    np.testing.assert_array_equal(lit[keep, 0], ((u <= 0.55) | (u > 0.59))[keep])
    np.testing.assert_array_equal(lit[keep, 1], (u < 0.45)[keep] | on_ridge[keep] | (u > 0.71667)[keep])
    # Shadowed by both: ambient only, 0.1·0.6 = 0.06 -> sRGB 0.2705 -> 69.
    assert (a["color"][1][keep & (u > 0.56) & (u < 0.58), :3] == 69).all()
    without = trace({**scene, "render": {"shadows": False}}, W, H)
    assert without["lit"][1][~on_ridge].all()


def test_srgb_encoding_of_known_colours():
    # Straight down with the light overhead: N·L = 1, so linear = intensity·diffuse (no
    # specular, ambient 0) = (0.5, 0.002, 1.2) -> sRGB 0.7354, 12.92·0.002, clamped 1.
    mats = {"a": {"diffuse": [0.25, 0.001, 0.6]},
            "b": {"diffuse": [0.25, 0.25, 0.25], "specular": [0.5, 0.5, 0.5], "shininess": 2}}
    scene = make_scene(top_down(0.5, 0.5, 2.0), lights=[{"type": "directional",
                                                           "to_light": [0, 0, 1], "intensity": 2}],
                       background=[0.5, 0.0, 0.2, 0.25])
    scene["surface"].update(materials=mats, base_material="a")
    a = trace(scene, 4, 4)  # the view spans [-0.5, 1.5]^2: the outer ring misses the plane
    np.testing.assert_array_equal(a["color"][1:3, 1:3], np.broadcast_to([188, 7, 255, 255], (2, 2, 4)))
    # Background: linear (0.5, 0, 0.2) through the curve -> (188, 0, 124); alpha 0.25 -> 64.
    np.testing.assert_array_equal(a["color"][0, 0], [188, 0, 124, 64])
    # Blinn-Phong: L = (0.6, 0, 0.8), V = (0, 0, 1), N·H = 1.8/sqrt(3.6) = 0.94868, squared 0.9:
    # 0.1·0.25 + 0.25·0.8 + 0.5·0.9 = 0.675 -> sRGB 0.84063 -> 214.
    scene["surface"]["base_material"] = "b"
    scene.update(ambient=[0.1, 0.1, 0.1], lights=[{"type": "directional", "to_light": [3, 0, 4]}])
    a = trace(scene, 4, 4)
    np.testing.assert_array_equal(a["color"][1:3, 1:3, :3], 214)


def test_proxy_rays_may_hit_bare_base_beyond_the_plane():
    # A ridge lifts the proxy to h_top = 0.04.  Looking along +u at 45° near the edge u = 1: a ray
    # crossing h = 0.04 at u = 0.99 enters and meets the bare base beyond at u = 1.03; one
    # crossing it at u = 1.01 misses.
    profiles = {"ridge": {"points": [[-0.05, 0], [-0.05, 0.04], [0.05, 0.04], [0.05, 0]]}}
    paths = [along_y(0.2, "ridge", "ridge")]
    a = trace(make_scene(aimed([1.03, 0.5, 0.0], [1, 0, -1]), paths, profiles), 5, 5)
    np.testing.assert_allclose(centre(a, "position")[:3], [1.03, 0.5, 0], atol=1e-9)
    assert centre(a, "material") == STONE
    a = trace(make_scene(aimed([1.05, 0.5, 0.0], [1, 0, -1]), paths, profiles), 5, 5)
    assert centre(a, "material") == -1 and centre(a, "depth") == np.inf


def test_discontinuity_mask_marks_walls_only():
    W, H, oh = 40, 4, 0.02  # u = 0.5 ± 0.1 in steps of 0.005
    a = trace(make_scene(top_down(0.5, 0.5, oh), [along_y(0.5, "sq", "stone")], {"sq": SQUARE}),
              W, H)
    m = discontinuity_mask(a)
    u = pixel_uv(0.5, 0.5, oh, W, H)[0][0]
    near_wall = np.min(np.abs(u[:, None] - [0.45, 0.55]), axis=1) < 0.01  # ~2 pixels
    np.testing.assert_array_equal(m[1], near_wall)
    # Same material and normal on both sides: only the depth jump (and the surface) tells.
    b = {k: v for k, v in a.items() if k != "surface_id"}
    np.testing.assert_array_equal(discontinuity_mask(b)[1], near_wall)


@pytest.mark.parametrize("name", ["low_sun_shadows", "grooves_low_sun", "perturbed_ridge_cut"])
def test_shade_hits_gives_the_tracers_own_hits_its_colours(name):
    # Told the tracer's own hits (rounded to f32, as a renderer's AOVs are), `shade_hits` shades
    # them as `trace` did: the same lights and shadow rays from (nearly) the same points. Only a
    # point within rounding of a shadow's edge may go the other way.
    scene = {**scenes.ALL, **scenes.PARTS, **scenes.PERTURBED}[name]()
    a = trace(scene, 96, 72)
    shaded, held = shade_hits(scene, a)
    hit = a["material"] >= 0
    assert held[hit].mean() > 0.999 and not held[~hit].any()
    same = np.all(shaded == a["color"][..., :3], axis=-1)
    assert same[held].mean() > 0.999


def test_shade_hits_holds_the_pixels_the_mask_leaves_out():
    # A thin wall is all edge pixels, so a wrong shade there hides from the masked comparison;
    # `shade_hits` checks every hit. Here every masked pixel of the tracer's own frame is made
    # 60 levels brighter, as a renderer lighting a wall its shadow rays should not reach would:
    # the pixels away from edges still agree, and the shading of the hits does not.
    scene = scenes.grooves_low_sun()
    a = trace(scene, 96, 72)
    mask = discontinuity_mask(a, radius=1)
    wrong = a["color"][..., :3].astype(int)
    wrong[mask] = np.minimum(wrong[mask] + 60, 255)
    # The wrong frame is what `shade_hits` is given, so that it cannot pass by echoing colours.
    shaded, held = shade_hits(scene, {**a, "color": wrong.astype(np.uint8)})
    same = np.all(np.abs(shaded.astype(int) - wrong) <= 2, axis=-1)
    assert np.all(same[held & ~mask])
    assert (held & mask).sum() > 0.1 * held.sum()
    assert not np.any(same[held & mask & (a["color"][..., :3].max(axis=-1) < 190)])


# ---------------------------------------------------------------------------------------------
# Perturbations (DESIGN §8): a path's width and depth factors of its arc-length parameter s.
# Along a straight path of length L from its first point, s = t / L at distance t; the profile is
# scaled (x, y) -> (width(s)·x, depth(s)·y).

V_PROFILE = {"points": [[-0.05, 0], [0, -0.04], [0.05, 0]]}  # half-width 0.05, depth 0.04


def straight(profile, perturb, material="groove", cap="butt", points=((0.1, 0.5), (0.9, 0.5))):
    """A path along +u from (0.1, 0.5) to (0.9, 0.5) by default: s = (u - 0.1) / 0.8, its left
    (+x) towards +v."""
    return {"points": [list(p) for p in points], "profile": profile, "material": material,
            "cap": cap, "perturb": perturb}


@pytest.mark.parametrize("depth, fn", [
    ({"linear": [1, 0.5]}, lambda s: 1 - 0.5 * s),
    ({"linear": [1.5, 0.5]}, lambda s: 1.5 - s),  # deeper than the unscaled profile: the slab
    ({"poly": [1, 0, -0.5]}, lambda s: 1 - 0.5 * s * s),
    ({"sine": {"mean": 0.75, "amplitude": 0.25, "periods": 1.5, "phase": 1.0}},
     lambda s: 0.75 + 0.25 * np.sin(3 * np.pi * s + 1.0)),
])
def test_v_groove_floor_follows_the_depth_factor(depth, fn):
    # Straight down on the V's bottom line v = 0.5 at u = 0.18, 0.34, 0.5, 0.66, 0.82, i.e.
    # s = 0.1, 0.3, 0.5, 0.7, 0.9: the floor lies at depth(s)·y_min = -0.04·depth(s).
    a = trace(make_scene(top_down(0.5, 0.5, 0.16), [straight("v", {"depth": depth})],
                         {"v": V_PROFILE}), 5, 1)
    s = np.array([0.1, 0.3, 0.5, 0.7, 0.9])
    np.testing.assert_allclose(a["position"][0, :, :3],
                               np.column_stack([0.1 + 0.8 * s, np.full(5, 0.5), -0.04 * fn(s)]),
                               atol=1e-9)
    assert (a["material"] == GROOVE).all()


def test_v_groove_with_depth_taper_seen_straight_down():
    # Depth 1 -> 0.5: the facets are h = -0.8·D·(0.05 - |v - 0.5|) with D = 1 - 0.625·(u - 0.1);
    # their normal (-dh/du, -dh/dv, 1) = (-0.5·(0.05 - |lat|), -0.8·D·sign(lat), 1) tilts along
    # the path (the unperturbed facet's has no u component).  H even: no pixel on the bottom line.
    W, H, oh = 40, 40, 0.1
    a = trace(make_scene(top_down(0.5, 0.5, oh), [straight("v", {"depth": {"linear": [1, 0.5]}})],
                         {"v": V_PROFILE}), W, H)
    U, V = pixel_uv(0.5, 0.5, oh, W, H)
    lat = V - 0.5
    D = 1 - 0.625 * (U - 0.1)
    inside = np.abs(lat) < 0.05
    np.testing.assert_allclose(a["position"][..., 2],
                               np.where(inside, -0.8 * D * (0.05 - np.abs(lat)), 0), atol=1e-9)
    n = np.stack([-0.5 * (0.05 - np.abs(lat)), -0.8 * D * np.sign(lat), np.ones_like(lat)], -1)
    n = np.where(inside[..., None], n / np.linalg.norm(n, axis=-1, keepdims=True), [0, 0, 1])
    np.testing.assert_allclose(a["normal"][..., :3], n, atol=1e-7)
    assert np.abs(a["normal"][..., 0][inside]).min() > 1e-4
    assert not a["unresolved"].any()


def test_width_factor_sets_the_groove_width_and_tilts_its_walls():
    # Square groove (half-width 0.05) with width 1 -> 0.5: walls at v = 0.5 ± 0.05·W(s),
    # W = 1 - 0.625·(u - 0.1).
    path = straight("sq", {"width": {"linear": [1, 0.5]}})
    W, H, oh = 30, 30, 0.12
    for cx in (0.2, 0.8):
        a = trace(make_scene(top_down(cx, 0.5, oh), [path], {"sq": SQUARE}), W, H)
        U, V = pixel_uv(cx, 0.5, oh, W, H)
        half = 0.05 * (1 - 0.625 * (np.clip(U, 0.1, 0.9) - 0.1))
        inside = (np.abs(V - 0.5) < half) & (U > 0.1) & (U < 0.9)
        keep = ((np.abs(np.abs(V - 0.5) - half) > 1e-3) & (np.abs(U - 0.1) > 1e-3)
                & (np.abs(U - 0.9) > 1e-3))
        np.testing.assert_allclose(a["position"][..., 2][keep], np.where(inside, -0.05, 0)[keep],
                                   atol=1e-9)
    # The left wall v = 0.5 + 0.05·W(t): gradient of lat - 0.05·W(t) is (-0.05·dW/dt, 1) =
    # (0.03125, 1) in (u, v).  At u = 0.5, W = 0.75: the wall is at v = 0.5375.
    a = trace(make_scene(aimed([0.5, 0.5375, -0.02], [0, 1, -1]), [path], {"sq": SQUARE}), 5, 5)
    np.testing.assert_allclose(centre(a, "position")[:3], [0.5, 0.5375, -0.02], atol=1e-9)
    np.testing.assert_allclose(centre(a, "normal")[:3],
                               -np.array([0.03125, 1, 0]) / math.hypot(0.03125, 1), atol=1e-7)
    assert centre(a, "material") == GROOVE


def test_sine_width_at_known_s():
    # width = 0.75 + 0.25·sin(2π·2·s) (phase defaults to 0): 1 at s = 0.125 (u = 0.2), 0.75 at
    # s = 0.25 (u = 0.3), 0.5 at s = 0.375 (u = 0.4).  One column straight down at each u.
    path = straight("sq", {"width": {"sine": {"mean": 0.75, "amplitude": 0.25, "periods": 2}}})
    H, oh = 50, 0.2
    for u, w in ((0.2, 1.0), (0.3, 0.75), (0.4, 0.5)):
        a = trace(make_scene(top_down(u, 0.5, oh), [path], {"sq": SQUARE}), 1, H)
        V = pixel_uv(u, 0.5, oh, 1, H)[1][:, 0]
        keep = np.abs(np.abs(V - 0.5) - 0.05 * w) > 1e-3
        np.testing.assert_allclose(a["position"][:, 0, 2][keep],
                                   np.where(np.abs(V - 0.5) < 0.05 * w, -0.05, 0)[keep], atol=1e-9)


def test_round_cap_revolves_the_profile_scaled_at_its_end():
    # V with width and depth 1 -> 0.5 ending at (0.7, 0.5): the cone past the end has radius
    # 0.025 and depth 0.02, h = -0.02 + 0.8·r, normal (-0.8·rho, 1) normalised.
    path = straight("v", {"width": {"linear": [1, 0.5]}, "depth": {"linear": [1, 0.5]}},
                    cap="round", points=((0.3, 0.5), (0.7, 0.5)))
    W, H, oh = 24, 24, 0.06
    a = trace(make_scene(top_down(0.7, 0.5, oh), [path], {"v": V_PROFILE}), W, H)
    U, V = pixel_uv(0.7, 0.5, oh, W, H)
    r = np.hypot(U - 0.7, V - 0.5)
    sel = (U > 0.7) & (r > 0.001) & (r < 0.024)
    assert sel.sum() > 30
    np.testing.assert_allclose(a["position"][..., 2][sel], -0.02 + 0.8 * r[sel], atol=1e-9)
    rho = np.stack([(U - 0.7) / r, (V - 0.5) / r], axis=-1)[sel]
    n = np.column_stack([-0.8 * rho, np.ones(len(rho))]) / math.hypot(0.8, 1)
    np.testing.assert_allclose(a["normal"][..., :3][sel], n, atol=1e-7)
    far = (U > 0.7) & (r > 0.026)
    np.testing.assert_allclose(a["position"][..., 2][far], 0, atol=1e-9)


def test_crack_tapers_to_nothing_without_a_cap():
    # Square groove with width 1 -> 0 from (0.3, 0.5) to (0.7, 0.5): half-width 0.125·(0.7 - u);
    # at its end the factor is 0, so a round cap is no cap at all (the same as butt); its start
    # keeps a round cap of radius 0.05.
    W, H, oh = 33, 33, 0.16
    U, V = pixel_uv(0.7, 0.5, oh, W, H)
    half = 0.125 * (0.7 - U)
    inside = (U < 0.7) & (np.abs(V - 0.5) < half)
    out = {}
    for cap in ("round", "butt"):
        path = straight("sq", {"width": {"linear": [1, 0]}}, cap=cap, points=((0.3, 0.5), (0.7, 0.5)))
        a = out[cap] = trace(make_scene(top_down(0.7, 0.5, oh), [path], {"sq": SQUARE}), W, H)
        keep = (np.abs(np.abs(V - 0.5) - half) > 1e-3) & ~a["unresolved"]
        np.testing.assert_allclose(a["position"][..., 2][keep], np.where(inside, -0.05, 0)[keep],
                                   atol=1e-9)
        assert keep[inside].sum() > 20
        # Beyond the tip nothing, and the tip region is marked "unresolved" (a feature thinner
        # than the sample step allows), only there, and the discontinuity mask covers it.
        np.testing.assert_allclose(a["position"][..., 2][U > 0.701], 0, atol=1e-9)
        un = a["unresolved"]
        assert un.any() and (U[un] > 0.62).all() and (np.abs(V[un] - 0.5) < 0.012).all()
        assert discontinuity_mask(a)[un].all()
        # The start: straight down just before it, a round cap (W = 1) or nothing (butt).
        b = trace(make_scene(top_down(0.28, 0.5, 0.004), [path], {"sq": SQUARE}), 1, 1)
        assert b["position"][0, 0, 2] == pytest.approx(-0.05 if cap == "round" else 0, abs=1e-9)
    for key in ("position", "normal", "material"):
        np.testing.assert_array_equal(out["round"][key], out["butt"][key])
    # Classification itself: at u = 0.69 (half-width 0.00125) a point on the centreline below
    # h = 0 is air, one 0.002 off it solid; at the tip and past it (where a round cap would be
    # if the factor were not 0) the segment is NONE: solid below h = 0.
    from groundtruth import _Surface

    path = straight("sq", {"width": {"linear": [1, 0]}}, cap="round", points=((0.3, 0.5), (0.7, 0.5)))
    surf = _Surface(make_scene(top_down(0.5, 0.5, 1), [path], {"sq": SQUARE}))
    X = np.array([[0.69, 0.5, -0.01], [0.69, 0.502, -0.01], [0.7, 0.5, -0.01], [0.701, 0.5, -0.01],
                  [0.72, 0.5, -0.01]])
    np.testing.assert_array_equal(surf.solid(X), [False, True, True, True, True])


def test_ridge_height_follows_the_depth_factor():
    # A protrusion scales too: a square ridge (h = 0.04) with depth 0.5 -> 1.5 has its top at
    # 0.04·(0.5 + s), and the proxy is lifted to the largest, 0.06.
    ridge = {"points": [[-0.05, 0], [-0.05, 0.04], [0.05, 0.04], [0.05, 0]]}
    a = trace(make_scene(top_down(0.5, 0.5, 0.16), [straight("r", {"depth": {"linear": [0.5, 1.5]}},
                                                             "ridge")], {"r": ridge}), 5, 1)
    s = np.array([0.1, 0.3, 0.5, 0.7, 0.9])
    np.testing.assert_allclose(a["position"][0, :, 2], 0.04 * (0.5 + s), atol=1e-9)
    assert (a["material"] == RIDGE).all()
    np.testing.assert_allclose(a["depth"][0], 1 - 0.04 * (0.5 + s), atol=1e-6)


def test_closed_path_has_a_wall_where_s_meets_1_and_0():
    # Closed loop starting mid-side at (0.5, 0.2) (total length 2.4), depth 1 -> 0.5: at the
    # first point the last segment (s -> 1, floor -0.025) meets the first (s = 0, floor -0.05)
    # across the straight join's mitre plane u = 0.5.
    path = {"points": [[0.5, 0.2], [0.8, 0.2], [0.8, 0.8], [0.2, 0.8], [0.2, 0.2]], "closed": True,
            "profile": "sq", "material": "groove", "perturb": {"depth": {"linear": [1, 0.5]}}}
    scene = lambda cam: make_scene(cam, [path], {"sq": SQUARE})  # noqa: E731
    a = trace(scene(top_down(0.5, 0.2, 0.01)), 20, 1)  # u = 0.405 ... 0.595
    u = pixel_uv(0.5, 0.2, 0.01, 20, 1)[0][0]
    s = np.where(u > 0.5, (u - 0.5) / 2.4, (1.9 + u) / 2.4)
    np.testing.assert_allclose(a["position"][0, :, 2], -0.05 * (1 - 0.5 * s), atol=1e-9)
    # Looking along -u at 45°: below the shallow floor the wall u = 0.5 (normal +u, the path's
    # material) stops the ray...
    a = trace(scene(aimed([0.5, 0.2, -0.04], [-1, 0, -1])), 5, 5)
    np.testing.assert_allclose(centre(a, "position")[:3], [0.5, 0.2, -0.04], atol=1e-9)
    np.testing.assert_allclose(centre(a, "normal")[:3], [1, 0, 0], atol=1e-9)
    assert centre(a, "material") == GROOVE
    # ...above it the ray passes on to the shallow floor h = -0.05·(0.5 + x/4.8) at u = 0.5 - x:
    # -0.02 - x = -0.025 - 0.05·x/4.8 gives x = 0.005 / (1 - 0.05/4.8); the floor's normal is
    # (-0.05·0.5/2.4, 0, 1) normalised.
    x = 0.005 / (1 - 0.05 / 4.8)
    a = trace(scene(aimed([0.5, 0.2, -0.02], [-1, 0, -1])), 5, 5)
    np.testing.assert_allclose(centre(a, "position")[:3], [0.5 - x, 0.2, -0.02 - x], atol=1e-9)
    np.testing.assert_allclose(centre(a, "normal")[:3],
                               np.array([-0.05 / 4.8, 0, 1]) / math.hypot(0.05 / 4.8, 1), atol=1e-7)


def test_groove_wedge_through_a_ridge_follows_the_width_factor():
    # Ridge along +v at u = 0.5 (u in [0.45, 0.55], h = 0.04); a square groove (half-width 0.03,
    # depth 0.03) along +u with width 1 -> 0.5 crosses it: its left wall and the wedge above it
    # are v = 0.5 + 0.03·W(t), W = 1 - 0.625·(u - 0.1), 0.5225 at u = 0.5, with gradient
    # (-0.03·dW/dt, 1) = (0.01875, 1).  Above h = 0 the wedge's wall through the ridge (ridge
    # material), below it the groove's own wall.
    profiles = {"ridge": {"points": [[-0.05, 0], [-0.05, 0.04], [0.05, 0.04], [0.05, 0]]},
                "sq": {"points": [[-0.03, 0], [-0.03, -0.03], [0.03, -0.03], [0.03, 0]]}}
    paths = [along_y(0.5, "ridge", "ridge"), straight("sq", {"width": {"linear": [1, 0.5]}})]
    expect_n = -np.array([0.01875, 1, 0]) / math.hypot(0.01875, 1)
    for h, m in ((0.02, RIDGE), (-0.015, GROOVE)):
        # Steeply (1 along v for 2 down), so that the ray enters through the wedge's opening.
        a = trace(make_scene(aimed([0.5, 0.5225, h], [0, 1, -2]), paths, profiles), 5, 5)
        np.testing.assert_allclose(centre(a, "position")[:3], [0.5, 0.5225, h], atol=1e-9)
        np.testing.assert_allclose(centre(a, "normal")[:3], expect_n, atol=1e-7)
        assert centre(a, "material") == m


def test_t_junction_uses_the_largest_width_factor():
    # Through groove with width 0.2 -> 1 (strip ±0.05·W_max = ±0.05); at u = 0.3 (s = 0.25) its
    # half-width is only 0.02.  An ending groove (half-width 0.01, depth 0.03) along +v at
    # u = 0.3 ends at v = 0.53: outside the local width but inside the strip, so it is clipped at
    # the centreline v = 0.5 with no cap (as a free end it would reach v = 0.54).
    profiles = {"sq": SQUARE, "end": {"points": [[-0.01, 0], [-0.01, -0.03], [0.01, -0.03], [0.01, 0]]}}
    paths = [straight("sq", {"width": {"linear": [0.2, 1]}}),
             {"points": [[0.3, 0.1], [0.3, 0.53]], "profile": "end", "material": "red"}]
    H, oh = 40, 0.2  # v = 0.5 ± 0.1 in steps of 0.005
    a = trace(make_scene(top_down(0.3, 0.5, oh), paths, profiles), 1, H)
    V = pixel_uv(0.3, 0.5, oh, 1, H)[1][:, 0]
    expect = np.where(V < 0.48, -0.03, np.where(V < 0.52, -0.05, 0.0))
    np.testing.assert_allclose(a["position"][:, 0, 2], expect, atol=1e-9)
    np.testing.assert_array_equal(a["material"][:, 0],
                                  np.where(V < 0.48, RED, np.where(V < 0.52, GROOVE, STONE)))


@pytest.mark.parametrize("zero", [{"width": {"linear": [0, 0]}},
                                  {"depth": {"sine": {"mean": 0, "amplitude": 0, "periods": 3}}},
                                  {"width": {"poly": [0, 0]}, "depth": {"linear": [1, 2]}}])
def test_path_with_a_zero_factor_everywhere_is_not_there(zero):
    # A through groove whose factor is 0 all along is as if it were not in the file: the groove
    # ending inside its (unscaled) strip keeps its round cap (radius 0.05 about (0.5, 0.52)).
    paths = [along_x(0.5, "sq", "groove", perturb=zero),
             {"points": [[0.5, 0.1], [0.5, 0.52]], "profile": "sq", "material": "red"}]
    cam = top_down(0.5, 0.52, 0.2)
    a = trace(make_scene(cam, paths, {"sq": SQUARE}), 16, 16)
    b = trace(make_scene(cam, paths[1:], {"sq": SQUARE}), 16, 16)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    c = trace(make_scene(top_down(0.5, 0.56, 0.004), paths, {"sq": SQUARE}), 1, 1)
    assert c["position"][0, 0, 2] == pytest.approx(-0.05, abs=1e-9) and c["material"][0, 0] == RED


def test_empty_perturb_is_no_perturbation():
    cam = {"eye": [0.5, -0.3, 0.6], "target": [0.5, 0.5, 0], "projection": "perspective",
           "fov_y_deg": 40}
    light = {"type": "directional", "to_light": [0.3, -0.4, 0.8]}
    plain = [along_x(0.5, "v", "groove"), along_y(0.4, "v", "groove")]
    empty = [{**p, "perturb": {}} for p in plain]
    a = trace(make_scene(cam, plain, {"v": V_PROFILE}, [light]), 24, 18)
    b = trace(make_scene(cam, empty, {"v": V_PROFILE}, [light]), 24, 18)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


@pytest.mark.parametrize("spec, lo, hi", [
    ({"linear": [0.3, 1.2]}, 0.3, 1.2),
    ({"sine": {"mean": 1, "amplitude": -0.5, "periods": 2.5}}, 0.5, 1.5),  # a full period: m ± |a|
    ({"sine": {"mean": 1, "amplitude": 0.5, "periods": 0.25}}, 1.0, 1.5),  # sin on [0, π/2]
    ({"sine": {"mean": 1, "amplitude": 0.5, "periods": 0.5, "phase": 0.5}},
     1 + 0.5 * math.sin(math.pi + 0.5), 1.5),  # sin on [0.5, π + 0.5]: 1 at π/2, min at the end
    ({"poly": [0, 4, -4]}, 0.0, 1.0),  # 4s(1 - s): 1 at s = 1/2
    ({"poly": [0.5]}, 0.5, 0.5),
    ({"poly": [1, -3, 3.2, 0, -1]}, None, None),  # brute force below
])
def test_factor_extremes(spec, lo, hi):
    from groundtruth import _Factor

    f = _Factor(spec, "test")
    s = np.linspace(0, 1, 200001)
    v = f(s)
    lo = v.min() if lo is None else lo
    hi = v.max() if hi is None else hi
    assert f.lo == pytest.approx(lo, abs=1e-9) and f.hi == pytest.approx(hi, abs=1e-9)
    # The derivative is the function's.
    np.testing.assert_allclose(f.deriv(s[1:-1]), (v[2:] - v[:-2]) / (s[2] - s[0]), atol=1e-6)


@pytest.mark.parametrize("name", sorted(scenes.PERTURBED))
def test_perturbed_scenes_show_what_they_claim(name):
    # The renderer comparisons on scenes.PERTURBED would be hollow if the features were not seen
    # or most of the image were excluded (the thresholds of test_against_groundtruth.py).
    from groundtruth import _Surface

    assert name not in scenes.ALL
    scene = scenes.PERTURBED[name]()
    assert any(p.get("perturb") for p in scene["surface"]["paths"])
    a = trace(scene)
    hit = a["material"] >= 0
    keep = ~discontinuity_mask(a)
    assert hit.mean() > 0.3 and keep.mean() > 0.5
    assert (keep & hit & (a["surface_id"] != 0)).sum() >= 100
    surf = _Surface(scene)
    if name == "closed_loop_step":
        # The wall where s = 1 meets s = 0: the first segment's start or the last one's end.
        first, last = 0, 3
        assert np.isin(a["surface_id"], [100 + 100 * first + 90, 100 + 100 * last + 91]).sum() >= 5
    if name == "perturbed_t_junction":
        # The V ends 0.029 off the through groove's centreline, where its half-width is only
        # 0.04·(0.65 + 0.35·sin(4π·0.325)) = 0.0148, but inside its strip ±0.04·W_max = ±0.04.
        assert [s.ends[1].kind for s in surf.segments] == ["round", "tclip", "tclip"]
    if name == "crack_tips":
        assert a["unresolved"].any() and a["unresolved"].mean() < 0.01


@pytest.mark.parametrize("name, cx, cy", [("perturbed_ridge_cut", 0.5, 0.5),
                                          ("closed_loop_step", 0.67, 0.75),
                                          ("sine_width_top_down", 0.5, 0.72),
                                          ("taper_round_caps", 0.5, 0.4)])
def test_perturbed_normals_are_the_gradient_of_the_positions(name, cx, cy):
    # Seen straight down, wherever a pixel's 3 x 3 neighbourhood sees one surface (one surface
    # id: a crease where an end's s takes over, at t = 0 or L, has an id of its own), the normal
    # is the cross product of the central differences of the positions (to their float32
    # precision): the curved surfaces' normals include the change along the path.
    scene = scenes.PERTURBED[name]()
    scene["camera"] = top_down(cx, cy, 0.15)
    N = 100
    a = trace(scene, N, N)
    P = a["position"][..., :3].astype(float)
    du = P[1:-1, 2:] - P[1:-1, :-2]
    dv = P[:-2, 1:-1] - P[2:, 1:-1]
    fd = np.cross(du, dv)
    sid = a["surface_id"]
    same = sid[1:-1, 1:-1] > 0
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            same &= sid[1 + dy:N - 1 + dy, 1 + dx:N - 1 + dx] == sid[1:-1, 1:-1]
    assert same.sum() > 1000
    fd = fd[same] / np.linalg.norm(fd[same], axis=-1, keepdims=True)
    n = a["normal"][1:-1, 1:-1, :3][same]
    np.testing.assert_allclose(fd, n, atol=2e-3)
    assert np.abs(n[:, :2]).max() > 0.1  # curved, tilted surfaces were seen
