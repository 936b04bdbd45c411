"""Scenes the render tests compare against the ground-truth tracer (docs/testing.md).

Each is a scene v1 dict on the unit plane, chosen to exercise one part of docs/semantics.md: oblique and
grazing views, an orthographic top-down view, crossings, protrusions, undercuts and shadows.
Free ends are "butt" and placed where they are seen, since round caps are not rendered yet.
"""

from __future__ import annotations

import copy
import math
from typing import Any

MATERIALS = {
    "stone": {"diffuse": [0.6, 0.55, 0.5], "specular": [0.1, 0.1, 0.1], "shininess": 16},
    "groove": {"diffuse": [0.25, 0.2, 0.16], "specular": [0.3, 0.3, 0.3], "shininess": 64},
    "ridge": {"diffuse": [0.3, 0.45, 0.6], "specular": [0.2, 0.2, 0.2], "shininess": 8},
}

PROFILES = {
    "v": {"points": [[-0.05, 0], [0, -0.04], [0.05, 0]]},
    "v_shallow": {"points": [[-0.04, 0], [0, -0.015], [0.04, 0]]},
    "square": {"points": [[-0.04, 0], [-0.04, -0.05], [0.04, -0.05], [0.04, 0]]},
    "ridge": {"points": [[-0.06, 0], [-0.02, 0.04], [0.02, 0.04], [0.06, 0]]},
    "dovetail": {"points": [[-0.03, 0], [-0.06, -0.05], [0.06, -0.05], [0.03, 0]]},
}


def _scene(camera: dict[str, Any], paths: list[dict[str, Any]], **extra: Any) -> dict[str, Any]:
    scene: dict[str, Any] = {
        "groovers_scene": 1,
        "camera": camera,
        "lights": [
            {"type": "directional", "to_light": [0.3, -0.5, 0.8], "intensity": 0.9},
            {"type": "point", "position": [0.2, 0.3, 0.6], "color": [1, 0.9, 0.8], "intensity": 0.2},
        ],
        "ambient": [0.1, 0.1, 0.1],
        "background": [0.05, 0.05, 0.08, 1.0],
        "mesh": {"type": "plane", "size": [1, 1]},
        "surface": {
            "base_material": "stone",
            "materials": copy.deepcopy(MATERIALS),
            "profiles": copy.deepcopy(PROFILES),
            "paths": paths,
        },
        "render": {"width": 192, "height": 144, "shadows": True},
    }
    for key, value in extra.items():
        scene[key] = value
    return scene


def _persp(eye: list[float], target: list[float], fov: float = 40.0) -> dict[str, Any]:
    return {"eye": eye, "target": target, "up": [0, 0, 1], "projection": "perspective", "fov_y_deg": fov}


def _path(points: list[list[float]], profile: str, material: str = "groove", **kw: Any) -> dict[str, Any]:
    return {"points": points, "profile": profile, "material": material, "cap": "butt", **kw}


def oblique_crossing() -> dict[str, Any]:
    """Two V grooves of different depths crossing, seen obliquely."""
    return _scene(
        _persp([0.5, -0.5, 0.9], [0.5, 0.5, 0.0]),
        [_path([[0.05, 0.3], [0.95, 0.7]], "v"), _path([[0.2, 0.9], [0.8, 0.1]], "v_shallow")],
    )


def grazing_square() -> dict[str, Any]:
    """A square groove and a bent one seen at a grazing angle: walls hide the floor."""
    return _scene(
        _persp([0.45, 0.15, 0.1], [0.55, 0.6, -0.02], fov=40.0),
        [
            _path([[0.05, 0.45], [0.95, 0.55]], "square"),
            _path([[0.2, 0.75], [0.5, 0.95], [0.85, 0.7]], "v"),
        ],
    )


def ortho_top_down() -> dict[str, Any]:
    """Orthographic view straight down on a mitred polyline, a closed path and a crossing."""
    return _scene(
        {"eye": [0.5, 0.5, 2.0], "target": [0.5, 0.5, 0.0], "up": [0, 1, 0],
         "projection": "orthographic", "ortho_height": 1.05},
        [
            _path([[0.1, 0.15], [0.5, 0.45], [0.9, 0.2]], "v"),
            _path([[0.15, 0.6], [0.45, 0.6], [0.45, 0.9], [0.15, 0.9]], "square", closed=True),
            _path([[0.6, 0.55], [0.9, 0.95]], "v_shallow"),
        ],
    )


def ridge_cut_by_groove() -> dict[str, Any]:
    """A protruding ridge crossed by a groove: the groove's wedge cuts through the ridge."""
    return _scene(
        _persp([0.9, -0.3, 0.7], [0.5, 0.5, 0.0]),
        [_path([[0.1, 0.5], [0.9, 0.5]], "ridge", "ridge"), _path([[0.5, 0.05], [0.5, 0.95]], "v")],
    )


def dovetail_grazing() -> dict[str, Any]:
    """An undercut (dovetail) groove seen at a grazing angle along and across it."""
    return _scene(
        _persp([0.15, -0.3, 0.15], [0.55, 0.6, 0.0], fov=35.0),
        [_path([[0.05, 0.5], [0.95, 0.6]], "dovetail"), _path([[0.6, 0.1], [0.7, 0.95]], "dovetail")],
    )


def low_sun_shadows() -> dict[str, Any]:
    """A ridge and a square groove under a low light: shadows on the base and inside the groove."""
    scene = _scene(
        _persp([0.5, -0.4, 0.8], [0.5, 0.5, 0.0]),
        [_path([[0.1, 0.3], [0.9, 0.35]], "ridge", "ridge"), _path([[0.15, 0.7], [0.85, 0.65]], "square")],
    )
    scene["lights"] = [{"type": "directional", "to_light": [0.1, 0.6, 0.35], "intensity": 1.0},
                       {"type": "point", "position": [0.9, 0.9, 0.15], "intensity": 0.05}]
    return scene


def ortho_oblique_mixed() -> dict[str, Any]:
    """An oblique orthographic view of grooves, a ridge and a dovetail together."""
    return _scene(
        {"eye": [1.2, -0.4, 0.9], "target": [0.5, 0.5, 0.0], "up": [0, 0, 1],
         "projection": "orthographic", "ortho_height": 1.1},
        [
            _path([[0.1, 0.2], [0.9, 0.3]], "ridge", "ridge"),
            _path([[0.3, 0.05], [0.35, 0.95]], "v"),
            _path([[0.1, 0.75], [0.5, 0.55], [0.9, 0.8]], "dovetail"),
        ],
    )


def grooves_low_sun() -> dict[str, Any]:
    """Grooves only, under a light low across them, seen close over a wide W (two valleys with a
    peak between them below the base, so R is not convex): on the near valley's lit wall some
    shadow rays leave through the mouth, which the renderer decides without tracing them
    (docs/performance.md "Shadow rays that leave a groove through its mouth"), and some would
    reach the mouth but meet the peak on their way, which it must trace. A renderer that took the
    second for the first (its edge test left out) colours about 4 % of the compared pixels
    wrongly."""
    scene = _scene(
        _persp([0.5, 0.75, 0.3], [0.5, 0.42, -0.06]),
        [
            _path([[0.05, 0.45], [0.95, 0.47]], "w"),
            _path([[0.05, 0.2], [0.95, 0.22]], "v"),
            _path([[0.05, 0.72], [0.95, 0.7]], "square"),
            _path([[0.05, 0.9], [0.95, 0.88]], "dovetail"),
            _path([[0.3, 0.05], [0.33, 0.95]], "v"),
        ],
    )
    # Two valleys with a peak between them below the base: R is not convex, so a ray from one
    # valley that would reach the mouth can meet the peak on its way.
    scene["surface"]["profiles"]["w"] = {
        "points": [[-0.14, 0], [-0.07, -0.1], [0, -0.04], [0.07, -0.1], [0.14, 0]]}
    scene["lights"] = [{"type": "directional", "to_light": [0.15, 0.8, 0.45], "intensity": 1.0},
                       {"type": "point", "position": [0.2, 0.9, 0.12], "intensity": 0.05}]
    return scene


#: Scenes for one part of the renderer each, held to the ground truth beside `ALL`.
PARTS = {
    "grooves_low_sun": grooves_low_sun,
}


ALL = {
    "oblique_crossing": oblique_crossing,
    "grazing_square": grazing_square,
    "ortho_top_down": ortho_top_down,
    "ridge_cut_by_groove": ridge_cut_by_groove,
    "dovetail_grazing": dovetail_grazing,
    "low_sun_shadows": low_sun_shadows,
    "ortho_oblique_mixed": ortho_oblique_mixed,
}


# ---------------------------------------------------------------------------------------------
# Issue 3: joins, free ends and T-junctions (docs/semantics.md "Segments, joins, ends"). Each case is
# seen from two views, one of them grazing.

ONE_SIDED = {"points": [[0.0, 0], [0.0, -0.03], [0.05, -0.03], [0.05, 0]]}
ASYMMETRIC = {"points": [[-0.02, 0], [-0.02, -0.04], [0.05, 0]]}


def _views(target: list[float]) -> dict[str, dict[str, Any]]:
    return {
        "oblique": _persp([target[0] + 0.25, target[1] - 0.55, 0.6], target, fov=38.0),
        "grazing": _persp([target[0] - 0.45, target[1] - 0.5, 0.13], target, fov=36.0),
    }


def _case(paths: list[dict[str, Any]], target: list[float], view: str,
          profiles: dict[str, Any] | None = None) -> dict[str, Any]:
    scene = _scene(_views(target)[view], paths)
    if profiles:
        scene["surface"]["profiles"].update(copy.deepcopy(profiles))
    return scene


def round_caps(view: str) -> dict[str, Any]:
    """Scratches free at both ends with round caps: a V (cones) and a square (half-cylinders),
    and an asymmetric profile (its cap has a seam)."""
    return _case([
        {"points": [[0.25, 0.3], [0.7, 0.4]], "profile": "v"},
        {"points": [[0.3, 0.55], [0.75, 0.6]], "profile": "square", "cap": "round"},
        {"points": [[0.25, 0.78], [0.65, 0.72]], "profile": "asym", "cap": "round"},
    ], [0.5, 0.55, 0.0], view, {"asym": ASYMMETRIC})


def butt_ends(view: str) -> dict[str, Any]:
    """The same scratches with butt ends: a wall at each endpoint."""
    return _case([
        {"points": [[0.25, 0.3], [0.7, 0.4]], "profile": "v", "cap": "butt"},
        {"points": [[0.3, 0.55], [0.75, 0.6]], "profile": "square", "cap": "butt"},
    ], [0.5, 0.5, 0.0], view)


def t_junction(view: str) -> dict[str, Any]:
    """A groove ending on a through groove (and one ending just inside its strip off-centre)."""
    return _case([
        {"points": [[0.1, 0.5], [0.9, 0.55]], "profile": "square"},
        {"points": [[0.35, 0.1], [0.38, 0.51]], "profile": "square"},
        {"points": [[0.7, 0.9], [0.62, 0.555]], "profile": "v"},
    ], [0.5, 0.5, 0.0], view)


def joined_paths(view: str) -> dict[str, Any]:
    """Two paths whose endpoints coincide make a mitred corner; one path closes on itself."""
    return _case([
        {"points": [[0.15, 0.2], [0.5, 0.35]], "profile": "v"},
        {"points": [[0.5, 0.35], [0.45, 0.75]], "profile": "v"},
        {"points": [[0.6, 0.6], [0.85, 0.65], [0.75, 0.85], [0.6, 0.6]], "profile": "v_shallow"},
    ], [0.5, 0.5, 0.0], view)


def mitre_limit(view: str) -> dict[str, Any]:
    """A zig-zag whose sharp turn (interior angle ≈ 20°) exceeds the mitre limit: two free ends."""
    return _case([
        {"points": [[0.15, 0.35], [0.8, 0.5], [0.2, 0.62]], "profile": "v", "cap": "round"},
    ], [0.5, 0.5, 0.0], view)


def closed_one_sided(view: str) -> dict[str, Any]:
    """A closed square path with a one-sided profile: a raised plateau's moat."""
    return _case([
        {"points": [[0.3, 0.3], [0.7, 0.3], [0.7, 0.7], [0.3, 0.7]], "profile": "one_sided",
         "closed": True},
    ], [0.5, 0.5, 0.0], view, {"one_sided": ONE_SIDED})


def small_brick_wall(view: str) -> dict[str, Any]:
    """Three courses of bricks: horizontal mortar joints, staggered vertical joints ending on
    them (T-junctions), a square mortar profile whose top facets use the brick material."""
    scene = _case([], [0.45, 0.45, 0.0], view, {
        "mortar": {"points": [[-0.02, 0], [-0.02, -0.015], [0.02, -0.015], [0.02, 0]],
                   "facet_materials": ["stone", "groove", "stone"]}})
    paths = []
    for j, y in enumerate([0.2, 0.4, 0.6, 0.8]):
        paths.append({"points": [[0.0, y], [1.0, y]], "profile": "mortar", "material": "groove"})
        if j < 3:
            offset = 0.125 if j % 2 else 0.0
            for x in [0.25 + offset, 0.5 + offset, 0.75 + offset]:
                paths.append({"points": [[x, y], [x, y + 0.2]], "profile": "mortar", "material": "groove"})
    scene["surface"]["paths"] = paths
    return scene


def ends_in_a_ridge(view: str) -> dict[str, Any]:
    """A groove whose butt end and a groove whose round end lie inside a ridge (their end walls
    cut the ridge: the ridge's material), and a groove running off the plane's edge."""
    return _case([
        {"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "ridge", "material": "ridge"},
        {"points": [[0.3, 0.2], [0.3, 0.5]], "profile": "v", "cap": "butt"},
        {"points": [[0.6, 0.85], [0.62, 0.49]], "profile": "v", "cap": "round"},
        {"points": [[0.5, 0.2], [1.2, 0.25]], "profile": "square"},
    ], [0.6, 0.45, 0.0], view)


def crowded_cell(view: str) -> dict[str, Any]:
    """Twenty grooves in a narrow fan, overlapping along their length, with round caps: a ray
    through the fan comes near more of a cell's segments than the tracer keeps apart for its
    march (its private array of 16, csg.wgsl), so it marches the whole list; at the fan's edges
    it keeps only those it can meet, and caps' events are looked for only where it can reach
    them."""
    paths: list[dict[str, Any]] = []
    for k in range(20):
        a = 0.015 * (k - 9.5)
        d = (math.cos(a), math.sin(a))
        mid = (0.5, 0.5 + 0.004 * (k - 9.5))
        paths.append({"points": [[mid[0] - 0.3 * d[0], mid[1] - 0.3 * d[1]],
                                 [mid[0] + 0.3 * d[0], mid[1] + 0.3 * d[1]]],
                      "profile": "v" if k % 2 else "v_shallow", "cap": "round"})
    return _case(paths, [0.5, 0.5, 0.0], view)


ISSUE3_CASES = {
    "crowded_cell": crowded_cell,
    "ends_in_a_ridge": ends_in_a_ridge,
    "round_caps": round_caps,
    "butt_ends": butt_ends,
    "t_junction": t_junction,
    "joined_paths": joined_paths,
    "mitre_limit": mitre_limit,
    "closed_one_sided": closed_one_sided,
    "small_brick_wall": small_brick_wall,
}
VIEWS = ("oblique", "grazing")


# ---------------------------------------------------------------------------------------------
# Perturbations (DESIGN §8 "Perturbations"): width and depth factors along paths.  Not in `ALL`:
# the renderer does not draw them yet.  Each scene exercises one part of the contract, with the
# same lights, materials and image size as the scenes above.


def _arc(cx: float, cy: float, r: float, a0: float, a1: float, n: int) -> list[list[float]]:
    """A polyline of n points on a circular arc (angles in degrees): a curve-like path whose
    every vertex is a gentle mitred join."""
    import math

    return [[round(cx + r * math.cos(math.radians(a0 + (a1 - a0) * i / (n - 1))), 6),
             round(cy + r * math.sin(math.radians(a0 + (a1 - a0) * i / (n - 1))), 6)] for i in range(n)]


def taper_round_caps() -> dict[str, Any]:
    """A V groove whose depth tapers 1 -> 0.3 and a square groove growing in width and depth,
    both with round caps (each cap the profile scaled at its end), seen obliquely."""
    return _scene(
        _persp([0.5, -0.45, 0.75], [0.5, 0.5, 0.0]),
        [
            _path([[0.15, 0.32], [0.82, 0.45]], "v", cap="round",
                  perturb={"depth": {"linear": [1, 0.3]}}),
            _path([[0.2, 0.68], [0.78, 0.72]], "square", cap="round",
                  perturb={"width": {"linear": [0.6, 1.0]}, "depth": {"poly": [0.4, 0.0, 0.8]}}),
        ],
    )


def crack_tips() -> dict[str, Any]:
    """Cracks tapering to nothing: a straight V with width 1 -> 0 (butt start, no cap at the
    tip), a bent square crack with width 1 -> 0 (round start cap, mitred joins), and a V whose
    width 4s(1 - s) is 0 at both ends (no caps at all), seen obliquely."""
    return _scene(
        _persp([0.35, -0.4, 0.7], [0.5, 0.5, 0.0]),
        [
            _path([[0.1, 0.25], [0.85, 0.3]], "v", perturb={"width": {"linear": [1, 0]}}),
            _path([[0.15, 0.5], [0.45, 0.58], [0.7, 0.5], [0.9, 0.62]], "square", cap="round",
                  perturb={"width": {"linear": [1, 0]}}),
            _path([[0.2, 0.8], [0.85, 0.85]], "v", cap="round", perturb={"width": {"poly": [0, 4, -4]}}),
        ],
    )


def sine_width_top_down() -> dict[str, Any]:
    """Orthographic view straight down on sine widths: a straight square groove (3 periods) and a
    curve-like polyline of mitred joins (2.5 periods with a phase), a V with sine depth crossing."""
    return _scene(
        {"eye": [0.5, 0.5, 2.0], "target": [0.5, 0.5, 0.0], "up": [0, 1, 0],
         "projection": "orthographic", "ortho_height": 1.05},
        [
            _path([[0.08, 0.2], [0.92, 0.25]], "square",
                  perturb={"width": {"sine": {"mean": 0.7, "amplitude": 0.3, "periods": 3}}}),
            _path(_arc(0.5, 0.35, 0.4, 160, 20, 12), "v",
                  perturb={"width": {"sine": {"mean": 0.8, "amplitude": 0.25, "periods": 2.5,
                                              "phase": 0.7}}}),
            _path([[0.3, 0.95], [0.7, 0.4]], "v_shallow",
                  perturb={"depth": {"sine": {"mean": 1.2, "amplitude": 0.8, "periods": 1.5,
                                              "phase": -1.0}}}),
        ],
    )


def perturbed_ridge_cut() -> dict[str, Any]:
    """A ridge (a protrusion) whose height follows a poly and whose width tapers, crossed by a V
    groove of sine width and another of poly depth: their wedges cut it (curved cut walls)."""
    return _scene(
        _persp([0.9, -0.3, 0.7], [0.5, 0.5, 0.0]),
        [
            _path([[0.1, 0.5], [0.9, 0.52]], "ridge", "ridge",
                  perturb={"depth": {"poly": [0.6, 1.6, -1.2]}, "width": {"linear": [1.2, 0.7]}}),
            _path([[0.35, 0.05], [0.4, 0.95]], "v",
                  perturb={"width": {"sine": {"mean": 0.9, "amplitude": 0.3, "periods": 2}}}),
            _path([[0.65, 0.1], [0.62, 0.9]], "square", perturb={"depth": {"poly": [0.3, 2.0, -1.6]}}),
        ],
    )


def perturbed_t_junction() -> dict[str, Any]:
    """Grooves ending on a through groove of sine width: its strip uses its largest width, so an
    end in a narrow place is still clipped at the centreline; one ending groove tapers in depth."""
    scene = _case([
        {"points": [[0.1, 0.5], [0.9, 0.55]], "profile": "square",
         "perturb": {"width": {"sine": {"mean": 0.65, "amplitude": 0.35, "periods": 2}}}},
        {"points": [[0.35, 0.1], [0.36, 0.545]], "profile": "v",
         "perturb": {"depth": {"linear": [0.4, 1.1]}}},
        {"points": [[0.62, 0.9], [0.6, 0.5]], "profile": "square",
         "perturb": {"width": {"linear": [0.5, 0.9]}}},
    ], [0.5, 0.5, 0.0], "oblique")
    scene["camera"] = _persp([0.45, -0.35, 0.7], [0.5, 0.5, 0.0], fov=40.0)
    return scene


def closed_loop_step() -> dict[str, Any]:
    """Closed paths under a low light: one whose depth runs 1 -> 0.35 round the loop, so a wall
    stands at its first point where s = 1 meets s = 0, and one whose sine width (4 periods)
    closes smoothly; an oblique orthographic view."""
    scene = _scene(
        {"eye": [1.0, -0.3, 1.0], "target": [0.5, 0.47, 0.0], "up": [0, 0, 1],
         "projection": "orthographic", "ortho_height": 0.8},
        [
            _path([[0.45, 0.15], [0.85, 0.15], [0.85, 0.55], [0.15, 0.55], [0.15, 0.15]], "square",
                  closed=True, perturb={"depth": {"linear": [1, 0.35]}}),
            _path(_arc(0.5, 0.75, 0.17, 0, 330, 12), "v", closed=True,
                  perturb={"width": {"sine": {"mean": 0.75, "amplitude": 0.25, "periods": 4}}}),
        ],
    )
    scene["lights"] = [{"type": "directional", "to_light": [-0.5, 0.3, 0.6], "intensity": 1.0},
                       {"type": "point", "position": [0.9, 0.9, 0.15], "intensity": 0.05}]
    return scene


PERTURBED = {
    "taper_round_caps": taper_round_caps,
    "crack_tips": crack_tips,
    "sine_width_top_down": sine_width_top_down,
    "perturbed_ridge_cut": perturbed_ridge_cut,
    "perturbed_t_junction": perturbed_t_junction,
    "closed_loop_step": closed_loop_step,
}
