"""Curved paths: SVG path data (``"d"``), segments (``"curve"``), their tolerance, and the
Path.from_svg / cubic / arc builders (docs/semantics.md, "Curves"). Only the last test needs a GPU."""

from __future__ import annotations

import copy
import json
import math
import re
from typing import Any

import numpy as np
import pytest
from conftest import MINIMAL, top_down_scene

import groovers
from groovers import Camera, Material, Path, Profile, Scene, SceneError, Surface
from groovers import _native

V = Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])  # width 0.04: default tolerance 0.01
WIDE = Profile([(-0.1, 0), (0, -0.05), (0.1, 0)])


def scene_with(*paths: Path) -> Scene:
    return Scene(
        Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0.0)),
        Surface(
            "stone",
            {"stone": Material((0.6, 0.55, 0.5)), "groove": Material((0.2, 0.2, 0.2))},
            {"v": V, "wide": WIDE},
            paths,
        ),
    )


def scene_dict(*paths: dict[str, Any]) -> dict[str, Any]:
    d = copy.deepcopy(MINIMAL)
    d["surface"]["profiles"] = {"v": V.to_dict(), "wide": WIDE.to_dict()}
    d["surface"]["paths"] = list(paths)
    return d


def canonical(d: dict[str, Any]) -> dict[str, Any]:
    result: dict[str, Any] = json.loads(_native.normalize_scene(json.dumps(d)))
    return result



# -------------------------------------------------------------------------------------------
# Builders
# -------------------------------------------------------------------------------------------


def test_from_svg_keeps_the_data_and_writes_d() -> None:
    p = Path.from_svg("M 0.1 0.5 C 0.3 0.9 0.7 0.1 0.9 0.5", "v", "groove", cap="butt",
                      tolerance=0.002)
    assert (p.points, p.d, p.tolerance, p.closed, p.cap) == (
        None, "M 0.1 0.5 C 0.3 0.9 0.7 0.1 0.9 0.5", 0.002, False, "butt")
    assert p.to_dict() == {"d": "M 0.1 0.5 C 0.3 0.9 0.7 0.1 0.9 0.5", "tolerance": 0.002,
                           "profile": "v", "material": "groove", "closed": False, "cap": "butt"}
    # Without a tolerance the key is left out (the core fills in the default).
    assert "tolerance" not in Path.from_svg("M 0 0 L 1 1", "v").to_dict()
    assert Path.from_svg("M 0 0 L 1 0 L 1 1 z ", "v").closed


def test_cubic_keeps_its_numbers_as_a_curve() -> None:
    c1, c2, end = (1 / 3, 0.5), (0.7, 1e-5), (0.9, 2 / 7)
    p = Path.cubic((0.1, 0.2), [(c1, c2, end), ((0.95, 0.3), (0.99, 0.4), (0.9, 0.6))], "v")
    assert (p.points, p.d) == (None, None)
    assert p.curve == {"start": [0.1, 0.2], "segments": [
        {"cubic": [list(c1), list(c2), list(end)]},
        {"cubic": [[0.95, 0.3], [0.99, 0.4], [0.9, 0.6]]}]}
    assert p.to_dict()["curve"] == p.curve and "d" not in p.to_dict()
    assert not p.closed
    closed = Path.cubic((0.2, 0.2), [((0.4, 0.6), (0.6, 0.6), (0.8, 0.2))], "v", closed=True)
    assert closed.closed
    with pytest.raises(ValueError, match="at least one"):
        Path.cubic((0, 0), [], "v")
    with pytest.raises(ValueError, match=r"segments\[0\]"):
        Path.cubic((0, 0), [((1, 1), (2, 2))], "v")  # type: ignore[list-item]
    with pytest.raises(TypeError):
        Path.cubic((0, 0), [("a", (1, 1), (2, 2))], "v")  # type: ignore[list-item]


def test_arc_keeps_its_centre_and_turn() -> None:
    assert Path.arc((0.5, 0.5), 0.25, 0, 90, "v").curve == {
        "start": [0.75, 0.5], "segments": [{"arc": {"center": [0.5, 0.5], "sweep_deg": 90.0}}]}
    # Clockwise (the end angle below the start): a negative turn.
    cw = Path.arc((0.5, 0.5), 0.25, 90, 0, "v")
    assert cw.curve is not None and cw.curve["segments"][0]["arc"]["sweep_deg"] == -90
    start = cw.curve["start"]
    assert start == [0.5 + 0.25 * math.cos(math.radians(90)), 0.75]
    # More than half a turn is one arc too.
    p = Path.arc((0.5, 0.5), 0.3, -45, 225, "v")
    assert p.curve is not None and len(p.curve["segments"]) == 1 and not p.closed
    # A full turn: a closed circle.
    full = Path.arc((0.5, 0.5), 0.3, 30, -330, "v")
    assert full.closed
    with pytest.raises(ValueError, match="360"):
        Path.arc((0.5, 0.5), 0.3, 0, 361, "v")
    with pytest.raises(ValueError, match="radius"):
        Path.arc((0.5, 0.5), 0.0, 0, 90, "v")
    with pytest.raises(ValueError, match="radius"):
        Path.arc((0.5, 0.5), math.nan, 0, 90, "v")


@pytest.mark.parametrize(
    "curve, d",
    [
        (Path.cubic((0.1, 0.5), [((0.3, 0.9), (0.7, 0.1), (0.9, 0.5)),
                                 ((0.95, 0.6), (0.9, 0.8), (0.6, 0.9))], "v"),
         "M 0.1 0.5 C 0.3 0.9 0.7 0.1 0.9 0.5 C 0.95 0.6 0.9 0.8 0.6 0.9"),
        (Path.arc((0.5, 0.5), 0.3, 0, 180, "v", tolerance=1e-4),
         "M 0.8 0.5 A 0.3 0.3 0 0 1 0.2 0.5"),
        (Path(None, "v", curve={"start": [0.1, 0.1], "segments": [
            {"line": [0.3, 0.1]}, {"quadratic": [[0.5, 0.6], [0.7, 0.1]]}]}),
         "M 0.1 0.1 L 0.3 0.1 Q 0.5 0.6 0.7 0.1"),
    ],
    ids=["cubic", "arc", "line-quadratic"],
)
def test_a_curve_bakes_as_the_path_data_it_stands_for(curve: Path, d: str) -> None:
    # The Rust tests compare the flattened points; here, the baked segments.
    svg = Path.from_svg(d, "v", tolerance=curve.tolerance)
    assert groovers.info(scene_with(curve))["segments"] == groovers.info(scene_with(svg))["segments"]


@pytest.mark.parametrize(
    "path",
    [
        Path.from_svg("M 0.1 0.2 c 0.2 0.4 0.4 -0.4 0.6 0 s 0.2 0.3 0.2 0.6", "v", "groove"),
        Path.from_svg("M 0.2 0.2 Q 0.5 0.9 0.8 0.2 T 0.5 0.1 Z", "wide", tolerance=1e-3),
        Path.cubic((0.1, 0.5), [((0.3, 0.9), (0.7, 0.1), (0.9, 0.5))], "v", cap="butt"),
        Path.arc((0.5, 0.5), 0.3, 10, 300, "v", tolerance=0.005),
        Path.arc((0.5, 0.5), 0.3, 0, 360, "wide", "groove"),
    ],
    ids=["svg", "svg-closed", "cubic", "arc", "circle"],
)
def test_builders_round_trip_through_the_scene_json(path: Path) -> None:
    scene = scene_with(path, Path([(0.1, 0.9), (0.9, 0.9)], "v"))
    text = scene.to_json()
    loaded = Scene.from_json(text)
    assert loaded == Scene.from_dict(scene.to_dict())
    got = loaded.surface.paths[0]
    assert (got.points, got.d, got.curve, got.closed, got.cap, got.profile) == (
        None, path.d, path.curve, path.closed, path.cap, path.profile)
    # Loading fills in the default tolerance: a quarter of the narrowest profile's width.
    assert got.tolerance == (path.tolerance if path.tolerance is not None else 0.01)
    # The canonical form is a fixpoint, and writes d or curve (and tolerance), not points.
    c = canonical(scene.to_dict())
    assert canonical(c) == c and Scene.from_dict(c).to_dict() == c
    written = c["surface"]["paths"][0]
    source = "d" if path.d is not None else "curve"
    assert list(written) == [source, "tolerance", "profile", "material", "closed", "cap"]
    assert written[source] == (path.d if path.d is not None else path.curve)
    assert c["surface"]["paths"][1]["points"] == [[0.1, 0.9], [0.9, 0.9]]


def test_paths_from_dicts_keep_d() -> None:
    d = scene_dict({"d": "M 0.1 0.1 L 0.9 0.9", "profile": "v"},
                   {"points": [[0.1, 0.9], [0.9, 0.1]], "profile": "v"})
    scene = Scene.from_dict(d)
    a, b = scene.surface.paths
    assert (a.d, a.tolerance, a.points) == ("M 0.1 0.1 L 0.9 0.9", 0.01, None)
    assert (b.d, b.tolerance, b.points) == (None, None, ((0.1, 0.9), (0.9, 0.1)))


# -------------------------------------------------------------------------------------------
# Baking
# -------------------------------------------------------------------------------------------


def test_a_curved_path_bakes_into_more_segments_as_the_tolerance_shrinks() -> None:
    counts = []
    for tolerance in (1e-2, 1e-3, 1e-4, 1e-5):
        scene = scene_with(Path.from_svg("M 0.1 0.5 C 0.1 1.2 0.9 -0.2 0.9 0.5", "v",
                                         tolerance=tolerance))
        counts.append(groovers.info(scene)["segments"])
    assert counts == sorted(counts) and counts[-1] > 2 * counts[0], counts
    # A straight path gives one segment whatever the tolerance.
    straight = scene_with(Path.from_svg("M 0.1 0.5 L 0.9 0.5", "v", tolerance=1e-6))
    assert groovers.info(straight)["segments"] == 1


def test_curves_turn_at_most_5_degrees_per_segment() -> None:
    # A circle of radius 0.3 with a coarse tolerance: the 5° rule alone decides, 72 segments.
    circle = scene_with(Path.arc((0.5, 0.5), 0.3, 0, 360, "wide"))
    assert groovers.info(circle)["segments"] == 72
    polygon = [(0.5 + 0.3 * math.cos(math.radians(a)), 0.5 + 0.3 * math.sin(math.radians(a)))
               for a in range(0, 360, 5)]
    same = scene_with(Path(polygon, "wide", closed=True))
    assert groovers.info(same)["segments"] == 72


# -------------------------------------------------------------------------------------------
# Errors
# -------------------------------------------------------------------------------------------


def expect_error(d: dict[str, Any], path: str, pattern: str) -> str:
    with pytest.raises(SceneError) as info:
        Scene.from_dict(d)
    message = str(info.value)
    assert message.startswith(f"{path}: "), message
    assert re.search(pattern, message[len(path) + 2:]), message
    return message


BAD = [
    ({"d": "M 0.1 0.1 L NaN 0.5"}, "surface.paths[1].d", r"^not a finite number: 'NaN' at character 13$"),
    ({"d": "M 0.1 0.1 L 0.5 inf"}, "surface.paths[1].d", r"not a finite number: 'inf'"),
    ({"d": ""}, "surface.paths[1].d", r"^empty path data"),
    ({"d": "   "}, "surface.paths[1].d", r"^empty path data"),
    ({"d": "M 0.1 0.1 L 0.5 0.5 X 0.9 0.9"}, "surface.paths[1].d",
     r"^unknown command 'X' at character 21 \("),
    ({"d": "M 0.1 0.1 L 0.5"}, "surface.paths[1].d", r"^missing numbers: 'L' needs 2 \(x y\), got 1"),
    ({"d": "M 0.1 0.1 C 0.2 0.2 0.3 0.3 0.4"}, "surface.paths[1].d", r"^missing numbers: 'C' needs 6"),
    ({"d": "M 0.1 0.1 A 0.2 0.2 0 2 0 0.5 0.5"}, "surface.paths[1].d", r"flag \(0 or 1\)"),
    ({"d": "M 0.1 0.1 L 0.5 0.5 M 0.6 0.6 L 0.9 0.9"}, "surface.paths[1].d",
     r"^several subpaths; give each its own path"),
    ({"d": "L 0.1 0.1 0.5 0.5"}, "surface.paths[1].d", r"must start with a move-to"),
    ({"d": "M 0.1 0.1 L 0.9 0.9", "tolerance": 0}, "surface.paths[1].tolerance",
     r"^must be positive, got 0$"),
    ({"d": "M 0.1 0.1 L 0.9 0.9", "tolerance": -0.01}, "surface.paths[1].tolerance",
     r"^must be positive, got -0.01$"),
    ({"d": "M 0.1 0.1 L 0.9 0.9", "tolerance": "fine"}, "surface.paths[1].tolerance", r"number"),
    ({"d": "M 0.1 0.1 L 0.9 0.9", "points": [[0.1, 0.1], [0.9, 0.9]]}, "surface.paths[1]",
     r'^give one of "points", "d" and "curve", not "points" and "d"$'),
    ({"d": "M 0.1 0.1 L 0.9 0.9", "curve": {}}, "surface.paths[1]",
     r'not "d" and "curve"$'),
    ({}, "surface.paths[1]", r'"points".*"d".*"curve"'),
    ({"points": [[0.1, 0.1], [0.9, 0.9]], "tolerance": 0.01}, "surface.paths[1].tolerance",
     r'only applies to paths given as "d"'),
    ({"d": "M 0.1 0.1 L 0.5 0.5 L 0.2 0.6 Z", "closed": False}, "surface.paths[1].closed",
     r"ends in Z"),
    ({"d": 42}, "surface.paths[1].d", r"expected a string"),
    ({"d": "M 0.5 0.5 l 1e-9 0 L 0.9 0.9"}, "surface.paths[1].d", r"zero-length segment"),
    ({"d": "M 0.1 0.1 A 0.3 0.3 0 0 1 0.9 0.9", "tolerance": 1e-14}, "surface.paths[1].tolerance",
     r"too small"),
    ({"curve": {"start": [0.1, 0.1]}}, "surface.paths[1].curve.segments", r"^is required$"),
    ({"curve": {"start": [0.1, 0.1], "segments": [{"line": [0.5, 0.5]}, {"spline": []}]}},
     "surface.paths[1].curve.segments[1].spline", r"^unknown key; expected one of: line, cubic"),
    ({"curve": {"start": [0.1, 0.1], "segments": [{"quadratic": [[0.5, 0.5]]}]}},
     "surface.paths[1].curve.segments[0].quadratic", r"expected \[c, end\]"),
    ({"curve": {"start": [0.1, 0.1], "segments": [{"arc": {"center": [0.5, 0.5]}}]}},
     "surface.paths[1].curve.segments[0].arc.sweep_deg", r"^is required$"),
    ({"curve": {"start": [0.1, 0.1], "segments": [{"arc": {"center": [0.5, 0.5],
                                                           "sweep_deg": -361}}]}},
     "surface.paths[1].curve.segments[0].arc.sweep_deg", r"at most 360 degrees"),
    ({"curve": {"start": [0.1, 0.1], "segments": [{"line": [0.5, 0.5]}, {"line": [0.5, 0.5]}]},
      "closed": True}, "surface.paths[1].curve", r"a closed path needs at least 3 distinct"),
    ({"curve": {"start": [0.1, 0.1], "segments": [{"arc": {"center": [0.4, 0.1],
                                                           "sweep_deg": 90}}]},
      "tolerance": 1e-14}, "surface.paths[1].tolerance", r"too small"),
]


@pytest.mark.parametrize("extra, path, pattern", BAD, ids=[str(i) for i in range(len(BAD))])
def test_bad_curves_name_the_field(extra: dict[str, Any], path: str, pattern: str) -> None:
    d = scene_dict({"points": [[0.1, 0.9], [0.9, 0.9]], "profile": "v"},
                   {"profile": "v", **extra})
    expect_error(d, path, pattern)


def test_non_finite_tolerances_name_the_field() -> None:
    for bad in (math.nan, math.inf, -math.inf):
        d = scene_dict({"d": "M 0.1 0.1 L 0.9 0.9", "profile": "v", "tolerance": bad})
        expect_error(d, "surface.paths[0].tolerance", r"finite number")
        with pytest.raises(SceneError, match=r"^surface\.paths\[0\]\.tolerance: .*finite"):
            scene_with(Path.from_svg("M 0.1 0.1 L 0.9 0.9", "v", tolerance=bad))
    text = json.dumps(scene_dict({"d": "M 0.1 0.1 L 0.9 0.9", "profile": "v", "tolerance": 1}))
    with pytest.raises(SceneError, match=r"^surface\.paths\[0\]\.tolerance: .*NaN"):
        Scene.from_json(text.replace('"tolerance": 1', '"tolerance": NaN'))


def test_builders_report_bad_data_when_the_scene_is_made() -> None:
    with pytest.raises(SceneError, match=r"^surface\.paths\[0\]\.curve\.segments\[0\]\.cubic\[0\]"
                                         r"\[1\]: expected a finite number, got NaN"):
        scene_with(Path.cubic((0.1, 0.1), [((0.2, math.nan), (0.3, 0.3), (0.9, 0.9))], "v"))
    with pytest.raises(SceneError, match=r"^surface\.paths\[0\]\.d: unknown command 'B'"):
        scene_with(Path.from_svg("M 0 0 B 1 1", "v"))
    with pytest.raises(SceneError, match=r'^surface\.paths\[0\]: give one of "points", "d"'):
        scene_with(Path([(0, 0), (1, 1)], "v", d="M 0 0 L 1 1"))
    with pytest.raises(TypeError):
        Path.from_svg(3, "v")  # type: ignore[arg-type]


# -------------------------------------------------------------------------------------------
# Rendering
# -------------------------------------------------------------------------------------------


@pytest.mark.gpu
def test_a_circular_groove_renders_where_the_circle_is() -> None:
    d = top_down_scene()
    d["surface"]["materials"]["groove"] = {"diffuse": [0.1, 0.1, 0.1]}
    d["surface"]["profiles"] = {"v": {"points": [[-0.05, 0], [0, -0.04], [0.05, 0]]}}
    d["surface"]["paths"] = [
        {"d": "M 0.8 0.5 A 0.3 0.3 0 0 1 0.2 0.5 A 0.3 0.3 0 0 1 0.8 0.5 Z", "profile": "v",
         "material": "groove"}
    ]
    frame = groovers.render(d, aovs=("material",))
    W, H = 64, 48
    i, j = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    u = 0.5 + (2 * i / W - 1) * (W / H)
    v = 0.5 + (1 - 2 * j / H)
    r = np.hypot(u - 0.5, v - 0.5)
    inside = (u > 0.02) & (u < 0.98) & (v > 0.02) & (v < 0.98)
    m = frame.material
    assert (m[inside & (abs(r - 0.3) < 0.03)] == 1).all()
    assert (m[inside & (abs(r - 0.3) > 0.07)] == 0).all()


@pytest.mark.gpu
@pytest.mark.parametrize("view", ["oblique", "grazing"])
def test_curved_groove_agrees_with_ground_truth(view: str) -> None:
    """A groove drawn as SVG (a cubic chain and an arc, with round caps) renders as the
    polyline it flattens to: compared with the ground-truth tracer on that polyline, whose
    mitred joins along the curve must show no gap or doubled wall."""
    import groundtruth
    import scenes
    from agreement import compare

    scene = scenes._case([
        {"d": "M 0.15 0.3 C 0.3 0.05 0.5 0.55 0.65 0.3 S 0.85 0.2 0.9 0.45", "profile": "v"},
        {"d": "M 0.2 0.75 A 0.3 0.25 0 0 1 0.8 0.72", "profile": "square", "cap": "butt"},
    ], [0.5, 0.5, 0.0], view)
    aovs = ("color", "position", "normal", "material", "depth")
    frame = groovers.render(scene, aovs=aovs)
    flat = json.loads(_native.normalize_scene(json.dumps(scene), flatten=True))
    assert all("points" in p and "d" not in p for p in flat["surface"]["paths"])
    assert len(flat["surface"]["paths"][0]["points"]) > 10
    result = compare({a: frame[a] for a in aovs}, groundtruth.trace(flat))
    assert result.feature_pixels >= 100
    for aov in ("position", "material", "normal", "color", "feature"):
        assert getattr(result, aov) >= 0.99, f"{view}: {aov} {getattr(result, aov):.4f} ({result})"
