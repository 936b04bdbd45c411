"""The scene builders and scene v1 round trips (dict, JSON text, file). No GPU needed."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import pathlib
from typing import Any

import numpy as np
import pytest
from conftest import DESIGN_EXAMPLE, MINIMAL

import groovers
from groovers import (
    Camera,
    DirectionalLight,
    Material,
    Path,
    Plane,
    PointLight,
    Profile,
    RenderSettings,
    Scene,
    SceneError,
    Surface,
)
from groovers import _native


def ordered(value: Any) -> Any:
    """`value` with every dict turned into a list of (key, value) pairs, so that == also
    compares key order (numbers still compare by value: 16 == 16.0)."""
    if isinstance(value, dict):
        return [(k, ordered(v)) for k, v in value.items()]
    if isinstance(value, (list, tuple)):
        return [ordered(v) for v in value]
    return value


def assert_same(a: Any, b: Any, where: str = "") -> None:
    """Assert `a` and `b` are the same JSON data, key order included; floats may differ by a
    few ulps (normalising a unit vector again may move its last bit)."""
    if isinstance(a, dict):
        assert isinstance(b, dict), f"{where}: {a!r} != {b!r}"
        assert list(a) == list(b), f"{where}: keys {list(a)} != {list(b)}"
        for k in a:
            assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{where}: {a!r} != {b!r}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert not isinstance(a, bool) and not isinstance(b, bool), f"{where}: {a!r} != {b!r}"
        assert a == pytest.approx(b, rel=1e-12, abs=1e-15), f"{where}: {a!r} != {b!r}"
    else:
        assert a == b and type(a) is type(b), f"{where}: {a!r} != {b!r}"


def canonical(d: dict[str, Any]) -> dict[str, Any]:
    """The core's canonical form of scene dict `d`."""
    result: dict[str, Any] = json.loads(_native.normalize_scene(json.dumps(d)))
    return result


V = Profile([(-0.02, 0), (0, -0.015), (0.02, 0)])


def design_scene_built() -> Scene:
    """docs/scene-format.md's example, made with the builders."""
    return Scene(
        camera=Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0.0), up=(0, 0, 1), fov_y_deg=40),
        lights=[
            DirectionalLight((0.3, -0.4, 0.85)),
            PointLight((0.2, 0.2, 1.0), color=(1, 0.9, 0.8), intensity=1.5),
        ],
        ambient=(0.08, 0.08, 0.08),
        background=(0.05, 0.05, 0.05, 1.0),
        mesh=Plane((1, 1)),
        surface=Surface(
            base_material="stone",
            materials={
                "stone": Material((0.6, 0.55, 0.5), (0.1, 0.1, 0.1), 16),
                "groove": Material((0.2, 0.18, 0.16), (0.3, 0.3, 0.3), 64),
            },
            profiles={"v": V},
            paths=[Path([(0.1, 0.2), (0.9, 0.8)], "v", material="groove")],
        ),
        render=RenderSettings(640, 480, shadows=True, antialias="none"),
    )


def small_scene(**surface: Any) -> Scene:
    kw: dict[str, Any] = {
        "base_material": "stone",
        "materials": {"stone": Material((0.5, 0.5, 0.5))},
        "profiles": {"v": V},
    }
    kw.update(surface)
    return Scene(Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0.0)), Surface(**kw))


# -------------------------------------------------------------------------------------------
# Builders
# -------------------------------------------------------------------------------------------


def test_builder_defaults() -> None:
    assert Material((1, 0, 0)) == Material((1.0, 0.0, 0.0), (0.0, 0.0, 0.0), 1.0)
    cam = Camera(eye=(0, 0, 1), target=(1, 1, 0))
    assert (cam.up, cam.projection, cam.fov_y_deg, cam.ortho_height) == (
        (0.0, 0.0, 1.0),
        "perspective",
        40.0,
        None,
    )
    light = DirectionalLight((0, 0, 1))
    assert (light.color, light.intensity) == ((1.0, 1.0, 1.0), 1.0)
    point = PointLight((0, 0, 1))
    assert (point.color, point.intensity) == ((1.0, 1.0, 1.0), 1.0)
    assert Plane().size == (1.0, 1.0)
    assert RenderSettings() == RenderSettings(640, 480, True, "none")
    path = Path([(0, 0), (1, 1)], "v")
    assert (path.material, path.closed, path.cap) == (None, False, "round")
    assert Profile([(-1, 0), (0, -1), (1, 0)]).facet_materials is None
    surface = Surface("stone", {"stone": Material((1, 1, 1))}, {})
    assert (surface.paths, surface.grid) == ((), "auto")

    scene = small_scene()
    assert scene.lights == ()
    assert scene.ambient == (0.0, 0.0, 0.0)
    assert scene.background == (0.0, 0.0, 0.0, 1.0)
    assert scene.mesh == Plane((1, 1))
    assert scene.render == RenderSettings(640, 480, True, "none")


def test_builders_coerce_to_tuples_of_floats() -> None:
    p = Profile(np.array([[-0.02, 0.0], [0.0, -0.015], [0.02, 0.0]], dtype=np.float32))
    assert all(type(x) is float for pt in p.points for x in pt)
    assert isinstance(p.points, tuple) and isinstance(p.points[0], tuple)
    path = Path([[0, 0], [1, 1]], "v")
    assert path.points == ((0.0, 0.0), (1.0, 1.0))
    assert Material([np.float64(0.5), 1, 0]).diffuse == (0.5, 1.0, 0.0)
    assert RenderSettings(np.int64(64), 48).width == 64
    assert Surface("s", {"s": Material((1, 1, 1))}, {}, grid=[4, 3]).grid == (4, 3)
    # What the core does not take as it is (numpy rows and scalars, iterators, huge ints) the
    # Python coercion makes into the same tuples of floats.
    assert Path((p for p in [(0, 0), (1, 1)]), "v").points == ((0.0, 0.0), (1.0, 1.0))
    assert Path(np.array([[0, 0], [1, 1]]), "v").points == ((0.0, 0.0), (1.0, 1.0))
    assert Path([[np.float64(0), 0], (1, np.int32(1))], "v").points == ((0.0, 0.0), (1.0, 1.0))
    assert Path([(0, 2**64), (1, 1)], "v").points == ((0.0, 2.0**64), (1.0, 1.0))


@pytest.mark.parametrize(
    ("make", "error", "words"),
    [
        (lambda: Material("red"), TypeError, "Material.diffuse"),
        (lambda: Material((1, 0)), ValueError, "Material.diffuse: expected 3 numbers, got 2"),
        (lambda: Material((1, 0, True)), TypeError, "Material.diffuse"),
        (lambda: Profile([(0, 0, 0)]), ValueError, "Profile.points[0]"),
        (lambda: Profile([(0, 0), (1, True)]), TypeError, "Profile.points[1]"),
        (lambda: Path([(0, 0), [1, "1"]], "v"), TypeError, "Path.points[1]"),
        (lambda: Path([(0, 0), (1, 10**400)], "v"), OverflowError, "int too large"),
        (lambda: Path("0 0 1 1", "v"), TypeError, "Path.points"),
        (lambda: Profile([(0, 0)], facet_materials="stone"), TypeError, "facet_materials"),
        (lambda: Path([(0, 0), (1, 1)], profile=3), TypeError, "Path.profile"),
        (lambda: Path([(0, 0), (1, 1)], "v", closed=1), TypeError, "Path.closed"),
        (lambda: RenderSettings(width=64.0), TypeError, "RenderSettings.width"),
        (lambda: RenderSettings(shadows="yes"), TypeError, "RenderSettings.shadows"),
        (lambda: Surface("s", {"s": (1, 1, 1)}, {}), TypeError, "Surface.materials"),
        (lambda: Surface("s", {}, {}, paths=["p"]), TypeError, "Surface.paths[0]"),
        (lambda: Surface("s", {}, {}, grid="fine"), ValueError, "Surface.grid"),
        (lambda: Surface("s", {}, {}, grid=(4, 4, 4)), ValueError, "Surface.grid"),
        (lambda: Camera(eye=(0, 0), target=(0, 0, 0)), ValueError, "Camera.eye"),
        (
            lambda: Scene(camera={"eye": [0, 0, 1]}, surface=small_scene().surface),  # type: ignore[arg-type]
            TypeError,
            "Scene.camera",
        ),
        (
            lambda: Scene(small_scene().camera, small_scene().surface, lights=[{"type": "point"}]),  # type: ignore[list-item]
            TypeError,
            "Scene.lights[0]",
        ),
    ],
)
def test_builders_reject_the_wrong_kind_of_value(make: Any, error: type, words: str) -> None:
    with pytest.raises(error) as info:
        make()
    assert words in str(info.value)


def test_scene_construction_validates() -> None:
    with pytest.raises(SceneError) as info:
        small_scene(paths=[Path([(0.1, 0.1), (0.9, 0.9)], profile="w")])
    assert str(info.value).startswith("surface.paths[0].profile: ")


def test_scenes_are_frozen_hashable_values() -> None:
    a, b = design_scene_built(), design_scene_built()
    assert a == b and hash(a) == hash(b)
    assert len({a, b}) == 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.camera = Camera(eye=(0, 0, 1), target=(1, 1, 0))  # type: ignore[misc]
    with pytest.raises(TypeError):
        a.surface.materials["new"] = Material((1, 1, 1))  # type: ignore[index]


def test_replace_makes_a_new_validated_scene() -> None:
    scene = design_scene_built()
    moved = dataclasses.replace(scene, camera=Camera(eye=(0.5, 0.5, 2), target=(0.5, 0.5, 0), up=(0, 1, 0)))
    assert moved.camera.eye == (0.5, 0.5, 2.0) and moved.surface is scene.surface
    with pytest.raises(SceneError) as info:
        dataclasses.replace(scene, camera=Camera(eye=(0.5, 0.5, 2), target=(0.5, 0.5, 0)))
    assert str(info.value).startswith("camera.up: ")


# -------------------------------------------------------------------------------------------
# The dict form
# -------------------------------------------------------------------------------------------


def test_to_dict_key_order_is_that_of_scene_v1() -> None:
    d = design_scene_built().to_dict()
    assert list(d) == [
        "groovers_scene",
        "camera",
        "lights",
        "ambient",
        "background",
        "mesh",
        "surface",
        "render",
    ]
    assert list(d["camera"]) == ["eye", "target", "up", "projection", "fov_y_deg"]
    assert [list(light) for light in d["lights"]] == [
        ["type", "to_light", "color", "intensity"],
        ["type", "position", "color", "intensity"],
    ]
    assert list(d["mesh"]) == ["type", "size"]
    assert list(d["surface"]) == ["base_material", "materials", "profiles", "paths", "grid"]
    assert list(d["surface"]["materials"]["stone"]) == ["diffuse", "specular", "shininess"]
    assert list(d["surface"]["profiles"]["v"]) == ["points"]
    assert list(d["surface"]["paths"][0]) == ["points", "profile", "material", "closed", "cap"]
    assert list(d["render"]) == ["width", "height", "shadows", "antialias"]
    assert d["groovers_scene"] == groovers.SCENE_VERSION == 1


def test_design_example_round_trips(design_example: dict[str, Any]) -> None:
    got = Scene.from_dict(design_example).to_dict()
    expected = copy.deepcopy(DESIGN_EXAMPLE)
    # What loading adds: the default cap, and to_light normalised.
    expected["surface"]["paths"][0]["cap"] = "round"
    to_light = np.array(DESIGN_EXAMPLE["lights"][0]["to_light"])
    assert got["lights"][0]["to_light"] == pytest.approx(list(to_light / np.linalg.norm(to_light)), abs=1e-12)
    expected["lights"][0]["to_light"] = got["lights"][0]["to_light"]
    assert ordered(got) == ordered(expected)
    assert design_example == DESIGN_EXAMPLE  # the input is not modified


def test_builders_and_dicts_make_the_same_scene(design_example: dict[str, Any]) -> None:
    from_dict = Scene.from_dict(design_example)
    built = design_scene_built()
    # The builder keeps to_light as given; loading normalises it.
    assert built != from_dict
    assert Scene.from_dict(built.to_dict()) == from_dict


def test_python_canonical_form_is_the_cores(design_example: dict[str, Any], minimal_scene: dict[str, Any]) -> None:
    ortho = copy.deepcopy(design_example)
    ortho["camera"] = {"eye": [0.5, 0.5, 1], "target": [0.5, 0.5, 0], "up": [0, 1, 0],
                       "projection": "orthographic", "ortho_height": 1.5}
    ortho["surface"]["profiles"]["v"]["facet_materials"] = ["groove", None]
    ortho["surface"]["paths"].append(
        {"points": [[0.2, 0.2], [0.8, 0.2], [0.5, 0.7]], "profile": "v", "closed": True, "cap": "butt"}
    )
    ortho["surface"]["grid"] = [8, 6]
    for d in (design_example, minimal_scene, ortho):
        c = canonical(d)
        assert_same(Scene.from_dict(d).to_dict(), c)
        assert_same(Scene.from_dict(c).to_dict(), c)  # a fixpoint
        assert_same(canonical(c), c)


def test_defaults_are_filled_in(minimal_scene: dict[str, Any]) -> None:
    minimal_scene["lights"] = [{"type": "directional", "to_light": [0, 0, 2]}]
    minimal_scene["surface"]["profiles"] = {"v": {"points": [[-0.02, 0], [0, -0.015], [0.02, 0]]}}
    minimal_scene["surface"]["paths"] = [{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v"}]
    scene = Scene.from_dict(minimal_scene)
    assert scene.camera == Camera(eye=(0.5, -0.6, 0.8), target=(0.5, 0.5, 0.0), up=(0, 0, 1),
                                  projection="perspective", fov_y_deg=40.0)
    assert scene.lights == (DirectionalLight((0, 0, 1), (1, 1, 1), 1.0),)
    assert scene.ambient == (0, 0, 0) and scene.background == (0, 0, 0, 1)
    assert scene.mesh == Plane((1, 1))
    assert scene.surface.materials["stone"] == Material((0.6, 0.55, 0.5), (0, 0, 0), 1.0)
    assert scene.surface.paths == (Path([(0.1, 0.5), (0.9, 0.5)], "v", "stone", False, "round"),)
    assert scene.surface.grid == "auto"
    assert scene.render == RenderSettings(640, 480, True, "none")


def test_a_bare_surface_is_valid(minimal_scene: dict[str, Any]) -> None:
    scene = Scene.from_dict(minimal_scene)
    assert scene.surface.paths == () and scene.lights == ()


def test_other_shapes_round_trip() -> None:
    scene = Scene(
        camera=Camera(eye=(0.5, 0.5, 1), target=(0.5, 0.5, 0), up=(0, 1, 0),
                      projection="orthographic", ortho_height=1.2),
        surface=Surface(
            "stone",
            {"stone": Material((0.5, 0.5, 0.5)), "rust": Material((0.4, 0.2, 0.1))},
            {"v": Profile([(-0.02, 0), (0, -0.015), (0.02, 0)], facet_materials=["rust", None]),
             "ridge": Profile([(-0.01, 0), (0, 0.005), (0.01, 0)])},
            [Path([(0.2, 0.2), (0.8, 0.2), (0.5, 0.7)], "v", closed=True, cap="butt"),
             Path([(0.1, 0.9), (0.9, 0.9)], "ridge", material="rust")],
            grid=(8, 6),
        ),
        lights=[PointLight((0.2, 0.2, 1.0), (1, 0.9, 0.8), 1.5)],
        render=RenderSettings(32, 24, shadows=False),
    )
    d = scene.to_dict()
    assert "fov_y_deg" not in d["camera"] and d["camera"]["ortho_height"] == 1.2
    assert d["surface"]["profiles"]["v"]["facet_materials"] == ["rust", None]
    assert d["surface"]["paths"][0]["material"] == "stone"  # the default, written out
    assert d["surface"]["grid"] == [8, 6]
    again = Scene.from_dict(d)
    assert ordered(again.to_dict()) == ordered(d)
    # Loading fills in the path's material; otherwise the scenes are the same.
    assert again.surface.paths[0].material == "stone"
    assert again.surface.paths[1:] == scene.surface.paths[1:]
    assert again.surface.grid == (8, 6)


def test_from_dict_accepts_tuples_and_numpy(design_example: dict[str, Any]) -> None:
    d = copy.deepcopy(design_example)
    d["camera"]["eye"] = np.array([0.5, -0.6, 0.8])
    d["surface"]["paths"][0]["points"] = np.array([[0.1, 0.2], [0.9, 0.8]], dtype=np.float32)
    d["ambient"] = (np.float32(0.08),) * 3
    d["render"]["width"] = np.int32(640)
    d["render"]["shadows"] = np.bool_(True)
    scene = Scene.from_dict(d)
    assert scene.camera.eye == (0.5, -0.6, 0.8)
    assert scene.surface.paths[0].points[1] == pytest.approx((0.9, 0.8), abs=1e-6)
    assert scene.render.width == 640 and scene.render.shadows is True


def test_from_dict_wants_a_mapping() -> None:
    with pytest.raises(TypeError):
        Scene.from_dict([("groovers_scene", 1)])  # type: ignore[arg-type]


# -------------------------------------------------------------------------------------------
# Material index order
# -------------------------------------------------------------------------------------------


def test_material_order_is_the_order_given() -> None:
    mats = {"zinc": Material((0.5, 0.5, 0.5)), "alu": Material((0.8, 0.8, 0.8)), "mud": Material((0.3, 0.2, 0.1))}
    scene = small_scene(base_material="mud", materials=mats)
    assert list(scene.to_dict()["surface"]["materials"]) == ["zinc", "alu", "mud"]
    assert [scene.surface.material_index(n) for n in ("zinc", "alu", "mud")] == [0, 1, 2]
    with pytest.raises(KeyError):
        scene.surface.material_index("gold")
    # JSON text keeps its order too, including through the core's canonical form.
    text = scene.to_json()
    assert list(Scene.from_json(text).surface.materials) == ["zinc", "alu", "mud"]
    assert list(json.loads(_native.normalize_scene(text))["surface"]["materials"]) == ["zinc", "alu", "mud"]


def test_surfaces_with_materials_in_another_order_differ() -> None:
    a = Material((0.5, 0.5, 0.5))
    b = Material((0.8, 0.8, 0.8))
    s1 = Surface("a", {"a": a, "b": b}, {})
    s2 = Surface("a", {"b": b, "a": a}, {})
    assert s1 != s2  # the material AOV's indices differ
    assert s1 == Surface("a", {"a": a, "b": b}, {})


# -------------------------------------------------------------------------------------------
# JSON text and files
# -------------------------------------------------------------------------------------------


def test_json_text_round_trip() -> None:
    scene = design_scene_built()
    text = scene.to_json()
    assert text.startswith('{\n  "groovers_scene": 1,')
    assert Scene.from_json(text) == Scene.from_dict(scene.to_dict())
    one_line = scene.to_json(indent=None)
    assert "\n" not in one_line and json.loads(one_line) == json.loads(text)
    assert Scene.from_json(one_line.encode()) == Scene.from_json(text)


def test_json_file_round_trip(tmp_path: pathlib.Path) -> None:
    scene = design_scene_built()
    target = tmp_path / "scene.json"
    text = scene.to_json(target)
    assert target.read_text(encoding="utf-8") == text + "\n"
    assert Scene.from_json(target) == Scene.from_json(str(target)) == Scene.from_json(text)
    assert [p.name for p in tmp_path.iterdir()] == ["scene.json"]  # no temporary file left


def test_json_file_write_is_atomic(tmp_path: pathlib.Path) -> None:
    scene = design_scene_built()
    with pytest.raises(FileNotFoundError):
        scene.to_json(tmp_path / "missing" / "scene.json")
    assert not (tmp_path / "missing").exists()
    (tmp_path / "taken").mkdir()
    with pytest.raises(OSError):
        scene.to_json(tmp_path / "taken")  # a folder cannot be replaced by a file
    assert [p.name for p in tmp_path.iterdir()] == ["taken"]
    assert list((tmp_path / "taken").iterdir()) == []


def test_from_json_reads_a_file_whatever_its_name(tmp_path: pathlib.Path) -> None:
    target = tmp_path / "weird name.scene"
    target.write_text(json.dumps(MINIMAL), encoding="utf-8")
    assert Scene.from_json(str(target)) == Scene.from_dict(MINIMAL)
    with pytest.raises(FileNotFoundError):
        Scene.from_json(str(tmp_path / "absent.json"))


def test_json_numbers_are_exact() -> None:
    scene = small_scene(materials={"stone": Material((0.1, 0.2, 1 / 3))})
    again = Scene.from_json(scene.to_json())
    assert again.surface.materials["stone"].diffuse == (0.1, 0.2, 1 / 3)
    assert not any(math.isnan(x) for x in again.surface.materials["stone"].diffuse)
