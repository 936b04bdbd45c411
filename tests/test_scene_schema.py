"""docs/scene.schema.json against the scenes we have and against the parser: every example and
every test scene validates; the parser's canonical output validates; the defaults the schema
states are the ones the parser fills in; every key the schema names is one the parser reads;
and an unknown key is rejected by both, at every level."""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import jsonschema
import pytest

import scenes
from conftest import DESIGN_EXAMPLE
from groovers import SceneError, _native

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = json.loads((ROOT / "docs" / "scene.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)

#: The smallest scene the parser takes, with one light of each kind, a material, a profile and
#: a path each left to their defaults.
MINIMAL: dict[str, Any] = {
    "groovers_scene": 1,
    "camera": {"eye": [0.5, -0.5, 0.8], "target": [0.5, 0.5, 0.0], "projection": "perspective",
               "fov_y_deg": 40},
    "lights": [{"type": "directional", "to_light": [0, 0, 1]},
               {"type": "point", "position": [0.5, 0.5, 1.0]}],
    "mesh": {"type": "plane"},
    "surface": {
        "base_material": "stone",
        "materials": {"stone": {"diffuse": [0.5, 0.5, 0.5]}},
        "profiles": {"v": {"points": [[-0.02, 0], [0, -0.01], [0.02, 0]]}},
        "paths": [{"points": [[0.2, 0.2], [0.8, 0.8]], "profile": "v"}],
    },
}

#: Every key the schema has that MINIMAL leaves out, given: the rest of the format.
MAXIMAL: dict[str, Any] = {
    **copy.deepcopy(MINIMAL),
    "camera": {"eye": [0.5, 0.5, 2.0], "target": [0.5, 0.5, 0.0], "up": [0, 1, 0],
               "projection": "orthographic", "ortho_height": 1.0},
    "lights": [{"type": "directional", "to_light": [0, 0, 1], "color": [1, 1, 1], "intensity": 2},
               {"type": "point", "position": [0.5, 0.5, 1.0], "color": [1, 0.5, 0], "intensity": 1}],
    "ambient": [0.1, 0.1, 0.1],
    "background": [0, 0, 0, 0.5],
    "mesh": {"type": "plane", "size": [2, 1]},
    "surface": {
        "base_material": "stone",
        "materials": {"stone": {"diffuse": [0.5, 0.5, 0.5], "specular": [0.1, 0.1, 0.1],
                                "shininess": 8},
                      "brass": {"diffuse": [0.5, 0.4, 0.2]}},
        "profiles": {"v": {"points": [[-0.02, 0], [0, -0.01], [0.02, 0]],
                           "facet_materials": ["brass", None]}},
        "paths": [{"points": [[0.2, 0.2], [0.8, 0.8], [0.2, 0.8]], "profile": "v",
                   "material": "brass", "closed": True, "cap": "butt"},
                  {"d": "M 1.2 0.5 C 1.4 0.1 1.6 0.9 1.8 0.5", "tolerance": 0.005, "profile": "v"},
                  {"points": [[0.3, 0.1], [0.9, 0.1]], "profile": "v",
                   "perturb": {"width": {"linear": [1, 0]},
                               "depth": {"sine": {"mean": 1, "amplitude": 0.2, "periods": 2,
                                                  "phase": 0.5}}}},
                  {"points": [[1.1, 0.9], [1.9, 0.9]], "profile": "v",
                   "perturb": {"depth": {"poly": [1, -0.5]}}},
                  {"curve": {"start": [1.2, 0.2], "segments": [
                      {"line": [1.3, 0.2]}, {"cubic": [[1.4, 0.3], [1.5, 0.1], [1.6, 0.2]]},
                      {"quadratic": [[1.7, 0.3], [1.8, 0.2]]},
                      {"arc": {"center": [1.8, 0.3], "sweep_deg": 90}}]},
                   "tolerance": 0.005, "profile": "v"}],
        "grid": [32, 16],
    },
    "render": {"width": 64, "height": 48, "shadows": False, "antialias": "none"},
}


def test_the_schema_is_a_draft_2020_12_schema() -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def _test_scenes() -> Iterator[tuple[str, dict[str, Any]]]:
    examples = sorted((ROOT / "examples").rglob("*.json"))
    assert any(p.parent.name == "fig7" for p in examples), "examples in subfolders are found"
    for path in examples:
        yield path.relative_to(ROOT).as_posix(), json.loads(path.read_text())
    doc = (ROOT / "docs" / "scene-format.md").read_text()
    blocks = re.findall(r"```json\n(.*?)```", doc, flags=re.DOTALL)
    assert len(blocks) >= 2, "the examples of docs/scene-format.md"
    for k, block in enumerate(blocks):
        yield f"docs/scene-format.md[{k}]", json.loads(block)
    for name, make in scenes.ALL.items():
        yield f"scenes.{name}", make()
    for name, make in scenes.PERTURBED.items():
        yield f"scenes.{name}", make()
    for name, case in scenes.ISSUE3_CASES.items():
        for view in scenes.VIEWS:
            yield f"scenes.{name}[{view}]", case(view)
    yield "conftest.DESIGN_EXAMPLE", copy.deepcopy(DESIGN_EXAMPLE)
    yield "MINIMAL", copy.deepcopy(MINIMAL)
    yield "MAXIMAL", copy.deepcopy(MAXIMAL)


SCENES = dict(_test_scenes())


def _errors(doc: Any) -> list[str]:
    return [f"{'/'.join(map(str, e.absolute_path))}: {e.message}" for e in VALIDATOR.iter_errors(doc)]


@pytest.mark.parametrize("name", list(SCENES))
def test_every_example_and_test_scene_validates(name: str) -> None:
    assert _errors(SCENES[name]) == []


@pytest.mark.parametrize("name", list(SCENES))
def test_the_parsers_canonical_output_validates(name: str) -> None:
    """Every key the parser writes (all defaults filled in) is one the schema knows."""
    canonical = json.loads(_native.normalize_scene(json.dumps(SCENES[name])))
    assert _errors(canonical) == []


def _resolve(node: dict[str, Any]) -> dict[str, Any]:
    """`node` with its `$ref` (into $defs) merged under its own keywords."""
    while "$ref" in node:
        target = SCHEMA
        for part in node["$ref"].removeprefix("#/").split("/"):
            target = target[part]
        node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    return node


def _walk(node: dict[str, Any], given: Any, full: Any, where: str,
          found: dict[str, tuple[Any, Any]], keys: set[str]) -> None:
    """Collects, for every schema property with a default that `given` leaves out, the
    parser's value (`full`, the canonical document) and the schema's default; and the schema
    locations of every key `given` uses."""
    node = _resolve(node)
    for branch in node.get("oneOf", []) + node.get("anyOf", []):
        if jsonschema.Draft202012Validator(
                {**branch, "$defs": SCHEMA["$defs"]}).is_valid(full):
            _walk(branch, given, full, where, found, keys)
    if isinstance(full, dict):
        props = node.get("properties", {})
        for key, sub in props.items():
            sub = _resolve(sub)
            present = isinstance(given, dict) and key in given
            if present:
                keys.add(f"{where}.{key}")
            if not present and "default" in sub:
                found[f"{where}.{key}"] = (full.get(key, "<missing>"), sub["default"])
            if key in full:
                _walk(sub, given.get(key) if present else None, full[key], f"{where}.{key}",
                      found, keys)
        extra = node.get("additionalProperties")
        if isinstance(extra, dict):
            for key, value in full.items():
                if key not in props:
                    sub_given = given.get(key) if isinstance(given, dict) else None
                    _walk(extra, sub_given, value, f"{where}.*", found, keys)
    if isinstance(full, list) and isinstance(node.get("items"), dict):
        for i, value in enumerate(full):
            sub_given = given[i] if isinstance(given, list) and i < len(given) else None
            _walk(node["items"], sub_given, value, f"{where}[]", found, keys)


def _canonical(d: dict[str, Any]) -> Any:
    return json.loads(_native.normalize_scene(json.dumps(d)))


def test_the_schemas_defaults_are_the_parsers() -> None:
    found: dict[str, tuple[Any, Any]] = {}
    _walk(SCHEMA, MINIMAL, _canonical(MINIMAL), "", found, set())
    wrong = {where: pair for where, pair in found.items() if pair[0] != pair[1]}
    assert wrong == {}, "parser value vs schema default"
    # Not vacuous: every default of the format was compared.
    assert set(found) >= {
        ".ambient", ".background", ".render", ".camera.up", ".mesh.size",
        ".lights[].color", ".lights[].intensity", ".surface.grid", ".surface.paths[].closed",
        ".surface.paths[].cap", ".surface.materials.*.specular", ".surface.materials.*.shininess",
    }, sorted(found)
    # The defaults the schema can only describe: a path's material is the base material; a
    # profile without facet_materials has none.
    canonical = _canonical(MINIMAL)
    assert canonical["surface"]["paths"][0]["material"] == "stone"
    bare = copy.deepcopy(MINIMAL)
    del bare["lights"], bare["surface"]["profiles"], bare["surface"]["paths"]
    found = {}
    _walk(SCHEMA, bare, _canonical(bare), "", found, set())
    assert found[".lights"] == ([], [])
    assert found[".surface.paths"] == ([], [])


def test_every_key_of_the_schema_is_read_by_the_parser() -> None:
    """Every property the schema names is used by some scene that parses (so the schema
    invents no key the parser would reject)."""
    used: set[str] = set()
    for doc in SCENES.values():
        _canonical(doc)  # parses
        _walk(SCHEMA, doc, doc, "", {}, used)

    def named(node: dict[str, Any], where: str, out: set[str]) -> None:
        node = _resolve(node)
        for branch in node.get("oneOf", []) + node.get("anyOf", []):
            named(branch, where, out)
        for key, sub in node.get("properties", {}).items():
            out.add(f"{where}.{key}")
            named(sub, f"{where}.{key}", out)
        if isinstance(node.get("additionalProperties"), dict):
            named(node["additionalProperties"], f"{where}.*", out)
        if isinstance(node.get("items"), dict):
            named(node["items"], f"{where}[]", out)

    schema_keys: set[str] = set()
    named(SCHEMA, "", schema_keys)
    assert len(schema_keys) > 40
    assert schema_keys - used == set()


#: One place of each kind of object, where an unknown key goes.
OBJECTS = [
    ([], ""), (["camera"], "camera"), (["lights", 0], "lights[0]"), (["lights", 1], "lights[1]"),
    (["mesh"], "mesh"), (["surface"], "surface"), (["surface", "materials", "stone"],
                                                    "surface.materials.stone"),
    (["surface", "profiles", "v"], "surface.profiles.v"), (["surface", "paths", 0],
                                                           "surface.paths[0]"),
    (["render"], "render"),
]


@pytest.mark.parametrize(("where", "field"), OBJECTS, ids=[f or "top" for _, f in OBJECTS])
def test_unknown_keys_are_rejected_by_both(where: list[Any], field: str) -> None:
    doc = copy.deepcopy(MAXIMAL)
    target: Any = doc
    for part in where:
        target = target[part]
    target["colour"] = 1
    assert _errors(doc), "the schema accepts an unknown key"
    with pytest.raises(SceneError) as e:
        _native.normalize_scene(json.dumps(doc))
    assert "colour" in str(e.value)
    if field:
        assert field in str(e.value)
