"""Every bad input a clean error (issue 14).

``bad_inputs.jsonl`` (written by ``make_bad_inputs.py``) holds more than a thousand malformed
scenes, each with the field its error must name. Each must raise :class:`SceneError` whose
message starts with that field, and the CLI must exit 2 with one line naming it. The Python
API's own arguments (cycles, deep nesting, huge or negative sizes, None for a string, lone
surrogates) raise SceneError, ValueError or TypeError, never OverflowError, RecursionError or
UnicodeEncodeError.
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import groovers
from conftest import MINIMAL
from groovers.cli import main

CORPUS = Path(__file__).resolve().parent / "bad_inputs.jsonl"
CASES: list[dict[str, str]] = [json.loads(line) for line in CORPUS.read_text("utf-8").splitlines()]


def _names(message: str, field: str) -> bool:
    return message.startswith(field) and message[len(field) : len(field) + 1] in (":", ".", "[")


def test_the_corpus_is_large_and_varied() -> None:
    assert len(CASES) >= 500
    assert len({c["field"] for c in CASES}) >= 80


def test_every_bad_input_raises_scene_error_naming_its_field() -> None:
    wrong = []
    for case in CASES:
        try:
            groovers.Scene.from_json(case["text"])
        except groovers.SceneError as e:
            if not _names(str(e), case["field"]):
                wrong.append((case["what"], str(e)[:200]))
        else:
            wrong.append((case["what"], "accepted"))
    assert not wrong, f"{len(wrong)} of {len(CASES)} wrong, e.g. {wrong[:5]}"


def test_the_cli_exits_2_with_one_line_naming_the_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.json"
    out = tmp_path / "out.png"
    wrong = []
    for k, case in enumerate(CASES):
        path.write_text(case["text"], encoding="utf-8")
        command = ["render", str(path), "-o", str(out)] if k % 2 else ["info", str(path)]
        code = main(command)
        err = capsys.readouterr().err
        lines = err.splitlines()
        prefix = f"groovers: error: {path}: "
        if code != 2 or len(lines) != 1 or not _names(lines[0].removeprefix(prefix), case["field"]):
            wrong.append((case["what"], code, err[:200]))
    assert not out.exists()
    assert not wrong, f"{len(wrong)} of {len(CASES)} wrong, e.g. {wrong[:5]}"


@pytest.mark.parametrize("what", ["deep", "huge", "surrogate"])
def test_the_real_command_prints_no_traceback(tmp_path: Path, what: str) -> None:
    text = {
        "deep": '{"groovers_scene": 1, "camera": ' + "[" * 1000 + "]" * 1000 + "}",
        "huge": '{"groovers_scene": 1, "camera": {"eye": [' + "9" * 5000 + ", 0, 1]}}",
        "surrogate": '{"groovers_scene": 1, "camera": {"projection": "\\ud800"}}',
    }[what]
    path = tmp_path / "bad.json"
    path.write_text(text, encoding="utf-8")
    done = subprocess.run([sys.executable, "-m", "groovers.cli", "info", str(path)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    lines = [line for line in done.stderr.splitlines() if "XDG_RUNTIME_DIR" not in line]
    assert len(lines) == 1 and lines[0].startswith("groovers: error: "), done.stderr


def _scene(**changes: Any) -> dict[str, Any]:
    d = copy.deepcopy(MINIMAL)
    for key, value in changes.items():
        d[key] = value
    return d


def _cyclic() -> dict[str, Any]:
    d = _scene()
    d["camera"]["loop"] = d["camera"]
    return d


def _deep() -> dict[str, Any]:
    d = _scene()
    v: Any = 1
    for _ in range(5000):
        v = [v]
    d["camera"]["eye"] = v
    return d


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (_cyclic, "camera.loop"),
        (_deep, "camera.eye"),
        (lambda: _scene(camera=dict(MINIMAL["camera"], eye=[10**400, 0, 1])), "camera.eye[0]"),
        (lambda: _scene(camera=dict(MINIMAL["camera"], eye=[10**5000, 0, 1])), "camera.eye[0]"),
        (lambda: _scene(camera=dict(MINIMAL["camera"], eye=[1e308, 0, 1])), "camera.eye"),
        (lambda: _scene(camera=dict(MINIMAL["camera"], projection="\ud800")), "camera.projection"),
        (lambda: _scene(**{"\udc00": 1}), ""),
        (lambda: _scene(render={"width": -5}), "render.width"),
        (lambda: _scene(render={"width": 10**30}), "render.width"),
        (lambda: _scene(mesh={"type": "plane", "size": [-1, 1]}), "mesh.size"),
        (lambda: _scene(mesh={"type": "plane", "size": [1e300, 1]}), "mesh.size"),
        (lambda: _scene(mesh={"type": "plane", "size": [10**400, 1]}), "mesh.size[0]"),
    ],
)
def test_dicts_raise_scene_error_naming_the_field(make: Any, field: str) -> None:
    with pytest.raises(groovers.SceneError) as e:
        groovers.Scene.from_dict(make())
    assert str(e.value).startswith(field), str(e.value)


@pytest.mark.parametrize(
    ("call", "kind"),
    [
        (lambda: groovers.Path.from_svg(None, "v"), TypeError),  # type: ignore[arg-type]
        (lambda: groovers.Path(None, "v"), TypeError),
        (lambda: groovers.Path([(0, 0), (1, 1)], None), TypeError),  # type: ignore[arg-type]
        (lambda: groovers.RenderSettings(width=-1), groovers.SceneError),
        (lambda: groovers.RenderSettings(width=10**30), groovers.SceneError),
        (lambda: groovers.RenderSettings(width=None), TypeError),  # type: ignore[arg-type]
        (lambda: groovers.Plane((-1, 1)), groovers.SceneError),
        (lambda: groovers.render(MINIMAL, -1, 10), ValueError),
        (lambda: groovers.render(MINIMAL, 10**30, 10), ValueError),
        (lambda: groovers.render(MINIMAL, 16384, 16384), ValueError),
        (lambda: groovers.bake_maps(MINIMAL, -1), ValueError),
        (lambda: groovers.bake_maps(MINIMAL, 10**30), ValueError),
        (lambda: groovers.bake_maps(MINIMAL, 16384), ValueError),
        (lambda: groovers.bake_maps(MINIMAL, (8, None)), TypeError),
    ],
)
def test_api_arguments_raise_clean_errors(call: Any, kind: type[Exception]) -> None:
    with pytest.raises(kind):
        obj = call()
        # Builders that only coerce types are checked when a scene is made of them.
        if isinstance(obj, groovers.RenderSettings):
            groovers.Scene(groovers.Camera((0.5, -1, 1), (0.5, 0.5, 0)),
                           groovers.Surface("s", {"s": groovers.Material((1, 1, 1))}, {}),
                           render=obj)
        if isinstance(obj, groovers.Plane):
            groovers.Scene(groovers.Camera((0.5, -1, 1), (0.5, 0.5, 0)),
                           groovers.Surface("s", {"s": groovers.Material((1, 1, 1))}, {}),
                           mesh=obj)
